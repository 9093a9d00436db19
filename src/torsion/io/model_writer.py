"""Saving model files: a Model or Train as TOML text (SI numbers).

Moved from :mod:`torsion.io.model_file` (which loads, and re-exports every name here);
the format is described in ``docs/model-format.md``.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..model.model import FORMAT_VERSION, Model
from ..model.parts import Inertia, Shaft
from ..model.train import Train
from .damping_keys import (
    write_damping,
    write_shaft_damping,
    write_station_damping,
)
from .schema import SCHEMA, write_fields


def dumps(model: Model | Train) -> str:
    """Write a model as TOML text (SI numbers).

    Parameters
    ----------
    model : Model or Train
        What to write.

    Returns
    -------
    str
        TOML that :func:`~torsion.io.model_file.loads` reads back to an equal model.

    A lateral rotor is written as its ``[[disk]]``, ``[[beam]]`` and ``[[bearing]]``
    tables (:func:`torsion.io.rotor_file.write_rotor`); a torsional train that those
    tables make is then left out (reading makes it again).
    """
    train = model.train if isinstance(model, Model) else model
    rotor_tables, derived = {}, False
    if isinstance(model, Model) and getattr(model, "rotor", None) is not None:
        from .rotor_file import write_rotor

        rotor_tables, derived = write_rotor(model.rotor, train)
    meta: dict = {"format_version": FORMAT_VERSION, "name": train.name}
    if train.description:
        meta["description"] = train.description
    if train.reference is not None:
        meta["reference"] = train.reference
    # of a rotor's own train only the dampers on its disks are written
    doc: dict = {"model": meta, **_train_tables(train, parts=not derived)}
    doc.update(rotor_tables)
    if isinstance(model, Model):
        from .excitation_file import write_sections
        from .limits_file import limits_to_tables
        from .measurement_file import write_measurements
        from .scenario_file import write_scenarios

        doc.update(write_sections(model))
        doc.update(write_damping(model.damping))
        for key, items, write in (("limit", model.limits, limits_to_tables),
                                  ("scenario", model.scenarios, write_scenarios),
                                  ("measurement", model.measurements, write_measurements)):
            if items:
                doc[key] = write(items)
    return _toml_text(doc)


def _toml_text(doc: dict) -> str:
    """TOML text of a document: every array of tables as ``[[name]]`` blocks of
    ``key = value`` lines (the layout of the format's docs, and the plain subset that
    :mod:`torsion.io.fast_toml` reads quickly), other tables by tomli-w."""
    import tomli_w

    out = []
    for key, value in doc.items():
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for item in value:
                nested = {k: v for k, v in item.items() if key in _NESTED and
                          isinstance(v, list) and v and all(isinstance(x, dict) for x in v)}
                out.append(f"[[{key}]]\n" + "".join(f"{_toml_key(k)} = {_literal(v)}\n"
                                                    for k, v in item.items()
                                                    if k not in nested))
                for sub, rows in nested.items():  # [[scenario.load]] ... blocks
                    for row in rows:
                        out.append(f"[[{key}.{sub}]]\n" + "".join(
                            f"{_toml_key(k)} = {_literal(v)}\n" for k, v in row.items()))
        else:
            out.append(tomli_w.dumps({key: value}))
    return "\n".join(out)


#: Arrays of tables whose nested arrays of tables are written as ``[[key.sub]]``
#: blocks (``[[scenario.load]]``, ``[[scenario.event]]``).
_NESTED = frozenset(("scenario",))

_BARE = re.compile(r"[A-Za-z0-9_\-]+")


def _toml_key(k: str) -> str:
    return k if _BARE.fullmatch(k) else json.dumps(k)


def _literal(v) -> str:
    """One TOML value (inline form)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return str(v)
    if isinstance(v, str):
        if v.isprintable() and '"' not in v and "\\" not in v:
            return f'"{v}"'
        import tomli_w

        return tomli_w.dumps({"v": v})[4:].rstrip("\n")
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_literal(x) for x in v) + "]"
    if isinstance(v, dict):
        if not v:
            return "{}"
        return "{ " + ", ".join(f"{_toml_key(k)} = {_literal(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _train_tables(train: Train, parts: bool = True) -> dict:
    """The train's tables: its parts as listed (``parts``), geometric shafts and
    components as their own tables (what the user means, not the parts derived)."""
    from .geometry_keys import write_component, write_shaft

    inertias, shafts = train.given if train.given is not None else (train.inertias,
                                                                    train.shafts)
    doc: dict = {"inertia": [_write_inertia(p) for p in inertias]} if parts else {}
    if shafts and parts:
        doc["shaft"] = [_write_shaft(s) if isinstance(s, Shaft) else write_shaft(s)
                        for s in shafts]
    if train.gears and parts:
        doc["gear"] = [write_fields(g, SCHEMA["gear"]) for g in train.gears]
    for c in train.components:
        table, data = write_component(c)
        doc.setdefault(table, []).append(data)
    return doc


def _write_inertia(p) -> dict:
    if not isinstance(p, Inertia):
        from .geometry_keys import write_inertia_geometry

        return {**write_inertia_geometry(p), **write_station_damping(p)}
    out = write_fields(p, SCHEMA["inertia"])
    if p.damping:
        out["damping"] = p.damping
    return {**out, **write_station_damping(p)}


def _write_shaft(s: Shaft) -> dict:
    out = write_fields(s, SCHEMA["shaft"])
    ch = getattr(s, "characteristic", None)
    if ch is not None:
        out.pop("stiffness", None)      # the characteristic's slope at zero twist
        out["characteristic"] = {"twist": [float(x) for x in ch.twist],
                                 "torque": [float(x) for x in ch.torque]}
    return {**out, **write_shaft_damping(s)}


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
