"""Input checks of issue 9: unit traps (6), messages that point the right way (7) and
robustness at the extremes (14).

Each test states the wrong behaviour of the code before the fix it guards.
"""

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import torsion
from torsion.cli import main
from torsion.errors import AnalysisError, ModelFileError, UnitError
from torsion.units import to_si

TWO = """
[model]
name = "two"
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 1.0
[[shaft]]
name = "s"
from = "A"
to = "B"
stiffness = 2e4
"""

# One inch-pound-force: 0.0254 m x 4.4482216152605 N (exact definitions).
IN_LBF = 0.0254 * 4.4482216152605


# ------------------------------------------------------------------ 6: unit traps
@pytest.mark.parametrize(("text", "kind", "message"), [
    ("8 N*m", "stiffness", r"got '8 N\*m' which has no angle in it \(write e.g. "
                           r"'8 N\*m/rad'\)"),
    ("3 N*m*s", "damping", "which has no angle"),
    ("5 kN*m/rad", "torque", r"which is per radian \(write e.g. '5 kN\*m'\)"),
    ("2 N*m/rad^2", "stiffness", "radian\\^-2, not radian\\^-1"),
    ("1 rad", "dimensionless", "has an angle"),
])
def test_the_angle_is_part_of_the_dimension(text, kind, message):
    """pint treats the radian as dimensionless: '8 N*m' used to be accepted as a
    stiffness (8 N*m/rad)."""
    with pytest.raises(UnitError, match=message):
        to_si(text, kind)


def test_angle_units_convert_exactly():
    """Per-degree and inch-pound units convert by their definitions (independent
    reference: the exact inch and pound-force)."""
    assert to_si("1.2e6 in*lbf/deg", "stiffness") == pytest.approx(
        1.2e6 * IN_LBF * 180 / math.pi, rel=1e-14)
    assert to_si("150 N*m*s/rad", "damping") == 150.0
    assert to_si("2 kN*m", "torque") == 2000.0
    assert to_si("90 deg", "angle") == pytest.approx(math.pi / 2, rel=1e-15)
    assert to_si("10 %", "dimensionless") == pytest.approx(0.1, rel=1e-15)


@pytest.mark.parametrize(("table", "message"), [
    ('[operating]\nsweep = [800, 6500]', r"key 'sweep': \[800, 6500\] has no unit: write "
                                         r"e.g. \['800 rpm', '6500 rpm'\]"),
    ('[operating]\nsweep = ["0 rpm", 6500]', r"key 'sweep'.*has no unit"),
    ('[operating]\nsweep = ["0 rpm", "800"]', r"key 'sweep'\[1\]: '800' has no unit"),
    ('[operating]\nsweep = ["0 rpm", "3000 rpm"]\nrange = [1450, 1550]',
     r"key 'range'.*has no unit"),
    ('[[excitation]]\ntype = "harmonic"\nat = "A"\norder = 1\namplitude = 1\n'
     'speed_exponent = 2\nreference_speed = 1500', r"key 'reference_speed': 1500 has no "
                                                   r"unit: write e.g. '1500 rpm'"),
])
def test_bare_speeds_are_refused_with_a_hint(table, message):
    """A bare speed used to be read as rad/s: sweep = [800, 6500] was 7,639-62,070 rpm."""
    with pytest.raises(ModelFileError, match=message):
        torsion.loads(TWO + table)


def test_zero_and_speeds_with_units_are_read():
    m = torsion.loads(TWO + '[operating]\nsweep = [0, "6500 rpm"]\n'
                            'range = ["50 Hz", "3000 rpm"]\n')
    assert m.operating.sweep == pytest.approx((0.0, 6500 * 2 * math.pi / 60), rel=1e-15)
    assert m.operating.range == pytest.approx((100 * math.pi, 100 * math.pi), rel=1e-15)


def test_bare_frequency_of_a_coupling_is_refused():
    with pytest.raises(ModelFileError, match=r"key 'frequency': 100 has no unit: write "
                                             r"e.g. '100 Hz'"):
        torsion.loads(TWO + '[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\n'
                            'stiffness = 1e5\nrelative_damping = 0.8\nfrequency = 100\n')


def test_saved_speeds_and_frequencies_carry_their_unit():
    """The writers put 'rad/s' on what the reader now refuses bare: a round trip of a
    damping law, a Rayleigh pair and a propeller law reads back equal."""
    text = (TWO.replace('stiffness = 2e4', 'stiffness = 2e4\nloss_factor = 0.1\n'
                                           'damping_frequency = "20 Hz"')
            .replace('name = "A"\ninertia = 1.0', 'name = "A"\ninertia = 1.0\n'
                     'propeller_damping = {torque = "1 kN*m", speed = "110 rpm"}')
            + '[damping]\ntype = "rayleigh"\nratios = [0.01, 0.02]\n'
              'frequencies = ["5 Hz", "50 Hz"]\n')
    m = torsion.loads(text)
    again = torsion.loads(torsion.dumps(m))
    assert again.train == m.train and again.damping == m.damping
    assert "rad/s" in torsion.dumps(m)


# ------------------------------------------- 7: messages that point the right way
def test_misspelt_stiffness_next_to_a_diameter_is_named():
    """It used to be reported as a missing 'material' (the shaft looked like one from
    geometry)."""
    text = TWO.replace("stiffness = 2e4", 'stifness = 2e4\ndiameter = "0.1 m"')
    with pytest.raises(ModelFileError, match=r"\[\[shaft\]\] #1 's', key 'stifness': "
                                             r"unknown key \(did you mean 'stiffness'\?\)"):
        torsion.loads(text)


def test_misspelt_key_is_named_before_a_missing_one():
    """A typo in an excitation used to surface as the required key it replaced."""
    with pytest.raises(ModelFileError, match=r"key 'amplitud': unknown key \(did you "
                                             r"mean 'amplitude'\?\)"):
        torsion.loads(TWO + '[[excitation]]\ntype = "harmonic"\nat = "A"\norder = 1\n'
                            'amplitud = 1\n')


def test_misspelt_tkw_is_named():
    """It used to be 'give at least one of tkw, pkw, tkmax'."""
    with pytest.raises(ModelFileError, match=r"key 'tkv': unknown key \(did you mean "
                                             r"'tkw'\?\)"):
        torsion.loads(TWO + '[[limit]]\ntype = "coupling"\nelement = "s"\n'
                            'tkv = "5 kN*m"\n')


def test_unknown_key_beats_an_error_inside_a_nested_table():
    text = TWO.replace('inertia = 1.0\n[[inertia]]\nname = "B"',
                       'geometry = {shape = "disc", diameter = -1, length = "1 m"}\n'
                       'materal = "steel"\n[[inertia]]\nname = "B"', 1)
    text = text.replace('name = "A"\ninertia = 1.0\n', 'name = "A"\n', 1)
    with pytest.raises(ModelFileError, match=r"key 'materal': unknown key \(did you "
                                             r"mean 'material'\?\)"):
        torsion.loads(text)


def test_every_key_of_the_shipped_models_is_in_the_key_sets():
    """The key sets that name unknown keys first hold every key a valid model uses (a
    key missing from them would be misreported when its table has another error)."""
    import tomllib

    from torsion.io.excitation_file import EXCITATION_KEYS, OPERATING_KEYS
    from torsion.io.model_file import TABLE_KEYS, bundled_examples, example_path

    sets = dict(TABLE_KEYS, excitation=EXCITATION_KEYS)
    paths = [example_path(n) for n in bundled_examples()]
    paths += sorted((Path(__file__).parent.parent / "data").glob("*.toml"))
    seen = 0
    for p in paths:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
        assert set(doc.get("operating", {})) <= OPERATING_KEYS, p
        for table, keys in sets.items():
            for item in doc.get(table, []) if table != "model" else [doc.get("model", {})]:
                assert set(item) <= keys, (p, table, set(item) - keys)
                seen += 1
    assert seen > 50


def test_examples_copy_does_not_overwrite(tmp_path, capsys):
    """--copy --to FILE used to overwrite an edited file silently."""
    dest = tmp_path / "m.toml"
    dest.write_text("# my edits\n", encoding="utf-8")
    assert main(["examples", "--copy", "turbine-generator", "--to", str(dest)]) == 2
    out, err = capsys.readouterr()
    assert "the file exists; give --force" in err and len(err.splitlines()) == 1
    assert dest.read_text(encoding="utf-8") == "# my edits\n"
    assert main(["examples", "--copy", "turbine-generator", "--to", str(dest),
                 "--force"]) == 0
    assert dest.read_text(encoding="utf-8") == torsion.io.model_file.example_path(
        "turbine-generator").read_text(encoding="utf-8")
    new = tmp_path / "new.toml"
    assert main(["examples", "--copy", "geared-branch", "--to", str(new)]) == 0
    assert torsion.load_model(new).train.name


# ----------------------------------------------------- 14: robustness at the extremes
def _run_bad(tmp_path, capsys, text, command="modes", extra=()):
    path = tmp_path / "m.toml"
    path.write_text(text, encoding="utf-8")
    code = main([command, str(path), *extra])
    out, err = capsys.readouterr()
    assert code == 2, err
    assert out == "" and "Traceback" not in err and "Warning" not in err
    (line,) = err.splitlines()
    assert line.startswith("torsion: error: ") and len(line) <= 300, line
    return line


@pytest.mark.parametrize(("edit", "message"), [
    (("stiffness = 2e4", "stiffness = 1e308"), r"1e\+308 is outside the range accepted for "
                                               r"a torsional stiffness"),
    (("inertia = 1.0", "inertia = 1e-300"), "outside the range accepted for a mass moment"),
    (("stiffness = 2e4", 'stiffness = 2e4\ndiameter = 1e308'), "outside the range accepted "
                                                                "for a length"),
    (("stiffness = 2e4", 'stiffness = 2e4\nscf = 1e300'), "too large: at most 1e"),
])
def test_extreme_values_are_refused_at_load(tmp_path, capsys, edit, message):
    """These gave tracebacks (overflow in the assembly) or 0 Hz 'elastic' modes."""
    import re

    line = _run_bad(tmp_path, capsys, TWO.replace(*edit, 1))
    assert re.search(message, line), line


def test_extreme_gear_ratio_is_refused(tmp_path, capsys):
    text = TWO + ('[[inertia]]\nname = "C"\ninertia = 1.0\n[[gear]]\nname = "g"\n'
                  'from = "B"\nto = "C"\nratio = 1e-160\n')
    line = _run_bad(tmp_path, capsys, text, "mass-elastic", ["--json"])
    assert "key 'ratio': must be at least 0.0001, got 1e-160" in line


@pytest.mark.parametrize(("operating", "message"), [
    ("points = 1000000", "key 'points': 1e\\+06 is too large: at most 100000"),
    ("orders = [" + ", ".join(["1.5"] * 20_000) + "]",
     "key 'orders': 20000 values: at most 1000"),
    ("orders = [" + ", ".join(["-1"] * 200_000) + "]",
     "key 'orders': 200000 values: at most 1000"),
], ids=["points 1e6", "20000 orders", "200000 bad orders"])
def test_operating_counts_are_bounded(tmp_path, capsys, operating, message):
    """points = 1e6 and 20,000 orders ran out of time or memory; a bad 200,000-long list
    was echoed whole (megabytes on one line)."""
    import re

    text = TWO + f'[operating]\nsweep = ["0 rpm", "3000 rpm"]\n{operating}\n'
    line = _run_bad(tmp_path, capsys, text)
    assert re.search(message, line) and len(line) < 400, line


def test_long_quantity_strings_are_refused_fast(monkeypatch):
    """pint's parser took 7-18 s on a 30 kB unknown unit (quadratic in its length): such a
    string is refused before pint sees it (checked by a parser that must not be called,
    not by a timing)."""
    import torsion.units as units

    def never(text):
        raise AssertionError(f"pint was given a {len(text)}-character string")

    monkeypatch.setattr(units, "_parse_quantity", never)
    for text in ("x" * 30_000, "1 " + "N" * 30_000, "1 m" + "*m" * 15_000):
        with pytest.raises(UnitError, match="at most 200 are read"):
            to_si(text, "stiffness")


def test_messages_are_cut_short(tmp_path, capsys):
    line = _run_bad(tmp_path, capsys, TWO.replace('name = "s"', 'name = "' + "s" * 5000
                                                  + '"\ncolour = 1'))
    assert "unknown key" in line and "..." in line


def test_internal_errors_are_one_line_that_says_so(monkeypatch, capsys):
    """A bug is not hidden as an input error, nor shown as a traceback."""
    import torsion.cli as cli

    def broken(args):
        raise TypeError("something went wrong " + "x" * 1000)

    monkeypatch.setattr(cli, "cmd_mass_elastic", broken)
    code = main(["mass-elastic", "example:turbine-generator"])
    err = capsys.readouterr().err
    (line,) = err.splitlines()
    assert code == 2 and line.startswith("torsion: internal error: TypeError: ")
    assert len(line) <= 300


def test_numpy_warnings_are_not_printed(monkeypatch, capsys):
    """RuntimeWarnings used to be printed next to the error line."""
    import torsion.cli as cli

    def noisy(args):
        np.log(np.zeros(3))
        np.float64(1e308) * 10
        raise AnalysisError("the real message")

    monkeypatch.setattr(cli, "cmd_modes", noisy)
    assert main(["modes", "example:turbine-generator"]) == 2
    err = capsys.readouterr().err
    assert err == "torsion: error: the real message\n"


def test_non_finite_json_is_an_error(monkeypatch, capsys):
    import torsion.cli as cli

    def nan_result(args):
        cli._emit_json({"omega": [1.0, float("nan")]})
        return 0

    monkeypatch.setattr(cli, "cmd_modes", nan_result)
    assert main(["modes", "example:turbine-generator", "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("torsion: error: the results are not finite")


def test_response_not_finite_at_any_speed_is_an_error():
    """All-null results used to exit 0; NaN at 0 rpm alone (a free train) is an answer."""
    from torsion.analysis.response_run import _check_finite

    speeds = np.array([0.0, 10.0, 20.0])
    good = np.ones((3, 1, 2), complex)
    good[0] = np.nan
    model = SimpleNamespace(source="m.toml", name="m")
    _check_finite(SimpleNamespace(speeds=speeds, angle=good, torque=good), model)
    bad = np.full((3, 1, 2), np.nan + 0j)
    with pytest.raises(AnalysisError, match="not finite at any speed"):
        _check_finite(SimpleNamespace(speeds=speeds, angle=good, torque=bad), model)


def test_values_derived_from_geometry_are_bounded_too(tmp_path, capsys):
    """A 10 km shaft 1 micrometre long: its lumped inertia (3.8e12 kg*m^2) is refused
    like a typed one, naming the station and the shaft it came from."""
    text = TWO.replace("stiffness = 2e4", 'diameter = "10 km"\nlength = "1 um"\n'
                                          'material = "steel"')
    line = _run_bad(tmp_path, capsys, text)
    assert "inertia 'A', key 'inertia': 3.8" in line and "half of shaft 's'" in line


def test_cli_points_are_bounded(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["response", "example:diesel-generator", "--points", "1000000"])
    assert exc.value.code == 2
    assert "at most 100000 speeds" in capsys.readouterr().err


def test_cli_speeds_are_bounded(capsys):
    """--sweep 0:1e300 ran to 1e300 rpm and answered."""
    assert main(["campbell", "example:diesel-generator", "--sweep", "0:1e300"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("torsion: error: option --sweep: '1e+300 rpm' is outside the "
                          "range")


def test_a_plain_value_error_is_not_passed_off_as_an_input_error(monkeypatch, capsys):
    """Only torsion's own errors (and unreadable files) are input errors: a ValueError
    from numpy or a bug says 'internal error'."""
    import torsion.cli as cli

    def broken(args):
        raise ValueError("too many values to unpack")

    monkeypatch.setattr(cli, "cmd_modes", broken)
    assert main(["modes", "example:turbine-generator"]) == 2
    assert capsys.readouterr().err.startswith("torsion: internal error: ValueError: ")
