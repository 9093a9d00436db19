"""Reading and writing the ``[[limit]]`` tables of a model file.

Each ``[[limit]]`` names a criterion by ``type`` (see :data:`torsion.criteria.CRITERIA`)
and the part it applies to; the keys of each type are described in
``docs/model-format-limits.md``.  Values with units are converted to SI here; unknown
types and keys are errors with a did-you-mean, and names of stations, shafts and gears
are checked against the train.
"""

from __future__ import annotations

from dataclasses import replace

from ..criteria import CK_FACTORS, CRITERIA, DEMA_COMBINED, DEMA_PER_ORDER
from ..criteria.angle import AngleLimit, TwistLimit
from ..criteria.classification import IacsM68Limit
from ..criteria.coupling import CouplingLimit
from ..criteria.endurance import GoodmanLimit
from ..criteria.gear import GearLimit
from ..criteria.heat import HeatLimit
from ..criteria.schema import LIMIT_SCHEMA
from ..criteria.stress import StressLimit
from ..errors import did_you_mean
from ..model.train import Train
from ..units import short, si_text
from .schema import read_source, write_fields
from .tables import Table


def read_limits(tables: list[Table], train: Train) -> tuple:
    """Build the criteria of the ``[[limit]]`` tables.

    Parameters
    ----------
    tables : list of Table
        One per ``[[limit]]`` entry.
    train : Train
        The model's train, to check the names the limits refer to.

    Returns
    -------
    tuple
        Criteria objects (:mod:`torsion.criteria`), in file order.
    """
    return tuple(_read_one(t, train) for t in tables)


def _read_one(t: Table, train: Train):
    kind = t.string("type", choices=list(CRITERIA))
    lim = _READERS[kind](t, train)
    speeds = t.string("speeds", None, choices=list(SPEEDS))
    if speeds is not None:
        lim = replace(lim, speeds=speeds)
    t.finish()
    return lim


#: Values of the ``speeds`` key: the speeds a limit without ``range`` is judged over.
SPEEDS = {"operating": "the [operating] range (the whole sweep if it has none)",
          "sweep": "every speed analysed"}


def _name(t: Table, key: str, names, what: str) -> str:
    v = t.string(key)
    names = list(names)
    if v not in names:
        more = did_you_mean(v, names, cutoff=0.5)
        raise t.error(f"no {what} called {v!r}{more}; {what}s: {', '.join(names) or '-'}",
                      key)
    return v


def _range(t: Table):
    r = t.quantity_list("range", "speed", None, length=2)
    if r is None:
        return None
    if not r[0] < r[1]:
        raise t.error("expected [low, high] with low < high", "range")
    return (r[0], r[1])


def _shaft(t: Table, train: Train, key: str = "element", section: bool = False):
    name = _name(t, key, [s.name for s in train.shafts], "shaft")
    shaft = next(s for s in train.shafts if s.name == name)
    if section and shaft.diameter is None:
        raise t.error(f"shaft {name!r} has no 'diameter', so no stress: give 'diameter' "
                      "in its [[shaft]]", key)
    return shaft


def _plain(t: Table, kind: str, cls, skip=()) -> dict:
    """The plain keys of a ``[[limit]]`` of ``kind`` (declared in
    :data:`torsion.criteria.schema.LIMIT_SCHEMA`), with its ``range``."""
    return {**read_source(t, LIMIT_SCHEMA[f"limit.{kind}"], cls, skip), "range": _range(t)}


def _angle(t, train):
    at = _name(t, "at", train.station_names, "station")
    return AngleLimit(at, **_plain(t, "angle", AngleLimit),
                      rolling_stations=_rolling_stations(t, train))


def _rolling_stations(t, train):
    if not t.has("rolling_stations"):
        return None
    v = _names(t, "rolling_stations", train.station_names, "station")
    if t.data.get("part", "absolute") != "vibratory":
        raise t.error("rolling_stations needs part = \"vibratory\"", "rolling_stations")
    return v


def _names(t: Table, key: str, names, what: str, n: int | None = None) -> tuple:
    """A list of names of ``names`` (``n`` of them, if given)."""
    v = t.raw(key)
    if (not isinstance(v, list) or not v or (n is not None and len(v) != n)
            or not all(isinstance(x, str) for x in v)):
        raise t.error(f"expected {'a list of' if n is None else 'two'} {what} names, e.g. "
                      f"[\"A\", \"B\"], got {short(v)}", key)
    for x in v:
        if x not in names:
            raise t.error(f"no {what} called {x!r}{did_you_mean(x, names, cutoff=0.5)}; "
                          f"{what}s: {', '.join(names)}", key)
    return tuple(v)


def _twist(t, train):
    names = train.station_names
    ends = [k for k in ("from", "to") if t.has(k)]
    if t.has("between") and ends:
        raise t.error("give either 'between' or 'from' and 'to', not both", "between")
    if t.has("between"):
        a, b = _names(t, "between", names, "station", 2)
    elif len(ends) == 2:
        a, b = _name(t, "from", names, "station"), _name(t, "to", names, "station")
    else:
        raise t.error("give the two stations: between = [\"A\", \"B\"] (or 'from' and "
                      "'to')", {"from": "to", "to": "from"}.get("".join(ends), "between"))
    if a == b:
        raise t.error(f"a twist needs two different stations, got {a!r} twice", "between")
    return TwistLimit((a, b), **_plain(t, "twist", TwistLimit))


def _heat(t, train):
    has_el, has_at = t.has("element"), t.has("at")
    if has_el == has_at:
        raise t.error("give exactly one of 'element' (a [[shaft]], flexible [[gear]] or "
                      "[[damper]] element) and 'at' (a station with damping)",
                      "element" if not has_el else "at")
    kw = _plain(t, "heat", HeatLimit)
    if has_el:
        names = ([sh.name for sh in train.shafts]
                 + [g.name for g in train.gears if not g.rigid])
        return HeatLimit(element=_name(t, "element", names, "element"), **kw)
    return HeatLimit(at=_name(t, "at", train.station_names, "station"), **kw)


def _stress(t, train):
    shaft = _shaft(t, train, section=True)
    kw = _plain(t, "stress", StressLimit)
    if "per_order" not in kw and "combined" not in kw:
        raise t.error("give 'per_order' and/or 'combined' (a stress, e.g. \"5000 psi\")",
                      "per_order")
    return StressLimit(shaft.name, **kw)


def _dema(t, train):
    shaft = _shaft(t, train, section=True)
    return StressLimit(shaft.name, DEMA_PER_ORDER, DEMA_COMBINED, label="DEMA",
                       **_plain(t, "dema", StressLimit))


def _goodman(t, train):
    shaft = _shaft(t, train, section=True)
    kw = _plain(t, "uts_goodman", GoodmanLimit)
    rel = kw.get("reliability", 0.99)
    if not 0.5 <= rel < 1.0:
        raise t.error(f"expected a probability 0.5 <= R < 1 (e.g. 0.99), got {rel!r}",
                      "reliability")
    return GoodmanLimit(shaft.name, **kw)


def _m68(t, train):
    shaft = _shaft(t, train)
    kw = _plain(t, "iacs_m68", IacsM68Limit)
    sb = kw["sigma_b"]
    if not 400e6 <= sb <= 1100e6:
        raise t.error(f"UR M68 applies to shaft steels of 400-1100 N/mm^2 specified "
                      f"tensile strength (alloy intermediate shafts at most 800); got "
                      f"{sb / 1e6:g} N/mm^2", "sigma_b")
    raw = t.raw("ck")
    feature = None
    if isinstance(raw, str):
        if raw not in CK_FACTORS:
            more = did_you_mean(raw, CK_FACTORS)
            raise t.error(f"unknown design feature {raw!r}{more}; give a number or one of "
                          f"{', '.join(CK_FACTORS)}", "ck")
        feature, ck = raw, CK_FACTORS[raw]
    else:
        ck = t.number("ck", positive=True, maximum=1.0)
    if "diameter" not in kw and shaft.diameter is None:
        raise t.error(f"shaft {shaft.name!r} has no 'diameter': give 'diameter' here or "
                      "in its [[shaft]]", "diameter")
    return IacsM68Limit(shaft.name, ck=ck, feature=feature, **kw)


def _coupling(t, train):
    shaft = _shaft(t, train)
    kw = _plain(t, "coupling", CouplingLimit)
    if not kw.keys() & {"tkw", "pkw", "tkmax"}:
        raise t.error("give at least one of 'tkw' (vibratory torque), 'pkw' (damping "
                      "power), 'tkmax' (maximum torque)", "tkw")
    return CouplingLimit(shaft.name, **kw)


def _gear(t, train):
    name = _name(t, "gear", [g.name for g in train.gears], "gear")
    return GearLimit(name, **_plain(t, "gear", GearLimit))


_READERS = {"angle": _angle, "stress": _stress, "dema": _dema, "uts_goodman": _goodman,
            "iacs_m68": _m68, "coupling": _coupling, "gear": _gear, "twist": _twist,
            "heat": _heat}


# ---------------------------------------------------------------------------- saving
def limits_to_tables(limits) -> list[dict]:
    """The ``[[limit]]`` tables (SI numbers) that :func:`read_limits` reads back.

    Parameters
    ----------
    limits : sequence
        Criteria objects.

    Returns
    -------
    list of dict
    """
    out = []
    for lim in limits:
        if not isinstance(lim, CRITERIA.get(getattr(lim, "type", None), ())):
            raise TypeError(f"cannot write a limit of type {type(lim).__name__}")
        d: dict = {"type": lim.type}
        for f in LIMIT_SCHEMA[f"limit.{lim.type}"]:  # the names checked against the train
            if f.kind == "special" and f.name in type(lim).__dataclass_fields__:
                v = getattr(lim, f.name)
                d[f.key] = (list(v) or None) if isinstance(v, tuple) else v
        if isinstance(lim, IacsM68Limit) and lim.feature:
            d["ck"] = lim.feature
        d.update(write_fields(lim, LIMIT_SCHEMA[f"limit.{lim.type}"]))
        if lim.range is not None:
            d["range"] = [si_text(lim.range[0], "speed"), si_text(lim.range[1], "speed")]
        default = type(lim).__dataclass_fields__["speeds"].default
        if getattr(lim, "speeds", default) != default:
            d["speeds"] = lim.speeds
        out.append({k: v for k, v in d.items() if v is not None})
    return out
