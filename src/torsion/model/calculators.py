"""Component calculators: crank-throw stiffness, series springs, rigid-body and throw inertia.

Each function takes SI floats and returns SI floats together with a text saying where
the number came from (moved from :mod:`torsion.model.components`, which re-exports
them).  The formulas and checks against seed 002 are in ``docs/theory-geometry.md``.

The literature cited ([KW] Ker Wilson, [BICERA], [DH] Den Hartog, [S002] seed 002,
[API684]) is listed once, in :mod:`torsion.model.components`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ModelError


@dataclass(frozen=True)
class Value:
    """A computed number with where it came from.

    Attributes
    ----------
    value : float
        SI value.
    source : str
        The formula and inputs.
    """

    value: float
    source: str


def _pos(name: str, v: float, zero_ok: bool = False) -> None:
    ok = v >= 0 if zero_ok else v > 0
    if not (isinstance(v, int | float) and math.isfinite(v) and ok):
        need = "non-negative" if zero_ok else "positive"
        raise ModelError(f"{name} must be {need}, got {v!r}")


# ============================================================ crank-throw stiffness
@dataclass(frozen=True)
class CrankThrow:
    """Dimensions of one crank throw, journal centre to journal centre (SI).

    Parameters
    ----------
    journal_diameter, journal_length : float
        D_j and L_j (the whole journal length between the webs), m.
    pin_diameter, pin_length : float
        D_c and L_c (crankpin), m.
    web_thickness, web_width : float
        L_w (axial thickness of one web) and W (width of the web), m.
    radius : float
        R, the throw radius (half the stroke), m.
    shear_modulus : float
        G, Pa.
    journal_bore, pin_bore : float, optional
        d_j, d_c, m (default solid).
    """

    journal_diameter: float
    journal_length: float
    pin_diameter: float
    pin_length: float
    web_thickness: float
    web_width: float
    radius: float
    shear_modulus: float
    journal_bore: float = 0.0
    pin_bore: float = 0.0

    def __post_init__(self):
        for k in ("journal_diameter", "journal_length", "pin_diameter", "pin_length",
                  "web_thickness", "web_width", "radius", "shear_modulus"):
            _pos(k, getattr(self, k))
        _pos("journal_bore", self.journal_bore, zero_ok=True)
        _pos("pin_bore", self.pin_bore, zero_ok=True)
        if self.journal_bore >= self.journal_diameter:
            raise ModelError("journal_bore must be smaller than journal_diameter")
        if self.pin_bore >= self.pin_diameter:
            raise ModelError("pin_bore must be smaller than pin_diameter")

    def _terms(self):
        j4 = self.journal_diameter**4 - self.journal_bore**4
        c4 = self.pin_diameter**4 - self.pin_bore**4
        web = self.web_thickness * self.web_width**3
        return j4, c4, web

    def carter(self) -> float:
        """Carter's formula, N*m/rad.

        ``K = (pi G / 32) / [ (L_j + 0.8 L_w)/(D_j^4 - d_j^4) + 0.75 L_c/(D_c^4 - d_c^4)
        + 1.5 R/(L_w W^3) ]`` ([KW], [BICERA]; seed 002 eq. (1)).  For flexible webs
        with stiff journals and pins.
        """
        j4, c4, web = self._terms()
        s = ((self.journal_length + 0.8 * self.web_thickness) / j4
             + 0.75 * self.pin_length / c4 + 1.5 * self.radius / web)
        return math.pi * self.shear_modulus / (32.0 * s)

    def ker_wilson(self) -> float:
        """Ker Wilson's formula, N*m/rad.

        ``K = (pi G / 32) / [ (L_j + 0.4 D_j)/(D_j^4 - d_j^4) + (L_c + 0.4 D_c)/(D_c^4 -
        d_c^4) + (R - 0.2 (D_j + D_c))/(L_w W^3) ]`` ([KW]; seed 002 eq. (2), whose
        minus sign was lost in extraction).  For stiff webs with flexible journals and
        pins.
        """
        j4, c4, web = self._terms()
        Dj, Dc = self.journal_diameter, self.pin_diameter
        arm = self.radius - 0.2 * (Dj + Dc)
        if arm <= 0:
            raise ModelError(f"Ker Wilson's formula needs R > 0.2 (D_j + D_c) (web arm "
                             f"{arm:g} m): the journal and pin overlap, use Carter's")
        s = ((self.journal_length + 0.4 * Dj) / j4 + (self.pin_length + 0.4 * Dc) / c4
             + arm / web)
        return math.pi * self.shear_modulus / (32.0 * s)

    def stiffness(self, formula: str = "mean") -> Value:
        """Throw stiffness by ``"carter"``, ``"ker_wilson"`` or their ``"mean"``.

        Parameters
        ----------
        formula : str
            Which formula; Ker Wilson recommends the mean of the two ([KW], seed 002).

        Returns
        -------
        Value
            N*m/rad with its source text.
        """
        kc, kw = self.carter(), self.ker_wilson()
        dims = (f"Dj={self.journal_diameter:g} Lj={self.journal_length:g} "
                f"Dc={self.pin_diameter:g} Lc={self.pin_length:g} Lw={self.web_thickness:g} "
                f"W={self.web_width:g} R={self.radius:g} m, G={self.shear_modulus / 1e9:.4g} GPa")
        if formula == "carter":
            return Value(kc, f"Carter crank-throw formula ({dims})")
        if formula == "ker_wilson":
            return Value(kw, f"Ker Wilson crank-throw formula ({dims})")
        if formula == "mean":
            return Value(0.5 * (kc + kw), f"mean of Carter {kc:.6g} and Ker Wilson {kw:.6g} "
                         f"N*m/rad crank-throw formulas ({dims})")
        raise ModelError(f"unknown crank-throw formula {formula!r}; use 'carter', "
                         "'ker_wilson' or 'mean'")


def series(*stiffness: float) -> float:
    """Springs in series: ``1 / sum(1/k_i)``, N*m/rad (a zero gives zero).

    Parameters
    ----------
    *stiffness : float
        The stiffnesses, N*m/rad.

    Returns
    -------
    float
        N*m/rad.
    """
    if any(k == 0 for k in stiffness):
        return 0.0
    return 1.0 / sum(1.0 / k for k in stiffness)


def stub_to_first_throw(straight: float, throw: float) -> float:
    """Stiffness from a stub shaft end to the centre line of the first throw, N*m/rad.

    The straight stub in series with *twice* the throw stiffness (half a throw, journal
    centre to throw centre), seed 002 section 2.1 after Ker Wilson [KW].

    Parameters
    ----------
    straight : float
        Stiffness of the straight stub shaft (including any one-third hub
        penetration), N*m/rad.
    throw : float
        Stiffness of one throw (journal centre to journal centre), N*m/rad.

    Returns
    -------
    float
        N*m/rad.
    """
    return series(straight, 2.0 * throw)


def hub_penetration(hub_length: float) -> float:
    """Effective free shaft length inside a shrink-fitted hub: one third of it, m.

    API RP 684 [API684] and seed 002 ("the 1/3 rule"): a shaft is taken to twist
    freely for one third of the engaged length of an interference-fit hub (coupling
    hub, flywheel), so that length is added to the shaft at the hub's diameter.

    Parameters
    ----------
    hub_length : float
        Engaged length of the hub, m.

    Returns
    -------
    float
        The length added to the shaft, m.
    """
    _pos("hub length", hub_length, zero_ok=True)
    return hub_length / 3.0


# ============================================================== rigid-body inertias
def disc_inertia(mass: float, diameter: float) -> float:
    """Solid disc or cylinder about its axis: ``m D^2 / 8``, kg*m^2.

    Parameters
    ----------
    mass : float
        kg.
    diameter : float
        m.
    """
    return mass * diameter**2 / 8.0


def ring_inertia(mass: float, diameter: float, inner_diameter: float) -> float:
    """Thick ring (hollow cylinder) about its axis: ``m (D^2 + d^2) / 8``, kg*m^2.

    Parameters
    ----------
    mass : float
        kg.
    diameter, inner_diameter : float
        Outer and inner diameter, m.
    """
    return mass * (diameter**2 + inner_diameter**2) / 8.0


def block_inertia(mass: float, width: float, height: float) -> float:
    """Rectangular prism about its centroidal axis along the shaft: ``m (a^2 + b^2)/12``.

    ``width`` and ``height`` are the two sides in the plane normal to the shaft, m;
    the thickness along the shaft does not enter.  kg*m^2.

    Parameters
    ----------
    mass : float
        kg.
    width, height : float
        m.
    """
    return mass * (width**2 + height**2) / 12.0


def parallel_axis(inertia_centroid: float, mass: float, offset: float) -> float:
    """Parallel-axis theorem ``I = I_G + m e^2``, kg*m^2.

    Parameters
    ----------
    inertia_centroid : float
        ``I_G`` about the body's own axis parallel to the shaft, kg*m^2.
    mass : float
        kg.
    offset : float
        ``e``, distance of the centroid from the shaft axis, m.
    """
    return inertia_centroid + mass * offset**2


#: The dimensions each body shape needs.
BODY_SHAPES: dict[str, tuple[str, ...]] = {
    "disc": ("diameter", "length"), "cylinder": ("diameter", "length"),
    "ring": ("diameter", "inner_diameter", "length"),
    "block": ("width", "height", "thickness"), "web": ("width", "height", "thickness"),
    "point": ()}


def _key_error(message: str, key: str) -> ModelError:
    exc = ModelError(message)
    exc.key = key
    return exc


@dataclass(frozen=True)
class Body:
    """A homogeneous rigid body for inertia sums.

    Parameters
    ----------
    shape : str
        ``"disc"`` / ``"cylinder"`` (solid, diameter and length), ``"ring"`` (hollow
        cylinder: diameter, inner_diameter, length), ``"block"`` / ``"web"``
        (rectangular prism: width, height, thickness along the shaft), or ``"point"``
        (a concentrated mass at ``offset``).
    density : float or None
        kg/m^3 (needed unless ``mass`` is given).
    mass : float or None
        kg; if given it overrides density * volume.
    diameter, inner_diameter, length, width, height, thickness : float
        Dimensions, m.
    offset : float
        Distance of the centroid from the shaft axis, m (parallel-axis theorem).
    count : int
        Number of identical bodies (e.g. spider arms).
    """

    shape: str
    density: float | None = None
    mass: float | None = None
    diameter: float = 0.0
    inner_diameter: float = 0.0
    length: float = 0.0
    width: float = 0.0
    height: float = 0.0
    thickness: float = 0.0
    offset: float = 0.0
    count: int = 1

    def __post_init__(self):
        need = BODY_SHAPES.get(self.shape)
        if need is None:
            raise _key_error(f"expected one of {', '.join(map(repr, BODY_SHAPES))}, got "
                             f"{self.shape!r}", "shape")
        for key in ("diameter", "inner_diameter", "length", "width", "height", "thickness"):
            v = getattr(self, key)
            if key not in need and v:
                raise _key_error(f"is not used by shape {self.shape!r} (it needs "
                                 f"{', '.join(need) or 'mass and offset'})", key)
            if key in need and not v > 0 and not (
                    self.mass is not None and key in ("length", "thickness") and v == 0):
                raise _key_error(f"must be given, > 0, for a {self.shape!r} (it needs "
                                 f"{', '.join(need)})", key)
        if self.shape == "point" and self.mass is None:
            raise _key_error("a point mass needs 'mass'", "mass")
        if self.shape == "ring" and self.inner_diameter >= self.diameter:
            raise _key_error("must be smaller than 'diameter'", "inner_diameter")

    def volume(self) -> float:
        """m^3."""
        if self.shape in ("disc", "cylinder"):
            return math.pi * self.diameter**2 / 4.0 * self.length
        if self.shape == "ring":
            return math.pi * (self.diameter**2 - self.inner_diameter**2) / 4.0 * self.length
        if self.shape in ("block", "web"):
            return self.width * self.height * self.thickness
        return 0.0

    def body_mass(self) -> float:
        """Mass of one body, kg."""
        if self.mass is not None:
            return self.mass
        if self.density is None:
            raise ModelError(f"{self.shape}: give 'mass' or a density/material")
        return self.density * self.volume()

    def inertia(self) -> Value:
        """Inertia about the shaft axis of ``count`` bodies, kg*m^2, with a source text."""
        m = self.body_mass()
        if self.shape in ("disc", "cylinder"):
            ig = disc_inertia(m, self.diameter)
            geo = f"D={self.diameter:g} m"
        elif self.shape == "ring":
            ig = ring_inertia(m, self.diameter, self.inner_diameter)
            geo = f"D={self.diameter:g} m, d={self.inner_diameter:g} m"
        elif self.shape in ("block", "web"):
            ig = block_inertia(m, self.width, self.height)
            geo = f"{self.width:g} x {self.height:g} m"
        else:  # a point
            ig = 0.0
            geo = "point mass"
        i = self.count * parallel_axis(ig, m, self.offset)
        txt = f"{self.count} x " if self.count != 1 else ""
        txt += f"{self.shape} {geo}, m={m:.6g} kg"
        if self.offset:
            txt += f", offset {self.offset:g} m (parallel axis)"
        return Value(i, txt)


# ============================================================ equivalent throw inertia
def throw_inertia(crank_inertia: float, radius: float, rod_mass: float = 0.0,
                  reciprocating_mass: float = 0.0, rod_rotating_fraction: float | None = None,
                  rod_rotating_mass: float | None = None) -> Value:
    """Equivalent inertia of one crank throw with its running gear, kg*m^2.

    ``I_eqv = I_crank + m_rot R^2 + (m_recip / 2) R^2`` with ``m_rot`` the rotating
    (big-end) share of the connecting rod and ``m_recip`` the reciprocating mass (rod
    small end, crosshead, piston and rod, nut ...).  If the rod's split is unknown two
    thirds of it rotate and one third reciprocates.  Seed 002 eq. (3) and Table 1,
    after Ker Wilson [KW].

    Parameters
    ----------
    crank_inertia : float
        Rotating inertia of the crank throw itself (webs, pin, journal share), kg*m^2.
    radius : float
        Throw radius R, m.
    rod_mass : float, optional
        Whole connecting-rod mass, kg.
    reciprocating_mass : float, optional
        Reciprocating mass *other than* the rod's small-end share, kg.
    rod_rotating_fraction : float, optional
        Rotating share of the rod (default 2/3).
    rod_rotating_mass : float, optional
        Rotating rod mass, kg (instead of the fraction).

    Returns
    -------
    Value
    """
    _pos("radius", radius)
    if rod_rotating_mass is not None and rod_rotating_fraction is not None:
        raise ModelError("give rod_rotating_mass or rod_rotating_fraction, not both")
    if rod_rotating_mass is None:
        f = 2.0 / 3.0 if rod_rotating_fraction is None else rod_rotating_fraction
        if not 0.0 <= f <= 1.0:
            raise ModelError(f"rod_rotating_fraction must be within 0..1, got {f:g}")
        m_rot = f * rod_mass
        how = "2/3 of rod (default)" if rod_rotating_fraction is None else f"{f:g} of rod"
    else:
        m_rot = rod_rotating_mass
        how = "given"
        if m_rot > rod_mass:
            raise ModelError("rod_rotating_mass exceeds rod_mass")
    m_rec = reciprocating_mass + (rod_mass - m_rot)
    r2 = radius**2
    total = crank_inertia + m_rot * r2 + 0.5 * m_rec * r2
    src = (f"crank throw {crank_inertia:.6g} + rod rotating {m_rot:.6g} kg ({how}) x R^2 + "
           f"1/2 x reciprocating {m_rec:.6g} kg x R^2, R={radius:g} m (seed 002 eq. 3)")
    return Value(total, src)
