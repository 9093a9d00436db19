"""Parts of a lateral rotor model: disks, beams and bearings (issue 14).

A rotor is a set of named stations (the disks, a disk of zero mass being a plain node
such as a bearing position), joined by beams along the axis, and held by bearings to
ground (optionally through a housing mass).  All values in SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import ModelError


def _positive(value, what: str, allow_zero: bool = True) -> float:
    x = float(value)
    if not math.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise ModelError(f"{what} must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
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
        centre lies ``e m / mass`` from the geometric centre; used by the coupled
        transients, :mod:`torsion.rotor.coupled`, not by the modes).
    skew : tuple of float or None
        Dynamic unbalance ``(gamma, angle)``: skew angle and its phase, rad (coupled
        transients).
    """

    name: str
    mass: float = 0.0
    polar_inertia: float = 0.0
    transverse_inertia: float = 0.0
    unbalance: tuple | None = None
    skew: tuple | None = None

    def __post_init__(self):
        for k in ("mass", "polar_inertia", "transverse_inertia"):
            object.__setattr__(self, k, _positive(getattr(self, k), f"disk {self.name!r}: {k}"))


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
            object.__setattr__(self, k, _positive(getattr(self, k), f"{w}: {k}", False))
        _positive(self.inner_diameter, f"{w}: inner_diameter")
        if self.inner_diameter >= self.diameter:
            raise ModelError(f"{w}: inner_diameter must be smaller than diameter")
        if int(self.elements) != self.elements or self.elements < 1:
            raise ModelError(f"{w}: elements must be a whole number >= 1")
        _positive(self.cubic_stiffness, f"{w}: cubic_stiffness")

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
        for k in ("kxx", "kyy", "cxx", "cyy", "housing_mass", "housing_stiffness",
                  "housing_damping"):
            object.__setattr__(self, k, _positive(getattr(self, k), f"bearing at "
                                                  f"{self.at!r}: {k}"))
        if self.housing_mass > 0 and self.housing_stiffness <= 0:
            raise ModelError(f"bearing at {self.at!r}: a housing mass needs "
                             "housing_stiffness > 0")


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
        names = [d.name for d in self.disks]
        if len(set(names)) != len(names):
            raise ModelError("two [[disk]] tables have the same name")
        known = set(names)
        for b in self.beams:
            for s in (b.from_, b.to):
                if s not in known:
                    raise ModelError(f"beam {b.from_}-{b.to}: no disk named {s!r}")
        for b in self.bearings:
            if b.at not in known:
                raise ModelError(f"bearing at {b.at!r}: no disk of that name")
