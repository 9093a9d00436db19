"""The ``[operating]``, ``[[excitation]]`` and ``[[load]]`` tables, read and written from
their declarations (:mod:`torsion.excitation.schema`), each excitation ``type``'s reader and
writer registered in :mod:`torsion.excitation.registry`."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import ModelError, ModelFileError, did_you_mean
from ..excitation.operating import Operating
from ..excitation.registry import register_file_format, source_entry, source_types
from ..excitation.schema import SOURCE_MAKERS, SOURCE_RULES, SOURCE_SCHEMA
from ..excitation.schema import TANGENTIAL_EFFORT_SCHEMA as TANGENTIAL
from ..units import short, si_text
from .excitation_tables import _card, _coef, _write_card, read_csv_card  # noqa: F401
from .key_rules import check_rules
from .schema import keys, read_source, read_table, write_source
from .tables import SubTable, Table, array_tables, call, plain_table

#: Most speeds of a sweep (``points``).
MAX_POINTS = int(next(f.maximum for f in SOURCE_SCHEMA["operating"] if f.key == "points"))
#: Every key ``[operating]`` may hold.
OPERATING_KEYS = keys(SOURCE_SCHEMA["operating"])
#: Every key an ``[[excitation]]`` table may hold, over all the types and the throws (a
#: key outside these is named before any other error).
EXCITATION_KEYS = frozenset({"type"}).union(*(keys(v) for k, v in SOURCE_SCHEMA.items()
                                              if k.startswith("excitation.")
                                              and k != "excitation.synthetic"))
#: Every key a ``[[load]]`` table may hold.
LOAD_KEYS = keys(SOURCE_SCHEMA["load"])


def read_operating(data: dict, source: str, lines) -> Operating | None:
    """The ``[operating]`` table as an :class:`~torsion.excitation.Operating`, or None.

    Parameters
    ----------
    data, source, lines : dict, str, dict
        The parsed file, its name for messages and its header lines
        (:func:`torsion.io.tables.header_lines`).
    """
    if "operating" not in data:
        return None
    t = plain_table(data, "operating", source, lines, OPERATING_KEYS)
    return read_table(t, SOURCE_SCHEMA["operating"], Operating)


def read_excitations(data: dict, source: str, lines) -> tuple:
    """The ``[[excitation]]`` tables as a tuple of source objects, in file order.

    Parameters
    ----------
    data, source, lines : dict, str, dict
        The parsed file, its name (CSV cards are read relative to its directory) and its
        header lines.
    """
    base = Path(source).parent if source and not source.startswith("<") else Path.cwd()
    out = []
    for t in array_tables(data, "excitation", source, lines, EXCITATION_KEYS, hint=False):
        kind = t.string("type")
        read = call(t, source_entry, kind, at_key="type").read
        if read is None:
            raise t.error(f"excitation type {kind!r} has no model-file reader", "type")
        out.append(call(t, read, t, base))
        t.finish()
    return tuple(out)


def read_loads(data: dict, source: str, lines, train) -> tuple:
    """The ``[[load]]`` tables as :class:`~torsion.excitation.load.Load` s, in file order.

    Parameters
    ----------
    data, source, lines : dict, str, dict
        The parsed file, its name for messages and its header lines.
    train : Train
        The model's train (``at`` must name one of its inertias).
    """
    from ..excitation.load import Load

    names, out, balance = sorted(train.station_names), [], None
    for i, t in enumerate(array_tables(data, "load", source, lines, LOAD_KEYS)):
        st = t.string("at")
        if st not in names:
            raise t.error(f"no inertia is called {st!r}{did_you_mean(st, names)}", "at")
        kw = read_source(t, SOURCE_SCHEMA["load"], Load)
        torque, speed = load_law(t, kw["law"])
        if kw["law"] == "balance":   # torque and speed are refused by Load, at their key
            torque, speed = (t.quantity(k, k, None) for k in ("torque", "speed"))
            if balance is not None:
                raise t.error(f"a second 'balance' load (the first is [[load]] "
                              f"#{balance + 1}): the split of the drivers' torque between "
                              "them is not defined; keep one", "law")
            balance = i
        t.finish()
        out.append(call(t, Load, at=st, torque=torque, speed=speed, where=t.where(), **kw))
    return tuple(out)


def load_law(t: Table, law: str) -> tuple:
    """The ``torque`` and ``speed`` of a load table of ``law`` (lists as tuples; None
    for a key the law does not read).

    Parameters
    ----------
    t : Table
        A ``[[load]]`` or ``[[scenario.load]]`` table.
    law : str
        Its law (``"balance"`` reads neither key).
    """
    if law != "table":
        torque = (t.quantity("torque", "torque", minimum=0.0)
                  if law in ("constant", "quadratic") else None)
        return torque, t.quantity("speed", "speed", positive=True) if law == "quadratic" else None
    out: list = []
    for key, eg in (("torque", '"0 N*m", "5 kN*m"'), ("speed", '"0 rpm", "1500 rpm"')):
        if not isinstance(t.raw(key), list):
            raise t.error(f"expected a list of {key}s, e.g. [{eg}]", key)
        out.append(tuple(t.quantity_list(key, key, length=len(out[0]) if out else None)))
    return tuple(out)


def check_stations(excitations, train, source: str, lines) -> None:
    """Refuse a source whose ``at`` names no inertia of ``train``.

    Parameters
    ----------
    excitations, train : tuple, Train
        The sources (:func:`read_excitations`) and the model's train.
    source, lines : str, dict
        File name and header lines, for messages.
    """
    names, at = sorted(train.station_names), lines.get("excitation", [])
    for i, src in enumerate(excitations):
        for st in (st for st in src.station_names() if st not in names):
            loc = source + (f":{at[i]}" if i < len(at) else "")
            raise ModelFileError(f"{loc}: [[excitation]] #{i + 1} "
                                 f"{getattr(src, 'name', '') or src.type!r}, key 'at': "
                                 f"no inertia is called {st!r}{did_you_mean(st, names)}")


def write_sections(model) -> dict:
    """The ``operating``, ``excitation`` and ``load`` entries (those present) for
    :func:`torsion.io.dumps`, values in SI that read back to the same floats (a
    ModelError for a source whose type has no model-file writer).

    Parameters
    ----------
    model : Model
        The model being written.
    """
    ex = []
    for src in getattr(model, "excitations", ()) or ():
        write = source_entry(src.type).write
        if write is None:
            raise ModelError(f"cannot save the {src.type!r} source: its type has no "
                             "model-file writer")
        ex.append({"type": src.type, **write(src)})
    op = getattr(model, "operating", None)  # its margin is written even at its default
    doc = {"operating": None if op is None else write_source(op, SOURCE_SCHEMA["operating"])
           | {"margin": float(op.margin)}, "excitation": ex,
           "load": [write_load(ld) for ld in getattr(model, "loads", ()) or ()]}
    return {k: v for k, v in doc.items() if v}


def write_load(ld) -> dict:
    """The ``[[load]]`` (or ``[[scenario.load]]``) table of a load, in SI text.

    Parameters
    ----------
    ld : torsion.excitation.load.Load
        The load.
    """
    out = {"at": ld.at, "law": ld.law}
    for k in ("torque", "speed"):   # a table's lists are tuples; a key the law ignores None
        if (v := getattr(ld, k)) is not None:
            out[k] = [si_text(x, k) for x in v] if isinstance(v, tuple) else si_text(v, k)
    return out | write_source(ld, SOURCE_SCHEMA["load"][-1:])


def _read(t: Table, name: str, cls=None, **extra):
    """A table of declared keys (``SOURCE_SCHEMA[name]``; torque lists as fractions of a
    special ``rated_torque``): its rules, its keys, and its class (that of the type by
    default) or the class's constructor of a key that derives a field (``SOURCE_MAKERS``)."""
    fields, makers = SOURCE_SCHEMA[name], SOURCE_MAKERS.get(name, {})
    cls = cls or source_entry(name.removeprefix("excitation.")).cls
    check_rules(t, SOURCE_RULES.get(name, ()))
    rated = any(f.key == "rated_torque" and f.kind == "special" for f in fields)
    given = next((k for k in makers if k in t.data), None)
    kw = read_source(t, fields, cls, rated=t.quantity("rated_torque", "torque", None,
                                                      positive=True) if rated else None,
                     skip=[f.key for f in fields if given and f.alternative == given])
    t.finish()
    return call(t, getattr(cls, makers[given]) if given else cls, **kw, **extra)


def _read_engine(t: Table, base: Path):
    from ..excitation.engine import EngineSource, TangentialEffort, cycle_length
    from ..excitation.kinematics import SliderCrank
    from ..excitation.pressure import SyntheticPressure

    fields = SOURCE_SCHEMA["excitation.engine"]
    kw = read_source(t, fields[:2], EngineSource)
    period = call(t, cycle_length, kw["cycle"])
    check_rules(t, SOURCE_RULES["excitation.engine"])
    order = t.has("firing_order")
    kw |= read_source(t, fields[2:], EngineSource, skip=("firing_angles",) if order else (),
                      given=kw)
    crank = call(t, SliderCrank, kw["stroke"] / 2, kw["rod"], kw.get("pin_offset", 0.0))
    pressure = _card(t, base, period)
    if pressure is None and t.has("synthetic"):
        s = SubTable(t.raw("synthetic"), t, "synthetic")
        pressure = _read(s, "excitation.synthetic", SyntheticPressure, crank=crank,
                         bore=kw["bore"], period=period, **(
                             {"cylinders": len(kw["at"])} if "rated_power" in s.data else {}))
        call(s, pressure.heat)  # an unreachable peak pressure or IMEP is refused, placed
    elif pressure is None:
        s = SubTable(t.raw("tangential_effort"), t, "tangential_effort")
        te = read_source(s, TANGENTIAL, None)
        raw, rel, where = s.raw("coefficients"), te.get("relative", False), s.where(
            "coefficients")
        if not isinstance(raw, list):
            raise s.error(f"expected one entry per order ({len(te['orders'])}), got "
                          f"{short(raw)}", "coefficients")
        te["coefficients"] = [[_coef(x, rel, f"{where}[{k}]") for x in c]
                              if isinstance(c, list) and "imep_points" in te
                              else _coef(c, rel, f"{where}[{k}]") for k, c in enumerate(raw)]
        s.finish()
        pressure = call(s, TangentialEffort.from_table, cycle=kw["cycle"], **te)
    return call(t, EngineSource.from_firing_order if order else EngineSource,
                pressure=pressure, **kw)


def _write_engine(e) -> dict:
    from ..excitation.engine import TangentialEffort
    from ..excitation.pressure import PressureCard, SyntheticPressure

    p = e.pressure
    d = write_source(e, SOURCE_SCHEMA["excitation.engine"], skip=(
        "compression_ratio",) if e.compression_ratio == getattr(p, "compression_ratio",
                                                                 None) else ())
    if isinstance(p, PressureCard):
        return d | _write_card(p)
    if isinstance(p, SyntheticPressure):
        return d | {"synthetic": write_source(p, SOURCE_SCHEMA["excitation.synthetic"])}
    if not isinstance(p, TangentialEffort):
        raise ModelError(f"cannot save the engine's pressure model ({type(p).__name__}): "
                         "not a card, synthetic or tangential-effort model")
    te = write_source(p, TANGENTIAL) | {
        "coefficients": [si_text(c, "pressure") for c in p.coefficients]}
    if p.imep is None and p.mean:  # built in Python with a mean: the IMEP that gives it
        te["imep"] = si_text(p.mean * (math.pi if e.cycle == 2 else 2 * math.pi), "pressure")
    return d | {"tangential_effort": te}


#: The keys of a throw that the ``[[excitation]]`` table may give for every throw.
_SHARED = SOURCE_SCHEMA["excitation.throw"][7:10]


def _read_compressor(t: Table, base: Path):
    from ..excitation.compressor import CompressorSource, Throw

    shared, raw = read_source(t, _SHARED, None), t.raw("throw")
    if not isinstance(raw, list) or not raw:
        raise t.error("write each throw as [[excitation.throw]] (an array of tables)"
                      if isinstance(raw, dict) else "needs at least one [[excitation.throw]]",
                      "throw")
    throws = []
    for k, item in enumerate(raw):
        s = Table(item, "excitation.throw", k, t.file, t.line)
        kw = {**shared, **read_source(s, _SHARED, None)}
        for f in (f for f in _SHARED if f.name not in kw):
            raise s.error("is missing (here or in the [[excitation]] table)", f.key)
        throws.append(read_table(s, SOURCE_SCHEMA["excitation.throw"], Throw, (), (
            "crank_angle", *kw), crank_angle=s.quantity("crank_angle", "angle", 0.0), **{
                c: _card(s, base, 2 * math.pi, c) for c in ("head_card", "crank_card")}, **kw))
    return CompressorSource(throws=tuple(throws), **read_source(
        t, SOURCE_SCHEMA["excitation.compressor"], CompressorSource))


def _write_compressor(src) -> dict:
    def throw(th):  # the shared keys are written on every throw, even at their default
        return (write_source(th, SOURCE_SCHEMA["excitation.throw"], skip=[
            f.key for f in _SHARED]) | {f.key: float(getattr(th, f.name)) if f.kind ==
                                        "number" else si_text(getattr(th, f.name), f.kind)
                                        for f in _SHARED}
                | {k: v for c in ("head_card", "crank_card") if getattr(th, c) is not None
                   for k, v in _write_card(getattr(th, c), c).items()})

    return write_source(src, SOURCE_SCHEMA["excitation.compressor"]) | {
        "throw": [throw(th) for th in src.throws]}


source_types()  # the built-in classes are registered
for _type in ("harmonic", "engine", "compressor", "propeller", "ripple", "vfd", "cardan",
              "motor_startup", "short_circuit"):
    register_file_format(_type, globals().get(f"_read_{_type}")
                         or (lambda t, base, name=f"excitation.{_type}": _read(t, name)),
                         globals().get(f"_write_{_type}")
                         or (lambda s: write_source(s, SOURCE_SCHEMA[f"excitation.{s.type}"])))
del _type
