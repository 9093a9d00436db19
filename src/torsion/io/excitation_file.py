"""The ``[operating]``, ``[[excitation]]`` and ``[[load]]`` tables of a model file.

Called from :func:`torsion.io.model_file._build` and :func:`torsion.io.model_file.dumps`.
This module only translates: each excitation ``type`` has a reader that turns one
table into a constructor call of its class in :mod:`torsion.excitation` (the derived
inputs -- IMEP from a rating, firing angles from a firing order, amplitudes relative
to a rated torque -- are the classes' ``from_*`` constructors) and a writer that turns
a source's fields back into a table, in SI.  Both are entries of the one registry of
source types (:mod:`torsion.excitation.registry`).  Unknown types and keys are errors
with a did-you-mean.  Cylinder-pressure cards given as CSV files are read relative to
the model file's directory (numbers only; nothing is executed) and saved inline.  The
keys are documented in ``docs/model-format-excitation.md``.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

from ..errors import ModelError, ModelFileError, did_you_mean
from ..excitation.operating import Operating
from ..excitation.registry import register_file_format, source_entry, source_types
from ..units import short, si_text
from .tables import Table

REQUIRED_LIST = object()

#: Most speeds of a sweep (``points``), orders listed, and the highest order.
MAX_POINTS = 100_000
MAX_ORDERS = 1000
MAX_ORDER = 1000.0

#: Every key ``[operating]`` may hold.
OPERATING_KEYS = frozenset(("sweep", "range", "margin", "points", "orders"))
_CARD = ("card", "card_angle", "card_pressure", "card_units")
#: Every key an ``[[excitation]]`` table may hold, over all the types (a key outside
#: these is named before any other error of the table).
EXCITATION_KEYS = frozenset((
    "type", "name", "at",
    # harmonic
    "order", "amplitude", "phase", "speed_exponent", "reference_speed",
    # engine
    "bore", "stroke", "rod", "cycle", "bank", "bank_angle", "firing_order",
    "firing_angles", "crank_angles", "compression_ratio", "crankcase_pressure",
    "max_order", "misfire", "pin_offset", "pressure_scale", "reciprocating_mass",
    "synthetic", "tangential_effort", "timing_offset", *_CARD,
    # propeller, ripple, vfd, cardan, motor start-up, short circuit
    "blades", "exponent", "fractions", "phases", "rated_power", "rated_speed",
    "rated_torque", "amplitudes", "orders", "line_frequency", "pole_pairs",
    "pulse_number", "slip", "angle", "driven_inertia", "torque", "average", "pulsating",
    "armature_time_constant", "base_torque", "kind", "rated_apparent_power", "start",
    "voltage", "x_subtransient",
    # compressor
    "action", "clearance_crank", "clearance_head", "discharge_pressure", "piston_rod",
    "pressure", "suction_pressure", "throw", "unloaded", "crank_angle",
))


# ---------------------------------------------------------------------- operating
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

    Returns
    -------
    Operating or None
    """
    if "operating" not in data:
        return None
    raw = data["operating"]
    if not isinstance(raw, dict):
        raise ModelFileError(f"{source}: 'operating' must be a table [operating]")
    t = Table(raw, "operating", None, source, (lines.get("operating") or [None])[0],
              keys=OPERATING_KEYS)
    sweep = t.quantity_list("sweep", "speed", length=2)
    rng = t.quantity_list("range", "speed", None, length=2)
    kw = _opt(t, margin=lambda t, k: t.number(k, minimum=0.0),
              points=lambda t, k: t.number(k, integer=True, minimum=2, maximum=MAX_POINTS))
    orders = t.raw("orders", None)
    if orders is not None:
        if not isinstance(orders, list) or not orders or any(
                isinstance(o, bool) or not isinstance(o, int | float) or not o > 0
                or not o <= MAX_ORDER for o in orders):
            raise t.error(f"expected a list of positive numbers (orders, at most "
                          f"{MAX_ORDER:g}), got {short(orders)}", "orders")
        if len(orders) > MAX_ORDERS:
            raise t.error(f"{len(orders)} orders: at most {MAX_ORDERS} are analysed",
                          "orders")
        orders = tuple(float(o) for o in orders)
    t.finish()
    return _call(t, Operating, sweep=tuple(sweep), range=None if rng is None else tuple(rng),
                 orders=orders, **kw)


# --------------------------------------------------------------------- excitation
def read_excitations(data: dict, source: str, lines) -> tuple:
    """The ``[[excitation]]`` tables as a tuple of source objects.

    Parameters
    ----------
    data : dict
        The whole parsed model file.
    source : str
        File name (CSV cards are read relative to its directory).
    lines : dict
        Header line numbers.

    Returns
    -------
    tuple
        Source objects, in file order.
    """
    v = data.get("excitation", [])
    if isinstance(v, dict):
        raise ModelFileError(f"{source}: 'excitation' must be an array of tables: write "
                             "[[excitation]], not [excitation]")
    if not isinstance(v, list):
        raise ModelFileError(f"{source}: 'excitation' must be an array of tables")
    at = lines.get("excitation", [])
    base = Path(source).parent if source and not source.startswith("<") else Path.cwd()
    out = []
    for i, item in enumerate(v):
        t = Table(item, "excitation", i, source, at[i] if i < len(at) else None,
                  keys=EXCITATION_KEYS)
        kind = t.string("type")
        try:
            read = source_entry(kind).read
        except ModelError as exc:
            raise t.error(str(exc), "type") from None
        if read is None:
            raise t.error(f"excitation type {kind!r} has no model-file reader", "type")
        src = _call(t, read, t, base)
        t.finish()
        out.append(src)
    return tuple(out)


#: Every key a ``[[load]]`` table may hold.
LOAD_KEYS = frozenset(("name", "at", "law", "torque", "speed"))


def read_loads(data: dict, source: str, lines, train) -> tuple:
    """The ``[[load]]`` tables as a tuple of :class:`~torsion.excitation.load.Load`.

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

    Returns
    -------
    tuple of Load
        In file order.
    """
    from ..excitation.load import LAWS, Load

    v = data.get("load", [])
    if isinstance(v, dict):
        raise ModelFileError(f"{source}: 'load' must be an array of tables: write "
                             "[[load]], not [load]")
    if not isinstance(v, list):
        raise ModelFileError(f"{source}: 'load' must be an array of tables [[load]]")
    at = lines.get("load", [])
    names = set(train.station_names)
    out = []
    balance = None
    for i, item in enumerate(v):
        t = Table(item, "load", i, source, at[i] if i < len(at) else None,
                  keys=LOAD_KEYS)
        st = t.string("at")
        if st not in names:
            more = did_you_mean(st, sorted(names))
            raise t.error(f"no inertia is called {st!r}{more}", "at")
        law = t.string("law", choices=LAWS)
        name = t.string("name", "")
        torque = speed = None
        if law == "table":
            if not isinstance(t.raw("torque"), list):
                raise t.error("expected a list of torques, e.g. [\"0 N*m\", \"5 kN*m\"]",
                              "torque")
            torque = t.quantity_list("torque", "torque")
            if not isinstance(t.raw("speed"), list):
                raise t.error("expected a list of speeds, e.g. [\"0 rpm\", \"1500 rpm\"]",
                              "speed")
            speed = t.quantity_list("speed", "speed", length=len(torque))
        elif law in ("constant", "quadratic"):
            torque = t.quantity("torque", "torque", minimum=0.0)
            if law == "quadratic":
                speed = t.quantity("speed", "speed", positive=True)
        elif law == "balance":
            torque = t.quantity("torque", "torque", None)
            speed = t.quantity("speed", "speed", None)
            if balance is not None:
                raise t.error(f"a second 'balance' load (the first is [[load]] "
                              f"#{balance + 1}): the split of the drivers' torque between "
                              "them is not defined; keep one", "law")
            balance = i
        t.finish()
        out.append(_call(t, Load, at=st, law=law, torque=None if torque is None else
                         (tuple(torque) if isinstance(torque, list) else torque),
                         speed=None if speed is None else
                         (tuple(speed) if isinstance(speed, list) else speed),
                         name=name, where=t.where()))
    return tuple(out)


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
    names = set(train.station_names)
    at = lines.get("excitation", [])
    for i, src in enumerate(excitations):
        for st in src.station_names():
            if st not in names:
                more = did_you_mean(st, sorted(names))
                loc = source + (f":{at[i]}" if i < len(at) else "")
                label = getattr(src, "name", "") or src.type
                raise ModelFileError(f"{loc}: [[excitation]] #{i + 1} {label!r}, key "
                                     f"'at': no inertia is called {st!r}{more}")


def write_sections(model) -> dict:
    """The ``operating``, ``excitation`` and ``load`` entries for :func:`torsion.io.dumps`.

    Parameters
    ----------
    model : Model
        The model being written.

    Returns
    -------
    dict
        ``{"operating": {...}, "excitation": [...], "load": [...]}`` (only the entries
        present): each table made from the object's fields, values as quantity strings
        in SI that read back to the same floats, so that a model read from a file, or
        built or edited in Python, saves and reloads equal.

    Raises
    ------
    ModelError
        For a source whose type has no model-file writer.
    """
    doc: dict = {}
    op = getattr(model, "operating", None)
    if op is not None:
        doc["operating"] = write_operating(op)
    ex = []
    for src in getattr(model, "excitations", ()) or ():
        write = source_entry(src.type).write
        if write is None:
            raise ModelError(f"cannot save the {src.type!r} source: its type has no "
                             "model-file writer")
        ex.append({"type": src.type, **write(src)})
    if ex:
        doc["excitation"] = ex
    lds = [write_load(ld) for ld in getattr(model, "loads", ()) or ()]
    if lds:
        doc["load"] = lds
    return doc


def write_operating(op: Operating) -> dict:
    """The ``[operating]`` table of an :class:`~torsion.excitation.Operating`.

    Parameters
    ----------
    op : Operating
        The operating conditions.

    Returns
    -------
    dict
    """
    d: dict = {"sweep": [_si(op.sweep[0], "speed"), _si(op.sweep[1], "speed")]}
    if op.range is not None:
        d["range"] = [_si(op.range[0], "speed"), _si(op.range[1], "speed")]
    d["margin"] = float(op.margin)
    _put(d, op, "points")
    _put(d, op, "orders", _floats)
    return d


def write_load(ld) -> dict:
    """The ``[[load]]`` table of a :class:`~torsion.excitation.load.Load`.

    Parameters
    ----------
    ld : Load
        The load.

    Returns
    -------
    dict
    """
    d: dict = {"at": ld.at, "law": ld.law}
    if ld.law == "table":
        d["torque"] = [_si(x, "torque") for x in ld.torque]
        d["speed"] = [_si(x, "speed") for x in ld.speed]
    elif ld.law != "balance":
        d["torque"] = _si(ld.torque, "torque")
        if ld.law == "quadratic":
            d["speed"] = _si(ld.speed, "speed")
    if ld.name:
        d["name"] = ld.name
    return d


def _call(t: Table, fn, *args, **kw):
    """``fn(*args, **kw)``, a ModelError from it placed in ``t`` (at its key if known)."""
    try:
        return fn(*args, **kw)
    except ModelFileError:
        raise
    except ModelError as exc:
        raise t.error(str(exc), getattr(exc, "key", None)) from None


def _si(value: float, kind: str) -> str:
    return si_text(value, kind)


def _hz_text(f: float) -> str:
    return f"{float(f)!r} Hz"


def _put(d: dict, obj, key: str, text=None, value=None) -> None:
    """Set ``d[key]`` to the field ``key`` of ``obj`` unless it is the field's default.

    The default is the dataclass's (an absent key reads back as it): defaults are
    written once, in the class.
    """
    v = getattr(obj, key) if value is None else value
    field = {f.name: f for f in dataclasses.fields(obj)}[key]
    if v is None or (field.default is not dataclasses.MISSING and v == field.default):
        return
    if text is None and str(field.type).startswith("float") and isinstance(v, int | float):
        v = float(v)  # a float field given as an int (15) is written as 15.0
    d[key] = text(v) if text is not None else v


def _floats(values) -> list[float]:
    return [float(x) for x in values]


def _opt(t: Table, **read) -> dict:
    """Keyword arguments for the optional keys present in ``t``.

    ``read`` maps a key to ``fn(t, key)`` that reads it.  An absent key is not passed,
    so it keeps the class's default: defaults are written once, in the dataclass.
    """
    return {k: fn(t, k) for k, fn in read.items() if t.has(k)}


def _angle(t: Table, key: str) -> float:
    return t.quantity(key, "angle")


def _name(t: Table, key: str) -> str:
    return t.string(key)


def _plain(t: Table, key: str) -> float:
    return t.number(key)


def _positive(t: Table, key: str) -> float:
    return t.number(key, positive=True)


def _of(kind: str, **limits):
    """A reader of one quantity of ``kind`` (with ``minimum``/``positive``)."""
    return lambda t, key: t.quantity(key, kind, **limits)


def _text(kind: str):
    """A writer of one SI quantity (or of a list of them) of ``kind``."""
    def write(v):
        if isinstance(v, tuple | list):
            return [_si(x, kind) for x in v]
        return _si(v, kind)
    return write


# ------------------------------------------------------------------------ readers
_PLAIN_HZ = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*Hz\s*")


def _hz(t: Table, key: str) -> float:
    """A supply frequency in Hz; a bare number is refused (it would be rad/s).

    A value written in plain ``Hz`` is taken as that number exactly (not through rad/s
    and back), so that a saved frequency reads back equal.
    """
    v = t.raw(key)
    if isinstance(v, int | float) and not isinstance(v, bool):
        raise t.error(f"write the unit, e.g. \"{v:g} Hz\": a bare number would be read "
                      "as rad/s", key)
    f = t.quantity(key, "frequency", positive=True) / (2 * math.pi)
    m = _PLAIN_HZ.fullmatch(v) if isinstance(v, str) else None
    return float(m.group(1)) if m else f


def _read_harmonic(t: Table, base: Path):
    from ..excitation.harmonic import HarmonicSource

    kw = _opt(t, phase=_angle, name=_name, speed_exponent=_plain,
              reference_speed=lambda t, k: t.quantity(k, "speed", positive=True))
    return HarmonicSource(at=t.string("at"), order=t.number("order", positive=True),
                          amplitude=t.quantity("amplitude", "torque", minimum=0.0), **kw)


def _write_harmonic(src) -> dict:
    d = {"at": src.at, "order": float(src.order), "amplitude": _si(src.amplitude, "torque")}
    _put(d, src, "phase", _text("angle"))
    _put(d, src, "name")
    _put(d, src, "speed_exponent")
    _put(d, src, "reference_speed", _text("speed"))
    return d


# ------------------------------------------------------------- shared helpers
def _sub(t: Table, key: str, default=None) -> Table | None:
    """A sub-table ``key`` of ``t`` (``[excitation.key]`` or an inline table)."""
    v = t.raw(key, default)
    if v is None:
        return None
    if not isinstance(v, dict):
        raise t.error(f"expected a table ({key} = {{...}} or [excitation.{key}]), got "
                      f"{short(v)}", key)
    return Table(v, f"{t.section}.{key}", None, t.file, t.line)


def _strings(t: Table, key: str, default=REQUIRED_LIST) -> list[str] | None:
    v = t.raw(key, None)
    if v is None:
        if default is REQUIRED_LIST:
            raise t.error("is missing", key)
        return default
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, list) or not v or not all(isinstance(x, str) and x.strip()
                                                   for x in v):
        raise t.error(f"expected a list of names, got {short(v)}", key)
    return v


def _numbers(t: Table, key: str, default=None, *, integer=False, positive=False) -> list | None:
    v = t.raw(key, default)
    if v is default:
        return default
    if not isinstance(v, list) or not v:
        raise t.error(f"expected a non-empty list of numbers, got {short(v)}", key)
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
            raise t.error(f"expected numbers, got {short(x)}", key)
        if integer and not float(x).is_integer():
            raise t.error(f"expected whole numbers, got {short(x)}", key)
        if positive and not x > 0:
            raise t.error(f"expected positive numbers, got {short(x)}", key)
        out.append(int(x) if integer else float(x))
    return out


def read_csv_card(path: Path, units=("deg", "bar"), where: str = "card") -> tuple:
    """Read a two-column CSV pressure card: crank angle and pressure.

    Lines starting with ``#`` and a first non-numeric (header) line are skipped.

    Parameters
    ----------
    path : pathlib.Path
        The CSV file.
    units : tuple of str
        Units of the two columns (default degrees and bar).
    where : str
        Location for messages.

    Returns
    -------
    (angles, pressures) : tuple of tuple of float
        Radians and pascals.
    """
    import csv

    from ..units import to_si

    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{where}: cannot read the card {str(path)!r} ({exc})") from None
    ang, pre = [], []
    fa = to_si(f"1 {units[0]}", "angle", where)
    fp = to_si(f"1 {units[1]}", "pressure", where)
    seen_data = False
    for n, row in enumerate(csv.reader(text.splitlines()), start=1):
        if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
            continue
        try:
            vals = [float(x) for x in row if x.strip()]
        except ValueError:
            if not seen_data:
                continue  # header
            raise ModelFileError(f"{path}:{n}: expected two numbers, got {short(row)}") from None
        if len(vals) != 2 or not all(math.isfinite(x) for x in vals):
            raise ModelFileError(f"{path}:{n}: expected two finite numbers (angle, "
                                 f"pressure), got {short(row)}")
        seen_data = True
        ang.append(vals[0] * fa)
        pre.append(vals[1] * fp)
    if len(ang) < 4:
        raise ModelFileError(f"{path}: a pressure card needs at least 4 rows of angle, "
                             "pressure")
    return tuple(ang), tuple(pre)


def _card(t: Table, base: Path, period: float, prefix: str = "card"):
    """A PressureCard from ``card`` (CSV file) or ``card_angle``/``card_pressure``."""
    from ..excitation.pressure import PressureCard

    f = t.string(prefix, None)
    a = t.raw(f"{prefix}_angle", None)
    units = t.raw(f"{prefix}_units", None)
    if f is not None:
        if a is not None:
            raise t.error(f"give '{prefix}' (a CSV file) or '{prefix}_angle' and "
                          f"'{prefix}_pressure', not both", f"{prefix}_angle")
        if units is not None and (not isinstance(units, list) or len(units) != 2
                                  or not all(isinstance(u, str) for u in units)):
            raise t.error("expected two unit names, e.g. [\"deg\", \"bar\"]",
                          f"{prefix}_units")
        path = (base / f) if not Path(f).is_absolute() else Path(f)
        ang, pre = read_csv_card(path, tuple(units or ("deg", "bar")), t.where(prefix))
    elif a is not None:
        if units is not None:
            raise t.error("only for a CSV card; give units in the values",
                          f"{prefix}_units")
        ang = tuple(t.quantity_list(f"{prefix}_angle", "angle"))
        pre = tuple(t.quantity_list(f"{prefix}_pressure", "pressure", length=len(ang)))
    else:
        return None
    try:
        return PressureCard(ang, pre, period)
    except ModelError as exc:
        raise t.error(str(exc), prefix if f is not None else f"{prefix}_angle") from None




def _coef(x, rel: bool, where: str, s: Table) -> float:
    from ..units import to_si

    if rel:
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise ModelFileError(f"{where}: relative coefficients are plain fractions, "
                                 f"got {short(x)}")
        return float(x)
    try:
        return to_si(x, "pressure", where)
    except ModelError as exc:
        raise ModelFileError(str(exc)) from None




def _amplitudes(t: Table, key: str, rated: float | None) -> list[float]:
    """A list of torques (with units) or, with ``rated_torque``, plain fractions."""
    from ..excitation._common import of_rated
    from ..units import to_si

    v = t.raw(key)
    if not isinstance(v, list) or not v:
        raise t.error(f"expected a non-empty list, got {short(v)}", key)
    out = []
    for k, x in enumerate(v):
        where = f"{t.where(key)}[{k}]"
        if isinstance(x, bool):
            raise t.error(f"expected a torque or a fraction, got {short(x)}", key)
        if isinstance(x, int | float):
            if rated is None:
                raise t.error("plain numbers are fractions of 'rated_torque', which is "
                              "not given; write torques with units (\"120 N*m\") or add "
                              "'rated_torque'", key)
            out.append(of_rated([x], rated)[0])
        else:
            try:
                out.append(to_si(x, "torque", where))
            except ModelError as exc:
                raise ModelFileError(str(exc)) from None
        if not math.isfinite(out[-1]) or out[-1] < 0:
            raise t.error(f"entry {k + 1} must be >= 0", key)
    return out





def _synthetic(s: Table, crank, bore: float, period: float, cylinders: int = 1):
    from ..excitation.pressure import SyntheticPressure

    imep = s.quantity("imep", "pressure", None, positive=True)
    power = s.quantity("rated_power", "power", None, positive=True)
    speed = s.quantity("rated_speed", "speed", None, positive=True)
    rating = power is not None or speed is not None or s.has("mechanical_efficiency")
    if rating:
        if power is None or speed is None:
            raise s.error("give both 'rated_power' and 'rated_speed' (the engine's "
                          "rating) to derive the IMEP", "rated_power" if power is None
                          else "rated_speed")
        if imep is not None:
            raise s.error("give 'imep' or the rating ('rated_power', 'rated_speed'), "
                          "not both", "imep")
    p = _of("pressure", positive=True)
    kw = _opt(s, peak_pressure=p, inlet_pressure=p, exhaust_pressure=p,
              compression_exponent=_plain, expansion_exponent=_plain,
              combustion_start=_angle, combustion_duration=_angle, wiebe_a=_positive,
              wiebe_m=lambda t, k: t.number(k, minimum=0.0))
    eta = _opt(s, mechanical_efficiency=_positive)
    cr = s.number("compression_ratio", positive=True)
    s.finish()
    if ("peak_pressure" in kw) == (imep is not None or rating):
        raise s.error("give exactly one of 'peak_pressure', 'imep' and the rating "
                      "('rated_power' with 'rated_speed')")
    if rating:
        p = _call(s, SyntheticPressure.from_rating, crank, bore, cr, period,
                  rated_power=power, rated_speed=speed, cylinders=cylinders, **eta, **kw)
    else:
        p = _call(s, SyntheticPressure, crank, bore, cr, period, imep=imep, **kw)
    _call(s, p.heat)  # an unreachable peak pressure or IMEP is refused here, with its place
    return p


def _write_synthetic(p) -> dict:
    d: dict = {"compression_ratio": float(p.compression_ratio)}
    _put(d, p, "peak_pressure", _text("pressure"))
    _put(d, p, "imep", _text("pressure"))
    for key in ("inlet_pressure", "exhaust_pressure"):
        _put(d, p, key, _text("pressure"))
    _put(d, p, "compression_exponent")
    _put(d, p, "expansion_exponent")
    _put(d, p, "combustion_start", _text("angle"))
    _put(d, p, "combustion_duration", _text("angle"))
    _put(d, p, "wiebe_a")
    _put(d, p, "wiebe_m")
    return d


def _tangential(s: Table, cycle: int):
    from ..excitation.engine import TangentialEffort

    orders = _numbers(s, "orders", REQUIRED_LIST, positive=True)
    if orders is REQUIRED_LIST:
        raise s.error("is missing", "orders")
    imep = s.quantity("imep", "pressure", None, positive=True)
    pts = s.quantity_list("imep_points", "pressure", None)
    rel = s.raw("relative", False)
    if not isinstance(rel, bool):
        raise s.error(f"expected true or false, got {short(rel)}", "relative")
    raw = s.raw("coefficients")
    if not isinstance(raw, list) or len(raw) != len(orders):
        raise s.error(f"expected one entry per order ({len(orders)}), got {short(raw)}",
                      "coefficients")
    coeffs = []
    for k, c in enumerate(raw):
        where = f"{s.where('coefficients')}[{k}]"
        if pts is not None:
            if not isinstance(c, list) or len(c) != len(pts):
                raise s.error(f"entry {k + 1}: expected {len(pts)} values (one per "
                              "imep_points)", "coefficients")
            coeffs.append([_coef(x, rel, where, s) for x in c])
        else:
            coeffs.append(_coef(c, rel, where, s))
    phases = s.quantity_list("phases", "angle", None, length=len(orders))
    s.finish()
    return _call(s, TangentialEffort.from_table, orders, coeffs, cycle, imep=imep,
                 imep_points=pts, relative=rel, phases=phases)


def _write_tangential(te, cycle: int) -> dict:
    d: dict = {"orders": _floats(te.orders),
               "coefficients": [_si(c, "pressure") for c in te.coefficients]}
    if te.imep is not None:
        d["imep"] = _si(te.imep, "pressure")
    elif te.mean:  # built in Python with a mean and no IMEP: the IMEP that gives it
        d["imep"] = _si(te.mean * (math.pi if cycle == 2 else 2 * math.pi), "pressure")
    if te.phases:
        d["phases"] = [_si(x, "angle") for x in te.phases]
    return d


def _write_card(card, prefix: str = "card") -> dict:
    return {f"{prefix}_angle": [_si(x, "angle") for x in card.angle],
            f"{prefix}_pressure": [_si(x, "pressure") for x in card.pressure]}


def _read_engine(t: Table, base: Path):
    from ..excitation.engine import EngineSource, cycle_length
    from ..excitation.kinematics import SliderCrank

    at = tuple(_strings(t, "at"))
    n = len(at)
    cycle = t.number("cycle", integer=True)
    period = _call(t, cycle_length, cycle)
    bore = t.quantity("bore", "length", positive=True)
    stroke = t.quantity("stroke", "length", positive=True)
    rod = t.quantity("rod", "length", positive=True)
    kw = _opt(t, name=_name, pin_offset=_of("length"),
              reciprocating_mass=_of("mass", minimum=0.0),
              crankcase_pressure=_of("pressure", minimum=0.0),
              compression_ratio=_positive, max_order=_positive,
              pressure_scale=lambda t, k: tuple(_numbers(t, k)),
              misfire=lambda t, k: tuple(_numbers(t, k, integer=True)),
              timing_offset=lambda t, k: tuple(t.quantity_list(k, "angle", length=n)))
    crank = _call(t, SliderCrank, stroke / 2, rod, kw.get("pin_offset", 0.0))
    fo = _numbers(t, "firing_order", None, integer=True)
    fa = t.quantity_list("firing_angles", "angle", None, length=n)
    ca = t.quantity_list("crank_angles", "angle", None, length=n)
    bank = _strings(t, "bank", None)
    bank_angle = t.quantity("bank_angle", "angle", None)
    if (fo is None) == (fa is None):
        raise t.error("give 'firing_order' (cylinder numbers) or 'firing_angles', one of "
                      "them", "firing_order")
    if fa is not None and (ca is not None or bank is not None):
        raise t.error("'crank_angles'/'bank' go with 'firing_order'; 'firing_angles' "
                      "already fixes every cylinder", "firing_angles")
    if (bank is None) != (bank_angle is None):
        raise t.error("a V engine needs both 'bank' and 'bank_angle'",
                      "bank" if bank is None else "bank_angle")
    card = _card(t, base, period)
    syn = _sub(t, "synthetic")
    te = _sub(t, "tangential_effort")
    given = [k for k, v in (("card", card), ("synthetic", syn), ("tangential_effort", te))
             if v is not None]
    if len(given) != 1:
        raise t.error("give exactly one pressure input: 'card' (CSV), 'card_angle' + "
                      "'card_pressure', [excitation.synthetic] or "
                      "[excitation.tangential_effort]" + (f"; got {', '.join(given)}"
                                                          if given else ""), "card")
    if card is not None:
        pressure = card
    elif syn is not None:
        pressure = _synthetic(syn, crank, bore, period, n)
    else:
        pressure = _tangential(te, cycle)
    if fo is not None:
        return _call(t, EngineSource.from_firing_order, at, cycle, bore, stroke, rod, fo,
                     pressure, crank_angles=ca, bank=bank, bank_angle=bank_angle, **kw)
    return _call(t, EngineSource, at=at, cycle=cycle, bore=bore, stroke=stroke, rod=rod,
                 firing=tuple(fa), pressure=pressure, **kw)


def _write_engine(e) -> dict:
    from ..excitation.engine import TangentialEffort
    from ..excitation.pressure import PressureCard, SyntheticPressure

    d: dict = {}
    _put(d, e, "name")
    d.update({"at": list(e.at), "cycle": int(e.cycle), "bore": _si(e.bore, "length"),
              "stroke": _si(e.stroke, "length"), "rod": _si(e.rod, "length"),
              "firing_angles": _text("angle")(e.firing)})
    _put(d, e, "pin_offset", _text("length"))
    _put(d, e, "reciprocating_mass", _text("mass"))
    _put(d, e, "crankcase_pressure", _text("pressure"))
    _put(d, e, "pressure_scale", _floats)
    _put(d, e, "misfire", lambda v: [int(c) for c in v])
    _put(d, e, "timing_offset", _text("angle"))
    _put(d, e, "max_order")
    p = e.pressure
    if e.compression_ratio != getattr(p, "compression_ratio", None):
        _put(d, e, "compression_ratio")
    if isinstance(p, PressureCard):
        d.update(_write_card(p))
    elif isinstance(p, SyntheticPressure):
        d["synthetic"] = _write_synthetic(p)
    elif isinstance(p, TangentialEffort):
        d["tangential_effort"] = _write_tangential(p, e.cycle)
    else:
        raise ModelError(f"cannot save the engine's pressure model "
                         f"({type(p).__name__}): not a card, synthetic or "
                         "tangential-effort model")
    return d


def _read_propeller(t: Table, base: Path):
    from ..excitation.propeller import PropellerSource

    at = t.string("at")
    blades = t.number("blades", integer=True, minimum=1)
    fr = _numbers(t, "fractions")
    if fr is None:
        raise t.error("is missing (amplitude of orders z, 2z ... as fractions of the "
                      "mean torque)", "fractions")
    tq = t.quantity("rated_torque", "torque", None, positive=True)
    pw = t.quantity("rated_power", "power", None, positive=True)
    sp = t.quantity("rated_speed", "speed", positive=True)
    if (tq is None) == (pw is None):
        raise t.error("give 'rated_torque' or 'rated_power' (with 'rated_speed')",
                      "rated_torque")
    kw = _opt(t, exponent=_plain, name=_name, phases=lambda t, k: tuple(
        t.quantity_list(k, "angle", length=len(fr))))
    if tq is None:
        return PropellerSource.from_power(at, blades, tuple(fr), pw, sp, **kw)
    return PropellerSource(at=at, blades=blades, fractions=tuple(fr), rated_torque=tq,
                           rated_speed=sp, **kw)


def _write_propeller(src) -> dict:
    d = {"at": src.at, "blades": int(src.blades), "fractions": _floats(src.fractions),
         "rated_torque": _si(src.rated_torque, "torque"),
         "rated_speed": _si(src.rated_speed, "speed")}
    _put(d, src, "exponent")
    _put(d, src, "phases", _text("angle"))
    _put(d, src, "name")
    return d


def _read_ripple(t: Table, base: Path):
    from ..excitation.propeller import RippleSource

    at = t.string("at")
    orders = _numbers(t, "orders", positive=True)
    if orders is None:
        raise t.error("is missing", "orders")
    rated = t.quantity("rated_torque", "torque", None, positive=True)
    amps = _amplitudes(t, "amplitudes", rated)
    if len(amps) != len(orders):
        raise t.error(f"expected {len(orders)} values (one per order)", "amplitudes")
    kw = _opt(t, name=_name, phases=lambda t, k: tuple(
        t.quantity_list(k, "angle", length=len(orders))))
    return RippleSource(at=at, orders=tuple(orders), amplitudes=tuple(amps), **kw)


def _write_ripple(src) -> dict:
    d = {"at": src.at, "orders": _floats(src.orders),
         "amplitudes": _text("torque")(src.amplitudes)}
    _put(d, src, "phases", _text("angle"))
    _put(d, src, "name")
    return d


def _read_vfd(t: Table, base: Path):
    from ..excitation.electric import VFDHarmonics

    at = t.string("at")
    pp = t.number("pole_pairs", integer=True, minimum=1)
    rated = t.quantity("rated_torque", "torque", None, positive=True)
    amps = _amplitudes(t, "amplitudes", rated)
    kw = _opt(t, pulse_number=lambda t, k: t.number(k, integer=True),
              slip=lambda t, k: t.number(k, minimum=0.0), line_frequency=_hz, name=_name)
    return VFDHarmonics(at=at, pole_pairs=pp, amplitudes=tuple(amps), **kw)


def _write_vfd(src) -> dict:
    d = {"at": src.at, "pole_pairs": int(src.pole_pairs),
         "amplitudes": _text("torque")(src.amplitudes)}
    _put(d, src, "pulse_number", int)
    _put(d, src, "slip")
    _put(d, src, "line_frequency", _hz_text)
    _put(d, src, "name")
    return d


def _read_cardan(t: Table, base: Path):
    from ..excitation.cardan import CardanSource

    kw = _opt(t, torque=_of("torque"), driven_inertia=_of("inertia", minimum=0.0),
              phase=_angle, max_order=_positive, name=_name)
    return CardanSource(at=t.string("at"), angle=t.quantity("angle", "angle"), **kw)


def _write_cardan(src) -> dict:
    d = {"at": src.at, "angle": _si(src.angle, "angle")}
    _put(d, src, "torque", _text("torque"))
    _put(d, src, "driven_inertia", _text("inertia"))
    _put(d, src, "phase", _text("angle"))
    _put(d, src, "max_order")
    _put(d, src, "name")
    return d


def _read_motor_startup(t: Table, base: Path):
    from ..excitation.electric import MotorStartup

    at = t.string("at")
    f = _hz(t, "line_frequency")
    pp = t.number("pole_pairs", integer=True, minimum=1)
    slip = _numbers(t, "slip")
    if slip is None:
        raise t.error("is missing (slip points, 1 = standstill)", "slip")
    rated = t.quantity("rated_torque", "torque", None, positive=True)
    avg = _amplitudes(t, "average", rated)
    pul = _amplitudes(t, "pulsating", rated)
    return MotorStartup(at=at, line_frequency=f, pole_pairs=pp, slip=tuple(slip),
                        average=tuple(avg), pulsating=tuple(pul), **_opt(t, name=_name))


def _write_motor_startup(src) -> dict:
    d = {"at": src.at, "line_frequency": _hz_text(src.line_frequency),
         "pole_pairs": int(src.pole_pairs), "slip": _floats(src.slip),
         "average": _text("torque")(src.average),
         "pulsating": _text("torque")(src.pulsating)}
    _put(d, src, "name")
    return d


def _read_short_circuit(t: Table, base: Path):
    from ..excitation.electric import ShortCircuit

    at = t.string("at")
    kind = t.string("kind")
    f = _hz(t, "line_frequency")
    base_t = t.quantity("base_torque", "torque", None, positive=True)
    s_rated = t.quantity("rated_apparent_power", "power", None, positive=True)
    pp = t.number("pole_pairs", None, integer=True, minimum=1)
    kw = _opt(t, voltage=_positive, start=_of("time", minimum=0.0), name=_name)
    xd = t.number("x_subtransient", positive=True)
    ta = t.quantity("armature_time_constant", "time", positive=True)
    if base_t is None:
        if s_rated is None or pp is None:
            raise t.error("give 'base_torque', or 'rated_apparent_power' and "
                          "'pole_pairs' (base torque = S / synchronous speed)",
                          "base_torque")
        return ShortCircuit.from_rating(at, kind, xd, s_rated, pp, f, ta, **kw)
    if s_rated is not None or pp is not None:
        raise t.error("give 'base_torque' or 'rated_apparent_power' + 'pole_pairs', "
                      "not both", "base_torque")
    return ShortCircuit(at=at, kind=kind, x_subtransient=xd, base_torque=base_t,
                        line_frequency=f, armature_time_constant=ta, **kw)


def _write_short_circuit(src) -> dict:
    d = {"at": src.at, "kind": src.kind, "x_subtransient": float(src.x_subtransient),
         "base_torque": _si(src.base_torque, "torque"),
         "line_frequency": _hz_text(src.line_frequency),
         "armature_time_constant": _si(src.armature_time_constant, "time")}
    _put(d, src, "voltage")
    _put(d, src, "start", _text("time"))
    _put(d, src, "name")
    return d


#: The keys of a throw that the ``[[excitation]]`` table may give for every throw.
_THROW_SHARED = ("suction_pressure", "discharge_pressure", "exponent")


def _read_compressor(t: Table, base: Path):
    from ..excitation.compressor import CompressorSource, Throw

    p = _of("pressure", positive=True)
    shared = _opt(t, suction_pressure=p, discharge_pressure=p, exponent=_plain)
    raw = t.raw("throw")
    if isinstance(raw, dict):
        raise t.error("write each throw as [[excitation.throw]] (an array of tables)",
                      "throw")
    if not isinstance(raw, list) or not raw:
        raise t.error("needs at least one [[excitation.throw]]", "throw")
    throws = []
    for k, item in enumerate(raw):
        s = Table(item, "excitation.throw", k, t.file, t.line)
        kw = {**shared, **_opt(s, suction_pressure=p, discharge_pressure=p,
                               exponent=_plain)}
        for key in _THROW_SHARED:
            if key not in kw:
                raise s.error("is missing (here or in the [[excitation]] table)", key)
        kw.update(_opt(s, piston_rod=_of("length", minimum=0.0),
                       action=_name, clearance_head=_positive, clearance_crank=_positive,
                       unloaded=lambda s, k: tuple(_strings(s, k)),
                       reciprocating_mass=_of("mass", minimum=0.0)))
        th = _call(s, Throw, at=s.string("at"),
                   crank_angle=s.quantity("crank_angle", "angle", 0.0),  # a required field
                   bore=s.quantity("bore", "length", positive=True),
                   stroke=s.quantity("stroke", "length", positive=True),
                   rod=s.quantity("rod", "length", positive=True),
                   head_card=_card(s, base, 2 * math.pi, "head_card"),
                   crank_card=_card(s, base, 2 * math.pi, "crank_card"), **kw)
        s.finish()
        throws.append(th)
    return CompressorSource(throws=tuple(throws), **_opt(
        t, crankcase_pressure=_of("pressure", minimum=0.0), max_order=_positive,
        name=_name))


def _write_throw(th) -> dict:
    d = {"at": th.at}
    _put(d, th, "crank_angle", _text("angle"))
    d.update({"bore": _si(th.bore, "length"), "stroke": _si(th.stroke, "length"),
              "rod": _si(th.rod, "length")})
    _put(d, th, "piston_rod", _text("length"))
    _put(d, th, "action")
    # the pressures are written on every throw (not as the compressor-level defaults)
    d.update({"suction_pressure": _si(th.suction_pressure, "pressure"),
              "discharge_pressure": _si(th.discharge_pressure, "pressure"),
              "exponent": float(th.exponent)})
    _put(d, th, "clearance_head")
    _put(d, th, "clearance_crank")
    _put(d, th, "unloaded", list)
    _put(d, th, "reciprocating_mass", _text("mass"))
    if th.head_card is not None:
        d.update(_write_card(th.head_card, "head_card"))
    if th.crank_card is not None:
        d.update(_write_card(th.crank_card, "crank_card"))
    return d


def _write_compressor(src) -> dict:
    d: dict = {}
    _put(d, src, "name")
    _put(d, src, "crankcase_pressure", _text("pressure"))
    _put(d, src, "max_order")
    d["throw"] = [_write_throw(th) for th in src.throws]
    return d


source_types()  # the built-in classes are registered
for _type in ("harmonic", "engine", "compressor", "propeller", "ripple", "vfd", "cardan",
              "motor_startup", "short_circuit"):
    register_file_format(_type, globals()[f"_read_{_type}"], globals()[f"_write_{_type}"])
del _type
