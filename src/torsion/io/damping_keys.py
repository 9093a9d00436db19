"""Damping keys of ``[[shaft]]``, ``[[inertia]]`` and ``[damping]`` (docs/model-format-damping.md),
read from :mod:`torsion.model.schema.damping` into :mod:`torsion.model.damping`, which checks."""

from __future__ import annotations

from types import SimpleNamespace

from ..errors import ModelFileError
from ..model.damping import MaxwellElement, ModalDamping, RayleighDamping
from ..model.damping_shaft import ShaftDamping
from ..model.schema.damping import (
    DAMPING_RULES,
    DAMPING_SCHEMA,
    INERTIA_DAMPING,
    SHAFT_DAMPING,
    SHAFT_DAMPING_RULES,
)
from ..model.schema.field import Rule
from .key_rules import check_rules
from .schema import keys, read_inline, read_source, read_table, write_fields
from .tables import Table, call, plain_table

_INERTIA_RULE = (Rule("one_of", tuple(f.key for f in INERTIA_DAMPING)),)
#: Every key the ``[damping]`` table may hold (of any type).
_DAMPING_KEYS = frozenset().union(*map(keys, DAMPING_SCHEMA.values()))


def _shaft_damping(t: Table, stiffness: float) -> ShaftDamping:
    """A ``[[shaft]]``'s damping keys by :meth:`ShaftDamping.from_keys` (stiffness N*m/rad)."""
    check_rules(t, SHAFT_DAMPING_RULES)
    return call(t, ShaftDamping.from_keys, stiffness, t.name or "shaft",
                **read_source(t, SHAFT_DAMPING, None))


def _station_damping(t: Table) -> dict:
    """An ``[[inertia]]``'s damping keys as keyword arguments of its class: ``damping``
    (also made by ``cylinder_damping``) or ``damping_law`` (by ``propeller_damping``)."""
    check_rules(t, _INERTIA_RULE)       # the nested tables name their unknown keys first:
    return {**read_source(t, INERTIA_DAMPING[:1], None), **{
        f.name: read_inline(t, f.key, f.fields, f.make) for f in INERTIA_DAMPING[1:]
        if t.has(f.key)}}


def _read_damping(data: dict, source: str, lines) -> RayleighDamping | ModalDamping | None:
    """The ``[damping]`` table (system-level damping), or None."""
    if "damping" not in data:
        return None
    if isinstance(data["damping"], list):
        raise ModelFileError(f"{source}: 'damping' must be a single table: write "
                             "[damping], not [[damping]]")
    t = plain_table(data, "damping", source, lines, _DAMPING_KEYS)
    kind = "damping." + t.string("type", choices=("rayleigh", "modal"))
    cls = RayleighDamping if kind == "damping.rayleigh" else ModalDamping
    skip = ("ratios",) if cls is ModalDamping and t.raw("ratios", None) == [] else ()  # ok: 'ratio'
    return read_table(t, DAMPING_SCHEMA[kind], cls, DAMPING_RULES[kind], skip=skip)


def _write_shaft_damping(shaft) -> dict:
    """A Shaft's damping keys (those :meth:`ShaftDamping.from_keys` reads back)."""
    law, tab = getattr(shaft, "damping_law", None), getattr(shaft, "dynamic_table", None)
    kw = ({"damping": shaft.damping or None} if law is None else
          {law.kind: law.value, "damping_frequency": law.frequency})
    if isinstance(tab, MaxwellElement):
        kw.update(maxwell_stiffness=tab.stiffness, maxwell_damping=tab.damping)
    elif tab is not None:
        kw.update({"table_frequency": tab.frequency, "table_stiffness": tab.stiffness,
                   f"table_{tab.damping_kind}": tab.damping})
    kw = {k: tuple(v) if hasattr(v, "__len__") else v for k, v in kw.items() if v is not None}
    return write_fields(SimpleNamespace(**kw), [f for f in SHAFT_DAMPING if f.key in kw])
