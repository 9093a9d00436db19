"""Coupled flexural-torsional transients of a rotor (issue 14): closed forms.

The Jeffcott rotor of ``rotor_coupled_models.JEFFCOTT``: a 10 kg disk at the middle of a
1 m shaft (d = 20 mm, density 1 kg/m^3: the shaft's mass is 1.6e-5 of the disk's) on
two stiff bearings, a viscous damper c at the disk, static unbalance e, driven
kinematically at one end through the shaft's torsional flexibility (Rayleigh damping
beta K damps the torsional mode).  By symmetry the disk does not tilt in the bouncing
mode, so its gyroscopic moment is not excited; the end nodes' transverse inertia is
1e-6 kg m^2 (their tilt adds 2 x 1e-6 x 9 kg of effective mass, 2e-6 of the disk's).
The stiffness k is the static stiffness at the disk (the finite elements are exact in
statics), the closed forms

    R = e r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2),  T_drive = c Omega R^2

the steady whirl radius and the drive torque that feeds the damper.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

from torsion.io.model_file import loads
from torsion.rotor.coupled import build_coupled
from torsion.rotor.coupled_sim import simulate_coupled

sys.path.insert(0, str(Path(__file__).parent))
from rotor_coupled_models import jeffcott, seed004  # noqa: E402

E, C, MASS = 1e-4, 178.0, 10.0


def _k_zeta():
    cm = build_coupled(loads(jeffcott()))
    i = 4 * cm.lat.station_nodes["D"]
    k = 1.0 / np.linalg.inv(cm.K_lat)[i, i]
    return k, np.sqrt(k / MASS), C / (2 * np.sqrt(k * MASS))


@pytest.mark.parametrize("ratio", [0.7, 1.0, 1.4])
def test_jeffcott_steady_orbit_and_drive_torque(ratio):
    """Orbit radius within 0.5 % and drive torque within 1 % (the issue's tolerances;
    measured ~6e-5 and ~1e-7: the transient has decayed to e^-11 by the last 0.2 s)."""
    k, wn, zeta = _k_zeta()
    w = ratio * wn
    r = simulate_coupled(loads(jeffcott(w=w, T=2.0)), "steady")
    lat = r.lateral
    j = lat.stations.index("D")
    rad = lat.radius_m[-200:, j]
    closed = E * ratio**2 / np.sqrt((1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2)
    assert abs(rad.mean() / closed - 1) < 5e-3
    assert np.ptp(rad) < 1e-3 * rad.mean()  # steady and circular
    torque = lat.drive_torque_n_m[-200:].mean()
    assert abs(torque / (C * w * closed**2) - 1) < 1e-2
    # the mass centre is at e from the geometric centre
    mc = lat.mass_centre_radius_m["D"][-200:]
    assert np.all(np.abs(mc - rad) <= E * (1 + 1e-9))
    e = r.energy
    assert abs(e["residual_j"]) < 1e-5 * e["input_j"]


def _swept_jeffcott(k, t_end):
    """Reference: the two-degree-of-freedom Jeffcott rotor at the prescribed speed of
    the run-up (no torsional flexibility), by DOP853 at rtol 1e-10: the largest radius
    and the speed where it occurs."""
    from scipy.integrate import solve_ivp

    def ang(t):
        if t < 1:
            return 30 * t * t, 60 * t, 60.0
        return 30 + 60 * (t - 1) + 5 * (t - 1) ** 2, 60 + 10 * (t - 1), 10.0

    def f(t, y):
        ph, w, a = ang(t)
        fx = MASS * E * (w * w * np.cos(ph) + a * np.sin(ph))
        fy = MASS * E * (w * w * np.sin(ph) - a * np.cos(ph))
        return [y[2], y[3], (fx - C * y[2] - k * y[0]) / MASS,
                (fy - C * y[3] - k * y[1]) / MASS]

    t = np.arange(0, t_end + 5e-4, 1e-3)
    s = solve_ivp(f, (0, t_end), [0, 0, 0, 0], t_eval=t, rtol=1e-10, atol=1e-13,
                  method="DOP853")
    R = np.hypot(s.y[0], s.y[1])
    i = int(np.argmax(R))
    return R[i], ang(t[i])[1]


def test_slow_run_up_peaks_at_the_critical_speed():
    """A run-up at alpha = 10 rad/s^2 through wn = 88.9 rad/s (zeta = 0.1).  The swept
    peak lags the steady peak ``wn / sqrt(1 - 2 zeta^2)`` by the speed gained in about
    two decay times ``1 / (zeta wn)`` (measured 2.2 rad/s = 1.9 alpha / (zeta wn)): it
    must lie within 3 alpha / (zeta wn) above it.  Against the rigid-speed Jeffcott
    sweep (an independent 4-state ODE), the peak speed agrees within 0.3 rad/s and the
    radius within 0.5 % (the torsional flexibility is the difference; measured 5e-4)."""
    k, wn, zeta = _k_zeta()
    r = simulate_coupled(loads(jeffcott(T=7.0, w0=60.0, w1=120.0)), "runup")
    crit = {c["station"]: c for c in r.lateral.criticals}
    alpha = 10.0
    peak_w = wn / np.sqrt(1 - 2 * zeta**2)
    lag = crit["D"]["speed_rad_s"] - peak_w
    assert 0 < lag < 3 * alpha / (zeta * wn)
    ref_r, ref_w = _swept_jeffcott(k, 7.0)
    assert abs(crit["D"]["speed_rad_s"] - ref_w) < 0.3
    assert abs(crit["D"]["radius_m"] / ref_r - 1) < 5e-3


def test_torsional_frequencies_equal_the_torsion_only_model():
    """Zero unbalance and skew: the coupled system linearised about uniform rotation
    has the eigenvalues of the torsion-only train (M, C, K of torsional_parts with the
    damper rings), within 1e-8, and torsion does not couple to the lateral motion."""
    import scipy.linalg

    from torsion import assemble
    from torsion.analysis.transient.forcing import build_forcing
    from torsion.rotor.coupled_sim import _Run

    text = "\n".join(line for line in seed004(k3=0.0).splitlines()
                     if not line.startswith(("unbalance", "skew")))
    model = loads(text)
    cm = build_coupled(model)
    sc = model.scenario("free")
    run = _Run(cm, build_forcing(model, cm.system, sc), sc.duration)
    J = run.jac(0.0, run.y0()).toarray()
    nl, nt = cm.nl, cm.nt
    n2 = 2 * (nl + nt)
    lat = np.r_[np.arange(nl), nl + nt + np.arange(nl)]
    tor = np.r_[nl + np.arange(nt), 2 * nl + nt + np.arange(nt)]
    assert np.max(np.abs(J[np.ix_(tor, lat)])) == 0.0
    assert np.max(np.abs(J[np.ix_(lat, tor)])) == 0.0
    # the off-diagonal blocks are exactly zero, so the spectrum of J is the union of
    # its lateral and torsional blocks' spectra (the lateral block's 1e7 eigenvalues
    # would cost a QR of the whole matrix digits)
    lam = scipy.linalg.eigvals(J[np.ix_(tor, tor)])
    assert J.shape[0] == n2 + 2
    s = assemble(model.train, damping=model.damping)
    M, Cm, K = (x.toarray() for x in (s.M, s.C, s.K))
    Z, eye = np.zeros_like(M), np.eye(len(M))
    ref = scipy.linalg.eigvals(np.block([[Z, eye], [-np.linalg.solve(M, K),
                                                    -np.linalg.solve(M, Cm)]]))
    ref = ref[np.abs(ref) > 1e-2]  # the rigid modes: a defective 0, split by rounding
    assert ref.size >= 4
    for x in ref:
        assert np.min(np.abs(lam - x)) < 1e-8 * abs(x)


def test_energy_balance_of_a_start_up():
    """Seed 004's machine with cubic shaft, ring stiffness and damping: the energy
    residual (input - kinetic - strain - dissipated) is below 1e-6 of the input."""
    r = simulate_coupled(loads(seed004()), "start")
    e = r.energy
    assert e["input_j"] > 100
    assert abs(e["residual_j"]) < 1e-6 * e["input_j"]
    lat = r.lateral
    assert set(lat.mass_centre_radius_m) == {"TVD", "R1", "R2", "MOTOR"}
    assert [c["station"] for c in lat.criticals] == ["TVD", "R1", "R2", "MOTOR"]
    assert set(lat.torsional_velocity_range_rad_s) == {"TVD", "BB.ring1", "BB.ring2",
                                                       "R1", "R2"}


def test_skew_drives_a_forward_conical_whirl():
    """Skew gamma on the mid-span disk (no unbalance), tilt stiffness k_t at the disk
    (static, from the elements), angular damping b: the rotating moment
    ``D Omega^2``, ``D = (J_p - J_t) gamma``, whirls the disk's axis forward, of steady
    tilt ``D Omega^2 / sqrt((k_t + (J_p - J_t) Omega^2)^2 + (b Omega)^2)`` (gyroscopic
    stiffening of a forward whirl; a backward sense would give ``k_t - (J_t + J_p)
    Omega^2``: 19 % off here).  Within 0.5 % (measured 1.1e-5).  The disk barely
    translates: only the
    drive end's gyroscopic inertia (1e-4 kg m^2, none at the other end) breaks the
    symmetry (measured 3e-8 m, 1.3e-4 of the tilt times the half span)."""
    text = jeffcott(e=0.0, w=100.0, T=2.5).replace(
        'transverse_inertia = "0.1 kg*m^2"',
        'transverse_inertia = "0.1 kg*m^2"\nskew = ["0.01 rad", "0.3 rad"]').replace(
        'damping = "178.0 N*s/m"', 'damping = "178.0 N*s/m"\nangular_damping = [2.0, 2.0]')
    model = loads(text)
    cm = build_coupled(model)
    i = 4 * cm.lat.station_nodes["D"]
    kt = 1.0 / np.linalg.inv(cm.K_lat)[i + 2, i + 2]
    r = simulate_coupled(model, "steady")
    j = r.lateral.stations.index("D")
    tilt = r.lateral.tilt_rad[-200:, j]
    Jp, Jt, w, b = 0.2, 0.1, 100.0, 2.0
    D = (Jp - Jt) * 0.01
    closed = D * w**2 / np.hypot(kt + (Jp - Jt) * w**2, b * w)
    assert abs(tilt.mean() / closed - 1) < 5e-3
    assert np.max(r.lateral.radius_m[:, j]) < 1e-3 * closed * 0.5


def test_unbalance_phase_matches_the_steady_response():
    """The Jeffcott rotor at 0.8 wn with its unbalance at ``unbalance_phase = 1.1 rad``:
    the orbit seen from the disk's own angle, ``(x + i y) e^{-i theta_D}``, is the
    steady response's forward amplitude ``P`` (unbalance_response of the same rotor):
    radius within 0.5 % (the test above's tolerance) and its angle within 1e-3 rad
    (measured 5.6e-7 and 2.6e-6 rad); the same run at phase 0 is 1.1 rad behind."""
    from torsion.rotor.unbalance import unbalance_response

    _, wn, _ = _k_zeta()
    w, p = 0.8 * wn, 1.1
    text = jeffcott(w=w, T=2.0).replace('"10 kg"]', f'"10 kg"]\nunbalance_phase = "{p} rad"')
    model = loads(text)
    assert model.rotor.disks[1].unbalance_phase == p
    ref = unbalance_response(model.rotor, [w], critical_speeds=False)
    i = ref.station("D")
    P = (ref.x[i, 0] + 1j * ref.y[i, 0]) / 2
    mc = []
    for phase, text_p in ((p, text), (0.0, jeffcott(w=w, T=2.0))):
        r = simulate_coupled(loads(text_p), "steady")
        lat = r.lateral
        j = lat.stations.index("D")
        th = r.angle_rad[-200:, list(r.stations).index("D")]
        z = (lat.x_m[-200:, j] + 1j * lat.y_m[-200:, j]) * np.exp(-1j * th)
        assert abs(np.abs(z).mean() / abs(P) - 1) < 5e-3
        lag = np.angle(z * np.exp(1j * (p - phase)) / P)
        assert np.max(np.abs(lag)) < 1e-3
        mc.append(lat.mass_centre_radius_m["D"][-200:].mean())
    # the mass centre turns with the unbalance: the same distance from the axis
    # |P + e e^{ip}| (phase 0 in its own frame) in both runs
    closed = abs(P + E * np.exp(1j * p))
    assert mc == pytest.approx([closed, closed], rel=5e-3)


def test_progressive_shaft_whirl():
    """``cubic_stiffness`` k3 on both beams: each adds ``k3 |d|^2 d`` on its end
    stations' relative deflection, here the disk's (the bearings are stiff), so a
    circular whirl of radius R feels ``k + 2 k3 R^2`` and solves exactly
    ``R^2 ((k + 2 k3 R^2 - m Omega^2)^2 + (c Omega)^2) = (m e Omega^2)^2`` (unique
    below resonance).  k3 stiffens by 35 % at that radius; within 0.5 % (measured
    2.7e-5)."""
    from scipy.optimize import brentq

    k, wn, zeta = _k_zeta()
    w = 0.8 * wn
    k3 = 2e11
    text = jeffcott(w=w, T=2.0, e=3e-4).replace('elements = 1',
                                                f'elements = 1\ncubic_stiffness = {k3}')
    r = simulate_coupled(loads(text), "steady")
    j = r.lateral.stations.index("D")
    rad = r.lateral.radius_m[-200:, j].mean()

    def g(R):
        return R * np.hypot(k + 2 * k3 * R**2 - MASS * w**2, C * w) - MASS * 3e-4 * w**2

    ref = brentq(g, 1e-9, 1e-2, xtol=1e-15)
    assert 2 * k3 * ref**2 > 0.1 * k  # the cubic term matters
    linear = 3e-4 * 0.64 / np.hypot(1 - 0.64, 2 * zeta * 0.8)
    assert abs(ref / linear - 1) > 0.05
    assert abs(rad / ref - 1) < 5e-3


def test_damper_rings_move_with_their_hub():
    """Seed 004 eq. 2: the rings' masses and transverse inertias add to the hub disk's
    lateral mass and tilt inertia; each ring's polar inertia enters the gyroscopic
    matrix at the hub's node, per rad/s of the ring's own speed."""
    cm = build_coupled(loads(seed004()))
    text = seed004()
    plain = text[:text.index("[[broadband_damper]]")] + text[text.index("[[scenario]]"):]
    cm0 = build_coupled(loads(plain))
    i = 4 * cm.lat.station_nodes["TVD"]
    dM = cm.M0[:cm.nl, :cm.nl] - cm0.M0[:cm0.nl, :cm0.nl]
    assert np.allclose(np.diag(dM)[i:i + 4], [0.9, 0.9, 0.00206, 0.00206], rtol=1e-12)
    dM[np.arange(i, i + 4), np.arange(i, i + 4)] = 0
    assert np.max(np.abs(dM)) == 0.0
    for n, jp in (("BB.ring1", 0.0034), ("BB.ring2", 0.0008)):
        G = cm.G[cm.stations.index(n)]
        assert G[i + 2, i + 3] == pytest.approx(jp, rel=1e-12)
        assert G[i + 3, i + 2] == pytest.approx(-jp, rel=1e-12)
        assert np.count_nonzero(G) == 2


@pytest.mark.parametrize("scenario", ["start", "free"])
def test_compiled_right_hand_side_equals_the_numpy_one(scenario):
    """The numba kernel (rotor/_coupled_kernel.py) does the numpy path's operations:
    the state derivatives and the drive's reaction agree to rounding at a random
    state of seed 004's machine (unbalance, skew, cubic shaft and ring laws)."""
    from torsion.analysis.transient.forcing import build_forcing
    from torsion.rotor import _coupled_kernel
    from torsion.rotor.coupled_sim import _Run

    if not _coupled_kernel.AVAILABLE:
        pytest.skip("numba is switched off")
    model = loads(seed004())
    cm = build_coupled(model)
    sc = model.scenario(scenario)
    run = _Run(cm, build_forcing(model, cm.system, sc), sc.duration)
    y = run.y0() + np.random.default_rng(1).normal(size=run.n_y) * 1e-3
    a, b = run.fun(0.013, y), run.fun_python(0.013, y)
    assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(b))
    assert run.reaction(0.013, y) == pytest.approx(run.evaluate(0.013, y)[1], rel=1e-13)


def test_a_hub_inertia_on_a_disk_without_polar_inertia():
    """The hub's polar inertia as the damper's ``hub_inertia`` on a disk without one
    gives the same coupled model as the disk's own ``polar_inertia``."""
    text = seed004().replace('polar_inertia = "0.0017 kg*m^2"', "polar_inertia = 0")
    a = build_coupled(loads(text.replace("hub_inertia = 0.0", "hub_inertia = 0.0017")))
    b = build_coupled(loads(seed004()))
    assert a.stations == b.stations
    for x, y in ((a.M0, b.M0), (a.G, b.G), (a.K_t, b.K_t), (a.C_t, b.C_t)):
        assert np.array_equal(x, y)
