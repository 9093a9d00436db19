"""Mesh convergence of the lateral modes of a stubby shaft to Timoshenko (issue 14).

A simply supported uniform shaft of L / d = 5 (Euler-Bernoulli is 5 %, 17 % and 34 %
too high on modes 1-3: shear and rotary inertia matter) on bearings of 1e14 N/m (1.3e5
times the shaft's 48 E I / L^3: a few 1e-6 on the frequencies).  Reference:
Timoshenko's frequency equation for mode n (see tests/verification/test_rotor_lateral.py).
The element (Nelson 1980; its matrices equal Friswell et al. 2010, eqs. 5.76-5.80, to
rounding) is exact in statics but its consistent mass converges at second order when the
element's shear parameter grows as the mesh is refined (Phi ~ 1 / h^2): the error falls
about fourfold per halving of the elements, which the test asserts (at least threefold
for modes 2 and 3, where the bearing offset is negligible), to below 1e-3 at 40.
"""

import math

import pytest

from torsion.rotor.modes import lateral_modes
from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor

E, G, RHO = 2.1e11, 8.1e10, 7850.0


def _timoshenko_ss(d, L, n, kappa):
    A, I = math.pi / 4 * d**2, math.pi / 64 * d**4
    k = n * math.pi / L
    a = RHO**2 * I / (kappa * G)
    b = -(RHO * A + (RHO * I + E * I * RHO / (kappa * G)) * k**2)
    c = E * I * k**4
    return math.sqrt((-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)) / 2 / math.pi


def test_stubby_shaft_converges_to_timoshenko_with_mesh_refinement():
    d, L = 0.2, 1.0
    kappa = Beam("A", "B", d, L, E, G, RHO).shear_coefficient
    ref = [_timoshenko_ss(d, L, n, kappa) for n in (1, 2, 3)]
    A, I = math.pi / 4 * d**2, math.pi / 64 * d**4
    eb3 = (3 * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A)) / 2 / math.pi
    assert eb3 > 1.3 * ref[2]  # Euler-Bernoulli is not what it converges to
    errs = []
    for ne in (5, 10, 20, 40):
        rotor = LateralRotor((Disk("A"), Disk("B")),
                             (Beam("A", "B", d, L, E, G, RHO, elements=ne),),
                             (Bearing("A", 1e14, 1e14), Bearing("B", 1e14, 1e14)))
        f = [m["frequency_hz"] for m in lateral_modes(rotor, 0.0, 6)]
        for n in range(3):  # the two planes agree (to QZ rounding: stiff bearings)
            assert f[2 * n + 1] == pytest.approx(f[2 * n], rel=1e-7)
        errs.append([f[2 * n] / ref[n] - 1 for n in range(3)])
    for n in range(3):
        e = [abs(row[n]) for row in errs]
        assert e == sorted(e, reverse=True), (n, e)
        assert e[-1] < 1e-3
        if n > 0:
            assert all(a > 3 * b for a, b in zip(e, e[1:], strict=False)), (n, e)
