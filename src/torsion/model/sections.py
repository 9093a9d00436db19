"""Shaft sections: materials, polar moments, stepped and tapered pieces, shaft geometry.

The exact compliance and inertia of a shaft of pieces (and of any stretch of it), in
SI.  Moved from :mod:`torsion.model.geometry` (which keeps the finite-element
splitting and :class:`~torsion.model.geometry.GeometricShaft` and re-exports these
names); the theory is in its docstring and ``docs/theory-geometry.md``.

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

    @classmethod
    def from_keys(cls, material: str | None = None, shear_modulus: float | None = None,
                  density: float | None = None) -> Material | None:
        """The material a table's keys give (None for none of them).

        Parameters
        ----------
        material : str, optional
            A name of :data:`MATERIALS` (:func:`material`).
        shear_modulus : float, optional
            Or G, Pa (label ``"given"``) ...
        density : float, optional
            ... with rho, kg/m^3; alone: a body's density (label ``"given density"``).
        """
        if material is not None:
            return _tabulated(material)
        if shear_modulus is None:
            return None if density is None else cls(0.0, density, "given density")
        return cls(shear_modulus, density, "given")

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
        For an unknown name (with the list of known ones; its ``key`` is
        ``"material"``).
    """
    key = name.strip().lower().replace(" ", "_").replace("-", "_")
    if key not in MATERIALS:
        exc = ModelError(f"unknown material {name!r}{did_you_mean(key, MATERIALS)}; known: "
                         + ", ".join(sorted(MATERIALS)))
        exc.key = "material"
        raise exc
    g, rho, _ = MATERIALS[key]
    return Material(g, rho, key)


_tabulated = material   # for Material.from_keys, whose argument is called 'material'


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
        Outer diameter at the start and at the end of the piece, m (the end defaults
        to the start: a uniform piece).
    inner_diameter, end_inner_diameter : float
        Bore at the start and at the end, m (the same).
    """

    length: float
    diameter: float
    end_diameter: float | None = None
    inner_diameter: float = 0.0
    end_inner_diameter: float | None = None

    def __post_init__(self):
        for end, start in (("end_diameter", "diameter"),
                           ("end_inner_diameter", "inner_diameter")):
            if getattr(self, end) is None:
                object.__setattr__(self, end, getattr(self, start))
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
