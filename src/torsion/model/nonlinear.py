"""Nonlinear element laws: what the time-domain integrators evaluate.

A :class:`~torsion.model.parts.Shaft` may carry, in parallel with its linear spring and
damper,

* ``friction_torque`` -- Coulomb friction with true sticking (a stuck element holds its
  twist exactly; it slips when the torque needed to hold it exceeds the capacity);
* ``cubic_stiffness`` -- ``T += k3 x**3``;
* ``cubic_damping`` -- ``T += c3 v**3``;
* ``characteristic`` -- a piecewise-linear :class:`Characteristic` ``T(x)`` that replaces
  ``stiffness * x`` (stops are steep end segments).

A :class:`~torsion.model.parts.Gear` with ``mesh_stiffness`` may have ``backlash``: the
total circumferential play at the ``from`` gear, centred at zero twist.

The frequency-domain analyses (modes, forced response) linearise every element at zero
twist: the shaft's ``stiffness`` (or the characteristic's slope at zero), the mesh
stiffness as if in contact, no friction, no cubic terms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError


@dataclass(frozen=True)
class Characteristic:
    """A piecewise-linear torque-twist curve ``T(x)``.

    Parameters
    ----------
    twist : tuple of float
        Twist points, rad, strictly increasing (at least two).
    torque : tuple of float
        Torque at each point, N*m (same length).  Outside the points the end segments
        extend with their slopes, so a steep last segment is an end stop.
    """

    twist: tuple
    torque: tuple

    def __post_init__(self):
        x = tuple(float(v) for v in self.twist)
        t = tuple(float(v) for v in self.torque)
        object.__setattr__(self, "twist", x)
        object.__setattr__(self, "torque", t)
        msg = ("give at least two twist points" if len(x) < 2 else
               f"{len(x)} twist points but {len(t)} torques" if len(x) != len(t) else
               "twist and torque must be finite numbers"
               if not (all(np.isfinite(x)) and all(np.isfinite(t))) else
               "the twist points must be strictly increasing"
               if any(b <= a for a, b in zip(x, x[1:], strict=False)) else None)
        if msg is not None:
            exc = ModelError("characteristic: " + msg)
            exc.key = "twist"   # the key of the file's `characteristic = {twist, torque}`
            raise exc

    @property
    def slopes(self) -> np.ndarray:
        """Slope of each segment, N*m/rad (``len(twist) - 1`` values)."""
        x = np.asarray(self.twist)
        t = np.asarray(self.torque)
        return np.diff(t) / np.diff(x)

    def segment(self, x) -> np.ndarray:
        """Index of the segment each twist lies on (end segments extend outwards).

        Parameters
        ----------
        x : array_like
            Twists, rad.

        Returns
        -------
        numpy.ndarray of int
            0 .. ``len(twist) - 2``.
        """
        xs = np.asarray(self.twist)
        return np.clip(np.searchsorted(xs, np.asarray(x, float), side="right") - 1,
                       0, xs.size - 2)

    def __call__(self, x) -> np.ndarray:
        """Torque at twist ``x`` (linear extrapolation outside the points).

        Parameters
        ----------
        x : array_like
            Twists, rad.

        Returns
        -------
        numpy.ndarray
            N*m.
        """
        x = np.asarray(x, float)
        i = self.segment(x)
        return np.asarray(self.torque)[i] + self.slopes[i] * (x - np.asarray(self.twist)[i])

    def energy(self, x) -> np.ndarray:
        """Strain energy ``integral_0^x T(s) ds``, J (exact for the piecewise line).

        Parameters
        ----------
        x : array_like
            Twists, rad.

        Returns
        -------
        numpy.ndarray
        """
        x = np.atleast_1d(np.asarray(x, float))
        return _pl_integral(self, x) - _pl_integral(self, np.zeros(1))

    @property
    def slope_at_zero(self) -> float:
        """The slope of the segment holding zero twist, N*m/rad (the linearisation)."""
        return float(self.slopes[int(self.segment(0.0))])

    def stiffness(self, given: float | None = None) -> float:
        """The stiffness of a shaft with this characteristic: its slope at zero twist.

        Parameters
        ----------
        given : float, optional
            A stiffness given with it, N*m/rad: it must be that slope (else a ModelError
            at the key ``stiffness``).
        """
        k0 = self.slope_at_zero
        if given is not None and not math.isclose(given, k0, rel_tol=1e-9, abs_tol=1e-300):
            exc = ModelError(f"is the characteristic's slope at zero twist ({k0:g} N*m/rad) "
                             "with a 'characteristic': leave it out")
            exc.key = "stiffness"
            raise exc
        return k0


def _pl_integral(ch: Characteristic, x: np.ndarray) -> np.ndarray:
    """``integral_{twist[0]}^x T`` for a piecewise-linear ``T`` (extended ends)."""
    xs = np.asarray(ch.twist)
    ts = np.asarray(ch.torque)
    s = ch.slopes
    seg_area = 0.5 * (ts[:-1] + ts[1:]) * np.diff(xs)
    cum = np.r_[0.0, np.cumsum(seg_area)]
    i = ch.segment(x)
    dx = x - xs[i]
    return cum[i] + ts[i] * dx + 0.5 * s[i] * dx * dx


def check_shaft_laws(name: str, stiffness: float, friction_torque: float,
                     cubic_stiffness: float, cubic_damping: float, characteristic) -> None:
    """Refuse impossible nonlinear shaft laws (one clear message).

    Parameters
    ----------
    name : str
        The shaft's name (for the message).
    stiffness : float
        Its linear stiffness, N*m/rad.
    friction_torque : float
        Coulomb capacity, N*m (>= 0).
    cubic_stiffness : float
        N*m/rad^3.
    cubic_damping : float
        N*m*s^3/rad^3 (>= 0).
    characteristic : Characteristic or None
        The piecewise-linear curve.

    Raises
    ------
    ModelError
        With ``key`` set to the offending key.
    """
    def bad(msg, key):
        exc = ModelError(f"shaft {name!r}: {key}: {msg}")
        exc.key = key
        exc.bare = msg
        return exc

    for key, v in (("friction_torque", friction_torque), ("cubic_stiffness", cubic_stiffness),
                   ("cubic_damping", cubic_damping)):
        if not np.isfinite(v):
            raise bad(f"must be a finite number, got {v!r}", key)
    if friction_torque < 0:
        raise bad(f"must not be negative, got {friction_torque:g} N*m", "friction_torque")
    if cubic_damping < 0:
        raise bad(f"must not be negative, got {cubic_damping:g}", "cubic_damping")
    if characteristic is not None and not isinstance(characteristic, Characteristic):
        raise bad("expected a Characteristic (twist and torque lists)", "characteristic")


def is_nonlinear_shaft(s) -> bool:
    """True if a shaft carries a nonlinear law.

    Parameters
    ----------
    s : torsion.model.parts.Shaft
        The shaft.
    """
    return bool(getattr(s, "friction_torque", 0.0) or getattr(s, "cubic_stiffness", 0.0)
                or getattr(s, "cubic_damping", 0.0)
                or getattr(s, "characteristic", None) is not None)


def is_nonlinear_gear(g) -> bool:
    """True if a gear mesh has backlash.

    Parameters
    ----------
    g : torsion.model.parts.Gear
        The mesh.
    """
    return bool(getattr(g, "backlash", 0.0))
