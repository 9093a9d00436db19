"""The crankshaft component (``[[crank]]``): :class:`Crank` and its :class:`Stub` shafts.

Moved from :mod:`torsion.model.components`, which re-exports them.

The literature cited ([KW] Ker Wilson, [BICERA], [DH] Den Hartog, [S002] seed 002,
[API684]) is listed once, in :mod:`torsion.model.components`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..errors import located
from .calculators import (
    CrankThrow,
    hub_penetration,
    stub_to_first_throw,
    throw_inertia,
)
from .component_checks import (
    _bad,
    _each,
    _name,
    _number,
    _per_throw,
    _pre,
)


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


def _dense_bodies(bodies, mat, key: str, table: str) -> tuple:
    """``bodies`` with the density of ``mat`` where they give none (each needs a mass or
    a density; an error at ``key[i]``)."""
    rho = getattr(mat, "density", None)
    out = tuple(b if b.density is not None or rho is None else replace(b, density=rho)
                for b in bodies)
    for i, b in enumerate(out):
        if b.mass is None and b.density is None:
            raise _bad("needs 'mass' or a density: 'material' or 'density' on the body or "
                       f"on the [[{table}]] ('shear_modulus' is not needed)", f"{key}[{i}]")
    return out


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
        Instead of ``throw_inertia``: the throw's bodies (summed; without a density
        they take the material's).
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
        object.__setattr__(self, "throw_geometry", _dense_bodies(
            self.throw_geometry, self.material, "throw_geometry", "crank"))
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
