"""Component calculators: crank throws, rigid bodies, motor rotors, viscous dampers, couplings.

Each function takes SI floats and returns SI floats together with a text saying where
the number came from, so that ``torsion mass-elastic`` can show it.  The formulas,
their sources and the checks against seed 002 are in ``docs/theory-geometry.md``.

References
----------
.. [KW] W. Ker Wilson, *Practical Solution of Torsional Vibration Problems*, vol. 1,
   3rd ed., Chapman & Hall 1956 (crankshaft stiffness: Carter's formula and Ker
   Wilson's own; equivalent inertia of a crank throw).
.. [BICERA] A. J. Nestorides (ed.), *A Handbook on Torsional Vibration*, B.I.C.E.R.A.,
   Cambridge University Press 1958.
.. [DH] J. P. Den Hartog, *Mechanical Vibrations*, 4th ed., McGraw-Hill 1956, section
   on the untuned viscous (Lanchester/Houdaille) damper: optimum damping.
.. [S002] Seed 002 (torsional vibration guidelines for reciprocating machinery):
   eqs. (1)-(7), Figure 2, Table 1; sections on couplings and motor models.
.. [API684] API RP 684, *Rotordynamic Tutorial*, 2nd ed. 2005, torsional section
   (one-third penetration of a shaft into a shrink-fitted hub; dynamic magnifier).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ModelError, located  # noqa: F401  (located: re-exported)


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
            if self.inner_diameter >= self.diameter:
                raise ModelError("ring: inner_diameter must be smaller than diameter")
            ig = ring_inertia(m, self.diameter, self.inner_diameter)
            geo = f"D={self.diameter:g} m, d={self.inner_diameter:g} m"
        elif self.shape in ("block", "web"):
            ig = block_inertia(m, self.width, self.height)
            geo = f"{self.width:g} x {self.height:g} m"
        elif self.shape == "point":
            ig = 0.0
            geo = "point mass"
        else:
            raise ModelError(f"unknown shape {self.shape!r}; use disc, cylinder, ring, "
                             "block, web or point")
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


# ================================================================== viscous damper
def damper_optimum_damping(ring_inertia: float, omega: float) -> float:
    """Den Hartog's optimum for an untuned viscous damper: ``c_opt = I_d w``, N*m*s/rad.

    [DH]; seed 002 eq. (5) as corrected in ERRATA (``c_opt = I_d * w``).

    Parameters
    ----------
    ring_inertia : float
        Inertia of the seismic ring (flywheel) I_d, kg*m^2.
    omega : float
        The frequency the damper is tuned for, rad/s.

    Returns
    -------
    float
    """
    _pos("ring inertia", ring_inertia)
    _pos("frequency", omega)
    return ring_inertia * omega


def damper_equivalent_inertia(housing_inertia: float, ring_inertia: float,
                              damping: float, omega: float) -> float:
    """Lumped inertia of a viscous damper at frequency ``w``, kg*m^2.

    ``I_eqv = I_d / (1 + (I_d w / c)^2) + I_h``; with ``c = c_opt = I_d w`` this is
    ``I_d / 2 + I_h`` (seed 002 eqs. (6), (7) as corrected in ERRATA).  It is the real
    part of the dynamic inertia ``I_h + I_d c / (c + j w I_d)`` of the ring driven
    through the fluid (the imaginary part is the damping).

    Parameters
    ----------
    housing_inertia, ring_inertia : float
        I_h and I_d, kg*m^2.
    damping : float
        Fluid damping c, N*m*s/rad.
    omega : float
        Frequency, rad/s.

    Returns
    -------
    float
        kg*m^2.
    """
    _pos("ring inertia", ring_inertia)
    _pos("housing inertia", housing_inertia, zero_ok=True)
    _pos("damping", damping)
    _pos("frequency", omega)
    return ring_inertia / (1.0 + (ring_inertia * omega / damping) ** 2) + housing_inertia


# ======================================================================= couplings
def coupling_damping(stiffness: float, *, relative_damping: float | None = None,
                     dynamic_magnifier: float | None = None,
                     omega: float | None = None) -> Value:
    """Viscous damping coefficient of a coupling from catalogue data, N*m*s/rad.

    Catalogues give the damping as the relative damping ``psi`` (damping energy per
    cycle over the elastic energy at peak, DIN 740-2 / Vulkan / Geislinger use) or as
    the dynamic magnifier ``M``.  For a Kelvin-Voigt element ``k + j w c`` the loss
    factor is ``eta = w c / k``, and ``psi = 2 pi eta``, ``M = 1 / eta``, so
    ``psi = 2 pi / M`` and ``c = k / (M w) = psi k / (2 pi w)``, exact at the stated
    frequency ``w`` (hysteretic damping is frequency-independent, a viscous model only
    matches it at one frequency: choose the resonance of interest).

    Parameters
    ----------
    stiffness : float
        Dynamic torsional stiffness, N*m/rad.
    relative_damping : float, optional
        psi (dimensionless).
    dynamic_magnifier : float, optional
        M (dimensionless, > 0).
    omega : float
        The frequency the equivalence holds at, rad/s.

    Returns
    -------
    Value
    """
    if (relative_damping is None) == (dynamic_magnifier is None):
        raise ModelError("give exactly one of relative_damping (psi) and "
                         "dynamic_magnifier (M)")
    if omega is None:
        raise ModelError("a coupling's psi or M needs the frequency it applies at")
    _pos("frequency", omega)
    if dynamic_magnifier is not None:
        _pos("dynamic_magnifier", dynamic_magnifier)
        c = stiffness / (dynamic_magnifier * omega)
        psi = 2 * math.pi / dynamic_magnifier
        return Value(c, f"dynamic magnifier M={dynamic_magnifier:g}: c = k/(M w) at "
                        f"w={omega:.6g} rad/s (psi = 2 pi/M = {psi:.4g})")
    _pos("relative_damping", relative_damping)
    c = relative_damping * stiffness / (2.0 * math.pi * omega)
    return Value(c, f"relative damping psi={relative_damping:g}: c = psi k/(2 pi w) at "
                    f"w={omega:.6g} rad/s (M = 2 pi/psi = {2 * math.pi / relative_damping:.4g})")


def tolerance_band(nominal: float, minus: float, plus: float, use: str = "nominal") -> Value:
    """A catalogue stiffness with its tolerance band, N*m/rad.

    Parameters
    ----------
    nominal : float
        Catalogue stiffness, N*m/rad.
    minus, plus : float
        Tolerance below and above, percent (e.g. 15 and 15; seed 002 warns of up to
        35 % for rubber couplings).
    use : {"nominal", "min", "max"}
        Which end of the band the model uses (min/max studies).

    Returns
    -------
    Value
    """
    _pos("stiffness", nominal)
    if minus < 0 or plus < 0 or minus >= 100:
        raise ModelError("tolerance must be given as non-negative percentages (minus < 100)")
    lo, hi = nominal * (1 - minus / 100.0), nominal * (1 + plus / 100.0)
    k = {"nominal": nominal, "min": lo, "max": hi}.get(use)
    if k is None:
        raise ModelError(f"'use' must be 'nominal', 'min' or 'max', got {use!r}")
    return Value(k, f"coupling catalogue {nominal:.6g} N*m/rad -{minus:g}/+{plus:g} % "
                    f"(band {lo:.6g}..{hi:.6g}), using {use}")


# ===================================================================== motor rotor
def rotor_masses(inertia: float, masses: int, core_length: float, shaft_stiffness_per_length:
                 float, stiffening: float = 1.0) -> tuple[list[float], list[float]]:
    """Split a motor/generator core into ``masses`` equal slices with springs between.

    The core inertia is shared equally among ``masses`` stations at the centres of
    equal slices of the core; the springs between neighbouring slice centres have
    length ``core_length / masses`` and the base-shaft stiffness multiplied by the
    stiffening factor (webbed or spider cores: typically 1.1 to 1.4 over the base
    shaft, seed 002 section 5.1; keyed laminations about 1).

    Parameters
    ----------
    inertia : float
        Total core inertia, kg*m^2.
    masses : int
        Number of masses (>= 1).
    core_length : float
        m.
    shaft_stiffness_per_length : float
        ``G Jp`` of the base shaft, N*m^2/rad.
    stiffening : float, optional
        Factor (>= 1 usually) on the base-shaft stiffness within the core; an
        equivalent diameter D_eq gives ``(D_eq/D)^4``.

    Returns
    -------
    inertias : list of float
        kg*m^2 per mass.
    springs : list of float
        N*m/rad between consecutive masses.
    """
    if masses < 1:
        raise ModelError(f"'masses' must be at least 1, got {masses}")
    _pos("inertia", inertia)
    _pos("core_length", core_length)
    _pos("stiffening", stiffening)
    pitch = core_length / masses
    k = stiffening * shaft_stiffness_per_length / pitch
    return [inertia / masses] * masses, [k] * (masses - 1)


# ====================================================== components as model objects
# Each component below is what one component table of a model file says
# (docs/model-format.md, "Geometry and components"), in SI.  ``parts()`` yields the
# stations and springs it stands for (a :class:`torsion.model.topology.Expansion`);
# a Train given the component in ``components=`` expands it, keeps it, and a saved
# file writes the component back as its table.

def _bad(message: str, key: str | None = None) -> ModelError:
    """A ModelError about one field (``key``: the model-file key), for located messages."""
    exc = ModelError(message)
    exc.key = key
    return exc


def _name(value, what: str) -> None:
    if not isinstance(value, str) or not value.strip():
        raise _bad(f"{what}: 'name' must be a non-empty string, got {value!r}", "name")


def _number(value, key: str, *, positive: bool = False, optional: bool = False) -> None:
    if value is None and optional:
        return
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
            value):
        raise _bad(f"expected a finite number, got {value!r}", key)
    if positive and not value > 0:
        raise _bad(f"must be positive, got {value:g} (in SI)", key)
    if value < 0:
        raise _bad(f"must not be negative, got {value:g} (in SI)", key)


def _per_throw(value, key: str, n: int, optional: bool = False):
    """A value or one value per throw, as a float or a tuple of floats."""
    if value is None and optional:
        return None
    if isinstance(value, list | tuple):
        if len(value) != n:
            raise _bad(f"expected one value per throw ({n}), got {len(value)}", key)
        for v in value:
            _number(v, key)
        return tuple(float(v) for v in value)
    _number(value, key)
    return float(value)


def _each(value, n: int) -> list:
    return list(value) if isinstance(value, tuple) else [value] * n


def _pre(source: str | None) -> str:
    return (source + "; ") if source else ""


@dataclass(frozen=True)
class Stub:
    """A straight (or tapered) stub shaft from a crank's end throw to a station.

    Parameters
    ----------
    piece : torsion.model.geometry.Piece
        Length and diameters, m.
    hub_length : float, optional
        Engaged length of a shrink-fitted hub at its far end, m (one third of it is
        added to the stub, [API684]).
    """

    piece: object
    hub_length: float | None = None

    def __post_init__(self):
        _number(self.hub_length, "hub_length", positive=True, optional=True)

    def stiffness(self, mat) -> tuple[float, str]:
        """Stiffness of the stub in ``mat``, N*m/rad, with its description.

        Parameters
        ----------
        mat : torsion.model.geometry.Material
            The crank's material.
        """
        from .geometry import Piece, ShaftGeometry

        p = self.piece
        pieces = [p]
        txt = p.describe()
        if self.hub_length is not None:
            pieces.append(Piece(hub_penetration(self.hub_length), p.end_diameter,
                                p.end_diameter, p.end_inner_diameter, p.end_inner_diameter))
            txt += f" + 1/3 of {self.hub_length:g} m shrink-fit hub"
        return ShaftGeometry(tuple(pieces), mat).stiffness(), txt


def bodies_inertia(bodies) -> tuple[float, list[str]]:
    """Summed inertia of rigid bodies, kg*m^2, and one text per body.

    Parameters
    ----------
    bodies : sequence of Body
        The bodies.
    """
    total, texts = 0.0, []
    for b in bodies:
        v = b.inertia()
        total += v.value
        texts.append(f"{v.source}: {v.value:.6g} kg*m^2")
    return total, texts


@dataclass(frozen=True)
class Crank:
    """A crankshaft from its dimensions: ``throws`` stations joined by throw springs.

    Stations ``NAME.1 ... NAME.n`` (equivalent throw inertia with the running gear,
    :func:`throw_inertia`), springs ``NAME[i-j]`` between them (:class:`CrankThrow`),
    and ``NAME[front]`` / ``NAME[rear]`` to the stations ``front`` / ``rear``: half a
    throw (``2 k``), or a :class:`Stub` in series with it.  The ``[[crank]]`` table.

    Parameters
    ----------
    name : str
        Prefix of the generated parts.
    throws : int
        Number of throws (>= 1).
    material : torsion.model.geometry.Material
        G (and the density of ``throw_geometry`` bodies).
    radius : float
        Throw radius (half the stroke), m.
    journal_diameter, journal_length, pin_diameter, pin_length, web_thickness, web_width : float
        Throw dimensions, journal centre to journal centre, m.
    throw_inertia : float or tuple of float, optional
        Rotating inertia of one crank throw (or one per throw), kg*m^2.
    journal_bore, pin_bore : float, optional
        Bores, m (default solid).
    formula : str, optional
        ``"mean"`` (default), ``"carter"`` or ``"ker_wilson"``.
    throw_geometry : tuple of Body, optional
        Instead of ``throw_inertia``: the throw's bodies (summed).
    rod_mass, reciprocating_mass : float or tuple of float, optional
        Connecting rod; reciprocating mass besides the rod's small end, kg.
    rod_rotating_fraction : float, optional
        Rotating share of the rod (default 2/3).
    rod_rotating_mass : float or tuple of float, optional
        Rotating rod mass, kg (instead of the fraction).
    front, rear : str, optional
        Stations joined to the first / last throw.
    front_stub, rear_stub : Stub, optional
        Stub shafts of those joints.
    throw_damping : float, optional
        Relative damping of each throw spring, N*m*s/rad.
    source : str, optional
        A note prefixed to the generated parts' sources.
    """

    name: str
    throws: int
    material: object
    radius: float
    journal_diameter: float
    journal_length: float
    pin_diameter: float
    pin_length: float
    web_thickness: float
    web_width: float
    throw_inertia: float | tuple | None = None
    journal_bore: float = 0.0
    pin_bore: float = 0.0
    formula: str = "mean"
    throw_geometry: tuple = ()
    rod_mass: float | tuple = 0.0
    reciprocating_mass: float | tuple = 0.0
    rod_rotating_fraction: float | None = None
    rod_rotating_mass: float | tuple | None = None
    front: str | None = None
    rear: str | None = None
    front_stub: Stub | None = None
    rear_stub: Stub | None = None
    throw_damping: float = 0.0
    source: str | None = None

    table = "crank"

    @located("crank")
    def __post_init__(self):
        _name(self.name, "crank")
        n = self.throws
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise _bad(f"must be a whole number >= 1, got {n!r}", "throws")
        if self.formula not in ("mean", "carter", "ker_wilson"):
            raise _bad(f"expected one of 'mean', 'carter', 'ker_wilson', got "
                       f"{self.formula!r}", "formula")
        self.throw()  # checks the dimensions (and Ker Wilson's web arm)
        object.__setattr__(self, "throw_geometry", tuple(self.throw_geometry))
        if self.throw_geometry and self.throw_inertia is not None:
            raise _bad("give 'throw_inertia' or 'throw_geometry', not both",
                       "throw_geometry")
        if not self.throw_geometry and self.throw_inertia is None:
            raise _bad("is missing (rotating inertia of one crank throw, or give "
                       "'throw_geometry')", "throw_inertia")
        for key in ("throw_inertia", "rod_mass", "reciprocating_mass", "rod_rotating_mass"):
            object.__setattr__(self, key, _per_throw(getattr(self, key), key, n,
                                                     optional=True))
        _number(self.rod_rotating_fraction, "rod_rotating_fraction", optional=True)
        _number(self.throw_damping, "throw_damping")
        for key, station in (("front_stub", self.front), ("rear_stub", self.rear)):
            if getattr(self, key) is not None and station is None:
                raise _bad(f"needs '{key.split('_')[0]}' (the station it joins)", key)
        self._inertias()  # checks the running-gear masses

    def throw(self) -> CrankThrow:
        """The throw's dimensions as a :class:`CrankThrow`."""
        return CrankThrow(
            journal_diameter=self.journal_diameter, journal_length=self.journal_length,
            pin_diameter=self.pin_diameter, pin_length=self.pin_length,
            web_thickness=self.web_thickness, web_width=self.web_width, radius=self.radius,
            shear_modulus=self.material.shear_modulus, journal_bore=self.journal_bore,
            pin_bore=self.pin_bore)

    def _inertias(self) -> tuple[list, str]:
        n = self.throws
        geo_txt = ""
        if self.throw_geometry:
            total, texts = bodies_inertia(self.throw_geometry)
            crank_j = [total] * n
            geo_txt = " [crank throw from geometry: " + "; ".join(texts) + "]"
        else:
            crank_j = _each(self.throw_inertia, n)
        rod, recip = _each(self.rod_mass, n), _each(self.reciprocating_mass, n)
        rod_rot = _each(self.rod_rotating_mass, n)
        return [throw_inertia(crank_j[i], self.radius, rod[i], recip[i],
                              rod_rotating_fraction=self.rod_rotating_fraction,
                              rod_rotating_mass=rod_rot[i]) for i in range(n)], geo_txt

    def parts(self):
        """The throw stations and springs.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        name, n, pre = self.name, self.throws, _pre(self.source)
        kv = self.throw().stiffness(self.formula)
        values, geo_txt = self._inertias()
        inertias = [Inertia(f"{name}.{i + 1}", v.value,
                            source=pre + f"throw {i + 1}: " + v.source + geo_txt)
                    for i, v in enumerate(values)]
        shafts = [Shaft(f"{name}[{i + 1}-{i + 2}]", f"{name}.{i + 1}", f"{name}.{i + 2}",
                        kv.value, self.throw_damping, source=pre + kv.source)
                  for i in range(n - 1)]
        for end, st, stub, throw_st in (("front", self.front, self.front_stub, f"{name}.1"),
                                        ("rear", self.rear, self.rear_stub, f"{name}.{n}")):
            if st is None:
                continue
            if stub is None:
                k = 2.0 * kv.value
                src = (f"half a throw (2 x {kv.value:.6g} N*m/rad, journal centre to "
                       "throw centre)")
            else:
                ks, txt = stub.stiffness(self.material)
                k = stub_to_first_throw(ks, kv.value)
                src = (f"stub {txt} ({ks:.6g} N*m/rad) in series with 2 x throw "
                       f"{kv.value:.6g} N*m/rad (seed 002 2.1)")
            a, b = (st, throw_st) if end == "front" else (throw_st, st)
            shafts.append(Shaft(f"{name}[{end}]", a, b, k, 0.0, source=pre + src))
        return Expansion(tuple(inertias), tuple(shafts), after=self.front,
                         refs=(("front", self.front), ("rear", self.rear)))


@dataclass(frozen=True)
class Coupling:
    """A flexible coupling from catalogue data: one spring (the ``[[coupling]]`` table).

    Parameters
    ----------
    name : str
        The spring's name.
    from_, to : str
        The stations it joins (``"ground"`` allowed).
    stiffness : float
        Catalogue dynamic stiffness, N*m/rad (> 0).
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
    """

    name: str
    from_: str
    to: str
    stiffness: float
    tolerance: tuple = (0.0, 0.0)
    use: str = "nominal"
    relative_damping: float | None = None
    dynamic_magnifier: float | None = None
    damping: float | None = None
    frequency: float | None = None
    scf: float = 1.0
    source: str | None = None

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
        _number(self.stiffness, "stiffness", positive=True)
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

    def parts(self):
        """The coupling's spring.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Shaft
        from .topology import Expansion

        kv = tolerance_band(self.stiffness, self.tolerance[0], self.tolerance[1], self.use)
        if self.relative_damping is None and self.dynamic_magnifier is None:
            c = self.damping or 0.0
            ctxt = "" if self.damping is None else f"; damping {c:.6g} N*m*s/rad given"
        else:
            cv = coupling_damping(kv.value, relative_damping=self.relative_damping,
                                  dynamic_magnifier=self.dynamic_magnifier,
                                  omega=self.frequency)
            c, ctxt = cv.value, "; " + cv.source
        shaft = Shaft(self.name, self.from_, self.to, kv.value, c, scf=self.scf,
                      source=_pre(self.source) + kv.source + ctxt)
        return Expansion(shafts=(shaft,), refs=(("from", self.from_), ("to", self.to)))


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
COMPONENTS = {"crank": Crank, "coupling": Coupling, "damper": ViscousDamper,
              "rotor": MotorRotor}


@dataclass(frozen=True)
class BodyInertia:
    """A station whose inertia is the sum of rigid bodies (``[[inertia]] geometry``).

    Put it among a Train's ``inertias``: the Train replaces it by the
    :class:`~torsion.model.parts.Inertia` it yields and keeps it for saving.

    Parameters
    ----------
    name : str
        The station's name.
    bodies : tuple of Body
        The bodies, summed (each with its density or mass).
    material : torsion.model.geometry.Material, optional
        The material named on the station (shown in the source text; its density is
        the bodies' default).
    damping : float, optional
        Absolute damping, N*m*s/rad.
    damping_law : torsion.assembly.damping.PropellerDamping, optional
        Speed-dependent absolute damping.
    source : str, optional
        A note put before the bodies' description.

    Examples
    --------
    >>> BodyInertia("F", (Body("disc", density=7800.0, diameter=0.5, length=0.1),)
    ...             ).parts().inertias[0].inertia  # doctest: +ELLIPSIS
    4.786...
    """

    name: str
    bodies: tuple
    material: object = None
    damping: float = 0.0
    damping_law: object = None
    source: str | None = None

    table = "inertia"

    @located("inertia")
    def __post_init__(self):
        _name(self.name, "inertia")
        object.__setattr__(self, "bodies", tuple(self.bodies))
        if not self.bodies:
            raise _bad("expected a table or a non-empty list of tables", "geometry")
        _number(self.damping, "damping")

    def parts(self):
        """The station.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia
        from .topology import Expansion

        total, texts = bodies_inertia(self.bodies)
        mat = self.material
        dens = f" ({mat.label}, rho={mat.density:g} kg/m^3)" if mat is not None else ""
        src = _pre(self.source) + "geometry" + dens + ": " + "; ".join(texts)
        return Expansion(inertias=(Inertia(self.name, total, self.damping, source=src,
                                           damping_law=self.damping_law),))
