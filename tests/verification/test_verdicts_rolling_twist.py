"""Angle verdicts of a free train: absolute, vibratory (rolling part removed) and twist,
against the closed-form receptances of a free two-inertia train; the twist across a
gear; the heat limit; limits judged over the operating range.

Free 2-inertia train (J1, J2, shaft k with relative damping c, torque T e^{iwt} at
station 1), complex stiffness kc = k + i w c::

    det = (kc - J1 w^2)(kc - J2 w^2) - kc^2 = J1 J2 w^4 - kc w^2 (J1 + J2)
    theta1 = T (kc - J2 w^2) / det,   theta2 = T kc / det
    rolling = (J1 theta1 + J2 theta2) / (J1 + J2) = -T / ((J1 + J2) w^2)
    twist = theta1 - theta2 = -T J2 w^2 / det

The rolling part is the rigid-body receptance -1/(J w^2) (seed 001 Eq. (14) as corrected
in ERRATA), whatever the damping: at low speed it dominates (seed 001 section 4.1: "in
the low speed region, the amplitude of the 2nd harmonic is relatively large, mainly due
to the occurrence of rolling vibration ... no relative torsion").
"""

import math

import numpy as np
import pytest

from torsion.analysis.forced import harmonic_response
from torsion.assembly.system import assemble
from torsion.criteria import (
    AngleLimit,
    HeatLimit,
    TwistLimit,
    angle_parts,
    assess,
    twist_between,
)
from torsion.excitation.base import HarmonicLoad
from torsion.io.model_file import loads
from torsion.units import RPM

J1, J2, K, C = 2.0, 6.0, 1.0e5, 20.0
ORDERS = np.array([1.0, 2.0])
T_ORDER = np.array([100.0, 60.0 * np.exp(0.9j)])   # N m at station A, per order

FREE2 = f"""
[model]
name = "free two-inertia train"
reference = "A"
[[inertia]]
name = "A"
inertia = {J1}
[[inertia]]
name = "B"
inertia = {J2}
[[shaft]]
name = "AB"
from = "A"
to = "B"
stiffness = {K}
damping = {C}
[operating]
sweep = ["50 rpm", "3000 rpm"]
range = ["1500 rpm", "1800 rpm"]
points = 296
"""


def _response(model, speeds, forcing):
    system = assemble(model.train)
    F = np.zeros((speeds.size, ORDERS.size, len(system.stations)), complex)
    for name, amps in forcing.items():
        F[:, :, system.station_index(name)] = amps
    return harmonic_response(system, HarmonicLoad(speeds, ORDERS, F, system.stations))


@pytest.fixture(scope="module")
def free2():
    model = loads(FREE2)
    speeds = model.operating.speed_grid()
    return model, _response(model, speeds, {"A": T_ORDER})


def closed_form(speeds):
    w = np.outer(speeds, ORDERS)                      # (n_s, n_o)
    kc = K + 1j * w * C
    det = J1 * J2 * w**4 - kc * w**2 * (J1 + J2)
    th1 = T_ORDER * (kc - J2 * w**2) / det
    th2 = T_ORDER * kc / det
    rolling = -T_ORDER / ((J1 + J2) * w**2)
    twist = -T_ORDER * J2 * w**2 / det
    heat = 0.5 * C * w**2 * np.abs(twist) ** 2
    return th1, th2, rolling, twist, heat


def synthesised_by_sampling(per_order, orders, n=20001):
    """Half peak-to-peak of Re(sum a_k e^{i n_k phi}) by dense sampling (second method)."""
    phi = np.linspace(0.0, 2 * np.pi, n)
    wave = np.real(np.asarray(per_order) @ np.exp(1j * np.outer(orders, phi)))
    return 0.5 * (wave.max(axis=1) - wave.min(axis=1))


def test_rolling_is_the_rigid_body_receptance_and_parts_add_up(free2):
    model, r = free2
    th1, th2, rolling, _, _ = closed_form(r.speeds)
    # the direct solve against the closed form: round-off of a 2x2 complex solve
    np.testing.assert_allclose(r.angle[:, :, 0], th1, rtol=1e-9)
    np.testing.assert_allclose(r.angle[:, :, 1], th2, rtol=1e-9)
    roll, vib = angle_parts(r, model.train)
    # rolling part: the same -T/(J w^2) at both stations (no relative torsion)
    scale = np.abs(r.angle).max(axis=2)
    for s in (0, 1):
        assert np.all(np.abs(roll[:, :, s] - rolling) <= 1e-9 * scale)
        assert np.all(np.abs(vib[:, :, s] - (r.angle[:, :, s] - rolling)) <= 1e-9 * scale)
    # rolling + vibratory = total, to round-off of one subtraction
    assert np.max(np.abs(roll + vib - r.angle)) <= 4e-16 * np.max(np.abs(r.angle))
    # the vibratory part has no rigid-body content: inertia-weighted mean zero
    mean = (J1 * vib[:, :, 0] + J2 * vib[:, :, 1]) / (J1 + J2)
    assert np.max(np.abs(mean)) <= 1e-12 * np.max(np.abs(vib))


def test_tight_limit_absolute_fails_at_low_speed_vibratory_and_twist_judged_right(free2):
    model, r = free2
    th1, _, rolling, twist, _ = closed_form(r.speeds)
    vib1 = th1 - rolling
    lim = math.radians(0.2)
    absolute = AngleLimit("A", lim, speeds="sweep")
    vibratory = AngleLimit("A", lim, part="vibratory", speeds="sweep")
    tw = TwistLimit(("A", "B"), lim, speeds="sweep")
    rows = assess(model, r, [absolute, vibratory, tw], speeds="sweep").rows
    a, v, t = rows
    rpm = r.speeds_rpm
    # absolute: the rolling swing at the lowest speed, order 1: ~20 deg against 0.2 deg
    assert not a.passed and a.speed_rpm == pytest.approx(rpm[0])
    assert a.worst == pytest.approx(np.abs(th1).max(), rel=1e-9)
    assert a.extras["order"] == 1.0
    assert a.extras["at_worst"]["rolling"] == pytest.approx(abs(rolling[0, 0]), rel=1e-9)
    assert math.degrees(a.worst) > 10
    # vibratory: the largest |theta1 - rolling| over speeds and orders
    i, k = np.unravel_index(np.argmax(np.abs(vib1)), vib1.shape)
    assert v.worst == pytest.approx(np.abs(vib1[i, k]), rel=1e-9)
    assert v.speed_rpm == pytest.approx(rpm[i]) and v.extras["order"] == ORDERS[k]
    assert v.passed == (np.abs(vib1).max() <= lim)
    assert v.margin_percent == pytest.approx(100 * (1 - np.abs(vib1).max() / lim), rel=1e-9)
    # the absolute row reports the vibratory worst too
    assert a.extras["vibratory_worst"] == pytest.approx(v.worst, rel=1e-12)
    # twist: the largest |theta1 - theta2|
    j, m = np.unravel_index(np.argmax(np.abs(twist)), twist.shape)
    assert t.worst == pytest.approx(np.abs(twist[j, m]), rel=1e-9)
    assert t.speed_rpm == pytest.approx(rpm[j]) and t.passed == (np.abs(twist).max() <= lim)
    assert t.item == "A to B" and t.criterion == "twist per order"


def test_synthesised_vibratory_and_twist_against_sampling(free2):
    model, r = free2
    th1, _, rolling, twist, _ = closed_form(r.speeds)
    big = 1.0  # rad: every point is judged, the verdicts only carry the worst values
    v = AngleLimit("A", big, basis="combined", part="vibratory").check(r, model.train)[0]
    t = TwistLimit(("A", "B"), big, basis="combined").check(r, model.train)[0]
    # sampling 20,001 points per revolution: relative error ~ (2 pi / 20000)^2 / 2 ~ 5e-8
    ref_v = synthesised_by_sampling(th1 - rolling, ORDERS)
    ref_t = synthesised_by_sampling(twist, ORDERS)
    assert v.worst == pytest.approx(ref_v.max(), rel=1e-6)
    assert t.worst == pytest.approx(ref_t.max(), rel=1e-6)
    np.testing.assert_allclose(v.series[0].value, ref_v, rtol=1e-6)


def test_heat_limit_is_the_sum_over_orders(free2):
    model, r = free2
    *_, heat = closed_form(r.speeds)
    total = heat.sum(axis=1)
    row = HeatLimit(10.0, element="AB", speeds="sweep").check(r, model.train)[0]
    assert row.worst == pytest.approx(total.max(), rel=1e-9)
    assert row.passed == (total.max() <= 10.0) and row.unit == "W"
    assert row.criterion == "heat (dissipated power)"


def test_low_speeds_below_the_operating_range_set_no_verdict(free2):
    model, r = free2
    th1, *_ = closed_form(r.speeds)
    rpm = r.speeds_rpm
    on = (rpm >= 1500 - 1e-6) & (rpm <= 1800 + 1e-6)
    lim = math.radians(0.2)
    row = assess(model, r, [AngleLimit("A", lim)]).rows[0]
    # default: the [operating] range, 1500-1800 rpm
    assert 1500 - 1e-6 <= row.speed_rpm <= 1800 + 1e-6
    assert row.worst == pytest.approx(np.abs(th1[on]).max(), rel=1e-9)
    assert row.extras["speeds"] == "operating range"
    assert row.extras["range_rpm"] == pytest.approx([1500, 1800])
    # asked for: the whole sweep, where the low-speed rolling swing wins
    swept = assess(model, r, [AngleLimit("A", lim)], speeds="sweep").rows[0]
    assert swept.speed_rpm == pytest.approx(rpm[0]) and swept.extras["speeds"] == "sweep"
    keyed = assess(model, r, [AngleLimit("A", lim, speeds="sweep")]).rows[0]
    assert keyed.speed_rpm == pytest.approx(rpm[0])


def test_constant_speed_range_between_grid_points_is_judged_by_its_neighbours(free2):
    from dataclasses import replace

    model, r = free2
    th1, *_ = closed_form(r.speeds)
    rpm = r.speeds_rpm
    one = replace(model, operating=replace(model.operating, range=(1501 * RPM, 1501 * RPM)))
    row = assess(one, r, [AngleLimit("A", 1.0)]).rows[0]
    lo, hi = rpm[rpm < 1501].max(), rpm[rpm > 1501].min()
    assert row.extras.get("assessed") is not False
    amp = np.abs(th1).max(axis=1)
    assert row.worst == pytest.approx(max(amp[rpm == lo][0], amp[rpm == hi][0]), rel=1e-12)


GEARED = """
[model]
name = "free geared train"
reference = "A"
[[inertia]]
name = "A"
inertia = 1.5
[[inertia]]
name = "B"
inertia = 0.4
[[inertia]]
name = "C"
inertia = 0.2
[[inertia]]
name = "D"
inertia = 3.0
[[shaft]]
name = "AB"
from = "A"
to = "B"
stiffness = 2.0e5
[[gear]]
name = "g"
from = "B"
to = "C"
ratio = 2.5
[[shaft]]
name = "CD"
from = "C"
to = "D"
stiffness = 5.0e4
"""


def test_twist_across_a_gear_is_referred_by_the_ratio():
    model = loads(GEARED)
    system = assemble(model.train)
    rho = system.speed_ratio
    assert rho[3] == pytest.approx(1 / 2.5)
    speeds = np.linspace(20.0, 400.0, 40)
    r = _response(model, speeds, {"A": T_ORDER, "D": 0.3 * T_ORDER[::-1]})
    tw = twist_between(r, model.train, "A", "D")
    # second method: the shafts' own twists from their torques (undamped: T = k x twist),
    # the CD one referred to A's shaft by the speed ratio
    t_ab = r.torque[:, :, list(r.elements).index("AB")] / 2.0e5
    t_cd = r.torque[:, :, list(r.elements).index("CD")] / 5.0e4
    ref = t_ab + (rho[0] / rho[2]) * t_cd
    np.testing.assert_allclose(tw, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    # the unreferred difference is not the twist (it carries the rolling swing)
    naive = r.angle[:, :, 0] - r.angle[:, :, 3]
    assert np.abs(naive - ref).max() > np.abs(ref).max()
    # rolling part of the geared train: rho_s x (net referred torque) / (J_ref w^2)
    roll, vib = angle_parts(r, model.train)
    J = system.station_inertia
    j_ref = float(np.sum(J * rho**2))
    w = np.outer(speeds, ORDERS)
    net = T_ORDER * rho[0] + 0.3 * T_ORDER[::-1] * rho[3]
    for s in range(4):
        np.testing.assert_allclose(roll[:, :, s], -rho[s] * net / (j_ref * w**2), rtol=1e-9)
    # the twist of the vibratory parts is the twist (rolling has none)
    np.testing.assert_allclose(vib[:, :, 0] - (rho[0] / rho[3]) * vib[:, :, 3], tw,
                               rtol=1e-9, atol=1e-12 * np.abs(tw).max())


def test_grounded_train_has_no_rolling_part():
    model = loads(FREE2.replace('to = "B"\nstiffness', 'to = "B"\nstiffness').replace(
        "[operating]", '[[shaft]]\nname = "anchor"\nfrom = "B"\nto = "ground"\n'
        "stiffness = 1e4\n[operating]"))
    r = _response(model, model.operating.speed_grid()[:20], {"A": T_ORDER})
    roll, vib = angle_parts(r, model.train)
    assert np.all(roll == 0) and np.array_equal(vib, r.angle)
