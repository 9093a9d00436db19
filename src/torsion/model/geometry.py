"""Shaft geometry: sections, stepped and tapered shafts, materials, finite-element splitting.

Everything is SI (m, Pa, kg/m^3).  A shaft is a sequence of *pieces* along its axis;
each piece has a length and an outer and inner diameter that vary linearly from its
start to its end (a uniform section is a piece with equal end diameters).  From the
pieces this module computes, exactly:

* the torsional compliance ``1/k = int dx / (G Jp(x))`` with ``Jp = pi (D^4 - d^4)/32``
  (stepped shafts: series compliance; tapered pieces: the closed-form integral of
  :func:`taper_compliance_integral`);
* the polar mass moment of inertia ``I = rho int Jp(x) dx`` (a polynomial, integrated
  exactly);
* both over any sub-interval, so a shaft can be split into ``n`` finite elements whose
  stiffness and inertia are exact for their own stretch of the shaft.

A shaft's own inertia is lumped to its end stations (half each) -- the lumped-mass
finite element -- or, with ``elements = n``, split into ``n`` elements with ``n - 1``
intermediate stations named ``"<shaft>.1"`` ... ``"<shaft>.<n-1>"`` and element
springs named ``"<shaft>[1]"`` ... ``"<shaft>[n]"``.  The lumped-mass element converges
to the continuous shaft with an error of order ``h^2`` in the natural frequencies (see
:mod:`torsion.analysis.continuous` and ``docs/theory-geometry.md``).

References
----------
.. [1] W. C. Young, R. G. Budynas, *Roark's Formulas for Stress and Strain*, 7th ed.,
   McGraw-Hill 2002, Table 10.1 (torsion of solid and hollow circular sections:
   ``K = pi (D^4 - d^4)/32``; ``theta = T L / (K G)``).
.. [2] W. Ker Wilson, *Practical Solution of Torsional Vibration Problems*, vol. 1,
   3rd ed., Chapman & Hall 1956, ch. 6 (equivalent lengths of stepped and conical
   shafts).
.. [3] R. G. Budynas, J. K. Nisbett, *Shigley's Mechanical Engineering Design*, 9th
   ed., McGraw-Hill 2011, Table A-5 (physical constants of materials).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, did_you_mean
from .parts import GROUND, Inertia, Shaft

# --------------------------------------------------------------------- materials
#: Materials: name -> (shear modulus G in Pa, density in kg/m^3, source).
#: Values of Shigley's Table A-5 [3] (G and specific weight, converted to SI with
#: g = 9.80665 m/s^2) unless stated; nodular iron from EN 1563 (EN-GJS-400-15:
#: E = 169 GPa, nu = 0.275, rho = 7100 kg/m^3, G = E / (2 (1 + nu))).
MATERIALS: dict[str, tuple[float, float, str]] = {
    "steel": (79.3e9, 7800.0, "carbon steel, Shigley Table A-5 (G 11.5 Mpsi, 0.282 lbf/in^3)"),
    "stainless_steel": (73.1e9, 7750.0, "stainless steel 18-8, Shigley Table A-5"),
    "cast_iron": (41.4e9, 7200.0, "grey cast iron, Shigley Table A-5"),
    "nodular_iron": (66.3e9, 7100.0, "nodular (ductile) iron EN-GJS-400-15, EN 1563: "
                     "E 169 GPa, nu 0.275"),
    "malleable_iron": (65.5e9, 7370.0, "malleable cast iron, Shigley Table A-5"),
    "aluminium": (26.9e9, 2710.0, "aluminium alloys, Shigley Table A-5"),
    "titanium": (42.4e9, 4430.0, "titanium alloys, Shigley Table A-5"),
    "bronze": (41.4e9, 8170.0, "phosphor bronze, Shigley Table A-5"),
}
MATERIALS["aluminum"] = MATERIALS["aluminium"]


@dataclass(frozen=True)
class Material:
    """Shear modulus and density of a shaft material.

    Parameters
    ----------
    shear_modulus : float
        G, Pa.
    density : float or None
        rho, kg/m^3 (``None`` if unknown: then the shaft's own inertia cannot be
        computed).
    label : str
        Where the numbers came from (a material name or "given").
    """

    shear_modulus: float
    density: float | None
    label: str

    def describe(self) -> str:
        """Short text for source strings, e.g. ``"G=79.3 GPa (steel)"``."""
        s = f"G={self.shear_modulus / 1e9:.4g} GPa"
        if self.density is not None:
            s += f", rho={self.density:.5g} kg/m^3"
        return f"{s} ({self.label})"


def material(name: str) -> Material:
    """The tabulated material ``name`` (see :data:`MATERIALS`).

    Parameters
    ----------
    name : str
        e.g. ``"steel"``, ``"cast_iron"``, ``"nodular_iron"``, ``"aluminium"``.

    Returns
    -------
    Material

    Raises
    ------
    ModelError
        For an unknown name (with the list of known ones).
    """
    key = name.strip().lower().replace(" ", "_").replace("-", "_")
    if key not in MATERIALS:
        raise ModelError(f"unknown material {name!r}{did_you_mean(key, MATERIALS)}; known: "
                         + ", ".join(sorted(MATERIALS)))
    g, rho, _ = MATERIALS[key]
    return Material(g, rho, key)


# ------------------------------------------------------------------------ sections
def polar_moment(diameter: float, inner_diameter: float = 0.0) -> float:
    """Polar second moment of area ``Jp = pi (D^4 - d^4) / 32`` of a tube, m^4.

    Parameters
    ----------
    diameter : float
        Outer diameter D, m.
    inner_diameter : float, optional
        Bore d, m (0 for a solid section).

    Returns
    -------
    float
        m^4.
    """
    return math.pi * (diameter**4 - inner_diameter**4) / 32.0


def taper_compliance_integral(length: float, d0: float, d1: float, b0: float = 0.0,
                              b1: float = 0.0) -> float:
    """Exact ``int_0^L dx / (D(x)^4 - d(x)^4)`` for linear D(x) and d(x), m^-3.

    Parameters
    ----------
    length : float
        L, m.
    d0, d1 : float
        Outer diameter at x = 0 and x = L, m.
    b0, b1 : float, optional
        Bore at x = 0 and x = L, m (default solid).

    Returns
    -------
    float
        The integral; the compliance is ``32 / (pi G)`` times it.

    Notes
    -----
    Solid (or with ``d(x)/D(x)`` constant, so ``D^4 - d^4 = c D^4``):
    ``int dx / D^4 = L (d0^2 + d0 d1 + d1^2) / (3 d0^3 d1^3)``.  General hollow taper:
    the quartic ``p(x) = D^4 - d^4`` factors as ``(D - d)(D + d)(D^2 + d^2)``; with its
    four roots ``x_i`` (simple, none on ``[0, L]`` because ``D > d >= 0`` there) the
    partial fractions give ``sum_i log((L - x_i)/(0 - x_i)) / p'(x_i)`` (complex roots
    in conjugate pairs; the principal logarithm is the continuous one because the
    segment ``[0, L]`` passes no root, so the argument changes by less than pi).
    Near-coincident roots (nearly similar sections) fall back to the similar-section
    formula with the mean ratio, whose error is then below 1e-12 relative; the test
    suite checks every branch against adaptive quadrature.
    """
    if length <= 0:
        raise ModelError(f"section length must be positive, got {length:g} m")
    if min(d0, d1) <= 0:
        raise ModelError("section diameters must be positive")
    if b0 < 0 or b1 < 0 or b0 >= d0 or b1 >= d1:
        raise ModelError("the bore must be smaller than the outer diameter at both ends")
    L = length
    a = (d1 - d0) / L          # dD/dx
    c = (b1 - b0) / L          # dd/dx
    if a == 0 and c == 0:
        return L / (d0**4 - b0**4)
    # Similar sections: d = r D with constant r (includes solid r = 0).
    r0, r1 = b0 / d0, b1 / d1
    if abs(r0 - r1) <= 1e-13:
        r = 0.5 * (r0 + r1)
        return _solid_taper(L, d0, d1) / (1.0 - r**4)
    # General: p(x) = (d0 + a x)^4 - (b0 + c x)^4, quartic in x.
    P = np.polynomial.Polynomial
    D = P([d0, a])
    B = P([b0, c])
    p = D**4 - B**4
    roots = p.roots()
    dp = p.deriv()
    # Repeated roots make the partial fractions ill-conditioned; measure separation.
    scale = max(L, float(np.max(np.abs(roots))))
    sep = min(abs(roots[i] - roots[j]) for i in range(len(roots))
              for j in range(i + 1, len(roots))) if len(roots) > 1 else scale
    if len(roots) == 4 and sep > 1e-6 * scale:
        total = 0j
        for xi in roots:
            total += np.log((L - xi) / (0.0 - xi)) / dp(xi)
        return float(total.real)
    # Degenerate (p of lower degree or nearly repeated roots): Gauss-Legendre on the
    # smooth integrand (no pole near [0, L]); 64 points are exact to rounding here.
    x, w = np.polynomial.legendre.leggauss(64)
    xx = 0.5 * L * (x + 1.0)
    return float(0.5 * L * np.sum(w / p(xx)))


def _solid_taper(L: float, d0: float, d1: float) -> float:
    return L * (d0**2 + d0 * d1 + d1**2) / (3.0 * d0**3 * d1**3)


@dataclass(frozen=True)
class Piece:
    """A stretch of shaft with linearly varying outer and inner diameter.

    Parameters
    ----------
    length : float
        m.
    diameter, end_diameter : float
        Outer diameter at the start and at the end of the piece, m.
    inner_diameter, end_inner_diameter : float
        Bore at the start and at the end, m.
    """

    length: float
    diameter: float
    end_diameter: float
    inner_diameter: float = 0.0
    end_inner_diameter: float = 0.0

    def __post_init__(self):
        for key in ("length", "diameter", "end_diameter"):
            v = getattr(self, key)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ModelError(f"section {key} must be a positive length, got {v!r}")
        for key, outer in (("inner_diameter", "diameter"),
                           ("end_inner_diameter", "end_diameter")):
            v = getattr(self, key)
            if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0):
                raise ModelError(f"section {key} must not be negative, got {v!r}")
            if v >= getattr(self, outer):
                raise ModelError(f"section {key} ({v:g} m) must be smaller than {outer} "
                                 f"({getattr(self, outer):g} m)")

    @property
    def uniform(self) -> bool:
        """True if the section does not vary along the piece."""
        return (self.diameter == self.end_diameter
                and self.inner_diameter == self.end_inner_diameter)

    def at(self, s: float) -> tuple[float, float]:
        """Outer and inner diameter at fraction ``s`` (0..1) of the piece, m.

        Parameters
        ----------
        s : float
            Fraction of the piece's length from its start (0..1).
        """
        return (self.diameter + s * (self.end_diameter - self.diameter),
                self.inner_diameter + s * (self.end_inner_diameter - self.inner_diameter))

    def compliance_integral(self, s0: float = 0.0, s1: float = 1.0) -> float:
        """``int dx / (D^4 - d^4)`` over fractions ``s0..s1`` of the piece, m^-3.

        Parameters
        ----------
        s0, s1 : float
            Start and end as fractions of the piece (0..1).
        """
        da, ba = self.at(s0)
        db, bb = self.at(s1)
        return taper_compliance_integral((s1 - s0) * self.length, da, db, ba, bb)

    def area_moment_integral(self, s0: float = 0.0, s1: float = 1.0) -> float:
        """``int (D^4 - d^4) dx`` over fractions ``s0..s1`` of the piece, m^5 (exact).

        Parameters
        ----------
        s0, s1 : float
            Start and end as fractions of the piece (0..1).
        """
        P = np.polynomial.Polynomial
        L = self.length
        D = P([self.diameter, (self.end_diameter - self.diameter) / L])
        B = P([self.inner_diameter, (self.end_inner_diameter - self.inner_diameter) / L])
        F = (D**4 - B**4).integ()
        return float(F(s1 * L) - F(s0 * L))

    def describe(self) -> str:
        """Text for source strings."""
        def sec(d, b):
            return f"D={d:g} m" + (f" bore {b:g} m" if b else "")
        if self.uniform:
            kind = "hollow" if self.inner_diameter else "solid"
            return f"{kind} section {sec(self.diameter, self.inner_diameter)}, L={self.length:g} m"
        return (f"taper {sec(self.diameter, self.inner_diameter)} to "
                f"{sec(self.end_diameter, self.end_inner_diameter)}, L={self.length:g} m")


@dataclass(frozen=True)
class ShaftGeometry:
    """A shaft as a sequence of pieces of one material.

    Parameters
    ----------
    pieces : tuple of Piece
        From the ``from`` end to the ``to`` end.
    material : Material
        Shear modulus and density.
    """

    pieces: tuple[Piece, ...]
    material: Material

    def __post_init__(self):
        if not self.pieces:
            raise ModelError("a shaft geometry needs at least one section")

    @property
    def length(self) -> float:
        """Total length, m."""
        return float(sum(p.length for p in self.pieces))

    def _over(self, x0: float, x1: float, fn) -> float:
        total, start = 0.0, 0.0
        for p in self.pieces:
            end = start + p.length
            a, b = max(x0, start), min(x1, end)
            if b > a:
                total += fn(p, (a - start) / p.length, (b - start) / p.length)
            start = end
        return total

    def stiffness(self, x0: float = 0.0, x1: float | None = None) -> float:
        """Torsional stiffness of the stretch ``x0..x1`` (default all), N*m/rad.

        Parameters
        ----------
        x0, x1 : float, optional
            Start and end of the stretch from the ``from`` end, m (default the whole shaft).


        ``k = 1 / int dx / (G Jp(x))``: pieces in series, each integral exact.
        """
        x1 = self.length if x1 is None else x1
        integral = self._over(x0, x1, lambda p, s0, s1: p.compliance_integral(s0, s1))
        return math.pi * self.material.shear_modulus / (32.0 * integral)

    def inertia(self, x0: float = 0.0, x1: float | None = None) -> float:
        """Polar mass moment of inertia ``rho int Jp dx`` of ``x0..x1``, kg*m^2.

        Parameters
        ----------
        x0, x1 : float, optional
            Start and end of the stretch from the ``from`` end, m (default the whole shaft).
        """
        if self.material.density is None:
            raise ModelError("the shaft's density is not known: give 'material' or "
                             "'density', or set 'own_inertia = false'")
        x1 = self.length if x1 is None else x1
        integral = self._over(x0, x1, lambda p, s0, s1: p.area_moment_integral(s0, s1))
        return self.material.density * math.pi * integral / 32.0

    def elements(self, n: int) -> list[tuple[float, float]]:
        """Split into ``n`` elements of equal length: ``[(stiffness, inertia), ...]``.

        Parameters
        ----------
        n : int
            Number of elements (>= 1).

        Returns
        -------
        list of (float, float)
            Stiffness (N*m/rad) and own inertia (kg*m^2) of each element, exact for
            its stretch of shaft.
        """
        L = self.length
        edges = np.linspace(0.0, L, n + 1)
        with_mass = self.material.density is not None
        return [(self.stiffness(a, b), self.inertia(a, b) if with_mass else 0.0)
                for a, b in zip(edges[:-1], edges[1:], strict=True)]

    def describe(self) -> str:
        """Text for source strings (pieces and material)."""
        if len(self.pieces) == 1:
            geo = self.pieces[0].describe()
        else:
            geo = f"{len(self.pieces)} sections in series (" + "; ".join(
                p.describe() for p in self.pieces) + ")"
        return f"{geo}, {self.material.describe()}"


# ------------------------------------------------------------------- splitting
@dataclass(frozen=True)
class SplitShaft:
    """The stations and springs a geometric shaft becomes.

    Attributes
    ----------
    end_inertia : tuple of float
        Inertia lumped to the ``from`` and ``to`` stations, kg*m^2.
    stations : list of (str, float)
        Intermediate station names and inertias, kg*m^2 (from ``from`` to ``to``).
    springs : list of (str, float)
        Element names and stiffnesses, N*m/rad.
    """

    end_inertia: tuple[float, float]
    stations: list
    springs: list


def split(name: str, geometry: ShaftGeometry, elements: int = 1,
          own_inertia: bool = True) -> SplitShaft:
    """Lumped-mass finite elements of a shaft.

    Parameters
    ----------
    name : str
        The shaft's name (prefix of the generated names).
    geometry : ShaftGeometry
        The shaft.
    elements : int, optional
        Number of elements; 1 (default) gives one spring with half the shaft's
        inertia at each end.
    own_inertia : bool, optional
        Include the shaft's own inertia (default True).

    Returns
    -------
    SplitShaft
        With ``elements - 1`` intermediate stations ``name.1 ...`` and springs
        ``name`` (one element) or ``name[1] ... name[n]``.
    """
    if elements < 1:
        raise ModelError(f"'elements' must be at least 1, got {elements}")
    parts = geometry.elements(elements) if own_inertia else [
        (k, 0.0) for k, _ in ShaftGeometry(geometry.pieces, Material(
            geometry.material.shear_modulus, None, geometry.material.label)).elements(elements)]
    node = np.zeros(elements + 1)
    for i, (_, m) in enumerate(parts):
        node[i] += 0.5 * m
        node[i + 1] += 0.5 * m
    if elements == 1:
        springs = [(name, parts[0][0])]
    else:
        springs = [(f"{name}[{i + 1}]", k) for i, (k, _) in enumerate(parts)]
    stations = [(f"{name}.{i}", float(node[i])) for i in range(1, elements)]
    return SplitShaft((float(node[0]), float(node[-1])), stations, springs)


@dataclass(frozen=True)
class ShaftParts:
    """The parts a geometric shaft adds to a train.

    Attributes
    ----------
    shafts : tuple of Shaft
        The element springs, from ``from_`` to ``to``.
    inertias : tuple of Inertia
        The intermediate stations.
    lumps : tuple of (str, float, str)
        End station, inertia to add to it (kg*m^2) and a source text.
    """

    shafts: tuple
    inertias: tuple
    lumps: tuple


def shaft_parts(name: str, from_: str, to: str, geometry: ShaftGeometry, *,
                elements: int = 1, own_inertia: bool = True, damping: float = 0.0,
                diameter: float | None = None, inner_diameter: float = 0.0,
                scf: float = 1.0, source: str | None = None,
                description: str | None = None) -> ShaftParts:
    """Shafts and stations of a geometric shaft (what ``[[shaft]]`` geometry makes).

    Parameters
    ----------
    name : str
        The shaft's name.
    from_, to : str
        End stations (``"ground"`` for a fixed end).
    geometry : ShaftGeometry
        Sections and material.
    elements : int, optional
        Number of lumped-mass finite elements (default 1).
    own_inertia : bool, optional
        Lump the shaft's inertia to the nodes (default True).
    damping : float, optional
        Relative damping of the whole shaft, N*m*s/rad, shared among the elements in
        proportion to their stiffness (the same loss factor, so the series
        combination has exactly ``damping``).
    diameter, inner_diameter, scf : optional
        Stress section (m) and stress-concentration factor of every element.
    source : str, optional
        Source text (default: the geometry's description).
    description : str, optional
        Geometry text for the lumps (default: the geometry's description).

    Returns
    -------
    ShaftParts
    """
    desc = description or geometry.describe()
    base = source or desc
    sp = split(name, geometry, elements, own_inertia=own_inertia)
    n = len(sp.springs)
    k_total = geometry.stiffness()
    shafts = []
    for i, (sname, k) in enumerate(sp.springs):
        where = f"element {i + 1} of {n} of " if n > 1 else ""
        a = from_ if i == 0 else f"{name}.{i}"
        b = to if i == n - 1 else f"{name}.{i + 1}"
        c = damping * k / k_total if k_total > 0 else damping
        shafts.append(Shaft(sname, a, b, k, c, diameter=diameter,
                            inner_diameter=inner_diameter, scf=scf, source=where + base))
    inertias = [Inertia(sname, j, source=f"shaft {name!r} lumped-mass node ({j:.6g} kg*m^2 "
                        "= half of each adjacent element)") for sname, j in sp.stations]
    lumps = []
    if own_inertia:
        half = "half of" if n == 1 else "half of the end element of"
        for end, j in ((from_, sp.end_inertia[0]), (to, sp.end_inertia[1])):
            if end != GROUND:
                lumps.append((end, j, f"{half} shaft {name!r} ({desc})"))
    return ShaftParts(tuple(shafts), tuple(inertias), tuple(lumps))


def add_shaft(inertias, shafts, name: str, from_: str, to: str, geometry: ShaftGeometry,
              **kw) -> tuple[list, list]:
    """Add a geometric shaft to part lists (the Python form of the ``[[shaft]]`` keys).

    Parameters
    ----------
    inertias : sequence of Inertia
        The stations so far; ``from_`` and ``to`` must be among them (or ``"ground"``).
    shafts : sequence of Shaft
        The shafts so far.
    name, from_, to : str
        The new shaft's name and ends.
    geometry : ShaftGeometry
        Sections and material.
    **kw
        Passed to :func:`shaft_parts` (``elements``, ``own_inertia``, ``damping`` ...).

    Returns
    -------
    inertias, shafts : list
        With the element springs appended, the intermediate stations inserted (after
        ``from_``, or before ``to`` for a grounded ``from_``) and the end stations'
        inertia increased by their lumps (source text extended); build the
        :class:`~torsion.model.train.Train` from them.

    Examples
    --------
    >>> from torsion import Train, Inertia
    >>> g = ShaftGeometry((Piece(1.0, 0.05, 0.05),), material("steel"))
    >>> parts = add_shaft([Inertia("A", 1.0), Inertia("B", 1.0)], [], "S", "A", "B", g,
    ...                   elements=3)
    >>> Train("t", *parts).station_names
    ('A', 'S.1', 'S.2', 'B')
    """
    from dataclasses import replace

    parts = shaft_parts(name, from_, to, geometry, **kw)
    inertias = list(inertias)
    names = [p.name for p in inertias]
    for end in (from_, to):
        if end != GROUND and end not in names:
            raise ModelError(f"shaft {name!r}: no inertia is called {end!r}")
    at = names.index(from_) + 1 if from_ != GROUND else (
        names.index(to) if to != GROUND else len(inertias))
    inertias[at:at] = parts.inertias
    for end, j, text in parts.lumps:
        for k, p in enumerate(inertias):
            if p.name == end:
                inertias[k] = replace(p, inertia=p.inertia + j,
                                      source=f"{p.source}; + {j:.6g} kg*m^2 {text}")
    return inertias, list(shafts) + list(parts.shafts)


def _located_shaft(fn):
    from ..errors import located

    return located("shaft")(fn)


@dataclass(frozen=True)
class GeometricShaft:
    """A shaft given by its geometry and material (a ``[[shaft]]`` without ``stiffness``).

    Put it among a Train's ``shafts``: the Train replaces it by the springs and
    stations :meth:`parts` yields (the same as :func:`shaft_parts`), keeps it, and a
    saved file writes it back as its geometry keys.

    Parameters
    ----------
    name : str
        The shaft's name (prefix of generated names when split).
    from_, to : str
        End stations (``"ground"`` for a fixed end).
    sections : tuple of Piece
        From ``from_`` to ``to``.
    material : Material
        Shear modulus and density.
    elements : int, optional
        Lumped-mass finite elements (default 1).
    own_inertia : bool, optional
        Lump the shaft's own inertia to its nodes (default True; needs a density).
    diameter, inner_diameter : float, optional
        Stress section, m.
    scf : float, optional
        Stress-concentration factor (>= 1).
    hub_length_from, hub_length_to : float, optional
        Engaged length of a shrink-fitted hub at that end, m: one third of it is added
        at the end diameter (API RP 684).
    damping : float, optional
        Relative damping of the whole shaft, N*m*s/rad.
    damping_law : torsion.assembly.damping.DampingLaw, optional
        Or a ratio law with a fixed reference frequency (instead of ``damping``).
    source : str, optional
        A note prefixed to the geometry's description.

    Examples
    --------
    >>> from torsion import Inertia, Train
    >>> s = GeometricShaft("S", "A", "B", (Piece(1.0, 0.05, 0.05),), material("steel"),
    ...                    elements=2)
    >>> Train("t", [Inertia("A", 1.0), Inertia("B", 1.0)], [s]).station_names
    ('A', 'S.1', 'B')
    """

    name: str
    from_: str
    to: str
    sections: tuple
    material: Material
    elements: int = 1
    own_inertia: bool = True
    diameter: float | None = None
    inner_diameter: float = 0.0
    scf: float = 1.0
    hub_length_from: float | None = None
    hub_length_to: float | None = None
    damping: float = 0.0
    damping_law: object = None
    source: str | None = None

    @_located_shaft
    def __post_init__(self):
        object.__setattr__(self, "sections", tuple(self.sections))

        def bad(message, key):
            exc = ModelError(message)
            exc.key = key
            return exc

        if not self.sections:
            raise bad("expected a non-empty list of sections", "sections")
        if self.own_inertia and self.material.density is None:
            raise bad("the shaft's own inertia needs 'density' (or use 'material', or set "
                      "'own_inertia = false')", "shear_modulus")
        if (isinstance(self.elements, bool) or not isinstance(self.elements, int)
                or self.elements < 1):
            raise bad(f"must be at least 1, got {self.elements!r}", "elements")
        if self.diameter is not None and self.inner_diameter >= self.diameter:
            raise bad("must be smaller than 'diameter'", "inner_diameter")
        if self.scf < 1:
            raise bad(f"must be at least 1, got {self.scf:g}", "scf")
        law = self.damping_law
        if law is not None:
            if law.frequency is None:
                raise bad("frequency-dependent damping (a law at the excitation frequency, "
                          "a table or a Maxwell element) is only read for a [[shaft]] with "
                          "an explicit 'stiffness'; here give 'damping' or the law with a "
                          "'damping_frequency'", law.kind)
            if self.damping:
                raise bad(f"give one damping law, not 'damping' and {law.kind!r}", law.kind)

    def geometry(self) -> ShaftGeometry:
        """The sections with the hub penetrations, as a :class:`ShaftGeometry`."""
        pieces = list(self.sections)
        for h, at in ((self.hub_length_from, 0), (self.hub_length_to, -1)):
            if h is not None:
                p = pieces[at]
                dd, bb = p.at(0.0 if at == 0 else 1.0)
                extra = Piece(h / 3.0, dd, dd, bb, bb)
                pieces = [extra] + pieces if at == 0 else pieces + [extra]
        return ShaftGeometry(tuple(pieces), self.material)

    def parts(self):
        """The element springs, intermediate stations and end lumps.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .topology import Expansion

        geo = self.geometry()
        k_total = geo.stiffness()
        c = self.damping if self.damping_law is None else self.damping_law.coefficient(
            k_total)
        desc = geo.describe()
        if self.hub_length_from is not None or self.hub_length_to is not None:
            desc += "; includes 1/3 penetration into shrink-fit hub(s) (API 684)"
        base = (self.source + "; " if self.source else "") + desc
        frm, to = self.from_, self.to
        p = shaft_parts(self.name, frm, to, geo, elements=self.elements,
                        own_inertia=self.own_inertia, damping=c, diameter=self.diameter,
                        inner_diameter=self.inner_diameter, scf=self.scf, source=base,
                        description=desc)
        return Expansion(p.inertias, p.shafts, p.lumps,
                         after=frm if frm != GROUND else None,
                         before=to if frm == GROUND and to != GROUND else None)
