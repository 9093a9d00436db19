"""Transient scenarios: what a time-domain simulation starts from and what happens in it.

A :class:`Scenario` (``[[scenario]]`` in a model file, ``docs/model-format-scenario.md``)
names a run: its duration and output rate, the initial state (a rigid rotation at
``initial_speed`` of the reference station plus per-station twists and speeds), an
optional kinematic :class:`Drive` (one station follows a piecewise-linear speed
profile), resisting loads (:class:`torsion.excitation.load.Load`, laws ``constant``,
``quadratic``, ``table``) and :class:`ScenarioEvent` s (misfire, short circuit, trip,
clutch engagement, load step).  Every ``[[excitation]]`` of the model acts as well;
:mod:`torsion.analysis.transient.forcing` turns it all into torques of time, angle and
speed.  Everything here is in SI (s, Hz for the sample rate, rad, rad/s, N*m).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import NamedTuple

from ..errors import ModelError, did_you_mean
from ..units import short

#: The kinds of :class:`ScenarioEvent`, as spelt in ``[[scenario.event]] kind``.
EVENT_KINDS = ("misfire", "short_circuit", "trip", "clutch", "load_step")

#: The load laws a scenario accepts (``balance`` has no meaning in a transient: a
#: kinematic drive holds the speed instead).
SCENARIO_LAWS = ("constant", "quadratic", "table")


def _bad(message: str, key: str | None = None, index=None) -> ModelError:
    err = ModelError(message)
    err.key = key
    err.bare = message
    err.index = index
    return err


def _finite(x, what: str, key: str) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise _bad(f"{what} must be a number, got {x!r}", key) from None
    if not math.isfinite(v):
        raise _bad(f"{what} must be finite, got {x!r}", key)
    return v


class InitialState(NamedTuple):
    """The state of one station at t = 0 (``[[scenario]] initial.STATION``).

    Parameters
    ----------
    angle : float, optional
        Twist from the rigid rotation, rad (default 0).
    speed : float or None, optional
        Absolute speed, rad/s (None: the rigid one).
    """

    angle: float = 0.0
    speed: float | None = None


@dataclass(frozen=True)
class Drive:
    """A kinematic drive: station ``at`` follows a piecewise-linear speed profile.

    Parameters
    ----------
    at : str
        The driven station (an inertia's name).
    time : tuple of float
        Knot times, s, strictly increasing, the first >= 0.  Before the first knot the
        speed is the first value, after the last knot the last value.
    speed : tuple of float
        The station's own speed at the knots, rad/s.
    """

    at: str
    time: tuple
    speed: tuple

    def __post_init__(self):
        if not isinstance(self.at, str) or not self.at.strip():
            raise _bad(f"the drive needs 'at' (a station name), got {self.at!r}", "at")
        t = tuple(_finite(x, "a drive time", "time") for x in self.time)
        w = tuple(_finite(x, "a drive speed", "speed") for x in self.speed)
        if not t:
            raise _bad("the drive needs at least one (time, speed) point", "time")
        if len(t) != len(w):
            raise _bad(f"'time' has {len(t)} values and 'speed' {len(w)}: give one speed "
                       "per time", "speed")
        if t[0] < 0:
            raise _bad(f"drive times must not be negative, got {t[0]:g} s", "time")
        for i in range(1, len(t)):
            if not t[i] > t[i - 1]:
                raise _bad(f"drive times must be strictly increasing: point {i + 1} "
                           f"({t[i]:g} s) is not after point {i} ({t[i - 1]:g} s)", "time")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "speed", w)


@dataclass(frozen=True)
class ScenarioEvent:
    """Something that happens at a time of a scenario.

    Parameters
    ----------
    kind : str
        ``"misfire"`` (an engine cylinder stops firing from ``time`` on: it runs on the
        motored pressure), ``"short_circuit"`` (the ``short_circuit`` excitation at
        ``at`` faults at ``time`` instead of at its ``start``), ``"trip"`` (from
        ``time`` the drive is released and the electric torque of the motor / generator
        sources is removed, an engine's fuel is cut: at ``at``, or everywhere when
        ``at`` is empty), ``"clutch"`` (shaft ``element`` engages, its engagement
        ramping 0 to 1 over ``duration``) or ``"load_step"`` (a resisting torque
        ``torque`` is added at ``at``; negative sheds load).
    time : float
        When, s (>= 0).
    at : str, optional
        A station: misfire (selects the engine, if the model has several), short
        circuit (selects the source), trip (where), load step (required).
    element : str, optional
        The clutch's shaft (clutch only, required there).
    duration : float, optional
        Engagement ramp, s (clutch only; 0 = a step).
    torque : float or None, optional
        The load step, N*m (load step only, required there).
    cylinder : int or None, optional
        The misfiring cylinder, 1-based (misfire only, required there).
    name : str, optional
        A label.
    """

    kind: str
    time: float
    at: str = ""
    element: str = ""
    duration: float = 0.0
    torque: float | None = None
    cylinder: int | None = None
    name: str = ""

    @classmethod
    def each(cls, cylinder=None, **kw) -> tuple:
        """The events of one description: one per cylinder of a list (several misfires).

        Parameters
        ----------
        cylinder : int or list of int, optional
            The cylinder, or a non-empty list of them.
        **kw
            The other fields.
        """
        cylinders = cylinder if isinstance(cylinder, list | tuple) else [cylinder]
        if not cylinders:
            raise _bad("expected cylinder numbers, got an empty list", "cylinder")
        return tuple(cls(**kw, cylinder=c) for c in cylinders)

    def __post_init__(self):
        if self.kind not in EVENT_KINDS:
            raise _bad(f"unknown event kind {self.kind!r}{did_you_mean(self.kind, EVENT_KINDS)}"
                       "; kinds: " + ", ".join(EVENT_KINDS), "kind")
        t = _finite(self.time, "the event time", "time")
        if t < 0:
            raise _bad(f"the event time must not be negative, got {t:g} s", "time")
        object.__setattr__(self, "time", t)
        d = _finite(self.duration, "the duration", "duration")
        if d < 0:
            raise _bad(f"the duration must not be negative, got {d:g} s", "duration")
        object.__setattr__(self, "duration", d)
        k = self.kind
        if d and k != "clutch":
            raise _bad(f"'duration' is only used by kind 'clutch', not {k!r}", "duration")
        if self.element and k != "clutch":
            raise _bad(f"'element' is only used by kind 'clutch', not {k!r}", "element")
        if self.torque is not None and k != "load_step":
            raise _bad(f"'torque' is only used by kind 'load_step', not {k!r}", "torque")
        if self.cylinder is not None and k != "misfire":
            raise _bad(f"'cylinder' is only used by kind 'misfire', not {k!r}", "cylinder")
        if self.at and k == "clutch":
            raise _bad("a clutch event names its shaft with 'element', not 'at'", "at")
        if k == "misfire":
            c = self.cylinder
            if c is None:
                raise _bad("a misfire needs 'cylinder' (the cylinder number, 1-based)",
                           "cylinder")
            if (isinstance(c, bool) or not isinstance(c, numbers.Real)
                    or not math.isfinite(c) or int(c) != c or c < 1):
                raise _bad(f"'cylinder' must be a whole number >= 1, got {short(c)}",
                           "cylinder")
            object.__setattr__(self, "cylinder", int(c))
        elif k == "clutch" and not self.element:
            raise _bad("a clutch event needs 'element' (the clutch's shaft)", "element")
        elif k == "load_step":
            if not self.at:
                raise _bad("a load step needs 'at' (the station loaded)", "at")
            if self.torque is None:
                raise _bad("a load step needs 'torque' (added resisting torque; negative "
                           "sheds load)", "torque")
            object.__setattr__(self, "torque", _finite(self.torque, "the torque", "torque"))


@dataclass(frozen=True)
class Scenario:
    """One transient run of a model.

    Parameters
    ----------
    name : str
        Its name (``torsion simulate MODEL --scenario NAME``).
    duration : float
        Simulated time, s (> 0).
    sample_rate : float
        Output rate, Hz (> 0): results on the grid ``0, 1/rate, ... duration``.
    initial_speed : float, optional
        Speed of the reference station at t = 0, rad/s; the other stations by their
        speed ratios (default 0).  With a drive and no initial speed, the drive's
        first speed sets it.
    initial : dict, optional
        ``{station: (angle, speed)}``: the station's twist from the rigid rotation,
        rad, and its absolute speed, rad/s (``None``: the rigid one).
    drive : Drive or None, optional
        A kinematic drive.
    loads : tuple of Load, optional
        Resisting loads (laws ``constant``, ``quadratic``, ``table``).
    events : tuple of ScenarioEvent, optional
        Events, in any order.
    damping_frequency : float or None, optional
        Reference frequency, Hz, of the frequency-dependent element damping in the time
        domain (default None: each element's own mode; see
        :mod:`torsion.analysis.transient.equivalent`).
    """

    name: str
    duration: float
    sample_rate: float
    initial_speed: float = 0.0
    initial: dict = field(default_factory=dict)
    drive: Drive | None = None
    loads: tuple = ()
    events: tuple = ()
    damping_frequency: float | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise _bad(f"a scenario needs a 'name', got {self.name!r}", "name")
        dur = _finite(self.duration, "the duration", "duration")
        if not dur > 0:
            raise _bad(f"the duration must be positive, got {dur:g} s", "duration")
        rate = _finite(self.sample_rate, "the sample rate", "sample_rate")
        if not rate > 0:
            raise _bad(f"the sample rate must be positive, got {rate:g} Hz", "sample_rate")
        object.__setattr__(self, "duration", dur)
        object.__setattr__(self, "sample_rate", rate)
        object.__setattr__(self, "initial_speed",
                           _finite(self.initial_speed, "initial_speed", "initial_speed"))
        init = {}
        for st, value in dict(self.initial).items():
            if not isinstance(st, str) or not st:
                raise _bad(f"'initial' is keyed by station names, got {st!r}", "initial")
            try:
                angle, speed = value
            except (TypeError, ValueError):
                raise _bad(f"initial {st!r}: expected (angle, speed), got {value!r}",
                           "initial") from None
            angle = _finite(angle, f"initial {st!r} angle", "initial")
            if speed is not None:
                speed = _finite(speed, f"initial {st!r} speed", "initial")
            init[st] = InitialState(angle, speed)
        object.__setattr__(self, "initial", init)
        if self.drive is not None and not isinstance(self.drive, Drive):
            raise _bad(f"'drive' must be a Drive, got {type(self.drive).__name__}", "drive")
        from ..excitation.load import Load

        loads = tuple(self.loads)
        for ld in loads:
            if not isinstance(ld, Load):
                raise _bad(f"scenario loads are Load objects, got {type(ld).__name__}",
                           "load")
            if ld.law not in SCENARIO_LAWS:
                raise _bad(f"law {ld.law!r} has no meaning in a transient (a kinematic "
                           "'drive' holds the speed); laws: " + ", ".join(SCENARIO_LAWS),
                           "law")
        object.__setattr__(self, "loads", loads)
        events = tuple(self.events)
        for j, ev in enumerate(events):
            if not isinstance(ev, ScenarioEvent):
                raise _bad(f"scenario events are ScenarioEvent objects, got "
                           f"{type(ev).__name__}", "event")
            if ev.time > dur:
                raise _bad(f"event {ev.kind!r} at {ev.time:g} s is after the end of the "
                           f"scenario ({dur:g} s)", "time", ("event", j))
        object.__setattr__(self, "events", events)
        if self.damping_frequency is not None:
            fd = _finite(self.damping_frequency, "damping_frequency", "damping_frequency")
            if not fd > 0:
                raise _bad(f"damping_frequency must be positive, got {fd:g} Hz",
                           "damping_frequency")
            object.__setattr__(self, "damping_frequency", fd)

    def __hash__(self):
        return hash((self.name, self.duration, self.sample_rate, self.initial_speed,
                     tuple(sorted(self.initial.items())), self.drive, self.loads,
                     self.events, self.damping_frequency))

    @property
    def times(self):
        """The output grid ``0, 1/sample_rate, ... <= duration``, s (numpy array)."""
        import numpy as np

        n = int(math.floor(self.duration * self.sample_rate * (1 + 1e-12))) + 1
        return np.arange(n) / self.sample_rate


def check_scenario(scenario: Scenario, model) -> None:
    """Refuse a scenario that names what the model does not have.

    Stations in ``initial``, the drive, loads and events; the clutch's shaft; the
    misfiring cylinder of an engine; the source of a short circuit.

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    model : Model
        The model it runs on.

    Raises
    ------
    ModelError
        Naming the scenario and the key (``bare`` and ``key`` on the error, and
        ``index`` = ``("load", i)`` / ``("event", i)`` for a file reader to locate it).
    """
    train = model.train
    names = tuple(train.station_names)
    known = set(names)

    def fail(msg, key, where=None):
        err = _bad(msg, key, where)
        err.args = (f"scenario {scenario.name!r}, key {key!r}: {msg}",)
        raise err

    def station(st, key, where=None):
        if st not in known:
            fail(f"no inertia is called {st!r}{did_you_mean(st, names)}", key, where)

    for st in scenario.initial:
        station(st, "initial")
    if scenario.drive is not None:
        station(scenario.drive.at, "drive.at")
    for i, ld in enumerate(scenario.loads):
        station(ld.at, "at", ("load", i))
    shafts = [s.name for s in train.shafts]
    excitations = tuple(getattr(model, "excitations", ()) or ())
    engines = [x for x in excitations if getattr(x, "type", "") == "engine"]
    for i, ev in enumerate(scenario.events):
        where = ("event", i)
        if ev.at:
            station(ev.at, "at", where)
        if ev.kind == "clutch" and ev.element not in shafts:
            fail(f"no shaft is called {ev.element!r}{did_you_mean(ev.element, shafts)}",
                 "element", where)
        elif ev.kind == "misfire":
            pick = [e for e in engines if not ev.at or ev.at in e.at]
            if not pick:
                fail("the model has no engine" + (f" with a cylinder at {ev.at!r}"
                                                  if ev.at else "") + " to misfire",
                     "at" if ev.at else "kind", where)
            if len(pick) > 1:
                fail("the model has several engines: name one of the engine's stations "
                     "with 'at'", "at", where)
            n = len(pick[0].at)
            if ev.cylinder > n:
                fail(f"cylinder {ev.cylinder} does not exist (the engine has cylinders "
                     f"1..{n})", "cylinder", where)
        elif ev.kind == "short_circuit":
            pick = [x for x in excitations if getattr(x, "type", "") == "short_circuit"
                    and (not ev.at or x.at == ev.at)]
            if not pick:
                fail("the model has no short_circuit excitation" + (
                    f" at {ev.at!r}" if ev.at else "") + ": add one ([[excitation]] "
                    "type = \"short_circuit\")", "at" if ev.at else "kind", where)
            if len(pick) > 1:
                fail("the model has several short_circuit excitations: name the station "
                     "with 'at'", "at", where)
