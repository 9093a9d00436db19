"""Saving model files: a Model or Train as TOML text (SI numbers; the format is
``docs/model-format.md``; :mod:`torsion.io.model_file` loads and re-exports these)."""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..model.model import FORMAT_VERSION, Model
from ..model.parts import Inertia, Shaft
from ..model.schema.damping import DAMPING_SCHEMA, INERTIA_DAMPING
from ..model.train import Train
from . import geometry_keys as geo
from .damping_keys import _write_shaft_damping
from .schema import SCHEMA, write_fields, write_source


def dumps(model: Model | Train) -> str:
    """A model as TOML text (SI numbers) that :func:`~torsion.io.model_file.loads` reads
    back to an equal model (a lateral rotor as its ``[[disk]]``, ``[[beam]]`` and
    ``[[bearing]]`` tables, without the torsional train that reading makes of them).

    Parameters
    ----------
    model : Model or Train
        What to write.
    """
    train = model.train if isinstance(model, Model) else model
    rotor_tables, derived = {}, False
    if isinstance(model, Model) and getattr(model, "rotor", None) is not None:
        from .rotor_file import _write_rotor

        rotor_tables, derived = _write_rotor(model.rotor, train)
    meta = {"format_version": FORMAT_VERSION, **write_fields(train, SCHEMA["model"])}
    # of a rotor's own train only the dampers on its disks are written
    doc: dict = {"model": meta, **_train_tables(train, parts=not derived), **rotor_tables}
    if isinstance(model, Model):
        from .excitation_file import write_sections
        from .limits_file import _write_limits
        from .measurement_file import _write_measurements
        from .scenario_file import write_scenarios

        doc.update(write_sections(model))
        if (d := model.damping) is not None:    # with 'ratios' alpha and beta follow
            doc["damping"] = {"type": d.type, **write_source(d, DAMPING_SCHEMA[
                f"damping.{d.type}"], skip=("alpha", "beta") if d.ratios else ())}
        for key, items, write in (("limit", model.limits, _write_limits),
                                  ("scenario", model.scenarios, write_scenarios),
                                  ("measurement", model.measurements, _write_measurements)):
            if items:
                doc[key] = write(items)
    return _toml_text(doc)


def _toml_text(doc: dict) -> str:
    """TOML text: arrays of tables as ``[[name]]`` blocks of ``key = value`` lines (what
    :mod:`.fast_toml` reads; a scenario's as ``[[scenario.load]]`` ... after it), else tomli-w."""
    import tomli_w

    out = []
    for key, value in doc.items():
        if not _tables(value):
            out.append(tomli_w.dumps({key: value}))
            continue
        for item in value:
            subs = {k: v for k, v in item.items() if key == "scenario" and _tables(v)}
            out.append(_block(key, item, subs))
            out += [_block(f"{key}.{k}", row) for k, rows in subs.items() for row in rows]
    return "\n".join(out)


def _tables(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _block(name: str, item: dict, skip=()) -> str:
    return f"[[{name}]]\n" + "".join(f"{_toml_key(k)} = {_literal(v)}\n"
                                     for k, v in item.items() if k not in skip)


def _toml_key(k: str) -> str:
    return k if re.fullmatch(r"[A-Za-z0-9_\-]+", k) else json.dumps(k)


def _literal(v) -> str:
    """One TOML value (inline form; a string's escapes are JSON's, valid in TOML)."""
    if isinstance(v, str):
        plain = v.isprintable() and '"' not in v and "\\" not in v
        return f'"{v}"' if plain else json.dumps(v, ensure_ascii=False).replace(
            "\x7f", "\\u007f")
    if isinstance(v, bool | int | float):
        return str(v).lower() if isinstance(v, bool) else str(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(map(_literal, v)) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_literal(x)}"
                                for k, x in v.items()) + " }" if v else "{}"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _train_tables(train: Train, parts: bool = True) -> dict:
    """The train's tables: its parts as listed (``parts``), geometric shafts and
    components as their own tables (what the user means, not the parts derived)."""
    inertias, shafts = train.given or (train.inertias, train.shafts)
    doc = {"inertia": [_write_inertia(p) for p in inertias],
           "shaft": [_write_shaft(s) for s in shafts],
           "gear": [write_fields(g, SCHEMA["gear"]) for g in train.gears]} if parts else {}
    doc = {k: v for k, v in doc.items() if v or k == "inertia"}
    for c in train.components:
        table, data = geo._write_component(c)
        doc.setdefault(table, []).append(data)
    return doc


def _write_inertia(p) -> dict:
    out = write_fields(p, SCHEMA["inertia"]) if isinstance(p, Inertia) else (
        geo._write_inertia(p))
    if p.damping or p.damping_law is not None:      # (most stations have none: quicker)
        out |= {**write_fields(p, INERTIA_DAMPING[:1]), **write_source(p, INERTIA_DAMPING[2:])}
    return out


def _write_shaft(s) -> dict:
    if not isinstance(s, Shaft):
        return geo._write_shaft(s)
    out = write_fields(s, SCHEMA["shaft"])
    if s.characteristic is not None:
        out.pop("stiffness", None)      # the characteristic's slope at zero twist
    return {**out, **_write_shaft_damping(s)}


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
