"""Model-file keys for geometry and components (``docs/model-format.md``, last section).

The meaning lives in the model: a ``[[shaft]]`` without ``stiffness`` is a
:class:`~torsion.model.geometry.GeometricShaft`, and ``[[crank]]``, ``[[coupling]]``,
``[[damper]]``, ``[[rotor]]`` are :class:`~torsion.model.components.Crank`,
:class:`~torsion.model.components.Coupling`,
:class:`~torsion.model.components.ViscousDamper` and
:class:`~torsion.model.components.MotorRotor`; the Train expands them.  This module
only translates: it reads each table into its model object (the plain keys through
the schema, :mod:`torsion.io.schema`) and writes a model object back as its table.
``[[inertia]] geometry = {...}`` (rigid bodies summed) is read into an inertia value
with its source text.
"""

from __future__ import annotations

from dataclasses import replace

from ..model import components as comp
from ..model.geometry import GeometricShaft, Material, material
from ..model.schema import BODY_DIMENSIONS, BODY_FIELDS, BODY_SHAPES, STUB_FIELDS
from .material_keys import (  # noqa: F401  (re-exported)
    _need_material,
    _piece,
    _write_piece,
    read_material,
)
from .nonlinear_keys import (
    NONLINEAR_READERS,
    NONLINEAR_TABLES,
    read_coupling_tables,
    write_coupling_tables,
    write_nonlinear,
)
from .schema import SCHEMA, keys, read_fields, write_fields, write_material
from .tables import SubTable, Table, call  # noqa: F401  (SubTable: re-exported)

#: Component tables this module reads, with what they are for.
COMPONENT_TABLES = {
    "crank": "crankshaft throws from dimensions (Carter / Ker Wilson) with running gear",
    "coupling": "a coupling from catalogue data (stiffness tolerance, psi or M)",
    "damper": "a viscous (Houdaille) damper: housing, ring and fluid",
    "rotor": "a motor/generator rotor core as several masses",
    "pendulum_absorber": "a centrifugal pendulum absorber tuned to an order",
    **NONLINEAR_TABLES,  # [[dmf]], [[clutch]], [[broadband_damper]]
}

#: The geometry keys a ``[[shaft]]`` may hold besides the plain ones.
SHAFT_GEOMETRY_KEYS = keys("shaft_geometry")
#: The keys only a ``[[shaft]]`` given by geometry holds (any one makes it one).
_GEOMETRY_KEYS = SHAFT_GEOMETRY_KEYS - keys("shaft")
#: The geometry keys an ``[[inertia]]`` may hold.
INERTIA_GEOMETRY_KEYS = frozenset(("geometry", "material", "density"))
#: Every key each component table may hold (for naming unknown keys first).
COMPONENT_KEYS: dict[str, frozenset] = {k: keys(k) for k in COMPONENT_TABLES}


def shaft_has_geometry(t: Table) -> bool:
    """True if a [[shaft]] table uses geometry keys (and so needs :func:`read_shaft`).

    Parameters
    ----------
    t : Table
        The table being read.
    """
    return any(k in t.data for k in _GEOMETRY_KEYS) or (
        "stiffness" not in t.data and "diameter" in t.data)


# ----------------------------------------------------------------------- shafts
def read_shaft(t: Table) -> GeometricShaft:
    """Read a [[shaft]] given by geometry (``stiffness`` absent).

    Parameters
    ----------
    t : Table
        The table.

    Returns
    -------
    GeometricShaft
    """
    from .damping_keys import shaft_damping

    if t.has("stiffness"):
        raise t.error("give 'stiffness' or the shaft's geometry (length, diameter, "
                      "sections, material ...), not both", "stiffness")
    kw = read_fields(t, SCHEMA["shaft_geometry"], GeometricShaft)
    own = kw.get("own_inertia", True)
    mat = read_material(t, need_density=own)
    if mat is None:
        raise t.error("a shaft from geometry needs 'material' or 'shear_modulus'",
                      "material")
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
        if "diameter" not in kw:
            raise t.error("a shaft from geometry needs 'diameter' and 'length' (or "
                          "'sections')", "diameter")
        pieces = [_piece(t)]
    kw.update(sections=tuple(pieces), material=mat)
    probe = call(t, GeometricShaft, **kw)
    d = shaft_damping(t, probe.geometry().stiffness())
    t.finish()
    if d.table is not None or (d.law is not None and d.law.frequency is None):
        key = d.law.kind if d.law is not None else next(
            k for k in ("table_frequency", "maxwell_stiffness") if k in t.data)
        raise t.error("frequency-dependent damping (a law at the excitation frequency, a "
                      "table or a Maxwell element) is only read for a [[shaft]] with an "
                      "explicit 'stiffness'; here give 'damping' or the law with a "
                      "'damping_frequency'", key)
    if d.law is not None:
        kw["damping_law"] = d.law
    elif d.coefficient:
        kw["damping"] = d.coefficient
    return call(t, GeometricShaft, **kw)


def write_shaft(s: GeometricShaft) -> dict:
    """A :class:`GeometricShaft` as its ``[[shaft]]`` table (SI values).

    Parameters
    ----------
    s : GeometricShaft
        The shaft.

    Returns
    -------
    dict
    """
    out = {"name": s.name, "from": s.from_, "to": s.to, **write_material(s.material)}
    p = s.sections[0]
    if len(s.sections) == 1 and s.diameter == p.diameter and s.inner_diameter == \
            p.inner_diameter:
        out.update(_write_piece(p))
    else:
        out["sections"] = [_write_piece(q) for q in s.sections]
        if s.diameter is not None:
            out["diameter"] = s.diameter
        if s.inner_diameter:
            out["inner_diameter"] = s.inner_diameter
    out.update(write_fields(s, [f for f in SCHEMA["shaft_geometry"] if f.key not in (
        "name", "from", "to", "diameter", "inner_diameter")]))
    from .damping_keys import write_shaft_damping

    return {**out, **write_shaft_damping(s)}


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
    kw = read_fields(st, BODY_FIELDS[:2], None)
    shape, mass = kw["shape"], kw.get("mass")
    if "density" in st.data and not ({"material", "shear_modulus"} & set(st.data)):
        mat = Material(0.0, st.quantity("density", "density", positive=True), "given density")
    else:
        mat = read_material(st, need_density=False) or parent_material
    need = BODY_SHAPES[shape]
    for f in BODY_DIMENSIONS:
        if f.key in need:
            if mass is not None and f.key in ("length", "thickness"):  # 0 allowed
                f = replace(f, positive=False, minimum=0.0, required=False)  # noqa: PLW2901
            kw.update(read_fields(st, (f,), None))
        elif st.has(f.key):
            raise st.error(f"is not used by shape {shape!r} (it needs "
                           f"{', '.join(need) or 'mass and offset'})", f.key)
    kw.update(read_fields(st, BODY_FIELDS[2:], None))
    st.finish()
    if mass is None and (mat is None or mat.density is None):
        raise st.error("needs 'mass' or a density: 'material' or 'density' on the body or "
                       "on the [[inertia]] ('shear_modulus' is not needed)")
    if shape == "point" and mass is None:
        raise st.error("a point mass needs 'mass'", "mass")
    return comp.Body(density=None if mat is None else mat.density, **kw)


def read_inertia_geometry(t: Table) -> tuple[tuple, Material | None]:
    """The bodies of ``[[inertia]] geometry = ...`` and the station's material.

    Parameters
    ----------
    t : Table
        The table being read.

    Returns
    -------
    bodies : tuple of Body
    material : Material or None
    """
    name = t.string("material", None)
    rho = t.quantity("density", "density", None, positive=True)
    if name is not None and rho is not None:
        raise t.error("give 'material' or 'density', not both", "density")
    mat = None if rho is None else Material(0.0, rho, "given density")
    if name is not None:
        mat = call(t, material, name, at_key="material")
    return _bodies(t, "geometry", mat), mat


def write_inertia_geometry(p: comp.BodyInertia) -> dict:
    """A :class:`~torsion.model.components.BodyInertia` as its ``[[inertia]]`` keys.

    Parameters
    ----------
    p : BodyInertia
        The station.

    Returns
    -------
    dict
    """
    out: dict = {"name": p.name,
                 "geometry": [_write_body(b, p.material) for b in p.bodies]}
    mat = p.material
    if mat is not None:
        out.update({"density": mat.density} if mat.label == "given density"
                   else {"material": mat.label})
    if p.damping:
        out["damping"] = p.damping
    if p.source:
        out["source"] = p.source
    return out


# -------------------------------------------------------------------- components
def _stub(t: Table, key: str) -> comp.Stub | None:
    if not t.has(key):
        return None
    st = SubTable(t.raw(key), t, key)
    piece = _piece(st)
    hub = read_fields(st, STUB_FIELDS[-1:], None).get("hub_length")
    st.finish()
    return comp.Stub(piece, hub)


def _bodies(t: Table, key: str, mat: Material | None) -> tuple:
    raw = t.raw(key)
    items = raw if isinstance(raw, list) else [raw]
    if not items:
        raise t.error("expected a table or a non-empty list of tables", key)
    out = []
    for i, item in enumerate(items):
        st = SubTable(item, t, key, i if isinstance(raw, list) else None)
        out.append(call(st, read_body, st, mat))
        call(st, out[-1].inertia)
    return tuple(out)


def _read_crank(t: Table) -> comp.Crank:
    """A ``[[crank]]`` table as a :class:`~torsion.model.components.Crank`."""
    t.string("name")
    t.number("throws", integer=True, minimum=1)
    mat = _need_material(t)
    radius = t.quantity("radius", "length", None, positive=True)
    stroke = t.quantity("stroke", "length", None, positive=True)
    if (radius is None) == (stroke is None):
        raise t.error("give the throw 'radius' or the 'stroke', exactly one", "radius")
    kw = read_fields(t, SCHEMA["crank"], comp.Crank, skip=("radius",))
    kw.update(material=mat, radius=radius if radius is not None else stroke / 2.0)
    if t.has("throw_geometry"):
        if "throw_inertia" in kw:
            raise t.error("give 'throw_inertia' or 'throw_geometry', not both",
                          "throw_geometry")
        kw["throw_geometry"] = _bodies(t, "throw_geometry", mat)
    for key in ("front_stub", "rear_stub"):
        kw[key] = _stub(t, key)
    t.finish()
    return call(t, comp.Crank, **kw)


def _read_coupling(t: Table) -> comp.Coupling:
    """A ``[[coupling]]`` table as a :class:`~torsion.model.components.Coupling`."""
    kw = read_fields(t, SCHEMA["coupling"], comp.Coupling)
    if t.has("tolerance"):
        tol = t.raw("tolerance")
        kw["tolerance"] = tuple(tol) if isinstance(tol, list) else tol
    kw.update(read_coupling_tables(t))
    t.finish()
    return call(t, comp.Coupling, **kw)


def _read_damper(t: Table) -> comp.ViscousDamper:
    """A ``[[damper]]`` table as a :class:`~torsion.model.components.ViscousDamper`."""
    kw = read_fields(t, SCHEMA["damper"], comp.ViscousDamper)
    raw_c = t.raw("damping", None)
    if raw_c == "optimum":
        kw["damping"] = raw_c
    elif raw_c is None:
        raise t.error("is missing: a value or \"optimum\"", "damping")
    else:
        kw["damping"] = t.quantity("damping", "damping", positive=True)
    t.finish()
    return call(t, comp.ViscousDamper, **kw)


def _read_rotor(t: Table) -> comp.MotorRotor:
    """A ``[[rotor]]`` table as a :class:`~torsion.model.components.MotorRotor`."""
    mat = _need_material(t)
    kw = read_fields(t, SCHEMA["rotor"], comp.MotorRotor)
    kw["material"] = mat
    t.finish()
    return call(t, comp.MotorRotor, **kw)


def _read_pendulum_absorber(t: Table) -> comp.PendulumAbsorber:
    """A ``[[pendulum_absorber]]`` table as a :class:`~torsion.model.pendulum.PendulumAbsorber`."""
    kw = read_fields(t, SCHEMA["pendulum_absorber"], comp.PendulumAbsorber)
    t.finish()
    return call(t, comp.PendulumAbsorber, **kw)


#: The reader of each component table.
READERS = {"crank": _read_crank, "coupling": _read_coupling, "damper": _read_damper,
           "rotor": _read_rotor, "pendulum_absorber": _read_pendulum_absorber,
           **NONLINEAR_READERS}


def _write_body(b: comp.Body, parent: Material | None) -> dict:
    out: dict = {"shape": b.shape, **write_fields(b, BODY_FIELDS[1:2])}
    out.update({key: getattr(b, key) for key in BODY_SHAPES[b.shape]})
    out.update(write_fields(b, BODY_FIELDS[2:]))
    if b.density is not None and (parent is None or b.density != parent.density):
        out["density"] = b.density
    return out


def write_component(c) -> tuple[str, dict]:
    """A component as its model-file table (SI values, defaults left out).

    Parameters
    ----------
    c : Crank, Coupling, ViscousDamper or MotorRotor
        The component.

    Returns
    -------
    table : str
        The table's name (``"crank"`` ...).
    data : dict
        Its keys.
    """
    table = c.table
    if table in NONLINEAR_READERS:
        return table, write_nonlinear(c)
    out = write_fields(c, SCHEMA[table])
    if hasattr(c, "material"):
        out.update(write_material(c.material))
    if table == "crank":
        if c.throw_geometry:
            out["throw_geometry"] = [_write_body(b, c.material) for b in c.throw_geometry]
        for key in ("front_stub", "rear_stub"):
            stub = getattr(c, key)
            if stub is not None:
                out[key] = {**_write_piece(stub.piece), **write_fields(stub, STUB_FIELDS[-1:])}
    elif table == "coupling":
        if c.tolerance != (0.0, 0.0):
            minus, plus = c.tolerance
            out["tolerance"] = minus if minus == plus else [minus, plus]
        out.update(write_coupling_tables(c))
    elif table == "damper":
        out["damping"] = c.damping if c.damping == "optimum" else float(c.damping)
    return table, out
