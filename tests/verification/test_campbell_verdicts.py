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
from torsion.analysis.campbell import (
    ELEMENT_FLOOR,
    EXCITATION_FLOOR,
    _per_element,
    campbell,
)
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


# A light crank throw A on a crank shaft to a flywheel B, a soft coupling to a heavy
# load C (free-free).  The coupling mode (w1 = 33 rad/s) carries the whole train's
# inertia torque through the coupling; the crank shaft only accelerates A in it.  The
# crank mode (w2 = 942 rad/s) twists the crank shaft and meets order 6 at 1500 rpm.
J_A, J_B, J_C, K_S, K_C = 0.01, 1.0, 10.0, 9000.0, 1000.0
MASKING = f"""
[model]
name = "soft coupling, stiff crank"
reference = "A"
[[inertia]]
name = "A"
inertia = {J_A}
[[inertia]]
name = "B"
inertia = {J_B}
[[inertia]]
name = "C"
inertia = {J_C}
[[shaft]]
name = "crank"
from = "A"
to = "B"
stiffness = {K_S}
[[shaft]]
name = "coupling"
from = "B"
to = "C"
stiffness = {K_C}
[[excitation]]
type = "harmonic"
at = "A"
order = 1
amplitude = "5000 N*m"
[[excitation]]
type = "harmonic"
at = "A"
order = 6
amplitude = "10 N*m"
[operating]
sweep = ["0 rpm", "2000 rpm"]
range = ["1450 rpm", "1550 rpm"]
margin = 10
orders = [1, 6]    # order 6 is 0.2 % of order 1: below the default order selection
"""


def _three_mass_torques(order_amp):
    """Closed form for the free-free chain A -ks- B -kc- C: the elastic roots of
    lam^2 J_A J_B J_C - lam [ks J_C (J_A + J_B) + kc J_A (J_B + J_C)]
    + ks kc (J_A + J_B + J_C) = 0, the shape from A (phi_A = 1,
    phi_B = 1 - J_A lam / ks, phi_C = kc phi_B / (kc - J_C lam)), and the element
    torques at a unit dynamic magnifier |k_e dphi_e| |F phi_A| / (lam sum J phi^2) for
    a torque F at A.  Returns ``{(order, mode): (speed, {element: torque})}``."""
    a = J_A * J_B * J_C
    b = K_S * J_C * (J_A + J_B) + K_C * J_A * (J_B + J_C)
    c = K_S * K_C * (J_A + J_B + J_C)
    lams = sorted([(b - math.sqrt(b * b - 4 * a * c)) / (2 * a),
                   (b + math.sqrt(b * b - 4 * a * c)) / (2 * a)])
    out = {}
    for mode, lam in enumerate(lams, start=1):
        pa, pb = 1.0, 1.0 - J_A * lam / K_S
        pc = K_C * pb / (K_C - J_C * lam)
        mr = J_A * pa**2 + J_B * pb**2 + J_C * pc**2
        for order, amp in order_amp.items():
            g = abs(amp * pa) / (lam * mr)
            out[(order, mode)] = (math.sqrt(lam) / order,
                                  {"crank": abs(K_S * (pa - pb)) * g,
                                   "coupling": abs(K_C * (pb - pc)) * g})
    return out


def test_soft_coupling_mode_does_not_mask_a_stiff_crank_mode():
    """Per element: the crank mode's order-6 crossing at 1500 rpm loads the crank shaft
    with 9.9 N*m per unit Q, 0.22 of the most the crank shaft sees in the reference
    set (45 N*m, the coupling mode's 1st order at 315 rpm); against the train's
    largest (4547 N*m in the coupling at that crossing) it is 0.0022, which the old
    rule (largest over elements and over the train) called not significant, PASS.
    The crossing is in the range: significant, margin 0, FAIL."""
    m = torsion.loads(MASKING)
    r = campbell(m)
    hand = _three_mass_torques({1.0: 5000.0, 6.0: 10.0})
    band_top = 1550 * 1.1 * RPM
    ref = {k: v for k, v in hand.items() if v[0] <= band_top}
    assert set(ref) == {(1.0, 1), (6.0, 1), (6.0, 2)}    # (1, 2) is at 9000 rpm
    # element references: largest per element over the reference set
    e_ref = {e: max(t[e] for _, t in ref.values()) for e in ("crank", "coupling")}
    old_ref = max(max(t.values()) for _, t in ref.values())
    by = {(c.order, c.mode): c for c in r.crossings}
    crank = by[(6.0, 2)]
    sp, t = hand[(6.0, 2)]
    # closed form against the eigen-solver path: 1e-9 (round-off of the modal solve)
    assert crank.speed == pytest.approx(sp, rel=1e-9)
    assert crank.torque == pytest.approx(max(t.values()), rel=1e-9)
    assert crank.element == "crank"
    expect = max(t[e] / e_ref[e] for e in e_ref)
    assert expect == pytest.approx(t["crank"] / e_ref["crank"], rel=1e-12)
    assert crank.relative_strength == pytest.approx(expect, rel=1e-9)
    # the old rule masks it; the per-element one does not
    assert max(t.values()) / old_ref < 0.01
    assert crank.relative_strength > 0.2 and crank.significant
    (g,) = [x for x in r.margins if (x.order, x.mode) == (6.0, 2)]
    assert g.side == "inside" and g.significant and not g.passed
    assert r.passed is False
    # every crossing: relative strength = largest per-element ratio (closed form)
    for (order, mode), c in by.items():
        sp, t = hand[(order, mode)]
        assert c.relative_strength == pytest.approx(
            max(t[e] / e_ref[e] for e in e_ref), rel=1e-9)
    sg = r.significance
    assert sg["element_floor"] == 1e-3
    assert sg["reference"]["element"] == "coupling"
    assert sg["reference"]["resonant_torque_n_m_per_q"] == pytest.approx(old_ref, rel=1e-9)
    assert sg["element_references"]["crank"]["resonant_torque_n_m_per_q"] == \
        pytest.approx(e_ref["crank"], rel=1e-9)
    assert (sg["element_references"]["crank"]["mode"],
            sg["element_references"]["crank"]["order"]) == (1, 1.0)
    # and it does not depend on where the sweep starts
    r2 = campbell(m, operating=m.operating.replace(sweep=(1000 * RPM, 2000 * RPM)))
    (c2,) = [c for c in r2.crossings if (c.order, c.mode) == (6.0, 2)]
    assert c2.relative_strength == pytest.approx(crank.relative_strength, rel=1e-12)
    assert c2.element == "crank" and r2.passed is False


def test_element_floor_drops_an_element_only_round_off_loads():
    """The rule on arrays: element 2 carries round-off (1e-16 of the others) in both
    modes, in a ratio of its own.  Its reference is 1e-16 of the largest element's,
    below the 1e-3 floor: it is not used, and mode 2's relative strength is that of
    the real elements (by hand: element 0 sees 2.0 and 0.5 N*m per unit gain in modes
    1 and 2 at gains 1 and 0.1, so its reference is 2.0 and mode 2 gives 0.5 / 2.0 per
    unit gain; element 1 gives 0.1 / 1.0).  Without the floor, the round-off ratio
    (3e-16 / 1e-16) would set it."""
    kt = np.array([[2.0, 0.5], [1.0, 0.1], [1e-16, 3e-16]])
    ref_mode, ref_gain = np.array([0, 1, 0]), np.array([1.0, 0.1, 0.3])
    best, load, e_ref, r_mode, e_mode = _per_element(kt, ref_mode, ref_gain)
    assert best.tolist() == [0, 1]
    np.testing.assert_allclose(e_ref, [2.0, 1.0, 1e-16], rtol=1e-15)
    np.testing.assert_allclose(r_mode, [2.0 / 2.0, 0.5 / 2.0], rtol=1e-15)
    assert e_mode.tolist() == [0, 0]
    # without the floor the round-off element decides mode 2 (3e-16 / 1e-16 = 3)
    _, _, _, r0, e0 = _per_element(kt, ref_mode, ref_gain, element_floor=0.0)
    assert e0[1] == 2 and r0[1] == pytest.approx(3.0)
    assert ELEMENT_FLOOR == 1e-3


# Five masses symmetric about B (A1 A2 B C2 C1) with a disc D on B, driven by equal
# and opposite torques at A1 and C1: only the antisymmetric modes (B and D at rest)
# are excited, so shaft "bd" carries round-off in every excited crossing.
ANTISYMMETRIC = """
[model]
name = "antisymmetric drive"
reference = "A1"
""" + "".join(f"""[[inertia]]
name = "{n}"
inertia = {j}
""" for n, j in [("A1", 1.0), ("A2", 1.0), ("B", 1.0), ("C2", 1.0), ("C1", 1.0),
                 ("D", 0.5)]) + "".join(f"""[[shaft]]
name = "{n}"
from = "{a}"
to = "{b}"
stiffness = {k}
""" for n, a, b, k in [("a12", "A1", "A2", 1e5), ("a2b", "A2", "B", 2e5),
                       ("bc2", "B", "C2", 2e5), ("c21", "C2", "C1", 1e5),
                       ("bd", "B", "D", 3e5)]) + "".join(f"""[[excitation]]
type = "harmonic"
at = "{at}"
order = {o}
amplitude = "{a} N*m"
phase = "{ph} deg"
""" for o, a in [(1, 100.0), (3, 0.1)] for at, ph in [("A1", 0), ("C1", 180)]) + """
[operating]
sweep = ["0 rpm", "12000 rpm"]
range = ["9000 rpm", "10000 rpm"]
margin = 10
orders = [1, 3]
"""


def test_an_element_only_round_off_loads_does_not_judge():
    """Antisymmetric modes 1 and 3 (2311 and 5580 rpm at order 1) are excited, the
    symmetric ones not (their excitation is below the 1e-9 floor).  Per element,
    shaft "bd" (round-off, ~1e-15 of the largest) is never used: the order-1 crossing
    of mode 3 has 0.172 of mode 1's, in every loaded shaft the same ratio, by the
    symmetry of the antisymmetric modes (A1 A2 against a fixed B: each shaft's ratio
    is that of the two modes' gains and twists, not of round-off); the symmetric
    crossings have relative strengths at round-off level."""
    r = campbell(torsion.loads(ANTISYMMETRIC))
    modes = torsion.natural_modes(torsion.assemble(torsion.loads(ANTISYMMETRIC).train))
    kt = np.abs(modes.element_stiffness[:, None] * modes.twist)
    bd = modes.elements.index("bd")
    anti = [0, 2]      # modes 1 and 3: B and D at rest
    assert kt[bd, anti].max() < 1e-12 * kt[:, anti].max()
    assert "bd" not in r.significance["element_references"]
    assert all(c.element != "bd" for c in r.crossings)
    by = {(c.order, c.mode): c for c in r.crossings}
    assert by[(1.0, 1)].relative_strength == pytest.approx(1.0, rel=1e-12)
    assert by[(3.0, 1)].relative_strength == pytest.approx(1e-3, rel=1e-9)
    for mode in (2, 4):
        assert by[(1.0, mode)].relative_strength < 1e-10
        assert not by[(1.0, mode)].significant
    assert not by[(3.0, 1)].significant and by[(1.0, 3)].significant


def _geared(r):
    """Motor M on a high-speed shaft to pinion P, a rigid r:1 reduction to G, a
    low-speed shaft to load L; inertias and the low-speed stiffness scale with r^2, so
    the train referred to the motor shaft is the same for every r (M 1, P+G 1, L 2
    kg*m^2; 4e5 and 1e4 N*m/rad) and the low-speed shaft carries r times its referred
    torque."""
    return torsion.loads(f"""
[model]
name = "reduction {r}"
reference = "M"
[[inertia]]
name = "M"
inertia = 1.0
[[inertia]]
name = "P"
inertia = 0.5
[[inertia]]
name = "G"
inertia = {0.5 * r * r}
[[inertia]]
name = "L"
inertia = {2.0 * r * r}
[[shaft]]
name = "hs"
from = "M"
to = "P"
stiffness = 4e5
[[gear]]
name = "g"
from = "P"
to = "G"
ratio = {r}
[[shaft]]
name = "ls"
from = "G"
to = "L"
stiffness = {1e4 * r * r}
[[excitation]]
type = "harmonic"
at = "M"
order = 1
amplitude = "100 N*m"
[[excitation]]
type = "harmonic"
at = "M"
order = 2
amplitude = "100 N*m"
[operating]
sweep = ["0 rpm", "10000 rpm"]
range = ["4300 rpm", "5000 rpm"]
margin = 10
""")


def test_element_floor_compares_torques_referred_to_one_shaft():
    """Behind a 3000:1 reduction the low-speed shaft carries 1.5e5 N*m per unit Q in
    the load mode, the high-speed shaft at most 49 N*m (3.3e-4 of it: below the 1e-3
    floor as a bare torque, 0.98 of it referred to the motor shaft, as power).  So the
    relative strengths are those of the same train without a gear (r = 1): the
    high-speed mode's order-2 crossing at 4284 rpm is its shaft's reference (1.0),
    significant, 0.37 % below the range: FAIL.  (The largest-over-the-train rule gave
    it 1875 / 151875 = 0.012: not significant, PASS.)"""
    one, big = campbell(_geared(1.0)), campbell(_geared(3000.0))
    for a, b in zip(one.crossings, big.crossings, strict=True):
        assert (a.order, a.mode, a.element) == (b.order, b.mode, b.element)
        assert b.speed == pytest.approx(a.speed, rel=1e-9)
        assert b.relative_strength == pytest.approx(a.relative_strength, rel=1e-9)
    refs = {e: v["resonant_torque_n_m_per_q"] for e, v in
            big.significance["element_references"].items()}
    refs1 = {e: v["resonant_torque_n_m_per_q"] for e, v in
             one.significance["element_references"].items()}
    assert refs["hs"] == pytest.approx(refs1["hs"], rel=1e-9)
    assert refs["ls"] == pytest.approx(3000.0 * refs1["ls"], rel=1e-9)
    assert refs["hs"] / refs["ls"] < ELEMENT_FLOOR
    (c,) = [x for x in big.crossings if (x.order, x.mode) == (2.0, 2)]
    assert c.element == "hs" and c.relative_strength == pytest.approx(1.0, rel=1e-12)
    assert c.significant and big.passed is False
    assert c.torque / big.significance["reference"]["resonant_torque_n_m_per_q"] < 0.02


CAR = HERE.parent / "data" / "car-i4-dmf.toml"


def test_car_dmf_mode_does_not_mask_the_crank_mode():
    """The car (I4, rubber damper, DMF, 3rd gear, range 1000-6000 rpm, margin 5 %):
    the train's largest resonant torque is the DMF mode's order 2 at 219 rpm (cranking),
    1750 N*m per unit Q in the half-shafts; mode 5 (crank, 610.6 Hz) meets order 6 at
    N_c = 60 f_5 / 6 = 6105.6 rpm, 1.76 % above the range, with 22 N*m in crank 2-3:
    0.013 of the train's largest (old rule: not significant, PASS), 0.64 of the most
    that shaft sees (per element: significant, FAIL)."""
    m = torsion.load_model(CAR)
    r = campbell(m)
    (c,) = [x for x in r.crossings if (x.mode, x.order) == (5, 6.0)]
    f5 = r.frequencies[0, 4]
    assert c.speed == pytest.approx(f5 / 6, rel=1e-12)
    assert c.speed / RPM == pytest.approx(6105.6, abs=0.1)
    ref = r.significance["reference"]
    assert (ref["mode"], ref["order"]) == (1, 2.0)
    assert c.torque / ref["resonant_torque_n_m_per_q"] < 0.02      # masked before
    e = r.significance["element_references"][c.element]
    assert c.element.startswith("crank") and (e["mode"], e["order"]) == (1, 2.0)
    # the crossing's torque in its element from the mode shape: the single-mode
    # response scales every element's |k dphi| of mode 5 by one gain, so
    # torque_e = torque * |k dphi|_e / max |k dphi|; over the element's reference
    modes = torsion.natural_modes(torsion.assemble(m.train))
    kt = np.abs(modes.element_stiffness * modes.twist[:, 4])
    t_e = c.torque * kt[modes.elements.index(c.element)] / kt.max()
    assert c.relative_strength == pytest.approx(
        t_e / e["resonant_torque_n_m_per_q"], rel=1e-9)
    assert c.relative_strength > 0.5 and c.significant
    (g,) = [x for x in r.margins if (x.mode, x.order) == (5, 6.0)]
    assert g.margin_percent == pytest.approx((c.speed / RPM - 6000) / 60, rel=1e-9)
    assert g.margin_percent == pytest.approx(1.76, abs=0.01)
    assert g.significant and not g.passed and r.passed is False
