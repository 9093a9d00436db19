"""``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables: the lateral rotor (docs/rotor.md),
declared in :data:`torsion.rotor.schema.ROTOR_SCHEMA`, checked by :mod:`torsion.rotor.parts`."""

from __future__ import annotations

from ..errors import ModelError, ModelFileError
from ..model.train import Train
from ..rotor.assembly import _chain, torsional_parts
from ..rotor.parts import Beam, Bearing, Disk, LateralRotor
from ..rotor.schema import ROTOR_SCHEMA
from .schema import read_table, write_fields

_MAKE = {"disk": Disk, "beam": Beam.build, "bearing": Bearing.build}


def _read_rotor(tables: dict, source: str) -> LateralRotor | None:
    """The lateral rotor of the tables (name -> list of Table), or None if there are none."""
    made = {k: tuple(read_table(t, ROTOR_SCHEMA[k], make) for t in tables[k])
            for k, make in _MAKE.items()}
    if not any(made.values()):
        return None
    try:
        rotor = LateralRotor(made["disk"], made["beam"], made["bearing"])
        _chain(rotor)
    except ModelError as exc:
        if getattr(exc, "part_kind", None) is not None:
            raise tables[exc.part_kind][exc.part_index].error(exc.bare, exc.key) from None
        raise ModelFileError(f"{source}: {exc}") from None
    return rotor


def _table(part, fields) -> dict:
    """A part's table (the build-only keys left out; one value for equal x and y)."""
    out = write_fields(part, [f for f in fields if hasattr(part, f.name)])
    for one, x, y in (("stiffness", "kxx", "kyy"), ("damping", "cxx", "cyy")):
        if x in out and out.get(y) == out[x]:
            out = {(one if k == x else k): v for k, v in out.items() if k != y}
    return out


def _write_rotor(rotor: LateralRotor, train=None) -> tuple[dict, bool]:
    """A rotor's non-empty ``disk``/``beam``/``bearing`` tables, and whether ``train`` is the
    one they make (with the ``[[broadband_damper]]`` s on its disks), so reading makes it."""
    tables = {k: [_table(p, ROTOR_SCHEMA[k]) for p in parts] for k, parts in
              (("disk", rotor.disks), ("beam", rotor.beams), ("bearing", rotor.bearings))}
    comps, derived = getattr(train, "components", ()), False
    if train is not None and not train.gears and all(
            getattr(c, "table", None) == "broadband_damper" and getattr(c, "attach", None)
            for c in comps):
        try:
            made = torsional_parts(rotor, keep={c.attach for c in comps})
            if comps:
                made = Train(train.name, *made, components=comps)
                made = made.inertias, made.shafts
            derived = (list(train.inertias), list(train.shafts)) == tuple(map(list, made))
        except ModelError:
            pass
    return {k: v for k, v in tables.items() if v}, derived
