"""Damping keys of the model file: laws, tables, cylinder damping, [damping]; bad inputs."""

import math

import numpy as np
import pytest

import torsion
from torsion.assembly.damping import (
    DampingLaw,
    DynamicTable,
    ModalDamping,
    RayleighDamping,
    loss_factor_of,
)

HEAD = """
[[inertia]]
name = "A"
inertia = 1.0
{inertia}
[[inertia]]
name = "B"
inertia = 2.0

[[shaft]]
name = "s"
from = "A"
to = "B"
stiffness = 1e4
{shaft}
{extra}
"""


def model(shaft="", inertia="", extra=""):
    return torsion.loads(HEAD.format(shaft=shaft, inertia=inertia, extra=extra), "m.toml")


def test_law_equivalences():
    assert loss_factor_of("relative_damping", 2 * math.pi * 0.1) == pytest.approx(0.1)
    assert loss_factor_of("dynamic_magnifier", 8.0) == pytest.approx(0.125)
    assert DampingLaw("loss_factor", 0.05, frequency=100.0).coefficient(2e4) == \
        pytest.approx(0.05 * 2e4 / 100.0)
    # c = psi k / (2 pi w), c = k / (M w)
    assert DampingLaw("relative_damping", 0.6, 50.0).coefficient(1e4) == \
        pytest.approx(0.6 * 1e4 / (2 * math.pi * 50.0))
    assert DampingLaw("dynamic_magnifier", 10.0, 50.0).coefficient(1e4) == \
        pytest.approx(1e4 / (10.0 * 50.0))


@pytest.mark.parametrize("key, value", [("relative_damping", 0.5),
                                        ("dynamic_magnifier", 8),
                                        ("loss_factor", 0.07)])
def test_ratio_laws_read_at_excitation_frequency(key, value):
    m = model(f"{key} = {value}")
    sh = m.train.shafts[0]
    assert sh.damping == 0.0
    assert sh.damping_law == DampingLaw(key, float(value), None)


def test_reference_frequency_in_rpm_and_hz():
    a = model('loss_factor = 0.1\ndamping_frequency = "50 Hz"').train.shafts[0]
    b = model('loss_factor = 0.1\ndamping_frequency = "3000 rpm"').train.shafts[0]
    assert a.damping == pytest.approx(0.1 * 1e4 / (2 * math.pi * 50))
    assert b.damping == pytest.approx(a.damping)


def test_cylinder_damping_seed001_eq4():
    m = model(inertia='cylinder_damping = {coefficient = "3.9e-8 N*m*s/rad/mm^3", '
                      'bore = "86 mm", stroke = "86 mm"}')
    assert m.train.inertias[0].damping == pytest.approx(3.9e-8 * 86 * 86**2)


def test_table_reading_and_interpolation():
    m = model('table_frequency = ["10 Hz", "100 Hz"]\ntable_stiffness = [1e4, 2e4]\n'
              'table_dynamic_magnifier = [5, 10]')
    tab = m.train.shafts[0].dynamic_table
    w = np.array([20 * math.pi, 110 * math.pi])  # 10 Hz, 55 Hz
    k, d = tab.dynamic(w, 1e4)
    np.testing.assert_allclose(k, [1e4, 1.5e4])
    # the loss factor 1/M is interpolated: (0.2 + 0.1) / 2 at 55 Hz
    np.testing.assert_allclose(d, [0.2 * 1e4, 0.15 * 1.5e4])
    with pytest.raises(torsion.AnalysisError, match="not extrapolated"):
        tab.dynamic(np.array([2 * math.pi * 200]), 1e4, "s")


def test_rayleigh_from_ratios():
    r = RayleighDamping.from_ratios([0.02, 0.05], [10.0, 100.0])
    np.testing.assert_allclose(r.ratio([10.0, 100.0]), [0.02, 0.05], rtol=1e-12)
    m = model(extra='[damping]\ntype = "rayleigh"\nratios = [0.02, 0.05]\n'
                    'frequencies = ["10.0 rad/s", "100.0 rad/s"]')
    assert m.damping == r
    m2 = model(extra='[damping]\ntype = "rayleigh"\nalpha = "0.5 1/s"\nbeta = "2e-5 s"')
    assert m2.damping == RayleighDamping(0.5, 2e-5)


def test_modal_ratios():
    m = model(extra='[damping]\ntype = "modal"\nratio = 0.02\nratios = [0.01, 0.03]')
    assert m.damping == ModalDamping(0.02, (0.01, 0.03))
    np.testing.assert_allclose(m.damping.ratios_for(4), [0.01, 0.03, 0.02, 0.02])
    with pytest.raises(torsion.AnalysisError, match="elastic modes"):
        ModalDamping(None, (0.01,)).ratios_for(3)


@pytest.mark.parametrize("shaft, inertia, extra", [
    ('damping = "1 N*m*s/rad"\nwrong = 1', "", ""),
], ids=["unknown"])
def test_unknown_key(shaft, inertia, extra):
    with pytest.raises(torsion.ModelFileError, match="unknown key"):
        model(shaft, inertia, extra)


BAD = [
    ("damping = 3\nloss_factor = 0.1", "", "", "key 'loss_factor': give one of 'damping', "
     "'relative_damping', .*not 'damping' and 'loss_factor'"),
    ("dynamic_magnifier = 8\nrelative_damping = 0.5", "", "",
     "give one of .*'loss_factor'.*not 'relative_damping' and 'dynamic_magnifier'"),
    ("dynamic_magnifier = 0", "", "", "positive"),
    ("loss_factor = -0.1", "", "", "negative"),
    ('damping = 3\ndamping_frequency = "10 Hz"', "", "", "needs no frequency"),
    ('damping_frequency = "10 Hz"', "", "", "only used with"),
    ('loss_factor = 0.1\ndamping_frequency = "0 Hz"', "", "", "positive"),
    ('loss_factor = 0.1\ntable_frequency = ["1 rad/s", "2 rad/s"]\n'
     'table_loss_factor = [0.1, 0.2]', "", "",
     "key 'table_loss_factor': give one of .*not 'loss_factor' and 'table_loss_factor'"),
    ('table_stiffness = [1, 2]', "", "", "table_frequency"),
    ('table_frequency = [\"1 rad/s\", \"2 rad/s\"]', "", "", "needs 'table_stiffness'"),
    ('table_frequency = [\"2 rad/s\", \"1 rad/s\"]\ntable_stiffness = [1, 2]', "", "", "rising"),
    ('table_frequency = ["1 rad/s", "2 rad/s"]\ntable_stiffness = [1, 2, 3]', "", "",
     "expected 2 values"),
    ('table_frequency = ["1 rad/s", "2 rad/s"]\ntable_damping = [1, 2]\n'
     'table_loss_factor = [1, 2]', "", "",
     "key 'table_loss_factor': give one of .*not 'table_damping' and 'table_loss_factor'"),
    ('damping = "3 N*m"', "", "", "damping coefficient"),
    ("maxwell_stiffness = 1e4", "", "", "needed with 'maxwell_stiffness'"),
    ("maxwell_stiffness = 1e4\nmaxwell_damping = 0", "", "", "positive"),
    ('maxwell_stiffness = 1e4\nmaxwell_damping = 3\ntable_frequency = [\"1 rad/s\", \"2 rad/s\"]\n'
     'table_stiffness = [1, 2]', "", "", "not both"),
    ("", 'damping = 1\ncylinder_damping = {coefficient = 1, bore = 1, stroke = 1}', "",
     "not 'damping' and 'cylinder_damping'"),
    ("", 'damping = 1\npropeller_damping = {torque = 1, speed = \"1 rad/s\"}', "", "give one of"),
    ("", 'propeller_damping = {torque = "1 kN*m"}', "",
     "key 'propeller_damping.speed': is missing"),
    ("", 'propeller_damping = {torque = 1, speed = \"1 rad/s\", exponent = 0.5}', "", ">= 1"),
    ("", 'propeller_damping = {torque = 1, speed = "1 rad/s", pitch = 1}', "",
     "key 'propeller_damping.pitch': unknown key; valid keys here: exponent, speed, "
     "torque"),
    ("", 'propeller_damping = {torque = "1 kN*m", speed = "1 m"}', "", "angular speed"),
    ("", 'cylinder_damping = {coefficient = 1, bore = 1}', "",
     "key 'cylinder_damping.stroke': is missing"),
    ("", 'cylinder_damping = {coefficient = 1, bore = 1, stroke = 1, x = 2}', "",
     "key 'cylinder_damping.x': unknown key; valid keys here: bore, coefficient, "
     "stroke"),
    ("", 'cylinder_damping = {coefficient = "1 N*m", bore = 1, stroke = 1}', "",
     "damping per volume"),
    ("", "", '[damping]\ntype = "viscous"', "expected one of"),
    ("", "", '[damping]\ntype = "modal"\nalpha = 1', "another type"),
    ("", "", '[damping]\ntype = "rayleigh"\nratio = 0.1', "another type"),
    ("", "", '[damping]\ntype = "rayleigh"\nalpha = 1\nratios = [0.1, 0.2]', "not both"),
    ("", "", '[damping]\ntype = "rayleigh"\nratios = [0.1, 0.2]', "frequencies"),
    ("", "", '[damping]\ntype = "rayleigh"\nratios = [0.5, 0.001]\n'
             'frequencies = ["1 rad/s", "100 rad/s"]',
     "negative Rayleigh"),
    ("", "", '[damping]\ntype = "rayleigh"', "needs 'alpha'"),
    ("", "", '[damping]\ntype = "modal"', "needs 'ratio'"),
    ("", "", '[damping]\ntype = "modal"\nratio = 1.5', r"\[0, 1\)"),
    ("", "", '[damping]\ntype = "modal"\nratio = 0.1\nextra = 2', "unknown key"),
    ("", "", '[[damping]]\ntype = "modal"\nratio = 0.1', r"not \[\[damping\]\]"),
]


@pytest.mark.parametrize("shaft, inertia, extra, message", BAD,
                         ids=[f"bad{i}" for i in range(len(BAD))])
def test_bad_damping_inputs(shaft, inertia, extra, message):
    with pytest.raises(torsion.ModelError, match=message) as exc:
        model(shaft, inertia, extra)
    assert "m.toml" in str(exc.value)


def test_round_trip_keeps_laws_tables_and_damping():
    for shaft, extra in [
        ("relative_damping = 0.4", '[damping]\ntype = "modal"\nratios = [0.01, 0.02]'),
        ('dynamic_magnifier = 8\ndamping_frequency = "25 Hz"\n'
         'table_frequency = ["10 Hz", "40 Hz"]\ntable_stiffness = [1e4, 1.2e4]',
         '[damping]\ntype = "rayleigh"\nratios = [0.02, 0.05]\n'
         'frequencies = ["10.0 rad/s", "90.0 rad/s"]'),
        ('table_frequency = ["1 Hz", "40 Hz"]\ntable_damping = [3.0, 1.0]',
         '[damping]\ntype = "rayleigh"\nalpha = 0.3\nbeta = 1e-5'),
        ('damping = 4.0', ""),
    ]:
        m = model(shaft, extra=extra)
        again = torsion.loads(torsion.dumps(m))
        assert again == m
        assert again.train.shafts[0].damping_law == m.train.shafts[0].damping_law
        assert again.train.shafts[0].dynamic_table == m.train.shafts[0].dynamic_table


def test_dynamic_table_validation():
    with pytest.raises(torsion.ModelError):
        DynamicTable((1.0,), (1.0,))
    with pytest.raises(torsion.ModelError):
        DynamicTable((1.0, 2.0), damping_kind="damping")
    with pytest.raises(torsion.ModelError):
        DampingLaw("viscosity", 1.0)


def test_propeller_damping_keys_and_round_trip():
    from torsion.assembly.damping import PropellerDamping

    m = model(inertia='propeller_damping = {torque = "120 kN*m", speed = "110 rpm"}')
    law = m.train.inertias[0].damping_law
    assert isinstance(law, PropellerDamping)
    assert (law.torque, law.exponent) == (1.2e5, 2.0)
    assert law.speed == pytest.approx(110 * 2 * math.pi / 60, rel=1e-14)
    assert m.train.inertias[0].damping == 0.0
    # c = dQ/dn = 2 Q_r / n_r at the rated speed, half of it at half speed
    assert law.coefficient(law.speed) == pytest.approx(2 * 1.2e5 / law.speed)
    assert law.coefficient(law.speed / 2) == pytest.approx(1.2e5 / law.speed)
    assert torsion.loads(torsion.dumps(m)) == m


GEOMETRY_SHAFT = """
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 2.0
[[shaft]]
name = "s"
from = "A"
to = "B"
shear_modulus = "80 GPa"
length = "0.5 m"
diameter = "50 mm"
own_inertia = false
"""


def test_geometry_shaft_takes_constant_damping_only():
    """A shaft given by geometry gets a constant coefficient (a law at a fixed
    frequency is resolved with the computed stiffness); frequency-dependent damping is
    refused there rather than silently dropped."""
    m = torsion.loads(GEOMETRY_SHAFT + 'loss_factor = 0.1\ndamping_frequency = "50 Hz"\n')
    sh = m.train.shafts[0]
    assert sh.damping == pytest.approx(0.1 * sh.stiffness / (2 * math.pi * 50))
    for extra in ("loss_factor = 0.1",
                  'table_frequency = ["1 rad/s", "2 rad/s"]\ntable_stiffness = [1, 2]',
                  "maxwell_stiffness = 1\nmaxwell_damping = 1"):
        with pytest.raises(torsion.ModelFileError, match="explicit 'stiffness'"):
            torsion.loads(GEOMETRY_SHAFT + extra + "\n", "m.toml")


def test_shaft_damping_from_keys_and_shared_in_python():
    from torsion.model.damping_shaft import ShaftDamping

    d = ShaftDamping.from_keys(1e5, loss_factor=0.1, damping_frequency="excitation")
    assert d.law.frequency is None and d == ShaftDamping.from_keys(1e5, loss_factor=0.1)
    assert d.shared() == {"damping_law": d.law}
    assert ShaftDamping.from_keys(1e5, damping=3.0).shared() == {"damping": 3.0}
    for keys, key in (({"maxwell_stiffness": 1.0, "maxwell_damping": 1.0}, "maxwell_stiffness"),
                      ({"table_frequency": (1.0, 2.0), "table_stiffness": (1.0, 2.0)},
                       "table_frequency")):
        with pytest.raises(torsion.ModelError, match="explicit 'stiffness'") as exc:
            ShaftDamping.from_keys(1e5, **keys).shared()
        assert exc.value.key == key


def test_characteristic_stiffness_is_its_slope_at_zero():
    from torsion.model.nonlinear import Characteristic

    ch = Characteristic((-0.1, 0.1), (-100.0, 100.0))
    assert ch.stiffness() == ch.stiffness(1000.0) == pytest.approx(1000.0)
    with pytest.raises(torsion.ModelError, match="slope at zero twist") as exc:
        ch.stiffness(5.0)
    assert exc.value.key == "stiffness"
