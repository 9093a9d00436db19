"""The ``[[scenario]]`` tables of a model file, read and written from their declarations
(:data:`torsion.io.schema.SCHEMA` ``scenario``, ``scenario.initial``, ``scenario.drive``,
``scenario.load``, ``scenario.event``); the checks are the model's
(:mod:`torsion.model.scenario`; unique names: :class:`~torsion.model.model.Model`)."""

from __future__ import annotations

from dataclasses import replace

from ..excitation.schema import SOURCE_SCHEMA
from ..model.scenario import SCENARIO_LAWS, InitialState, Scenario, check_scenario
from ..units import short
from .schema import SCHEMA, keys, read_keys, read_table, write_fields, write_source
from .tables import Table, array_tables, call


def read_scenarios(data: dict, source: str, lines, model) -> tuple:
    """The ``[[scenario]]`` tables as a tuple of :class:`Scenario`, in file order (a bad
    key or value: a ModelFileError naming file:line, scenario, sub-table and key).

    Parameters
    ----------
    data, source, lines : dict, str, dict
        The parsed file, its name for messages and its header lines
        (:func:`torsion.io.tables.header_lines`).
    model : Model
        The model read so far (its train and excitations are what the scenarios may
        name).
    """
    out: tuple = ()
    for t in array_tables(data, "scenario", source, lines, keys("scenario")):
        sc = read_table(t, SCHEMA["scenario"], Scenario, specials=_SPECIALS)
        call(t, _check, sc, model, out)
        out += (sc,)
    return out


def _check(sc, model, before) -> None:
    check_scenario(sc, replace(model, scenarios=(*before, sc)))  # (a name used twice)


def _initial(t: Table, kw) -> dict:
    raw = t.raw("initial", {})
    if not isinstance(raw, dict):
        raise t.error("expected a table { STATION = { angle = ..., speed = ... } }, "
                      f"got {short(raw)}", "initial")
    return {"initial": {st: read_table(t.sub(v, f"initial.{st}"), SCHEMA["scenario.initial"],
                                       InitialState) for st, v in raw.items()}}


def _law(t: Table, kw) -> dict:
    """A scenario load's law (not 'balance'), torque and speed."""
    if t.raw("law") == "balance":
        raise t.error("law 'balance' has no meaning in a transient (a kinematic 'drive' "
                      "holds the speed); laws: " + ", ".join(SCENARIO_LAWS), "law")
    return {"law": t.string("law", choices=SCENARIO_LAWS), "where": t.where(),
            **read_keys(t, SOURCE_SCHEMA["load"][2:4], None)}


_SPECIALS = {"initial": _initial, "load": {"law": _law},
             "event": {"cylinder": lambda t, kw: {"cylinder": t.raw("cylinder", None)}}}


def write_scenarios(scenarios) -> list[dict]:
    """The ``[[scenario]]`` tables of a model's scenarios (SI values that read back equal;
    ``load`` and ``event``: lists written as ``[[scenario.load]]`` ... blocks).

    Parameters
    ----------
    scenarios : sequence of Scenario
        The scenarios.
    """
    return [write_fields(sc, SCHEMA["scenario"], skip=("load", "event")) | {k: v for k, v in (
        ("initial", {st: write_fields(v, SCHEMA["scenario.initial"])
                     for st, v in sc.initial.items()}),
        ("load", [write_source(ld, SOURCE_SCHEMA["load"]) for ld in sc.loads]),
        ("event", [write_fields(ev, SCHEMA["scenario.event"]) for ev in sc.events]),
    ) if v} for sc in scenarios]
