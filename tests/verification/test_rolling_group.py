"""The rolling part taken as the common motion of a named group of stations (an engine's
crankshaft behind a soft coupling or a dual-mass flywheel), against a direct solve.

Seed 001 (section 4.1) calls rolling the crank's motion with "no relative torsion"; for
an engine behind a dual-mass flywheel that rigid swing of the crank is part of an
*elastic* mode of the train (the engine swings against the vehicle through the arc
springs), so removing the train's rigid-body mode does not remove it.
``AngleLimit(part="vibratory", rolling_stations=...)`` removes the group's
inertia-weighted mean instead:

    rolling = sum_g J_g theta_g / sum_g J_g,    vibratory_s = theta_s - rolling

The reference is an independent dense complex solve of (K + i w C - w^2 J) theta = T
of a free three-inertia chain (two stiff "crank" inertias, a soft spring to a heavy
third inertia); the tolerance 1e-9 relative is round-off of two 3x3 solves.
"""

import numpy as np
import pytest

from torsion.analysis.forced import harmonic_response
from torsion.assembly.system import assemble
from torsion.criteria import angle_parts, assess
from torsion.excitation.base import HarmonicLoad
from torsion.io.model_file import dumps, loads

J = np.array([0.01, 0.1, 50.0])
K1, K2, C2 = 3.0e5, 400.0, 2.0
MODEL = f"""
[model]
name = "crank behind a soft spring"
reference = "NOSE"
[[inertia]]
name = "NOSE"
inertia = {J[0]}
[[inertia]]
name = "FLYWHEEL"
inertia = {J[1]}
[[inertia]]
name = "VEHICLE"
inertia = {J[2]}
[[shaft]]
name = "crank"
from = "NOSE"
to = "FLYWHEEL"
stiffness = {K1}
[[shaft]]
name = "arc springs"
from = "FLYWHEEL"
to = "VEHICLE"
stiffness = {K2}
damping = {C2}
[operating]
sweep = ["600 rpm", "3000 rpm"]
points = 25
[[limit]]
type = "angle"
at = "NOSE"
max = "0.2 deg"
part = "vibratory"
rolling_stations = ["NOSE", "FLYWHEEL"]
"""
ORDERS = np.array([2.0])
T = 100.0


@pytest.fixture(scope="module")
def case():
    model = loads(MODEL)
    speeds = model.operating.speed_grid()
    system = assemble(model.train)
    F = np.zeros((speeds.size, 1, 3), complex)
    F[:, 0, system.station_index("NOSE")] = T
    return model, speeds, harmonic_response(system, HarmonicLoad(speeds, ORDERS, F,
                                                                 system.stations))


def _direct(speeds):
    out = []
    for w in 2.0 * speeds:                      # order 2
        Kc = np.array([[K1, -K1, 0], [-K1, K1 + K2 + 1j * w * C2, -K2 - 1j * w * C2],
                       [0, -K2 - 1j * w * C2, K2 + 1j * w * C2]])
        out.append(np.linalg.solve(Kc - w * w * np.diag(J), [T, 0, 0]))
    return np.array(out)


def test_group_rolling_is_the_groups_weighted_mean(case):
    model, speeds, resp = case
    th = _direct(speeds)
    rolling, vib = angle_parts(resp, model.train, ("NOSE", "FLYWHEEL"))
    i = [resp.stations.index(n) for n in ("NOSE", "FLYWHEEL", "VEHICLE")]
    mean = (J[0] * th[:, 0] + J[1] * th[:, 1]) / (J[0] + J[1])
    np.testing.assert_allclose(rolling[:, 0, i[0]], mean, rtol=1e-9)
    np.testing.assert_allclose(vib[:, 0, i[0]], th[:, 0] - mean, rtol=1e-9)
    # the group's rolling part is large (the crank swings against the vehicle), the
    # train's rigid-body part is not: the default split leaves the swing in "vibratory"
    _, vib_train = angle_parts(resp, model.train)
    assert np.all(np.abs(vib_train[:, 0, i[0]]) > 5 * np.abs(vib[:, 0, i[0]]))


def test_group_over_the_whole_free_train_is_the_rigid_body_mode(case):
    model, _, resp = case
    a = angle_parts(resp, model.train)
    b = angle_parts(resp, model.train, ("NOSE", "FLYWHEEL", "VEHICLE"))
    np.testing.assert_allclose(b[0], a[0], rtol=1e-9, atol=1e-18)


def test_limit_judges_the_crank_twist_not_its_swing(case):
    model, speeds, resp = case
    row = next(v for v in assess(model, resp, campbell=False).rows
               if v.criterion.startswith("vibratory angle"))
    th = _direct(speeds)
    vib = np.abs(th[:, 0] - (J[0] * th[:, 0] + J[1] * th[:, 1]) / (J[0] + J[1]))
    assert row.worst == pytest.approx(vib.max(), rel=1e-9)
    assert row.passed == (vib.max() <= np.deg2rad(0.2))


def test_rolling_stations_round_trip_and_bad_input():
    model = loads(MODEL)
    again = loads(dumps(model))
    assert again.limits == model.limits
    with pytest.raises(ValueError, match="rolling_stations.*NOSEE|NOSEE.*rolling_stations"):
        loads(MODEL.replace('rolling_stations = ["NOSE"', 'rolling_stations = ["NOSEE"'))
    with pytest.raises(ValueError, match='needs part = "vibratory"'):
        loads(MODEL.replace('part = "vibratory"\n', ''))
