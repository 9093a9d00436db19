"""The scenario dataclasses: validation with one clear message per mistake."""

import pytest

from torsion.errors import ModelError
from torsion.excitation.load import Load
from torsion.model.scenario import EVENT_KINDS, Drive, Scenario, ScenarioEvent


def test_a_valid_scenario_is_frozen_and_hashable():
    sc = Scenario("s", 1.0, 100.0, initial={"A": (0.1, None)},
                  drive=Drive("A", [0, 1], [0, 10]),
                  loads=[Load("A", "constant", 1.0)],
                  events=[ScenarioEvent("trip", 0.5)])
    assert sc.drive.time == (0.0, 1.0) and isinstance(sc.loads, tuple)
    assert hash(sc) == hash(Scenario("s", 1.0, 100.0, initial={"A": (0.1, None)},
                                     drive=Drive("A", (0, 1), (0, 10)),
                                     loads=(Load("A", "constant", 1.0),),
                                     events=(ScenarioEvent("trip", 0.5),)))
    with pytest.raises(AttributeError):
        sc.duration = 2.0
    assert len(sc.times) == 101


@pytest.mark.parametrize("kw,pattern", [
    (dict(duration=-1.0), "duration must be positive"),
    (dict(duration=float("nan")), "duration must be finite"),
    (dict(sample_rate=0.0), "sample rate must be positive"),
    (dict(name=""), "needs a 'name'"),
    (dict(initial={"A": 0.1}), r"initial 'A': expected \(angle, speed\)"),
    (dict(loads=(Load("A", "balance"),)), "law 'balance' has no meaning in a transient"),
    (dict(events=(ScenarioEvent("trip", 2.0),)), "after the end of the scenario"),
])
def test_scenario_refuses(kw, pattern):
    args = dict(name="s", duration=1.0, sample_rate=100.0) | kw
    with pytest.raises(ModelError, match=pattern):
        Scenario(**args)


@pytest.mark.parametrize("args,pattern", [
    (("A", (0.0, 1.0, 1.0), (0, 1, 2)), r"strictly increasing: point 3 \(1 s\)"),
    (("A", (1.0, 0.5), (0, 1)), "strictly increasing: point 2"),
    (("A", (-1.0, 0.5), (0, 1)), "must not be negative"),
    (("A", (0.0, 1.0), (0,)), "give one speed per time"),
    (("", (0.0,), (0,)), "needs 'at'"),
    (("A", (), ()), "at least one"),
])
def test_drive_refuses(args, pattern):
    with pytest.raises(ModelError, match=pattern):
        Drive(*args)


@pytest.mark.parametrize("kw,pattern", [
    (dict(kind="misfir"), r"unknown event kind 'misfir' \(did you mean 'misfire'\?\)"),
    (dict(kind="misfire"), "needs 'cylinder'"),
    (dict(kind="misfire", cylinder=0), "whole number >= 1"),
    (dict(kind="misfire", cylinder="2"), "whole number >= 1, got '2'"),
    (dict(kind="misfire", cylinder=[1]), r"whole number >= 1, got \[1\]"),
    (dict(kind="clutch"), "needs 'element'"),
    (dict(kind="clutch", element="s", at="A"), "not 'at'"),
    (dict(kind="load_step", at="A"), "needs 'torque'"),
    (dict(kind="load_step", torque=1.0), "needs 'at'"),
    (dict(kind="trip", duration=1.0), "'duration' is only used by kind 'clutch'"),
    (dict(kind="trip", torque=1.0), "'torque' is only used by kind 'load_step'"),
    (dict(kind="trip", time=-1.0), "must not be negative"),
])
def test_event_refuses(kw, pattern):
    args = dict(time=0.1) | kw
    with pytest.raises(ModelError, match=pattern) as info:
        ScenarioEvent(**args)
    assert info.value.key  # the file reader names the key


def test_event_kinds_are_the_issues():
    assert EVENT_KINDS == ("misfire", "short_circuit", "trip", "clutch", "load_step")


def test_python_api_checks_names_and_cylinder_lists():
    from torsion.model.model import Model
    from torsion.model.parts import Inertia
    from torsion.model.train import Train

    train = Train("t", [Inertia("A", 1.0)], [])
    sc = Scenario("x", 1.0, 100.0)
    with pytest.raises(ModelError, match="a second scenario called 'x'") as info:
        Model(train=train, scenarios=(sc, sc))
    assert info.value.key == "name" and info.value.index == ("scenario", 1)
    two = ScenarioEvent.each(kind="misfire", time=0.1, cylinder=[1, 3])
    assert [e.cylinder for e in two] == [1, 3]
    with pytest.raises(ModelError, match="empty list"):
        ScenarioEvent.each(kind="misfire", time=0.1, cylinder=[])
