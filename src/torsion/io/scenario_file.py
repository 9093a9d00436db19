"""The ``[[scenario]]`` tables of a model file: transient scenarios, read and written.

Read by :func:`torsion.io.model_file._build` once the rest of the model is known (the
stations, shafts and excitations a scenario names are checked), written by
:func:`torsion.io.model_writer.dumps`.  The keys are declared in
:data:`torsion.io.schema.SCHEMA` (``scenario``, ``scenario.initial``, ``scenario.drive``,
``scenario.load``, ``scenario.event``; ``docs/model-format-scenario.md``).  Every message
names the file, the line, the scenario, the sub-table and the key.
"""

from __future__ import annotations

from ..errors import ModelError
from ..model.scenario import (
    SCENARIO_LAWS,
    InitialState,
    Scenario,
    ScenarioEvent,
    check_scenario,
)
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
    at = lines.get("scenario", [])
    out: list = []
    for i, t in enumerate(array_tables(data, "scenario", source, lines,
                                       SCENARIO_KEYS["scenario"])):
        nxt = at[i + 1] if i + 1 < len(at) else None
        subs = {k: _nested_tables(t, lines, nxt, k) if t.has(k) else []
                for k in ("load", "event")}
        sc = _read_one(t, subs)
        first = next((j for j, s in enumerate(out) if s.name == sc.name), None)
        if first is not None:
            raise t.error(f"a second scenario called {sc.name!r} (the first is "
                          f"[[scenario]] #{first + 1})", "name")
        try:
            check_scenario(sc, model)
        except ModelError as exc:
            raise _placed(t, subs, sc.events, exc) from None
        out.append(sc)
    return tuple(out)


def _placed(t: Table, subs: dict, events, exc: ModelError):
    """The error at the table it names (``exc.index = (kind, i)``), else the scenario's."""
    kind, j = getattr(exc, "index", None) or (None, None)
    if kind == "event":  # a list of cylinders is one table, several events
        j = getattr(events[j], "_table", j)
    return located(subs[kind][j] if kind else t, exc)


def _nested_tables(t: Table, lines, nxt, kind: str) -> list:
    section = f"scenario.{kind}"
    items = t.raw(kind)
    if isinstance(items, dict):
        raise t.error(f"write [[{section}]] (an array of tables), not [{section}]", kind)
    if not isinstance(items, list):
        raise t.error(f"expected [[{section}]] tables, got {short(items)}", kind)
    sub = [n for n in lines.get(section, []) if (t.line is None or n > t.line)
           and (nxt is None or n < nxt)]
    for j, d in enumerate(items):
        if not isinstance(d, dict):
            raise t.error(f"entry {j + 1}: expected a table, got {short(d)}", kind)
    return [Table(d, section, j, t.file, sub[j] if j < len(sub) else t.line,
                  keys=SCENARIO_KEYS[section], outer=t) for j, d in enumerate(items)]


def _read_one(t: Table, subs: dict) -> Scenario:
    initial = {}
    raw = t.raw("initial", {})
    if not isinstance(raw, dict):
        raise t.error("expected a table { STATION = { angle = ..., speed = ... } }, "
                      f"got {short(raw)}", "initial")
    for st, value in raw.items():
        initial[st] = read_table(SubTable(value, t, f"initial.{st}"),
                                 SCHEMA["scenario.initial"], InitialState)
    loads = tuple(_read_load(lt) for lt in subs["load"])
    events = tuple(e for et in subs["event"] for e in _read_event(et))
    kw = read_source(t, SCHEMA["scenario"], Scenario)
    t.finish()
    try:
        return Scenario(**kw, initial=initial, loads=loads, events=events)
    except ModelError as exc:
        raise _placed(t, subs, events, exc) from None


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


def _read_event(t: Table) -> list:
    kw = read_fields(t, SCHEMA["scenario.event"], ScenarioEvent)
    cyl = t.raw("cylinder", None)
    cylinders = cyl if isinstance(cyl, list) else [cyl]
    if not cylinders:
        raise t.error("expected cylinder numbers, got an empty list", "cylinder")
    t.finish()
    out = [call(t, ScenarioEvent, **kw, cylinder=c) for c in cylinders]
    for ev in out:
        object.__setattr__(ev, "_table", t.index)  # not a field: not compared
    return out


# --------------------------------------------------------------------------- writing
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

    out = []
    for sc in scenarios:
        d = write_fields(sc, SCHEMA["scenario"])
        if sc.initial:
            d["initial"] = {st: write_fields(InitialState(*v), SCHEMA["scenario.initial"])
                            for st, v in sc.initial.items()}
        if sc.loads:
            d["load"] = [write_load(ld) for ld in sc.loads]
        if sc.events:
            d["event"] = [write_fields(ev, SCHEMA["scenario.event"]) | (
                {} if ev.cylinder is None else {"cylinder": ev.cylinder}) for ev in sc.events]
        out.append(d)
    return out
