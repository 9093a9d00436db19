"""The ``[[scenario]]`` tables of a model file: transient scenarios, read and written.

The keys are declared in :data:`torsion.io.schema.SCHEMA` (``scenario``, ``scenario.initial``,
``scenario.drive``, ``scenario.load``, ``scenario.event``; ``docs/model-format-scenario.md``)
and the checks are the model's (:mod:`torsion.model.scenario`, unique names:
:class:`~torsion.model.model.Model`).  Every message names the file, the line, the scenario,
the sub-table and the key.
"""

from __future__ import annotations

from dataclasses import replace

from ..errors import ModelError
from ..model.scenario import SCENARIO_LAWS, InitialState, Scenario, ScenarioEvent, check_scenario
from ..units import short
from .schema import SCHEMA, keys, read_fields, read_source, read_table, write_fields
from .tables import SubTable, Table, array_tables, call, located

#: The keys of each scenario table (unknown keys are named first, with a did-you-mean).
SCENARIO_KEYS = {t: keys(t) for t in ("scenario", "scenario.load", "scenario.event")}


def read_scenarios(data: dict, source: str, lines, model) -> tuple:
    """The ``[[scenario]]`` tables as a tuple of :class:`Scenario`.

    Parameters
    ----------
    data : dict
        The whole parsed model file.
    source : str
        File name for messages.
    lines : dict
        Header line numbers (:func:`torsion.io.tables.header_lines`).
    model : Model
        The model read so far (its train and excitations are what the scenarios may
        name).

    Returns
    -------
    tuple of Scenario
        In file order.

    Raises
    ------
    ModelFileError
        For a bad key or value, naming file:line, scenario, table and key.
    """
    at, out = lines.get("scenario", []), ()
    for i, t in enumerate(array_tables(data, "scenario", source, lines,
                                       SCENARIO_KEYS["scenario"])):
        nxt = at[i + 1] if i + 1 < len(at) else None
        subs = {k: _sub_tables(t, k, lines, nxt) for k in ("load", "event")}
        initial = {st: read_table(SubTable(v, t, f"initial.{st}"), SCHEMA["scenario.initial"],
                                  InitialState) for st, v in _initial(t).items()}
        loads = tuple(map(_read_load, subs["load"]))
        events = [(et, e) for et in subs["event"] for e in _read_event(et)]
        subs["event"] = [et for et, _ in events]    # the table of each event
        kw = read_source(t, SCHEMA["scenario"], Scenario)
        t.finish()
        try:
            sc = Scenario(**kw, initial=initial, loads=loads, events=tuple(e for _, e in events))
            replace(model, scenarios=(*out, sc))      # a name used twice
            check_scenario(sc, model)
        except ModelError as exc:       # placed at the table its index names
            kind, j = getattr(exc, "index", None) or (None, None)
            raise located(subs[kind][j] if kind in subs else t, exc) from None
        out += (sc,)
    return out


def _initial(t: Table) -> dict:
    raw = t.raw("initial", {})
    if not isinstance(raw, dict):
        raise t.error("expected a table { STATION = { angle = ..., speed = ... } }, "
                      f"got {short(raw)}", "initial")
    return raw


def _sub_tables(t: Table, kind: str, lines, nxt) -> list:
    """The ``[[scenario.KIND]]`` tables of scenario ``t``, each at its own header line."""
    section, items = f"scenario.{kind}", t.raw(kind, [])
    if isinstance(items, dict):
        raise t.error(f"write [[{section}]] (an array of tables), not [{section}]", kind)
    if not isinstance(items, list):
        raise t.error(f"expected [[{section}]] tables, got {short(items)}", kind)
    for j, d in enumerate(items):
        if not isinstance(d, dict):
            raise t.error(f"entry {j + 1}: expected a table, got {short(d)}", kind)
    at = [n for n in lines.get(section, []) if (t.line is None or n > t.line)
          and (nxt is None or n < nxt)]
    return [Table(d, section, j, t.file, at[j] if j < len(at) else t.line,
                  keys=SCENARIO_KEYS[section], outer=t) for j, d in enumerate(items)]


def _read_load(t: Table):
    from ..excitation.load import Load
    from .excitation_file import load_law

    if t.raw("law", None) == "balance":
        raise t.error("law 'balance' has no meaning in a transient (a kinematic 'drive' "
                      "holds the speed); laws: " + ", ".join(SCENARIO_LAWS), "law")
    kw = read_fields(t, SCHEMA["scenario.load"], Load)
    torque, speed = load_law(t, kw["law"])
    t.finish()
    return call(t, Load, **kw, torque=torque, speed=speed, where=t.where(), at_key="torque")


def _read_event(t: Table) -> tuple:
    kw = read_fields(t, SCHEMA["scenario.event"], ScenarioEvent)
    cylinder = t.raw("cylinder", None)
    t.finish()
    return call(t, ScenarioEvent.each, **kw, cylinder=cylinder)


def write_scenarios(scenarios) -> list[dict]:
    """The ``[[scenario]]`` tables of a model's scenarios (SI values that read back equal).

    Parameters
    ----------
    scenarios : sequence of Scenario
        The scenarios.

    Returns
    -------
    list of dict
        One dict per scenario; its ``load`` and ``event`` entries are lists of dicts
        (written as ``[[scenario.load]]`` / ``[[scenario.event]]`` blocks).
    """
    from .excitation_file import write_load

    return [write_fields(sc, SCHEMA["scenario"]) | {k: v for k, v in (
        ("initial", {st: write_fields(InitialState(*v), SCHEMA["scenario.initial"])
                     for st, v in sc.initial.items()}),
        ("load", [write_load(ld) for ld in sc.loads]),
        ("event", [write_fields(ev, SCHEMA["scenario.event"]) | (
            {} if ev.cylinder is None else {"cylinder": ev.cylinder}) for ev in sc.events]),
    ) if v} for sc in scenarios]
