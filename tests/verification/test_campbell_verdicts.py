"""Campbell verdicts an engineer can sign (issue 9, items 1 and 13).

* Significance does not depend on where the sweep starts, and a crossing whose modal
  excitation is numerically zero is never significant.
* Margins are checked for every critical speed inside the margin band, also when it
  lies past the end of the sweep (reproducer F5).
* A typed order (3.333) is taken for the source's order (10/3) within 0.1 %, and
  ``torsion response --orders`` does not silently return zeros (reproducer F6).

References are hand calculations: single-degree-of-freedom and symmetric-chain
natural frequencies, the separation margin by its definition, and order ratios.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.analysis.campbell import EXCITATION_FLOOR, campbell
from torsion.cli import main
from torsion.excitation import Operating
from torsion.excitation.evaluation import ORDER_RTOL, match_orders
from torsion.units import RPM

HERE = Path(__file__).parent
F5 = HERE.parent / "data" / "F5_campbell_sweep_edge.toml"
F6 = HERE.parent / "data" / "F6_orders_typed_rounded.toml"

# One inertia on a grounded spring: w = sqrt(k / J) = 167.55 rad/s (26.667 Hz), so the
# 1x critical speed is 1600 rpm and the 3x one 533.3 rpm.
SDOF = """
[model]
name = "sdof, two orders"
[[inertia]]
name = "A"
inertia = 1.0
[[shaft]]
name = "k"
from = "A"
to = "ground"
stiffness = 28074.0
[[excitation]]
type = "harmonic"
at = "A"
order = 3
amplitude = "100 N*m"
[[excitation]]
type = "harmonic"
at = "A"
order = 1
amplitude = "1 N*m"
"""


def test_significance_does_not_depend_on_the_sweep_start():
    """The weak 1x crossing at 1600 rpm (3.2 % above the range) against the strong 3x
    crossing at 533 rpm: 1 N*m / 100 N*m on the same mode, whether or not the sweep
    reaches down to 533 rpm.  (Before: relative to the same mode's strongest crossing
    *in the sweep*, so from 800 rpm the 1x crossing was the strongest, 1.0, and the
    verdict flipped to FAIL.)"""
    m = torsion.loads(SDOF)
    results = []
    for lo in (0.0, 800.0):
        op = Operating((lo * RPM, 1800 * RPM), (1450 * RPM, 1550 * RPM), 10.0)
        results.append(campbell(m, operating=op))
    (c0,) = [c for c in results[0].crossings if c.order == 1]
    (c8,) = [c for c in results[1].crossings if c.order == 1]
    w = math.sqrt(28074.0)
    assert c0.speed == pytest.approx(w, rel=1e-12) and c8.speed == c0.speed
    # same mode: the vibratory torques are in the ratio of the modal forces, 1/100
    assert c0.relative_strength == pytest.approx(0.01, rel=1e-9)
    assert c8.relative_strength == pytest.approx(c0.relative_strength, rel=1e-12)
    assert not c0.significant and not c8.significant
    assert results[0].passed is True and results[1].passed is True
    # the reference is the 3x crossing, also when it is below the sweep
    for r in results:
        ref = r.significance["reference"]
        assert (ref["mode"], ref["order"]) == (1, 3.0)
        assert ref["speed_rpm"] == pytest.approx(w / 3 / RPM, rel=1e-12)
        assert r.significance["interval_rpm"] == pytest.approx([0.0, 1550 * 1.1])


# Three equal inertias on two equal shafts, free-free: mode 1 (w^2 = k/J) is
# antisymmetric with a node exactly at the middle inertia B, mode 2 (w^2 = 3 k/J)
# symmetric.  A torque at B cannot excite mode 1.
SYMMETRIC = """
[model]
name = "symmetric three-mass"
reference = "A"
[[inertia]]
name = "A"
inertia = 2.0
[[inertia]]
name = "B"
inertia = 2.0
[[inertia]]
name = "C"
inertia = 2.0
[[shaft]]
name = "ab"
from = "A"
to = "B"
stiffness = 5e4
[[shaft]]
name = "bc"
from = "B"
to = "C"
stiffness = 5e4
[[excitation]]
type = "harmonic"
at = "B"
order = 1
amplitude = "100 N*m"
[operating]
sweep = ["0 rpm", "2000 rpm"]
range = ["1450 rpm", "1550 rpm"]
margin = 10
"""


def test_numerically_zero_excitation_is_never_significant():
    """Mode 1's 1x critical speed (1509.6 rpm) is in the range, mode 2's (2614.7 rpm)
    beyond the margin band: the only crossing in the reference interval is the one the
    source cannot excite, so it is its own reference (relative 1.0); the absolute floor
    still makes it not significant.  (Before: relative 1.0, significant, FAIL.)"""
    m = torsion.loads(SYMMETRIC)
    r = campbell(m)
    w1 = math.sqrt(5e4 / 2.0)
    (c,) = r.crossings
    assert c.mode == 1 and c.speed == pytest.approx(w1, rel=1e-9)
    assert c.in_operating_range
    assert c.strength <= EXCITATION_FLOOR * 100.0    # exactly 0 by symmetry
    assert not c.significant
    assert r.margins[0].passed is False and r.margins[0].significant is False
    assert r.passed is True
    # with a sweep to mode 2's critical speed, mode 2 is the reference and significant
    r2 = campbell(m, operating=m.operating.replace(sweep=(0.0, 3000 * RPM)))
    c2 = [x for x in r2.crossings if x.mode == 2][0]
    assert c2.speed == pytest.approx(math.sqrt(3) * w1, rel=1e-9)
    assert c2.significant and c2.strength == pytest.approx(100.0 * 1.0, rel=1e-9)


def test_f5_critical_speed_past_the_sweep_end_is_checked():
    """F5: N_c = 60 sqrt(k/J) / (2 pi) = 1600.01 rpm, sweep to 1560 rpm, range to 1550
    rpm: margin (1600.01 - 1550) / 1550 = 3.23 % < 10 %: FAIL."""
    m = torsion.load_model(F5)
    r = campbell(m)
    nc = math.sqrt(28074.0) / RPM
    (g,) = r.margins
    assert g.critical_speed / RPM == pytest.approx(nc, rel=1e-12)
    assert g.margin_percent == pytest.approx((nc - 1550) / 1550 * 100, rel=1e-9)
    assert g.margin_percent == pytest.approx(3.2266, abs=1e-4)
    assert g.side == "above" and not g.passed and g.significant
    assert r.passed is False
    (c,) = r.crossings
    assert c.in_sweep is False
    # the same verdict with a sweep that reaches the critical speed
    r2 = campbell(m, operating=m.operating.replace(sweep=(0.0, 1800 * RPM)))
    assert [g.margin_percent for g in r2.margins] == pytest.approx([g.margin_percent])
    assert r2.passed is False and r2.crossings[0].in_sweep


def test_f5_cli(capsys):
    assert main(["campbell", str(F5), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["pass"] is False
    assert [round(g["margin_percent"], 2) for g in d["margins"]] == [3.23]


def test_match_orders_tolerance():
    """0.1 % of the order: 3.333 (0.01 % off 10/3) and 3.331 (0.07 % off) match, 3.32
    (0.4 % off) does not and names 10/3 as the nearest."""
    m, near = match_orders([3.333, 3.331, 3.32, 1.0005], [1.0, 10 / 3])
    assert m[0] == m[1] == 10 / 3 and np.isnan(m[2]) and m[3] == 1.0
    assert near[2] == 10 / 3
    assert ORDER_RTOL == 1e-3


def test_f6_typed_order_matches_the_pump_order():
    """F6: 5 vanes on the pump behind a 1.5:1 reduction: order 5 / 1.5 = 10/3 of the
    engine speed.  Typed 3.333 is that order; the second mode's critical speed is 5.0 %
    above the range and significant: FAIL.  (Before: zero strength, PASS.)"""
    m = torsion.load_model(F6)
    r = campbell(m)
    # (the load rounds orders to 1e-9, see torsion.excitation.evaluate)
    assert r.orders.tolist() == pytest.approx([5 / 1.5], rel=1e-9)
    assert r.order_matching[0]["typed"] == 3.333
    assert r.order_matching[0]["order"] == r.orders[0]
    modes = torsion.natural_modes(torsion.assemble(m.train))
    nc = modes.omega / (5 / 1.5) / RPM
    assert [c.speed / RPM for c in r.crossings] == pytest.approx(nc, rel=1e-9)
    assert all(c.strength > 0 for c in r.crossings)
    g = {x.mode: x for x in r.margins}
    # 1e-8: the load rounds orders to 1e-9, which the margin (of N_c - 1600) amplifies
    assert g[2].margin_percent == pytest.approx((nc[1] - 1600) / 1600 * 100, rel=1e-8)
    assert g[2].margin_percent == pytest.approx(4.993, abs=1e-3)
    assert g[2].significant and not g[2].passed
    assert r.passed is False


def test_f6_unmatched_typed_order_is_checked_not_dropped():
    """An order no source makes (3.2, 4 % off 10/3) has no strength: it is checked
    like a hand-given order (significant), and the nearest source order is reported."""
    m = torsion.load_model(F6)
    r = campbell(m, orders=(3.2,))
    (mt,) = r.order_matching
    assert mt["order"] is None and mt["nearest_source_order"] == pytest.approx(10 / 3)
    assert all(c.strength is None and c.significant for c in r.crossings)


def test_f6_response_typed_order_not_zero(capsys):
    """``response --orders 3.333`` equals the response to the source's own order
    (before: all zeros); an order no source makes is refused with the nearest."""
    assert main(["response", str(F6), "--orders", "3.333", "--json", "--points", "31"]) == 0
    typed = json.loads(capsys.readouterr().out)
    assert main(["response", str(F6), "--json", "--points", "31"]) == 0
    full = json.loads(capsys.readouterr().out)
    assert typed["orders"] == pytest.approx([10 / 3], rel=1e-9)
    assert full["orders"] == typed["orders"]
    # the source makes one order only, so the typed selection is the whole response
    for name in ("input", "pump shaft"):
        a = np.array(typed["elements"][name], dtype=float)
        b = np.array(full["elements"][name], dtype=float)
        np.testing.assert_array_equal(a, b)
        assert np.nanmax(a) > 1.0   # N*m: not the zeros of before
    rc = main(["response", str(F6), "--orders", "3.2"])
    err = capsys.readouterr().err
    assert rc == 2 and "--orders" in err and "3.2" in err and "nearest is 3.33333" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("ja,jb", [(1.0, 1.0), (1.0, 3.0), (5.0, 0.5)])
def test_resonant_torque_per_unit_magnifier_closed_form(ja, jb):
    """The measure behind the relative strength, for a torque F at A of a free-free
    two-mass train: at a unit dynamic magnifier the shaft carries the torque that
    accelerates B, F J_B / (J_A + J_B) (quasi-static share; with Q it is Q times
    that).  For one inertia on a grounded spring it is F itself."""
    text = f"""
[[inertia]]
name = "A"
inertia = {ja}
[[inertia]]
name = "B"
inertia = {jb}
[[shaft]]
name = "s"
from = "A"
to = "B"
stiffness = 4e4
[[excitation]]
type = "harmonic"
at = "A"
order = 2
amplitude = "50 N*m"
[operating]
sweep = ["0 rpm", "6000 rpm"]
"""
    (c,) = campbell(torsion.loads(text)).crossings
    assert c.torque == pytest.approx(50.0 * jb / (ja + jb), rel=1e-12)
    assert c.speed == pytest.approx(math.sqrt(4e4 * (1 / ja + 1 / jb)) / 2, rel=1e-12)
    sdof = torsion.loads(SDOF + '[operating]\nsweep = ["0 rpm", "2000 rpm"]\n')
    t = {c.order: c.torque for c in campbell(sdof).crossings}
    assert t == pytest.approx({3.0: 100.0, 1.0: 1.0}, rel=1e-12)
