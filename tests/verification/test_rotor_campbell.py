"""Lateral Campbell diagram and critical speeds (issue 14) against independent references.

References: a crossing of a whirl line with the 1x line is a synchronous free whirl
``q = Q e^{i Omega t}`` of the undamped rotor, i.e. an eigenvalue ``Omega^2`` of
``K Q = Omega^2 (M - i G) Q`` (one generalised eigenproblem, no speed grid); and the
overhung disk on a massless shaft, whose synchronous whirl solves
``(k11 - m W^2)(k22 - (Id -+ Ip) W^2) - k12^2 = 0`` (- forward, + backward; Friswell,
Penny, Garvey & Lees, Dynamics of Rotating Machines, 2010, ch. 3).
"""

import math

import numpy as np
import pytest
import scipy.linalg

from torsion.errors import AnalysisError
from torsion.rotor.assembly import assemble
from torsion.rotor.campbell import lateral_campbell_diagram
from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor

E, G, RHO = 2.1e11, 8.1e10, 7850.0


def _rotor(damping=0.0):
    return LateralRotor(
        (Disk("B1"), Disk("D1", 6.08, 0.0187, 0.0102), Disk("D2", 4.55, 0.03, 0.0075),
         Disk("B2")),
        (Beam("B1", "D1", 0.012, 0.024, E, G, RHO, elements=2),
         Beam("D1", "D2", 0.012, 0.072, E, G, RHO, elements=4),
         Beam("D2", "B2", 0.012, 0.040, E, G, RHO, elements=2)),
        (Bearing("B1", 2e6, 1e6, damping, damping), Bearing("B2", 3e6, 1.5e6)))


def _synchronous(rotor, hi):
    s = assemble(rotor)
    mu = scipy.linalg.eigvals(s.K, s.M - 1j * s.G)
    mu = mu[np.isfinite(mu) & (abs(mu.imag) < 1e-8 * abs(mu)) & (mu.real > 0)].real
    w = np.sort(np.sqrt(mu))
    return w[w < hi]


def test_critical_speeds_are_the_synchronous_eigenvalues():
    rotor = _rotor()
    speeds = np.linspace(0.0, 6000.0, 31)
    c = lateral_campbell_diagram(rotor, speeds, count=8)
    ref = _synchronous(rotor, speeds[-1])
    got = np.array([x["speed_rad_s"] for x in c.critical_speeds])
    assert got.size == ref.size >= 4
    # Brent's method to 1e-10 on the damped frequencies, here undamped: 1e-8
    np.testing.assert_allclose(got, ref, rtol=1e-8)
    assert {x["whirl"] for x in c.critical_speeds} == {"forward", "backward"}
    # each line keeps its whirl; lines of a pair split with speed (backward below)
    assert len(c.modes) == 8
    fw = [m for m in c.modes if m["whirl"] == "forward"]
    bw = [m for m in c.modes if m["whirl"] == "backward"]
    assert len(fw) == len(bw) == 4
    assert np.all(fw[0]["frequency_hz"][1:] > bw[0]["frequency_hz"][1:])
    assert np.all(np.diff(bw[1]["frequency_hz"]) < 0)  # the conical backward line falls
    d = c.to_dict()
    assert set(d) == {"speeds_rad_s", "modes", "critical_speeds"}
    assert set(d["modes"][0]) == {"whirl", "frequency_hz"}
    assert set(d["critical_speeds"][0]) == {"speed_rad_s", "whirl", "mode"}


def test_the_crossings_do_not_depend_on_the_grid():
    rotor = _rotor(damping=300.0)
    a = lateral_campbell_diagram(rotor, np.linspace(0.0, 6000.0, 13), count=6)
    b = lateral_campbell_diagram(rotor, np.linspace(0.0, 6000.0, 61), count=6)
    assert [x["whirl"] for x in a.critical_speeds] == [x["whirl"] for x in b.critical_speeds]
    np.testing.assert_allclose([x["speed_rad_s"] for x in a.critical_speeds],
                               [x["speed_rad_s"] for x in b.critical_speeds], rtol=1e-8)


def test_overhung_critical_speeds_closed_form():
    d, L, a, m, Id, Ip = 0.005, 0.5, 0.2, 2.0, 0.02, 0.04
    rotor = LateralRotor(
        (Disk("B1"), Disk("B2"), Disk("D", m, Ip, Id)),
        (Beam("B1", "B2", d, L, E, G, RHO * 1e-6, elements=2),  # exact statics: 2 do
         Beam("B2", "D", d, a, E, G, RHO * 1e-6, elements=2)),
        (Bearing("B1", 1e10, 1e10), Bearing("B2", 1e10, 1e10)))
    EI = E * math.pi / 64 * d**4
    F = np.array([[a**3 / 3 + L * a**2 / 3, a**2 / 2 + L * a / 3],
                  [a**2 / 2 + L * a / 3, a + L / 3]]) / EI
    (k11, k12), (_, k22) = np.linalg.inv(F)
    ref = {}
    for whirl, jeff in (("forward", Id - Ip), ("backward", Id + Ip)):
        # (k11 - m W^2)(k22 - jeff W^2) - k12^2 = 0, a quadratic in W^2
        r = np.roots([m * jeff, -(k11 * jeff + k22 * m), k11 * k22 - k12**2])
        ref[whirl] = np.sort(np.sqrt(r[(abs(r.imag) < 1e-12 * abs(r)) & (r.real > 0)].real))
    # Ip > Id: the forward conical whirl never meets 1x: one forward critical
    assert ref["forward"].size == 1 and ref["backward"].size == 2
    c = lateral_campbell_diagram(rotor, np.linspace(0.0, 1.2 * ref["backward"][-1], 25),
                                 count=4)
    for whirl in ("forward", "backward"):
        got = [x["speed_rad_s"] for x in c.critical_speeds if x["whirl"] == whirl]
        # as the overhung modes test: a massless shaft to 1e-6, shear 3.5e-4: 1e-3
        np.testing.assert_allclose(got, ref[whirl], rtol=1e-3)


def test_planar_modes_at_rest_take_the_label_of_their_line():
    c = lateral_campbell_diagram(_rotor(), np.linspace(0.0, 2000.0, 5), count=4)
    assert sorted(m["whirl"] for m in c.modes) == ["backward"] * 2 + ["forward"] * 2
    for m in c.modes:
        assert np.all(np.isfinite(m["frequency_hz"]))
    with pytest.raises(AnalysisError, match="increasing"):
        lateral_campbell_diagram(_rotor(), [100.0, 50.0])
