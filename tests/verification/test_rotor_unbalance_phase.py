"""The phase of a static unbalance (``[[disk]] unbalance_phase``) in the steady response.

References: the damped Jeffcott rotor, whose orbit is the unbalance's rotating vector
times the (linear) receptance, so an unbalance at phase p gives the same radius and an
orbit phase larger by exactly p; and two identical disks placed symmetrically on a
symmetric shaft, where the mirror z -> -z maps the model onto itself (the slopes change
sign, the displacements do not, the gyroscopic matrix is kept), so unbalances at 0 and
pi (a couple) drive an antisymmetric response only: the disks move in opposite
directions with equal radii and the midspan node stays on the axis, while 0 and 0 drive
a symmetric response with the disks together.
"""

import math

import numpy as np
import pytest

from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor
from torsion.rotor.unbalance import unbalance_response

E, G, RHO = 2.1e11, 8.1e10, 7850.0


def _jeffcott(phase, m=50.0, e=1e-4, zeta=0.02, d=0.01, L=1.0):
    b = Beam("A", "D", d, L / 2, E, G, RHO * 1e-9, elements=4)
    k = 1 / (L**3 / (48 * E * b.second_moment) + L / (4 * b.shear_coefficient * G * b.area))
    c = 2 * zeta * math.sqrt(k * m)
    return LateralRotor(
        (Disk("A"), Disk("D", m, 0.3, 0.15, (e, m), unbalance_phase=phase), Disk("B")),
        (b, Beam("D", "B", d, L / 2, E, G, RHO * 1e-9, elements=4)),
        (Bearing("A", 1e14, 1e14), Bearing("B", 1e14, 1e14), Bearing("D", 0, 0, c, c))), k / m


@pytest.mark.parametrize("p", [0.7, -2.0, math.pi])
def test_jeffcott_phase_shifts_the_orbit_by_the_unbalance_phase(p):
    rotor0, wn2 = _jeffcott(0.0)
    speeds = np.linspace(0.1, 3.0, 59) * math.sqrt(wn2)
    ref = unbalance_response(rotor0, speeds, critical_speeds=False)
    res = unbalance_response(_jeffcott(p)[0], speeds, critical_speeds=False)
    i = res.station("D")
    # the forcing is e^{ip} times phase 0's: the solve is linear, so only rounding
    # separates them (1e-10 asked)
    np.testing.assert_allclose(res.radius[i], ref.radius[i], rtol=1e-10)
    dphi = np.angle(np.exp(1j * (res.phase[i] - ref.phase[i] - p)))
    np.testing.assert_allclose(dphi, 0.0, atol=1e-10)
    np.testing.assert_allclose(res.x[i], ref.x[i] * np.exp(1j * p), rtol=1e-10)
    assert res.drive_torque == pytest.approx(ref.drive_torque, rel=1e-10)


def _symmetric(p1, p2, e=1e-4):
    """B1 - D1 - M - D2 - B2: steel shaft d = 30 mm, spans 0.2 / 0.3 / 0.3 / 0.2 m, two
    15 kg disks, equal damped bearings at both ends (the first forward critical 157
    rad/s with an amplification of about 25)."""
    def beam(a, b, L):
        return Beam(a, b, 0.03, L, E, G, RHO, elements=3)
    disk = dict(mass=15.0, polar_inertia=0.12, transverse_inertia=0.07)
    return LateralRotor(
        (Disk("B1"), Disk("D1", **disk, unbalance=(e, 15.0), unbalance_phase=p1),
         Disk("M"), Disk("D2", **disk, unbalance=(e, 15.0), unbalance_phase=p2),
         Disk("B2")),
        (beam("B1", "D1", 0.2), beam("D1", "M", 0.3), beam("M", "D2", 0.3),
         beam("D2", "B2", 0.2)),
        (Bearing("B1", 2e6, 2e6, 2000.0, 2000.0), Bearing("B2", 2e6, 2e6, 2000.0, 2000.0)))


def test_couple_unbalance_moves_the_disks_apart_at_the_first_critical():
    same = _symmetric(0.0, 0.0)
    w1 = next(c["speed_rad_s"] for c in unbalance_response(same, [1.0, 1500.0])
              .critical_speeds if c["whirl"] == "forward")
    sym = unbalance_response(same, [w1], critical_speeds=False)
    cpl = unbalance_response(_symmetric(0.0, math.pi), [w1], critical_speeds=False)
    d1, m, d2 = (sym.station(n) for n in ("D1", "M", "D2"))
    # the mirror symmetry is exact in the model (mirrored element matrices, the same
    # bearings): only rounding of the LU separates the disks, bounded by eps times the
    # dynamic stiffness's condition number at w1 (3.9e6): 1e-9 asserted, 3e-12 measured
    for r in (sym, cpl):
        assert r.radius[d2, 0] == pytest.approx(r.radius[d1, 0], rel=1e-9)
    # in phase: the cylindrical (first) mode, disks together, midspan moving most
    assert sym.x[d2, 0] == pytest.approx(sym.x[d1, 0], rel=1e-9)
    assert sym.y[d2, 0] == pytest.approx(sym.y[d1, 0], rel=1e-9)
    assert sym.radius[m, 0] > sym.radius[d1, 0]
    # couple: opposite directions, the midspan on the axis (1e-9 of the disks' radius
    # asserted, as above; 6.6e-12 measured)
    assert cpl.x[d2, 0] == pytest.approx(-cpl.x[d1, 0], rel=1e-9)
    assert cpl.y[d2, 0] == pytest.approx(-cpl.y[d1, 0], rel=1e-9)
    assert cpl.radius[m, 0] < 1e-9 * cpl.radius[d1, 0]
    # the couple does not excite the cylindrical mode at its critical speed (0.0087 of
    # the in-phase radius measured: the conical mode, 362 rad/s, off resonance)
    assert cpl.radius[d1, 0] < 0.1 * sym.radius[d1, 0]
