"""Forced response against closed forms (seed 001 Eqs. 12-14, SDOF receptance).

Seed 001 Eq. (12), as corrected in the seeds' ERRATA: two inertias J1, J2 joined by a
spring K with viscous damper c, torque T e^{jwt} on J1.  The dynamic-stiffness matrix
is [[K - J1 w^2 + jcw, -(K + jcw)], [-(K + jcw), K - J2 w^2 + jcw]], so by Cramer's rule

    theta_2 / T = (K + jcw) / [(K - J1 w^2 + jcw)(K - J2 w^2 + jcw) - (K + jcw)^2]
    theta_1 / T = (K - J2 w^2 + jcw) / [same denominator]

(the printed last term (K + jcw^2) is dimensionally wrong).  Eq. (14): a free inertia
J0 has theta / T = -1 / (J0 w^2) (the printed trailing "sin wt" is spurious).

Tolerance: 1e-12 relative -- both sides are a handful of double-precision operations;
near the anti-resonance the closed form itself loses digits, so points where
|numerator| is tiny relative to its terms are still within 1e-11 (checked).
"""

import numpy as np
import pytest

import torsion
from torsion import Inertia, Shaft, Train
from torsion.analysis.forced import frequency_response

W = np.linspace(1.0, 400.0, 1201)


@pytest.mark.parametrize("method", ["direct", "modal"])
@pytest.mark.parametrize("c", [0.0, 3.0, 60.0])
def test_two_dof_receptance_eq12_corrected(method, c):
    J1, J2, K = 0.35, 0.12, 4.0e3
    tr = Train("dmf", [Inertia("J1", J1), Inertia("J2", J2)],
               [Shaft("spring", "J1", "J2", K, damping=c)])
    s = torsion.assemble(tr)
    w = W[np.abs(W - np.sqrt(K * (J1 + J2) / (J1 * J2))) > 0.05] if c == 0 else W
    r = frequency_response(s, w, "J1", method=method)
    kc = K + 1j * c * w
    den = (K - J1 * w**2 + 1j * c * w) * (K - J2 * w**2 + 1j * c * w) - kc**2
    np.testing.assert_allclose(r.angle[:, 0, 1], kc / den, rtol=1e-11)
    np.testing.assert_allclose(r.angle[:, 0, 0], (K - J2 * w**2 + 1j * c * w) / den,
                               rtol=1e-11)
    # the spring torque is K + jcw times the twist
    np.testing.assert_allclose(r.torque[:, 0, 0], kc * (r.angle[:, 0, 0] - r.angle[:, 0, 1]),
                               rtol=1e-12)


def test_single_free_inertia_eq14():
    """Seed 001 Eq. (14): theta/T = -1/(J0 w^2) for a free flywheel; at w = 0 the
    response of a free body is unbounded and reported as NaN."""
    J0 = 0.9
    s = torsion.assemble(Train("smf", [Inertia("J0", J0)]))
    r = frequency_response(s, np.concatenate([[0.0], W]), "J0")
    assert np.isnan(r.angle[0, 0, 0])
    np.testing.assert_allclose(r.angle[1:, 0, 0], -1.0 / (J0 * W**2), rtol=1e-14)


def test_rigid_gear_pair_is_referred_inertia():
    """Two inertias on a rigid mesh act as one: J_A + J_B / ratio^2 on A's shaft, and
    B turns 1/ratio times as far (ratio = speed A / speed B)."""
    ratio = 0.5
    tr = Train("gp", [Inertia("A", 0.45), Inertia("B", 1.8)],
               gears=[torsion.Gear("g", "A", "B", ratio)])
    r = frequency_response(torsion.assemble(tr), W, "A")
    j_eff = 0.45 + 1.8 / ratio**2
    np.testing.assert_allclose(r.angle[:, 0, 0], -1.0 / (j_eff * W**2), rtol=1e-13)
    np.testing.assert_allclose(r.angle[:, 0, 1], r.angle[:, 0, 0] / ratio, rtol=1e-13)
    # mesh torque from the equilibrium of B: T = J_B theta_B'' / ratio (from side)
    np.testing.assert_allclose(r.gear_torque[:, 0, 0],
                               -1.8 * W**2 * r.angle[:, 0, 1] / ratio, rtol=1e-12)


@pytest.mark.parametrize("zeta", [0.0, 0.01, 0.3])
def test_sdof_receptance(zeta):
    J, k = 2.0, 8.0e4
    c = 2 * zeta * np.sqrt(k * J)
    tr = Train("sdof", [Inertia("J", J)], [Shaft("k", "J", "ground", k, damping=c)])
    s = torsion.assemble(tr)
    w = W[np.abs(W - 200.0) > 1e-6]
    r = frequency_response(s, w, "J", amplitude=5.0 - 2.0j)
    np.testing.assert_allclose(r.angle[:, 0, 0], (5.0 - 2.0j) / (k - J * w**2 + 1j * c * w),
                               rtol=1e-12)


def test_hysteretic_law_is_complex_stiffness():
    """A loss factor at the excitation frequency is the complex stiffness k(1 + i eta);
    the dynamic magnifier M = 1/eta and psi = 2 pi eta give the same response."""
    from torsion.assembly.damping import DampingLaw

    J, k, eta = 1.5, 6.0e4, 0.08
    out = []
    for law in (DampingLaw("loss_factor", eta), DampingLaw("dynamic_magnifier", 1 / eta),
                DampingLaw("relative_damping", 2 * np.pi * eta)):
        tr = Train("h", [Inertia("J", J)], [Shaft("k", "J", "ground", k, damping_law=law)])
        out.append(frequency_response(torsion.assemble(tr), W, "J").angle[:, 0, 0])
    ref = 1.0 / (k * (1 + 1j * eta) - J * W**2)
    for a in out:
        np.testing.assert_allclose(a, ref, rtol=1e-12)


def test_fixed_reference_frequency_law_is_viscous():
    """With a reference frequency the law becomes c = eta k / w_ref (viscous)."""
    from torsion.assembly.damping import DampingLaw

    J, k, eta, wref = 1.5, 6.0e4, 0.08, 150.0
    law = DampingLaw("dynamic_magnifier", 1 / eta, frequency=wref)
    m = torsion.loads(f"""
[[inertia]]
name = "J"
inertia = {J}
[[shaft]]
name = "k"
from = "J"
to = "ground"
stiffness = {k}
dynamic_magnifier = {1 / eta}
damping_frequency = "{wref} rad/s"
""")
    sh = m.train.shafts[0]
    assert sh.damping_law == law
    assert sh.damping == pytest.approx(eta * k / wref, rel=1e-15)
    r = frequency_response(torsion.assemble(m.train), W, "J")
    np.testing.assert_allclose(r.angle[:, 0, 0], 1 / (k - J * W**2 + 1j * W * eta * k / wref),
                               rtol=1e-12)


def test_maxwell_element_equals_spring_dashpot_with_massless_node():
    """A Maxwell element (k_m in series with c_m) in parallel with a shaft equals the
    same train built from parts: a massless node between the spring k_m and a pure
    dashpot c_m.  Two independent paths: the closed-form z_m(w) against the assembled
    massless station."""
    from torsion.assembly.damping import MaxwellElement

    J, k, km, cm = 1.2, 5.0e4, 3.0e4, 40.0
    a = Train("mx", [Inertia("J", J)],
              [Shaft("s", "J", "ground", k, damping=2.0,
                     dynamic_table=MaxwellElement(km, cm))])
    b = Train("parts", [Inertia("J", J), Inertia("node", 0.0)],
              [Shaft("s", "J", "ground", k, damping=2.0), Shaft("km", "J", "node", km),
               Shaft("cm", "node", "ground", 0.0, damping=cm)])
    ra = frequency_response(torsion.assemble(a), W, "J")
    rb = frequency_response(torsion.assemble(b), W, "J")
    np.testing.assert_allclose(ra.angle[:, 0, 0], rb.angle[:, 0, 0], rtol=1e-12)
    # the Maxwell dashpot's heat is the heat of the separate dashpot
    np.testing.assert_allclose(ra.heat[:, 0, 0], rb.heat[:, 0, 0] + rb.heat[:, 0, 2],
                               rtol=1e-10)
    m = torsion.loads("""
[[inertia]]
name = "J"
inertia = 1.2
[[shaft]]
name = "s"
from = "J"
to = "ground"
stiffness = 5e4
damping = 2.0
maxwell_stiffness = "3e4 N*m/rad"
maxwell_damping = "40 N*m*s/rad"
""")
    assert m.train.shafts[0] == a.shafts[0]
    assert torsion.loads(torsion.dumps(m)) == m


@pytest.mark.parametrize("method", ["direct", "modal"])
def test_propeller_damping_follows_the_speed(method):
    """Speed-dependent propeller damping c(n) = p Q_r/n_r (n/n_r)^(p-1) at the station's
    own speed: a propeller behind a 4:1 reduction gear (it turns at a quarter of the
    reference speed), excited at order 3 of the reference speed, equals the closed form
    of the referred two-inertia system with that speed's damping."""
    from torsion.analysis.forced import harmonic_response
    from torsion.assembly.damping import PropellerDamping
    from torsion.excitation.base import HarmonicLoad

    Je, Jg, Jp, k, ratio = 2.0, 0.5, 40.0, 2.0e5, 4.0
    law = PropellerDamping(5.0e4, 12.0, 2.0)
    tr = Train("ship", [Inertia("E", Je), Inertia("G", Jg), Inertia("P", Jp, damping_law=law)],
               [Shaft("line", "G", "P", k)], [torsion.Gear("red", "E", "G", ratio)])
    s = torsion.assemble(tr)
    speeds = np.linspace(5.0, 90.0, 200)
    F = np.zeros((speeds.size, 1, 3), complex)
    F[:, 0, 0] = 300.0
    r = harmonic_response(s, HarmonicLoad(speeds, np.array([3.0]), F, s.stations),
                          method=method)
    w = 3.0 * speeds
    c = law.coefficient(speeds / ratio)
    # coordinates: engine angle q (gear group, G turns q / ratio) and propeller angle P
    a11 = -(Je + Jg / ratio**2) * w**2 + k / ratio**2
    a12 = -k / ratio
    a22 = k - Jp * w**2 + 1j * w * c
    det = a11 * a22 - a12**2
    np.testing.assert_allclose(r.angle[:, 0, 0], 300.0 * a22 / det, rtol=1e-10)
    np.testing.assert_allclose(r.angle[:, 0, 2], -300.0 * a12 / det, rtol=1e-10)
    np.testing.assert_allclose(r.station_heat[:, 0, 2],
                               0.5 * w**2 * c * np.abs(r.angle[:, 0, 2]) ** 2, rtol=1e-12)
    np.testing.assert_allclose(r.dissipated_power, r.input_power, rtol=1e-9)
