"""The ``[operating]``, ``[[excitation]]`` and ``[[load]]`` tables, read and written from
their declarations (:mod:`torsion.excitation.schema`), each excitation ``type``'s reader and
writer registered in :mod:`torsion.excitation.registry`."""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path

from ..errors import ModelError, ModelFileError, did_you_mean
from ..excitation.operating import Operating
from ..excitation.registry import register_file_format, source_entry, source_types
from ..excitation.schema import SOURCE_MAKERS, SOURCE_RULES, SOURCE_SCHEMA
from ..excitation.schema import TANGENTIAL_EFFORT_SCHEMA as TANGENTIAL
from ..units import short, si_text
from .excitation_tables import _card, _coef, _write_card, read_csv_card  # noqa: F401
from .key_rules import check_rules
from .schema import keys, read_inline, read_source, read_table, write_source
from .tables import Table, array_tables, call, plain_table

#: Most speeds of a sweep (``points``).
MAX_POINTS = int(next(f.maximum for f in SOURCE_SCHEMA["operating"] if f.key == "points"))
#: Every key ``[operating]`` may hold.
OPERATING_KEYS = keys(SOURCE_SCHEMA["operating"])
#: Every key an ``[[excitation]]`` table may hold, over all the types (a key outside
#: these is named before any other error; the sub-tables have their own).
EXCITATION_KEYS = frozenset({"type"}).union(*(keys(v) for k, v in SOURCE_SCHEMA.items()
                                              if k.startswith("excitation.") and k not in (
                                                  "excitation.synthetic", "excitation.throw")))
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
    return read_table(plain_table(data, "operating", source, lines, OPERATING_KEYS),
                      SOURCE_SCHEMA["operating"], Operating) if "operating" in data else None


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
    for t in array_tables(data, "excitation", source, lines, EXCITATION_KEYS):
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

    names, out = sorted(train.station_names), []
    for t in array_tables(data, "load", source, lines, LOAD_KEYS):
        ld = read_table(t, SOURCE_SCHEMA["load"], Load, where=t.where())
        first = next((i for i, x in enumerate(out) if x.law == "balance"), None)
        if ld.at not in names:
            raise t.error(f"no inertia is called {ld.at!r}{did_you_mean(ld.at, names)}", "at")
        if ld.law == "balance" and first is not None:
            raise t.error(f"a second 'balance' load (the first is [[load]] #{first + 1}): "
                          "the split of the drivers' torque between them is not defined; "
                          "keep one", "law")
        out.append(ld)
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
           | {"margin": float(op.margin)}, "excitation": ex, "load": [
               write_source(ld, SOURCE_SCHEMA["load"]) for ld in getattr(model, "loads", ()) or ()]}
    return {k: v for k, v in doc.items() if v}


def _read(t: Table, name: str, cls=None, specials=None, **extra):
    """A table of declared keys (``SOURCE_SCHEMA[name]``): its rules, its keys, and its
    class (that of the type by default) or the class's constructor of a key that derives
    a field (``SOURCE_MAKERS``)."""
    fields, makers = SOURCE_SCHEMA[name], SOURCE_MAKERS.get(name, {})
    cls = cls or source_entry(name.removeprefix("excitation.")).cls
    check_rules(t, SOURCE_RULES.get(name, ()))
    given = next((k for k in makers if k in t.data), None)
    kw = read_source(t, fields, cls, [f.key for f in fields if given and f.alternative ==
                                      given], specials)
    t.finish()
    return call(t, getattr(cls, makers[given]) if given else cls, **kw, **extra)


def _read_engine(t: Table, base: Path):
    from ..excitation.engine import EngineSource, cycle_length

    kw = read_source(t, SOURCE_SCHEMA["excitation.engine"][:2], EngineSource)
    period = call(t, cycle_length, kw["cycle"])     # before the rules
    return _read(t, "excitation.engine", specials={
        "card": partial(_pressure, base=base, period=period)})


def _pressure(t: Table, kw: dict, base: Path, period: float) -> dict:
    """An engine's pressure model: a card, the synthetic cycle or tangential effort."""
    from ..excitation.engine import TangentialEffort
    from ..excitation.kinematics import SliderCrank
    from ..excitation.pressure import SyntheticPressure

    crank = call(t, SliderCrank, kw["stroke"] / 2, kw["rod"], kw.get("pin_offset", 0.0))
    p = _card(t, base, period)
    if p is None and t.has("synthetic"):
        s = t.sub(t.raw("synthetic"), "synthetic")
        p = _read(s, "excitation.synthetic", SyntheticPressure, crank=crank, bore=kw["bore"],
                  period=period, **({"cylinders": len(kw["at"])} if "rated_power" in s.data
                                    else {}))
        call(s, p.heat)  # an unreachable peak pressure or IMEP is refused, placed
    elif p is None:
        p = read_inline(t, "tangential_effort", TANGENTIAL, partial(
            TangentialEffort.from_table, cycle=kw["cycle"]), {"coefficients": _coefficients})
    return {"pressure": p}


def _coefficients(s: Table, te: dict) -> dict:
    """Tangential-effort coefficients: pressures, fractions (``relative``), or a list of
    them per order (``imep_points``)."""
    raw, rel, where = s.raw("coefficients"), te.get("relative", False), s.where(
        "coefficients")
    if not isinstance(raw, list):
        raise s.error(f"expected one entry per order ({len(te['orders'])}), got "
                      f"{short(raw)}", "coefficients")
    return {"coefficients": [[_coef(x, rel, f"{where}[{k}]") for x in c]
                             if isinstance(c, list) and "imep_points" in te
                             else _coef(c, rel, f"{where}[{k}]") for k, c in enumerate(raw)]}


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
    te = write_source(p, TANGENTIAL)
    if p.imep is None and p.mean:  # built in Python with a mean: the IMEP that gives it
        te["imep"] = si_text(p.mean * (math.pi if e.cycle == 2 else 2 * math.pi), "pressure")
    return d | {"tangential_effort": te}


def _read_compressor(t: Table, base: Path):
    return _read(t, "excitation.compressor", specials={"throw": {
        "crank_angle": lambda s, kw: {"crank_angle": s.quantity("crank_angle", "angle", 0.0)},
        **{c: lambda s, kw, c=c: {c: _card(s, base, 2 * math.pi, c)}
           for c in ("head_card", "crank_card")}}})


def _write_compressor(src) -> dict:
    d = write_source(src, SOURCE_SCHEMA["excitation.compressor"])
    for th, w in zip(src.throws, d["throw"], strict=True):     # and the measured cards
        w.update(kv for c in ("head_card", "crank_card") if getattr(th, c) is not None
                 for kv in _write_card(getattr(th, c), c).items())
    return d


source_types()  # the built-in classes are registered
for _type in ("harmonic", "engine", "compressor", "propeller", "ripple", "vfd", "cardan",
              "motor_startup", "short_circuit"):
    register_file_format(_type, globals().get(f"_read_{_type}")
                         or (lambda t, base, name=f"excitation.{_type}": _read(t, name)),
                         globals().get(f"_write_{_type}")
                         or (lambda s: write_source(s, SOURCE_SCHEMA[f"excitation.{s.type}"])))
del _type
