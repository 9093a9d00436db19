"""``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables: the lateral rotor (issue 14).

The keys are declared in :data:`torsion.rotor.schema.ROTOR_SCHEMA` (docs/rotor.md), the
parts and their checks are :mod:`torsion.rotor.parts`; a file with only these tables gets
the rotor's own torsional train (:func:`torsion.rotor.assembly.torsional_parts`).
"""

from __future__ import annotations

from ..errors import ModelError, ModelFileError
from ..rotor.assembly import torsional_parts  # noqa: F401  (re-exported)
from ..rotor.parts import Beam, Bearing, Disk, LateralRotor
from ..rotor.schema import ROTOR_SCHEMA, ROTOR_TABLES  # noqa: F401  (re-exported)
from .schema import keys, read_table, write_fields

#: Every key of each lateral table.
ROTOR_KEYS = {k: keys(fields) for k, fields in ROTOR_SCHEMA.items()}

_MAKE = {"disk": Disk, "beam": Beam.build, "bearing": Bearing.build}


def read_rotor(tables: dict, source: str) -> LateralRotor | None:
    """The lateral rotor of a model file, or None if it has no lateral table.

    Parameters
    ----------
    tables : dict
        Table name -> list of :class:`~torsion.io.tables.Table` (``disk``, ``beam``,
        ``bearing``).
    source : str
        The file, for messages.
    """
    made = {k: tuple(read_table(t, ROTOR_SCHEMA[k], make) for t in tables[k])
            for k, make in _MAKE.items()}
    if not any(made.values()):
        return None
    try:
        rotor = LateralRotor(made["disk"], made["beam"], made["bearing"])
        from ..rotor.assembly import _chain

        _chain(rotor)
    except ModelError as exc:
        if getattr(exc, "part_kind", None) is not None:
            raise tables[exc.part_kind][exc.part_index].error(exc.bare, exc.key) from None
        raise ModelFileError(f"{source}: {exc}") from None
    return rotor


def _table(part, fields) -> dict:
    """A part's table: its fields (the build-only keys left out), one value for equal
    x and y."""
    out = write_fields(part, [f for f in fields if hasattr(part, f.name)])
    for one, x, y in (("stiffness", "kxx", "kyy"), ("damping", "cxx", "cyy")):
        if x in out and out.get(y) == out[x]:
            out = {(one if k == x else k): v for k, v in out.items() if k != y}
    return out


def write_rotor(rotor: LateralRotor, train=None) -> tuple[dict, bool]:
    """The ``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables of a lateral rotor.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    train : Train, optional
        The model's torsional train.

    Returns
    -------
    tables : dict
        ``{"disk": [...], "beam": [...], "bearing": [...]}`` (the empty ones left out).
    derived : bool
        True when ``train`` is the one the rotor's tables make (with the
        ``[[broadband_damper]]`` s on its disks): its ``[[inertia]]``/``[[shaft]]``
        tables are then left out, as reading makes them again.
    """
    tables = {k: [_table(p, ROTOR_SCHEMA[k]) for p in parts] for k, parts in
              (("disk", rotor.disks), ("beam", rotor.beams), ("bearing", rotor.bearings))}
    comps, derived = getattr(train, "components", ()), False
    if train is not None and not train.gears and all(
            getattr(c, "table", None) == "broadband_damper" and getattr(c, "attach", None)
            for c in comps):
        from ..model.train import Train

        try:
            made = torsional_parts(rotor, keep={c.attach for c in comps})
            if comps:
                made = Train(train.name, *made, components=comps)
                made = made.inertias, made.shafts
            derived = (list(train.inertias), list(train.shafts)) == tuple(map(list, made))
        except ModelError:
            pass
    return {k: v for k, v in tables.items() if v}, derived
