"""The ``[operating]``, ``[[excitation]]`` and ``[[load]]`` tables of a model file
(``docs/model-format-excitation.md``), read and written from their declarations
(:mod:`torsion.excitation.schema`): each excitation ``type`` has a reader and a writer in
the one registry of source types (:mod:`torsion.excitation.registry`), the derived inputs
(a rating, a firing order) being the classes' ``from_*`` constructors.  CSV pressure
cards are read relative to the model file's directory (numbers only) and saved inline.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ModelError, ModelFileError, did_you_mean
from ..excitation.operating import Operating
from ..excitation.registry import register_file_format, source_entry, source_types
from ..excitation.schema import SOURCE_MAKERS, SOURCE_RULES, SOURCE_SCHEMA
from ..units import si_text
from . import excitation_engine_readers
from .excitation_tables import read_csv_card  # noqa: F401  (public)
from .key_rules import check_rules
from .schema import keys, read_source, read_table, write_source
from .tables import Table, array_tables, call, plain_table

#: Most speeds of a sweep (``points``).
MAX_POINTS = int(next(f.maximum for f in SOURCE_SCHEMA["operating"] if f.key == "points"))
#: Every key ``[operating]`` may hold.
OPERATING_KEYS = keys(SOURCE_SCHEMA["operating"])
#: Every key an ``[[excitation]]`` table may hold, over all the types (a key outside
#: these is named before any other error): the declared keys of every type and some
#: keys of a compressor throw (refused at the table level when it is finished).
EXCITATION_KEYS = frozenset({"type", "pressure", "action", "clearance_crank",
                             "clearance_head", "crank_angle", "piston_rod", "unloaded"}
                            .union(*(keys(v) for k, v in SOURCE_SCHEMA.items()
                                     if k.startswith("excitation.")
                                     and k not in ("excitation.synthetic",
                                                   "excitation.throw"))))


def read_operating(data: dict, source: str, lines) -> Operating | None:
    """The ``[operating]`` table as an :class:`~torsion.excitation.Operating`, or None.

    Parameters
    ----------
    data : dict
        The whole parsed model file.
    source : str
        File name for messages.
    lines : dict
        Header line numbers (from :func:`torsion.io.tables.header_lines`).
    """
    if "operating" not in data:
        return None
    t = plain_table(data, "operating", source, lines, OPERATING_KEYS)
    return read_table(t, SOURCE_SCHEMA["operating"], Operating)


def read_excitations(data: dict, source: str, lines) -> tuple:
    """The ``[[excitation]]`` tables as a tuple of source objects, in file order.

    Parameters
    ----------
    data : dict
        The whole parsed model file.
    source : str
        File name (CSV cards are read relative to its directory).
    lines : dict
        Header line numbers.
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


#: Every key a ``[[load]]`` table may hold.
LOAD_KEYS = keys(SOURCE_SCHEMA["load"])


def read_loads(data: dict, source: str, lines, train) -> tuple:
    """The ``[[load]]`` tables as a tuple of :class:`~torsion.excitation.load.Load`, in
    file order.

    Parameters
    ----------
    data : dict
        The whole parsed model file.
    source : str
        File name for messages.
    lines : dict
        Header line numbers.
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
        law = kw["law"]
        torque, speed = load_law(t, law)
        if law == "balance":        # torque and speed are refused by Load, at their key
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
    torque = speed = None
    if law == "table":
        if not isinstance(t.raw("torque"), list):
            raise t.error("expected a list of torques, e.g. [\"0 N*m\", \"5 kN*m\"]", "torque")
        torque = tuple(t.quantity_list("torque", "torque"))
        if not isinstance(t.raw("speed"), list):
            raise t.error("expected a list of speeds, e.g. [\"0 rpm\", \"1500 rpm\"]", "speed")
        speed = tuple(t.quantity_list("speed", "speed", length=len(torque)))
    elif law in ("constant", "quadratic"):
        torque = t.quantity("torque", "torque", minimum=0.0)
        if law == "quadratic":
            speed = t.quantity("speed", "speed", positive=True)
    return torque, speed


def check_stations(excitations, train, source: str, lines) -> None:
    """Refuse a source whose ``at`` names no inertia of ``train``.

    Parameters
    ----------
    excitations : tuple
        Source objects from :func:`read_excitations`.
    train : Train
        The model's train.
    source : str
        File name for messages.
    lines : dict
        Header line numbers.
    """
    names, at = sorted(train.station_names), lines.get("excitation", [])
    for i, src in enumerate(excitations):
        for st in (st for st in src.station_names() if st not in names):
            loc = source + (f":{at[i]}" if i < len(at) else "")
            raise ModelFileError(f"{loc}: [[excitation]] #{i + 1} "
                                 f"{getattr(src, 'name', '') or src.type!r}, key 'at': "
                                 f"no inertia is called {st!r}{did_you_mean(st, names)}")


def write_sections(model) -> dict:
    """The ``operating``, ``excitation`` and ``load`` entries for :func:`torsion.io.dumps`.

    Parameters
    ----------
    model : Model
        The model being written.

    Returns
    -------
    dict
        ``{"operating": {...}, "excitation": [...], "load": [...]}`` (the entries
        present), values in SI that read back to the same floats.

    Raises
    ------
    ModelError
        For a source whose type has no model-file writer.
    """
    ex = []
    for src in getattr(model, "excitations", ()) or ():
        write = source_entry(src.type).write
        if write is None:
            raise ModelError(f"cannot save the {src.type!r} source: its type has no "
                             "model-file writer")
        ex.append({"type": src.type, **write(src)})
    op = getattr(model, "operating", None)
    doc = {"operating": None if op is None else _write_operating(op), "excitation": ex,
           "load": [write_load(ld) for ld in getattr(model, "loads", ()) or ()]}
    return {k: v for k, v in doc.items() if v}


def _write_operating(op: Operating) -> dict:
    # the margin is written even at its default: it is a verdict
    return write_source(op, SOURCE_SCHEMA["operating"]) | {"margin": float(op.margin)}


def write_load(ld) -> dict:
    """The ``[[load]]`` (or ``[[scenario.load]]``) table of a load, in SI text.

    Parameters
    ----------
    ld : torsion.excitation.load.Load
        The load.
    """
    def text(v, kind):      # Load keeps a table's lists as tuples, an unused key None
        return [si_text(x, kind) for x in v] if isinstance(v, tuple) else si_text(v, kind)

    d = {"at": ld.at, "law": ld.law, "torque": ld.torque, "speed": ld.speed}
    return ({k: v if k in ("at", "law") else text(v, k) for k, v in d.items()
             if v is not None} | write_source(ld, SOURCE_SCHEMA["load"][-1:]))


def _reader(kind: str):
    """The reader of a type whose keys are all declared: its rules, its keys (torque lists
    as fractions of a ``rated_torque`` if it has that key) and its class, or the class's
    constructor of a rating (:data:`~torsion.excitation.schema.SOURCE_MAKERS`)."""
    name = f"excitation.{kind}"
    fields, rules = SOURCE_SCHEMA[name], SOURCE_RULES.get(name, ())
    makers = SOURCE_MAKERS.get(name, {})
    rated = any(f.key == "rated_torque" and f.kind == "special" for f in fields)

    def read(t: Table, base: Path):
        cls = source_entry(kind).cls
        check_rules(t, rules)
        given = next((k for k in makers if k in t.data), None)
        torque = t.quantity("rated_torque", "torque", None, positive=True) if rated else None
        kw = read_source(t, fields, cls, rated=torque, skip=[
            f.key for f in fields if given and f.alternative == given])
        return (getattr(cls, makers[given]) if given else cls)(**kw)
    return read


def _write(src) -> dict:
    return write_source(src, SOURCE_SCHEMA[f"excitation.{src.type}"])


source_types()  # the built-in classes are registered
for _type in ("harmonic", "engine", "compressor", "propeller", "ripple", "vfd", "cardan",
              "motor_startup", "short_circuit"):
    register_file_format(_type, getattr(excitation_engine_readers, f"_read_{_type}", None)
                         or _reader(_type),
                         getattr(excitation_engine_readers, f"_write_{_type}", None)
                         or _write)
del _type
