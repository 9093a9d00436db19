"""Model files (TOML): load, save, and the bundled examples.

The format is described in ``docs/model-format.md``.  Files are data: they are parsed
with the standard :mod:`tomllib` and nothing in them is executed.  Every problem is a
:class:`~torsion.errors.ModelFileError` that names the file, the line of the table, the
part and the key.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from ..errors import ModelError, ModelFileError
from ..model.model import FORMAT_VERSION, Model
from ..model.parts import Gear, Inertia, Shaft
from ..model.train import Train
from ..units import short
from .damping_keys import (
    INERTIA_DAMPING_KEYS,
    SHAFT_DAMPING_KEYS,
    read_damping,
    shaft_damping,
    station_damping,
    station_law,
    write_damping,
    write_shaft_damping,
    write_station_damping,
)
from .geometry_keys import (
    COMPONENT_KEYS,
    COMPONENT_TABLES,
    INERTIA_GEOMETRY_KEYS,
    SHAFT_GEOMETRY_KEYS,
)
from .tables import Table, header_lines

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
}
TOP_LEVEL.update(COMPONENT_TABLES)  # [[crank]], [[coupling]], [[damper]], [[rotor]]

#: Largest speed ratio of one gear mesh (and 1/MAX_RATIO the smallest).
MAX_RATIO = 1e4

#: Every key each table may hold, over all its variants: a key outside these is named
#: before any other error of its table (:class:`~torsion.io.tables.Table`).
TABLE_KEYS: dict[str, frozenset] = {
    "model": frozenset(("name", "description", "reference", "format_version")),
    "inertia": frozenset(("name", "inertia", "source", *INERTIA_DAMPING_KEYS,
                          *INERTIA_GEOMETRY_KEYS)),
    "shaft": frozenset(("name", "from", "to", "stiffness", "diameter", "inner_diameter",
                        "scf", "source", *SHAFT_DAMPING_KEYS, *SHAFT_GEOMETRY_KEYS)),
    "gear": frozenset(("name", "from", "to", "ratio", "mesh_stiffness",
                       "mesh_stiffness_linear", "mesh_damping", "base_radius", "source")),
    **COMPONENT_KEYS,
    # [[limit]], over all the types of torsion.io.limits_file (keep in step with it)
    "limit": frozenset((
        "type", "element", "at", "range", "label", "max", "basis", "per_order",
        "combined", "nominal", "uts", "finish", "surface_factor", "size_factor",
        "reliability", "misc_factor", "safety_factor", "mean_stress", "sigma_b", "ck",
        "rated_speed", "diameter", "tkw", "pkw", "tkmax", "frequency_factor",
        "temperature_factor", "gear", "rated_torque", "fraction", "transmitted_torque",
        "part", "between", "from", "to", "speeds", "rolling_stations")),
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
        from ..errors import did_you_mean

        names = bundled_examples()
        more = did_you_mean(name, names)
        raise ModelFileError(f"no bundled example called {name!r}{more}; "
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
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelFileError(f"{source}: not valid TOML: {exc}") from None
    lines = header_lines(text)
    return _build(data, source, lines)


def _tables(data: dict, key: str, source: str, lines) -> list[Table]:
    v = data.get(key, [])
    at = lines.get(key, [])
    if isinstance(v, dict):
        raise ModelFileError(f"{source}: '{key}' must be an array of tables: write "
                             f"[[{key}]], not [{key}]")
    if not isinstance(v, list):
        raise ModelFileError(f"{source}: '{key}' must be an array of tables [[{key}]]")
    return [Table(item, key, i, source, at[i] if i < len(at) else None,
                  keys=TABLE_KEYS.get(key))
            for i, item in enumerate(v)]


def _build(data: dict, source: str, lines) -> Model:
    from ..errors import did_you_mean

    for key in data:
        if key not in TOP_LEVEL:
            more = did_you_mean(key, TOP_LEVEL)
            raise ModelFileError(f"{source}: unknown table [{key}]{more}; valid tables: "
                                 + ", ".join(TOP_LEVEL))
    mt = data.get("model", {})
    if not isinstance(mt, dict):
        raise ModelFileError(f"{source}: 'model' must be a table [model]")
    meta = Table(mt, "model", None, source, (lines.get("model") or [None])[0],
                 keys=TABLE_KEYS["model"])
    version = meta.number("format_version", FORMAT_VERSION, integer=True)
    if version != FORMAT_VERSION:
        raise meta.error(f"this torsion reads format {FORMAT_VERSION}, the file says "
                         f"{version}", "format_version")
    name = meta.string("name", Path(source).stem if source != "<model>" else "model")
    description = meta.string("description", "")
    reference = meta.string("reference", None)
    meta.finish()

    tabs = {k: _tables(data, k, source, lines) for k in ("inertia", "shaft", "gear")}
    inertias = [_inertia(t) for t in tabs["inertia"]]
    shafts = [_shaft(t) for t in tabs["shaft"]]
    gears = [_gear(t) for t in tabs["gear"]]
    inertias, shafts, gears, reference = _expand(data, source, lines, inertias, shafts,
                                                 gears, reference, tabs)
    if not inertias:
        raise ModelFileError(f"{source}: the model has no [[inertia]]: add at least one")
    _check_derived(inertias, shafts, gears, source, lines, data)
    try:
        train = Train(name, inertias, shafts, gears, reference=reference,
                      description=description)
    except ModelError as exc:
        from .geometry_keys import relocate

        relocate(exc, inertias, shafts, gears)  # generated parts: their table's line
        raise type(exc)(f"{_part_location(exc, source, lines, data)}: {exc}") from None
    from .excitation_file import check_stations, read_excitations, read_loads, read_operating
    from .limits_file import read_limits

    operating = read_operating(data, source, lines)
    excitations = read_excitations(data, source, lines)
    check_stations(excitations, train, source, lines)
    loads = read_loads(data, source, lines, train)
    damping = read_damping(data, source, lines)
    limits = read_limits(_tables(data, "limit", source, lines), train)
    return Model(train=train, operating=operating, excitations=excitations, damping=damping,
                 limits=limits, source=source, loads=loads)


def _expand(data, source, lines, inertias, shafts, gears, reference, tabs):
    """Geometry and components (torsion.io.geometry_keys) into plain part lists."""
    from .geometry_keys import Expansion, assemble_parts, chain_order

    comps = {k: _tables(data, k, source, lines) for k in COMPONENT_TABLES}
    plain_s = [(i, s) for i, s in enumerate(shafts) if not isinstance(s, Expansion)]
    exp_s = [(i, s) for i, s in enumerate(shafts) if isinstance(s, Expansion)]
    try:
        out_i, out_s, out_g, derived = assemble_parts(
            list(enumerate(inertias)), plain_s, list(enumerate(gears)), exp_s, comps,
            {k: [t.data for t in v] for k, v in tabs.items()})
    except ModelFileError:
        raise
    except ModelError as exc:
        raise ModelFileError(f"{source}: {exc}") from None
    generated = len(out_i) != len(inertias)
    if derived and generated:
        order = chain_order(out_i, out_s, out_g)
        if order is not None:
            first = out_i[0].name
            pos = {p.name: p for p in out_i}
            out_i = [pos[n] for n in order]
            if reference is None and out_i[0].name != first:
                reference = first
    return out_i, out_s, out_g, reference


def _check_derived(inertias, shafts, gears, source, lines, data) -> None:
    """Hold the parts' values (also those derived from geometry) to the magnitudes of
    :data:`torsion.units.LIMITS`, so that no assembled matrix overflows."""
    from ..errors import UnitError
    from ..units import check_magnitude

    checks = [(p, "inertia", "inertia", "inertia") for p in inertias]
    checks += [(p, "shaft", "stiffness", "stiffness") for p in shafts]
    checks += [(p, "shaft", "damping", "damping") for p in shafts]
    checks += [(p, "inertia", "damping", "damping") for p in inertias]
    checks += [(p, "gear", "mesh_stiffness", "stiffness") for p in gears]
    for part, kind, attr, unit_kind in checks:
        value = getattr(part, attr)
        if value is None:
            continue
        try:
            check_magnitude(float(value), unit_kind, "")
        except UnitError as exc:
            exc.part_kind, exc.part = kind, part.name
            where = _part_location(exc, source, lines, data)
            src = getattr(part, "source", "given")
            derived = f" (source: {short(src, 70)})" if src and src != "given" else ""
            raise ModelFileError(f"{where}: {kind} {short(part.name)}, key {attr!r}"
                                 f"{exc}{derived}".replace(": :", ":")) from None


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
    name = t.string("name")
    if t.has("geometry"):
        from .geometry_keys import read_inertia_geometry

        if t.has("inertia"):
            raise t.error("give 'inertia' or 'geometry', not both", "geometry")
        value, src = read_inertia_geometry(t)
        given = t.string("source", None)
        part = Inertia(name=name, inertia=value, damping=station_damping(t),
                       source=(given + "; " if given else "") + src,
                       damping_law=station_law(t))
        t.finish()
        return part
    part = Inertia(
        name=name,
        inertia=t.quantity("inertia", "inertia", minimum=0.0),
        damping=station_damping(t),
        source=t.string("source", "given"),
        damping_law=station_law(t),
    )
    t.finish()
    return part


def _shaft(t: Table) -> Shaft:
    from .geometry_keys import read_shaft, shaft_has_geometry

    if shaft_has_geometry(t):
        return read_shaft(t)
    name = t.string("name")
    frm = t.string("from")
    to = t.string("to")
    stiffness = t.quantity("stiffness", "stiffness", minimum=0.0)
    damping = shaft_damping(t, stiffness)
    diameter = t.quantity("diameter", "length", None, positive=True)
    inner = t.quantity("inner_diameter", "length", 0.0, minimum=0.0)
    scf = t.number("scf", 1.0, minimum=1.0)
    source = t.string("source", "given")
    t.finish()
    if stiffness == 0 and damping.is_zero:
        raise t.error("stiffness and damping are both zero, so it connects nothing",
                      "stiffness")
    if diameter is not None and inner >= diameter:
        raise t.error("must be smaller than 'diameter'", "inner_diameter")
    return Shaft(name, frm, to, stiffness, damping.coefficient, diameter=diameter,
                 inner_diameter=inner, scf=scf, source=source, damping_law=damping.law,
                 dynamic_table=damping.table)


def _gear(t: Table) -> Gear:
    name = t.string("name")
    frm = t.string("from")
    to = t.string("to")
    ratio = t.number("ratio", positive=True, maximum=MAX_RATIO)
    if ratio < 1 / MAX_RATIO:
        raise t.error(f"{ratio:g} is too small: at least {1 / MAX_RATIO:g} (a speed ratio "
                      f"beyond 1:{MAX_RATIO:g} in one mesh)", "ratio")
    ks = t.quantity("mesh_stiffness", "stiffness", None, positive=True)
    kl = t.quantity("mesh_stiffness_linear", "linear_stiffness", None, positive=True)
    cm = t.quantity("mesh_damping", "damping", 0.0, minimum=0.0)
    rb = t.quantity("base_radius", "length", None, positive=True)
    source = t.string("source", "given")
    t.finish()
    if kl is not None:
        if ks is not None:
            raise t.error("give 'mesh_stiffness' or 'mesh_stiffness_linear', not both",
                          "mesh_stiffness_linear")
        if rb is None:
            raise t.error("needs 'base_radius' (of the 'from' gear) to refer it to the "
                          "shaft", "mesh_stiffness_linear")
        ks = kl * rb**2
        source = f"{source}; mesh {kl:g} N/m x base radius {rb:g} m squared"
    elif rb is not None:
        raise t.error("is only used with 'mesh_stiffness_linear'", "base_radius")
    return Gear(name, frm, to, ratio, mesh_stiffness=ks, mesh_damping=cm, source=source)


# ============================================================================ saving
def dumps(model: Model | Train) -> str:
    """Write a model as TOML text (SI numbers).

    Parameters
    ----------
    model : Model or Train
        What to write.

    Returns
    -------
    str
        TOML that :func:`loads` reads back to an equal model.
    """
    import tomli_w

    train = model.train if isinstance(model, Model) else model
    meta: dict = {"format_version": FORMAT_VERSION, "name": train.name}
    if train.description:
        meta["description"] = train.description
    if train.reference is not None:
        meta["reference"] = train.reference
    doc: dict = {"model": meta}
    from .geometry_keys import spec_tables

    specs = spec_tables(train)  # geometry/components: write what the user wrote
    if specs is not None and _reloads_equal(meta, specs, train):
        doc.update(specs)
    else:
        doc.update(_plain_tables(train))
    if isinstance(model, Model):
        from .excitation_file import write_sections

        doc.update(write_sections(model))
        doc.update(write_damping(model.damping))
    if isinstance(model, Model) and model.limits:
        from .limits_file import limits_to_tables

        doc["limit"] = limits_to_tables(model.limits)
    return tomli_w.dumps(doc)


def _reloads_equal(meta: dict, specs: dict, train: Train) -> bool:
    """True if the user's tables rebuild exactly this train (not changed since loading)."""
    import tomli_w

    try:
        again = loads(tomli_w.dumps({"model": meta, **specs})).train
    except (ModelError, TypeError, ValueError):
        return False
    return again == train


def _plain_tables(train: Train) -> dict:
    doc: dict = {}
    doc["inertia"] = [_drop_defaults({"name": p.name, "inertia": p.inertia,
                                      "damping": p.damping, "source": p.source,
                                      **write_station_damping(p)},
                                     {"damping": 0.0, "source": "given"})
                      for p in train.inertias]
    if train.shafts:
        doc["shaft"] = [_drop_defaults({
            "name": s.name, "from": s.from_, "to": s.to, "stiffness": s.stiffness,
            "diameter": s.diameter,
            "inner_diameter": s.inner_diameter, "scf": s.scf, "source": s.source,
            **write_shaft_damping(s)},
            {"diameter": None, "inner_diameter": 0.0, "scf": 1.0,
             "source": "given"}) for s in train.shafts]
    if train.gears:
        doc["gear"] = [_drop_defaults({
            "name": g.name, "from": g.from_, "to": g.to, "ratio": g.ratio,
            "mesh_stiffness": g.mesh_stiffness, "mesh_damping": g.mesh_damping,
            "source": g.source},
            {"mesh_stiffness": None, "mesh_damping": 0.0, "source": "given"})
            for g in train.gears]
    return doc


def save_model(model: Model | Train, path: str | Path) -> None:
    """Write a model file; see :func:`dumps`.

    Parameters
    ----------
    model : Model or Train
        What to write.
    path : str or pathlib.Path
        Destination file.
    """
    Path(path).write_text(dumps(model), encoding="utf-8")


def _drop_defaults(d: dict, defaults: dict) -> dict:
    return {k: v for k, v in d.items() if not (k in defaults and v == defaults[k])
            and v is not None}
