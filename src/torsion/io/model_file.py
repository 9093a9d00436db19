"""Model files (TOML, ``docs/model-format.md``): load, save, and the bundled examples.

Files are data, parsed by :mod:`tomllib`; every problem is a
:class:`~torsion.errors.ModelFileError` naming the file, the table's line, the part and the key.
"""

from __future__ import annotations

import dataclasses
import tomllib
from importlib import resources
from itertools import repeat
from pathlib import Path

import numpy as np

from ..criteria.schema import LIMIT_SCHEMA
from ..errors import ModelError, ModelFileError, UnitError, did_you_mean
from ..model.measurement import MEASUREMENT_FIELDS
from ..model.model import FORMAT_VERSION, Model
from ..model.parts import Gear, Inertia, Shaft
from ..model.schema import RULES
from ..model.schema.damping import INERTIA_DAMPING, SHAFT_DAMPING
from ..model.train import Train
from ..rotor.schema import ROTOR_SCHEMA, ROTOR_TABLES
from ..units import _RATE_KINDS, LIMITS
from . import geometry_keys as geo
from .damping_keys import _read_damping, _shaft_damping, _station_damping
from .fast_toml import parse
from .model_writer import dumps, save_model  # noqa: F401  (re-exported)
from .schema import SCHEMA, Field, _default, keys, read_fields, read_table
from .tables import MAX_COUNT, MAX_NUMBER, Table, array_tables, call, header_lines, plain_table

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
    **geo._COMPONENT_TABLES,  # [[crank]], [[coupling]], [[damper]], [[rotor]] ...
    "measurement": "measured records compared in the report (docs/measurements.md)",
    **ROTOR_TABLES,  # [[disk]], [[beam]], [[bearing]]
}

#: Every key each table may hold, over all its variants: a key outside these is named
#: before any other error of its table (:class:`~torsion.io.tables.Table`).
TABLE_KEYS: dict[str, frozenset] = {
    "model": keys("model"),
    "inertia": keys("inertia") | keys(INERTIA_DAMPING) | {"geometry", "material", "density"},
    "shaft": keys("shaft") | keys(SHAFT_DAMPING) | keys("shaft_geometry"),
    "gear": keys("gear"),
    **{k: keys(k) for k in geo._COMPONENT_TABLES},
    "limit": frozenset().union(*map(keys, LIMIT_SCHEMA.values())),  # over all the types
    "measurement": keys(MEASUREMENT_FIELDS),
    **{k: keys(fields) for k, fields in ROTOR_SCHEMA.items()},
}


def _data():
    return resources.files("torsion") / "data"


def bundled_examples() -> list[str]:
    """Names of the example models shipped with torsion."""
    return sorted(p.name[:-5] for p in _data().iterdir() if p.name.endswith(".toml"))


def example_path(name: str) -> Path:
    """Path of a bundled example.

    Parameters
    ----------
    name : str
        Example name (see :func:`bundled_examples`), with or without the
        ``example:`` prefix that ``torsion examples`` prints.
    """
    name = name.removeprefix("example:")
    p, names = _data() / f"{name}.toml", bundled_examples()
    if not p.is_file():
        raise ModelFileError(f"no bundled example called {name!r}{did_you_mean(name, names)}; "
                             f"bundled: {', '.join(names)}")
    return Path(str(p))


def _resolve(path_or_name: str | Path) -> Path:
    """A path, ``example:NAME`` or bare bundled name as a file path (else a ModelFileError)."""
    s = str(path_or_name)
    if not s.startswith("example:") and Path(s).exists():
        return Path(s)
    if s.startswith("example:") or ("/" not in s and not s.endswith(".toml")
                                    and s in bundled_examples()):
        return example_path(s)
    raise ModelFileError(f"{s}: no such model file (bundled examples: "
                         f"{', '.join('example:' + n for n in bundled_examples())})")


def load_model(path: str | Path) -> Model:
    """Read a model file into a validated :class:`~torsion.model.model.Model`.

    Parameters
    ----------
    path : str or pathlib.Path
        A TOML file, or ``example:NAME`` for a bundled example.

    Raises
    ------
    ModelFileError
        For a missing file, bad TOML, an unknown key, a wrong unit or value.
    ModelError
        For a bad train (unknown connection end, loop, disconnected part).
    """
    p = _resolve(path)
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
    """
    fast = parse(text)  # the plain subset large files are written in, else None
    if fast is None:
        try:
            fast = tomllib.loads(text), header_lines(text)
        except tomllib.TOMLDecodeError as exc:
            raise ModelFileError(f"{source}: not valid TOML: {exc}") from None
    return _build(fast[0], source, fast[1])


class _Tables(dict):
    """Table name -> its :class:`Table` list, made on first use (the quick path needs none)."""

    def __init__(self, data, source, lines):
        super().__init__()
        self.args = data, source, lines

    def __missing__(self, key):
        data, source, lines = self.args
        value = self[key] = array_tables(data, key, source, lines, TABLE_KEYS.get(key))
        return value


def _build(data: dict, source: str, lines) -> Model:
    from ..rotor.assembly import torsional_parts
    from .excitation_file import check_stations, read_excitations, read_loads, read_operating
    from .limits_file import _read_limit
    from .measurement_file import _read_measurement
    from .rotor_file import _read_rotor
    from .scenario_file import read_scenarios

    for key in data:
        if key not in TOP_LEVEL:
            raise ModelFileError(f"{source}: unknown table [{key}]{did_you_mean(key, TOP_LEVEL)}"
                                 "; valid tables: " + ", ".join(TOP_LEVEL))
    meta = plain_table(data, "model", source, lines, TABLE_KEYS["model"])
    kw = read_fields(meta, SCHEMA["model"], None)
    meta.finish()
    if kw.get("format_version", FORMAT_VERSION) != FORMAT_VERSION:
        raise meta.error(f"this torsion reads format {FORMAT_VERSION}, the file says "
                         f"{kw['format_version']}", "format_version")
    tabs, args = _Tables(data, source, lines), (data, source, lines)
    inertias = _quick(data, "inertia") or [_inertia(t) for t in tabs["inertia"]]
    shafts = _quick(data, "shaft") or [_shaft(t) for t in tabs["shaft"]]
    gears = [read_table(t, SCHEMA["gear"], Gear.from_linear_mesh, RULES["gear"])
             for t in tabs["gear"]]
    components = [geo._read_component(k, t) for k in geo._COMPONENT_TABLES for t in tabs[k]]
    rotor = _read_rotor(tabs, source) if any(k in data for k in ROTOR_TABLES) else None
    # a rotor's own torsional train; broadband dampers attached to its disks join it
    if rotor is not None and not inertias and all(getattr(c, "table", "") == "broadband_damper"
                                                  and getattr(c, "attach", None)
                                                  for c in components):
        inertias, shafts = torsional_parts(rotor, keep={c.attach for c in components})
    if not inertias and not components:
        raise ModelFileError(f"{source}: the model has no [[inertia]]: add at least one")
    try:
        train = Train(kw.get("name", Path(source).stem if source != "<model>" else "model"),
                      inertias, shafts, gears, reference=kw.get("reference"),
                      description=kw.get("description", ""), components=components)
    except ModelError as exc:
        raise _train_error(exc, tabs, *args) from None
    operating, excitations = read_operating(*args), read_excitations(*args)
    check_stations(excitations, train, source, lines)
    model = Model(train=train, operating=operating, excitations=excitations,
                  loads=read_loads(*args, train), damping=_read_damping(*args), source=source,
                  limits=tuple(_read_limit(t, train) for t in tabs["limit"]), rotor=rotor)
    model = dataclasses.replace(model, scenarios=read_scenarios(*args, model))
    return dataclasses.replace(model, measurements=tuple(
        _read_measurement(t, train) for t in tabs["measurement"]))


def _train_error(exc: ModelError, tabs, data: dict, source: str, lines) -> Exception:
    """A Train error at the table of the part it names (by index, else by name)."""
    kind, index = getattr(exc, "part_kind", None), getattr(exc, "part_index", None)
    if index is not None and getattr(exc, "key", None) is not None and kind in (
            "inertia", "shaft", "gear", *geo._COMPONENT_TABLES):
        return tabs[kind][index].error(getattr(exc, "bare", str(exc)), exc.key)
    if index is None and kind is not None:
        names = [d.get("name") if isinstance(d, dict) else None for d in data.get(kind, [])]
        index = names.index(exc.part) if getattr(exc, "part", None) in names else None
    at = lines.get(kind, []) if index is not None else ()
    cls = ModelFileError if isinstance(exc, UnitError) else type(exc)
    return cls(f"{source}:{at[index]}: {exc}" if index is not None and index < len(at)
               else f"{source}: {exc}")


# ------------------------------------------------------------- large plain files
#: The tables the quick path reads, by class; their special ``damping`` is a plain
#: quantity there when it is a bare number.
_QUICK = {"inertia": Inertia, "shaft": Shaft}
_DAMPING = Field("damping", "damping", "", minimum=0.0)


def _quick(data: dict, kind: str) -> list | None:
    """The ``[[kind]]`` tables as parts if all hold plain keys within bounds (checked a
    key at a time over the list), else None: the Table readers give the message."""
    items, cls = data.get(kind), _QUICK[kind]
    if (not isinstance(items, list) or len(items) < 64
            or not all(type(d) is dict for d in items)):
        return None
    fields = {f.key: f for f in SCHEMA[kind] if f.kind != "special"} | {"damping": _DAMPING}
    given = set().union(*items)
    if not given <= fields.keys():
        return None
    cols = {f.name: _column(items, f, _default(cls, f.name)) for f in map(fields.get, given)}
    parts = dataclasses.fields(cls)
    if None in cols.values() or any(p.default is dataclasses.MISSING and p.name not in cols
                                    for p in parts) or (
            kind == "shaft" and not _shafts_ok(cols, len(items))):
        return None
    try:
        return list(map(cls, *(cols.get(p.name) or repeat(p.default) for p in parts)))
    except ModelError:
        return None


def _column(items, f, default) -> list | None:
    """The values of ``f`` over ``items`` if its Table reader takes each one as it is."""
    col = [d.get(f.key, default) for d in items]
    vals = [v for v in col if v is not None] if default is None else col
    types = set(map(type, vals))
    if f.kind in ("string", "bool"):
        ok = types <= {bool} if f.kind == "bool" else types <= {str} and all(
            map(str.strip, vals)) and (not f.choices or set(vals) <= set(f.choices))
        return col if ok else None
    if not types <= {float, int} or f.kind in _RATE_KINDS:
        return None
    x, whole = np.array(vals, dtype=float), f.kind == "integer"
    if f.kind in ("number", "integer"):
        top = f.maximum if f.maximum is not None else MAX_COUNT if whole else MAX_NUMBER
        ok = ((x if f.maximum is not None or whole else np.abs(x)) <= top).all() and (
            not whole or (x == np.round(x)).all())
    else:
        (lo, hi), a = LIMITS[f.kind], np.abs(x)
        ok = ((a == 0) | ((a >= (lo or 0)) & (a <= hi))).all()
    if (not ok or (f.positive and not (x > 0).all())
            or (f.minimum is not None and not (x >= f.minimum).all())):
        return None
    out = iter(x.astype(int).tolist() if whole else x.tolist())
    return [None if v is None else next(out) for v in col] if default is None else list(out)


def _shafts_ok(c: dict, n: int) -> bool:
    """The shaft reader's check between keys: each connects something (a bore smaller
    than the diameter is the Shaft's own check)."""
    z = [0.0] * n
    return ((np.array(c["stiffness"]) > 0) | (np.array(c.get("damping", z)) > 0)
            | (np.array(c.get("friction_torque", z)) > 0)).all()


def _inertia(t: Table) -> Inertia:
    if t.has("geometry"):
        return geo._read_inertia(t)
    return read_table(t, SCHEMA["inertia"], Inertia, **_station_damping(t))


def _shaft(t: Table) -> Shaft:
    if (geometric := geo._read_shaft(t)) is not None:
        return geometric
    kw = read_fields(t, SCHEMA["shaft"], Shaft,
                     skip=("stiffness",) if "characteristic" in t.data else ())
    if (char := kw.get("characteristic")) is not None:
        kw["stiffness"] = call(t, char.stiffness, t.quantity("stiffness", "stiffness", None,
                                                             minimum=0.0))
    damping = _shaft_damping(t, kw["stiffness"])
    t.finish()
    if (kw["stiffness"] == 0 and damping.is_zero and not kw.get("friction_torque")
            and char is None):
        raise t.error("stiffness and damping are both zero, so it connects nothing",
                      "stiffness")
    return call(t, Shaft, **kw, damping=damping.coefficient, damping_law=damping.law,
                dynamic_table=damping.table)
