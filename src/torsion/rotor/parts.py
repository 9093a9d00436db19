"""Parts of a lateral rotor model: disks, beams and bearings (issue 14).

A rotor is a set of named stations (the disks, a disk of zero mass being a plain node
such as a bearing position), joined by beams along the axis, and held by bearings to
ground (optionally through a housing mass).  All values in SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import ModelError

#: Poisson's ratio assumed to get E = 2 G (1 + nu) for a beam of a named material.
POISSON = 0.3


def _bad(who: str, key: str, message: str, kind=None, index=None) -> ModelError:
    """A ModelError about ``key`` of a part (``kind``, ``index``: which table of a rotor)."""
    exc = ModelError(f"{who}, key {key!r}: {message}")
    exc.key, exc.bare, exc.part_kind, exc.part_index = key, message, kind, index
    return exc


def _positive(value, who: str, key: str, allow_zero: bool = True) -> float:
    x = float(value)
    if not math.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise _bad(who, key, f"must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
    return x


@dataclass(frozen=True)
class Disk:
    """A rigid disk on the shaft, and a station of the rotor.

    Parameters
    ----------
    name : str
        Station name.
    mass : float
        Mass in kg (0 makes a plain node, e.g. a bearing position).
    polar_inertia : float
        Polar moment of inertia about the mass centre, kg m^2 (gyroscopic terms).
    transverse_inertia : float
        Diametral (transverse) moment of inertia, kg m^2.
    unbalance : tuple of float or None
        Static unbalance ``(e, m)``: eccentricity in m and its mass in kg (the mass
        centre lies ``e m / mass`` from the geometric centre; used by the unbalance
        response and the coupled transients, :mod:`torsion.rotor.coupled`, not by the
        modes).
    skew : tuple of float or None
        Dynamic unbalance ``(gamma, angle)``: skew angle and its phase, rad (coupled
        transients).
    unbalance_phase : float, optional
        Angle, rad, by which the static unbalance's mass centre leads the rotor's
        angle-0 mark (the skew's ``angle`` convention); 0: at the mark. Needs an
        ``unbalance``.
    """

    name: str
    mass: float = 0.0
    polar_inertia: float = 0.0
    transverse_inertia: float = 0.0
    unbalance: tuple | None = None
    skew: tuple | None = None
    unbalance_phase: float = 0.0

    def __post_init__(self):
        for k in ("mass", "polar_inertia", "transverse_inertia"):
            object.__setattr__(self, k, _positive(getattr(self, k), f"disk {self.name!r}", k))
        p = float(self.unbalance_phase)
        if not math.isfinite(p):
            raise _bad(f"disk {self.name!r}", "unbalance_phase",
                       f"must be a finite angle, got {self.unbalance_phase!r}")
        if p and self.unbalance is None:
            raise _bad(f"disk {self.name!r}", "unbalance_phase",
                       "needs an 'unbalance' (it is that unbalance's angle)")
        object.__setattr__(self, "unbalance_phase", p)


@dataclass(frozen=True)
class Beam:
    """A uniform circular (or tubular) shaft segment between two stations.

    Parameters
    ----------
    from_ : str
        Station at the start (key ``from``).
    to : str
        Station at the end.
    diameter : float
        Outer diameter, m.
    length : float
        Length, m.
    youngs_modulus : float
        Young's modulus E, Pa.
    shear_modulus : float
        Shear modulus G, Pa.
    density : float
        Density, kg/m^3.
    inner_diameter : float, optional
        Bore diameter, m (0: solid).
    elements : int, optional
        Number of Timoshenko finite elements.
    cubic_stiffness : float, optional
        Progressive lateral stiffness coefficient, N/m^3: a force ``k3 |d|^2 d`` on the
        relative deflection of the end stations in the coupled transients
        (:mod:`torsion.rotor.coupled`), not in the linear modes.
    name : str, optional
        Name of the beam.
    """

    from_: str
    to: str
    diameter: float
    length: float
    youngs_modulus: float
    shear_modulus: float
    density: float
    inner_diameter: float = 0.0
    elements: int = 4
    cubic_stiffness: float = 0.0
    name: str = ""

    def __post_init__(self):
        w = f"beam {self.name or self.from_ + '-' + self.to!r}"
        for k in ("diameter", "length", "youngs_modulus", "shear_modulus", "density"):
            object.__setattr__(self, k, _positive(getattr(self, k), w, k, False))
        _positive(self.inner_diameter, w, "inner_diameter")
        if self.inner_diameter >= self.diameter:
            raise _bad(w, "inner_diameter", "must be smaller than 'diameter'")
        if int(self.elements) != self.elements or self.elements < 1:
            raise _bad(w, "elements", "must be a whole number >= 1")
        _positive(self.cubic_stiffness, w, "cubic_stiffness")

    @classmethod
    def build(cls, from_: str, to: str, diameter: float, length: float, *,
              material: str | None = None, youngs_modulus: float | None = None,
              shear_modulus: float | None = None, density: float | None = None,
              **kw) -> Beam:
        """A beam of a named material, or of its own E, G and density.

        Parameters
        ----------
        from_, to, diameter, length
            As for :class:`Beam`.
        material : str, optional
            A tabulated material (:func:`torsion.model.sections.material`): its G and
            density, and E = 2 G (1 + :data:`POISSON`) unless ``youngs_modulus`` is given.
        youngs_modulus, shear_modulus, density : float, optional
            Without ``material``: all three are needed.
        **kw
            The other fields of :class:`Beam`.
        """
        w = f"beam {kw.get('name') or from_ + '-' + to!r}"
        if material is not None:
            from ..model.sections import material as tabulated

            for k, v in (("shear_modulus", shear_modulus), ("density", density)):
                if v is not None:
                    raise _bad(w, k, f"give 'material' or '{k}', not both")
            try:
                m = tabulated(material)
            except ModelError as exc:
                raise _bad(w, "material", str(exc)) from None
            shear_modulus, density = m.shear_modulus, m.density
            if youngs_modulus is None:
                youngs_modulus = 2 * shear_modulus * (1 + POISSON)
        for k, v in (("youngs_modulus", youngs_modulus), ("shear_modulus", shear_modulus),
                     ("density", density)):
            if v is None:
                raise _bad(w, k, f"needs '{k}' (or 'material')")
        return cls(from_, to, diameter, length, youngs_modulus, shear_modulus, density, **kw)

    @property
    def area(self) -> float:
        """Cross-section area, m^2."""
        return math.pi / 4 * (self.diameter ** 2 - self.inner_diameter ** 2)

    @property
    def second_moment(self) -> float:
        """Second moment of area I about a diameter, m^4."""
        return math.pi / 64 * (self.diameter ** 4 - self.inner_diameter ** 4)

    @property
    def torsional_stiffness(self) -> float:
        """Torsional stiffness G J / L, N m/rad (J = 2 I)."""
        return self.shear_modulus * 2 * self.second_moment / self.length

    @property
    def shear_coefficient(self) -> float:
        """Timoshenko shear coefficient of a (hollow) circle (Cowper 1966)."""
        nu = self.youngs_modulus / (2 * self.shear_modulus) - 1
        m2 = (self.inner_diameter / self.diameter) ** 2
        return (6 * (1 + nu) * (1 + m2) ** 2
                / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2))


@dataclass(frozen=True)
class Bearing:
    """A bearing: springs and dampers from a station to ground or to a housing mass.

    Parameters
    ----------
    at : str
        Station the bearing holds.
    kxx, kyy : float
        Stiffness in x and y, N/m.
    cxx, cyy : float, optional
        Viscous damping in x and y, N s/m.
    housing_mass : float, optional
        Housing (pedestal) mass, kg; 0: the bearing acts on ground.
    housing_stiffness : float, optional
        Support stiffness of the housing to ground, N/m (both directions).
    housing_damping : float, optional
        Support damping of the housing to ground, N s/m.
    angular_damping : tuple of float, optional
        Angular damping about x and y, N m s/rad (seed 004's b_psi, b_theta).
    """

    at: str
    kxx: float
    kyy: float
    cxx: float = 0.0
    cyy: float = 0.0
    housing_mass: float = 0.0
    housing_stiffness: float = 0.0
    housing_damping: float = 0.0
    angular_damping: tuple = field(default=(0.0, 0.0))

    def __post_init__(self):
        w = f"bearing at {self.at!r}"
        for k in ("kxx", "kyy", "cxx", "cyy", "housing_mass", "housing_stiffness",
                  "housing_damping"):
            object.__setattr__(self, k, _positive(getattr(self, k), w, k))
        if self.housing_mass > 0 and self.housing_stiffness <= 0:
            raise _bad(w, "mass", "a housing 'mass' needs 'housing_stiffness' > 0")

    @classmethod
    def build(cls, at: str, *, stiffness: float | None = None, kxx: float | None = None,
              kyy: float | None = None, damping: float | None = None,
              cxx: float | None = None, cyy: float | None = None, **kw) -> Bearing:
        """A bearing of one ``stiffness`` (and ``damping``) for both axes, or of its own
        ``kxx``, ``kyy`` (``cxx``, ``cyy``).

        Parameters
        ----------
        at : str
            Station the bearing holds.
        stiffness, damping : float, optional
            The value of both axes (instead of ``kxx``/``kyy``, ``cxx``/``cyy``).
        kxx, kyy, cxx, cyy : float, optional
            Each axis's own (both stiffnesses needed without ``stiffness``; damping
            default 0).
        **kw
            The housing and angular damping of :class:`Bearing`.
        """
        w = f"bearing at {at!r}"
        for one, x, y, vx, vy in (("stiffness", "kxx", "kyy", kxx, kyy),
                                  ("damping", "cxx", "cyy", cxx, cyy)):
            v = stiffness if one == "stiffness" else damping
            if v is not None and (vx is not None or vy is not None):
                raise _bad(w, one, f"give '{one}' or '{x}'/'{y}', not both")
        if stiffness is None and (kxx is None or kyy is None):
            raise _bad(w, "stiffness", "needs 'stiffness' (or 'kxx' and 'kyy')")
        c = 0.0 if damping is None else damping
        return cls(at, kxx if stiffness is None else stiffness,
                   kyy if stiffness is None else stiffness,
                   c if cxx is None else cxx, c if cyy is None else cyy, **kw)


@dataclass(frozen=True)
class LateralRotor:
    """A lateral rotor model: disks (stations), beams and bearings.

    Parameters
    ----------
    disks : tuple of Disk
        The stations.
    beams : tuple of Beam
        The shaft segments, each between two stations.
    bearings : tuple of Bearing
        The supports.
    """

    disks: tuple
    beams: tuple
    bearings: tuple = ()

    def __post_init__(self):
        """Check the names: disks unique, beams and bearings on disks, one chain (an
        error names the part's table, its index and key, for a file reader)."""
        known: set = set()
        for i, d in enumerate(self.disks):
            if d.name in known:
                raise _bad(f"disk {d.name!r}", "name", f"a second [[disk]] named {d.name!r}",
                           "disk", i)
            known.add(d.name)
        starts, ends = set(), set()
        chain = "; the lateral model is one chain, from -> to along +z"
        for i, b in enumerate(self.beams):
            w = f"beam {b.name or b.from_ + '-' + b.to!r}"
            for key, s in (("from", b.from_), ("to", b.to)):
                if s not in known:
                    raise _bad(w, key, f"no [[disk]] named {s!r}", "beam", i)
            if b.from_ in starts:
                raise _bad(w, "from", f"station {b.from_!r} starts two beams{chain}", "beam", i)
            if b.to in ends:
                raise _bad(w, "to", f"station {b.to!r} ends two beams{chain}", "beam", i)
            starts.add(b.from_)
            ends.add(b.to)
        for i, b in enumerate(self.bearings):
            if b.at not in known:
                raise _bad(f"bearing at {b.at!r}", "at", f"no [[disk]] named {b.at!r}",
                           "bearing", i)


def lateral_rotor(model) -> LateralRotor | None:
    """The model's lateral rotor with the rings of its broadband dampers on their hubs.

    A ``[[broadband_damper]]`` attached to a ``[[disk]]`` (its hub) has rings that
    move laterally and tilt with the hub and spin with it (seed 004 eq. 2): their
    masses, transverse inertias and polar inertias, and the damper's ``hub_inertia``,
    are added to the hub disk's, which
    is what the linear lateral analyses (modes, Campbell diagram, unbalance response)
    must see; the coupled transient carries the same masses
    (:func:`torsion.rotor.coupled.build_coupled`).

    Parameters
    ----------
    model : torsion.Model
        A model; its ``rotor`` may be None.

    Returns
    -------
    LateralRotor or None
        The rotor (unchanged if no damper is attached to a disk), or None.
    """
    from dataclasses import replace

    rotor = getattr(model, "rotor", None)
    if rotor is None:
        return None
    extra: dict = {}
    train = getattr(model, "train", None)
    for c in getattr(train, "components", ()) or ():
        if getattr(c, "table", "") == "broadband_damper":
            m, jt, jp = extra.get(c.attach, (0.0, 0.0, 0.0))
            extra[c.attach] = (m + sum(r.mass for r in c.rings),
                               jt + sum(r.transverse_inertia for r in c.rings),
                               jp + c.hub_inertia + sum(r.inertia for r in c.rings))
    if not extra:
        return rotor
    disks = tuple(replace(d, mass=d.mass + extra[d.name][0],
                          transverse_inertia=d.transverse_inertia + extra[d.name][1],
                          polar_inertia=d.polar_inertia + extra[d.name][2])
                  if d.name in extra else d for d in rotor.disks)
    return replace(rotor, disks=disks)
