"""The exact centrifugal pendulum absorber in the time domain (method bdf).

References: the linear 2x2 forced response of the tuned absorber (the closed form pend12's
forced response is checked against to 1e-10 in
tests/verification/test_pendulum_absorber_reference.py), the energy balance, the
linearised order ``n = sqrt(R / r)`` and the exact large-swing period of a pendulum in a
centrifugal field (the complete elliptic integral).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipk

import torsion
from torsion.analysis.transient.simulate import simulate
from torsion.assembly.system import assemble
from torsion.errors import ModelError
from torsion.model.pendulum import PendulumAbsorber
from torsion.model.scenario import Scenario


class _Forcing:
    """A duck-typed forcing: ``fn(t, theta, omega)`` on the stations, a given start."""

    breakpoints = ()
    drive = None
    engagement = None

    def __init__(self, fn, theta0, omega0):
        self.fn, self.theta0, self.omega0 = fn, np.asarray(theta0, float), \
            np.asarray(omega0, float)

    def torque(self, t, theta, omega):
        return self.fn(t, theta, omega)

    def initial_state(self):
        return self.theta0.copy(), self.omega0.copy()


def _train(j_hub, pend, load=None):
    ins = [torsion.Inertia("HUB", j_hub)]
    shafts = []
    if load is not None:
        ins.append(torsion.Inertia("LOAD", load[0]))
        shafts.append(torsion.Shaft("K", "HUB", "LOAD", load[1], load[2]))
    return torsion.Train("t", ins, shafts, components=[pend])


def _fit(t, y, w):
    """Complex amplitude at ``w`` of ``y`` (least squares with a mean and a drift)."""
    A = np.c_[np.cos(w * t), -np.sin(w * t), np.ones_like(t), t]
    a = np.linalg.lstsq(A, y, rcond=None)[0]
    return a[0] + 1j * a[1]


def test_steady_state_matches_the_linear_forced_response():
    """Constant spin, small order-1.5 torque on the hub of an order-2 absorber: hub and
    pendulum amplitudes equal the tuned-absorber FRF.  The swing is ~0.01 rad and the
    hub's speed ripple ~1e-3 of the spin, so the nonlinear terms (O(phi^2), O(theta'/Omega))
    are ~1e-4 of the response: tolerance 1e-3."""
    p = PendulumAbsorber("P", "HUB", mass=1.0, radius=0.1, order=2.0, damping=0.05)
    J_h, Om, order, T0 = 0.05, 100.0, 1.5, 2.0
    tr = _train(J_h, p)
    ja, k = p.absorber_inertia, p.speed_stiffness * Om**2
    w = order * Om
    z = k + 1j * w * p.damping
    A = np.array([[-w * w * J_h + z, -z], [-z, -w * w * ja + z]])
    H, Bp = np.linalg.solve(A, [T0, 0.0])            # hub, pendulum station
    phi_amp = abs(Bp - H) * p.swing_ratio
    assert 5e-3 < phi_amp < 3e-2
    # start on the linear steady state (a pure rigid spin plus the forced motion)
    th0 = np.real([H, Bp])
    om0 = Om + np.real(1j * w * np.array([H, Bp]))
    f = _Forcing(lambda t, th, om: np.array([T0 * math.cos(w * t), 0.0]), th0, om0)
    sc = Scenario("s", duration=0.6, sample_rate=4000.0)
    r = simulate(tr, sc, forcing=f, rtol=1e-9, atol=1e-12)
    assert r.solver["method"] == "bdf"
    t = r.time_s
    keep = t > 0.2
    psi = r.angle_rad[:, 0] - Om * t
    beta = r.angle_rad[:, 1] - Om * t
    h = _fit(t[keep], psi[keep], w)
    b = _fit(t[keep], beta[keep], w)
    assert abs(h - H) / abs(H) < 1e-3
    assert abs((b - h) - (Bp - H)) / abs(Bp - H) < 1e-3
    assert r.solver_stats["pendulum_swing_rad"]["P"] == pytest.approx(phi_amp, rel=2e-2)


def _free_frequency(phi0, Om=100.0, duration=0.25):
    p = PendulumAbsorber("P", "HUB", mass=0.1, radius=0.1, order=2.0)
    J_h = 1e4 * p.absorber_inertia   # a heavy hub: the spin barely changes
    tr = _train(J_h, p)
    kappa = p.swing_ratio
    f = _Forcing(lambda t, th, om: np.zeros(2), [0.0, phi0 / kappa], [Om, Om])
    sc = Scenario("s", duration=duration, sample_rate=20000.0)
    r = simulate(tr, sc, forcing=f, rtol=1e-10, atol=1e-12)
    phi = kappa * (r.angle_rad[:, 1] - r.angle_rad[:, 0])
    t = r.time_s
    i = np.flatnonzero((phi[:-1] > 0) & (phi[1:] <= 0))   # downward zero crossings
    tc = t[i] + phi[i] / (phi[i] - phi[i + 1]) * (t[i + 1] - t[i])
    period = (tc[-1] - tc[0]) / (tc.size - 1)
    return 2 * math.pi / period, r


def test_free_swing_is_n_times_the_spin_and_softens_with_amplitude():
    """Small swing: n Omega (0.1 %; the hub is 1e4 absorbers heavy, a 5e-5 shift).  Large
    swing: a pendulum in the centrifugal field, ``phi'' + n^2 Omega^2 sin(phi) = 0``,
    whose frequency is ``n Omega pi / (2 K(sin(phi0/2)))`` (0.3 %: the hub's speed
    change and the sampled crossings)."""
    Om, n = 100.0, 2.0
    w_small, _ = _free_frequency(0.01, Om)
    assert w_small == pytest.approx(n * Om, rel=2e-4)   # measured 4.4e-5
    w_big, r = _free_frequency(1.0, Om)
    exact = n * Om * math.pi / (2 * ellipk(math.sin(0.5) ** 2))
    assert w_big < w_small
    assert w_big == pytest.approx(exact, rel=5e-4)      # measured 3e-5
    # no input, no damping: the exact kinetic energy is conserved; against the swing's
    # energy c Omega^2 (1 - cos(phi0)) ~ 1.1 J (measured 2.6e-7 J; the hub's 8e4 J of spin
    # at rtol 1e-10 bounds it by ~2e-5 J)
    p = PendulumAbsorber("P", "HUB", mass=0.1, radius=0.1, order=2.0)
    e_swing = p.mass * p.radius * p.path_length * Om**2 * (1 - math.cos(1.0))
    assert abs(r.energy["residual_j"]) < 1e-5 * e_swing


def test_run_up_through_the_resonance_is_physical_and_balances_energy():
    """An engine-like hub (mean torque and an order-2 torque on its own angle) behind a
    shaft to a load, with an order-2 absorber: a run-up through the train's resonance.
    The swing stays below 90 degrees (measured 0.45 rad), input = kinetic + strain +
    dissipated, and the absorber lowers the shaft's alternating torque."""
    p = PendulumAbsorber("P", "HUB", mass=0.5, radius=0.08, order=2.0, damping=0.02,
                         count=2)
    tr = _train(0.05, p, load=(0.2, 2.0e3, 0.5))
    # hub-load resonance ~ sqrt(k (1/0.06 + 1/0.2)) = 208 rad/s: order 2 near 104 rad/s
    st = assemble(tr).stations
    i_h, i_l = st.index("HUB"), st.index("LOAD")

    def torque(t, th, om):
        out = np.zeros(len(st))
        out[i_h] = 30.0 + 20.0 * math.cos(2.0 * th[i_h])
        out[i_l] = -0.02 * om[i_l]
        return out

    f = _Forcing(torque, np.zeros(len(st)), np.full(len(st), 60.0))
    sc = Scenario("s", duration=1.5, sample_rate=2000.0)
    r = simulate(tr, sc, forcing=f, rtol=1e-7, atol=1e-9)
    assert r.speed_rad_s[-1, i_h] > 150.0           # through the resonance
    swing = r.solver_stats["pendulum_swing_rad"]["P"]
    assert 0.0 < swing < math.pi / 2
    e = r.energy
    scale = max(abs(e["input_j"]), abs(e["kinetic_j"]))
    assert abs(e["residual_j"]) < 1e-5 * scale      # measured 1.1e-6
    # the absorber works: the shaft's alternating torque through the resonance is well
    # below that of the same train with the pendulums locked to the hub (measured 33
    # against 193 N*m)
    locked = torsion.Train("l", [torsion.Inertia("HUB", 0.05 + p.absorber_inertia),
                                 torsion.Inertia("LOAD", 0.2)],
                           [torsion.Shaft("K", "HUB", "LOAD", 2.0e3, 0.5)])
    st = assemble(locked).stations
    i_h, i_l = st.index("HUB"), st.index("LOAD")
    f = _Forcing(torque, np.zeros(2), np.full(2, 60.0))
    r0 = simulate(locked, sc, forcing=f, rtol=1e-7, atol=1e-9, method="bdf")

    def alternating(res):
        tq = res.torque_n_m[:, list(res.elements).index("K")]
        return np.max(np.abs(tq - np.convolve(tq, np.ones(200) / 200, "same"))[300:-300])

    assert alternating(r) < 0.3 * alternating(r0)


def test_linear_methods_refuse_and_auto_picks_bdf():
    p = PendulumAbsorber("P", "HUB", mass=1.0, radius=0.1, order=2.0)
    tr = _train(0.05, p)
    f = _Forcing(lambda t, th, om: np.zeros(2), [0.0, 0.0], [10.0, 10.0])
    sc = Scenario("s", duration=0.01, sample_rate=1000.0)
    for m in ("linear", "exact", "newmark"):
        with pytest.raises(ModelError, match=r"pendulum absorber 'P' swings "
                                             r"nonlinearly \(use 'bdf' or 'auto'\)"):
            simulate(tr, sc, forcing=f, method=m)
    assert simulate(tr, sc, forcing=f).solver["method"] == "bdf"


def test_a_bare_speed_stiffness_shaft_is_refused():
    tr = torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 0.1)],
                       [torsion.Shaft("K", "A", "B", 0.0, speed_stiffness=0.5)])
    f = _Forcing(lambda t, th, om: np.zeros(2), [0.0, 0.0], [10.0, 10.0])
    with pytest.raises(ModelError, match=r"'K' has a speed_stiffness but is not the "
                                         r"spring of a \[\[pendulum_absorber\]\]"):
        simulate(tr, Scenario("s", duration=0.01, sample_rate=1000.0), forcing=f)


def test_rigid_arm_large_swing_against_the_two_dof_lagrangian():
    """A rigid-arm pendulum (pendulum_inertia) with a bifilar own_inertia, swung 0.8 rad
    on a free hub with a torque and damping: the hub angle and the swing follow the
    2-dof Lagrangian in (psi, phi) written from the kinetic energy, integrated with
    DOP853 at rtol 1e-12 (agreement 1e-6 rad: both integrators' tolerances)."""
    from scipy.integrate import solve_ivp

    p = PendulumAbsorber("P", "HUB", mass=0.3, radius=0.09, order=1.8, damping=0.003,
                         count=3, pendulum_inertia=4e-5, own_inertia=1e-5)
    J_h, Om = 0.02, 80.0
    tr = _train(J_h, p)
    N, m, R, r_ = p.count, p.mass, p.radius, p.path_length
    d = m * r_ * r_ + p.pendulum_inertia
    kappa = p.swing_ratio
    cphi = p.damping / kappa**2
    Jh = J_h + N * p.own_inertia

    def torque(t):
        return 0.5 * math.sin(150.0 * t)

    def rhs(t, y):
        phi, dpsi, dphi = y[1], y[2], y[3]
        c, s_ = math.cos(phi), math.sin(phi)
        M = np.array([[Jh + N * (m * R * R + d + 2 * m * R * r_ * c), N * (d + m * R * r_ * c)],
                      [N * (d + m * R * r_ * c), N * d]])
        # d/dt(M) q' - dT/dq: dM/dphi = -N m R r sin(phi) [[2, 1], [1, 0]]
        e = N * m * R * r_ * s_
        gyro = np.array([-e * (2 * dpsi + dphi) * dphi,
                         -e * dphi * dpsi + 0.5 * e * (2 * dpsi * dpsi + 2 * dpsi * dphi)])
        Q = np.array([torque(t), -cphi * dphi])
        a = np.linalg.solve(M, Q - gyro)
        return [dpsi, dphi, a[0], a[1]]

    phi0 = 0.8
    st = assemble(tr).stations
    i_h, i_p = st.index("HUB"), st.index("P.pendulum")
    th0 = np.zeros(2)
    th0[i_p] = phi0 / kappa
    f = _Forcing(lambda t, th, om: np.where(np.arange(2) == i_h, torque(t), 0.0), th0,
                 [Om, Om])
    sc = Scenario("s", duration=0.2, sample_rate=2000.0)
    res = simulate(tr, sc, forcing=f, rtol=1e-10, atol=1e-12)
    ref = solve_ivp(rhs, (0, 0.2), [0.0, phi0, Om, Om * 0], method="DOP853", rtol=1e-12,
                    atol=1e-13, t_eval=res.time_s)
    psi = res.angle_rad[:, i_h]
    phi = kappa * (res.angle_rad[:, i_p] - psi)
    assert np.max(np.abs(psi - ref.y[0])) < 1e-6
    assert np.max(np.abs(phi - ref.y[1])) < 1e-6
    # input = kinetic + dissipated: 1e-5 of the input (0.5 J; the ~100 J of spin at rtol
    # 1e-10 gives ~1e-6 J)
    e = res.energy
    assert abs(e["residual_j"]) < 1e-5 * abs(e["input_j"])


@pytest.mark.parametrize(("dense", "method"), [(True, "bdf"), (False, "bdf"),
                                               (True, "cvode")])
def test_driven_hub_ramp_against_the_pendulum_equation(dense, method, monkeypatch):
    """The hub on a kinematic drive ramping 50 -> 150 rad/s: the swing obeys the exact
    one-dof equation ``N d phi'' = -N (d + m R r cos(phi)) u' - N m R r u^2 sin(phi)
    - (c / kappa^2) phi'`` (rigid arm, DOP853 at rtol 1e-12; agreement 1e-6 rad), and the
    drive's work balances (input = kinetic + dissipated).  ``dense=False`` runs the
    sparse Jacobian path; ``cvode`` the same equations through SUNDIALS."""
    from scipy.integrate import solve_ivp

    import torsion.analysis.transient.simulate as simmod
    from torsion.analysis.transient.drive import DriveProfile

    if method == "cvode":
        pytest.importorskip("sksundae")
    if not dense:
        monkeypatch.setattr(simmod, "DENSE_MAX", 0)
    p = PendulumAbsorber("P", "HUB", mass=0.2, radius=0.1, order=2.2, damping=0.004,
                         count=2, pendulum_inertia=2e-5)
    tr = _train(0.03, p)
    N, m, R, r_ = p.count, p.mass, p.radius, p.path_length
    d = m * r_ * r_ + p.pendulum_inertia
    kappa = p.swing_ratio
    cphi = p.damping / kappa**2
    w0, w1, dur = 50.0, 150.0, 0.3
    alpha = (w1 - w0) / dur
    st = assemble(tr).stations
    i_h, i_p = st.index("HUB"), st.index("P.pendulum")
    phi0 = 0.5
    th0 = np.zeros(2)
    th0[i_p] = phi0 / kappa
    f = _Forcing(lambda t, th, om: np.zeros(2), th0, [w0, w0])
    f.drive = DriveProfile(i_h, np.array([0.0, dur]), np.array([w0, w1]))
    res = simulate(tr, Scenario("s", duration=dur, sample_rate=2000.0), forcing=f,
                   rtol=1e-10, atol=1e-12, method=method)

    def rhs(t, y):
        phi, dphi = y
        u = w0 + alpha * t
        a = (-N * (d + m * R * r_ * math.cos(phi)) * alpha
             - N * m * R * r_ * u * u * math.sin(phi) - cphi * dphi) / (N * d)
        return [dphi, a]

    ref = solve_ivp(rhs, (0, dur), [phi0, 0.0], method="DOP853", rtol=1e-12, atol=1e-13,
                    t_eval=res.time_s)
    phi = kappa * (res.angle_rad[:, i_p] - res.angle_rad[:, i_h])
    assert np.max(np.abs(res.speed_rad_s[:, i_h] - (w0 + alpha * res.time_s))) < 1e-9
    assert np.max(np.abs(phi - ref.y[0])) < 1e-6
    e = res.energy
    assert abs(e["residual_j"]) < 1e-6 * abs(e["input_j"])


MODEL = """
[model]
name = "engine with a CPVA"
format_version = 1

[[inertia]]
name = "HUB"
inertia = 0.05

[[inertia]]
name = "LOAD"
inertia = 0.2

[[shaft]]
name = "K"
from = "HUB"
to = "LOAD"
stiffness = 2000.0
damping = 0.5

[[pendulum_absorber]]
name = "CPVA"
attach = "HUB"
mass = "0.5 kg"
radius = "80 mm"
order = 2.0
count = 2
damping = 0.02

[operating]
sweep = ["300 rpm", "3000 rpm"]

[[excitation]]
type = "harmonic"
at = "HUB"
order = 2
amplitude = "20 N*m"

[[scenario]]
name = "run-up"
duration = 0.2
sample_rate = "2 kHz"
drive = { at = "LOAD", time = [0, 0.2], speed = ["600 rpm", "2000 rpm"] }
"""


def test_cli_simulate_prints_the_largest_swing(tmp_path, capsys):
    """``torsion simulate`` of a model file with a [[pendulum_absorber]] (a driven run-up
    of the load): the run goes through bdf and names the absorber's largest swing."""
    from torsion.cli import main

    path = tmp_path / "m.toml"
    path.write_text(MODEL)
    assert main(["simulate", str(path), "--scenario", "run-up"]) == 0
    out = capsys.readouterr().out
    assert "solver bdf" in out
    assert "pendulum absorbers, largest swing: CPVA " in out


def test_a_hub_behind_a_gear_swings_at_the_order_of_its_own_speed():
    """A 3:1 rigid gear: the hub B turns at a third of A; the swing's frequency is
    n x (B's speed) (measured 6e-6 off; tolerance 1e-4: the finite hub inertia)."""
    p = PendulumAbsorber("P", "B", mass=0.1, radius=0.1, order=2.0)
    tr = torsion.Train("g", [torsion.Inertia("A", 1e3), torsion.Inertia("B", 1e2)], [],
                       [torsion.Gear("G", "A", "B", 3.0)], components=[p])
    st = assemble(tr).stations
    i_a, i_b, i_p = st.index("A"), st.index("B"), st.index("P.pendulum")
    Om = 300.0
    th0, om0 = np.zeros(3), np.full(3, Om / 3)
    th0[i_p] = 0.01 / p.swing_ratio
    om0[i_a] = Om
    f = _Forcing(lambda t, th, om: np.zeros(3), th0, om0)
    r = simulate(tr, Scenario("s", duration=0.3, sample_rate=20000.0), forcing=f,
                 rtol=1e-10, atol=1e-12)
    phi = p.swing_ratio * (r.angle_rad[:, i_p] - r.angle_rad[:, i_b])
    t = r.time_s
    i = np.flatnonzero((phi[:-1] > 0) & (phi[1:] <= 0))
    tc = t[i] + phi[i] / (phi[i] - phi[i + 1]) * (t[i + 1] - t[i])
    w = 2 * math.pi * (tc.size - 1) / (tc[-1] - tc[0])
    assert w == pytest.approx(2.0 * Om / 3, rel=1e-4)
