"""Damping laws of the model: element laws, frequency tables, Maxwell elements,
propeller damping and system-level damping (Rayleigh, modal).

Every elastic/dissipative element ``e`` (shaft, coupling, flexible mesh) is described
in the frequency domain by a complex dynamic stiffness ``z_e(w) = k_e(w) + i d_e(w)``
with the loss stiffness ``d_e = w c_e(w)`` (``c_e`` the equivalent viscous damping
coefficient, N*m*s/rad).  The laws:

============================  ==========================================  ===========
law                           equivalent viscous coefficient              loss ``d``
============================  ==========================================  ===========
coefficient ``c``             ``c``                                       ``w c``
relative damping ``psi``      ``c = psi k / (2 pi w)``                    ``psi k / 2 pi``
dynamic magnifier ``M``       ``c = k / (M w)``                           ``k / M``
loss factor ``eta``           ``c = eta k / w``                           ``eta k``
============================  ==========================================  ===========

(``psi = 2 pi eta``, ``M = 1 / eta``: they are three spellings of one hysteretic law.)
The frequency ``w`` in the three ratio laws is, by choice of the user
(:attr:`DampingLaw.frequency`):

* ``None`` -- *the excitation frequency at each solve* (hysteretic, frequency-independent
  energy loss per cycle; the usual reading of a coupling maker's dynamic magnifier);
* a fixed reference frequency ``w_ref`` (rad/s) -- the law is turned into the constant
  viscous coefficient ``c = eta k / w_ref`` once, when the model is read.

:class:`DynamicTable` gives ``k(w)`` and/or the damping as a table over frequency
(viscous dampers, rubber couplings); values are interpolated linearly in frequency and a
frequency outside the table is an error (no extrapolation).

System-level damping (the ``[damping]`` table): :class:`RayleighDamping`
``C = alpha M + beta K`` -- distributed exactly as absolute damping ``alpha J`` at every
station and relative damping ``beta k`` in every element (``k`` the nominal stiffness),
so its heat is attributed to parts -- and :class:`ModalDamping`, damping ratios of the
undamped elastic modes, ``C = M Phi diag(2 zeta_r w_r) Phi^T M`` (mass-normalised
``Phi``), which belongs to no part.

Cylinder damping (seed 001 Eq. 4, an empirical absolute damping at a crank station):
``mu = a D S^2`` with bore ``D``, stroke ``S`` and a user-supplied coefficient ``a``
(see :func:`cylinder_damping`).

These are model data (what the user means); turning them into matrices and values at a
frequency is the assembly's work (:mod:`torsion.assembly.damping`, which re-exports every
name here).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError, ModelError


def _bad(message: str, key: str) -> ModelError:
    """A ModelError about the model-file key ``key``."""
    exc = ModelError(message)
    exc.key = key
    return exc


#: Names of the relative-damping laws (model-file keys of ``[[shaft]]``).
LAW_KINDS = ("damping", "relative_damping", "dynamic_magnifier", "loss_factor")


def loss_factor_of(kind: str, value):
    """Loss factor ``eta`` of a ratio law.

    Parameters
    ----------
    kind : str
        ``"relative_damping"`` (psi), ``"dynamic_magnifier"`` (M) or ``"loss_factor"``.
    value : float or numpy.ndarray
        The value of the law (dimensionless).

    Returns
    -------
    float or numpy.ndarray
        ``psi / (2 pi)``, ``1 / M`` or ``eta``.
    """
    if kind == "relative_damping":
        return np.asarray(value) / (2.0 * math.pi)
    if kind == "dynamic_magnifier":
        return 1.0 / np.asarray(value)
    if kind == "loss_factor":
        return np.asarray(value)
    raise ValueError(f"not a ratio law: {kind!r}")


@dataclass(frozen=True)
class DampingLaw:
    """Relative damping of one element given as a ratio law.

    Parameters
    ----------
    kind : str
        ``"relative_damping"`` (psi), ``"dynamic_magnifier"`` (M) or
        ``"loss_factor"`` (eta).
    value : float
        The dimensionless value (psi >= 0, M > 0, eta >= 0).
    frequency : float or None
        Reference frequency, rad/s; ``None`` (default) evaluates the law at the
        excitation frequency of each solve (hysteretic damping).
    """

    kind: str
    value: float
    frequency: float | None = None

    def __post_init__(self):
        if self.kind not in LAW_KINDS[1:]:
            raise ModelError(f"unknown damping law {self.kind!r}; expected one of "
                             + ", ".join(LAW_KINDS[1:]))
        if self.kind == "dynamic_magnifier" and not self.value > 0:
            raise ModelError(f"dynamic magnifier must be positive, got {self.value}")
        if self.value < 0:
            raise ModelError(f"{self.kind} must not be negative, got {self.value}")
        if self.frequency is not None and not self.frequency > 0:
            raise ModelError(f"damping reference frequency must be positive, got "
                             f"{self.frequency}")

    @property
    def eta(self) -> float:
        """Loss factor of the law."""
        return float(loss_factor_of(self.kind, self.value))

    @property
    def frequency_dependent(self) -> bool:
        """True if evaluated at the excitation frequency (no fixed reference)."""
        return self.frequency is None

    def coefficient(self, stiffness: float) -> float:
        """Constant viscous coefficient ``eta k / w_ref``, N*m*s/rad (fixed reference only).

        Parameters
        ----------
        stiffness : float
            Element stiffness at the reference frequency, N*m/rad.

        Returns
        -------
        float
            N*m*s/rad.
        """
        if self.frequency is None:
            raise ValueError("a law at the excitation frequency has no constant coefficient")
        return self.eta * stiffness / self.frequency


@dataclass(frozen=True)
class DynamicTable:
    """Frequency-dependent stiffness and/or damping of an element (linear interpolation).

    Parameters
    ----------
    frequency : tuple of float
        Strictly rising frequencies, rad/s (at least two).
    stiffness : tuple of float or None
        Dynamic stiffness at each frequency, N*m/rad; ``None``: the element's nominal
        stiffness at every frequency.
    damping_kind : str or None
        ``"damping"`` (coefficient, N*m*s/rad), ``"relative_damping"``,
        ``"dynamic_magnifier"`` or ``"loss_factor"``; ``None``: no damping from the
        table.
    damping : tuple of float or None
        The damping values at each frequency.
    """

    frequency: tuple[float, ...]
    stiffness: tuple[float, ...] | None = None
    damping_kind: str | None = None
    damping: tuple[float, ...] | None = None

    def __post_init__(self):
        f = np.asarray(self.frequency, dtype=float)
        if f.ndim != 1 or f.size < 2 or np.any(np.diff(f) <= 0) or f[0] < 0:
            raise ModelError("table frequencies must be at least two, >= 0 and strictly "
                             "rising")
        for name in ("stiffness", "damping"):
            v = getattr(self, name)
            if v is not None:
                if len(v) != f.size:
                    raise ModelError(f"table {name} has {len(v)} values for {f.size} "
                                     "frequencies")
                if np.any(np.asarray(v) < 0):
                    raise ModelError(f"table {name} values must not be negative")
        if (self.damping is None) != (self.damping_kind is None):
            raise ModelError("table damping needs both a kind and values")
        if self.damping_kind is not None and self.damping_kind not in LAW_KINDS:
            raise ModelError(f"unknown table damping kind {self.damping_kind!r}")
        if self.damping_kind == "dynamic_magnifier" and np.any(np.asarray(self.damping) <= 0):
            raise ModelError("table dynamic magnifiers must be positive")
        if self.stiffness is None and self.damping is None:
            raise ModelError("a table needs 'table_stiffness' and/or one table damping key")

    def _interp(self, w: np.ndarray, values, name: str) -> np.ndarray:
        f = np.asarray(self.frequency)
        bad = (w < f[0] * (1 - 1e-12)) | (w > f[-1] * (1 + 1e-12))
        if np.any(bad):
            x = w[bad]
            raise AnalysisError(
                f"shaft {name!r}: frequencies outside its table are asked for "
                f"({x.min() / (2 * math.pi):.6g}..{x.max() / (2 * math.pi):.6g} Hz) but "
                f"the table covers "
                f"{f[0] / (2 * math.pi):.6g}..{f[-1] / (2 * math.pi):.6g} Hz; extend the "
                "table (values are not extrapolated)")
        return np.interp(w, f, np.asarray(values, dtype=float))

    def dynamic(self, w: np.ndarray, nominal_k: float, name: str = "table"):
        """Stiffness ``k(w)`` and loss stiffness ``d(w) = w c(w)`` at frequencies ``w``.

        Parameters
        ----------
        w : numpy.ndarray
            Frequencies, rad/s.
        nominal_k : float
            Stiffness used where the table gives none, N*m/rad.
        name : str, optional
            Element name for messages.

        Returns
        -------
        k, d : numpy.ndarray
            N*m/rad each.
        """
        w = np.asarray(w, dtype=float)
        k = (self._interp(w, self.stiffness, name) if self.stiffness is not None
             else np.full(w.shape, float(nominal_k)))
        if self.damping_kind is None:
            d = np.zeros_like(w)
        elif self.damping_kind == "damping":
            d = w * self._interp(w, self.damping, name)
        elif self.damping_kind == "dynamic_magnifier":
            # interpolate the loss factor 1/M, not M, so that the law stays linear in eta
            eta = loss_factor_of("dynamic_magnifier", np.asarray(self.damping, float))
            d = self._interp(w, eta, name) * k
        else:
            eta = loss_factor_of(self.damping_kind, np.asarray(self.damping, float))
            d = self._interp(w, eta, name) * k
        return k, d


def cylinder_damping(coefficient: float, bore: float, stroke: float) -> float:
    """Empirical absolute cylinder damping ``mu = a D S^2`` (seed 001, Eq. 4).

    Parameters
    ----------
    coefficient : float
        The empirical coefficient ``a`` in SI, N*m*s/rad per m^3 (the seed quotes
        3.9e-8 and 3.98e-8 without units: it must be supplied by the user with units).
    bore : float
        Cylinder bore ``D``, m.
    stroke : float
        Piston stroke ``S``, m.

    Returns
    -------
    float
        Absolute damping at the crank station, N*m*s/rad.
    """
    return coefficient * bore * stroke**2


@dataclass(frozen=True)
class MaxwellElement:
    """A spring ``k_m`` in series with a dashpot ``c_m`` (Maxwell), in parallel with
    the element's own stiffness and damping: a viscoelastic model of a silicone-fluid
    damper or, with the parallel spring, of a rubber element (standard linear solid).

    ``z_m(w) = i w c_m k_m / (k_m + i w c_m)``: zero at ``w = 0``, ``k_m`` at high
    frequency; its loss ``Im z_m = k_m^2 w c_m / (k_m^2 + (w c_m)^2)`` peaks at
    ``w = k_m / c_m``.

    Parameters
    ----------
    stiffness : float
        Series spring ``k_m``, N*m/rad (> 0).
    damping : float
        Series dashpot ``c_m``, N*m*s/rad (> 0).
    """

    stiffness: float
    damping: float

    def __post_init__(self):
        if not (self.stiffness > 0 and self.damping > 0):
            raise ModelError("a Maxwell element needs a positive stiffness and damping")

    def dynamic(self, w: np.ndarray, nominal_k: float = 0.0, name: str = "maxwell"):
        """Stiffness ``nominal_k + Re z_m`` and loss ``Im z_m`` at frequencies ``w``.

        Parameters
        ----------
        w : numpy.ndarray
            Frequencies, rad/s.
        nominal_k : float, optional
            The parallel stiffness, N*m/rad.
        name : str, optional
            Element name (unused; for the common interface).

        Returns
        -------
        k, d : numpy.ndarray
            N*m/rad each.
        """
        w = np.asarray(w, dtype=float)
        km, wc = self.stiffness, w * self.damping
        den = km**2 + wc**2
        return nominal_k + km * wc**2 / den, km**2 * wc / den


@dataclass(frozen=True)
class PropellerDamping:
    """Speed-dependent absolute damping of a propeller (or fan, pump) station.

    The load torque follows ``Q(n) = Q_r (n / n_r)^p`` with the station's speed ``n``;
    a small oscillation about the running speed meets the slope of that curve, the
    linearised damping ``c(n) = dQ/dn = p Q_r / n_r (n / n_r)^(p - 1)`` (``p = 2`` for
    a fixed-pitch propeller or a fan in the quadratic regime).  It is evaluated at
    every speed of the forced response (the station's own speed, i.e. the reference
    speed times its speed ratio); it is not part of the assembled damping matrix.

    Parameters
    ----------
    torque : float
        Rated load torque ``Q_r``, N*m (> 0).
    speed : float
        Rated speed ``n_r`` of the station, rad/s (> 0).
    exponent : float, optional
        ``p`` (>= 1), default 2.
    """

    torque: float
    speed: float
    exponent: float = 2.0

    def __post_init__(self):
        if not (self.torque > 0 and self.speed > 0):
            raise ModelError("propeller damping needs a positive rated torque and speed")
        if not self.exponent >= 1:
            raise ModelError(f"propeller damping exponent must be >= 1, got {self.exponent}")

    def coefficient(self, speed):
        """Damping ``p Q_r / n_r (n / n_r)^(p-1)`` at station speeds ``speed`` (rad/s).

        Parameters
        ----------
        speed : float or numpy.ndarray
            Station speed, rad/s (>= 0).

        Returns
        -------
        float or numpy.ndarray
            N*m*s/rad.
        """
        n = np.abs(np.asarray(speed, dtype=float)) / self.speed
        return self.exponent * self.torque / self.speed * n ** (self.exponent - 1)



@dataclass(frozen=True)
class RayleighDamping:
    """System damping ``C = alpha M + beta K``.

    Parameters
    ----------
    alpha : float, optional
        Mass-proportional factor, 1/s.
    beta : float, optional
        Stiffness-proportional factor, s.
    ratios : tuple of float, optional
        Instead of ``alpha``, ``beta``: two damping ratios ...
    frequencies : tuple of float, optional
        ... at two frequencies (rad/s): the factors that give them (kept for saving).
    """

    alpha: float = 0.0
    beta: float = 0.0
    ratios: tuple[float, ...] = ()
    frequencies: tuple[float, ...] = ()

    type = "rayleigh"

    def __post_init__(self):
        if not (self.ratios or self.frequencies):
            if not (self.alpha or self.beta):
                raise _bad("Rayleigh damping needs 'alpha' and/or 'beta', or 'ratios' with "
                           "'frequencies'", "type")
            return
        if len(self.ratios) != 2 or len(self.frequencies) != 2:
            raise _bad("Rayleigh damping needs two 'ratios' with two 'frequencies'",
                       "ratios")
        (z1, z2), (w1, w2) = self.ratios, self.frequencies
        if not (w1 > 0 and w2 > 0) or w1 == w2:
            raise _bad("Rayleigh damping needs two distinct positive frequencies",
                       "frequencies")
        a = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
        alpha, beta = (float(x) for x in np.linalg.solve(a, [z1, z2]))
        if alpha < 0 or beta < 0:
            raise _bad(
                f"the ratios {z1:g} and {z2:g} at {w1 / 2 / math.pi:g} and "
                f"{w2 / 2 / math.pi:g} Hz give a negative Rayleigh factor (alpha={alpha:g}, "
                f"beta={beta:g}), which would add energy; choose other ratios", "ratios")
        if (self.alpha or self.beta) and (self.alpha, self.beta) != (alpha, beta):
            raise _bad("give 'alpha'/'beta' or 'ratios'/'frequencies', not both", "ratios")
        for k, v in (("alpha", alpha), ("beta", beta), ("ratios", (float(z1), float(z2))),
                     ("frequencies", (float(w1), float(w2)))):
            object.__setattr__(self, k, v)

    @classmethod
    def from_ratios(cls, ratios, frequencies) -> RayleighDamping:
        """Rayleigh factors giving damping ratios ``ratios`` at ``frequencies``.

        Solves ``zeta_i = alpha / (2 w_i) + beta w_i / 2`` for the two frequencies.

        Parameters
        ----------
        ratios : sequence of two floats
            Damping ratios (dimensionless).
        frequencies : sequence of two floats
            Distinct positive frequencies, rad/s.

        Returns
        -------
        RayleighDamping
        """
        return cls(ratios=tuple(ratios), frequencies=tuple(frequencies))

    def ratio(self, omega):
        """Damping ratio ``alpha/(2 w) + beta w / 2`` of a mode.

        Parameters
        ----------
        omega : float or numpy.ndarray
            Natural frequency of the mode, rad/s.

        Returns
        -------
        float or numpy.ndarray
            Dimensionless ratio.
        """
        omega = np.asarray(omega, dtype=float)
        return self.alpha / (2 * omega) + self.beta * omega / 2


@dataclass(frozen=True)
class ModalDamping:
    """Damping ratios of the undamped elastic modes.

    Parameters
    ----------
    ratio : float or None
        The ratio of every elastic mode not listed in ``ratios``.
    ratios : tuple of float
        Ratios of the lowest elastic modes, in rising frequency.
    """

    ratio: float | None = None
    ratios: tuple[float, ...] = ()

    type = "modal"

    def __post_init__(self):
        if self.ratio is None and not self.ratios:
            raise _bad("modal damping needs 'ratio' (every mode) and/or 'ratios' (the "
                       "lowest modes in rising frequency)", "ratio")
        for z in ((self.ratio,) if self.ratio is not None else ()) + tuple(self.ratios):
            if not (0 <= z < 1):
                raise ModelError(f"modal damping ratios must be in [0, 1), got {z}")

    def ratios_for(self, n_modes: int) -> np.ndarray:
        """Ratio of each of ``n_modes`` elastic modes.

        Parameters
        ----------
        n_modes : int
            Number of elastic modes of the system.

        Returns
        -------
        numpy.ndarray
            Dimensionless ratios.
        """
        z = list(self.ratios[:n_modes])
        if len(z) < n_modes:
            if self.ratio is None:
                raise AnalysisError(
                    f"[damping] type='modal' lists {len(self.ratios)} ratios but the model "
                    f"has {n_modes} elastic modes: add 'ratio' for the remaining modes or "
                    "list them all")
            z += [self.ratio] * (n_modes - len(z))
        return np.asarray(z, dtype=float)


SystemDamping = RayleighDamping | ModalDamping

