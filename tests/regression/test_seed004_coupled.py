"""Seed 004 rotor (example:seed004-rotor, example:seed004-rotor-damper) against Table 1.

The paper's model is not fully given (layout, bearing positions, the cubic coefficient
and the drive coupling are reconstructed: docs/seed004.md), so these tests check what
the reconstruction must reproduce, with tolerances from the comparison in the docs:

* the linear critical speed (1x crossing of the forward whirl) of the rotor without
  damper: 453 rad/s, the calibration of the layout (0.5 %: the bisection and the finite
  elements are far finer; a change of layout or data moves it by more);
* the damper lowers the linear critical speed, more the heavier its ring (x1 > x2 > x3 >
  x4, Table 1's order), each by a fraction of the no-damper critical within 0.05 of Table
  1's (measured: 0.878 / 0.846 / 0.816 / 0.789 against 0.901 / 0.881 / 0.855 / 0.834:
  the linear model puts 2-5 % more of the hub's mass into the first mode);
* the coupled run-up through the critical zone, rotor 1: the damper x1 lowers the
  critical speed and the largest radius of the geometric centre; the critical speeds
  lie within 6 % of Table 1's (the whole scenario: -4.8 % without damper, -1.1 % with
  x1; the paper's 520.8 rad/s is above what the Table 2 bearings allow, see the docs;
  this short window from lateral rest reads about 3 rad/s higher) and the shift by the
  damper is 4-12 % of the no-damper speed (Table 1: 9.9 %, the whole scenario 6.3 %).

The run-up is the critical zone only (1.0-1.5 s of the start-up, laterally from rest,
rtol 1e-3: about 10 s of CPU for both models); the example runs a longer window and
the docs the whole scenario.
"""

import dataclasses
import math

import numpy as np
import pytest

import torsion
from torsion.rotor.modes import lateral_modes
from torsion.rotor.parts import lateral_rotor

# Table 1: omega_kr rad/s, A_kr mm of rotor 1
TABLE1 = {"none": (520.8, 5.96), "x1": (469.3, 4.82), "x2": (458.7, 4.49),
          "x3": (445.5, 4.19), "x4": (434.2, 3.89)}


def _variant(damped, n):
    comps = []
    for c in damped.train.components:
        r1, *rest = c.rings
        r1 = dataclasses.replace(r1, inertia=r1.inertia * n, mass=r1.mass * n,
                                 transverse_inertia=r1.transverse_inertia * n,
                                 stiffness=r1.stiffness * n)
        comps.append(dataclasses.replace(c, rings=(r1, *rest)))
    return dataclasses.replace(damped, train=damped.train.replace(components=comps))


def test_lateral_rotor_puts_the_rings_on_the_hub(models):
    _, damped = models
    rotor = lateral_rotor(damped)
    (c,) = damped.train.components
    hub0 = next(d for d in damped.rotor.disks if d.name == c.attach)
    hub = next(d for d in rotor.disks if d.name == c.attach)
    assert hub.mass == pytest.approx(hub0.mass + sum(r.mass for r in c.rings), rel=1e-15)
    assert hub.polar_inertia == pytest.approx(
        hub0.polar_inertia + c.hub_inertia + sum(r.inertia for r in c.rings), rel=1e-15)
    assert hub.transverse_inertia == pytest.approx(
        hub0.transverse_inertia + sum(r.transverse_inertia for r in c.rings), rel=1e-15)
    others = [d for d in rotor.disks if d.name != c.attach]
    assert others == [d for d in damped.rotor.disks if d.name != c.attach]
    assert lateral_rotor(models[0]) is models[0].rotor


def _critical(rotor):
    def g(w):
        f = [2 * math.pi * m["frequency_hz"] for m in lateral_modes(rotor, w, 14)
             if m["whirl"] == "forward" and m["damping_ratio"] < 0.3]
        return f[0] - w
    a, b = 300.0, 700.0
    for _ in range(25):
        c = 0.5 * (a + b)
        a, b = (c, b) if g(c) > 0 else (a, c)
    return 0.5 * (a + b)


@pytest.fixture(scope="module")
def models():
    return (torsion.load_model("example:seed004-rotor"),
            torsion.load_model("example:seed004-rotor-damper"))


def test_torsional_mode_at_20_hz(models):
    none, _ = models
    s = torsion.assemble(none.train, damping=none.damping)
    keep = [i for i, n in enumerate(s.stations) if n != "DRIVE"]
    K = s.K.toarray()[np.ix_(keep, keep)]
    J = np.diag(np.asarray(s.station_inertia, float)[keep])
    f1 = math.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(J, K)).real)[0]) / (2 * math.pi)
    assert f1 == pytest.approx(20.0, abs=0.05)


def test_linear_criticals_order_and_shift(models):
    none, damped = models
    w0 = _critical(none.rotor)
    assert w0 == pytest.approx(453.1, rel=5e-3)
    ws = [_critical(lateral_rotor(_variant(damped, n))) for n in (1, 2, 3, 4)]
    assert all(a > b for a, b in zip([w0] + ws, ws, strict=False))
    for n, w in zip((1, 2, 3, 4), ws, strict=True):
        paper = TABLE1[f"x{n}"][0] / TABLE1["none"][0]
        assert abs(w / w0 - paper) < 0.05, (n, w / w0, paper)


def _window(scenario, t0, t1):
    d = scenario.drive
    t, w = np.asarray(d.time), np.asarray(d.speed)
    inside = (t > t0) & (t < t1)
    tt = np.r_[t0, t[inside], t1]
    drive = dataclasses.replace(d, time=tuple(tt - t0), speed=tuple(np.interp(tt, t, w)))
    return dataclasses.replace(scenario, duration=t1 - t0, drive=drive)


def test_coupled_run_up_critical_zone(models):
    crit = {}
    for key, model in zip(("none", "x1"), models, strict=True):
        sc = _window(model.scenario("start-up"), 1.0, 1.5)
        r = torsion.Analysis(model).simulate(sc, rtol=1e-3)
        c = next(c for c in r.lateral.criticals if c["station"] == "ROTOR1")
        crit[key] = (c["speed_rad_s"], c["radius_m"] * 1e3)
        assert c["speed_rad_s"] == pytest.approx(TABLE1[key][0], rel=0.06), (key, c)
    (w0, a0), (w1, a1) = crit["none"], crit["x1"]
    assert w1 < w0 and a1 < a0
    assert 0.04 < (w0 - w1) / w0 < 0.12


def test_lateral_campbell_finds_the_critical(models):
    # The damped housings give six roots with zeta 0.987-1 and imaginary parts of
    # 1.8-51 Hz: left out (zeta >= 1/sqrt(2), no resonance peak), the Campbell
    # diagram's forward 1x crossing is the bisection's linear critical (1e-6: both
    # refined far below that), with and without the damper (its rings on the hub), and
    # the damper lowers it.
    from torsion.rotor.campbell import lateral_campbell_diagram

    none, damped = models
    assert sum(m["damping_ratio"] >= 1 / math.sqrt(2)
               for m in lateral_modes(none.rotor, 500.0, heavily_damped=True)) == 6
    speeds = np.linspace(10.0, 1000.0, 31)
    fwd = [c["speed_rad_s"] for c in lateral_campbell_diagram(none.rotor, speeds)
           .critical_speeds if c["whirl"] == "forward"]
    assert fwd[0] == pytest.approx(_critical(none.rotor), rel=1e-6)
    rotor = lateral_rotor(damped)  # what `torsion campbell --lateral` draws
    fwd_d = [c["speed_rad_s"] for c in lateral_campbell_diagram(rotor, speeds)
             .critical_speeds if c["whirl"] == "forward"]
    assert fwd_d[0] == pytest.approx(_critical(rotor), rel=1e-6)
    assert fwd_d[0] < fwd[0]
