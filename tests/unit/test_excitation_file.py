"""Model-file sections [operating] and [[excitation]]: reading, errors, round trip."""

import math

import numpy as np
import pytest

import torsion
from torsion.errors import ModelFileError
from torsion.excitation import Operating, evaluate, source_types

BASE = """
[model]
reference = "A"
[[inertia]]
name = "A"
inertia = 1
[[inertia]]
name = "GEN"
inertia = 2
[[shaft]]
name = "s"
from = "A"
to = "GEN"
stiffness = 1e5
"""

ISSUE_EXAMPLE = BASE + """
[operating]
sweep = ["0 rpm", "6000 rpm"]
range = ["1450 rpm", "1550 rpm"]
margin = 10

[[excitation]]
type = "harmonic"
at = "GEN"
order = 1
amplitude = "1000 N*m"
phase = "0 deg"
"""

ALL_TYPES = BASE + """
[operating]
sweep = ["0 rpm", "3000 rpm"]
range = ["1500 rpm", "1500 rpm"]
margin = 15
points = 301
orders = [0.5, 1, 2]

[[excitation]]
type = "engine"
at = ["A", "A"]
cycle = 4
bore = "100 mm"
stroke = "120 mm"
rod = "220 mm"
firing_angles = ["0 deg", "360 deg"]
pressure_scale = [1.0, 0.95]
[excitation.tangential_effort]
orders = [0.5, 1, 1.5, 2]
coefficients = [1.0, 1.5, 1.2, 1.0]
relative = true
imep = "18 bar"

[[excitation]]
type = "compressor"
name = "comp"
suction_pressure = "5 bar"
discharge_pressure = "12 bar"
exponent = 1.25
[[excitation.throw]]
at = "GEN"
bore = "200 mm"
stroke = "100 mm"
rod = "400 mm"
piston_rod = "40 mm"
unloaded = ["crank"]
[[excitation.throw]]
at = "GEN"
crank_angle = "90 deg"
bore = "200 mm"
stroke = "100 mm"
rod = "400 mm"
action = "head"

[[excitation]]
type = "propeller"
at = "GEN"
blades = 5
fractions = [0.05]
rated_power = "1 MW"
rated_speed = "300 rpm"

[[excitation]]
type = "ripple"
at = "GEN"
orders = [12, 24]
amplitudes = [0.01, "5 N*m"]
rated_torque = "1000 N*m"

[[excitation]]
type = "vfd"
at = "GEN"
pole_pairs = 2
amplitudes = ["20 N*m", "8 N*m"]
line_frequency = "50 Hz"

[[excitation]]
type = "cardan"
at = "GEN"
angle = "8 deg"
torque = "500 N*m"

[[excitation]]
type = "motor_startup"
at = "GEN"
line_frequency = "50 Hz"
pole_pairs = 2
slip = [1.0, 0.5, 0.0]
average = [0.8, 1.2, 0.2]
pulsating = [0.5, 0.3, 0.1]
rated_torque = "2000 N*m"

[[excitation]]
type = "short_circuit"
at = "GEN"
kind = "line-to-line"
x_subtransient = 0.15
rated_apparent_power = "2 MW"
pole_pairs = 2
line_frequency = "50 Hz"
armature_time_constant = "0.1 s"
"""


def test_issue_example():
    m = torsion.loads(ISSUE_EXAMPLE)
    op = m.operating
    assert isinstance(op, Operating)
    assert op.sweep == pytest.approx((0.0, 6000 * 2 * math.pi / 60))
    assert op.range == pytest.approx((1450 * math.pi / 30, 1550 * math.pi / 30))
    assert op.margin == 10.0 and op.points == 601 and op.orders is None
    g = op.speed_grid()
    assert len(g) == 601 and g[0] == 0 and g[-1] == pytest.approx(op.sweep[1])
    (src,) = m.excitations
    assert src.type == "harmonic" and src.at == "GEN" and src.amplitude == 1000.0
    load = evaluate(m, torsion.assemble(m.train), g[:5])
    assert load.torque.shape == (5, 1, 2)
    assert load.labels == ("1",)


def test_every_type_reads_and_round_trips():
    m = torsion.loads(ALL_TYPES)
    assert [s.type for s in m.excitations] == [
        "engine", "compressor", "propeller", "ripple", "vfd", "cardan", "motor_startup",
        "short_circuit"]
    assert set(source_types()) >= {s.type for s in m.excitations} | {"harmonic"}
    text = torsion.dumps(m)
    m2 = torsion.loads(text)
    assert m2 == m
    # written back from the fields (SI, read back exactly), saved again identically
    assert 'type = "compressor"' in text and torsion.dumps(m2) == text
    assert m.operating.orders == (0.5, 1.0, 2.0) and m.operating.points == 301
    # "50 Hz" supply frequencies are cycles per second
    assert m.excitations[6].line_frequency == pytest.approx(50.0)
    assert m.excitations[4].line_frequency == pytest.approx(50.0)
    assert m.excitations[7].base_torque == pytest.approx(2e6 / (2 * math.pi * 50 / 2))
    sys = torsion.assemble(m.train)
    load = evaluate(m, sys, [100.0, 150.0])
    assert np.all(np.isfinite(load.torque))


def test_relative_tangential_effort_uses_mean_tangential_pressure():
    m = torsion.loads(ALL_TYPES)
    te = m.excitations[0].pressure
    # four-stroke: p_tm = imep / (2 pi)
    assert te.coefficients[1] == pytest.approx(1.5 * 18e5 / (2 * math.pi))


def test_ripple_fraction_and_torque():
    m = torsion.loads(ALL_TYPES)
    assert m.excitations[3].amplitudes == pytest.approx((10.0, 5.0))


def test_operating_object_made_in_python_saves():
    m = torsion.Model(torsion.loads(BASE).train,
                      operating=Operating((0.0, 300.0), (100.0, 120.0), 12.0))
    m2 = torsion.loads(torsion.dumps(m))
    assert m2.operating == m.operating


def test_csv_card_relative_to_model_file(tmp_path):
    (tmp_path / "cards").mkdir()
    rows = "\n".join(f"{a},{1 + 60 * math.exp(-((a - 10) / 25) ** 2):.5f}"
                     for a in range(-360, 360, 2))
    (tmp_path / "cards" / "p.csv").write_text("angle,pressure\n" + rows)
    text = BASE + """
[[excitation]]
type = "engine"
at = ["A"]
cycle = 4
bore = "100 mm"
stroke = "120 mm"
rod = "220 mm"
firing_order = [1]
card = "cards/p.csv"
"""
    (tmp_path / "m.toml").write_text(text)
    m = torsion.load_model(tmp_path / "m.toml")
    card = m.excitations[0].pressure
    assert card.pressure_at(math.radians(10)) == pytest.approx(61e5)
    assert torsion.loads(torsion.dumps(m), source=str(tmp_path / "m.toml")) == m


BAD = [
    ("[[excitation]]\ntype = \"harmonc\"\nat = \"GEN\"\norder = 1\namplitude = 1\n",
     r"unknown excitation type 'harmonc' \(did you mean 'harmonic'\?\)"),
    ("[[excitation]]\ntype = \"harmonic\"\nat = \"GEN\"\norder = 1\namplitude = 1\n"
     "amplitud = 2\n", r"key 'amplitud': unknown key \(did you mean 'amplitude'\?\)"),
    ("[[excitation]]\ntype = \"harmonic\"\nat = \"GEM\"\norder = 1\namplitude = 1\n",
     r"no inertia is called 'GEM' \(did you mean 'GEN'\?\)"),
    ("[[excitation]]\ntype = \"harmonic\"\nat = \"GEN\"\norder = 1\namplitude = \"1 m\"\n",
     r"key 'amplitude'.*torque"),
    ("[[excitation]]\ntype = \"harmonic\"\nat = \"GEN\"\norder = -1\namplitude = 1\n",
     r"key 'order': must be positive"),
    ("[excitation]\ntype = \"harmonic\"\n", r"\[\[excitation\]\], not \[excitation\]"),
    ("[operating]\nsweep = [\"0 rpm\"]\n", r"key 'sweep': expected 2 values"),
    ("[operating]\nsweep = [\"100 rpm\", \"10 rpm\"]\n", r"key 'sweep': expected \[low, high\]"),
    ("[operating]\nsweep = [\"0 rpm\", \"10 m\"]\n", r"key 'sweep'.*speed"),
    ("[operating]\nsweep = [\"0 rpm\", \"10 rpm\"]\nmargn = 10\n",
     r"unknown key \(did you mean 'margin'\?\)"),
    ("[operating]\nsweep = [\"0 rpm\", \"10 rpm\"]\norders = [1, -2]\n", r"key 'orders'"),
    ("[operating]\nsweep = [\"0 rpm\", \"10 rpm\"]\nmargin = -5\n", r"key 'margin'"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 3\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n", r"key 'cycle': expected 2"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n", r"give exactly one pressure input"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\", \"A\"]\ncycle = 4\nbore = 0.1\n"
     "stroke = 0.1\nrod = 0.2\nfiring_order = [1, 1]\ncard_angle = [0, 1, 2, 3]\n"
     "card_pressure = [1, 2, 3, 4]\n", r"key 'firing_order'.*once each"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.04\nfiring_order = [1]\ncard_angle = [0, 1, 2, 3]\n"
     "card_pressure = [1, 2, 3, 4]\n", r"key 'rod'.*must exceed"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\ncard = \"nothere.csv\"\n", r"cannot read the card"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\nmisfire = [2]\n[excitation.synthetic]\n"
     "compression_ratio = 15\nimep = \"10 bar\"\n", r"key 'misfire': cylinder 2"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n[excitation.synthetic]\ncompression_ratio = 15\n",
     r"exactly one of 'peak_pressure', 'imep'"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n[excitation.synthetic]\ncompression_ratio = 15\n"
     "imep = \"10 bar\"\nwiebe = 3\n", r"key 'synthetic.wiebe': unknown key"),
    ("[[excitation]]\ntype = \"compressor\"\nsuction_pressure = \"2 bar\"\n"
     "discharge_pressure = \"5 bar\"\nexponent = 1.3\n[[excitation.throw]]\nat = \"A\"\n"
     "bore = 0.2\nstroke = 0.1\nrod = 0.4\naction = \"dubble\"\n",
     r"did you mean 'double'"),
    ("[[excitation]]\ntype = \"compressor\"\n[[excitation.throw]]\nat = \"A\"\n"
     "bore = 0.2\nstroke = 0.1\nrod = 0.4\n", r"key 'suction_pressure': is missing"),
    ("[[excitation]]\ntype = \"ripple\"\nat = \"A\"\norders = [6]\namplitudes = [0.1]\n",
     r"fractions of 'rated_torque'"),
    ("[[excitation]]\ntype = \"cardan\"\nat = \"A\"\nangle = \"95 deg\"\n", r"\[0, 90\)"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n[excitation.synthetic]\ncompression_ratio = 15\n"
     "peak_pressure = \"20 bar\"\n", r"key 'synthetic'.*below the motored peak"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\ncard_angle = [0, 1, 2, 3]\n"
     "card_pressure = [1, 2, 3, 4]\ntiming_offset = [\"2 deg\"]\n",
     r"key 'timing_offset': needs the synthetic pressure model"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n[excitation.synthetic]\ncompression_ratio = 15\n"
     "imep = \"10 bar\"\nrated_power = \"10 kW\"\nrated_speed = \"1500 rpm\"\n",
     r"key 'synthetic.rated_power': give one of 'peak_pressure', 'imep', 'rated_power'"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\n[excitation.synthetic]\ncompression_ratio = 15\n"
     "imep = \"10 bar\"\nmechanical_efficiency = 0.9\n",
     r"key 'synthetic.mechanical_efficiency': goes with the rating"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\ncard_angle = [0, 1, 2, 3]\ncard_pressure = [1, 2, 3, 4]\n"
     "[excitation.synthetic]\ncompression_ratio = 15\nimep = \"10 bar\"\n",
     r"key 'synthetic': give one of 'card', 'card_angle', 'synthetic'"),
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\nfiring_angles = [\"0 deg\"]\n"
     "card_angle = [0, 1, 2, 3]\ncard_pressure = [1, 2, 3, 4]\n",
     r"key 'firing_angles': give one of 'firing_order', 'firing_angles'"),
    ("[[excitation]]\ntype = \"propeller\"\nat = \"A\"\nblades = 4\nfractions = [0.1]\n"
     "rated_speed = \"100 rpm\"\nrated_torque = \"1 kN*m\"\nrated_power = \"100 kW\"\n",
     r"key 'rated_power': give one of 'rated_torque', 'rated_power'"),
    ("[[excitation]]\ntype = \"short_circuit\"\nat = \"A\"\nkind = \"three-phase\"\n"
     "line_frequency = \"50 Hz\"\nx_subtransient = 0.15\narmature_time_constant = 0.1\n"
     "rated_apparent_power = \"1 MW\"\n",
     r"key 'pole_pairs': is needed with 'rated_apparent_power'"),
    ("[[excitation]]\ntype = \"compressor\"\nsuction_pressure = \"2 bar\"\n"
     "discharge_pressure = \"5 bar\"\nexponent = 1.3\n[[excitation.throw]]\nat = \"A\"\n"
     "bore = 0.2\nstroke = 0.1\nrod = 0.4\nhead_card = \"x.csv\"\n"
     "head_card_angle = [0, 1, 2, 3]\nhead_card_pressure = [1, 2, 3, 4]\n",
     r"key 'head_card_angle': give one of 'head_card', 'head_card_angle'"),
    # card units without a CSV card (they used to pass unread)
    ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\nstroke = 0.1\n"
     "rod = 0.2\nfiring_order = [1]\ncard_units = [\"deg\", \"bar\"]\n[excitation.synthetic]\n"
     "compression_ratio = 15\nimep = \"10 bar\"\n", r"key 'card_units': only for a CSV card"),
    # the Hz trap: a bare line frequency would be rad/s, so it is refused
    ("[[excitation]]\ntype = \"vfd\"\nat = \"A\"\npole_pairs = 2\namplitudes = [\"1 N*m\"]\n"
     "line_frequency = 50\n", r"key 'line_frequency': write the unit, e.g. \"50 Hz\""),
]


@pytest.mark.parametrize("extra,message", BAD)
def test_bad_input(extra, message):
    with pytest.raises(ModelFileError, match=message):
        torsion.loads(BASE + extra, source="bad.toml")


def test_error_names_file_and_line():
    text = BASE + "\n[[excitation]]\ntype = \"harmonic\"\nat = \"GEN\"\norder = 1\n" \
                  "amplitude = \"1 kg\"\n"
    with pytest.raises(ModelFileError) as e:
        torsion.loads(text, source="m.toml")
    line = text.splitlines().index("[[excitation]]") + 1
    assert str(e.value).startswith(f"m.toml:{line}: [[excitation]] #1")


def test_csv_bad_row(tmp_path):
    (tmp_path / "p.csv").write_text("angle,p\n0,1\n10,2\n20,x\n30,4\n")
    text = BASE + ("[[excitation]]\ntype = \"engine\"\nat = [\"A\"]\ncycle = 4\nbore = 0.1\n"
                   "stroke = 0.1\nrod = 0.2\nfiring_order = [1]\ncard = \"p.csv\"\n")
    (tmp_path / "m.toml").write_text(text)
    with pytest.raises(ModelFileError, match=r"p.csv:4: expected two numbers"):
        torsion.load_model(tmp_path / "m.toml")


def test_python_built_sources_save():
    from torsion.excitation import HarmonicSource
    from torsion.excitation.propeller import PropellerSource, RippleSource

    m = torsion.Model(torsion.loads(BASE).train, excitations=(
        HarmonicSource("GEN", 2.0, 10.0, 0.3, name="h"),
        PropellerSource("GEN", 4, (0.1,), 1e4, 30.0),
        RippleSource("A", (6.0,), (3.0,))))
    assert torsion.loads(torsion.dumps(m)) == m


def test_bundled_diesel_example_round_trips():
    m = torsion.load_model("example:diesel-generator")
    assert m.operating is not None and len(m.excitations) == 1
    assert torsion.loads(torsion.dumps(m), source=m.source) == m


def test_v_engine_in_a_file():
    text = BASE + """
[[excitation]]
type = "engine"
at = ["A", "A", "A", "GEN", "GEN", "GEN", "A", "A", "A", "GEN", "GEN", "GEN"]
cycle = 4
bore = "130 mm"
stroke = "150 mm"
rod = "280 mm"
crank_angles = ["0 deg", "120 deg", "240 deg", "240 deg", "120 deg", "0 deg",
                "0 deg", "120 deg", "240 deg", "240 deg", "120 deg", "0 deg"]
bank = ["A", "A", "A", "A", "A", "A", "B", "B", "B", "B", "B", "B"]
bank_angle = "60 deg"
firing_order = [1, 12, 5, 8, 3, 10, 6, 7, 2, 11, 4, 9]
[excitation.synthetic]
compression_ratio = 15
imep = "20 bar"
"""
    e = torsion.loads(text).excitations[0]
    fa = np.sort(np.degrees(e.firing))
    np.testing.assert_allclose(np.diff(fa), 60.0, atol=1e-9)
    bad = text.replace('bank_angle = "60 deg"\n', "")
    with pytest.raises(ModelFileError, match="key 'bank_angle': is needed with 'bank'"):
        torsion.loads(bad)


def test_compressor_measured_card(tmp_path):
    rows = "\n".join(f"{a},{5 + 7 * (1 - math.cos(math.radians(a))) / 2:.5f}"
                     for a in range(0, 360, 5))
    (tmp_path / "he.csv").write_text(rows)
    text = BASE + """
[[excitation]]
type = "compressor"
suction_pressure = "5 bar"
discharge_pressure = "12 bar"
exponent = 1.25
[[excitation.throw]]
at = "GEN"
bore = "200 mm"
stroke = "100 mm"
rod = "400 mm"
head_card = "he.csv"
"""
    (tmp_path / "m.toml").write_text(text)
    t = torsion.load_model(tmp_path / "m.toml").excitations[0].throws[0]
    p_he, _ = t.pressures(np.array([math.pi]))
    assert p_he[0] == pytest.approx(12e5)
