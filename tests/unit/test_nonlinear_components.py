"""The components with nonlinear laws (issue 11 item 2): dual-mass flywheel, clutch,
torque- and temperature-dependent rubber coupling, seed 004's broadband damper.

What each yields is checked against hand calculations; the file and the Python API
give identical trains (exact equality: the same constructors on the same SI floats);
they round-trip through a saved file; bad input is one located line, exit 2.
Tolerances are stated where a closed form is evaluated in floating point.
"""

import math

import numpy as np
import pytest

import torsion
from torsion.cli import main
from torsion.model.clutch import BroadbandDamper, Clutch, DamperRing
from torsion.model.components import Coupling
from torsion.model.dmf import DualMassFlywheel
from torsion.model.nonlinear import Characteristic

DEG = math.pi / 180.0

DMF_TOML = """
[model]
name = "dmf"
[[inertia]]
name = "CRANK"
inertia = 0.01
[[inertia]]
name = "GBX"
inertia = 0.005
[[dmf]]
name = "DMF"
at = "CRANK"
primary_inertia = 0.08
secondary_inertia = 0.05
stages = [{stiffness = "400 N*m/rad", angle = "20 deg"},
          {stiffness = "1200 N*m/rad", angle = "45 deg"}]
stop_angle = "50 deg"
stop_stiffness = "1e5 N*m/rad"
friction_torque = "15 N*m"
damping = 0.5
[[clutch]]
name = "CLUTCH"
from = "DMF.secondary"
to = "GBX"
capacity = "300 N*m"
stiffness = 2e4
disc_inertia = "0.002 kg*m^2"
"""


def dmf_python():
    dmf = DualMassFlywheel("DMF", 0.08, 0.05, [(400.0, 20 * DEG), (1200.0, 45 * DEG)],
                           stop_angle=50 * DEG, stop_stiffness=1e5, friction_torque=15.0,
                           damping=0.5, at="CRANK")
    clutch = Clutch("CLUTCH", "DMF.secondary", "GBX", 300.0, stiffness=2e4,
                    disc_inertia=0.002)
    return torsion.Train("dmf", [torsion.Inertia("CRANK", 0.01), torsion.Inertia("GBX", 0.005)],
                         components=[dmf, clutch])


# ------------------------------------------------------------------ dual-mass flywheel
def test_dmf_characteristic_is_the_sum_of_stage_increments():
    d = DualMassFlywheel("D", 0.08, 0.05, [(400.0, 0.2), (1200.0, 0.5), (3000.0, 0.6)],
                         stop_stiffness=1e5)
    c = d.characteristic()
    # by hand: 400*0.2 = 80; 80 + 1200*0.3 = 440; 440 + 3000*0.1 = 740; stop: +1e5*0.6
    assert c.twist[4:] == (0.0, 0.2, 0.5, 0.6, 1.2)
    assert c.torque[4:] == pytest.approx((0.0, 80.0, 440.0, 740.0, 740.0 + 6e4), rel=1e-15)
    # symmetric about zero
    assert c.twist[:4] == tuple(-x for x in reversed(c.twist[5:]))
    assert c.torque[:4] == tuple(-x for x in reversed(c.torque[5:]))
    assert isinstance(c, Characteristic)


def test_dmf_last_stage_runs_on_to_a_later_stop_and_no_stop_stiffness_no_extra_point():
    d = DualMassFlywheel("D", 1.0, 1.0, [(100.0, 0.1)], stop_angle=0.3)
    c = d.characteristic()
    assert c.twist == (-0.3, -0.1, 0.0, 0.1, 0.3)
    assert c.torque == pytest.approx((-30.0, -10.0, 0.0, 10.0, 30.0), rel=1e-15)


def test_dmf_parts_lump_the_primary_and_carry_the_laws():
    train = dmf_python()
    assert train.inertia("CRANK").inertia == pytest.approx(0.01 + 0.08, rel=1e-15)
    assert train.inertia("DMF.secondary").inertia == 0.05
    springs = train.connection("DMF[springs]")
    assert (springs.from_, springs.to) == ("CRANK", "DMF.secondary")
    # the first-stage slope: linearised at zero twist (the characteristic's slope there)
    assert springs.stiffness == pytest.approx(400.0, rel=1e-14)
    assert springs.friction_torque == 15.0 and springs.damping == 0.5
    assert springs.characteristic == train.components[0].characteristic()
    assert train.station_names == ("CRANK", "DMF.secondary", "CLUTCH.disc", "GBX")


def test_dmf_without_at_has_its_own_primary_and_its_mode_is_seed_001_eq_15():
    j1, j2, k = 0.08, 0.05, 400.0
    train = torsion.Train("two", [], components=[DualMassFlywheel("D", j1, j2, [(k, 0.5)])])
    assert train.station_names == ("D.primary", "D.secondary")
    f = torsion.natural_modes(torsion.assemble(train)).frequency_hz
    # f_c = sqrt(K (J1 + J2) / (J1 J2)) / 2 pi; eigen-solver round-off only
    assert f[-1] == pytest.approx(math.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * math.pi),
                                  rel=1e-9)


def test_dmf_rigid_is_the_single_mass_equivalent():
    d = DualMassFlywheel("FLYWHEEL", 0.08, 0.05, [(400.0, 0.5)])
    smf = d.rigid()
    assert smf.name == "FLYWHEEL" and smf.inertia == 0.08 + 0.05


def test_dmf_file_equals_python_and_round_trips():
    model = torsion.loads(DMF_TOML)
    assert model.train == dmf_python()
    assert model.train.inertias == dmf_python().inertias
    assert model.train.shafts == dmf_python().shafts
    again = torsion.loads(torsion.dumps(model))
    assert again == model
    assert torsion.dumps(again) == torsion.dumps(model)
    assert torsion.dumps(torsion.Model(dmf_python())) == torsion.dumps(model)


# ------------------------------------------------------------------------- clutch
def test_clutch_is_a_friction_shaft_in_series_with_its_disc_damper():
    train = dmf_python()
    fric, spring = train.connection("CLUTCH"), train.connection("CLUTCH[damper]")
    # the facings: friction only (an open clutch transmits nothing), then the damper
    assert (fric.from_, fric.to, fric.stiffness, fric.friction_torque) == (
        "DMF.secondary", "CLUTCH.disc", 0.0, 300.0)
    assert (spring.from_, spring.to, spring.stiffness, spring.friction_torque) == (
        "CLUTCH.disc", "GBX", 2e4, 0.0)
    assert train.inertia("CLUTCH.disc").inertia == 0.002
    bare = Clutch("C", "A", "B", 250.0).parts()
    assert not bare.inertias and len(bare.shafts) == 1
    assert bare.shafts[0].friction_torque == 250.0 and bare.shafts[0].stiffness == 0.0
    # a pure friction element is a connection (the Train accepts it)
    t = torsion.Train("c", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0)],
                      components=[Clutch("C", "A", "B", 250.0)])
    assert t.connection("C").friction_torque == 250.0
    with pytest.raises(torsion.ModelError, match=r"clutch 'C', key 'stiffness': needs "
                                                 r"'disc_inertia'"):
        Clutch("C", "A", "B", 250.0, stiffness=1e3)


# ---------------------------------------------------------------- rubber coupling
def test_coupling_linear_stiffness_law_twist_is_the_log_integral():
    k0, b = 1.0e4, 50.0  # k(T) = k0 + b T, N*m/rad, exactly linear between the points
    tq = (0.0, 100.0, 200.0)
    c = Coupling("RUB", "A", "B", stiffness_table=(tq, tuple(k0 + b * t for t in tq)))
    ch = c.characteristic()
    x = dict(zip(ch.torque, ch.twist, strict=True))
    for t in (12.5, 100.0, 162.5, 200.0):
        # twist(T) = integral_0^T dT / (k0 + b T) = ln(1 + b T / k0) / b
        assert x[t] == pytest.approx(math.log(1 + b * t / k0) / b, rel=1e-12)
        assert x[-t] == -x[t]
    # beyond the table: the last stiffness, constant
    assert x[400.0] - x[200.0] == pytest.approx(200.0 / (k0 + b * 200.0), rel=1e-12)
    shaft = c.parts().shafts[0]
    # linearised at zero twist: the chord of the characteristic's first piece,
    # 12.5 / x(12.5) = b 12.5 / ln(1 + b 12.5 / k0), a little above k0
    assert shaft.characteristic == ch
    assert shaft.stiffness == pytest.approx(12.5 * b / math.log(1 + b * 12.5 / k0),
                                            rel=1e-12)


def test_coupling_temperature_factor_scales_the_stiffness():
    fac = ((20.0, 60.0, 100.0), (1.0, 0.8, 0.6))
    lin = Coupling("RUB", "A", "B", 1.0e4, temperature=80.0, temperature_factor=fac)
    assert lin.factor() == pytest.approx(0.7, rel=1e-15)
    assert lin.parts().shafts[0].stiffness == pytest.approx(7.0e3, rel=1e-15)
    assert lin.parts().shafts[0].characteristic is None
    tab = ((0.0, 100.0), (1.0e4, 2.0e4))
    cold = Coupling("RUB", "A", "B", stiffness_table=tab).characteristic()
    hot = Coupling("RUB", "A", "B", stiffness_table=tab, temperature=60.0,
                   temperature_factor=fac).characteristic()
    assert hot.torque == cold.torque
    assert np.allclose(np.array(hot.twist) * 0.8, cold.twist, rtol=1e-13, atol=0)
    # the tolerance band scales the law too
    soft = Coupling("RUB", "A", "B", stiffness_table=tab, tolerance=10,
                    use="min").characteristic()
    assert np.allclose(np.array(soft.twist) * 0.9, cold.twist, rtol=1e-13, atol=0)


COUPLING_TOML = """
[model]
name = "c"
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 2.0
[[coupling]]
name = "RUB"
from = "A"
to = "B"
stiffness_table = {torque = ["0 N*m", "1 kN*m"], stiffness = [1e4, "20 kN*m/rad"]}
temperature = 60
temperature_factor = {temperature = [20, 60, 100], factor = [1.0, 0.8, 0.6]}
dynamic_magnifier = 8
frequency = "20 Hz"
"""


def test_coupling_tables_file_equals_python_and_round_trip():
    model = torsion.loads(COUPLING_TOML)
    py = Coupling("RUB", "A", "B", stiffness_table=((0.0, 1000.0), (1e4, 2e4)),
                  temperature=60, temperature_factor=((20.0, 60.0, 100.0), (1.0, 0.8, 0.6)),
                  dynamic_magnifier=8, frequency=2 * math.pi * 20)
    assert model.train.components == (py,)
    assert model.train.shafts == py.parts().shafts
    shaft = model.train.shafts[0]
    # linearised at zero twist: the chord of the first piece of the characteristic
    # (at 60 C: factor 0.8 on k(T) = 1e4 + 10 T, first piece 0..125 N m)
    k0, b, t1 = 0.8e4, 8.0, 125.0
    k_lin = t1 * b / math.log(1 + b * t1 / k0)
    assert shaft.stiffness == pytest.approx(k_lin, rel=1e-12)
    # the damping of the dynamic magnifier: from the catalogue stiffness at T = 0
    assert shaft.damping == pytest.approx(k0 / (8 * 2 * math.pi * 20), rel=1e-12)
    assert torsion.loads(torsion.dumps(model)) == model


# ------------------------------------------------------------- broadband damper
def seed004():
    """Seed 004 Table 2: the parallel broadband damper (rubber ring 1, viscous ring 2)."""
    return BroadbandDamper("TVD", 0.0017, [DamperRing(0.0034, stiffness=52.0, damping=0.025,
                                                      cubic_stiffness=3.0e3),
                                           DamperRing(0.0008, damping=0.1,
                                                      cubic_damping=0.5)])


def test_broadband_damper_parts():
    ex = seed004().parts()
    assert [p.name for p in ex.inertias] == ["TVD", "TVD.ring1", "TVD.ring2"]
    r1, r2 = ex.shafts
    assert (r1.from_, r1.to, r1.stiffness, r1.damping, r1.cubic_stiffness) == (
        "TVD", "TVD.ring1", 52.0, 0.025, 3.0e3)
    assert (r2.from_, r2.to, r2.stiffness, r2.damping, r2.cubic_damping) == (
        "TVD", "TVD.ring2", 0.0, 0.1, 0.5)
    serial = BroadbandDamper("S", 0.0017, [DamperRing(0.0034, stiffness=52.0),
                                           DamperRing(0.0008, on=1, damping=0.1)])
    assert serial.parts().shafts[1].from_ == "S.ring1"


def test_broadband_damper_rubber_ring_frequency():
    # hub and rubber ring alone, free-free: w^2 = k (1/J_hub + 1/J_ring)
    d = BroadbandDamper("TVD", 0.0017, [DamperRing(0.0034, stiffness=52.0)])
    f = torsion.natural_modes(torsion.assemble(torsion.Train("t", [], components=[d])))
    w = math.sqrt(52.0 * (1 / 0.0017 + 1 / 0.0034))
    assert f.frequency_hz[-1] == pytest.approx(w / (2 * math.pi), rel=1e-9)
    # seed 004: ring tuned to ~20 Hz against a held hub (Frahm): sqrt(k/J1)/2pi
    assert math.sqrt(52.0 / 0.0034) / (2 * math.pi) == pytest.approx(19.68, abs=0.01)


BROADBAND_TOML = """
[model]
name = "b"
[[inertia]]
name = "SHAFT END"
inertia = 0.01
[[shaft]]
name = "drive"
from = "ground"
to = "SHAFT END"
stiffness = 1e3
[[broadband_damper]]
name = "TVD"
attach = "SHAFT END"
hub_inertia = 0.0017
rings = [{inertia = 0.0034, stiffness = 52, damping = 0.025, cubic_stiffness = 3000},
         {inertia = 0.0008, on = 1, damping = 0.1, cubic_damping = 0.5}]
"""


def test_broadband_damper_file_equals_python_and_round_trips():
    model = torsion.loads(BROADBAND_TOML)
    py = BroadbandDamper("TVD", 0.0017, [DamperRing(0.0034, stiffness=52.0, damping=0.025,
                                                    cubic_stiffness=3000.0),
                                         DamperRing(0.0008, on=1, damping=0.1,
                                                    cubic_damping=0.5)], attach="SHAFT END")
    assert model.train.components == (py,)
    assert model.train.inertia("SHAFT END").inertia == pytest.approx(0.0117, rel=1e-15)
    assert torsion.loads(torsion.dumps(model)) == model


# ------------------------------------------------------------------- bad input
BAD = [
    (DMF_TOML.replace('angle = "45 deg"', 'angle = "10 deg"'),
     r"m\.toml:\d+: \[\[dmf\]\] #1 'DMF', key 'stages': stage 2: the angles .* must "
     r"increase"),
    (DMF_TOML.replace('stop_angle = "50 deg"', 'stop_angle = "30 deg"'),
     r"m\.toml:\d+: \[\[dmf\]\] #1 'DMF', key 'stop_angle': must not be smaller"),
    (DMF_TOML.replace('{stiffness = "400 N*m/rad", angle = "20 deg"}',
                      '{stiffnes = "400 N*m/rad", angle = "20 deg"}'),
     r"m\.toml:\d+: \[\[dmf\]\] #1 'DMF', key 'stages\[0\]\.stiffnes': unknown key \(did "
     r"you mean 'stiffness'\?\); valid keys here: angle, stiffness"),
    (DMF_TOML.replace('at = "CRANK"', 'at = "CRANKK"'),
     r"m\.toml:\d+: \[\[dmf\]\] #1 'DMF', key 'at': no inertia is called 'CRANKK' \(did you mean "
     r"'CRANK'\?\)"),
    (DMF_TOML.replace('capacity = "300 N*m"', 'capacity = "-3 N*m"'),
     r"m\.toml:\d+: \[\[clutch\]\] #1 'CLUTCH', key 'capacity': must be positive"),
    (COUPLING_TOML.replace("temperature = 60", "temperature = 140"),
     r"m\.toml:\d+: \[\[coupling\]\] #1 'RUB', key 'temperature': 140 deg C is outside"),
    (COUPLING_TOML.replace('stiffness = [1e4, "20 kN*m/rad"]', 'stiffness = [1e4]'),
     r"m\.toml:\d+: \[\[coupling\]\] #1 'RUB', key 'stiffness_table': 'torque' and "
     r"'stiffness' must have the same length"),
    (COUPLING_TOML.replace('dynamic_magnifier = 8', 'stiffness = 1e4\ndynamic_magnifier = 8'),
     r"m\.toml:\d+: \[\[coupling\]\] #1 'RUB', key 'stiffness': give 'stiffness' or "
     r"'stiffness_table', exactly one"),
    (COUPLING_TOML.replace('temperature = 60\n', ''),
     r"m\.toml:\d+: \[\[coupling\]\] #1 'RUB', key 'temperature_factor': is only used "
     r"with 'temperature'"),
    (BROADBAND_TOML.replace("on = 1", "on = 2"),
     r"m\.toml:\d+: \[\[broadband_damper\]\] #1 'TVD', key 'rings\[1\]\.on': .*at most 1"),
    (BROADBAND_TOML.replace("damping = 0.1, ", ""),
     r"m\.toml:\d+: \[\[broadband_damper\]\] #1 'TVD', key 'rings\[1\]': needs a linear"),
]


@pytest.mark.parametrize(("text", "pattern"), BAD, ids=range(len(BAD)))
def test_bad_input_is_one_located_line(text, pattern, tmp_path, capsys):
    p = tmp_path / "m.toml"
    p.write_text(text, encoding="utf-8")
    assert main(["modes", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    import re

    assert re.search(pattern, err), err


def test_python_api_checks_name_the_key():
    with pytest.raises(torsion.ModelError, match=r"dmf 'D', key 'stages'"):
        DualMassFlywheel("D", 1.0, 1.0, [])
    with pytest.raises(torsion.ModelError, match=r"broadband_damper 'B', key 'rings\[0\]\.on'"):
        BroadbandDamper("B", 1.0, [DamperRing(1.0, on=1, stiffness=1.0)])
    with pytest.raises(torsion.ModelError, match=r"coupling 'C', key 'stiffness'"):
        Coupling("C", "A", "B")
