"""The one order-synthesis routine (torsion.analysis.synthesis): exact common period of
any rational orders, closed-form extremes, the incommensurate bound, and agreement of
its two users (ResponseResult.synthesis and criteria.synthesised_amplitude)."""

import json
import math
from fractions import Fraction

import numpy as np
import pytest

import torsion
from torsion import Inertia, Shaft, Train
from torsion.analysis.forced import harmonic_response
from torsion.analysis.synthesis import common_cycle, extremes, rationalise
from torsion.cli import main
from torsion.criteria import synthesised_amplitude
from torsion.excitation.base import HarmonicLoad

# issue 9 item 11 reproducer (F1): a once-per-revolution drum load behind a 60:1 gearbox
F1 = """
[model]
name = "mill drive, 60:1 reduction"
reference = "MOTOR"
[[inertia]]
name = "MOTOR"
inertia = 40.0
[[inertia]]
name = "PINION"
inertia = 1.0
[[inertia]]
name = "WHEEL"
inertia = 3000.0
[[inertia]]
name = "DRUM"
inertia = 90000.0
[[shaft]]
name = "motor shaft"
from = "MOTOR"
to = "PINION"
stiffness = 2e6
damping = 200
[[gear]]
name = "reducer"
from = "PINION"
to = "WHEEL"
ratio = 60
[[shaft]]
name = "drum shaft"
from = "WHEEL"
to = "DRUM"
stiffness = 5e9
damping = 1e5
diameter = "400 mm"
[operating]
sweep = ["1200 rpm", "1500 rpm"]
points = 4
[[excitation]]
type = "harmonic"
at = "DRUM"
order = 1
amplitude = "400 kN*m"
[[limit]]
type = "stress"
element = "drum shaft"
combined = "15 MPa"
"""


def test_f1_low_order_behind_gearbox_fails(tmp_path, capsys):
    """Hand computation: the drum turns at 20-25 rpm, so the 1/60 order is at 2.1-2.6
    rad/s, far below the first mode (~230 rad/s).  The response is quasi-static: the
    400 kN m drum torque accelerates the free train rigidly and the drum shaft carries
    the share of the inertia on its motor side, referred to the drum:
    (J_motor + J_pinion) 60^2 + J_wheel = 150,600 of 240,600 kg m^2, i.e. 250.37 kN m,
    and tau = 16 T / (pi d^3) = 19.924 MPa at d = 400 mm.  Tolerance 5e-4: the dynamic
    correction is of order (w / w_1)^2 ~ 1.3e-4.  Old code: 0.054 MPa, PASS."""
    p = tmp_path / "f1.toml"
    p.write_text(F1, encoding="utf-8")
    main(["response", str(p), "--json"])
    d = json.loads(capsys.readouterr().out)
    j_motor_side = (40.0 + 1.0) * 60**2 + 3000.0
    t_hand = 400e3 * j_motor_side / (j_motor_side + 90000.0)
    tau_hand = 16 * t_hand / (math.pi * 0.4**3)
    assert tau_hand == pytest.approx(19.92e6, rel=1e-3)
    np.testing.assert_allclose(d["stress"]["drum shaft"], tau_hand, rtol=5e-4)
    v = [r for r in d["verdicts"] if r["item"] == "drum shaft"]
    assert v and not v[0]["pass"]
    assert v[0]["worst"] == pytest.approx(tau_hand, rel=5e-4)


def test_rationalise_orders_of_the_harmonic_series():
    assert rationalise(1 / 60) == Fraction(1, 60)
    assert rationalise(1 / 60 * (1 + 1e-14)) == Fraction(1, 60)  # float noise
    assert rationalise(4 / 2.87) == Fraction(400, 287)  # blade order behind a 2.87 gear
    assert rationalise(2.5) == Fraction(5, 2)
    assert rationalise(3.333) == Fraction(3333, 1000)   # typed as is: taken as typed
    assert rationalise(math.nan) is None
    assert common_cycle([0.5, 1.0, 1 / 60]) == (60, pytest.approx(np.array([30, 60, 1])))
    assert extremes(np.array([1.0, 1.0]), [1.0, math.pi]).bounded


def _closed_form_k2(a1, a2):
    """a1 cos t + a2 cos 2t (a1, a2 > 0): max a1 + a2 (t = 0); min at cos t = -a1/(4 a2)
    if a1 < 4 a2 (value -a2 - a1^2 / (8 a2)), else a2 - a1 (t = pi)."""
    mn = -a2 - a1**2 / (8 * a2) if a1 < 4 * a2 else a2 - a1
    return a1 + a2, mn


@pytest.mark.parametrize("base", [1.0, 0.5, 1 / 60, 100 / 287])
def test_two_orders_ratio_two_closed_form(base):
    """Orders (n, 2n) for n = 1, 1/2, 1/60, 100/287: the waveform in t = n phi is
    a1 cos t + a2 cos 2t over a cycle of 1, 2, 60, 287 revolutions."""
    a1, a2 = 1.0, 0.6
    hi, lo = _closed_form_k2(a1, a2)
    ex = extremes(np.array([[a1, a2]], complex), [base, 2 * base])
    assert not ex.bounded
    assert ex.cycle_revolutions == {1.0: 1, 0.5: 2, 1 / 60: 60, 100 / 287: 287}[base]
    assert ex.hi[0] == pytest.approx(hi, rel=1e-12)
    assert ex.lo[0] == pytest.approx(lo, rel=1e-12)
    amp = synthesised_amplitude(np.array([[a1, a2]], complex), [base, 2 * base])
    assert amp[0] == pytest.approx((hi - lo) / 2, rel=1e-12)


@pytest.mark.parametrize("p", [0.0, 0.7, 2.0, math.pi])
def test_same_order_twice_with_phase(p):
    """a1 cos x + a2 cos(k x + p) with k = 1 (k = 1 up to float noise): the sum is one
    harmonic of amplitude |a1 + a2 exp(i p)|."""
    a1, a2 = 1.0, 0.45
    exact = abs(a1 + a2 * np.exp(1j * p))
    for k in (1.0, 1.0 + 1e-15):
        ex = extremes(np.array([a1, a2 * np.exp(1j * p)]), [1.0, k])
        assert ex.amplitude == pytest.approx(exact, rel=1e-12)


def test_seven_thirds_reaches_sum():
    """a1 cos x + a2 cos(7x/3): both peak at x = 0 and dip together at x = 3 pi (the
    cycle is 3 revolutions), so the combined amplitude is a1 + a2."""
    ex = extremes(np.array([2.0, 0.3]), [1.0, 7 / 3])
    assert ex.cycle_revolutions == 3
    assert ex.hi == pytest.approx(2.3, rel=1e-12) and ex.lo == pytest.approx(-2.3, rel=1e-12)


def test_incommensurate_orders_are_bounded_and_flagged():
    """Orders 1 and sqrt 2 have no common period: the bound sum |a_k|, which is also the
    supremum (Kronecker), flagged."""
    a = np.array([[1.0, 0.5j]])
    ex = extremes(a, [1.0, math.sqrt(2)])
    assert ex.bounded  # (sqrt 2 ~ 47321/33461 to 1e-9: no cycle short enough)
    assert ex.amplitude[0] == pytest.approx(1.5, rel=1e-15)
    # a long sampling never exceeds the bound
    phi = np.linspace(0, 2000 * np.pi, 2_000_001)
    w = np.real(np.exp(1j * np.outer(phi, [1.0, math.sqrt(2)])) @ a[0])
    assert w.max() <= 1.5 and w.max() > 1.49


def test_both_users_agree_and_match_brute_force():
    """Random phasors, orders 1/60, 1/2, 1, 3, 100/287 (cycle lcm(60, 2, 287) = 17,220
    revolutions: 51,660 periods of order 3 -> beyond the sampling bound, so take a
    smaller set for the exact check) and the two callers on the same data."""
    rng = np.random.default_rng(11)
    orders = np.array([1 / 60, 0.5, 1.0, 7 / 3])  # cycle 60 rev, h_max = 140
    a = rng.normal(size=(3, 4)) + 1j * rng.normal(size=(3, 4))
    tr = Train("s", [Inertia("J", 1.0)], [Shaft("k", "J", "ground", 1e4)])
    s = torsion.assemble(tr)
    speeds = np.array([10.0, 20.0, 30.0])
    w = np.outer(speeds, orders)
    F = (a * (1e4 - w**2))[..., None]
    r = harmonic_response(s, HarmonicLoad(speeds, orders, F, s.stations))
    syn = r.synthesis("angle")
    assert syn.cycle_deg == 360.0 * 60 and not syn.bounded
    amp_c = synthesised_amplitude(r.angle, orders)
    np.testing.assert_allclose(syn.amplitude, amp_c, rtol=1e-12)
    # brute force over the 60-revolution cycle: 2e6 points, sampling error below
    # (h n_max)^2 / 8 * sum|a| ~ 2e-8 relative (h = 120 pi / 2e6)
    phi = np.linspace(0, 120 * np.pi, 2_000_000, endpoint=False)
    wave = np.real(np.exp(1j * np.outer(phi, orders)) @ a.T)
    brute = 0.5 * (wave.max(axis=0) - wave.min(axis=0))
    np.testing.assert_allclose(syn.amplitude[:, 0], brute, rtol=1e-7)
    assert np.all(syn.amplitude[:, 0] >= brute * (1 - 1e-12))


def test_cycle_too_long_is_bounded_not_truncated():
    """Orders 3 and 100/287 + 1/60: the common cycle (17,220 revolutions, 51,660
    periods of order 3) exceeds the sampling bound: the sum bound, flagged."""
    orders = [3.0, 100 / 287, 1 / 60]
    ex = extremes(np.array([1.0, 2.0, 0.5]), orders)
    assert ex.bounded and ex.cycle_revolutions == 17220
    assert ex.amplitude == pytest.approx(3.5)
