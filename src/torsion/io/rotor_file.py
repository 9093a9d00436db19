"""``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables: the lateral rotor (issue 14).

The keys are declared in :data:`torsion.rotor.schema.ROTOR_SCHEMA` (docs/rotor.md); a
disk is a :class:`~torsion.rotor.parts.Disk`, a beam a :meth:`~torsion.rotor.parts.Beam.build`
(a named ``material`` or its E, G and density), a bearing a
:meth:`~torsion.rotor.parts.Bearing.build` (one ``stiffness`` or ``kxx`` and ``kyy``); the
names are checked by :class:`~torsion.rotor.parts.LateralRotor`.  A model file with only
these tables gets the rotor's own torsional train
(:func:`torsion.rotor.assembly.torsional_parts`).  :func:`write_rotor` writes the tables
back (SI numbers, every beam with its ``youngs_modulus``, ``shear_modulus`` and
``density``), so that a saved model reads back equal.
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

    Returns
    -------
    LateralRotor or None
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
        The model's torsional train, to tell whether it is the one the rotor's tables
        make (:func:`~torsion.rotor.assembly.torsional_parts`).

    Returns
    -------
    tables : dict
        ``{"disk": [...], "beam": [...], "bearing": [...]}`` (the empty ones left out),
        values in SI that :func:`read_rotor` reads back to an equal rotor.
    derived : bool
        True when ``train`` is exactly the train the rotor makes: then the writer leaves
        out its ``[[inertia]]``/``[[shaft]]`` tables, which reading would make again
        (written out, they would read back as a train given beside the rotor).
    """
    tables = {k: [_table(p, ROTOR_SCHEMA[k]) for p in parts] for k, parts in
              (("disk", rotor.disks), ("beam", rotor.beams), ("bearing", rotor.bearings))}
    derived = False
    comps = train.components if train is not None else ()
    # the reader makes the rotor's own train also with [[broadband_damper]]s on its disks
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
