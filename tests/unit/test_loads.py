"""Load torques (``[[load]]``, :mod:`torsion.excitation.load`): the laws against hand
values, the mean torques of a geared tree against a hand free-body balance, the
reading and saving of ``[[load]]``, and bad input (one line naming the place, exit 2).

Tolerances: the laws and the free-body sums are a few floating-point operations, so
1e-12 relative; the stiffness solve (a second method for the static torques) goes
through a least-squares solve of K, so 1e-9 relative to the largest torque.
"""


import numpy as np
import pytest

import torsion
from torsion.analysis.forced import (
    _mean_torque,
    _mean_torque_stiffness,
    _Operator,
    _rigid_mesh_weights,
)
from torsion.analysis.response_run import run_response
from torsion.cli import main
from torsion.errors import ModelError, ModelFileError
from torsion.excitation import HarmonicLoad, evaluate
from torsion.excitation.harmonic import HarmonicSource
from torsion.excitation.load import Load, load_means
from torsion.excitation.operating import Operating
from torsion.model.model import Model
from torsion.units import RPM

# ------------------------------------------------------------------------ the laws


def test_constant_law():
    ld = Load("A", "constant", 250.0)
    assert np.all(ld.torque_at(np.array([0.0, 10.0, 300.0])) == 250.0)


def test_quadratic_law_hand_value():
    # a fan absorbing 4 kN m at 1000 rpm absorbs 4000 * (750/1000)^2 = 2250 N m at 750
    ld = Load("FAN", "quadratic", 4000.0, 1000 * RPM)
    assert ld.torque_at(750 * RPM) == pytest.approx(2250.0, rel=1e-12)


def test_table_law_interpolates_linearly_and_refuses_to_extrapolate():
    ld = Load("P", "table", (100.0, 300.0, 900.0), (0.0, 50.0, 100.0))
    # between 50 and 100 rad/s: 300 + (900 - 300) * 25 / 50 = 600
    assert ld.torque_at(np.array([0.0, 25.0, 75.0, 100.0])) == pytest.approx(
        [100.0, 200.0, 600.0, 900.0], rel=1e-12)
    with pytest.raises(ModelError, match="not extrapolated"):
        ld.torque_at(101.0)


def test_balance_absorbs_the_drivers_referred_through_the_speed_ratio():
    m = torsion.loads(GEARED)
    s = torsion.assemble(m.train)
    w = np.array([100.0, 200.0])
    drv = np.zeros((2, len(s.stations)))
    drv[:, s.station_index("MOTOR")] = 1000.0
    lm = load_means([Load("P2", "balance")], s, w, drv)
    # P2 turns at 2x the motor (step-up mesh 0.5): it absorbs 1000 / 2 = 500 N m
    assert lm[:, s.station_index("P2")] == pytest.approx([-500.0, -500.0], rel=1e-12)


def test_bad_loads_from_python():
    with pytest.raises(ModelError, match="unknown load law 'quadratc'.*'quadratic'"):
        Load("A", "quadratc", 1.0, 1.0)
    with pytest.raises(ModelError, match="needs 'torque'"):
        Load("A", "constant")
    with pytest.raises(ModelError, match="strictly increasing"):
        Load("A", "table", (1.0, 2.0), (5.0, 5.0))
    with pytest.raises(ModelError, match="not negative"):
        Load("A", "constant", -5.0)


# ------------------------------------------------------- mean torques of a geared tree
GEARED = """
[model]
name = "geared tree"
reference = "MOTOR"
[[inertia]]
name = "MOTOR"
inertia = 2.0
[[inertia]]
name = "HUB"
inertia = 0.5
[[inertia]]
name = "W1"
inertia = 0.8
[[inertia]]
name = "P1"
inertia = 3.0
[[inertia]]
name = "W2"
inertia = 0.2
[[inertia]]
name = "P2"
inertia = 1.0
[[shaft]]
name = "s1"
from = "MOTOR"
to = "HUB"
stiffness = 1e5
[[gear]]
name = "reducer"
from = "HUB"
to = "W1"
ratio = 2.0
[[shaft]]
name = "s2"
from = "W1"
to = "P1"
stiffness = 4e5
[[gear]]
name = "step-up"
from = "HUB"
to = "W2"
ratio = 0.5
mesh_stiffness = "2e6 N*m/rad"
[[shaft]]
name = "s3"
from = "W2"
to = "P2"
stiffness = 5e4
[operating]
sweep = ["600 rpm", "1200 rpm"]
points = 4
[[excitation]]
type = "harmonic"
at = "MOTOR"
order = 1
amplitude = "10 N*m"
[[load]]
name = "pump"
at = "P1"
law = "quadratic"
torque = "900 N*m"
speed = "450 rpm"
[[load]]
name = "compressor"
at = "P2"
law = "table"
torque = ["100 N*m", "200 N*m", "260 N*m"]
speed = ["1000 rpm", "2000 rpm", "3000 rpm"]
[[load]]
name = "motor"
at = "MOTOR"
law = "balance"
"""


def test_geared_branch_split_against_a_free_body_balance():
    m = torsion.loads(GEARED)
    r = run_response(m)
    n = r.speeds_rpm
    # P1 turns at n / 2 (reducer 2), P2 at 2 n (step-up 0.5)
    t1 = 900.0 * (n / 2 / 450.0) ** 2
    t2 = np.interp(2 * n, [1000.0, 2000.0, 3000.0], [100.0, 200.0, 260.0])
    el = {e: i for i, e in enumerate(r.elements)}
    g = {x: i for i, x in enumerate(r.gears)}
    # free bodies: each shaft to a load carries that load; a mesh, referred to its
    # 'from' (HUB) side, carries the load divided by its ratio; s1 carries both
    assert r.mean_torque[:, el["s2"]] == pytest.approx(t1, rel=1e-12)
    assert r.mean_torque[:, el["s3"]] == pytest.approx(t2, rel=1e-12)
    assert r.gear_mean_torque[:, g["reducer"]] == pytest.approx(t1 / 2.0, rel=1e-12)
    assert r.gear_mean_torque[:, g["step-up"]] == pytest.approx(t2 / 0.5, rel=1e-12)
    assert r.mean_torque[:, el["step-up"]] == pytest.approx(t2 / 0.5, rel=1e-12)
    assert r.mean_torque[:, el["s1"]] == pytest.approx(t1 / 2 + 2 * t2, rel=1e-12)
    # the motor ('balance') drives exactly what the loads absorb: steady running
    assert np.all(r.net_mean_torque == 0.0)


@pytest.mark.parametrize("balanced", [True, False])
def test_tree_sum_equals_the_stiffness_solve(balanced):
    """Second method: K q = f with d'Alembert (the former algorithm) on the same tree."""
    m = torsion.loads(GEARED if balanced else GEARED.split("[[load]]\nname = \"motor\"")[0])
    s = torsion.assemble(m.train)
    op = _Operator(s)
    load = evaluate(m, s, np.array([60.0, 90.0, 130.0]), loads=True)
    if not balanced:  # a driver that the loads do not balance: the train accelerates
        mean = load.mean.copy()
        mean[:, s.station_index("MOTOR")] += 700.0
        load = HarmonicLoad(load.speeds, load.orders, load.torque, load.stations, mean)
    W, rc, fc, fe = _rigid_mesh_weights(s)
    a, ga = _mean_torque(s, op, load, W, rc, fc, fe)
    tau = np.asarray(load.mean)
    b, gb = _mean_torque_stiffness(s, op, tau, W, rc, fc, fe)
    scale = np.abs(a).max()
    assert np.allclose(a, b, rtol=0, atol=1e-9 * scale)
    assert np.allclose(ga, gb, rtol=0, atol=1e-9 * scale)


def test_indeterminate_train_splits_by_stiffness():
    """Held at both ends: the load splits in the ratio of the stiffnesses (k1 : k2)."""
    tr = torsion.Train("held", [torsion.Inertia("A", 1.0)],
                       [torsion.Shaft("k1", "ground", "A", 3e4),
                        torsion.Shaft("k2", "A", "ground", 1e4)])
    m = Model(tr, Operating((10.0, 20.0), None, 10.0, 2, None),
              (HarmonicSource("A", 1.0, 1.0),), loads=(Load("A", "constant", 400.0),))
    r = run_response(m)
    # A absorbs 400 N m; k1 (ground -> A) and k2 (A -> ground) react 300 and 100 N m
    assert r.mean_torque[:, 0] == pytest.approx([300.0, 300.0], rel=1e-9)
    assert r.mean_torque[:, 1] == pytest.approx([-100.0, -100.0], rel=1e-9)


def test_unbalanced_train_reports_the_net_and_accelerates():
    """Without a 'balance' the net is explicit and the shafts carry d'Alembert torques."""
    tr = torsion.Train("free", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 3.0)],
                       [torsion.Shaft("s", "A", "B", 1e4)])
    m = Model(tr, Operating((10.0, 20.0), None, 10.0, 2, None),
              (HarmonicSource("A", 1.0, 1.0),), loads=(Load("B", "constant", 100.0),))
    r = run_response(m)
    # net -100 N m: alpha = -100 / 4; the shaft accelerates A: T = -J_A alpha = 25 N m
    assert r.net_mean_torque == pytest.approx([-100.0, -100.0], rel=1e-12)
    assert r.mean_torque[:, 0] == pytest.approx([25.0, 25.0], rel=1e-12)


# ----------------------------------------------------------------- reading, saving
def test_round_trip_through_save_and_load(tmp_path):
    m = torsion.loads(GEARED)
    assert [ld.law for ld in m.loads] == ["quadratic", "table", "balance"]
    p = tmp_path / "again.toml"
    torsion.save_model(m, p)
    again = torsion.load_model(p)
    assert again.loads == m.loads
    assert again == m


def test_round_trip_of_loads_built_in_python(tmp_path):
    m = torsion.loads(GEARED)
    built = (Load("P1", "quadratic", 900.0, 450 * RPM, name="pump"),
             Load("P2", "table", (100.0, 200.0), (0.1, 333.3)),
             Load("W1", "constant", 12.5), Load("MOTOR", "balance"))
    m2 = Model(m.train, m.operating, m.excitations, loads=built)
    p = tmp_path / "built.toml"
    torsion.save_model(m2, p)
    assert torsion.load_model(p).loads == built


def _write(tmp_path, load_table: str):
    text = GEARED.split("[[load]]")[0] + load_table
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p, text.splitlines().index("[[load]]") + 1


@pytest.mark.parametrize("table, pattern", [
    ('at = "P1"\nlaw = "quadratc"\ntorque = "1 N*m"\nspeed = "1 rpm"\n',
     r"key 'law': expected one of .* got 'quadratc' \(did you mean 'quadratic'\?\)"),
    ('at = "P1"\nlaw = "constant"\n', r"key 'torque': law 'constant' needs 'torque'"),
    ('at = "P1"\nlaw = "table"\ntorque = ["1 N*m", "2 N*m"]\nspeed = ["5 rpm", "4 rpm"]\n',
     r"key 'speed': the speeds must be strictly increasing"),
    ('at = "P1"\nlaw = "constant"\ntorque = "5 rpm"\n',
     r"key 'torque': expected a torque .* got '5 rpm'"),
    ('at = "P9"\nlaw = "balance"\n', r"key 'at': no inertia is called 'P9'"),
    ('at = "P1"\nlaw = "balance"\ntorque = "5 N*m"\n', r"key 'torque': law 'balance' takes"),
    ('at = "P1"\nlaw = "balance"\n[[load]]\nat = "P2"\nlaw = "balance"\n',
     r"#2, key 'law': a second 'balance' load"),
    ('at = "P1"\nlaw = "constant"\ntorque = "5 N*m"\nsped = 3\n',
     r"key 'sped': unknown key"),
])
def test_bad_load_tables_one_line_exit_2(tmp_path, capsys, table, pattern):
    p, line = _write(tmp_path, "[[load]]\n" + table)
    with pytest.raises(ModelFileError, match=pattern):
        torsion.load_model(p)
    assert main(["response", str(p), "--json"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    first = line if "#2" not in pattern else line + 3
    assert f"bad.toml:{first}: [[load]] #" in err


def test_table_outside_the_sweep_is_refused_at_analysis(tmp_path, capsys):
    p, line = _write(tmp_path, '[[load]]\nat = "P2"\nlaw = "table"\n'
                               'torque = ["1 N*m", "2 N*m"]\nspeed = ["1500 rpm", "2000 rpm"]\n')
    assert main(["response", str(p), "--json"]) == 2
    err = capsys.readouterr().err.strip()
    # P2 turns at 2 x 600 rpm = 1200 rpm at the bottom of the sweep
    assert f"bad.toml:{line}: [[load]] #1, key 'speed': the load table covers 1500 to " \
           "2000 rpm" in err and "1200 rpm" in err and "\n" not in err


def test_a_load_at_a_propeller_replaces_its_mean_torque():
    """The propeller source's mean torque and a [[load]] at its station are one torque."""
    m = torsion.load_model("tests/data/marine-7-5-2.toml")
    s = torsion.assemble(m.train)
    w = np.array([80 * RPM])
    load = evaluate(m, s, w, loads=True)
    # the [[load]] alone: 1296 kN m (80/100)^2, not twice that
    assert load.mean[0, s.station_index("PROPELLER")] == pytest.approx(
        -1296e3 * 0.64, rel=1e-12)
    no_load = Model(m.train, m.operating, m.excitations)
    assert evaluate(no_load, s, w, loads=True).mean[0, s.station_index("PROPELLER")] == \
        pytest.approx(-1296e3 * 0.64, rel=1e-12)


def test_campbell_does_not_need_the_loads():
    """A load table that covers only the sweep is no obstacle to a Campbell diagram,
    whose critical speeds may lie outside it (only the response uses mean torques)."""
    from torsion.analysis.campbell import campbell

    text = GEARED.replace('"1000 rpm", "2000 rpm", "3000 rpm"',
                          '"1200 rpm", "2000 rpm", "2400 rpm"')
    run_response(torsion.loads(text))  # the sweep (P2 at 1200..2400 rpm) is inside
    wide = torsion.loads(text.replace('sweep = ["600 rpm", "1200 rpm"]',
                                      'sweep = ["0 rpm", "30000 rpm"]'))
    r = campbell(wide)
    assert any(not 600 <= c.speed / RPM <= 1200 for c in r.crossings)


def test_gear_separation_check_uses_the_transmitted_torque_of_steady_running():
    """The tooth-separation row compares with |mean mesh torque| = the load / ratio."""
    from torsion.criteria import assess

    m = torsion.loads(GEARED + '\n[[limit]]\ntype = "gear"\ngear = "reducer"\n'
                               'rated_torque = "2 kN*m"\n')
    r = run_response(m)
    rows = [v for v in assess(m, r) if "no tooth separation" in v.criterion]
    assert len(rows) == 1
    v = rows[0]
    i = int(np.argmin(np.abs(r.speeds_rpm - v.speed_rpm)))
    t1 = 900.0 * (r.speeds_rpm[i] / 2 / 450.0) ** 2  # the pump, at the wheel's speed
    assert v.limit == pytest.approx(t1 / 2.0, rel=1e-12)
