"""Model-file keys for geometry and components (``docs/model-format.md``, last section).

* ``[[shaft]]`` without ``stiffness``: ``length`` + ``diameter`` (+ ``inner_diameter``,
  ``end_diameter``, ``end_inner_diameter`` for a taper) or ``sections = [...]``, with
  ``material`` or ``shear_modulus`` (+ ``density``), ``elements``, ``own_inertia``,
  ``hub_length_from`` / ``hub_length_to`` (one-third penetration rule).
* ``[[inertia]] geometry = {...}`` or ``[{...}, ...]``: rigid bodies summed.
* ``[[crank]]``, ``[[coupling]]``, ``[[damper]]``, ``[[rotor]]``: components expanded
  into inertias and shafts before the Train is built.

Every generated part carries a ``spec`` (the table as the user wrote it) so that
:func:`torsion.io.model_file.dumps` writes the spec back, not the derived numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from ..errors import ModelError, ModelFileError
from ..model import components as comp
from ..model.geometry import Material, Piece, ShaftGeometry, material, shaft_parts
from ..model.parts import GROUND, Gear, Inertia, Shaft
from ..units import short
from .tables import Table

#: Component tables this module reads, with what they are for.
COMPONENT_TABLES = {
    "crank": "crankshaft throws from dimensions (Carter / Ker Wilson) with running gear",
    "coupling": "a coupling from catalogue data (stiffness tolerance, psi or M)",
    "damper": "a viscous (Houdaille) damper: housing, ring and fluid",
    "rotor": "a motor/generator rotor core as several masses",
}

_GEOMETRY_KEYS = ("length", "sections", "end_diameter", "end_inner_diameter", "material",
                  "shear_modulus", "density", "elements", "own_inertia", "hub_length_from",
                  "hub_length_to")

#: The geometry keys a ``[[shaft]]`` may hold besides the plain ones.
SHAFT_GEOMETRY_KEYS = frozenset((*_GEOMETRY_KEYS, "diameter", "inner_diameter"))
#: The geometry keys an ``[[inertia]]`` may hold.
INERTIA_GEOMETRY_KEYS = frozenset(("geometry", "material", "density"))
_MATERIAL_KEYS = ("material", "shear_modulus", "density")
#: Every key each component table may hold (for naming unknown keys first).
COMPONENT_KEYS: dict[str, frozenset] = {
    "crank": frozenset((
        "name", "throws", *_MATERIAL_KEYS, "radius", "stroke", "journal_diameter",
        "journal_length", "pin_diameter", "pin_length", "web_thickness", "web_width",
        "journal_bore", "pin_bore", "formula", "throw_inertia", "throw_geometry",
        "rod_mass", "reciprocating_mass", "rod_rotating_fraction", "rod_rotating_mass",
        "front", "rear", "front_stub", "rear_stub", "throw_damping", "source")),
    "coupling": frozenset((
        "name", "from", "to", "stiffness", "tolerance", "use", "relative_damping",
        "dynamic_magnifier", "damping", "frequency", "scf", "source")),
    "damper": frozenset((
        "name", "model", "housing_inertia", "ring_inertia", "damping", "frequency",
        "stiffness", "attach", "source")),
    "rotor": frozenset((
        "name", *_MATERIAL_KEYS, "inertia", "masses", "core_length", "shaft_diameter",
        "inner_diameter", "stiffening", "equivalent_diameter", "source")),
}


class SubTable(Table):
    """A table nested in another (``sections = [...]``), located through its parent.

    Parameters
    ----------
    data : dict
        The nested table.
    parent : Table
        The table it sits in.
    key : str
        Its key in the parent.
    index : int, optional
        Position in a list of tables.
    """

    def __init__(self, data, parent: Table, key: str, index: int | None = None):
        super().__init__(data if isinstance(data, dict) else {"_": data}, parent.section,
                         parent.index, parent.file, parent.line)
        if not isinstance(data, dict):
            raise parent.error(f"expected a table {{...}}, got {short(data)}", key)
        self._parent = parent
        self._key = key if index is None else f"{key}[{index}]"

    def where(self, key: str | None = None) -> str:
        """Location: the parent's, then this key path.

        Parameters
        ----------
        key : str, optional
            The key within this nested table.
        """
        inner = self._key + (f".{key}" if key is not None else "")
        return self._parent.where(inner)

    def unknown_key_error(self) -> ModelFileError | None:
        """The parent table's unknown-key error, if it has one (it is named first).

        Returns
        -------
        ModelFileError or None
        """
        return self._parent.unknown_key_error()


def _bool(t: Table, key: str, default: bool) -> bool:
    v = t.raw(key, default)
    if not isinstance(v, bool):
        raise t.error(f"expected true or false, got {short(v)}", key)
    return v


def _spec(table: str, index: int | None, data: dict, primary: bool = True) -> dict:
    return {"table": table, "index": index, "data": data, "primary": primary}


# ------------------------------------------------------------------- materials
def read_material(t: Table, need_density: bool) -> Material | None:
    """``material`` or ``shear_modulus`` (+ ``density``) of a table, or None if absent.

    Parameters
    ----------
    t : Table
        The table.
    need_density : bool
        Refuse ``shear_modulus`` without ``density``.

    Returns
    -------
    Material or None
    """
    name = t.string("material", None)
    g = t.quantity("shear_modulus", "pressure", None, positive=True)
    rho = t.quantity("density", "density", None, positive=True)
    if name is not None:
        if g is not None:
            raise t.error("give 'material' or 'shear_modulus', not both", "shear_modulus")
        if rho is not None:
            raise t.error("'material' sets the density: give 'shear_modulus' and 'density' "
                          "instead of 'material' to use your own", "density")
        try:
            return material(name)
        except ModelError as exc:
            raise t.error(str(exc), "material") from None
    if g is None:
        if rho is not None:
            raise t.error("needs 'shear_modulus' too (or use 'material')", "density")
        return None
    if need_density and rho is None:
        raise t.error("the shaft's own inertia needs 'density' (or use 'material', or set "
                      "'own_inertia = false')", "shear_modulus")
    return Material(g, rho, "given")


# ----------------------------------------------------------------------- shafts
@dataclass
class Expansion:
    """Parts a table expands into, and inertia lumped onto existing stations.

    Attributes
    ----------
    inertias, shafts, gears : list
        New parts.
    lumps : list of (str, float, str)
        Station, inertia (kg*m^2) and text to add to an existing station.
    after, before : str or None
        Where the new stations go in the station list.
    marker : dict or None
        Spec of a table that adds no part of its own (a lumped damper on a station).
    """

    inertias: list = field(default_factory=list)
    shafts: list = field(default_factory=list)
    gears: list = field(default_factory=list)
    lumps: list = field(default_factory=list)     # (station, inertia kg m^2, text)
    after: str | None = None                      # insert the new stations after this one
    marker: dict | None = None                    # spec of a table that adds no part
    before: str | None = None                     # ... or before this one


def shaft_has_geometry(t: Table) -> bool:
    """True if a [[shaft]] table uses geometry keys (and so needs :func:`read_shaft`).

    Parameters
    ----------
    t : Table
        The table being read.
    """
    return any(k in t.data for k in _GEOMETRY_KEYS) or (
        "stiffness" not in t.data and "diameter" in t.data)


def _piece(t: Table, outer_key: str = "diameter") -> Piece:
    L = t.quantity("length", "length", positive=True)
    D = t.quantity(outer_key, "length", positive=True)
    d = t.quantity("inner_diameter", "length", 0.0, minimum=0.0)
    De = t.quantity("end_diameter", "length", D, positive=True)
    de = t.quantity("end_inner_diameter", "length", d, minimum=0.0)
    try:
        return Piece(L, D, De, d, de)
    except ModelError as exc:
        raise t.error(str(exc)) from None


def read_shaft(t: Table) -> Expansion:
    """Read a [[shaft]] given by geometry (``stiffness`` absent).

    Parameters
    ----------
    t : Table
        The table.

    Returns
    -------
    Expansion
        The spring(s), intermediate stations and the inertia lumped to the ends.
    """
    from .damping_keys import relative_damping

    name = t.string("name")
    frm = t.string("from")
    to = t.string("to")
    if t.has("stiffness"):
        raise t.error("give 'stiffness' or the shaft's geometry (length, diameter, "
                      "sections, material ...), not both", "stiffness")
    own = _bool(t, "own_inertia", True)
    elements = t.number("elements", 1, integer=True, minimum=1)
    mat = read_material(t, need_density=own)
    if mat is None:
        raise t.error("a shaft from geometry needs 'material' or 'shear_modulus'",
                      "material")
    diameter = t.quantity("diameter", "length", None, positive=True)
    inner = t.quantity("inner_diameter", "length", 0.0, minimum=0.0)
    if t.has("sections"):
        secs = t.raw("sections")
        for key in ("length", "end_diameter", "end_inner_diameter"):
            if key in t.data:
                raise t.error("with 'sections' give the lengths and diameters inside each "
                              "section (here 'diameter'/'inner_diameter' only name the "
                              "stress section)", key)
        if not isinstance(secs, list) or not secs:
            raise t.error("expected a non-empty list of tables {length = ..., diameter = "
                          "...}", "sections")
        pieces = []
        for i, s in enumerate(secs):
            st = SubTable(s, t, "sections", i)
            pieces.append(_piece(st))
            st.finish()
    else:
        if diameter is None:
            raise t.error("a shaft from geometry needs 'diameter' and 'length' (or "
                          "'sections')", "diameter")
        L = t.quantity("length", "length", positive=True)
        De = t.quantity("end_diameter", "length", diameter, positive=True)
        de = t.quantity("end_inner_diameter", "length", inner, minimum=0.0)
        try:
            pieces = [Piece(L, diameter, De, inner, de)]
        except ModelError as exc:
            raise t.error(str(exc)) from None
    for key, at in (("hub_length_from", 0), ("hub_length_to", -1)):
        h = t.quantity(key, "length", None, positive=True)
        if h is not None:
            p = pieces[at]
            dd, bb = p.at(0.0 if at == 0 else 1.0)
            extra = Piece(comp.hub_penetration(h), dd, dd, bb, bb)
            pieces = [extra] + pieces if at == 0 else pieces + [extra]
    scf = t.number("scf", 1.0, minimum=1.0)
    source = t.string("source", None)
    geo = ShaftGeometry(tuple(pieces), mat)
    k_total = geo.stiffness()
    damping = relative_damping(t, k_total)
    t.finish()
    if diameter is not None and inner >= diameter:
        raise t.error("must be smaller than 'diameter'", "inner_diameter")
    desc = geo.describe()
    hubs = [k for k in ("hub_length_from", "hub_length_to") if k in t.data]
    if hubs:
        desc += "; includes 1/3 penetration into shrink-fit hub(s) (API 684)"
    base = (source + "; " if source else "") + desc
    parts = shaft_parts(name, frm, to, geo, elements=elements, own_inertia=own,
                        damping=damping, diameter=diameter, inner_diameter=inner, scf=scf,
                        source=base, description=desc)
    ex = Expansion()
    ex.shafts = [replace(p, spec=_spec("shaft", t.index, t.data, primary=(i == 0)))
                 for i, p in enumerate(parts.shafts)]
    ex.inertias = [replace(p, spec=_spec("shaft", t.index, t.data, primary=False))
                   for p in parts.inertias]
    ex.lumps = list(parts.lumps)
    ex.after = frm if frm != GROUND else None
    ex.before = to if frm == GROUND and to != GROUND else None
    return ex


# ---------------------------------------------------------------------- inertias
def read_body(st: Table, parent_material: Material | None) -> comp.Body:
    """One body of an ``[[inertia]] geometry`` entry.

    Parameters
    ----------
    st : Table
        The body's table.
    parent_material : Material or None
        The ``[[inertia]]``'s material, used when the body names none.

    Returns
    -------
    Body
    """
    shape = st.string("shape", choices=("disc", "cylinder", "ring", "block", "web", "point"))
    mass = st.quantity("mass", "mass", None, positive=True)
    mat = read_material(st, need_density=False) or parent_material
    kw: dict = {}
    need = {"disc": ("diameter", "length"), "cylinder": ("diameter", "length"),
            "ring": ("diameter", "inner_diameter", "length"),
            "block": ("width", "height", "thickness"), "web": ("width", "height", "thickness"),
            "point": ()}[shape]
    for key in ("diameter", "inner_diameter", "length", "width", "height", "thickness"):
        if key in need:
            if mass is not None and key in ("length", "thickness"):
                kw[key] = st.quantity(key, "length", 0.0, minimum=0.0)
            else:
                kw[key] = st.quantity(key, "length", positive=True)
        elif st.has(key):
            raise st.error(f"is not used by shape {shape!r} (it needs "
                           f"{', '.join(need) or 'mass and offset'})", key)
    kw["offset"] = st.quantity("offset", "length", 0.0, minimum=0.0)
    kw["count"] = st.number("count", 1, integer=True, minimum=1)
    st.finish()
    if mass is None and (mat is None or mat.density is None):
        raise st.error("needs 'mass', or a density ('material', or 'shear_modulus' and "
                       "'density' are not needed: give 'density' on the [[inertia]])")
    if shape == "point" and mass is None:
        raise st.error("a point mass needs 'mass'", "mass")
    return comp.Body(shape, density=None if mat is None else mat.density, mass=mass, **kw)


def read_inertia_geometry(t: Table) -> tuple[float, str]:
    """The inertia of ``[[inertia]] geometry = ...`` (bodies summed), kg*m^2 and source.

    Parameters
    ----------
    t : Table
        The table being read.
    """
    raw = t.raw("geometry")
    items = raw if isinstance(raw, list) else [raw]
    if not items:
        raise t.error("expected a table or a non-empty list of tables", "geometry")
    name = t.string("material", None)
    rho = t.quantity("density", "density", None, positive=True)
    if name is not None and rho is not None:
        raise t.error("give 'material' or 'density', not both", "density")
    mat = None
    if name is not None:
        try:
            mat = material(name)
        except ModelError as exc:
            raise t.error(str(exc), "material") from None
    elif rho is not None:
        mat = Material(0.0, rho, "given density")
    total, texts = 0.0, []
    for i, item in enumerate(items):
        st = SubTable(item, t, "geometry", i if isinstance(raw, list) else None)
        try:
            v = read_body(st, mat).inertia()
        except ModelError as exc:
            if isinstance(exc, ModelFileError):
                raise
            raise st.error(str(exc)) from None
        total += v.value
        texts.append(f"{v.source}: {v.value:.6g} kg*m^2")
    dens = f" ({mat.label}, rho={mat.density:g} kg/m^3)" if mat is not None else ""
    return total, "geometry" + dens + ": " + "; ".join(texts)


# -------------------------------------------------------------------- components
def _per_throw(t: Table, key: str, kind: str, n: int, default=None) -> list:
    v = t.raw(key, default)
    if isinstance(v, list):
        if len(v) != n:
            raise t.error(f"expected one value per throw ({n}), got {len(v)}", key)
        return t.quantity_list(key, kind, length=n)
    if v is None:
        return [None] * n
    return [t.quantity(key, kind, minimum=0.0)] * n


def _stub(t: Table, key: str, mat: Material) -> tuple[float | None, str]:
    if key not in t.data:
        return None, ""
    st = SubTable(t.raw(key), t, key)
    p = _piece(st)
    hub = st.quantity("hub_length", "length", None, positive=True)
    st.finish()
    pieces = [p]
    txt = p.describe()
    if hub is not None:
        pieces.append(Piece(comp.hub_penetration(hub), p.end_diameter, p.end_diameter,
                            p.end_inner_diameter, p.end_inner_diameter))
        txt += f" + 1/3 of {hub:g} m shrink-fit hub"
    return ShaftGeometry(tuple(pieces), mat).stiffness(), txt


def read_crank(t: Table) -> Expansion:
    """A ``[[crank]]`` table: throws, their springs and stubs, their inertias.

    Parameters
    ----------
    t : Table
        The table being read.
    """
    name = t.string("name")
    n = t.number("throws", integer=True, minimum=1)
    mat = read_material(t, need_density=False)
    if mat is None:
        raise t.error("needs 'material' or 'shear_modulus'", "material")
    radius = t.quantity("radius", "length", None, positive=True)
    stroke = t.quantity("stroke", "length", None, positive=True)
    if (radius is None) == (stroke is None):
        raise t.error("give the throw 'radius' or the 'stroke', exactly one", "radius")
    radius = radius if radius is not None else stroke / 2.0
    dims = {k: t.quantity(k, "length", positive=True) for k in (
        "journal_diameter", "journal_length", "pin_diameter", "pin_length", "web_thickness",
        "web_width")}
    jb = t.quantity("journal_bore", "length", 0.0, minimum=0.0)
    pb = t.quantity("pin_bore", "length", 0.0, minimum=0.0)
    formula = t.string("formula", "mean", choices=("mean", "carter", "ker_wilson"))
    try:
        throw = comp.CrankThrow(radius=radius, shear_modulus=mat.shear_modulus,
                                journal_bore=jb, pin_bore=pb, **dims)
        kv = throw.stiffness(formula)
    except ModelError as exc:
        raise t.error(str(exc)) from None
    crank_j = _per_throw(t, "throw_inertia", "inertia", n)
    geo_txt = ""
    if t.has("throw_geometry"):
        if any(j is not None for j in crank_j):
            raise t.error("give 'throw_inertia' or 'throw_geometry', not both",
                          "throw_geometry")
        raw = t.raw("throw_geometry")
        items = raw if isinstance(raw, list) else [raw]
        total, texts = 0.0, []
        for i, item in enumerate(items):
            st = SubTable(item, t, "throw_geometry", i if isinstance(raw, list) else None)
            try:
                v = read_body(st, mat).inertia()
            except ModelError as exc:
                if isinstance(exc, ModelFileError):
                    raise
                raise st.error(str(exc)) from None
            total += v.value
            texts.append(f"{v.source}: {v.value:.6g} kg*m^2")
        crank_j = [total] * n
        geo_txt = " [crank throw from geometry: " + "; ".join(texts) + "]"
    if any(j is None for j in crank_j):
        raise t.error("is missing (rotating inertia of one crank throw, or give "
                      "'throw_geometry')", "throw_inertia")
    rod = _per_throw(t, "rod_mass", "mass", n, 0.0)
    recip = _per_throw(t, "reciprocating_mass", "mass", n, 0.0)
    frac = t.number("rod_rotating_fraction", None, minimum=0.0)
    rod_rot = _per_throw(t, "rod_rotating_mass", "mass", n)
    front = t.string("front", None)
    rear = t.string("rear", None)
    k_front, front_txt = _stub(t, "front_stub", mat)
    k_rear, rear_txt = _stub(t, "rear_stub", mat)
    damping = t.quantity("throw_damping", "damping", 0.0, minimum=0.0)
    source = t.string("source", None)
    t.finish()
    for key, st, stub in (("front_stub", front, k_front), ("rear_stub", rear, k_rear)):
        if stub is not None and st is None:
            raise t.error(f"needs '{key.split('_')[0]}' (the station it joins)", key)
    pre = (source + "; ") if source else ""
    ex = Expansion()
    for i in range(n):
        try:
            v = comp.throw_inertia(crank_j[i], radius, rod[i], recip[i],
                                   rod_rotating_fraction=frac, rod_rotating_mass=rod_rot[i])
        except ModelError as exc:
            raise t.error(str(exc)) from None
        ex.inertias.append(Inertia(f"{name}.{i + 1}", v.value, source=pre + f"throw {i + 1}: "
                                   + v.source + geo_txt,
                                   spec=_spec("crank", t.index, t.data, i == 0)))
    for i in range(n - 1):
        ex.shafts.append(Shaft(f"{name}[{i + 1}-{i + 2}]", f"{name}.{i + 1}", f"{name}.{i + 2}",
                               kv.value, damping, source=pre + kv.source,
                               spec=_spec("crank", t.index, t.data, False)))
    for end, st, stub, txt, throw_st in (("front", front, k_front, front_txt, f"{name}.1"),
                                         ("rear", rear, k_rear, rear_txt, f"{name}.{n}")):
        if st is None:
            continue
        if stub is None:
            k = 2.0 * kv.value
            src = f"half a throw (2 x {kv.value:.6g} N*m/rad, journal centre to throw centre)"
        else:
            k = comp.stub_to_first_throw(stub, kv.value)
            src = (f"stub {txt} ({stub:.6g} N*m/rad) in series with 2 x throw "
                   f"{kv.value:.6g} N*m/rad (seed 002 2.1)")
        a, b = (st, throw_st) if end == "front" else (throw_st, st)
        ex.shafts.append(Shaft(f"{name}[{end}]", a, b, k, 0.0, source=pre + src,
                               spec=_spec("crank", t.index, t.data, False)))
    ex.after = front
    return ex


def read_coupling(t: Table) -> Expansion:
    """A ``[[coupling]]`` table: one Shaft with catalogue stiffness and damping.

    Parameters
    ----------
    t : Table
        The table being read.
    """
    name = t.string("name")
    frm = t.string("from")
    to = t.string("to")
    k = t.quantity("stiffness", "stiffness", positive=True)
    tol = t.raw("tolerance", 0.0)
    if isinstance(tol, list):
        if len(tol) != 2:
            raise t.error("expected a percentage or [minus, plus] percentages", "tolerance")
        minus, plus = tol
    else:
        minus = plus = tol
    for v in (minus, plus):
        if isinstance(v, bool) or not isinstance(v, int | float) or not 0 <= v < 100:
            raise t.error(f"expected percentages within 0..100, got {short(tol)}", "tolerance")
    use = t.string("use", "nominal", choices=("nominal", "min", "max"))
    psi = t.number("relative_damping", None, positive=True)
    M = t.number("dynamic_magnifier", None, positive=True)
    c_given = t.quantity("damping", "damping", None, minimum=0.0)
    w = t.quantity("frequency", "frequency", None, positive=True)
    scf = t.number("scf", 1.0, minimum=1.0)
    source = t.string("source", None)
    t.finish()
    kv = comp.tolerance_band(k, float(minus), float(plus), use)
    given = sum(x is not None for x in (psi, M, c_given))
    if given > 1:
        raise t.error("give one of 'damping', 'relative_damping' and 'dynamic_magnifier'",
                      "damping" if c_given is not None else "relative_damping")
    if c_given is not None or given == 0:
        if w is not None:
            raise t.error("is only used with 'relative_damping' or 'dynamic_magnifier'",
                          "frequency")
        c = c_given or 0.0
        ctxt = "" if c_given is None else f"; damping {c:.6g} N*m*s/rad given"
    else:
        if w is None:
            raise t.error("needs 'frequency' (where psi or M applies: c = k/(M w))",
                          "relative_damping" if psi is not None else "dynamic_magnifier")
        cv = comp.coupling_damping(kv.value, relative_damping=psi, dynamic_magnifier=M,
                                   omega=w)
        c, ctxt = cv.value, "; " + cv.source
    pre = (source + "; ") if source else ""
    ex = Expansion()
    ex.shafts.append(Shaft(name, frm, to, kv.value, c, scf=scf, source=pre + kv.source + ctxt,
                           spec=_spec("coupling", t.index, t.data, True)))
    return ex


def read_damper(t: Table) -> Expansion:
    """A ``[[damper]]`` table: housing and ring joined by the viscous fluid, or lumped.

    Parameters
    ----------
    t : Table
        The table being read.
    """
    name = t.string("name")
    model = t.string("model", "two_mass", choices=("two_mass", "lumped"))
    ih = t.quantity("housing_inertia", "inertia", minimum=0.0)
    ir = t.quantity("ring_inertia", "inertia", positive=True)
    raw_c = t.raw("damping", None)
    w = t.quantity("frequency", "frequency", None, positive=True)
    kf = t.quantity("stiffness", "stiffness", 0.0, minimum=0.0)
    attach = t.string("attach", None)
    source = t.string("source", None)
    if raw_c == "optimum":
        if w is None:
            raise t.error("'optimum' needs 'frequency' (c_opt = I_d w, Den Hartog)",
                          "damping")
        c = comp.damper_optimum_damping(ir, w)
        ctxt = (f"Den Hartog optimum c = I_d w = {ir:.6g} x {w:.6g} = {c:.6g} N*m*s/rad")
    elif raw_c is None:
        raise t.error("is missing: a value or \"optimum\"", "damping")
    else:
        c = t.quantity("damping", "damping", positive=True)
        ctxt = f"fluid damping {c:.6g} N*m*s/rad given"
    t.finish()
    pre = (source + "; ") if source else ""
    ex = Expansion()
    if model == "lumped":
        if w is None:
            raise t.error("a lumped damper needs 'frequency' (I_eqv depends on it)",
                          "frequency")
        if kf:
            raise t.error("a lumped damper has no fluid stiffness", "stiffness")
        j = comp.damper_equivalent_inertia(ih, ir, c, w)
        txt = (f"viscous damper lumped: I_eqv = I_d/(1+(I_d w/c)^2) + I_h = {ir:.6g}/(1+("
               f"{ir:.6g} x {w:.6g}/{c:.6g})^2) + {ih:.6g} (seed 002 eq. 6, ERRATA); {ctxt}")
        if attach is not None:
            ex.lumps.append((attach, j, f"damper {name!r}: {txt}"))
            ex.inertias = []
            # A lumped damper on an existing station adds no station; keep the spec on
            # a marker so dumps can write the table back.
            ex.marker = _spec("damper", t.index, t.data, True)
        else:
            ex.inertias.append(Inertia(name, j, source=pre + txt,
                                       spec=_spec("damper", t.index, t.data, True)))
        return ex
    housing = attach if attach is not None else name
    ring = f"{name}.ring"
    if attach is None:
        ex.inertias.append(Inertia(name, ih, source=pre + "viscous damper housing",
                                   spec=_spec("damper", t.index, t.data, True)))
        ex.inertias.append(Inertia(ring, ir, source=pre + "viscous damper ring (seismic mass)",
                                   spec=_spec("damper", t.index, t.data, False)))
    else:
        ex.lumps.append((attach, ih, f"housing of damper {name!r}"))
        ex.inertias.append(Inertia(ring, ir, source=pre + "viscous damper ring (seismic mass)",
                                   spec=_spec("damper", t.index, t.data, True)))
    ex.shafts.append(Shaft(f"{name}[fluid]", housing, ring, kf, c, source=pre + ctxt,
                           spec=_spec("damper", t.index, t.data, False)))
    ex.after = attach
    return ex


def read_rotor(t: Table) -> Expansion:
    """A ``[[rotor]]`` table: a motor/generator core as ``masses`` stations.

    Parameters
    ----------
    t : Table
        The table being read.
    """
    name = t.string("name")
    J = t.quantity("inertia", "inertia", positive=True)
    n = t.number("masses", integer=True, minimum=1)
    Lc = t.quantity("core_length", "length", positive=True)
    D = t.quantity("shaft_diameter", "length", positive=True)
    d = t.quantity("inner_diameter", "length", 0.0, minimum=0.0)
    mat = read_material(t, need_density=False)
    if mat is None:
        raise t.error("needs 'material' or 'shear_modulus'", "material")
    f = t.number("stiffening", None, positive=True)
    De = t.quantity("equivalent_diameter", "length", None, positive=True)
    source = t.string("source", None)
    t.finish()
    if d >= D:
        raise t.error("must be smaller than 'shaft_diameter'", "inner_diameter")
    if f is not None and De is not None:
        raise t.error("give 'stiffening' or 'equivalent_diameter', not both",
                      "equivalent_diameter")
    if De is not None:
        f = (De**4 - d**4) / (D**4 - d**4)
        ftxt = f"equivalent diameter {De:g} m: factor (De^4-d^4)/(D^4-d^4) = {f:.4g}"
    else:
        f = 1.0 if f is None else f
        ftxt = f"stiffening factor {f:g}"
    GJ = mat.shear_modulus * math.pi * (D**4 - d**4) / 32.0
    js, ks = comp.rotor_masses(J, n, Lc, GJ, f)
    pre = (source + "; ") if source else ""
    ex = Expansion()
    for i, j in enumerate(js):
        ex.inertias.append(Inertia(f"{name}.{i + 1}", j, source=pre + f"rotor core slice "
                                   f"{i + 1} of {n} ({J:.6g} kg*m^2 / {n})",
                                   spec=_spec("rotor", t.index, t.data, i == 0)))
    for i, k in enumerate(ks):
        ex.shafts.append(Shaft(f"{name}[{i + 1}-{i + 2}]", f"{name}.{i + 1}", f"{name}.{i + 2}",
                               k, source=pre + f"rotor core between slice centres, L={Lc / n:g} m"
                               f", base shaft D={D:g} m, {mat.describe()}, {ftxt} "
                               "(seed 002 section 5)",
                               spec=_spec("rotor", t.index, t.data, False)))
    return ex


_READERS = {"crank": read_crank, "coupling": read_coupling, "damper": read_damper,
            "rotor": read_rotor}


# ----------------------------------------------------------------- assembling
def assemble_parts(inertias: list, shafts: list, gears: list, expansions: list,
                   component_tables: dict[str, list[Table]],
                   raw: dict[str, list[dict]] | None = None) -> tuple[list, list, list, bool]:
    """Merge plain parts, shaft expansions and components into the train's part lists.

    Parameters
    ----------
    inertias, shafts, gears : list
        Parts read from [[inertia]], [[shaft]] (plain), [[gear]], each with the index
        of its table (``(index, part)``).
    expansions : list of (int, Expansion)
        [[shaft]] tables given by geometry, with their index.
    component_tables : dict
        Table name -> list of Table, for :data:`COMPONENT_TABLES`.
    raw : dict, optional
        Table name -> the tables as written (the specs of plain parts); default: the
        parts' values in SI.

    Returns
    -------
    inertias, shafts, gears : list
        The parts, each with a spec when ``spec_mode``.
    spec_mode : bool
        True if anything was derived (then every part carries its spec so the file
        round-trips).
    """
    comps = [(name, _READERS[name](t)) for name, tabs in component_tables.items()
             for t in tabs]
    spec_mode = bool(expansions or comps)
    if not spec_mode:
        return ([p for _, p in inertias], [p for _, p in shafts], [p for _, p in gears],
                False)

    def with_spec(table, i, p):
        if p.spec is not None:
            return p
        data = raw[table][i] if raw is not None else _raw(p)
        return replace(p, spec=_spec(table, i, data))

    out_i = [with_spec("inertia", i, p) for i, p in inertias]
    # shafts in table order: plain ones and expanded ones
    by_index: dict[int, list] = {i: [with_spec("shaft", i, p)] for i, p in shafts}
    for i, ex in expansions:
        by_index[i] = ex.shafts
    out_s = [s for i in sorted(by_index) for s in by_index[i]]
    out_g = [with_spec("gear", i, p) for i, p in gears]
    lumps: list = []
    markers: list = []
    for _, ex in expansions:
        lumps += ex.lumps
        _insert(out_i, ex.inertias, ex.after, ex.before)
    for _, ex in comps:
        lumps += ex.lumps
        out_s += ex.shafts
        _insert(out_i, ex.inertias, ex.after)
        if getattr(ex, "marker", None) is not None:
            markers.append(ex.marker)
    names = {p.name: k for k, p in enumerate(out_i)}
    _check_refs(component_tables, names)
    for station, j, text in lumps:
        if station not in names:
            continue  # the Train reports the unknown station
        k = names[station]
        p = out_i[k]
        out_i[k] = replace(p, inertia=p.inertia + j,
                           source=f"{p.source}; + {j:.6g} kg*m^2 {text}")
    if markers:
        # Lumped dampers on existing stations: remember their tables on the first part.
        p = out_i[0]
        extra = dict(p.spec)
        extra["markers"] = tuple(markers)
        out_i[0] = replace(p, spec=extra)
    return out_i, out_s, out_g, True


def relocate(exc: ModelError, *part_lists) -> None:
    """Point a Train error about a generated part at the table that generated it.

    Parameters
    ----------
    exc : ModelError
        The Train's error (its ``part`` attributes are updated).
    *part_lists
        The inertia, shaft and gear lists given to the Train.


    The Train names the offending part and its index in the Train's own lists; for a
    part with a ``spec`` (geometry, components) the table and index of the spec are
    the place in the file.
    """
    name = getattr(exc, "part", None)
    if name is None:
        return
    for parts in part_lists:
        for p in parts:
            if getattr(p, "name", None) == name and getattr(p, "spec", None) is not None:
                exc.part_kind = p.spec["table"]
                exc.part_index = p.spec["index"]
                return


_REFS = {"crank": ("front", "rear"), "coupling": ("from", "to"), "damper": ("attach",)}


def _check_refs(component_tables: dict, names: dict) -> None:
    """Station names in component tables must exist (message at the component's table)."""
    from ..errors import did_you_mean

    for tab, keys in _REFS.items():
        for t in component_tables.get(tab, []):
            for key in keys:
                v = t.data.get(key)
                if isinstance(v, str) and v != GROUND and v not in names:
                    more = did_you_mean(v, names)
                    raise t.error(f"no inertia is called {short(v)}{more}", key)


def _insert(out: list, new: list, after: str | None, before: str | None = None) -> None:
    if not new:
        return
    at = len(out)
    for k, p in enumerate(out):
        if after is not None and p.name == after:
            at = k + 1
            break
        if after is None and before is not None and p.name == before:
            at = k
            break
    out[at:at] = new


def _raw(p) -> dict:
    """A plain part as the table a user would have written (SI numbers)."""
    if isinstance(p, Inertia):
        d = {"name": p.name, "inertia": p.inertia}
        if p.damping:
            d["damping"] = p.damping
    elif isinstance(p, Shaft):
        d = {"name": p.name, "from": p.from_, "to": p.to, "stiffness": p.stiffness}
        if p.damping:
            d["damping"] = p.damping
        if p.diameter is not None:
            d["diameter"] = p.diameter
        if p.inner_diameter:
            d["inner_diameter"] = p.inner_diameter
        if p.scf != 1.0:
            d["scf"] = p.scf
    else:
        assert isinstance(p, Gear)
        d = {"name": p.name, "from": p.from_, "to": p.to, "ratio": p.ratio}
        if p.mesh_stiffness is not None:
            d["mesh_stiffness"] = p.mesh_stiffness
        if p.mesh_damping:
            d["mesh_damping"] = p.mesh_damping
    if p.source != "given":
        d["source"] = p.source
    return d


def chain_order(inertias: list, shafts: list, gears: list) -> list | None:
    """Stations along the train if it is a simple chain, else None.

    Parameters
    ----------
    inertias, shafts, gears : list
        The parts.

    Returns
    -------
    list of str or None
        Station names along the chain, oriented as most connections run (``from`` to
        ``to``), or with the first listed station as early as possible.
    """
    names = [p.name for p in inertias]
    adj: dict[str, list[str]] = {n: [] for n in names}
    for c in list(shafts) + list(gears):
        if GROUND in (c.from_, c.to) or c.from_ not in adj or c.to not in adj:
            continue
        adj[c.from_].append(c.to)
        adj[c.to].append(c.from_)
    if any(len(v) > 2 for v in adj.values()) or len(names) < 2:
        return None
    ends = [n for n in names if len(adj[n]) == 1]
    if len(ends) != 2:
        return None
    pos = {n: i for i, n in enumerate(names)}

    def walk(start):
        order, prev, cur = [start], None, start
        while True:
            nxt = [m for m in adj[cur] if m != prev]
            if not nxt:
                return order
            prev, cur = cur, nxt[0]
            order.append(cur)

    a = walk(ends[0])
    if len(a) != len(names):
        return None
    # Orient along the connections (most run from -> to), then so that the first
    # listed station comes as early as possible.
    b = a[::-1]
    at = {n: i for i, n in enumerate(a)}
    fwd = sum(1 if at[c.from_] < at[c.to] else -1 for c in list(shafts) + list(gears)
              if c.from_ in at and c.to in at)
    if fwd != 0:
        return a if fwd > 0 else b
    first = names[0]
    return a if a.index(first) < b.index(first) or (
        a.index(first) == b.index(first) and pos[a[0]] <= pos[b[0]]) else b


def spec_tables(train) -> dict[str, list] | None:
    """The tables to write for a train read in spec mode (see :func:`assemble_parts`).

    Parameters
    ----------
    train : Train
        A train read from a file.
    """
    parts = list(train.inertias) + list(train.shafts) + list(train.gears)
    if not parts or not any(p.spec is not None for p in parts):
        return None
    found: dict[str, dict] = {}
    plain: dict[str, list] = {}
    for p in parts:
        sp = p.spec
        if sp is None:
            tab = ("inertia" if isinstance(p, Inertia) else "shaft" if isinstance(p, Shaft)
                   else "gear")
            plain.setdefault(tab, []).append(_raw(p))
            continue
        for m in (sp,) + tuple(sp.get("markers", ())):
            if m["primary"]:
                found.setdefault(m["table"], {})[m["index"]] = m["data"]
    out: dict[str, list] = {}
    for tab in ("inertia", "shaft", "gear", *COMPONENT_TABLES):
        rows = [found[tab][i] for i in sorted(found.get(tab, {}))] + plain.get(tab, [])
        if rows:
            out[tab] = rows
    return out
