"""Model files (TOML): load, save, and the bundled examples.

The format is described in ``docs/model-format.md``.  Files are data: they are parsed
with the standard :mod:`tomllib` and nothing in them is executed.  Every problem is a
:class:`~torsion.errors.ModelFileError` that names the file, the line of the table, the
part and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import replace
from importlib import resources
from pathlib import Path

import numpy as np

from ..criteria.schema import LIMIT_SCHEMA
from ..errors import ModelError, ModelFileError, UnitError, did_you_mean
from ..model.model import FORMAT_VERSION, Model
from ..model.parts import Gear, Inertia, Shaft
from ..model.schema import RULES
from ..model.train import Train
from ..units import LIMITS
from .damping_keys import (
    INERTIA_DAMPING_KEYS,
    SHAFT_DAMPING_KEYS,
    read_damping,
    shaft_damping,
    station_damping,
    station_law,
)
from .geometry_keys import (
    COMPONENT_KEYS,
    COMPONENT_TABLES,
    INERTIA_GEOMETRY_KEYS,
    SHAFT_GEOMETRY_KEYS,
)
from .key_rules import check_rules
from .measurement_file import MEASUREMENT_KEYS
from .model_writer import dumps, save_model  # noqa: F401  (re-exported)
from .rotor_file import ROTOR_KEYS, ROTOR_TABLES
from .schema import SCHEMA, keys, read_fields
from .tables import MAX_NUMBER, Table, array_tables, call, header_lines, plain_table

#: Top-level tables a model file may hold, with what they are for.
TOP_LEVEL = {
    "model": "name, description, reference station, format version",
    "inertia": "stations (rigid discs)",
    "shaft": "torsional springs between stations or to ground",
    "gear": "gear meshes between stations on different shafts",
    "operating": "speeds analysed, operating range, required margin",
    "excitation": "excitation sources (engines, compressors, motors, ...)",
    "load": "steady load torques (propeller, fan, generator balance, table)",
    "damping": "system-level damping: Rayleigh or modal ratios",
    "limit": "acceptance criteria (docs/model-format-limits.md)",
    "scenario": "transient scenarios (docs/model-format-scenario.md)",
}
TOP_LEVEL.update(COMPONENT_TABLES)  # [[crank]], [[coupling]], [[damper]], [[rotor]] ...
TOP_LEVEL["measurement"] = "measured records compared in the report (docs/measurements.md)"
TOP_LEVEL.update(ROTOR_TABLES)  # [[disk]], [[beam]], [[bearing]]: io/rotor_file.py

#: Every key each table may hold, over all its variants: a key outside these is named
#: before any other error of its table (:class:`~torsion.io.tables.Table`).
TABLE_KEYS: dict[str, frozenset] = {
    "model": keys("model"),
    "inertia": keys("inertia") | INERTIA_DAMPING_KEYS | INERTIA_GEOMETRY_KEYS,
    "shaft": keys("shaft") | SHAFT_DAMPING_KEYS | SHAFT_GEOMETRY_KEYS,
    "gear": keys("gear"),
    **COMPONENT_KEYS,
    "limit": frozenset().union(*map(keys, LIMIT_SCHEMA.values())),  # over all the types
    "measurement": MEASUREMENT_KEYS,
    **ROTOR_KEYS,
}


def bundled_examples() -> list[str]:
    """Names of the example models shipped with torsion."""
    root = resources.files("torsion") / "data"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def example_path(name: str) -> Path:
    """Path of a bundled example.

    Parameters
    ----------
    name : str
        Example name (see :func:`bundled_examples`), without ``example:``.

    Returns
    -------
    pathlib.Path
    """
    root = resources.files("torsion") / "data"
    p = root / f"{name}.toml"
    if not p.is_file():
        names = bundled_examples()
        raise ModelFileError(f"no bundled example called {name!r}{did_you_mean(name, names)}; "
                             f"bundled: {', '.join(names)}")
    return Path(str(p))


def resolve(path_or_name: str | Path) -> Path:
    """A model path, or ``example:NAME`` / a bare bundled name, as a file path.

    Parameters
    ----------
    path_or_name : str or pathlib.Path
        What the user gave.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ModelFileError
        If there is no such file or example.
    """
    s = str(path_or_name)
    if s.startswith("example:"):
        return example_path(s.split(":", 1)[1])
    p = Path(s)
    if p.exists():
        return p
    if "/" not in s and not s.endswith(".toml") and s in bundled_examples():
        return example_path(s)
    raise ModelFileError(f"{s}: no such model file (bundled examples: "
                         f"{', '.join('example:' + n for n in bundled_examples())})")


def load_model(path: str | Path) -> Model:
    """Read a model file.

    Parameters
    ----------
    path : str or pathlib.Path
        A TOML file, or ``example:NAME`` for a bundled example.

    Returns
    -------
    Model
        The validated model.

    Raises
    ------
    ModelFileError
        For a missing file, bad TOML, an unknown key, a wrong unit or value.
    ModelError
        For a bad train (unknown connection end, loop, disconnected part).
    """
    p = resolve(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{p}: cannot read the file ({exc})") from None
    return loads(text, source=str(p))


def loads(text: str, source: str = "<model>") -> Model:
    """Read a model from TOML text; see :func:`load_model`.

    Parameters
    ----------
    text : str
        The TOML text.
    source : str, optional
        A file name for messages.

    Returns
    -------
    Model
    """
    from .fast_toml import parse

    fast = parse(text)  # the plain subset large files are written in, else None
    if fast is not None:
        data, lines = fast
        return _build(data, source, lines)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelFileError(f"{source}: not valid TOML: {exc}") from None
    lines = header_lines(text)
    return _build(data, source, lines)


def _tables(data: dict, key: str, source: str, lines) -> list[Table]:
    return array_tables(data, key, source, lines, TABLE_KEYS.get(key))


_TRAIN_TABLES = ("inertia", "shaft", "gear", *COMPONENT_TABLES)


class _LazyTables(dict):
    """Table name -> its :class:`Table` list, made on first use (a large file read by
    the quick path never needs them)."""

    def __init__(self, data, source, lines):
        super().__init__()
        self._args = (data, source, lines)

    def __missing__(self, key):
        data, source, lines = self._args
        value = self[key] = _tables(data, key, source, lines)
        return value


def _build(data: dict, source: str, lines) -> Model:

    for key in data:
        if key not in TOP_LEVEL:
            raise ModelFileError(f"{source}: unknown table [{key}]{did_you_mean(key, TOP_LEVEL)}"
                                 "; valid tables: "
                                 + ", ".join(TOP_LEVEL))
    meta = plain_table(data, "model", source, lines, TABLE_KEYS["model"])
    version = meta.number("format_version", FORMAT_VERSION, integer=True)
    if version != FORMAT_VERSION:
        raise meta.error(f"this torsion reads format {FORMAT_VERSION}, the file says "
                         f"{version}", "format_version")
    name = meta.string("name", Path(source).stem if source != "<model>" else "model")
    description = meta.string("description", "")
    reference = meta.string("reference", None)
    meta.finish()

    tabs = _LazyTables(data, source, lines)
    inertias = _quick(data, "inertia", _quick_inertia) or [_inertia(t) for t in tabs["inertia"]]
    shafts = _quick(data, "shaft", _quick_shaft) or [_shaft(t) for t in tabs["shaft"]]
    gears = [_gear(t) for t in tabs["gear"]]
    from .geometry_keys import READERS

    components = [READERS[k](t) for k in COMPONENT_TABLES for t in tabs[k]]
    rotor = None
    if any(k in data for k in ROTOR_TABLES):
        from .rotor_file import read_rotor, torsional_parts

        rotor = read_rotor(tabs, source)
        # a rotor's own torsional train; broadband dampers attached to its disks
        # join it (the coupled transients of docs/rotor.md)
        if rotor is not None and not inertias and all(
                getattr(c, "table", "") == "broadband_damper"
                and getattr(c, "attach", None) for c in components):
            inertias, shafts = torsional_parts(rotor, keep={c.attach for c in components})
    if not inertias and not components:
        raise ModelFileError(f"{source}: the model has no [[inertia]]: add at least one")
    try:
        train = Train(name, inertias, shafts, gears, reference=reference,
                      description=description, components=components)
    except ModelError as exc:
        key, kind = getattr(exc, "key", None), getattr(exc, "part_kind", None)
        if key is not None and kind in _TRAIN_TABLES and exc.part_index is not None:
            raise tabs[kind][exc.part_index].error(getattr(exc, "bare", str(exc)),
                                                   key) from None
        cls = ModelFileError if isinstance(exc, UnitError) else type(exc)
        raise cls(f"{_part_location(exc, source, lines, data)}: {exc}") from None
    from .excitation_file import check_stations, read_excitations, read_loads, read_operating
    from .limits_file import read_limits

    operating = read_operating(data, source, lines)
    excitations = read_excitations(data, source, lines)
    check_stations(excitations, train, source, lines)
    loads = read_loads(data, source, lines, train)
    damping = read_damping(data, source, lines)
    limits = read_limits(_tables(data, "limit", source, lines), train)
    model = Model(train=train, operating=operating, excitations=excitations,
                  damping=damping, limits=limits, source=source, loads=loads, rotor=rotor)
    if "scenario" in data:
        from .scenario_file import read_scenarios

        model = replace(model, scenarios=read_scenarios(data, source, lines, model))
    if "measurement" in data:
        from .measurement_file import read_measurements

        model = replace(model, measurements=read_measurements(
            _tables(data, "measurement", source, lines), train))
    return model


# ------------------------------------------------------------- large plain files
_QUICK_KEYS = {"inertia": frozenset(("name", "inertia", "damping", "source")),
               "shaft": frozenset(("name", "from", "to", "stiffness", "damping", "diameter",
                                   "inner_diameter", "scf", "source"))}


def _quick(data: dict, kind: str, make) -> list | None:
    """All the ``[[kind]]`` tables as parts, if every one is plain and within bounds.

    The quick path of large files: no Table per part, no messages; each key is checked
    over the whole list at once.  It only accepts; any table it is not sure of (another
    key, a string quantity, a value out of bounds, a bad name) sends the whole list back
    to the table readers, which give the message.
    """
    items = data.get(kind)
    if (not isinstance(items, list) or len(items) < 64
            or not all(type(d) is dict for d in items)
            or not all(map(_QUICK_KEYS[kind].issuperset, items))):
        return None
    return make(items)


def _column(items, key, default=None) -> list:
    return [d.get(key, default) for d in items]


def _nums(v: list, kind: str, positive: bool = False) -> np.ndarray | None:
    """``v`` as floats if every one is a bare number :meth:`Table.quantity` accepts."""
    if not {type(x) for x in v} <= {float, int}:
        return None
    x = np.array(v, dtype=float)
    a = np.abs(x)
    lo, hi = LIMITS[kind]
    ok = (a == 0) | (((a >= lo) if lo is not None else True) & (a <= hi))
    return x if ok.all() and ((x > 0) if positive else (x >= 0)).all() else None


def _texts(v: list) -> bool:
    return {type(x) for x in v} <= {str} and all(map(str.strip, v))


def _quick_inertia(items) -> list | None:
    name, src = _column(items, "name"), _column(items, "source", "given")
    j, c = _nums(_column(items, "inertia"), "inertia"), _nums(_column(items, "damping", 0.0),
                                                             "damping")
    if j is None or c is None or not (_texts(name) and _texts(src)):
        return None
    return list(map(Inertia, name, j.tolist(), c.tolist(), src))


def _quick_shaft(items) -> list | None:
    name, a, b = _column(items, "name"), _column(items, "from"), _column(items, "to")
    src, scf, dia = _column(items, "source", "given"), _column(items, "scf", 1.0), \
        _column(items, "diameter")
    k = _nums(_column(items, "stiffness"), "stiffness")
    c = _nums(_column(items, "damping", 0.0), "damping")
    inner = _nums(_column(items, "inner_diameter", 0.0), "length")
    if (k is None or c is None or inner is None or not ((k > 0) | (c > 0)).all()
            or not {type(x) for x in scf} <= {float, int}
            or not all(1.0 <= x <= MAX_NUMBER for x in scf)
            or not (_texts(name) and _texts(a) and _texts(b) and _texts(src))):
        return None
    given = [x is not None for x in dia]
    if any(given):
        d = _nums([x for x in dia if x is not None], "length", positive=True)
        if d is None or not (inner[given] < d).all():
            return None
    return [Shaft(n, f, to, kk, cc, diameter=None if dd is None else float(dd),
                  inner_diameter=ii, scf=float(s), source=so)
            for n, f, to, kk, cc, dd, ii, s, so in zip(
                name, a, b, k.tolist(), c.tolist(), dia, inner.tolist(), scf, src, strict=True)]


def _part_location(exc: ModelError, source: str, lines, data: dict) -> str:
    """``file:line`` of the table of the part a Train error names (or just ``file``)."""
    kind = getattr(exc, "part_kind", None)
    part = getattr(exc, "part", None)
    index = getattr(exc, "part_index", None)
    if kind is None:
        return source
    if index is None:
        names = [t.get("name") if isinstance(t, dict) else None
                 for t in data.get(kind, [])]
        index = names.index(part) if part in names else None
    at = lines.get(kind, [])
    if index is None or index >= len(at):
        return source
    return f"{source}:{at[index]}"


def _inertia(t: Table) -> Inertia:
    if t.has("geometry"):
        from .geometry_keys import read_inertia_geometry

        return read_inertia_geometry(t)
    part = Inertia(**read_fields(t, SCHEMA["inertia"], Inertia),
                   damping=station_damping(t), damping_law=station_law(t))
    t.finish()
    return part


def _shaft(t: Table) -> Shaft:
    from .geometry_keys import read_shaft, shaft_has_geometry

    if shaft_has_geometry(t):
        return read_shaft(t)
    kw = read_fields(t, SCHEMA["shaft"], Shaft,
                     skip=("stiffness",) if "characteristic" in t.data else ())
    char = kw.get("characteristic")
    if char is not None:
        k0, k = char.slope_at_zero, t.quantity("stiffness", "stiffness", None, minimum=0.0)
        if k is not None and not math.isclose(k, k0, rel_tol=1e-9, abs_tol=1e-300):
            raise t.error(f"is the characteristic's slope at zero twist ({k0:g} N*m/rad) "
                          "with a 'characteristic': leave it out", "stiffness")
        kw["stiffness"] = k0
    damping = shaft_damping(t, kw["stiffness"])
    t.finish()
    if (kw["stiffness"] == 0 and damping.is_zero and not kw.get("friction_torque")
            and char is None):
        raise t.error("stiffness and damping are both zero, so it connects nothing",
                      "stiffness")
    return call(t, Shaft, **kw, damping=damping.coefficient, damping_law=damping.law,
                dynamic_table=damping.table)


def _gear(t: Table) -> Gear:
    check_rules(t, RULES["gear"])
    kl = t.quantity("mesh_stiffness_linear", "linear_stiffness", None, positive=True)
    rb = t.quantity("base_radius", "length", None, positive=True)
    kw = read_fields(t, SCHEMA["gear"], Gear)
    t.finish()
    if kl is not None:   # the mesh stiffness on the line of action, referred to the shaft
        kw.update(mesh_stiffness=kl * rb**2, source=f"{kw.get('source', 'given')}; mesh "
                  f"{kl:g} N/m x base radius {rb:g} m squared")
    return call(t, Gear, **kw)
