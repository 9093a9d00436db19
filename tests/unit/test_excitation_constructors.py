"""The excitation model holds what the user means; the file only translates (issue 10).

* Derived inputs are constructors on the classes: a Python-built engine (from its rating
  and firing order), compressor, propeller (from its power) and motor start-up (torques
  relative to the rated torque) equal the ones read from the file, give the same
  harmonics and save to the same text.  The derivations are checked against hand
  calculations (IMEP from the rating, firing angles from the firing order).
* Saving writes the fields: an engine or compressor edited with ``dataclasses.replace``
  saves and reloads with the edit; every bundled example and every model file under
  tests/ loads, saves and reloads equal, and saves again identically.
* No source carries its table (``spec``) any more.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from test_excitation_file import ALL_TYPES, BASE

import torsion
from torsion.analysis.campbell import campbell
from torsion.analysis.response_run import run_response
from torsion.errors import AnalysisError, ModelFileError
from torsion.excitation import evaluate, source_class, source_types
from torsion.excitation.compressor import CompressorSource, Throw
from torsion.excitation.electric import MotorStartup
from torsion.excitation.engine import Engine, EngineSource
from torsion.excitation.operating import Operating
from torsion.excitation.pressure import ATMOSPHERE
from torsion.excitation.propeller import PropellerSource
from torsion.io.model_file import example_path
from torsion.units import RPM

TESTS = Path(__file__).resolve().parents[1]
EXAMPLES = ["diesel-generator", "turbine-generator", "geared-branch",
            "compressor-from-geometry"]
DEG = math.pi / 180
BAR = 1e5


def _diesel():
    return torsion.load_model("example:diesel-generator")


def _python_diesel_engine():
    """The diesel example's engine, built in Python from the same user-level inputs."""
    return Engine.from_rating(
        ("CYL1", "CYL2", "CYL3", "CYL4", "CYL5", "CYL6"), 4, 0.140, 0.165, 0.262,
        rated_power=400e3, rated_speed=1500 * RPM, compression_ratio=16.5,
        mechanical_efficiency=0.91, firing_order=(1, 5, 3, 6, 2, 4),
        crank_angles=tuple(a * DEG for a in (0, 120, 240, 240, 120, 0)),
        synthetic=dict(inlet_pressure=3.0 * BAR, exhaust_pressure=2.6 * BAR,
                       combustion_start=-10 * DEG, combustion_duration=50 * DEG),
        reciprocating_mass=4.6, name="cylinders")


def _model_files():
    files = sorted((TESTS / "data").glob("*.toml"))  # tests/bad_models: refused on load
    assert len(files) >= 4
    return files


# ------------------------------------------------------ derived inputs, by hand
def test_imep_from_rating_matches_a_hand_calculation():
    """400 kW at 1500 rpm, 6 cylinders of 140 x 165 mm, four-stroke, eta_m = 0.91:
    work per cycle P * 2 rev / (25 rev/s) = 32 kJ over 6 * pi/4 * 0.14^2 * 0.165 m^3
    is the BMEP, 21.0 bar; IMEP = BMEP / 0.91 = 23.07 bar.  Tolerance 1e-12: the same
    products in another order."""
    e = _diesel().excitations[0]
    vd = 6 * math.pi / 4 * 0.140**2 * 0.165
    bmep = 400e3 * (2 / 25.0) / vd
    assert bmep / BAR == pytest.approx(21.0, abs=0.01)
    assert e.pressure.imep == pytest.approx(bmep / 0.91, rel=1e-12)


def test_firing_angles_from_the_firing_order_match_the_crank():
    """Firing order 1-5-3-6-2-4 on throws 0/120/240/240/120/0 deg, four-stroke: every
    120 deg the next cylinder of the order whose throw is at TDC, so cylinders 1..6
    fire at 0, 480, 240, 600, 120, 360 deg."""
    e = _diesel().excitations[0]
    np.testing.assert_allclose(np.degrees(e.firing), [0, 480, 240, 600, 120, 360],
                               atol=1e-9)


# -------------------------------------------- built in Python = read from a file
def _same_results(a, b, model):
    sys = torsion.assemble(model.train)
    speeds = np.array([50.0, 120.0, 160.0])
    la = evaluate(dataclasses.replace(model, excitations=(a,), loads=()), sys, speeds)
    lb = evaluate(dataclasses.replace(model, excitations=(b,), loads=()), sys, speeds)
    np.testing.assert_array_equal(la.orders, lb.orders)
    np.testing.assert_array_equal(la.torque, lb.torque)


def test_engine_from_rating_equals_the_file_and_saves_the_same_text():
    m = _diesel()
    built = _python_diesel_engine()
    assert built == m.excitations[0]
    _same_results(built, m.excitations[0], m)
    m2 = dataclasses.replace(m, excitations=(built,))
    assert torsion.dumps(m2) == torsion.dumps(m)


def _all_types():
    return torsion.loads(ALL_TYPES)


def test_compressor_propeller_motor_startup_built_in_python_equal_the_file():
    m = _all_types()
    comp = CompressorSource(throws=(
        Throw("GEN", 0.0, 0.200, 0.100, 0.400, piston_rod=0.040, suction_pressure=5 * BAR,
              discharge_pressure=12 * BAR, exponent=1.25, unloaded=("crank",)),
        Throw("GEN", 90 * DEG, 0.200, 0.100, 0.400, action="head",
              suction_pressure=5 * BAR, discharge_pressure=12 * BAR, exponent=1.25)),
        name="comp")
    prop = PropellerSource.from_power("GEN", 5, (0.05,), 1e6, 300 * RPM)
    motor = MotorStartup.from_rated("GEN", 50.0, 2, (1.0, 0.5, 0.0), (0.8, 1.2, 0.2),
                                    (0.5, 0.3, 0.1), 2000.0)
    assert comp == m.excitations[1]
    assert prop == m.excitations[2]
    assert prop.rated_torque == pytest.approx(1e6 / (300 * RPM), rel=1e-15)
    assert motor == m.excitations[6]
    assert motor.average == pytest.approx((1600.0, 2400.0, 400.0), rel=1e-15)
    for built, read in ((comp, m.excitations[1]), (prop, m.excitations[2])):
        _same_results(built, read, m)
    ex = list(m.excitations)
    ex[1], ex[2], ex[6] = comp, prop, motor
    assert torsion.dumps(dataclasses.replace(m, excitations=tuple(ex))) == torsion.dumps(m)


def test_a_python_built_engine_saves_and_reloads_equal():
    m = _diesel()
    built = dataclasses.replace(_python_diesel_engine(), misfire=(3,),
                                pressure_scale=(1, 1, 0.9, 1, 1, 1))
    m2 = dataclasses.replace(m, excitations=(built,))
    again = torsion.loads(torsion.dumps(m2), source=m.source)
    assert again.excitations == (built,)


# ------------------------------------------------------------- edits survive
def test_replaced_engine_bore_is_saved_and_reloaded():
    m = _diesel()
    e = m.excitations[0]
    edited = dataclasses.replace(e, bore=0.150)
    # the synthetic cycle lives on the engine's geometry, so it follows the edit
    assert edited.pressure.bore == 0.150 and edited.pressure.crank == edited.crank
    m2 = dataclasses.replace(m, excitations=(edited,))
    again = torsion.loads(torsion.dumps(m2), source=m.source).excitations[0]
    assert again.bore == 0.150
    assert again == edited
    _same_results(again, edited, m)
    # and the larger piston gives more gas torque at the firing order (3 = 6 cyl / 2)
    sys = torsion.assemble(m.train)
    big = evaluate(dataclasses.replace(m, excitations=(again,), loads=()), sys, [150.0])
    small = evaluate(dataclasses.replace(m, excitations=(e,), loads=()), sys, [150.0])
    k = int(np.argmin(np.abs(big.orders - 3.0)))
    assert np.abs(big.torque[0, k]).sum() > np.abs(small.torque[0, k]).sum()


def test_replaced_compressor_throw_is_saved_and_reloaded():
    m = _all_types()
    c = m.excitations[1]
    edited = dataclasses.replace(
        c, crankcase_pressure=2 * ATMOSPHERE,
        throws=(dataclasses.replace(c.throws[0], bore=0.250), c.throws[1]))
    ex = list(m.excitations)
    ex[1] = edited
    again = torsion.loads(torsion.dumps(dataclasses.replace(m, excitations=tuple(ex))))
    assert again.excitations[1].throws[0].bore == 0.250
    assert again.excitations[1].crankcase_pressure == 2 * ATMOSPHERE
    assert again.excitations[1] == edited


def test_replaced_operating_and_load_are_saved():
    m = _diesel()
    op = m.operating.replace(sweep=(10.0, 200.0), orders=(3.0, 4.5))
    m2 = dataclasses.replace(m, operating=op)
    again = torsion.loads(torsion.dumps(m2), source=m.source)
    assert again.operating == op


# ------------------------------------------------------- every model file
@pytest.mark.parametrize("name", EXAMPLES)
def test_every_bundled_example_round_trips(name):
    m = torsion.load_model(f"example:{name}")
    text = torsion.dumps(m)
    again = torsion.loads(text, source=str(example_path(name)))
    assert again == m
    assert torsion.dumps(again) == text


@pytest.mark.parametrize("path", _model_files(), ids=lambda p: p.name)
def test_every_model_file_in_tests_round_trips(path):
    m = torsion.load_model(path)
    text = torsion.dumps(m)
    again = torsion.loads(text, source=str(path))
    assert again == m
    assert torsion.dumps(again) == text


def test_every_source_type_round_trips_from_its_text():
    m = _all_types()
    again = torsion.loads(torsion.dumps(m))
    assert again == m
    assert again.excitations == m.excitations


def test_no_source_carries_its_table():
    for kind in source_types():
        cls = source_class(kind)
        assert "spec" not in {f.name for f in dataclasses.fields(cls)}, kind
    for cls in (Operating, Throw, EngineSource, torsion.excitation.load.Load):
        assert "spec" not in {f.name for f in dataclasses.fields(cls)}
    for src in _all_types().excitations + _diesel().excitations:
        assert not hasattr(src, "spec")


# ------------------------------------------------------------ small contracts
def test_a_plain_hz_value_reads_back_exactly():
    """60 Hz through rad/s and back is 60.00000000000001; a plain Hz value is taken as
    written, so a saved supply frequency reloads equal."""
    text = BASE + ('[[excitation]]\ntype = "motor_startup"\nat = "GEN"\n'
                   'line_frequency = "60 Hz"\npole_pairs = 2\nslip = [1.0, 0.0]\n'
                   'average = ["1 N*m", "2 N*m"]\npulsating = ["1 N*m", "1 N*m"]\n')
    assert torsion.loads(text).excitations[0].line_frequency == 60.0
    assert torsion.loads(text.replace('"60 Hz"', '"3600 rpm"')).excitations[
        0].line_frequency == pytest.approx(60.0, rel=1e-15)


def test_constructor_errors_name_the_key_in_a_file():
    bad = BASE + ('[[excitation]]\ntype = "engine"\nat = ["A"]\ncycle = 4\nbore = 0.1\n'
                  'stroke = 0.1\nrod = 0.2\nfiring_order = [1]\n[excitation.synthetic]\n'
                  'compression_ratio = 15\nrated_power = "10 kW"\nrated_speed = "1500 rpm"\n'
                  'mechanical_efficiency = 1.2\n')
    with pytest.raises(ModelFileError, match=r"key "
                       r"'synthetic.mechanical_efficiency': must be a fraction <= 1"):
        torsion.loads(bad, source="m.toml")


def test_python_callers_are_not_told_about_command_line_options():
    m = torsion.load_model("example:turbine-generator")  # no [operating]
    with pytest.raises(AnalysisError) as e:
        campbell(m)
    assert "--" not in str(e.value) and "operating=" in str(e.value)
    d = _diesel()
    with pytest.raises(AnalysisError) as e:
        run_response(dataclasses.replace(d, operating=None))
    assert "--" not in str(e.value) and "operating=" in str(e.value)


def test_marine_engine_and_propeller_built_in_python_equal_the_file():
    """tests/data/marine-7-5-2.toml: a two-stroke engine at a given IMEP on the
    synthetic cycle, and a propeller at its rated torque."""
    from torsion.excitation.pressure import SyntheticPressure

    m = torsion.load_model(TESTS / "data" / "marine-7-5-2.toml")
    engine = EngineSource.from_synthetic(
        tuple(f"CYL{j}" for j in range(1, 7)), 2, 0.600, 2.400, 2.600,
        compression_ratio=15, imep=20 * BAR, firing_order=(1, 5, 3, 4, 2, 6),
        synthetic=dict(inlet_pressure=3.5 * BAR, combustion_start=-2 * DEG,
                       combustion_duration=50 * DEG),
        reciprocating_mass=5000.0, name="main engine")
    prop = PropellerSource("PROPELLER", 4, (0.075, 0.02), 1296e3, 100 * RPM,
                           name="propeller")
    assert engine == m.excitations[0] and prop == m.excitations[1]
    assert isinstance(engine.pressure, SyntheticPressure)
    # two-stroke, even firing: 60 deg apart in the order 1-5-3-4-2-6
    np.testing.assert_allclose(np.degrees(engine.firing), [0, 240, 120, 180, 60, 300],
                               atol=1e-9)
    _same_results(engine, m.excitations[0], m)
    m2 = dataclasses.replace(m, excitations=(engine, prop))
    assert torsion.dumps(m2) == torsion.dumps(m)
