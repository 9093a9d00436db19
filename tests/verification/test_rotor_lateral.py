"""Lateral rotor modes (issue 14) against closed forms.

References: Euler-Bernoulli and Timoshenko frequencies of a simply supported uniform
beam (Timoshenko's frequency equation for mode n, k = n pi / L:
E I k^4 - rho A w^2 - (rho I + E I rho / (kappa G)) k^2 w^2 + rho^2 I / (kappa G) w^4 = 0);
the Jeffcott rotor k = 48 E I / L^3 (with shear, 1 / k = L^3 / (48 E I) + L / (4 kappa G A));
and the overhung disk on a massless shaft (span L on two pins, overhang a), whose tip
flexibility is closed form and whose whirl frequencies solve
det [[k11 - m w^2, k12], [k21, k22 - Id w^2 +- Ip Omega w]] = 0 (+ forward, - backward;
Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines, 2010, ch. 3-4).
"""

import math

import numpy as np
import pytest

from torsion.errors import ModelError
from torsion.rotor.modes import lateral_modes
from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor

E, G, RHO = 2.1e11, 8.1e10, 7850.0
RIGID = 1e10  # bearing stiffness, N/m: >= 1e6 x the shaft's, so < 1e-6 on frequency


def _freqs(rotor, speed=0.0, n=6):
    return [m["frequency_hz"] for m in lateral_modes(rotor, speed, n)]


def _jeffcott(d, m=50.0, L=1.0, rho=RHO * 1e-6, elements=10):
    return LateralRotor(
        (Disk("A"), Disk("D", m), Disk("B")),
        (Beam("A", "D", d, L / 2, E, G, rho, elements=elements),
         Beam("D", "B", d, L / 2, E, G, rho, elements=elements)),
        (Bearing("A", RIGID, RIGID), Bearing("B", RIGID, RIGID)))


def test_jeffcott_slender_matches_48EI():
    # shaft mass 1e-6 of steel (4e-7 of the disk) and shear 1e-4 relative: 0.1 % holds
    d, L, m = 0.01, 1.0, 50.0
    I = math.pi / 64 * d**4
    f = _freqs(_jeffcott(d, m), n=2)
    ref = math.sqrt(48 * E * I / L**3 / m) / 2 / math.pi
    assert f[0] == pytest.approx(ref, rel=1e-3)
    assert f[1] == pytest.approx(ref, rel=1e-3)  # the two planes


def test_jeffcott_stubby_includes_shear():
    # d / L = 0.05: shear lowers f by ~0.27 % below 48 E I; Timoshenko's closed form to 0.01 %
    d, L, m = 0.05, 1.0, 50.0
    b = Beam("A", "D", d, L / 2, E, G, RHO)
    k = 1 / (L**3 / (48 * E * b.second_moment) + L / (4 * b.shear_coefficient * G * b.area))
    f = _freqs(_jeffcott(d, m), n=1)[0]
    assert f == pytest.approx(math.sqrt(k / m) / 2 / math.pi, rel=1e-4)
    eb = math.sqrt(48 * E * b.second_moment / L**3 / m) / 2 / math.pi
    assert f < eb * (1 - 2e-3)


def _pinned(d, L, elements, k=RIGID):
    return LateralRotor((Disk("A"), Disk("B")), (Beam("A", "B", d, L, E, G, RHO,
                                                      elements=elements),),
                        (Bearing("A", k, k), Bearing("B", k, k)))


def _timoshenko_ss(d, L, n, kappa):
    A, I = math.pi / 4 * d**2, math.pi / 64 * d**4
    k = n * math.pi / L
    a = RHO**2 * I / (kappa * G)
    b = -(RHO * A + (RHO * I + E * I * RHO / (kappa * G)) * k**2)
    c = E * I * k**4
    w2 = (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return math.sqrt(w2) / 2 / math.pi


def test_simply_supported_slender_euler_bernoulli_and_convergence():
    d, L = 0.02, 2.0  # L / d = 100
    A, I = math.pi / 4 * d**2, math.pi / 64 * d**4
    eb = [(n * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A)) / 2 / math.pi
          for n in (1, 2, 3)]
    # the mesh converges (monotonically) to Timoshenko's frequency, which lies 0.1 %
    # below Euler-Bernoulli's for mode 3 at L / d = 100 (shear and rotary inertia)
    kappa = Beam("A", "B", d, L, E, G, RHO).shear_coefficient
    t3 = _timoshenko_ss(d, L, 3, kappa)
    errs = []
    for ne in (4, 8, 16, 40):
        f = _freqs(_pinned(d, L, ne), n=6)[::2]
        errs.append(abs(f[2] / t3 - 1))
    assert errs == sorted(errs, reverse=True)
    assert errs[-1] < 1e-5
    f = _freqs(_pinned(d, L, 40), n=6)
    for n in range(3):
        assert f[2 * n] == pytest.approx(eb[n], rel=5e-3)
        assert f[2 * n + 1] == pytest.approx(eb[n], rel=5e-3)


def test_simply_supported_stubby_timoshenko():
    d, L = 0.2, 1.0  # L / d = 5: Euler-Bernoulli is off by several % on mode 3
    kappa = Beam("A", "B", d, L, E, G, RHO).shear_coefficient
    f = _freqs(_pinned(d, L, 40, 1e15), n=6)[::2]  # 1e6 x the beam's 48 E I / L^3
    for n in (1, 2, 3):
        ref = _timoshenko_ss(d, L, n, kappa)
        assert f[n - 1] == pytest.approx(ref, rel=5e-3)
    A, I = math.pi / 4 * d**2, math.pi / 64 * d**4
    eb3 = (3 * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A)) / 2 / math.pi
    assert f[2] < 0.95 * eb3


def _overhung_closed_form(d, L, a, m, Id, Ip, speed):
    EI = E * math.pi / 64 * d**4
    F = np.array([[a**3 / 3 + L * a**2 / 3, a**2 / 2 + L * a / 3],
                  [a**2 / 2 + L * a / 3, a + L / 3]]) / EI
    (k11, k12), (_, k22) = np.linalg.inv(F)
    out = {}
    for name, s in (("forward", 1), ("backward", -1)):
        # (k11 - m w^2)(k22 - Id w^2 + s Ip W w) - k12^2 = 0, a quartic in w
        p1 = np.poly1d([-m, 0, k11])
        p2 = np.poly1d([-Id, s * Ip * speed, k22])
        r = np.roots((p1 * p2 - k12**2).coeffs)
        r = np.sort(r[(abs(r.imag) < 1e-9 * abs(r)) & (r.real > 0)].real)
        out[name] = r / 2 / math.pi
    return out


def _overhung(d, L, a, m, Id, Ip):
    return LateralRotor(
        (Disk("B1"), Disk("B2"), Disk("D", m, Ip, Id)),
        (Beam("B1", "B2", d, L, E, G, RHO * 1e-6, elements=10),
         Beam("B2", "D", d, a, E, G, RHO * 1e-6, elements=10)),
        (Bearing("B1", RIGID, RIGID), Bearing("B2", RIGID, RIGID)))


@pytest.mark.parametrize("speed", [0.0, 500.0, 2000.0])
def test_overhung_disk_gyroscopic_split(speed):
    # slender shaft (d / a = 0.025: shear ~3.5e-4 of the flexibility) and shaft mass
    # 1e-6 of steel: 0.1 %
    d, L, a, m, Id, Ip = 0.005, 0.5, 0.2, 2.0, 0.02, 0.04
    ref = _overhung_closed_form(d, L, a, m, Id, Ip, speed)
    modes = lateral_modes(_overhung(d, L, a, m, Id, Ip), speed, 4)
    fw = sorted(x["frequency_hz"] for x in modes if x["whirl"] == "forward")
    bw = sorted(x["frequency_hz"] for x in modes if x["whirl"] == "backward")
    assert len(fw) == len(bw) == 2
    assert fw[0] == pytest.approx(ref["forward"][0], rel=1e-3)
    assert bw[0] == pytest.approx(ref["backward"][0], rel=1e-3)
    if speed > 0:
        # gyroscopic stiffening: forward whirl above the zero-speed frequency, backward below
        f0 = _overhung_closed_form(d, L, a, m, Id, Ip, 0.0)["forward"][0]
        assert fw[0] > f0 * 1.01 > f0 > bw[0] * 1.01
        # the second pair too (fw rises, bw falls)
        assert fw[1] == pytest.approx(ref["forward"][1], rel=1e-3)
        assert bw[1] == pytest.approx(ref["backward"][1], rel=1e-3)


def test_midspan_disk_conical_pair_splits():
    # a disk at the middle of a symmetric span does not tilt in the first (bouncing)
    # mode: speed leaves that pair within 0.1 % (only the shaft's own rotary inertia
    # acts); the conical pair splits, the forward whirl rising towards Omega Ip / Id and
    # the backward one falling (Friswell et al. 2010, ch. 3)
    rotor = LateralRotor(
        (Disk("A"), Disk("D", 20.0, 2.0, 1.0), Disk("B")),
        (Beam("A", "D", 0.03, 0.5, E, G, RHO, elements=6),
         Beam("D", "B", 0.03, 0.5, E, G, RHO, elements=6)),
        (Bearing("A", RIGID, RIGID), Bearing("B", RIGID, RIGID)))
    f0 = _freqs(rotor, 0.0, 4)
    omega = 1000.0
    m1 = lateral_modes(rotor, omega, 4)
    bounce = [x for x in m1 if abs(x["frequency_hz"] / f0[0] - 1) < 1e-3]
    assert sorted(x["whirl"] for x in bounce) == ["backward", "forward"]
    conical = [x for x in m1 if x not in bounce]
    bw = [x["frequency_hz"] for x in conical if x["whirl"] == "backward"]
    fw_all = [x["frequency_hz"] for x in lateral_modes(rotor, omega, 8)
              if x["whirl"] == "forward" and abs(x["frequency_hz"] / f0[0] - 1) > 1e-3]
    assert bw and bw[0] < 0.5 * f0[2]
    assert fw_all[0] > f0[2]
    assert fw_all[0] < omega * 2.0 / 1.0 / (2 * math.pi)


def test_housing_mass_two_dof_chain():
    # a rigid shaft's mass on its bearing spring and a housing: the 2-DOF chain m1-k1-m2-k2
    m1, k1, m2, k2 = 10.0, 1e6, 5.0, 2e6
    with pytest.raises(ModelError, match="no \\[\\[beam\\]\\]"):
        lateral_modes(LateralRotor((Disk("A", m1),), (), ()))
    # a stiff, nearly massless shaft carrying the disk at mid-span, on two equal bearings
    # (k1 / 2 each) in housings (m2 / 2 on k2 / 2 each): its bouncing modes are the chain's
    rotor = LateralRotor(
        (Disk("A"), Disk("M", m1), Disk("B")),
        (Beam("A", "M", 0.3, 0.05, E, G, RHO * 1e-9, elements=1),
         Beam("M", "B", 0.3, 0.05, E, G, RHO * 1e-9, elements=1)),
        tuple(Bearing(s, k1 / 2, k1 / 2, housing_mass=m2 / 2, housing_stiffness=k2 / 2)
              for s in ("A", "B")))
    f = np.array([x["frequency_hz"] for x in lateral_modes(rotor, 0.0)])
    K = np.array([[k1, -k1], [-k1, k1 + k2]])
    M = np.diag([m1, m2])
    ref = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / 2 / math.pi
    # the shaft's flexibility (k ~ 1e11 N/m against 1e6) shifts them by < 1e-5
    for r in ref:
        assert np.min(np.abs(f / r - 1)) < 1e-5


def test_campbell_follows_the_overhung_closed_form():
    from torsion.rotor.modes import lateral_campbell

    d, L, a, m, Id, Ip = 0.005, 0.5, 0.2, 2.0, 0.02, 0.04
    speeds = np.linspace(0.0, 300.0, 4)
    c = lateral_campbell(_overhung(d, L, a, m, Id, Ip), speeds, 4)
    assert c["frequency_hz"].shape == (4, 4)
    for i, s in enumerate(speeds):
        ref = _overhung_closed_form(d, L, a, m, Id, Ip, s)
        fw = [f for f, w in zip(c["frequency_hz"][i], c["whirl"][i], strict=True)
              if w == "forward"]
        assert fw[0] == pytest.approx(ref["forward"][0], rel=1e-3)
    # forward whirl of the first pair rises monotonically with speed
    first_fw = [min(f for f, w in zip(row, wl, strict=True) if w == "forward")
                for row, wl in zip(c["frequency_hz"], c["whirl"], strict=True)]
    assert np.all(np.diff(first_fw) > 0)


@pytest.mark.parametrize("zeta", [0.5, 0.9])
def test_heavily_damped_roots_are_left_out(zeta):
    # Jeffcott rotor with a damper at the disk: one root per plane with
    # zeta = c / (2 sqrt(k m)), k with the shear term (shaft mass 4e-7 of the disk, so
    # 1e-6 holds). A root with zeta >= 1/sqrt(2) has no resonance peak: it is listed
    # only with heavily_damped=True.
    d, L, m = 0.01, 1.0, 50.0
    b = Beam("A", "D", d, L / 2, E, G, RHO)
    k = 1 / (L**3 / (48 * E * b.second_moment) + L / (4 * b.shear_coefficient * G * b.area))
    c = 2 * zeta * math.sqrt(k * m)
    base = _jeffcott(d, m)
    rotor = LateralRotor(base.disks, base.beams,
                         base.bearings + (Bearing("D", 1e-9 * k, 1e-9 * k, c, c),))
    every = lateral_modes(rotor, 0.0, 2, heavily_damped=True)
    assert [x["damping_ratio"] for x in every] == pytest.approx([zeta, zeta], rel=1e-6)
    fd = math.sqrt(k / m) * math.sqrt(1 - zeta**2) / (2 * math.pi)
    assert [x["frequency_hz"] for x in every] == pytest.approx([fd, fd], rel=1e-6)
    kept = lateral_modes(rotor, 0.0, 2)
    if zeta < 1 / math.sqrt(2):
        assert kept == every
    else:  # only the shaft's own bending modes (far above) remain
        assert all(x["frequency_hz"] > 100 * fd for x in kept)
