"""Studies (issue 12 items 3 and 6): the study file, the draws, the runner, resume, Dask.

The model is examples/studies/tva-one-mass.toml (two stations, ~15 ms a case with its
forced response), so every test runs real cases.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.cli import main
from torsion.errors import ModelFileError
from torsion.study.file import loads_study
from torsion.study.runner import run_study
from torsion.study.sampling import case_values, resolve

ROOT = Path(__file__).resolve().parents[2]
MODEL_FILE = ROOT / "examples" / "studies" / "tva-one-mass.toml"

STUDY = """\
[study]
name = "spread"
kind = "monte_carlo"
cases = {cases}
seed = 7

[[study.parameter]]
path = "K.stiffness"
distribution = "normal"
cv = 0.1

[[study.parameter]]
path = "TVA.damping"
distribution = "lognormal"
cv = 0.3

[[study.parameter]]
path = "MAIN.inertia"
distribution = "uniform"
range = ["0.9 kg*m^2", "1.1 kg*m^2"]

[[study.output]]
name = "f1"
quantity = "frequency"
mode = 1

[[study.output]]
name = "peak"
quantity = "peak_angle"
at = "MAIN"
points = 60
"""


@pytest.fixture(scope="module")
def model():
    return torsion.load_model(MODEL_FILE)


def study(cases=12):
    return loads_study(STUDY.format(cases=cases), "spread.toml")


# ------------------------------------------------------------------ the file
BAD = [
    ("kind = \"monte_carlo\"", "kind = \"montecarlo\"", "spread.toml:1: [study], key 'kind'"
     ": expected one of 'monte_carlo', 'grid', 'optimise', got 'montecarlo' (did you mean"),
    ("cv = 0.1", "cv = 0.1\nsdt = 3", "spread.toml:7: [[study.parameter]] #1, key 'sdt': "
     "unknown key (did you mean 'std'?)"),
    ("cv = 0.1", "", "spread.toml:7: [[study.parameter]] #1, key 'cv': a normal parameter "
     "takes exactly one of 'cv' and 'std'"),
    ("path = \"K.stiffness\"", "path = \"Kstiffness\"", "key 'path': expected NAME.KEY"),
    ("mode = 1", "", "spread.toml:22: [[study.output]] #1 'f1', key 'mode': a 'frequency' "
     "output needs 'mode'"),
    ("quantity = \"peak_angle\"", "quantity = \"peak_angel\"", "did you mean 'peak_angle'"),
    ("name = \"peak\"", "name = \"f1\"", "the column 'f1' is taken"),
    ("cases = {cases}", "cases = 0", "key 'cases': must be at least 1"),
    ("range = [\"0.9 kg*m^2\", \"1.1 kg*m^2\"]", "range = [1.1]", "expected [lo, hi]"),
]


@pytest.mark.parametrize("old, new, message", BAD)
def test_bad_study_files(old, new, message):
    text = STUDY.replace(old, new).format(cases=4)
    with pytest.raises(ModelFileError) as exc:
        loads_study(text, "spread.toml")
    assert message in str(exc.value)
    assert "\n" not in str(exc.value)


def test_bad_values_against_the_model(model):
    s = loads_study(STUDY.replace("K.stiffness", "K.stifness").format(cases=3), "s.toml")
    with pytest.raises(ModelFileError, match=r"s.toml:7: \[\[study.parameter\]\] #1, key "
                                             r"'path': .*stiffness"):
        resolve(s, model)
    s = loads_study(STUDY.replace("kg*m^2", "N*m").format(cases=3), "s.toml")
    with pytest.raises(ModelFileError, match=r"s.toml:17: .*key 'range'"):
        resolve(s, model)


def test_bad_output_against_the_model(model):
    s = loads_study(STUDY.replace('at = "MAIN"', 'at = "MIAN"').format(cases=3), "s.toml")
    with pytest.raises(torsion.ModelError, match=r"s.toml:27: \[\[study.output\]\] #2 'peak',"
                                                 r" key 'at': no station 'MIAN' \(did you "
                                                 r"mean 'MAIN'\?\)"):
        run_study(model, s, workers=1)


# ------------------------------------------------------------------ the draws
def test_draws_depend_only_on_seed_and_case(model):
    s = study(50)
    r = resolve(s, model)
    a = case_values(s, r, 37)
    assert np.array_equal(a, case_values(s, r, 37))
    assert not np.array_equal(a, case_values(s, r, 36))
    other_seed = loads_study(STUDY.replace("seed = 7", "seed = 8").format(cases=50))
    assert not np.array_equal(a, case_values(other_seed, r, 37))
    # more cases do not change case 37
    assert np.array_equal(a, case_values(study(5000), resolve(study(5000), model), 37))


def test_distributions_have_their_moments(model):
    """4,000 draws: mean and cv of the normal and lognormal within 4 standard errors;
    the uniform within its bounds with its mean."""
    s = study(4000)
    r = resolve(s, model)
    x = np.array([case_values(s, r, i) for i in range(4000)])
    n = len(x)
    k, c, j = x[:, 0], x[:, 1], x[:, 2]
    assert abs(k.mean() - 1e4) < 4 * 1e3 / math.sqrt(n)
    assert k.std() / 1e4 == pytest.approx(0.1, abs=4 * 0.1 / math.sqrt(2 * n))
    assert abs(c.mean() - 1.3) < 4 * 0.39 / math.sqrt(n)
    assert np.all(c > 0)
    assert c.std() / c.mean() == pytest.approx(0.3, rel=0.1)
    assert j.min() >= 0.9 and j.max() <= 1.1
    assert abs(j.mean() - 1.0) < 4 * 0.2 / math.sqrt(12 * n)
    # the resolved quantiles agree with the draws
    assert np.percentile(k, 95) == pytest.approx(r[0].quantiles(0.95), rel=0.01)


def test_grid_is_the_product(model):
    text = """\
[study]
name = "grid"
kind = "grid"
[[study.parameter]]
path = "TVA.stiffness"
range = [400.0, 500.0]
points = 3
[[study.parameter]]
path = "TVA.damping"
values = ["1 N*m*s/rad", 2.0]
[[study.output]]
name = "f1"
quantity = "frequency"
mode = 1
"""
    s = loads_study(text)
    assert s.cases == 6
    res = run_study(model, s, workers=1)
    assert res.column("TVA.stiffness").tolist() == [400.0] * 2 + [450.0] * 2 + [500.0] * 2
    assert res.column("TVA.damping").tolist() == [1.0, 2.0] * 3
    with pytest.raises(ModelFileError, match="the product of its parameters' value counts"):
        loads_study(text.replace('kind = "grid"', 'kind = "grid"\ncases = 5'))


# ------------------------------------------------------------------ the runner
def test_case_outputs_are_the_analysis(model):
    """A row's outputs are those of torsion.Analysis of the model with its values."""
    res = run_study(model, study(3), workers=1)
    row = res.table[2]
    m = torsion.study.set_values(model, {"K.stiffness": row[1], "TVA.damping": row[2],
                                         "MAIN.inertia": row[3]})
    a = torsion.Analysis(m)
    assert row[4] == a.modes(damped=False).frequency_hz[0]
    syn = a.response(m.operating.replace(points=60)).synthesis("angle")
    peak = syn.amplitude[:, 0].max()
    assert peak <= row[5] <= peak * 1.01      # the parabola's vertex, just above the grid


def test_parallel_equals_serial_and_resume_equals_straight(model, tmp_path):
    s = study(12)
    straight = tmp_path / "straight.csv"
    r1 = run_study(model, s, output=straight, workers=1)
    r2 = run_study(model, s, output=tmp_path / "parallel.csv", workers=2)
    assert np.array_equal(r1.table, r2.table)
    assert straight.read_bytes() == (tmp_path / "parallel.csv").read_bytes()
    assert r1.table[:, 0].tolist() == list(range(12))
    # killed half-way: half the rows, the last one cut in the middle
    lines = straight.read_text().splitlines(keepends=True)
    part = tmp_path / "resumed.csv"
    part.write_text("".join(lines[:7]) + lines[7][:15])
    r3 = run_study(model, s, output=part, workers=2)
    assert r3.resumed == 6
    assert part.read_bytes() == straight.read_bytes()
    assert np.array_equal(r3.table, r1.table)
    # run again on a finished table: nothing to do, nothing changes
    r4 = run_study(model, s, output=part, workers=1)
    assert r4.resumed == 12 and part.read_bytes() == straight.read_bytes()


def test_resume_refuses_another_table(model, tmp_path):
    out = tmp_path / "t.csv"
    run_study(model, study(4), output=out, workers=1)
    other = loads_study(STUDY.replace("seed = 7", "seed = 9").format(cases=4))
    with pytest.raises(ModelFileError, match=r"t.csv:2: case 0 was run with other "
                                             r"parameter values"):
        run_study(model, other, output=out, workers=1)
    out.write_text("case,K.stif")            # killed while writing the header: a restart
    assert run_study(model, study(4), output=out, workers=1).resumed == 0
    out.write_text("a,b\n1,2\n")
    with pytest.raises(ModelFileError, match="holds another table"):
        run_study(model, study(4), output=out, workers=1)


def test_a_failing_case_is_nan_and_named(model):
    """A draw the model refuses (a negative stiffness) gives nan outputs, not a stop."""
    text = STUDY.replace("cv = 0.1", "std = 15000.0").format(cases=6)
    res = run_study(model, loads_study(text), workers=1)
    bad = res.table[:, 1] < 0
    assert bad.any() and not bad.all()
    assert np.all(np.isnan(res.table[bad, 4:]))
    assert np.all(np.isfinite(res.table[~bad, 4:]))
    assert [i for i, _ in res.failures] == np.flatnonzero(bad).tolist()
    assert "must not be negative" in res.failures[0][1]


def test_dask_local_cluster_equals_local(model):
    """The same study on a Dask LocalCluster (in-process transport, no network; two
    worker threads) gives the same table."""
    distributed = pytest.importorskip("distributed")
    s = study(8)
    local = run_study(model, s, workers=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        on_dask = run_study(model, s, scheduler=cluster.scheduler_address)
    assert np.array_equal(on_dask.table, local.table)
    assert on_dask.where.startswith("dask ")


# ------------------------------------------------------------------ the command
def test_cli_json_and_table(tmp_path, capsys):
    sf = tmp_path / "s.toml"
    sf.write_text(STUDY.format(cases=5))
    out = tmp_path / "o.csv"
    code = main(["study", str(MODEL_FILE), str(sf), "-o", str(out), "--json",
                 "--workers", "1"])
    got, err = capsys.readouterr()
    assert code == 0
    d = json.loads(got)
    assert d["columns"] == ["case", "K.stiffness", "TVA.damping", "MAIN.inertia", "f1",
                            "peak"]
    assert len(d["rows"]) == 5 and d["cases"] == 5 and d["failures"] == []
    assert set(d["summary"]["f1"]) == {"mean", "std", "min", "p5", "p50", "p95", "max",
                                       "count"}
    assert out.read_text().splitlines()[0] == ",".join(d["columns"])
    code = main(["study", str(MODEL_FILE), str(sf), "-o", str(out), "--workers", "1"])
    text, _ = capsys.readouterr()
    assert code == 0 and "5 resumed from the file" in text and "f1" in text


@pytest.mark.parametrize("edit, message", [
    (("K.stiffness", "X.stiffness"), "s.toml:7: [[study.parameter]] #1, key 'path':"),
    (("seed = 7", "seed = -1"), "s.toml:1: [study], key 'seed'"),
])
def test_cli_errors_are_one_line(tmp_path, capsys, edit, message):
    sf = tmp_path / "s.toml"
    sf.write_text(STUDY.replace(*edit).format(cases=3))
    code = main(["study", str(MODEL_FILE), str(sf), "--workers", "1"])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("torsion: error: ")
    assert message in err


def test_scheduler_without_distributed_is_one_line(tmp_path, capsys, monkeypatch):
    import builtins

    real = builtins.__import__

    def no_distributed(name, *a, **kw):
        if name == "distributed" or name.startswith("distributed."):
            raise ImportError(name)
        return real(name, *a, **kw)

    monkeypatch.setattr(builtins, "__import__", no_distributed)
    sf = tmp_path / "s.toml"
    sf.write_text(STUDY.format(cases=2))
    code = main(["study", str(MODEL_FILE), str(sf), "--scheduler", "tcp://127.0.0.1:1"])
    _, err = capsys.readouterr()
    assert code == 2 and "needs the 'distributed' package" in err


def test_notes_of_the_nominal_response(model):
    # the TVA model has damping: no note; the same main system without the absorber
    # has no damping at all, so the peak output depends on the speed grid and the
    # study says so (text and JSON)
    from torsion.analysis.forced_result import UNDAMPED_NOTE
    from torsion.io.model_file import loads
    from torsion.study.report import study_text

    text = MODEL_FILE.read_text(encoding="utf-8")
    bare = loads(text[:text.index("[[damper]]")] + text[text.index("[operating]"):])
    s = loads_study((STUDY[:STUDY.index("[[study.parameter]]")] + """
[[study.parameter]]
path = "K.stiffness"
distribution = "normal"
cv = 0.1
""" + STUDY[STUDY.index("[[study.output]]"):]).format(cases=3))
    assert run_study(model, s, workers=1).notes == ()
    res = run_study(bare, s, workers=1)
    assert res.notes == (UNDAMPED_NOTE,)
    assert res.to_dict()["notes"] == [UNDAMPED_NOTE]
    assert f"note (nominal model): {UNDAMPED_NOTE}" in study_text(res, bare)
