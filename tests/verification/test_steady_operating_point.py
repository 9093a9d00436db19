"""Mean torques of steady running (issue 9, item 2): drivers balanced by loads.

References, each independent of the code under test:

* the genset's engine torque from its rating, ``T = P / (eta_m Omega)`` (the synthetic
  pressure model derives its IMEP from ``rated_power``, ``rated_speed`` and
  ``mechanical_efficiency``: the indicated torque is the brake torque over eta_m);
* the marine propeller law ``T = T_r (n / n_r)^2`` and, away from the balance speed,
  d'Alembert's rigid-body acceleration ``alpha = net / sum J``;
* the nominal shear stress ``T / (pi d^3 / 16)`` for the Goodman mean stress.

Tolerances: a balanced train's torques are sums of a few terms (1e-12 relative); the
issue's acceptance figure is 0.1 % and is met with thirteen digits to spare.  The
engine's mean from the Fourier analysis of the cylinder torque matches the rating to
1e-4 (its own test, tests/verification/test_torque_effort.py), so 1e-4 against the rating.
"""

from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.analysis.response_run import run_response
from torsion.criteria import assess
from torsion.io.model_file import example_path
from torsion.model.model import Model
from torsion.units import RPM


def _sweep(model, lo_rpm, hi_rpm):
    """The model's operating conditions swept from ``lo_rpm`` to ``hi_rpm``."""
    return model.operating.replace(sweep=(lo_rpm * RPM, hi_rpm * RPM))


MARINE = Path(__file__).parent.parent / "data" / "marine-7-5-2.toml"


@pytest.fixture(scope="module")
def genset():
    m = torsion.load_model("example:diesel-generator")
    return m, run_response(m, operating=_sweep(m, 1450, 1550), points=5)


def _without_loads(m):
    return Model(m.train, m.operating, m.excitations, m.damping, m.limits, m.source)


def test_genset_coupling_carries_the_engine_torque(genset):
    m, r = genset
    assert r.speeds_rpm[2] == pytest.approx(1500.0)
    el = {e: i for i, e in enumerate(r.elements)}
    rating = 400e3 / (0.91 * 1500 * RPM)  # 2,798.3 N m
    # the excitation's own order-0 term, summed over the six cylinders
    engine = m.excitations[0]
    own = sum(engine.cylinder_series(j)[0].mean for j in range(6))
    assert own == pytest.approx(rating, rel=1e-4)
    for name in ("crank flange", "coupling", "generator shaft"):
        assert r.mean_torque[:, el[name]] == pytest.approx(np.full(5, own), rel=1e-12)
        assert r.mean_torque[2, el[name]] == pytest.approx(rating, rel=1e-3)  # issue: 0.1 %
    assert np.all(r.net_mean_torque == 0.0)
    # the nose shaft (ahead of the first cylinder) and the damper fluid carry nothing
    assert np.all(r.mean_torque[:, el["nose"]] == 0.0)
    # the crank shafts carry the cylinders ahead of them: k x one cylinder's torque
    for k, name in enumerate(["crank 1-2", "crank 2-3", "crank 3-4", "crank 4-5",
                              "crank 5-6"], start=1):
        assert r.mean_torque[:, el[name]] == pytest.approx(k * own / 6, rel=1e-12)


def test_genset_verdicts_see_the_steady_mean_torque(genset):
    """Goodman and T_Kmax now use the transmitted torque: more demanding than before."""
    m, r = genset
    text = example_path("diesel-generator").read_text()
    text = text.replace('pkw = "500 W"', 'pkw = "500 W"\ntkmax = "3.2 kN*m"')
    mt = torsion.loads(text)
    steady = assess(mt, run_response(mt, operating=_sweep(mt, 1450, 1550), points=5))
    old = assess(mt, run_response(_without_loads(mt), operating=_sweep(mt, 1450, 1550),
                              points=5))

    def row(vs, crit):
        return [v for v in vs if v.criterion.startswith(crit)][0]

    d = 0.120
    tau_m = (400e3 / (0.91 * 1500 * RPM)) / (np.pi * d**3 / 16)  # 8.25 MPa
    g_new, g_old = row(steady, "endurance (UTS, Goodman)"), row(old, "endurance (UTS")
    assert g_new.extras["mean_stress"] == pytest.approx(tau_m, rel=1e-4)
    assert g_old.extras["mean_stress"] < 0.7 * tau_m  # the accelerating train's: unsafe
    assert g_new.limit < g_old.limit  # a higher mean stress leaves less for vibration
    k_new, k_old = row(steady, "coupling maximum torque"), row(old, "coupling maximum")
    el = list(r.elements).index("coupling")
    vib = r.synthesis("torque").amplitude[:, el]
    assert k_new.worst == pytest.approx(np.max(2798.33 + vib), rel=1e-5)
    assert k_new.worst > k_old.worst + 800.0  # 30 % of the engine torque was missing


def test_marine_shaft_line_carries_the_propeller_torque():
    m = torsion.load_model(MARINE)
    r = run_response(m, operating=_sweep(m, 80, 100), points=3)  # 80, 90, 100 rpm
    n = r.speeds_rpm
    el = {e: i for i, e in enumerate(r.elements)}
    prop = 1296e3 * (n / 100.0) ** 2  # the propeller law, hand value
    shaft = r.mean_torque[:, el["intermediate and propeller shaft"]]
    # at the 100 rpm cruise the engine (6 x 20 bar x Vd / 2 pi) balances the propeller
    vd = np.pi / 4 * 0.6**2 * 2.4
    engine = 6 * 20e5 * vd / (2 * np.pi)
    assert engine == pytest.approx(1296e3, rel=1e-4)
    assert shaft[2] == pytest.approx(prop[2], rel=1e-6)
    # below cruise the fixed-IMEP engine exceeds the propeller: the net is reported and
    # the shaft also accelerates the propeller (d'Alembert, alpha = net / sum J)
    net = r.net_mean_torque
    assert np.all(net[:2] > 0)
    jsum = 6 * 6000.0 + 15000.0 + 70000.0
    assert shaft == pytest.approx(prop + 70000.0 * net / jsum, rel=1e-9)
    eng_mean = evaluate_engine_mean(m)
    assert net == pytest.approx(eng_mean - prop, rel=1e-9, abs=1e-6 * engine)


def evaluate_engine_mean(m):
    engine = m.excitations[0]
    return sum(engine.cylinder_series(j)[0].mean for j in range(6))
