"""``[[limit]]`` tables (docs/model-format-limits.md): a criterion of ``type``, declared in
:data:`torsion.criteria.schema.LIMIT_SCHEMA`; the part names are checked against the train
here, the values by the criteria (:data:`torsion.criteria.CRITERIA`)."""

from __future__ import annotations

from ..criteria import CRITERIA, DEMA_COMBINED, DEMA_PER_ORDER
from ..criteria.schema import LIMIT_PARTS, LIMIT_RULES, LIMIT_SCHEMA
from ..errors import did_you_mean
from ..model.train import Train
from .key_rules import check_rules
from .schema import read_source, write_fields
from .tables import Table, call

#: The values a type fixes (``dema``: a StressLimit of the DEMA stresses).
_FIXED = {"dema": {"per_order": DEMA_PER_ORDER, "combined": DEMA_COMBINED, "label": "DEMA"}}


def _fields(kind: str) -> tuple:
    return LIMIT_SCHEMA[f"limit.{kind}"] + LIMIT_SCHEMA["limit"]


def _read_limit(t: Table, train: Train):
    """The criterion of a ``[[limit]]`` table (the parts it names checked in ``train``)."""
    kind = t.string("type", choices=list(CRITERIA))
    check_rules(t, LIMIT_RULES.get(kind, ()))
    ends = kind == "twist" and t.has("from")
    kw = read_source(t, _fields(kind), CRITERIA[kind], skip=("between",) if ends else ())
    if ends:
        kw["between"] = (t.string("from"), t.string("to"))
    if kind == "iacs_m68":
        kw["ck"] = t.raw("ck")      # a number or a design feature (IacsM68Limit checks)
    r = kw.get("range")
    if r is not None and not r[0] < r[1]:
        raise t.error("expected [low, high] with low < high", "range")
    _check_parts(t, train, kind, kw)
    t.finish()
    return call(t, CRITERIA[kind], **kw, **_FIXED.get(kind, {}))


def _check_parts(t: Table, train: Train, kind: str, kw: dict) -> None:
    """The names of :data:`~torsion.criteria.schema.LIMIT_PARTS` against the train."""
    shafts = {s.name: s for s in train.shafts}
    for key, what in LIMIT_PARTS[kind].items():
        if not t.has(key):
            continue
        names = {"station": train.station_names, "gear": [g.name for g in train.gears],
                 "element": list(shafts) + [g.name for g in train.gears if not g.rigid]
                 }.get(what, list(shafts))
        word = "shaft" if what == "section" else what
        v = t.raw(key)
        for x in [v] if isinstance(v, str) else v:
            if x not in names:
                raise t.error(f"no {word} called {x!r}{did_you_mean(x, names, cutoff=0.5)}; "
                              f"{word}s: {', '.join(names) or '-'}", key)
        if what == "section" and shafts[v].diameter is None and "diameter" not in kw:
            if any(f.key == "diameter" for f in _fields(kind)):    # its own 'diameter'
                raise t.error(f"shaft {v!r} has no 'diameter': give 'diameter' here or in "
                              "its [[shaft]]", "diameter")
            raise t.error(f"shaft {v!r} has no 'diameter', so no stress: give 'diameter' in "
                          "its [[shaft]]", key)


def _write_limits(limits) -> list[dict]:
    """The ``[[limit]]`` tables (SI numbers) of criteria; a TypeError for another object."""
    out = []
    for lim in limits:
        if not isinstance(lim, CRITERIA.get(getattr(lim, "type", None), ())):
            raise TypeError(f"cannot write a limit of type {type(lim).__name__}")
        d: dict = {"type": lim.type}
        for f in _fields(lim.type):     # a C_K of a design feature as the feature's name
            d.update({"ck": lim.feature or lim.ck} if f.key == "ck" else write_fields(lim, (f,)))
        out.append(d)
    return out
