"""Geometry and component tables (``docs/model-format.md``, last section), read by their
declarations (:data:`torsion.model.schema.SCHEMA`, ``RULES``) into the model objects that
check them, and written back from them."""

from __future__ import annotations

from ..model import components as comp
from ..model.geometry import GeometricShaft, Material, Piece
from ..model.schema import (
    GEOMETRY,
    GEOMETRY_KEYS,
    PIECE_FIELDS,
    RULES,
    SCHEMA,
    SECTIONS,
    STUB_FIELDS,
)
from ..model.schema.train import MATERIAL_FIELDS
from .damping_keys import _shaft_damping, _station_damping, _write_shaft_damping
from .key_rules import check_rules
from .schema import read_fields, read_table, write_fields, write_material
from .tables import Table, call

#: Component tables (in reading order), with their classes' summaries.
_COMPONENT_TABLES = {k: " ".join(comp.COMPONENTS[k].__doc__.split("\n\n")[0].split())
                     for k in ("crank", "coupling", "damper", "rotor", "pendulum_absorber",
                               "dmf", "clutch", "broadband_damper")}
#: An ``[[inertia]]`` given by ``geometry``: its keys besides the material and damping.
_BODY_INERTIA = (SCHEMA["inertia"][0], GEOMETRY, SCHEMA["inertia"][-1])


def _material(t: Table):
    """The table's material keys (rules checked before) as a :class:`Material`, or None."""
    return call(t, Material.from_keys, **read_fields(t, MATERIAL_FIELDS, None))


def _read_shaft(t: Table) -> GeometricShaft | None:
    """A [[shaft]] given by geometry (a geometry key, or a diameter and no stiffness), else None."""
    if not any(k in t.data for k in GEOMETRY_KEYS) and (
            "stiffness" in t.data or "diameter" not in t.data):
        return None
    check_rules(t, RULES["shaft_geometry"])
    kw = {**read_fields(t, SCHEMA["shaft_geometry"], GeometricShaft),
          **read_fields(t, (SECTIONS,), None), "material": _material(t)}
    if "sections" not in kw:
        kw["sections"] = (call(t, Piece, **read_fields(t, PIECE_FIELDS, Piece)),)
    d = _shaft_damping(t, call(t, GeometricShaft, **kw).geometry().stiffness())
    t.finish()
    return call(t, GeometricShaft, **kw, **call(t, d.shared))


def _write_shaft(s: GeometricShaft) -> dict:
    """A :class:`GeometricShaft` as its ``[[shaft]]`` table (SI values)."""
    fields = SCHEMA["shaft_geometry"]
    out = {**write_fields(s, fields[:3]), **write_material(s.material)}
    p, rest = s.sections[0], write_fields(s, fields[3:])
    if len(s.sections) == 1 and (s.diameter, s.inner_diameter) == (p.diameter,
                                                                    p.inner_diameter):
        out.update(write_fields(p, PIECE_FIELDS))   # a uniform shaft: its piece's keys
        rest = {k: v for k, v in rest.items() if k not in ("diameter", "inner_diameter")}
    else:
        out.update(write_fields(s, (SECTIONS,)))
    return {**out, **rest, **_write_shaft_damping(s)}


def _read_inertia(t: Table) -> comp.BodyInertia:
    """An ``[[inertia]]`` given by ``geometry = ...`` (rigid bodies, summed)."""
    check_rules(t, RULES["inertia_geometry"])
    return read_table(t, _BODY_INERTIA, comp.BodyInertia, material=_material(t),
                      **_station_damping(t))


def _write_body(b: comp.Body, parent: Material | None) -> dict:
    out = write_fields(b, GEOMETRY.fields)
    if parent is not None and b.density == parent.density:
        out.pop("density", None)   # the table's
    return out


def _write_inertia(p: comp.BodyInertia) -> dict:
    """A :class:`~torsion.model.components.BodyInertia` as its ``[[inertia]]`` keys."""
    mat = p.material
    out: dict = {"name": p.name, "geometry": [_write_body(b, mat) for b in p.bodies]}
    if mat is not None:
        out |= {"density": mat.density} if mat.label == "given density" else {"material": mat.label}
    return {**out, **write_fields(p, _BODY_INERTIA[2:])}


def _read_component(table: str, t: Table):
    """A component table by its declared keys and its special ones."""
    check_rules(t, RULES.get(table, ()))
    extra = {"material": _material(t)} if table in ("crank", "rotor") else {}
    if table == "crank" and t.has("stroke"):
        extra["radius"] = t.quantity("stroke", "length", positive=True) / 2.0
    if table == "coupling" and t.has("tolerance"):
        extra["tolerance"] = t.raw("tolerance")   # a number or [minus, plus]: Coupling checks
    return read_table(t, SCHEMA[table], comp.COMPONENTS[table], skip=tuple(extra),
                      **extra)


def _write_component(c) -> tuple[str, dict]:
    """A component as ``(table name, its keys)`` (SI values, defaults left out)."""
    table = c.table
    out = write_fields(c, SCHEMA[table])
    if table in ("crank", "rotor"):
        out.update(write_material(c.material))
    if table == "crank":
        if c.throw_geometry:
            out["throw_geometry"] = [_write_body(b, c.material) for b in c.throw_geometry]
        for key in ("front_stub", "rear_stub"):
            stub = getattr(c, key)
            if stub is not None:
                out[key] = {**write_fields(stub.piece, PIECE_FIELDS),
                            **write_fields(stub, STUB_FIELDS[-1:])}
    elif table == "coupling" and c.tolerance != (0.0, 0.0):
        minus, plus = c.tolerance
        out["tolerance"] = minus if minus == plus else [minus, plus]
    return table, out
