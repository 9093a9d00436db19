"""The centrifugal pendulum absorber in the forced response, against independent
references (issue 12).

References
----------
* The 2x2 closed form: a hub ``J`` on ``K`` to ground with the pendulum absorber
  ``J_a = m (R + r)^2`` on ``z = k(Omega) + i w c``, ``k(Omega) = m R (R + r)^2 Omega^2 / r``
  (Den Hartog, *Mechanical Vibrations*, on the centrifugal pendulum; re-derived in
  :mod:`torsion.model.pendulum`), driven by a unit torque of order ``n_x`` at the hub
  (``w = n_x Omega``): ``theta = (z - w^2 J_a) / ((K + z - w^2 J)(z - w^2 J_a) - z^2)``
  by Cramer's rule.  Tolerance 1e-10 relative: a banded LU of a 2x2 matrix against the
  formula, both to round-off (~1e-15) times the condition number (the grid stays off the
  exact resonances, where the relative error of either would grow).
* The swing ``phi = kappa (theta_p - theta_hub)``, ``kappa = (R + r) / r``
  (:mod:`torsion.model.pendulum`), of the same closed form: the response's per-order
  swing and its peak over the orders (``result.pendulum_swing``) within 1e-8.
* The anti-resonance: at the tuned order ``n = sqrt(R / r)``, ``z - w^2 J_a = i w c``,
  so the hub angle is ``i w c / det``: it vanishes with the damping (proportional to it
  to first order: halving ``c`` halves it within 1e-3).
* The optimise study examples/studies/pendulum-order.toml: the tuning order that
  minimises the gearbox's peak over the sweep of pendulum-engine.toml is the excited
  order 2 (within 0.5 %; the optimiser's tolerance and the damping's shift are far
  smaller, the study reports 2.0002).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.analysis.forced import harmonic_response
from torsion.assembly.system import assemble
from torsion.excitation.base import HarmonicLoad
from torsion.model.pendulum import PendulumAbsorber

ROOT = Path(__file__).resolve().parents[2]
J, K = 1.0, 1.0e4


def train(mass=2.0, radius=0.1, order=2.0, damping=0.01, count=1):
    return torsion.Train("hub", [torsion.Inertia("HUB", J)],
                         [torsion.Shaft("K", "HUB", "ground", K)],
                         components=[PendulumAbsorber("P", "HUB", mass=mass, radius=radius,
                                                      order=order, damping=damping,
                                                      count=count)])


def closed_form(speeds, orders, ja, ks, c):
    W = np.outer(speeds, orders)
    z = ks * speeds[:, None] ** 2 + 1j * W * c
    a22 = z - W * W * ja
    det = (K + z - W * W * J) * a22 - z * z
    return a22 / det, z / det


@pytest.mark.parametrize("method", ["direct", "modal"])
@pytest.mark.parametrize("tuned", [1.5, 2.0, 3.3])
def test_one_mass_and_pendulum_is_the_2x2_frf(method, tuned):
    """Hub and pendulum angles over a speed x order grid = Cramer's rule, 1e-10."""
    p = PendulumAbsorber("P", "HUB", mass=2.0, radius=0.1, order=tuned, damping=0.01,
                         count=3)
    s = assemble(train(order=tuned, count=3))
    speeds = np.linspace(5.0, 320.0, 23)
    orders = np.array([0.5, 1.0, 1.7, 2.0, 2.5, 4.0])
    tq = np.zeros((speeds.size, orders.size, 2), complex)
    tq[:, :, 0] = 1.0
    r = harmonic_response(s, HarmonicLoad(speeds, orders, tq, s.stations), method=method)
    hub, pend = closed_form(speeds, orders, p.absorber_inertia, p.speed_stiffness, 0.01)
    i_hub, i_p = s.station_index("HUB"), s.station_index("P.pendulum")
    assert np.max(np.abs(r.angle[:, :, i_hub] / hub - 1)) < 1e-10
    assert np.max(np.abs(r.angle[:, :, i_p] / pend - 1)) < 1e-10
    # the spring's torque is z (theta_hub - theta_p)
    e = s.element_names.index("P[pendulum]")
    z = p.speed_stiffness * speeds[:, None] ** 2 + 1j * np.outer(speeds, orders) * 0.01
    assert np.max(np.abs(r.torque[:, :, e] / (z * (hub - pend)) - 1)) < 1e-10


def test_anti_resonance_at_the_tuned_order():
    """Driven at the tuned order the hub stands still up to the damping: its angle is
    below 1e-3 of the bare hub's static value, below 1e-2 of the response at orders 10 %
    off, and halves with the damping.  ``theta = i w c / ((K + z - w^2 J) i w c - z^2)``
    is first order in ``c`` while ``|K + z - w^2 J| w c << |z|^2`` (here <= 4e-4 from
    100 rad/s up: a weak, low-speed pendulum is no anti-resonance), so the halving holds
    to 1e-3."""
    speeds = np.linspace(100.0, 300.0, 11)
    out = []
    for c in (2e-4, 1e-4):
        s = assemble(train(order=2.0, damping=c))
        tq = np.ones((speeds.size, 3, 2), complex)
        tq[:, :, 1] = 0.0
        r = harmonic_response(s, HarmonicLoad(speeds, np.array([1.8, 2.0, 2.2]), tq,
                                              s.stations))
        out.append(np.abs(r.angle[:, :, 0]))
    tuned, off = out[0][:, 1], out[0][:, [0, 2]]
    assert np.all(tuned < 1e-3 / K)
    assert np.all(tuned < 1e-2 * off.min(axis=1))
    assert out[1][:, 1] / tuned == pytest.approx(0.5, rel=1e-3)


def test_damping_law_and_pendulum_together():
    """A pendulum next to a frequency-dependent element (a loss factor at the excitation
    frequency): both per-row elements, still the closed form with the hysteretic
    stiffness ``K (1 + i eta)`` on the hub's spring."""
    from torsion.model.damping import DampingLaw

    eta = 0.05
    t = torsion.Train("hub", [torsion.Inertia("HUB", J)],
                      [torsion.Shaft("K", "HUB", "ground", K,
                                     damping_law=DampingLaw("loss_factor", eta))],
                      components=[PendulumAbsorber("P", "HUB", mass=2.0, radius=0.1,
                                                   order=2.0, damping=0.01)])
    s = assemble(t)
    speeds = np.linspace(10.0, 200.0, 9)
    orders = np.array([1.0, 2.0, 3.0])
    tq = np.zeros((speeds.size, orders.size, 2), complex)
    tq[:, :, 0] = 1.0
    r = harmonic_response(s, HarmonicLoad(speeds, orders, tq, s.stations))
    p = t.components[0]
    W = np.outer(speeds, orders)
    z = p.speed_stiffness * speeds[:, None] ** 2 + 1j * W * 0.01
    a22 = z - W * W * p.absorber_inertia
    hub = a22 / ((K * (1 + 1j * eta) + z - W * W * J) * a22 - z * z)
    assert np.max(np.abs(r.angle[:, :, 0] / hub - 1)) < 1e-10


def test_optimise_study_finds_the_excited_order():
    from torsion.study.file import load_study
    from torsion.study.optimise import optimise

    model = torsion.load_model(ROOT / "examples" / "studies" / "pendulum-engine.toml")
    study = load_study(ROOT / "examples" / "studies" / "pendulum-order.toml")
    res = optimise(model, study)
    assert res.best["CPVA.order"] == pytest.approx(2.0, rel=5e-3)
    assert res.objective < 0.1 * res.nominal_objective
    assert math.isfinite(res.objective)


@pytest.mark.parametrize("given", ["length", "order"])
def test_rigid_arm_pendulum_is_the_lagrangian_of_hub_and_swing(given):
    """A rigid-arm pendulum (rotary inertia I about its mass centre, turning with the
    swing) against the 2-dof Lagrangian in the hub angle and the swing phi, written
    directly from T = 1/2 J theta'^2 + 1/2 N [m (R+r)^2 (theta' + r phi'/(R+r))^2 +
    I (theta' + phi')^2] and V = 1/2 K theta^2 + 1/2 N m R r Omega^2 phi^2, with the
    damper on the absorber coordinate's twist (d / b) phi: the hub's and the pendulum
    station's angles agree to 1e-10 over a speed x order grid."""
    m, R, i_c, N, c = 0.4, 0.09, 2e-4, 2, 0.01
    r0 = 0.03
    kw = {"length": r0} if given == "length" else {"order": math.sqrt(
        m * R * r0 / (m * r0 * r0 + i_c))}
    p = PendulumAbsorber("P", "HUB", mass=m, radius=R, pendulum_inertia=i_c, count=N,
                         damping=c, **kw)
    assert p.path_length == pytest.approx(r0, rel=1e-12)
    t = torsion.Train("hub", [torsion.Inertia("HUB", J)],
                      [torsion.Shaft("K", "HUB", "ground", K)], components=[p])
    s = assemble(t)
    speeds = np.linspace(10.0, 300.0, 13)
    orders = np.array([1.0, 1.4, 2.2, 3.0])
    tq = np.zeros((speeds.size, orders.size, 2), complex)
    tq[:, :, 0] = 1.0
    res = harmonic_response(s, HarmonicLoad(speeds, orders, tq, s.stations))
    a = m * (R + r0) ** 2 + i_c
    b = m * r0 * (R + r0) + i_c
    d = m * r0 * r0 + i_c
    lam = d / b
    Mq = np.array([[J + N * a, N * b], [N * b, N * d]])
    for i, om in enumerate(speeds):
        Kq = np.diag([K, N * m * R * r0 * om * om])
        Cq = np.diag([0.0, c * lam * lam])
        for j, n in enumerate(orders):
            w = n * om
            x = np.linalg.solve(Kq - w * w * Mq + 1j * w * Cq, np.array([1.0, 0.0]))
            assert res.angle[i, j, 0] == pytest.approx(x[0], rel=1e-10)
            assert res.angle[i, j, 1] == pytest.approx(x[0] + lam * x[1], rel=1e-10)


@pytest.mark.parametrize("method", ["direct", "modal"])
@pytest.mark.parametrize("tuned", [1.5, 2.0])
def test_swing_is_the_swing_ratio_times_the_closed_form_relative_angle(tuned, method):
    """The response's swing (``result.swing`` per order, ``result.pendulum_swing`` over
    the orders) is ``kappa = (R + r) / r`` times the closed-form relative angle
    ``theta_p - theta_hub`` of the 2x2 receptance, 1e-8 over a speed grid: one order
    (the peak is ``|phi|``), and orders 1 and 2 (the peak of the waveform ``Re(sum_k
    phi_k exp(i n_k t))``, found here by bounded minimisation from the best of 4,000
    samples of the closed form)."""
    p = PendulumAbsorber("P", "HUB", mass=2.0, radius=0.1, order=tuned, damping=0.01,
                         count=3)
    s = assemble(train(order=tuned, count=3))
    speeds = np.linspace(5.0, 320.0, 23)
    for orders in (np.array([2.0]), np.array([1.0, 2.0])):
        tq = np.zeros((speeds.size, orders.size, 2), complex)
        tq[:, :, 0] = 3.0
        r = harmonic_response(s, HarmonicLoad(speeds, orders, tq, s.stations),
                              method=method)
        hub, pend = closed_form(speeds, orders, p.absorber_inertia, p.speed_stiffness, 0.01)
        phi = p.swing_ratio * 3.0 * (pend - hub)
        assert p.swing_ratio == pytest.approx((0.1 + p.path_length) / p.path_length)
        assert r.pendulums == ("P",)
        assert np.max(np.abs(r.swing[:, :, 0] / phi - 1)) < 1e-8
        got = r.pendulum_swing["P"]
        if orders.size == 1:
            want = np.abs(phi[:, 0])
        else:
            want = np.array([_waveform_peak(ph, orders) for ph in phi])
        assert np.max(np.abs(got / want - 1)) < 1e-8


def _waveform_peak(phasors, orders):
    """``max |Re(sum_k X_k exp(i n_k t))|`` over one revolution: the best of 4,000
    samples, refined by bounded minimisation."""
    from scipy.optimize import minimize_scalar

    def neg(x):
        return -np.abs(np.real(phasors @ np.exp(1j * np.outer(orders, x))))

    t = np.linspace(0.0, 2 * np.pi, 4000, endpoint=False)
    j = int(np.argmin(neg(t)))
    best = minimize_scalar(lambda x: neg(np.array([x]))[0], bounds=(t[j] - 0.002,
                           t[j] + 0.002), method="bounded", options={"xatol": 1e-12})
    return -best.fun
