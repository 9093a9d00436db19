"""Items of list-valued keys by path (issue 12): ``NAME.KEY[i]`` and
``NAME.KEY[i].SUBKEY``: set by path == edit that item of the model file and reload, the
value read back, and one clear message for a bad index or key, in Python and in study
and candidate files."""

from __future__ import annotations

import tomllib

import pytest
import tomli_w

from torsion.errors import ModelError, ModelFileError
from torsion.io.model_file import example_path, load_model, loads
from torsion.study import get, parameter, scale, set_values


def edited(example, table, name, edit):
    data = tomllib.loads(example_path(example).read_text(encoding="utf-8"))
    hits = [t for t in data[table] if t.get("name") == name]
    assert len(hits) == 1
    edit(hits[0])
    return loads(tomli_w.dumps(data))


def _set(key, i, sub, value):
    def edit(t):
        if sub is None:
            v = t[key]
            t[key] = list(v) if isinstance(v, list) else [v, v, v]
            t[key][i] = value
        elif isinstance(t[key], dict):
            t[key][sub] = value
        else:
            t[key][i][sub] = value
    return edit


# (example, table, path, value as text)
CASES = [
    ("compressor-from-geometry", "shaft", "MOTOR_SHAFT.sections[1].diameter", "0.21 m"),
    ("compressor-from-geometry", "shaft", "MOTOR_SHAFT.sections[0].length", "0.5 m"),
    ("compressor-from-geometry", "inertia", "FLYWHEEL.geometry[1].inner_diameter",
     "0.4 m"),
    ("compressor-from-geometry", "crank", "CRANK.throw_inertia[1]", "1300 lb*in^2"),
    ("hybrid-i4-dmf", "dmf", "DMF.stages[1].angle", "60 deg"),
    ("hybrid-i4-dmf", "dmf", "DMF.stages[0].stiffness", "4 N*m/deg"),
]


@pytest.mark.parametrize("example,table,path,text", CASES)
def test_item_by_path_equals_editing_the_file(example, table, path, text):
    m = load_model(f"example:{example}")
    name, rest = path.split(".", 1)
    key, _, tail = rest.partition("[")
    i = int(tail.split("]")[0])
    sub = tail.split("].", 1)[1] if "]." in tail else None
    by_path = set_values(m, {path: text})
    by_file = edited(example, table, name, _set(key, i, sub, text))
    assert by_path.train == by_file.train
    assert by_path.train != m.train


def test_get_and_scale_one_item():
    m = load_model("example:compressor-from-geometry")
    assert get(m, "MOTOR_SHAFT.sections[1].diameter") == pytest.approx(0.20)
    p = parameter(m, "MOTOR_SHAFT.sections[0].length")
    assert (p.value_si, p.kind, p.unit_text) == (pytest.approx(0.40), "length", "m")
    m2 = scale(m, {"CRANK.throw_inertia[2]": 2.0})
    crank = next(c for c in m2.train.components if c.name == "CRANK")
    one = get(m, "CRANK.throw_inertia")
    assert crank.throw_inertia == pytest.approx((one, one, 2 * one), rel=1e-15)
    assert get(m2, "CRANK.throw_inertia[2]") == pytest.approx(2 * one, rel=1e-15)
    # a uniform section stays uniform, a stress section is not touched
    m3 = set_values(m, {"MOTOR_SHAFT.sections[0].diameter": "0.3 m"})
    sh = next(s for s in m3.train.given[1] if s.name == "MOTOR_SHAFT")
    assert (sh.sections[0].diameter, sh.sections[0].end_diameter) == (0.3, 0.3)
    assert sh.diameter == pytest.approx(0.20)
    # two items of one list in one call
    m4 = set_values(m, {"MOTOR_SHAFT.sections[0].length": 0.5,
                        "MOTOR_SHAFT.sections[1].length": 0.25})
    sh = next(s for s in m4.train.given[1] if s.name == "MOTOR_SHAFT")
    assert [p.length for p in sh.sections] == [0.5, 0.25]


@pytest.mark.parametrize("path, words", [
    ("MOTOR_SHAFT.sections[2].diameter",
     "index 2 is out of range: 'sections' has 2 item(s), indices 0 to 1"),
    ("MOTOR_SHAFT.sections[-1].diameter", "must be a whole number >= 0"),
    ("MOTOR_SHAFT.sections[a].diameter", "must be a whole number >= 0"),
    ("MOTOR_SHAFT.sections[0].diamter", "no numeric key 'diamter' (did you mean "
                                        "'diameter'?)"),
    ("MOTOR_SHAFT.sections[0]", "the items of 'sections' are tables"),
    ("CRANK.throw_inertia[3]", "index 3 is out of range: 'throw_inertia' has 3 item(s)"),
    ("CRANK.journal_diameter[0]", "'journal_diameter' is one number, not a list"),
    ("CRANK.throw_inertia[0].x", "are numbers, not tables"),
    ("NOPE.sections[0].length", "has no part or component 'NOPE'"),
    ("FLYWHEEL.geometry[2].diameter", "index 2 is out of range"),
    ("MOTOR_SHAFT.sectons[0].length", "has no numeric key 'sectons'"),
    # a list addressed without its index said "no part or component 'MOTOR_SHAFT.sections'"
    ("MOTOR_SHAFT.sections.diameter", "'sections' of 'MOTOR_SHAFT' is a list: address one "
                                      "of its items, 'MOTOR_SHAFT.sections[i].diameter'"),
])
def test_bad_item_paths_one_line(path, words):
    m = load_model("example:compressor-from-geometry")
    with pytest.raises(ModelError) as exc:
        parameter(m, path)
    msg = str(exc.value)
    assert words in msg and "\n" not in msg and repr(path) in msg, msg


def test_item_paths_in_candidate_and_study_files(tmp_path):
    from torsion.study.candidates import read_candidates
    from torsion.study.file import load_study
    from torsion.study.sampling import resolve

    m = load_model("example:compressor-from-geometry")
    good = tmp_path / "c.toml"
    good.write_text('[[candidate]]\nname = "thicker"\n'
                    'set = { "MOTOR_SHAFT.sections[1].diameter" = "0.22 m" }\n',
                    encoding="utf-8")
    (c,) = read_candidates(good, m)
    assert get(c.apply(m), "MOTOR_SHAFT.sections[1].diameter") == pytest.approx(0.22)
    bad = tmp_path / "b.toml"
    bad.write_text('[[candidate]]\nname = "x"\n'
                   'scale = { "MOTOR_SHAFT.sections[5].diameter" = 1.1 }\n',
                   encoding="utf-8")
    with pytest.raises((ModelError, ModelFileError), match=r"index 5 is out of range"):
        read_candidates(bad, m)
    st = tmp_path / "s.toml"
    st.write_text('[study]\nname = "s"\nkind = "grid"\n\n[[study.parameter]]\n'
                  'path = "MOTOR_SHAFT.sections[1].diameter"\n'
                  'values = ["0.19 m", "0.21 m"]\n\n[[study.output]]\nname = "f1"\n'
                  'quantity = "frequency"\nmode = 1\n', encoding="utf-8")
    (r,) = resolve(load_study(st), m)
    assert r.path == "MOTOR_SHAFT.sections[1].diameter"
    assert list(r.values) == pytest.approx([0.19, 0.21])


def test_a_key_set_through_another_one_is_named_so():
    """A pendulum given by its order: its 'length' is a key of the table, but not given;
    the message said "has no numeric key 'length'" as if the key did not exist."""
    from pathlib import Path

    m = load_model(Path(__file__).parents[2] / "examples/studies/pendulum-engine.toml")
    with pytest.raises(ModelError) as exc:
        parameter(m, "CPVA.length")
    msg = str(exc.value)
    assert "'length' is not given for 'CPVA' in the model" in msg and "order" in msg, msg
    assert "\n" not in msg
