"""The centrifugal pendulum absorber (issue 12): the component, its model-file table,
its speed-dependent stiffness in the modes, the Campbell diagram, the report and the
transient refusal, and its bad-input messages.  The forced response against the closed
form and the optimise study are in tests/verification/test_pendulum_absorber_reference.py."""

from __future__ import annotations

import math

import numpy as np
import pytest

import torsion
from torsion.analysis.modal import natural_modes
from torsion.analysis.pipeline import Analysis
from torsion.assembly.speed import modal_speed, speed_elements, system_at_speed
from torsion.assembly.system import assemble
from torsion.errors import ModelError, ModelFileError
from torsion.io.model_file import loads
from torsion.io.model_writer import dumps
from torsion.model.pendulum import PendulumAbsorber

RPM = math.pi / 30

BASE = """
[model]
name = "one mass with a pendulum"
format_version = 1

[[inertia]]
name = "HUB"
inertia = 1.0

[[shaft]]
name = "K"
from = "HUB"
to = "ground"
stiffness = 10000.0
"""

PEND = """
[[pendulum_absorber]]
name = "P"
attach = "HUB"
mass = "2 kg"
radius = "0.1 m"
order = 2.0
damping = 0.01
"""

OPER = """
[operating]
sweep = ["100 rpm", "3000 rpm"]
range = ["500 rpm", "2500 rpm"]
points = 60

[[excitation]]
type = "harmonic"
at = "HUB"
order = 2
amplitude = 100.0
"""


def model(pend=PEND, oper=OPER):
    return loads(BASE + pend + oper)


# ----------------------------------------------------------------- the component
def test_absorber_inertia_stiffness_and_order():
    """J_a = N m (R + r)^2, k / Omega^2 = N m R (R + r)^2 / r, so k / (J_a Omega^2) =
    R / r = n^2 (hand algebra of the module docstring)."""
    m, R, n, N = 0.7, 0.12, 3.0, 3
    p = PendulumAbsorber("P", "HUB", mass=m, radius=R, order=n, count=N)
    r = R / n**2
    assert p.path_length == pytest.approx(r, rel=1e-15)
    assert p.absorber_inertia == pytest.approx(N * m * (R + r) ** 2, rel=1e-15)
    assert p.speed_stiffness == pytest.approx(N * m * R * (R + r) ** 2 / r, rel=1e-15)
    assert p.speed_stiffness / p.absorber_inertia == pytest.approx(n * n, rel=1e-14)
    q = PendulumAbsorber("Q", "HUB", mass=m, radius=R, length=r, count=N)
    assert q.tuning_order == pytest.approx(n, rel=1e-15)
    assert q.speed_stiffness == pytest.approx(p.speed_stiffness, rel=1e-14)


def test_parts_station_spring_and_own_inertia():
    t = torsion.Train("t", [torsion.Inertia("HUB", 1.0)],
                      [torsion.Shaft("K", "HUB", "ground", 1e4)],
                      components=[PendulumAbsorber("P", "HUB", mass=0.5, radius=0.1,
                                                   order=2.0, count=2, own_inertia=1e-4,
                                                   damping=0.02)])
    assert t.station_names == ("HUB", "P.pendulum")
    assert t.inertia("HUB").inertia == pytest.approx(1.0 + 2e-4, rel=1e-15)
    sh = {s.name: s for s in t.shafts}["P[pendulum]"]
    assert (sh.from_, sh.to, sh.stiffness, sh.damping) == ("HUB", "P.pendulum", 0.0, 0.02)
    assert sh.speed_stiffness == pytest.approx(2 * 0.5 * 0.1 * 0.125**2 / 0.025)


def test_file_round_trip():
    m = model()
    again = loads(dumps(m))
    assert again.train == m.train
    assert "[[pendulum_absorber]]" in dumps(m)


@pytest.mark.parametrize("text, key, words", [
    ('order = 2.0\nlength = "0.02 m"', "length", "exactly one of 'length'"),
    ("", "length", "exactly one of 'length'"),
    ("order = -1.0", "order", "positive"),
    ('order = 2.0\ncount = 0', "count", "at least 1"),
    ('order = 2.0\ndamping = -1.0', "damping", "negative"),
    ('order = 2.0\nmass = "3 m"', "mass", None),
])
def test_bad_input_one_located_message(text, key, words):
    body = '\n[[pendulum_absorber]]\nname = "P"\nattach = "HUB"\nradius = "0.1 m"\n'
    if "mass" not in text:
        body += 'mass = "2 kg"\n'
    with pytest.raises(ModelFileError) as exc:
        loads(BASE + body + text + "\n", source="m.toml")
    msg = str(exc.value)
    assert "\n" not in msg and "m.toml" in msg and key in msg, msg
    if words:
        assert words in msg, msg


def test_unknown_hub_is_named():
    with pytest.raises(ModelFileError, match="no inertia is called 'HBU'.*did you mean"):
        loads(BASE + PEND.replace('attach = "HUB"', 'attach = "HBU"'), source="m.toml")


def test_python_bad_input():
    for hub in ("", "ground", None):
        with pytest.raises(ModelError, match="attach"):
            PendulumAbsorber("P", hub, mass=1.0, radius=0.1, order=2.0)
    with pytest.raises(ModelError, match="count"):
        PendulumAbsorber("P", "HUB", mass=1.0, radius=0.1, order=2.0, count=1.5)
    # m R^2 / (4 I) = 1 x 0.01 / 4e-3 = 2.5: at most order 2.5^(1/4) = 1.257
    with pytest.raises(ModelError, match="reaches at most order 1.25743"):
        PendulumAbsorber("P", "HUB", mass=1.0, radius=0.1, order=2.0,
                         pendulum_inertia=1e-3)


# ------------------------------------------------------------------- the modes
def two_by_two(J, K, ja, ka):
    """Frequencies of the hub on K with the absorber (ja, ka): roots of
    (K + ka - w^2 J)(ka - w^2 ja) - ka^2 = 0, a quadratic in w^2."""
    a = J * ja
    b = -(J * ka + ja * (K + ka))
    c = K * ka
    d = math.sqrt(b * b - 4 * a * c)
    return np.sqrt(np.array([(-b - d) / (2 * a), (-b + d) / (2 * a)]))


@pytest.mark.parametrize("rpm", [300.0, 1500.0, 2500.0])
def test_modes_at_a_speed_closed_form(rpm):
    """natural_modes(speed=) = the 2x2 closed form (relative 1e-12: two eigenvalues of
    a well-conditioned 2x2 pencil)."""
    m = model()
    s = assemble(m.train)
    w = rpm * RPM
    ja, ks = 2 * 0.125**2, 2 * 0.1 * 0.125**2 / 0.025
    md = natural_modes(s, speed=w, damped=False)
    assert md.omega == pytest.approx(two_by_two(1.0, 1e4, ja, ks * w * w), rel=1e-12)
    assert "at 2500 rpm" in Analysis(m).modes().method
    assert modal_speed(m) == pytest.approx(2500 * RPM)


def test_standstill_is_a_free_pendulum():
    """At speed 0 the pendulum has no restoring stiffness: one more zero-frequency mode,
    counted with the rigid-body modes; the other is the bare hub sqrt(K / J)."""
    s = assemble(model().train)
    assert s.rigid_body_count == 1
    md = natural_modes(s, damped=False)
    assert md.omega == pytest.approx([100.0], rel=1e-12)
    assert system_at_speed(s, 100.0).rigid_body_count == 0


# ------------------------------------------------------------------- Campbell
def test_campbell_absorber_line_is_n_times_speed():
    """A weakly coupled absorber (mass ratio 1e-6): its mode's frequency is n x speed
    to the coupling's order (relative 1e-3), and it is labelled the absorber mode."""
    light = PEND.replace('mass = "2 kg"', 'mass = "1e-4 kg"').replace(
        "order = 2.0", "order = 3.0").replace("damping = 0.01", "damping = 0.0")
    m = model(light)
    c = Analysis(m).campbell()
    info = c.significance["absorbers"]
    assert [d["name"] for d in info] == ["P"]
    assert info[0]["order"] == pytest.approx(3.0, rel=1e-12)
    modes = np.array(info[0]["mode"])
    g = c.speeds
    far = np.abs(3.0 * g - 100.0) > 0.2 * 100.0   # away from the veering at 100 rad/s
    assert np.all(modes[far] > 0)
    f_abs = c.frequencies[np.arange(g.size), modes - 1]
    assert f_abs[far] == pytest.approx(3.0 * g[far], rel=1e-3)
    # the structural mode stays the bare hub's away from the veering
    other = c.frequencies[np.arange(g.size), 2 - modes]
    assert other[far] == pytest.approx(100.0, rel=1e-3)


def test_campbell_absorber_crossings_are_not_significant():
    """Order 3 against a light absorber tuned to 2.98: the order's ray meets the veering
    pair only where the upper mode has become the pendulum's (the hub itself is nearly
    an anti-resonance of order 3 there), so that crossing is listed as the absorber
    mode's and is not significant."""
    light = PEND.replace('mass = "2 kg"', 'mass = "1e-3 kg"').replace(
        "order = 2.0", "order = 2.98")
    m = model(light, OPER.replace("order = 2", "order = 3"))
    c = Analysis(m).campbell()
    notes = c.significance["absorber_crossings"]
    assert notes
    for note in notes:
        hit = [x for x in c.crossings if x.mode == note["mode"]
               and abs(x.speed / RPM - note["speed_rpm"]) < 1e-6]
        assert hit and not hit[0].significant
    assert not any(x.significant for x in c.crossings)


# -------------------------------------------------------------- report, transient
def test_report_and_commands_run(tmp_path):
    from torsion.cli import main

    path = tmp_path / "p.toml"
    path.write_text(BASE + PEND + OPER, encoding="utf-8")
    out = tmp_path / "p.html"
    assert main(["report", str(path), "-o", str(out)]) == 0
    assert "P.pendulum" in out.read_text(encoding="utf-8")
    for cmd in ("modes", "campbell", "response"):
        assert main([cmd, str(path)]) == 0


def test_transient_linear_method_refused_with_one_line():
    """The time domain integrates the exact pendulum (tests/unit/test_pendulum_transient.py);
    the linear integrator refuses it in one line."""
    from torsion.analysis.transient.simulate import simulate
    from torsion.model.scenario import Scenario

    m = model()
    sc = Scenario("s", duration=0.1, sample_rate=1000.0)
    with pytest.raises(ModelError, match=r"method 'linear' needs a linear model: "
                                         r"pendulum absorber 'P' swings nonlinearly"):
        simulate(m, sc, method="linear")


def test_speed_elements_refer_to_the_hub_speed():
    """Behind a 3:1 gear the hub runs at a third of the reference speed: the coefficient
    on the reference speed squared is divided by 9."""
    t = torsion.Train("g", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0)],
                      [torsion.Shaft("K", "A", "ground", 1e4)],
                      [torsion.Gear("G", "A", "B", 3.0)],
                      components=[PendulumAbsorber("P", "B", mass=1.0, radius=0.1,
                                                   order=2.0)])
    s = assemble(t)
    ((e, c),) = speed_elements(s)
    assert s.element_names[e] == "P[pendulum]"
    assert c == pytest.approx(t.components[0].speed_stiffness / 9.0, rel=1e-14)


def test_docs_example_table_loads():
    """The [[pendulum_absorber]] example of docs/model-format.md reads as documented."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "model-format.md").read_text(
        encoding="utf-8")
    start = text.index("[[pendulum_absorber]]          # 4 pendulums")
    snippet = text[start:text.index("```", start)]
    m = loads(BASE.replace('"HUB"', '"FLYWHEEL"') + snippet)
    (p,) = m.train.components
    assert (p.name, p.count, p.tuning_order) == ("CPVA", 4, 2.0)
    assert p.path_length == pytest.approx(0.08 / 4)


def test_modes_command_speed_option(tmp_path, capsys):
    """``torsion modes --speed``: the pendulum's stiffness at that speed (the 2x2 closed
    form); refused with one line for a model that does not depend on the speed."""
    from torsion.cli import main

    path = tmp_path / "p.toml"
    path.write_text(BASE + PEND + OPER, encoding="utf-8")
    assert main(["modes", str(path), "--speed", "1000 rpm", "--json"]) == 0
    import json

    d = json.loads(capsys.readouterr().out)
    w = 1000 * RPM
    ref = two_by_two(1.0, 1e4, 2 * 0.125**2, 2 * 0.1 * 0.125**2 / 0.025 * w * w)
    got = [m["omega_rad_s"] if "omega_rad_s" in m else m["frequency_hz"] * 2 * math.pi
           for m in d["modes"]]
    assert got == pytest.approx(ref, rel=1e-9)
    assert d["elastic_modes_total"] == 2
    assert main(["modes", "example:turbine-generator", "--speed", "100"]) == 2
    err = capsys.readouterr().err
    assert "--speed is for --lateral" in err and err.count("\n") == 1


def test_modes_negative_speed_names_the_option_as_typed(tmp_path, capsys):
    """'--speed "-5 rpm"' said "speed must be a finite speed >= 0 rad/s, got
    -0.5235987755982988": the option and the value as typed, one line."""
    from torsion.cli import main

    path = tmp_path / "p.toml"
    path.write_text(BASE + PEND + OPER, encoding="utf-8")
    assert main(["modes", str(path), "--speed", "-5 rpm"]) == 2
    err = capsys.readouterr().err
    assert "--speed: must be a finite speed >= 0, got '-5 rpm'" in err
    assert err.count("\n") == 1
