"""The battery of bad model files: one line on stderr, exit code 2, no traceback.

Each row is (file in tests/bad_models/, regex the message must match).  The regex
names the file (with the line of the offending table where there is one), the part
and the key, so a message that lost its location fails the test.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import torsion
from torsion.cli import main

BAD = Path(__file__).parent.parent / "bad_models"
SRC = Path(torsion.__file__).resolve().parent.parent

CASES = [
    ("missing_inertia_key", r"missing_inertia_key\.toml:8: \[\[inertia\]\] #2 'LP', "
                            r"key 'inertia': is missing"),
    ("missing_inertia_part", r":22: shaft 'LP-GEN', key 'to': no inertia is called 'GENN' "
                             r"\(did you mean 'GEN'\?\)"),
    ("negative_stiffness", r":22: \[\[shaft\]\] #2 'LP-GEN', key 'stiffness': must not be "
                           r"negative"),
    ("disconnected", r":12: parts not connected .* inertia\(s\) 'GEN'"),
    ("closed_loop", r":28: shaft 'HP-GEN' closes a loop \(HP-GEN -> HP-LP -> LP-GEN\)"),
    ("wrong_units", r":8: \[\[inertia\]\] #2 'LP', key 'inertia': expected a mass moment "
                    r"of inertia \(kg\*m\^2\), got '3000 kg' which is \[mass\]"),
    ("unknown_key", r":8: \[\[inertia\]\] #2 'LP', key 'dampng': unknown key \(did you "
                    r"mean 'damping'\?\)"),
    ("misspelt_required_key", r":22: \[\[shaft\]\] #2 'LP-GEN', key 'stifness': unknown "
                              r"key \(did you mean 'stiffness'\?\)"),
    ("misspelt_stiffness_with_diameter", r":22: \[\[shaft\]\] #2 'LP-GEN', key "
                                         r"'stifness': unknown key \(did you mean "
                                         r"'stiffness'\?\)"),
    ("misspelt_tkw", r":30: \[\[limit\]\] #1, key 'tkv': unknown key \(did you mean "
                     r"'tkw'\?\)"),
    ("bare_sweep", r":30: \[operating\], key 'sweep': \[800, 6500\] has no unit: write "
                   r"e.g. \['800 rpm', '6500 rpm'\]"),
    ("stiffness_as_torque", r":22: \[\[shaft\]\] #2 'LP-GEN', key 'stiffness': expected a "
                            r"torsional stiffness \(N\*m/rad\), got '8 N\*m' which has no "
                            r"angle in it \(write e.g. '8 N\*m/rad'\)"),
    ("nan_value", r":22: \[\[shaft\]\] #2 'LP-GEN', key 'stiffness': expected a finite "
                  r"value .* got nan"),
    ("inf_value", r":12: \[\[inertia\]\] #3 'GEN', key 'inertia': expected a finite "
                  r"value .* got inf"),
    ("bad_syntax", r"bad_syntax\.toml: not valid TOML: .*\(at line 9, column \d+\)"),
    ("wrong_type_number", r":4: \[\[inertia\]\] #1 'HP', key 'inertia': expected .* got "
                          r"the boolean True"),
    ("wrong_type_name", r":12: \[\[inertia\]\] #3, key 'name': expected a non-empty "
                        r"string, got 7"),
    ("zero_inertia_not_eliminable", r":28: inertia 'FLANGE': key 'inertia' is zero but no "
                                    r"spring holds it"),
    ("duplicate_name", r":12: inertia 'LP', key 'name': the name is used twice"),
    ("gear_ratio_zero", r":23: \[\[gear\]\] #1 'box', key 'ratio': must be positive, "
                        r"got 0"),
    ("gear_ratio_negative", r":23: \[\[gear\]\] #1 'box', key 'ratio': must be positive, "
                            r"got -2.5"),
    ("unknown_table", r"unknown table \[shafts\] \(did you mean 'shaft'\?\)"),
    ("table_not_array", r"'inertia' must be an array of tables: write \[\[inertia\]\]"),
    ("unknown_reference", r":1: \[model\], key 'reference': no inertia is called "
                          r"'GENERATOR'"),
    ("gear_to_ground", r":28: gear 'box', key 'to': a gear cannot end at 'ground'"),
    ("same_ends", r":22: shaft 'LP-GEN', key 'to': 'from' and 'to' are the same"),
    ("format_version", r":1: \[model\], key 'format_version': this torsion reads format 1"),
    ("no_inertia", r"no_inertia\.toml: the model has no \[\[inertia\]\]"),
    ("nonexistent", r"nonexistent\.toml: no such model file"),
]


def test_every_bad_file_is_in_the_table():
    files = {p.stem for p in BAD.glob("*.toml")}
    assert files == {name for name, _ in CASES} - {"nonexistent"}


@pytest.mark.parametrize("command", ["modes", "mass-elastic"])
@pytest.mark.parametrize(("name", "pattern"), CASES)
def test_bad_file_in_process(name, pattern, command, capsys):
    code = main([command, str(BAD / f"{name}.toml")])
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("torsion: error: ")
    assert "Traceback" not in err
    import re

    assert re.search(pattern, lines[0]), lines[0]


@pytest.mark.parametrize(("name", "pattern"), [CASES[1], CASES[4], CASES[10], CASES[13],
                                               CASES[-1]])
def test_bad_file_subprocess(name, pattern):
    env = dict(os.environ, PYTHONPATH=str(SRC))
    env.pop("TORSION_DEBUG", None)
    proc = subprocess.run([sys.executable, "-m", "torsion", "modes", str(BAD / f"{name}.toml")],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    import re

    assert re.search(pattern, lines[0]), lines[0]


@pytest.mark.parametrize(("name", "pattern"), CASES[:-1])
def test_bad_file_raises_a_model_error_from_the_api(name, pattern):
    # The same files through the Python API: a TorsionError subclass of ValueError.
    with pytest.raises(torsion.ModelError, match=pattern):
        torsion.assemble(torsion.load_model(BAD / f"{name}.toml").train).condensed()
