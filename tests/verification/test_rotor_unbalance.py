"""Steady unbalance response of a lateral rotor (issue 14) against closed forms.

References: the damped Jeffcott rotor (a disk at mid-span of a massless shaft, viscous
damping at the disk): orbit radius ``e r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2)``, phase
``-atan2(2 zeta r, 1 - r^2)``, drive torque ``c Omega r^2`` (the dissipated power over
Omega); the anisotropic Jeffcott rotor (``kx != ky``, undamped): ``x = A_x cos``,
``y = A_y sin`` with ``A = m e Omega^2 / (k - m Omega^2)``, whirling backward between
the two critical speeds; supercritical self-centring (the mass centre and the principal
axis of a skewed disk tend to the axis of rotation as Omega grows); and, for a two-disk
rotor on anisotropic bearings in a housing, an independent real-valued solve of the
same equations and the orbit sampled over a revolution.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from torsion.errors import AnalysisError
from torsion.rotor.assembly import assemble
from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor
from torsion.rotor.unbalance import unbalance_response

E, G, RHO = 2.1e11, 8.1e10, 7850.0
RIGID = 1e14


def _jeffcott(m=50.0, e=1e-4, zeta=0.02, d=0.01, L=1.0, kxy=None):
    """A Jeffcott rotor: its shaft 1e-9 of steel's density, rigid end bearings, the
    damper (and for ``kxy`` an extra anisotropic spring) at the disk."""
    b = Beam("A", "D", d, L / 2, E, G, RHO * 1e-9, elements=4)
    k = 1 / (L**3 / (48 * E * b.second_moment) + L / (4 * b.shear_coefficient * G * b.area))
    c = 2 * zeta * math.sqrt(k * m)
    kx, ky = kxy or (0.0, 0.0)
    rotor = LateralRotor(
        (Disk("A"), Disk("D", m, 0.3, 0.15, (e, m)), Disk("B")),
        (b, Beam("D", "B", d, L / 2, E, G, RHO * 1e-9, elements=4)),
        (Bearing("A", RIGID, RIGID), Bearing("B", RIGID, RIGID), Bearing("D", kx, ky, c, c)))
    return rotor, k, c


def test_jeffcott_radius_phase_and_drive_torque():
    m, e, zeta = 50.0, 1e-4, 0.02
    rotor, k, c = _jeffcott(m, e, zeta)
    wn = math.sqrt(k / m)
    speeds = np.linspace(0.05, 3.0, 237) * wn
    res = unbalance_response(rotor, speeds)
    i = res.station("D")
    r = speeds / wn
    ref = e * r**2 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    # the shaft's mass (1e-9 of steel: ~1e-10 of the disk's) is all that separates the
    # model from the closed form: 1e-8 asserted (the issue asks 0.5 %), 3.8e-10 measured
    np.testing.assert_allclose(res.radius[i], ref, rtol=1e-8)
    np.testing.assert_allclose(res.phase[i], -np.arctan2(2 * zeta * r, 1 - r**2),
                               atol=1e-8)
    # circular forward orbit
    np.testing.assert_allclose(res.semi_minor[i], res.semi_major[i], rtol=1e-9)
    assert set(res.whirl[i]) == {"forward"}
    # drive torque c Omega r^2 (the issue asks 1 %)
    np.testing.assert_allclose(res.drive_torque, c * speeds * ref**2, rtol=1e-8)
    # the damped critical speed, 1x crossing of the whirl lines: wn sqrt(1 - zeta^2)
    fw = [x["speed_rad_s"] for x in res.critical_speeds if x["whirl"] == "forward"]
    assert fw == [pytest.approx(wn * math.sqrt(1 - zeta**2), rel=1e-8)]


def test_jeffcott_anisotropic_whirls_backward_between_its_criticals():
    m, e = 50.0, 1e-4
    rotor, k, _ = _jeffcott(m, e, zeta=0.0, kxy=(2000.0, 6000.0))
    kx, ky = k + 2000.0, k + 6000.0
    wx, wy = math.sqrt(kx / m), math.sqrt(ky / m)
    speeds = np.array([0.5 * wx, 0.5 * (wx + wy), 1.5 * wy])
    res = unbalance_response(rotor, speeds, critical_speeds=False)
    i = res.station("D")
    ax = m * e * speeds**2 / (kx - m * speeds**2)  # x = ax cos, y = ay sin
    ay = m * e * speeds**2 / (ky - m * speeds**2)
    np.testing.assert_allclose(res.semi_major[i], np.maximum(abs(ax), abs(ay)), rtol=1e-8)
    np.testing.assert_allclose(res.semi_minor[i], np.minimum(abs(ax), abs(ay)), rtol=1e-8)
    assert res.whirl[i] == ["forward", "backward", "forward"]
    assert res.drive_torque == pytest.approx(np.zeros(3), abs=1e-20)  # no damping


def test_supercritical_self_centring_of_mass_and_skew():
    # far above the criticals the mass centre tends to the axis (x -> -e) and the
    # skewed disk's principal axis to the spin axis (shaft slope -> -gamma e^{i beta})
    e, gamma, beta = 1e-4, 0.01, 0.7
    rotor = LateralRotor(
        (Disk("A"), Disk("D", 5.0, 0.2, 0.1, (e, 5.0), (gamma, beta)), Disk("B")),
        (Beam("A", "D", 0.01, 0.3, E, G, RHO * 1e-9, elements=2),
         Beam("D", "B", 0.01, 0.2, E, G, RHO * 1e-9, elements=2)),
        (Bearing("A", RIGID, RIGID, 10.0, 10.0), Bearing("B", RIGID, RIGID, 10.0, 10.0)))
    res = unbalance_response(rotor, [1e5], critical_speeds=False)
    sys = assemble(rotor)
    i = res.station("D")
    assert res.x[i, 0] == pytest.approx(-e, rel=1e-3)
    assert res.y[i, 0] == pytest.approx(1j * e, rel=1e-3)
    Q = np.linalg.solve(sys.K - 1e10 * sys.M + 1j * 1e5 * (sys.C + 1e5 * sys.G),
                        _forces(rotor, sys, 1e5))
    a = Q[4 * sys.station_nodes["D"] + 2]
    assert a == pytest.approx(-gamma * np.exp(1j * beta), rel=1e-3)


def _forces(rotor, sys, w):
    """The synchronous forces, from the rotating vectors written out term by term:
    x = e cos(w t + p), y = e sin(w t + p) -> F = m e w^2 e^{ip} (1, -i) (p: the
    unbalance_phase); the skew's moments from the disk's axis a + gamma cos(w t + beta),
    b + gamma sin(w t + beta)."""
    F = np.zeros(sys.M.shape[0], dtype=complex)
    for d in rotor.disks:
        j = 4 * sys.station_nodes[d.name]
        if d.unbalance:
            e, m = d.unbalance
            u = m * e * w**2 * complex(math.cos(d.unbalance_phase),
                                       math.sin(d.unbalance_phase))
            F[j] += u          # Re(F e^{iwt}) = m e w^2 cos(w t + p)
            F[j + 1] += -1j * u  # Re(-i e^{i(wt + p)}) = sin(w t + p)
        if d.skew:
            g, b = d.skew
            amp = (d.transverse_inertia - d.polar_inertia) * g * w**2
            F[j + 2] += amp * np.exp(1j * b)
            F[j + 3] += amp * np.exp(1j * b) * -1j
    return F


def _two_disk():
    return LateralRotor(
        (Disk("B1"), Disk("D1", 6.08, 0.0187, 0.0102, (5e-4, 6.08), (0.0087, 0.0)),
         Disk("D2", 4.55, 0.0141, 0.0075, (1e-3, 4.55), (0.0087, 1.2)), Disk("B2")),
        (Beam("B1", "D1", 0.012, 0.024, E, G, RHO, elements=2),
         Beam("D1", "D2", 0.012, 0.072, E, G, RHO, elements=4),
         Beam("D2", "B2", 0.012, 0.024, E, G, RHO, elements=2)),
        (Bearing("B1", 1e7, 4e6, 200.0, 150.0, 1.0, 1e6, 200.0, (5.0, 5.0)),
         Bearing("B2", 8e6, 8e6, 200.0, 200.0)))


@pytest.mark.parametrize("phase", [0.0, 2.4])
def test_two_disk_rotor_matches_a_real_valued_solve_and_the_sampled_orbit(phase):
    # phase: D2's unbalance_phase (D1's stays at 0, so the two unbalances are apart)
    rotor = _two_disk()
    rotor = replace(rotor, disks=tuple(
        replace(d, unbalance_phase=phase) if d.name == "D2" else d for d in rotor.disks))
    sys = assemble(rotor)
    speeds = np.linspace(50.0, 4000.0, 9)
    res = unbalance_response(rotor, speeds, critical_speeds=False)
    n = sys.M.shape[0]
    t = np.linspace(0.0, 2 * math.pi, 4001)
    for s, w in enumerate(speeds):
        # [[K - w^2 M, -w (C + w G)], [w (C + w G), K - w^2 M]] [Qr; Qi] = [Fr; Fi]
        Dr, Di = sys.K - w**2 * sys.M, w * (sys.C + w * sys.G)
        F = _forces(rotor, sys, w)
        z = np.linalg.solve(np.block([[Dr, -Di], [Di, Dr]]), np.r_[F.real, F.imag])
        Q = z[:n] + 1j * z[n:]
        for i, name in enumerate(res.stations):
            j = 4 * sys.station_nodes[name]
            scale = abs(Q[j]) + abs(Q[j + 1])
            assert abs(res.x[i, s] - Q[j]) <= 1e-9 * scale
            assert abs(res.y[i, s] - Q[j + 1]) <= 1e-9 * scale
            # the orbit sampled over a revolution: radius, semi-minor axis and sense
            x = np.real(Q[j] * np.exp(1j * t))
            y = np.real(Q[j + 1] * np.exp(1j * t))
            rr = np.hypot(x, y)
            assert res.radius[i, s] == pytest.approx(rr.max(), rel=1e-6)
            assert res.semi_minor[i, s] == pytest.approx(rr.min(), rel=1e-5, abs=1e-9 * scale)
            area = np.trapezoid(x * np.gradient(y, t) - y * np.gradient(x, t), t) / 2
            assert res.whirl[i][s] == ("forward" if area > 0 else "backward")
        # energy balance: the drive torque is the unbalance forces' mean power over w
        power = 0.5 * np.real(np.vdot(1j * w * Q, F))
        assert res.drive_torque[s] == pytest.approx(power / w, rel=1e-8)


def test_response_json_and_errors():
    res = unbalance_response(_two_disk(), np.linspace(0.0, 3000.0, 31))
    d = res.to_dict()
    assert {"speeds_rad_s", "drive_torque_n_m", "critical_speeds",
            "unbalance_response"} <= set(d)
    row = d["unbalance_response"][1]
    assert row["station"] == "D1"
    for key in ("speed_rad_s", "radius_m", "semi_major_m", "semi_minor_m", "phase_rad",
                "whirl", "x_amplitude_m", "x_phase_rad", "y_amplitude_m", "y_phase_rad"):
        assert len(row[key]) == 31, key
    assert [r["station"] for r in d["unbalance_response"]] == ["B1", "D1", "D2", "B2"]
    with pytest.raises(AnalysisError, match="no \\[\\[disk\\]\\] has an 'unbalance'"):
        unbalance_response(LateralRotor((Disk("A"), Disk("B", 1.0)),
                                        (Beam("A", "B", 0.01, 0.1, E, G, RHO),),
                                        (Bearing("A", 1e6, 1e6),)), [10.0])
    with pytest.raises(AnalysisError, match="finite speeds >= 0"):
        unbalance_response(_two_disk(), [-1.0])
