"""[[limit]] tables: reading, round trip, and bad input (exit 2, one line naming the key)."""

import pytest

from torsion.cli import main
from torsion.io.model_file import dumps, loads

BASE = """
[model]
name = "lim"
[[inertia]]
name = "crank1"
inertia = 1.0
[[inertia]]
name = "gen"
inertia = 2.0
[[inertia]]
name = "pinion"
inertia = 0.1
[[inertia]]
name = "wheel"
inertia = 0.5
[[shaft]]
name = "s1"
from = "crank1"
to = "gen"
stiffness = 1e6
diameter = "120 mm"
[[shaft]]
name = "nosec"
from = "gen"
to = "pinion"
stiffness = 1e6
[[gear]]
name = "g1"
from = "pinion"
to = "wheel"
ratio = 3.0
"""

GOOD = BASE + """
[[limit]]
type = "angle"
at = "crank1"
max = "0.1 deg"
[[limit]]
type = "angle"
at = "gen"
max = "0.2 deg"
basis = "combined"
range = ["600 rpm", "1800 rpm"]
[[limit]]
type = "stress"
element = "s1"
per_order = "5000 psi"
combined = "7000 psi"
label = "DEMA"
[[limit]]
type = "dema"
element = "s1"
nominal = true
[[limit]]
type = "uts_goodman"
element = "s1"
uts = "800 MPa"
finish = "ground"
reliability = 0.9
safety_factor = 1.5
[[limit]]
type = "iacs_m68"
element = "s1"
sigma_b = "600 N/mm^2"
ck = 0.45
rated_speed = "1500 rpm"
[[limit]]
type = "iacs_m68"
element = "nosec"
sigma_b = "600 MPa"
ck = "shrink_fit"
rated_speed = "1500 rpm"
diameter = "200 mm"
[[limit]]
type = "coupling"
element = "nosec"
tkw = "5 kN*m"
pkw = "1.2 kW"
tkmax = "30 kN*m"
frequency_factor = true
temperature_factor = 1.2
[[limit]]
type = "gear"
gear = "g1"
rated_torque = "10 kN*m"
fraction = 0.3
transmitted_torque = "4 kN*m"
"""


def test_limits_read_in_si_and_round_trip():
    import math

    m = loads(GOOD)
    assert len(m.limits) == 9
    assert m.limits[0].max == pytest.approx(math.radians(0.1))
    assert m.limits[1].range == pytest.approx((600 * math.pi / 30, 1800 * math.pi / 30))
    assert m.limits[2].per_order == pytest.approx(5000 * 6894.757293168361)
    assert m.limits[5].sigma_b == 600e6 and m.limits[5].ck == 0.45
    assert m.limits[6].ck == 1.0 and m.limits[6].feature == "shrink_fit"
    assert m.limits[7].pkw == 1200.0 and m.limits[7].frequency_factor
    assert m.limits[7].temperature_factor == 1.2
    again = loads(dumps(m))
    assert again == m and again.limits == m.limits


BAD = [
    ('type = "angel"\nat = "crank1"\nmax = "0.1 deg"', "'type'", "did you mean 'angle'"),
    ('type = "angle"\nat = "crank1"\nmax = "0.1 deg"\nmaxx = 1', "'maxx'", "did you mean"),
    ('type = "angle"\nat = "crank"\nmax = "0.1 deg"', "'at'", "did you mean 'crank1'"),
    ('type = "angle"\nat = "crank1"', "'max'", "is missing"),
    ('type = "angle"\nat = "crank1"\nmax = "0.1 m"', "'max'", "angle"),
    ('type = "angle"\nat = "crank1"\nmax = "0.1 deg"\nbasis = "sum"', "'basis'", "order"),
    ('type = "angle"\nat = "crank1"\nmax = "0.1 deg"\nrange = ["900 rpm", "100 rpm"]',
     "'range'", "low < high"),
    ('type = "stress"\nelement = "s1"', "'per_order'", "per_order"),
    ('type = "stress"\nelement = "nosec"\nper_order = "1 MPa"', "'element'", "diameter"),
    ('type = "stress"\nelement = "s2"\nper_order = "1 MPa"', "'element'", "did you mean"),
    ('type = "stress"\nelement = "s1"\nper_order = "1 MPa"\nnominal = "yes"', "'nominal'",
     "true or false"),
    ('type = "uts_goodman"\nelement = "s1"\nuts = "800 MPa"\nfinish = "polished"', "'finish'",
     "machined"),
    ('type = "uts_goodman"\nelement = "s1"\nuts = "800 MPa"\nreliability = 99',
     "'reliability'", "0.5 <= R < 1"),
    ('type = "uts_goodman"\nelement = "s1"\nuts = "800 MPa"\nsize_factor = 1.2',
     "'size_factor'", "at most 1"),
    ('type = "iacs_m68"\nelement = "s1"\nsigma_b = "600 MPa"\nck = "keyway"\n'
     'rated_speed = "100 rpm"', "'ck'", "keyway_tapered"),
    ('type = "iacs_m68"\nelement = "s1"\nsigma_b = "600 MPa"\nck = 1.2\n'
     'rated_speed = "100 rpm"', "'ck'", "at most 1"),
    ('type = "iacs_m68"\nelement = "s1"\nsigma_b = "2000 MPa"\nck = 1\n'
     'rated_speed = "100 rpm"', "'sigma_b'", "N/mm^2"),
    ('type = "iacs_m68"\nelement = "nosec"\nsigma_b = "600 MPa"\nck = 1\n'
     'rated_speed = "100 rpm"', "'diameter'", "diameter"),
    ('type = "iacs_m68"\nelement = "s1"\nsigma_b = "600 MPa"\nck = 1', "'rated_speed'",
     "is missing"),
    ('type = "coupling"\nelement = "s1"', "'tkw'", "at least one"),
    ('type = "coupling"\nelement = "s1"\npkw = "5 kN*m"', "'pkw'", "power"),
    ('type = "coupling"\nelement = "s1"\ntkw = "5 kN*m"\ntemperature_factor = 0.8',
     "'temperature_factor'", "at least 1"),
    ('type = "gear"\ngear = "g2"\nrated_torque = "1 kN*m"', "'gear'", "did you mean 'g1'"),
    ('type = "gear"\ngear = "g1"\nrated_torque = "1 kN*m"\nfraction = 35', "'fraction'",
     "at most 1"),
]


@pytest.mark.parametrize("body,key,text", BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_bad_limit_exit_2_one_line(tmp_path, capsys, body, key, text):
    p = tmp_path / "bad.toml"
    p.write_text(BASE + "\n[[limit]]\n" + body + "\n", encoding="utf-8")
    code = main(["modes", str(p)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1, err
    assert err.startswith("torsion: error: ") and "[[limit]] #1" in err
    assert f"key {key}" in err and text in err
    assert "bad.toml:" in err  # file and line


def test_limit_must_be_array_of_tables(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text(BASE + '\n[limit]\ntype = "angle"\n', encoding="utf-8")
    assert main(["modes", str(p)]) == 2
    assert "[[limit]]" in capsys.readouterr().err


NEW = BASE + """
[[limit]]
type = "twist"
between = ["crank1", "wheel"]
max = "0.2 deg"
[[limit]]
type = "twist"
from = "gen"
to = "pinion"
max = "0.05 deg"
basis = "combined"
speeds = "sweep"
[[limit]]
type = "angle"
at = "crank1"
max = "0.1 deg"
part = "vibratory"
[[limit]]
type = "heat"
element = "nosec"
max = "1.5 kW"
[[limit]]
type = "heat"
at = "gen"
max = "200 W"
range = ["600 rpm", "1800 rpm"]
[[limit]]
type = "iacs_m68"
element = "s1"
sigma_b = "600 N/mm^2"
ck = 0.45
rated_speed = "1500 rpm"
speeds = "operating"
"""


def test_twist_heat_part_speeds_read_and_round_trip():
    import math

    m = loads(NEW)
    tw, tw2, ang, heat, sheat, m68 = m.limits
    assert tw.type == "twist" and tw.between == ("crank1", "wheel")
    assert tw.max == pytest.approx(math.radians(0.2)) and tw.speeds == "operating"
    assert tw2.between == ("gen", "pinion") and tw2.basis == "combined"
    assert tw2.speeds == "sweep"
    assert ang.part == "vibratory" and ang.speeds == "operating"
    assert heat.element == "nosec" and heat.max == 1500.0 and heat.at is None
    assert sheat.at == "gen" and sheat.max == 200.0
    # UR M68 bounds its own speeds: the whole sweep unless told otherwise
    assert loads(GOOD).limits[5].speeds == "sweep" and m68.speeds == "operating"
    again = loads(dumps(m))
    assert again == m and again.limits == m.limits


BAD_NEW = [
    ('type = "twist"\nmax = "0.1 deg"', "'between'", "give the two stations"),
    ('type = "twist"\nbetween = ["crank1"]\nmax = "0.1 deg"', "'between'", "two station"),
    ('type = "twist"\nbetween = ["crank1", "gem"]\nmax = "0.1 deg"', "'between'",
     "did you mean 'gen'"),
    ('type = "twist"\nbetween = ["gen", "gen"]\nmax = "0.1 deg"', "'between'", "different"),
    ('type = "twist"\nfrom = "gen"\nmax = "0.1 deg"', "'to'", "give the two stations"),
    ('type = "twist"\nbetween = ["crank1", "gen"]\nfrom = "gen"\nmax = "0.1 deg"',
     "'between'", "not both"),
    ('type = "angle"\nat = "crank1"\nmax = "0.1 deg"\npart = "rolling"', "'part'",
     "vibratory"),
    ('type = "angle"\nat = "crank1"\nmax = "0.1 deg"\nspeeds = "all"', "'speeds'",
     "sweep"),
    ('type = "heat"\nmax = "1 kW"', "'element'", "exactly one"),
    ('type = "heat"\nelement = "s1"\nat = "gen"\nmax = "1 kW"', "'at'", "exactly one"),
    ('type = "heat"\nelement = "s9"\nmax = "1 kW"', "'element'", "no element"),
    ('type = "heat"\nelement = "s1"\nmax = "1 kN*m"', "'max'", "power"),
]


@pytest.mark.parametrize("body,key,text", BAD_NEW, ids=[b[1] + ":" + b[2] for b in BAD_NEW])
def test_bad_new_limit_exit_2_one_line(tmp_path, capsys, body, key, text):
    test_bad_limit_exit_2_one_line(tmp_path, capsys, body, key, text)


def test_the_criteria_check_themselves_in_python():
    """The checks between values are the criteria's own: the file's messages, with their
    key, from Python too (a design feature's name as ``ck`` gives its C_K)."""
    from torsion.criteria import (
        AngleLimit,
        CouplingLimit,
        GoodmanLimit,
        HeatLimit,
        IacsM68Limit,
        StressLimit,
        TwistLimit,
    )
    from torsion.errors import ModelError

    m68 = IacsM68Limit("s", 6e8, "shrink_fit", 100.0)
    assert (m68.ck, m68.feature) == (1.0, "shrink_fit")
    for make, key, words in [
        (lambda: StressLimit("s"), "per_order", "and/or 'combined'"),
        (lambda: CouplingLimit("s"), "tkw", "at least one"),
        (lambda: HeatLimit(1.0), "element", "exactly one"),
        (lambda: HeatLimit(1.0, element="s", at="A"), "at", "exactly one"),
        (lambda: GoodmanLimit("s", 8e8, reliability=0.3), "reliability", "0.5 <= R < 1"),
        (lambda: IacsM68Limit("s", 2e9, 0.5, 100.0), "sigma_b", "N/mm^2"),
        (lambda: IacsM68Limit("s", 6e8, 1.5, 100.0), "ck", "at most 1"),
        (lambda: IacsM68Limit("s", 6e8, "keyway", 100.0), "ck", "keyway_tapered"),
        (lambda: TwistLimit(("A", "A"), 0.1), "between", "different"),
        (lambda: TwistLimit(("A",), 0.1), "between", "two station names"),
        (lambda: AngleLimit("A", 0.1, rolling_stations=("A",)), "rolling_stations",
         "vibratory"),
    ]:
        with pytest.raises(ModelError) as exc:
            make()
        assert exc.value.key == key and words in str(exc.value), str(exc.value)
