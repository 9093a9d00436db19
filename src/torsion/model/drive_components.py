"""Drive-train components: :class:`Coupling`, :class:`ViscousDamper`, :class:`MotorRotor`.

Moved from :mod:`torsion.model.components`, which re-exports them.

The literature cited ([KW] Ker Wilson, [BICERA], [DH] Den Hartog, [S002] seed 002,
[API684]) is listed once, in :mod:`torsion.model.components`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from ..errors import located
from .component_checks import (
    _bad,
    _name,
    _number,
    _pre,
)
from .drive_formulas import (
    coupling_damping,
    damper_equivalent_inertia,
    damper_optimum_damping,
    rotor_masses,
    tolerance_band,
)


class StiffnessTable(NamedTuple):
    """A coupling's dynamic stiffness (N*m/rad) against transmitted torque (N*m)."""

    torque: tuple
    stiffness: tuple


class TemperatureFactor(NamedTuple):
    """A coupling's stiffness factor against rubber temperature (deg C)."""

    temperature: tuple
    factor: tuple


@dataclass(frozen=True)
class Coupling:
    """A flexible coupling from catalogue data: one spring (the ``[[coupling]]`` table).

    Parameters
    ----------
    name : str
        The spring's name.
    from_, to : str
        The stations it joins (``"ground"`` allowed).
    stiffness : float, optional
        Catalogue dynamic stiffness, N*m/rad (> 0); give this or ``stiffness_table``.
    tolerance : float or (float, float), optional
        Tolerance band, percent (below, above).
    use : str, optional
        ``"nominal"`` (default), ``"min"`` or ``"max"``: the end of the band used.
    relative_damping, dynamic_magnifier : float, optional
        Catalogue damping psi or M, made viscous at ``frequency`` (:func:`coupling_damping`).
    damping : float, optional
        Or a viscous coefficient, N*m*s/rad.
    frequency : float, optional
        Where psi or M applies, rad/s.
    scf : float, optional
        Stress-concentration factor (>= 1).
    source : str, optional
        A note prefixed to the spring's source.
    stiffness_table : ((float, ...), (float, ...)), optional
        ``(torque, stiffness)``: the dynamic stiffness (N*m/rad) against the
        transmitted torque (N*m, >= 0, increasing), the maker's progressive curve at
        20 deg C; linear between the points, constant beyond.  The spring gets the
        characteristic ``twist(T) = integral_0^T dT / k(T)`` (symmetric) and, for the
        frequency-domain analyses, the stiffness at zero torque.
    temperature : float, optional
        Rubber temperature, deg C (needs ``temperature_factor``).
    temperature_factor : ((float, ...), (float, ...)), optional
        ``(temperature, factor)``: the maker's temperature factor of the stiffness
        (``k(temp) = k_20 * factor(temp)``), linear between the points.
    """

    name: str
    from_: str
    to: str
    stiffness: float | None = None
    tolerance: tuple = (0.0, 0.0)
    use: str = "nominal"
    relative_damping: float | None = None
    dynamic_magnifier: float | None = None
    damping: float | None = None
    frequency: float | None = None
    scf: float = 1.0
    source: str | None = None
    stiffness_table: tuple | None = None
    temperature: float | None = None
    temperature_factor: tuple | None = None

    table = "coupling"

    @located("coupling")
    def __post_init__(self):
        _name(self.name, "coupling")
        tol = self.tolerance
        if not isinstance(tol, list | tuple):
            tol = (tol, tol)
        if len(tol) != 2:
            raise _bad("expected a percentage or [minus, plus] percentages", "tolerance")
        for v in tol:
            if isinstance(v, bool) or not isinstance(v, int | float) or not 0 <= v < 100:
                raise _bad(f"expected percentages within 0..100, got {list(tol)}",
                           "tolerance")
        object.__setattr__(self, "tolerance", (float(tol[0]), float(tol[1])))
        if self.use not in ("nominal", "min", "max"):
            raise _bad(f"expected one of 'nominal', 'min', 'max', got {self.use!r}", "use")
        self._check_tables()
        for key in ("relative_damping", "dynamic_magnifier", "frequency"):
            _number(getattr(self, key), key, positive=True, optional=True)
        _number(self.damping, "damping", optional=True)
        _number(self.scf, "scf")
        if self.scf < 1:
            raise _bad(f"must be at least 1, got {self.scf:g}", "scf")
        given = sum(x is not None for x in (self.relative_damping, self.dynamic_magnifier,
                                            self.damping))
        if given > 1:
            raise _bad("give one of 'damping', 'relative_damping' and 'dynamic_magnifier'",
                       "damping" if self.damping is not None else "relative_damping")
        if self.damping is not None or given == 0:
            if self.frequency is not None:
                raise _bad("is only used with 'relative_damping' or 'dynamic_magnifier'",
                           "frequency")
        elif self.frequency is None:
            raise _bad("needs 'frequency' (where psi or M applies: c = k/(M w))",
                       "relative_damping" if self.relative_damping is not None
                       else "dynamic_magnifier")

    def _check_tables(self) -> None:
        if (self.stiffness is None) == (self.stiffness_table is None):
            raise _bad("give 'stiffness' or 'stiffness_table', exactly one", "stiffness")
        _number(self.stiffness, "stiffness", positive=True, optional=True)
        if self.stiffness_table is not None:
            tq, k = _pairs(self.stiffness_table, "stiffness_table", ("torque", "stiffness"))
            if tq[0] < 0 or any(b <= a for a, b in zip(tq, tq[1:], strict=False)):
                raise _bad("'torque' must be >= 0 and strictly increasing",
                           "stiffness_table")
            if any(not x > 0 for x in k):
                raise _bad("every 'stiffness' must be positive", "stiffness_table")
            object.__setattr__(self, "stiffness_table", StiffnessTable(tq, k))
        if self.temperature_factor is not None:
            tt, f = _pairs(self.temperature_factor, "temperature_factor",
                           ("temperature", "factor"))
            if any(b <= a for a, b in zip(tt, tt[1:], strict=False)):
                raise _bad("'temperature' must be strictly increasing",
                           "temperature_factor")
            if any(not x > 0 for x in f):
                raise _bad("every 'factor' must be positive", "temperature_factor")
            object.__setattr__(self, "temperature_factor", TemperatureFactor(tt, f))
        if self.temperature is not None:
            t = self.temperature
            if isinstance(t, bool) or not isinstance(t, int | float) or not -273.15 < t < 1e4:
                raise _bad(f"expected a temperature in deg C, got {t!r}", "temperature")
            if self.temperature_factor is None:
                raise _bad("needs 'temperature_factor' (the maker's stiffness factor "
                           "against temperature)", "temperature")
            tt = self.temperature_factor[0]
            if not tt[0] <= t <= tt[-1]:
                raise _bad(f"{t:g} deg C is outside the 'temperature_factor' table "
                           f"({tt[0]:g} to {tt[-1]:g} deg C)", "temperature")
        elif self.temperature_factor is not None:
            raise _bad("is only used with 'temperature'", "temperature_factor")

    def factor(self) -> float:
        """The temperature factor on the stiffness (1 without ``temperature``)."""
        if self.temperature is None:
            return 1.0
        import numpy as np

        tt, f = self.temperature_factor
        return float(np.interp(self.temperature, tt, f))

    def characteristic(self):
        """The torque-dependent spring as a characteristic (``stiffness_table`` only).

        ``k(T) = k_20(T) * factor * band`` with ``k_20`` linear between the table's
        points and constant outside them; ``twist(T) = integral_0^T dT / k(T)``, exact
        on each piece (``ln(k(T) / k_a) / s`` for a slope ``s``), evaluated at eight
        points per table interval; mirrored for negative torque.

        Returns
        -------
        torsion.model.nonlinear.Characteristic or None
        """
        import math

        from .nonlinear import Characteristic

        if self.stiffness_table is None:
            return None
        tq, k = self.stiffness_table
        scale = self.factor() * self._band_factor()
        pts_t = [0.0]
        if tq[0] > 0:
            pts_t.append(tq[0])
        for a, b in zip(tq, tq[1:], strict=False):
            pts_t += [a + (b - a) * j / 8.0 for j in range(1, 9)]
        pts_t.append(2.0 * tq[-1] if tq[-1] > 0 else 1.0)
        twist, t_prev, x = [0.0], 0.0, 0.0
        for t in pts_t[1:]:
            # integral of dT / k(T) from t_prev to t, k linear on [t_prev, t]
            ka = float(_interp(t_prev, tq, k)) * scale
            kb = float(_interp(t, tq, k)) * scale
            dt = t - t_prev
            s = (kb - ka) / dt
            x += dt / ka if abs(kb - ka) <= 1e-12 * ka else math.log(kb / ka) / s
            twist.append(x)
            t_prev = t
        neg_x = [-v for v in reversed(twist[1:])]
        neg_t = [-v for v in reversed(pts_t[1:])]
        return Characteristic(tuple(neg_x + twist), tuple(neg_t + pts_t))

    def _band_factor(self) -> float:
        return tolerance_band(1.0, self.tolerance[0], self.tolerance[1], self.use).value

    def parts(self):
        """The coupling's spring.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Shaft
        from .topology import Expansion

        fac = self.factor()
        if self.stiffness_table is not None:
            tq, ks = self.stiffness_table
            k0 = float(_interp(0.0, tq, ks)) * fac
            kv = tolerance_band(k0, self.tolerance[0], self.tolerance[1], self.use)
            kv = type(kv)(kv.value, f"stiffness table: {k0 / fac:.6g} N*m/rad at zero "
                          f"torque to {ks[-1]:.6g} N*m/rad at {tq[-1]:.6g} N*m (modal "
                          "analyses: the zero-torque value)"
                          + (f", x {fac:.4g} at {self.temperature:g} deg C" if
                             self.temperature is not None else "") + "; " + kv.source)
        else:
            kv = tolerance_band(self.stiffness * fac, self.tolerance[0], self.tolerance[1],
                                self.use)
            if self.temperature is not None:
                kv = type(kv)(kv.value, f"catalogue {self.stiffness:.6g} N*m/rad x "
                              f"temperature factor {fac:.4g} at {self.temperature:g} deg C; "
                              + kv.source)
        if self.relative_damping is None and self.dynamic_magnifier is None:
            c = self.damping or 0.0
            ctxt = "" if self.damping is None else f"; damping {c:.6g} N*m*s/rad given"
        else:
            cv = coupling_damping(kv.value, relative_damping=self.relative_damping,
                                  dynamic_magnifier=self.dynamic_magnifier,
                                  omega=self.frequency)
            c, ctxt = cv.value, "; " + cv.source
        shaft = Shaft(self.name, self.from_, self.to, kv.value, c, scf=self.scf,
                      source=_pre(self.source) + kv.source + ctxt,
                      characteristic=self.characteristic())
        return Expansion(shafts=(shaft,), refs=(("from", self.from_), ("to", self.to)))


def _interp(x, xp, fp):
    import numpy as np

    return np.interp(x, xp, fp)


def _pairs(value, key: str, names: tuple[str, str]) -> tuple[tuple, tuple]:
    """Two equally long non-empty tuples of finite numbers from ``(a, b)``."""
    import math

    if not isinstance(value, list | tuple) or len(value) != 2:
        raise _bad(f"expected ({names[0]}, {names[1]}) lists", key)
    a, b = value
    for name, v in zip(names, value, strict=True):
        if not isinstance(v, list | tuple) or not v:
            raise _bad("expected a non-empty list", f"{key}.{name}")
    if len(a) != len(b):
        raise _bad(f"'{names[0]}' and '{names[1]}' must have the same length ({len(a)} "
                   f"and {len(b)})", key)
    for v in (*a, *b):
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise _bad(f"expected finite numbers, got {v!r}", key)
    return tuple(float(v) for v in a), tuple(float(v) for v in b)


@dataclass(frozen=True)
class ViscousDamper:
    """An untuned viscous (Houdaille) damper: housing and ring joined by the fluid.

    ``model="two_mass"`` (default): stations ``NAME`` (housing; or the housing lumped
    onto ``attach``) and ``NAME.ring``, joined by ``NAME[fluid]`` (stiffness
    ``stiffness``, damping ``damping``).  ``model="lumped"``: one inertia
    ``I_d / (1 + (I_d w / c)^2) + I_h`` at ``frequency`` (:func:`damper_equivalent_inertia`),
    as station ``NAME`` or added to ``attach``.  The ``[[damper]]`` table.

    Parameters
    ----------
    name : str
        Its name.
    housing_inertia : float
        I_h, kg*m^2 (>= 0).
    ring_inertia : float
        I_d, kg*m^2 (> 0).
    damping : float or "optimum"
        Fluid damping, N*m*s/rad, or Den Hartog's optimum ``I_d w`` at ``frequency``.
    frequency : float, optional
        The tuning frequency, rad/s.
    stiffness : float, optional
        Fluid stiffness, N*m/rad (two-mass model only).
    model : str, optional
        ``"two_mass"`` or ``"lumped"``.
    attach : str, optional
        The station the housing sits on.
    source : str, optional
        A note prefixed to the parts' sources.
    """

    name: str
    housing_inertia: float
    ring_inertia: float
    damping: float | str
    frequency: float | None = None
    stiffness: float = 0.0
    model: str = "two_mass"
    attach: str | None = None
    source: str | None = None

    table = "damper"

    @located("damper")
    def __post_init__(self):
        _name(self.name, "damper")
        if self.model not in ("two_mass", "lumped"):
            raise _bad(f"expected one of 'two_mass', 'lumped', got {self.model!r}", "model")
        _number(self.housing_inertia, "housing_inertia")
        _number(self.ring_inertia, "ring_inertia", positive=True)
        _number(self.frequency, "frequency", positive=True, optional=True)
        _number(self.stiffness, "stiffness")
        if self.damping == "optimum":
            if self.frequency is None:
                raise _bad("'optimum' needs 'frequency' (c_opt = I_d w, Den Hartog)",
                           "damping")
        else:
            _number(self.damping, "damping", positive=True)
        if self.model == "lumped":
            if self.frequency is None:
                raise _bad("a lumped damper needs 'frequency' (I_eqv depends on it)",
                           "frequency")
            if self.stiffness:
                raise _bad("a lumped damper has no fluid stiffness", "stiffness")

    def coefficient(self) -> tuple[float, str]:
        """The fluid damping, N*m*s/rad, with its source text."""
        if self.damping == "optimum":
            ir, w = self.ring_inertia, self.frequency
            c = damper_optimum_damping(ir, w)
            return c, f"Den Hartog optimum c = I_d w = {ir:.6g} x {w:.6g} = {c:.6g} N*m*s/rad"
        c = float(self.damping)
        return c, f"fluid damping {c:.6g} N*m*s/rad given"

    def parts(self):
        """The damper's stations and fluid spring (or its lumped inertia).

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        name, pre = self.name, _pre(self.source)
        ih, ir, w, attach = self.housing_inertia, self.ring_inertia, self.frequency, self.attach
        c, ctxt = self.coefficient()
        refs = (("attach", attach),)
        if self.model == "lumped":
            j = damper_equivalent_inertia(ih, ir, c, w)
            txt = (f"viscous damper lumped: I_eqv = I_d/(1+(I_d w/c)^2) + I_h = {ir:.6g}/(1+("
                   f"{ir:.6g} x {w:.6g}/{c:.6g})^2) + {ih:.6g} (seed 002 eq. 6, ERRATA); "
                   f"{ctxt}")
            if attach is not None:
                return Expansion(lumps=((attach, j, f"damper {name!r}: {txt}"),), refs=refs)
            return Expansion(inertias=(Inertia(name, j, source=pre + txt),), refs=refs)
        housing = attach if attach is not None else name
        ring = Inertia(f"{name}.ring", ir, source=pre + "viscous damper ring (seismic mass)")
        if attach is None:
            inertias = (Inertia(name, ih, source=pre + "viscous damper housing"), ring)
            lumps = ()
        else:
            inertias = (ring,)
            lumps = ((attach, ih, f"housing of damper {name!r}"),)
        fluid = Shaft(f"{name}[fluid]", housing, ring.name, self.stiffness, c,
                      source=pre + ctxt)
        return Expansion(inertias, (fluid,), lumps, after=attach, refs=refs)


@dataclass(frozen=True)
class MotorRotor:
    """A motor or generator rotor core as ``masses`` stations (the ``[[rotor]]`` table).

    Stations ``NAME.1 ... NAME.n`` share the core inertia; springs ``NAME[i-j]`` join
    neighbouring slice centres (:func:`rotor_masses`).

    Parameters
    ----------
    name : str
        Prefix of the generated parts.
    inertia : float
        Core inertia, kg*m^2 (> 0).
    masses : int
        Number of stations (>= 1).
    core_length : float
        m.
    shaft_diameter : float
        Base shaft diameter, m.
    material : torsion.model.geometry.Material
        Its shear modulus.
    inner_diameter : float, optional
        Base shaft bore, m.
    stiffening : float, optional
        Factor on the base-shaft stiffness within the core (default 1).
    equivalent_diameter : float, optional
        Instead of ``stiffening``: ``(De^4 - d^4) / (D^4 - d^4)``, m.
    source : str, optional
        A note prefixed to the parts' sources.
    """

    name: str
    inertia: float
    masses: int
    core_length: float
    shaft_diameter: float
    material: object
    inner_diameter: float = 0.0
    stiffening: float | None = None
    equivalent_diameter: float | None = None
    source: str | None = None

    table = "rotor"

    @located("rotor")
    def __post_init__(self):
        _name(self.name, "rotor")
        if isinstance(self.masses, bool) or not isinstance(self.masses, int) or self.masses < 1:
            raise _bad(f"must be a whole number >= 1, got {self.masses!r}", "masses")
        for key in ("inertia", "core_length", "shaft_diameter"):
            _number(getattr(self, key), key, positive=True)
        _number(self.inner_diameter, "inner_diameter")
        _number(self.stiffening, "stiffening", positive=True, optional=True)
        _number(self.equivalent_diameter, "equivalent_diameter", positive=True,
                optional=True)
        if self.inner_diameter >= self.shaft_diameter:
            raise _bad("must be smaller than 'shaft_diameter'", "inner_diameter")
        if self.stiffening is not None and self.equivalent_diameter is not None:
            raise _bad("give 'stiffening' or 'equivalent_diameter', not both",
                       "equivalent_diameter")

    def parts(self):
        """The core's stations and springs.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        name, J, n, Lc = self.name, self.inertia, self.masses, self.core_length
        D, d, De, mat = self.shaft_diameter, self.inner_diameter, self.equivalent_diameter, \
            self.material
        if De is not None:
            f = (De**4 - d**4) / (D**4 - d**4)
            ftxt = f"equivalent diameter {De:g} m: factor (De^4-d^4)/(D^4-d^4) = {f:.4g}"
        else:
            f = 1.0 if self.stiffening is None else self.stiffening
            ftxt = f"stiffening factor {f:g}"
        GJ = mat.shear_modulus * math.pi * (D**4 - d**4) / 32.0
        js, ks = rotor_masses(J, n, Lc, GJ, f)
        pre = _pre(self.source)
        inertias = tuple(Inertia(f"{name}.{i + 1}", j, source=pre + f"rotor core slice "
                                 f"{i + 1} of {n} ({J:.6g} kg*m^2 / {n})")
                         for i, j in enumerate(js))
        shafts = tuple(Shaft(f"{name}[{i + 1}-{i + 2}]", f"{name}.{i + 1}", f"{name}.{i + 2}",
                             k, source=pre + f"rotor core between slice centres, L={Lc / n:g} m"
                             f", base shaft D={D:g} m, {mat.describe()}, {ftxt} "
                             "(seed 002 section 5)") for i, k in enumerate(ks))
        return Expansion(inertias, shafts)


#: The component classes by their model-file table.
