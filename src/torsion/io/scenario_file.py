"""The ``[[scenario]]`` tables of a model file: transient scenarios, read and written.

Called from :func:`torsion.io.model_file._build` (reading, once the rest of the model
is known: the stations, shafts and excitations a scenario names are checked) and from
:func:`torsion.io.model_writer.dumps` (writing).  The keys are declared in
:data:`torsion.io.schema.SCHEMA` (``scenario``, ``scenario.initial``,
``scenario.drive``, ``scenario.load``, ``scenario.event``) and documented in
``docs/model-format-scenario.md``.  Every message names the file, the line, the
scenario, the sub-table and the key.
"""

from __future__ import annotations

from ..errors import ModelError
from ..model.scenario import (
    SCENARIO_LAWS,
    Drive,
    Scenario,
    ScenarioEvent,
    check_scenario,
)
from ..units import short, si_text
from .excitation_tables import _hz
from .schema import SCHEMA, keys, read_fields, write_fields
from .tables import SubTable, Table, array_tables, located

#: The keys of each scenario table (unknown keys are named first, with a did-you-mean).
SCENARIO_KEYS = {t: keys(t) for t in ("scenario", "scenario.initial", "scenario.drive",
                                      "scenario.load", "scenario.event")}

class _Nested(Table):
    """A ``[[scenario.load]]`` / ``[[scenario.event]]`` table, located through its
    scenario (``file:line: [[scenario]] 'run-up', [[scenario.event]] #2, key 'at'``)."""

    def __init__(self, data, parent: Table, section: str, index: int, line):
        super().__init__(data, section, index, parent.file, line or parent.line,
                         keys=SCENARIO_KEYS[section])
        self._parent = parent

    def where(self, key: str | None = None) -> str:
        """Location: file:line, the scenario, this table and the key.

        Parameters
        ----------
        key : str, optional
            The key.
        """
        loc = self.file + (f":{self.line}" if self.line else "")
        scen = self._parent.name
        s = f"{loc}: [[scenario]] #{self._parent.index + 1}" + (
            f" {short(scen)}" if scen else "")
        s += f", [[{self.section}]] #{self.index + 1}"
        if self.name:
            s += f" {short(self.name)}"
        if key is not None:
            s += f", key {short(key)}"
        return s


def _sub_lines(lines, section: str, start, stop) -> list:
    return [n for n in lines.get(section, []) if (start is None or n > start)
            and (stop is None or n < stop)]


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
    out = []
    seen: dict = {}
    for i, t in enumerate(array_tables(data, "scenario", source, lines,
                                       SCENARIO_KEYS["scenario"])):
        line, nxt = t.line, at[i + 1] if i + 1 < len(at) else None
        sc = _read_one(t, lines, line, nxt)
        if sc.name in seen:
            raise t.error(f"a second scenario called {sc.name!r} (the first is "
                          f"[[scenario]] #{seen[sc.name] + 1})", "name")
        seen[sc.name] = i
        try:
            check_scenario(sc, model)
        except ModelError as exc:
            where = getattr(exc, "index", None)
            tab = t
            if where is not None:
                kind, j = where
                if kind == "event":  # a list of cylinders is one table, several events
                    j = _event_table_index(sc.events, j)
                tab = _nested_tables(t, lines, line, nxt, kind)[j]
            raise located(tab, exc) from None
        out.append(sc)
    return tuple(out)


def _nested_tables(t: Table, lines, line, nxt, kind: str) -> list:
    section = f"scenario.{kind}"
    items = t.data.get(kind, [])
    if isinstance(items, dict):
        raise t.error(f"write [[{section}]] (an array of tables), not [{section}]", kind)
    if not isinstance(items, list):
        raise t.error(f"expected [[{section}]] tables, got {short(items)}", kind)
    sub = _sub_lines(lines, section, line, nxt)
    out = []
    for j, d in enumerate(items):
        if not isinstance(d, dict):
            raise t.error(f"entry {j + 1}: expected a table, got {short(d)}", kind)
        out.append(_Nested(d, t, section, j, sub[j] if j < len(sub) else None))
    return out


def _read_one(t: Table, lines, line, nxt) -> Scenario:
    name = t.string("name")
    duration = t.quantity("duration", "time", positive=True)
    rate = _hz(t, "sample_rate")
    initial_speed = t.quantity("initial_speed", "speed", 0.0)
    initial = {}
    if t.has("initial"):
        raw = t.raw("initial")
        if not isinstance(raw, dict):
            raise t.error("expected a table { STATION = { angle = ..., speed = ... } }, "
                          f"got {short(raw)}", "initial")
        for st, value in raw.items():
            s = SubTable(value, t, f"initial.{st}")
            angle = s.quantity("angle", "angle", 0.0)
            speed = s.quantity("speed", "speed", None)
            s.finish()
            initial[st] = (angle, speed)
    drive = None
    if t.has("drive"):
        d = SubTable(t.raw("drive"), t, "drive")
        d_at = d.string("at")
        times = d.quantity_list("time", "time")
        speeds = d.quantity_list("speed", "speed")
        d.finish()
        try:
            drive = Drive(d_at, tuple(times), tuple(speeds))
        except ModelError as exc:
            raise d.error(exc.bare, exc.key) from None
    loads = tuple(_read_load(lt) for lt in
                  (_nested_tables(t, lines, line, nxt, "load") if t.has("load") else ()))
    events = []
    for et in (_nested_tables(t, lines, line, nxt, "event") if t.has("event") else ()):
        events.extend(_read_event(et))
    fd = _hz(t, "damping_frequency") if t.has("damping_frequency") else None
    t.finish()
    try:
        return Scenario(name, duration, rate, initial_speed, initial, drive, loads,
                        tuple(events), fd)
    except ModelError as exc:
        key = getattr(exc, "key", None)
        if key == "time":  # an event after the end
            bad = [j for j, e in enumerate(events) if e.time > duration]
            if bad:
                ets = _nested_tables(t, lines, line, nxt, "event")
                k = _event_table_index(events, bad[0])
                raise ets[k].error(exc.bare, "time") from None
        raise located(t, exc) from None


def _event_table_index(events, j: int) -> int:
    """The [[scenario.event]] table of event ``j`` (a list of cylinders is one table
    but several events)."""
    return getattr(events[j], "_table", j)


def _read_load(t: Table):
    from ..excitation.load import Load

    at = t.string("at")
    law = t.raw("law")
    if law == "balance":
        raise t.error("law 'balance' has no meaning in a transient (a kinematic 'drive' "
                      "holds the speed); laws: " + ", ".join(SCENARIO_LAWS), "law")
    law = t.string("law", choices=SCENARIO_LAWS)
    name = t.string("name", "")
    from .excitation_file import load_law

    torque, speed = load_law(t, law)
    t.finish()
    try:
        return Load(at, law, torque, speed, name, where=t.where())
    except ModelError as exc:
        raise located(t, exc, "torque") from None


def _read_event(t: Table) -> list:
    kw = read_fields(t, SCHEMA["scenario.event"], ScenarioEvent)
    cyl = t.raw("cylinder", None)
    if isinstance(cyl, list):
        if not cyl:
            raise t.error("expected cylinder numbers, got an empty list", "cylinder")
        cylinders = cyl
    else:
        cylinders = [cyl]
    for c in cylinders:
        if c is not None and (isinstance(c, bool) or not isinstance(c, int) or c < 1):
            raise t.error(f"expected a cylinder number (a whole number >= 1), got "
                          f"{short(c)}", "cylinder")
    t.finish()
    out = []
    for c in cylinders:
        try:
            ev = ScenarioEvent(**kw, cylinder=c)
        except ModelError as exc:
            raise located(t, exc) from None
        object.__setattr__(ev, "_table", t.index)  # not a field: not compared
        out.append(ev)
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
    out = []
    for sc in scenarios:
        d: dict = {"name": sc.name, "duration": float(sc.duration),
                   "sample_rate": f"{float(sc.sample_rate)!r} Hz"}
        if sc.initial_speed:
            d["initial_speed"] = si_text(sc.initial_speed, "speed")
        if getattr(sc, "damping_frequency", None) is not None:
            d["damping_frequency"] = f"{float(sc.damping_frequency)!r} Hz"
        if sc.initial:
            init = {}
            for st, (angle, speed) in sc.initial.items():
                e: dict = {}
                if angle:
                    e["angle"] = float(angle)
                if speed is not None:
                    e["speed"] = si_text(speed, "speed")
                init[st] = e
            d["initial"] = init
        if sc.drive is not None:
            d["drive"] = {"at": sc.drive.at, "time": [float(x) for x in sc.drive.time],
                          "speed": [si_text(x, "speed") for x in sc.drive.speed]}
        if sc.loads:
            d["load"] = [_write_load(ld) for ld in sc.loads]
        if sc.events:
            d["event"] = [_write_event(ev) for ev in sc.events]
        out.append(d)
    return out


def _write_load(ld) -> dict:
    d: dict = {}
    if ld.name:
        d["name"] = ld.name
    d["at"] = ld.at
    d["law"] = ld.law
    if isinstance(ld.torque, tuple):
        d["torque"] = [float(x) for x in ld.torque]
        d["speed"] = [si_text(x, "speed") for x in ld.speed]
    else:
        d["torque"] = float(ld.torque)
        if ld.speed is not None:
            d["speed"] = si_text(ld.speed, "speed")
    return d


def _write_event(ev: ScenarioEvent) -> dict:
    return write_fields(ev, SCHEMA["scenario.event"]) | (
        {} if ev.cylinder is None else {"cylinder": int(ev.cylinder)})
