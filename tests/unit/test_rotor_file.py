"""[[disk]], [[beam]], [[bearing]] model-file tables and ``torsion modes --lateral``."""

import json
import math

import pytest

import torsion
from torsion.cli import main
from torsion.errors import ModelError, ModelFileError
from torsion.io.model_file import loads
from torsion.rotor.modes import lateral_modes
from torsion.rotor.parts import Disk

ROTOR = """
[model]
name = "overhung"

[[disk]]
name = "B1"

[[disk]]
name = "M"
polar_inertia = "0.1 kg*m^2"

[[disk]]
name = "B2"

[[disk]]
name = "D"
mass = "20 kg"
polar_inertia = "0.2 kg*m^2"
transverse_inertia = "0.1 kg*m^2"
unbalance = ["0.1 mm", "20 kg"]
skew = ["0.001 rad", "0.5 rad"]

[[beam]]
from = "B1"
to = "M"
diameter = "40 mm"
length = "0.3 m"
material = "steel"
elements = 4

[[beam]]
from = "M"
to = "B2"
diameter = "40 mm"
inner_diameter = "10 mm"
length = "300 mm"
youngs_modulus = "210 GPa"
shear_modulus = "81 GPa"
density = "7850 kg/m^3"
cubic_stiffness = 1e9

[[beam]]
from = "B2"
to = "D"
diameter = "40 mm"
length = "0.2 m"
youngs_modulus = "210 GPa"
shear_modulus = "81 GPa"
density = "7850 kg/m^3"

[[bearing]]
at = "B1"
stiffness = "1e9 N/m"

[[bearing]]
at = "B2"
kxx = "1e9 N/m"
kyy = "2e9 N/m"
damping = "100 N*s/m"
mass = "10 kg"
housing_stiffness = "5e8 N/m"
angular_damping = [1.0, 2.0]
"""


def test_keys_read_in_si():
    model = loads(ROTOR)
    r = model.rotor
    d = {x.name: x for x in r.disks}
    assert d["D"].mass == 20 and d["D"].polar_inertia == 0.2
    assert d["D"].unbalance == pytest.approx((1e-4, 20.0))
    assert d["D"].skew == pytest.approx((1e-3, 0.5))
    b = r.beams[1]
    assert (b.from_, b.to, b.length, b.inner_diameter, b.cubic_stiffness) == (
        "M", "B2", pytest.approx(0.3), pytest.approx(0.01), 1e9)
    steel = r.beams[0]
    assert steel.youngs_modulus == pytest.approx(2 * steel.shear_modulus * 1.3)
    br = r.bearings[1]
    assert (br.kxx, br.kyy, br.cxx, br.cyy) == (1e9, 2e9, 100, 100)
    assert (br.housing_mass, br.housing_stiffness, br.angular_damping) == (10, 5e8,
                                                                         (1.0, 2.0))


def test_disks_and_beams_make_the_torsional_train():
    # M and D carry polar inertia; B2 (none) is a node: the shaft M-D is the two beams
    # in series, 1 / k = sum L / (G J); beam B1-M ends at a free, inertia-less end
    model = loads(ROTOR)
    train = model.train
    assert [i.name for i in train.inertias] == ["M", "D"]
    assert len(train.shafts) == 1
    s = train.shafts[0]
    J1 = math.pi / 32 * (0.04**4 - 0.01**4)
    J2 = math.pi / 32 * 0.04**4
    k = 1 / (0.3 / (81e9 * J1) + 0.2 / (81e9 * J2))
    assert (s.from_, s.to) == ("M", "D")
    assert s.stiffness == pytest.approx(k, rel=1e-12)
    # and the torsional modes are those of the two-inertia system
    from torsion.analysis.pipeline import Analysis

    f = Analysis(model).modes().omega[0]
    ref = math.sqrt(k * (1 / 0.1 + 1 / 0.2))
    assert f == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize("edit, where", [
    (('kxx = "1e9 N/m"', 'kxz = "1e9 N/m"'), ":55: [[bearing]] #2, key 'kxz'"),
    (('to = "D"', 'to = "E"'), "[[beam]] #3, key 'to': no [[disk]] named 'E'"),
    (('stiffness = "1e9 N/m"', 'damping = 1'), "needs 'stiffness'"),
    (('material = "steel"', 'material = "steel"\ndensity = 1'), "key 'density'"),
    (('inner_diameter = "10 mm"', 'inner_diameter = "50 mm"'), "key 'inner_diameter'"),
    (('unbalance = ["0.1 mm", "20 kg"]', 'unbalance = 3'), "key 'unbalance'"),
    (('skew = ["0.001 rad", "0.5 rad"]', 'skew = ["0.001 rad", "0.5 rad"]\n'
      'unbalance_phase = "3 m"'), "[[disk]] #4 'D', key 'unbalance_phase'"),
    (('name = "M"', 'name = "M"\nunbalance_phase = "1 rad"'),
     "[[disk]] #2 'M', key 'unbalance_phase': needs an 'unbalance'"),
    (('from = "B2"', 'from = "B1"'), "[[beam]] #3, key 'from': station 'B1' starts two beams"),
    (('elements = 4', 'elements = 0'), "key 'elements'"),
    (('name = "B2"', 'name = "D"'), "[[disk]] #4 'D', key 'name': a second [[disk]]"),
    (('at = "B1"', 'at = "X"'), "[[bearing]] #1, key 'at': no [[disk]] named 'X'"),
    (('mass = "10 kg"', 'mass = "-1 kg"'), "key 'mass'"),
])
def test_bad_input_one_located_line(edit, where):
    text = ROTOR.replace(*edit, 1)
    with pytest.raises(ModelFileError) as exc:
        loads(text, "r.toml")
    msg = str(exc.value)
    assert where in msg and "\n" not in msg and msg.startswith("r.toml")


def test_cli_lateral_json(tmp_path, capsys):
    p = tmp_path / "r.toml"
    p.write_text(ROTOR)
    assert main(["modes", str(p), "--lateral", "--speed", "3000 rpm", "--count", "4",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed_rad_s"] == pytest.approx(100 * math.pi)
    modes = out["lateral_modes"]
    assert len(modes) == 4
    assert {"frequency_hz", "whirl"} <= set(modes[0])
    assert modes == lateral_modes(loads(ROTOR).rotor, 100 * math.pi, 4)
    assert main(["modes", str(p), "--lateral"]) == 0
    assert "whirl" in capsys.readouterr().out


def test_cli_lateral_without_rotor_and_speed_without_lateral(capsys):
    assert main(["modes", "example:turbine-generator", "--lateral"]) == 2
    err = capsys.readouterr().err
    assert "--lateral needs a lateral rotor" in err and err.count("\n") == 1
    assert main(["modes", "example:turbine-generator", "--speed", "100"]) == 2
    assert "--speed is for --lateral" in capsys.readouterr().err


def test_anisotropic_bearings_at_rest_are_planar_and_whirl_at_speed():
    # kxx != kyy: at rest the modes are straight lines in x or in y (planar); at speed
    # the gyroscopic coupling makes them elliptic, backward below forward
    text = ROTOR.replace('kyy = "2e9 N/m"', 'kyy = "2e7 N/m"').replace(
        'stiffness = "1e9 N/m"', 'kxx = "1e9 N/m"\nkyy = "2e7 N/m"')
    rotor = loads(text).rotor
    rest = lateral_modes(rotor, 0.0, 4)
    assert [m["whirl"] for m in rest] == ["planar"] * 4
    spin = lateral_modes(rotor, 2000.0, 2)
    assert {m["whirl"] for m in spin} <= {"forward", "backward"}


def test_a_rotor_model_round_trips_through_a_file(tmp_path):
    """save_model writes [[disk]]/[[beam]]/[[bearing]] (SI numbers, each beam with its
    E, G and density: a named material read back as the same values); the train the
    rotor makes is left out and made again; the lateral modes are the same."""
    model = torsion.loads(ROTOR)
    p = tmp_path / "saved.toml"
    torsion.save_model(model, p)
    text = p.read_text()
    assert "[[inertia]]" not in text and text.count("[[disk]]") == 4
    again = torsion.load_model(p)
    assert again.rotor == model.rotor
    assert again.train == model.train
    assert torsion.dumps(again) == text  # a fixed point
    assert lateral_modes(again.rotor, 500.0) == lateral_modes(model.rotor, 500.0)


def test_a_rotor_beside_a_given_train_round_trips():
    text = ROTOR + """
[[inertia]]
name = "motor"
inertia = "0.5 kg*m^2"

[[inertia]]
name = "load"
inertia = "0.2 kg*m^2"

[[shaft]]
name = "s"
from = "motor"
to = "load"
stiffness = "1e4 N*m/rad"
"""
    model = torsion.loads(text)
    again = torsion.loads(torsion.dumps(model))
    assert [p.name for p in again.train.inertias] == ["motor", "load"]
    assert again.train == model.train and again.rotor == model.rotor
    # defaults are left out; kxx == kyy is written as one stiffness
    plain = torsion.loads(ROTOR.replace('unbalance = ["0.1 mm", "20 kg"]\n', ""))
    out = torsion.dumps(plain)
    assert "unbalance" not in out and 'stiffness = 1000000000.0' in out
    assert torsion.loads(out).rotor == plain.rotor


def test_unbalance_phase_round_trip_and_default():
    model = loads(ROTOR)
    assert model.rotor.disks[3].unbalance_phase == 0.0
    assert "unbalance_phase" not in torsion.dumps(model)  # the default is left out
    text = ROTOR.replace('skew = ["0.001 rad", "0.5 rad"]',
                         'skew = ["0.001 rad", "0.5 rad"]\nunbalance_phase = "180 deg"')
    model = loads(text)
    d = model.rotor.disks[3]
    assert d.unbalance_phase == pytest.approx(math.pi, rel=1e-15)
    out = torsion.dumps(model)
    assert "unbalance_phase" in out
    again = torsion.loads(out)
    assert again.rotor == model.rotor and torsion.dumps(again) == out
    # the Python API gets the same check, at its key
    with pytest.raises(ModelError) as exc:
        Disk("D", 1.0, unbalance=(1e-4, 1.0), unbalance_phase=math.inf)
    assert exc.value.key == "unbalance_phase" and "finite angle" in str(exc.value)


@pytest.mark.parametrize("edit, words", [
    # B1 -> M -> B1 is a loop beside B2 -> D: the message named no beam
    (('to = "B2"', 'to = "B1"'), "the chain B2 -> D leaves out the beams B1-M, M-B1"),
])
def test_broken_chain_names_the_beams(edit, words):
    with pytest.raises(ModelFileError) as exc:
        loads(ROTOR.replace(*edit, 1), "r.toml")
    msg = str(exc.value)
    assert words in msg and "\n" not in msg and msg.startswith("r.toml"), msg


def test_the_parts_check_themselves_in_python():
    """Beam.build (a named material), Bearing.build (one stiffness for both axes) and
    LateralRotor's name checks: the file's messages, with their key, from Python too."""
    from torsion.errors import ModelError
    from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor

    steel = Beam.build("A", "B", 0.04, 0.3, material="steel")
    assert steel.youngs_modulus == pytest.approx(2 * steel.shear_modulus * 1.3)
    b = Bearing.build("A", stiffness=1e8, damping=5.0)
    assert (b.kxx, b.kyy, b.cxx, b.cyy) == (1e8, 1e8, 5.0, 5.0)
    for make, key, words in [
        (lambda: Beam.build("A", "B", 0.04, 0.3), "youngs_modulus", "needs 'youngs_modulus'"),
        (lambda: Beam.build("A", "B", 0.04, 0.3, material="steel", density=1.0), "density",
         "not both"),
        (lambda: Beam.build("A", "B", 0.04, 0.3, material="stell"), "material",
         "did you mean 'steel'"),
        (lambda: Beam("A", "B", 0.04, 0.3, 2e11, 8e10, 7850, 0.05), "inner_diameter",
         "smaller than 'diameter'"),
        (lambda: Bearing.build("A"), "stiffness", "needs 'stiffness'"),
        (lambda: Bearing.build("A", stiffness=1.0, kxx=1.0), "stiffness", "not both"),
        (lambda: Bearing("A", 1.0, 1.0, housing_mass=2.0), "mass", "housing_stiffness"),
        (lambda: LateralRotor((Disk("A"), Disk("A")), ()), "name", "a second [[disk]]"),
        (lambda: LateralRotor((Disk("A"),), (steel,)), "to", "no [[disk]] named 'B'"),
        (lambda: LateralRotor((Disk("A"), Disk("B")), (steel, steel)), "from",
         "starts two beams"),
        (lambda: LateralRotor((Disk("A"),), (), (Bearing("X", 1.0, 1.0),)), "at",
         "no [[disk]] named 'X'"),
    ]:
        with pytest.raises(ModelError) as exc:
            make()
        assert exc.value.key == key and words in str(exc.value), str(exc.value)
