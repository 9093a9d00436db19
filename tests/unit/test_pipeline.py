"""torsion.Analysis: one assembly, each result once, the same results as the free
functions; the report and the commands go through it (issue 10, item 3)."""

from __future__ import annotations

import json
import sys
from collections import Counter

import numpy as np
import pytest

import torsion
from torsion.analysis import campbell as campbell_module
from torsion.analysis import forced, modal
from torsion.analysis.response_run import run_response
from torsion.assembly import system as system_module
from torsion.cli import main
from torsion.errors import AnalysisError

DIESEL = "example:diesel-generator"


def _count(monkeypatch, counts: Counter, module, name: str) -> None:
    """Count calls of ``module.name`` wherever torsion's modules hold it (a module-level
    ``from ... import name`` binds its own reference; function-level imports read the
    module's attribute at call time)."""
    original = getattr(module, name)

    def counted(*args, **kwargs):
        counts[name] += 1
        return original(*args, **kwargs)

    for mod in list(sys.modules.values()):
        if (getattr(mod, "__name__", "").startswith("torsion")
                and getattr(mod, name, None) is original):
            monkeypatch.setattr(mod, name, counted)


@pytest.fixture
def counts(monkeypatch):
    import torsion.report  # noqa: F401 - its modules hold their own references

    c = Counter()
    _count(monkeypatch, c, system_module, "assemble")
    _count(monkeypatch, c, campbell_module, "campbell")
    _count(monkeypatch, c, modal, "natural_modes")
    _count(monkeypatch, c, forced, "harmonic_response")
    return c


def _no_drawing(monkeypatch):
    """Figures are made but not drawn (drawing assembles nothing): a faster test."""
    from torsion.plot._mpl import pyplot

    def quick(fig, alt):
        pyplot().close(fig)
        return f"<img alt='{alt}'>"

    for mod in list(sys.modules.values()):
        if getattr(mod, "__name__", "").startswith("torsion.report") and \
                hasattr(mod, "figure_html"):
            monkeypatch.setattr(mod, "figure_html", quick)


def test_report_assembles_once_and_computes_each_result_once(counts, monkeypatch, tmp_path,
                                                             capsys):
    # Before the pipeline: 7 assemblies, 2 Campbell diagrams (its section and the
    # verdicts' margins) and 3 modal analyses for one report of the diesel example.
    _no_drawing(monkeypatch)
    assert main(["report", DIESEL, "-o", str(tmp_path / "r.html")]) == 0
    assert counts["assemble"] == 1
    assert counts["campbell"] == 1
    assert counts["harmonic_response"] == 1
    # the modes section (10 modes) and the Campbell diagram's own modes (up to 20)
    assert counts["natural_modes"] == 2
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "separation margin" in html and "FAIL" in html


def test_response_command_assembles_once(counts, capsys):
    # before: once for the response, once in the verdicts' Campbell diagram, once per
    # angle or twist limit checked
    assert main(["response", DIESEL, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["verdicts"]
    assert counts["assemble"] == 1
    assert counts["campbell"] == 1 and counts["harmonic_response"] == 1


@pytest.mark.parametrize("argv", [
    ["modes", DIESEL, "--json"], ["mass-elastic", DIESEL, "--json"],
    ["holzer", DIESEL, "--json"], ["campbell", DIESEL, "--json"],
    ["response", DIESEL, "--sweep", "600:1800", "--orders", "3,6", "--points", "9"]])
def test_commands_assemble_once(counts, capsys, argv):
    assert main(argv) == 0
    out = capsys.readouterr().out
    if "--json" in argv:
        json.loads(out)
    else:   # the text of a response: its vibratory angles need the system too
        assert "vibratory deg" in out
    assert counts["assemble"] == 1


# ---------------------------------------------------- the results are the free ones
@pytest.fixture(scope="module")
def diesel():
    return torsion.load_model(DIESEL)


def test_modes_are_natural_modes_of_the_assembled_train(diesel):
    a = torsion.Analysis(diesel)
    ref = torsion.natural_modes(torsion.assemble(diesel.train), count=5)
    got = a.modes(5)
    np.testing.assert_array_equal(got.omega, ref.omega)
    np.testing.assert_array_equal(got.shapes, ref.shapes)
    assert a.modes(5) is got                      # kept
    assert len(a.modes(3)) == 3 and a.modes(3) is not got
    holzer = a.modes(3, method="holzer", damped=False)
    assert "Holzer" in holzer.method or "holzer" in holzer.method
    # a second method: Holzer's frequencies agree with the eigen-analysis (its root
    # finder converges to ~1e-9 relative)
    np.testing.assert_allclose(holzer.omega, ref.omega[:3], rtol=1e-6)


def test_campbell_response_and_verdicts_are_the_free_functions(diesel):
    a = torsion.Analysis(diesel)
    c = a.campbell()
    ref = torsion.campbell(diesel)
    assert [(m.mode, m.order, m.critical_speed, m.passed) for m in c.margins] == \
        [(m.mode, m.order, m.critical_speed, m.passed) for m in ref.margins]
    r = a.response()
    r0 = run_response(diesel)
    np.testing.assert_array_equal(r.angle, r0.angle)
    np.testing.assert_array_equal(r.torque, r0.torque)
    v, v0 = a.verdicts(), torsion.assess(diesel, r0)
    assert [row.to_dict() for row in v] == [row.to_dict() for row in v0]
    assert a.verdicts() is v and a.response() is r and a.campbell() is c
    sweep = torsion.Analysis(diesel, speeds="sweep").verdicts()
    assert [row.to_dict() for row in sweep] == \
        [row.to_dict() for row in torsion.assess(diesel, r0, speeds="sweep")]
    # margins only
    margins = a.verdicts(False)
    assert [row.to_dict() for row in margins] == \
        [row.to_dict() for row in torsion.assess(diesel, None)]


def test_operating_override_reaches_campbell_and_response(diesel):
    op = diesel.operating.replace(points=7, orders=(3.0, 6.0))
    a = torsion.Analysis(diesel, operating=op)
    assert a.operating is op and a.model.operating is op
    assert diesel.operating is not op           # the model itself is not changed
    assert a.response().speeds.size == 7
    np.testing.assert_array_equal(a.response().orders, [3.0, 6.0])
    c = a.campbell()
    assert {m.order for m in c.margins} <= {3.0, 6.0}
    # a response over other speeds only, the analysis's own operating unchanged
    r = a.response(diesel.operating.replace(points=5))
    assert r.speeds.size == 5 and a.response().speeds.size == 7


def test_an_error_is_kept_and_raised_again(monkeypatch):
    model = torsion.load_model("example:turbine-generator")   # no excitation
    a = torsion.Analysis(model)
    with pytest.raises(AnalysisError, match="no speeds|no \\[\\[excitation\\]\\]"):
        a.response()
    calls = []
    import torsion.analysis.response_run as rr

    monkeypatch.setattr(rr, "response_over", lambda *x, **k: calls.append(1))
    with pytest.raises(AnalysisError):
        a.response()
    assert calls == []                           # not computed again
    assert len(a.verdicts()) == 0                # nothing to assess, no error


@pytest.mark.parametrize("kw", [{"speeds": "all"}, {"method": "exact"}])
def test_bad_options_are_refused(diesel, kw):
    with pytest.raises(ValueError):
        torsion.Analysis(diesel, **kw)


def test_report_of_an_analysis_reuses_its_results(diesel, counts, monkeypatch):
    from torsion.report.html import build_report

    _no_drawing(monkeypatch)
    a = torsion.Analysis(diesel)
    a.verdicts()                                 # response, Campbell diagram, verdicts
    n = dict(counts)
    build_report(a)
    assert counts["assemble"] == n["assemble"] == 1
    assert counts["campbell"] == n["campbell"] == 1
    assert counts["harmonic_response"] == n["harmonic_response"] == 1


def test_the_python_api_page_example_runs(tmp_path, monkeypatch, capsys):
    import re
    from pathlib import Path

    page = Path(__file__).resolve().parents[2] / "docs" / "python-api.md"
    blocks = re.findall(r"```python\n(.*?)```", page.read_text(encoding="utf-8"), re.S)
    assert blocks
    _no_drawing(monkeypatch)
    monkeypatch.chdir(tmp_path)
    for code in blocks:
        exec(compile(code, str(page), "exec"), {})
    assert (tmp_path / "report.html").is_file()
    assert "checks fail" in capsys.readouterr().out


def test_repr_says_what_is_computed(diesel):
    a = torsion.Analysis(diesel)
    assert "computed: nothing" in repr(a)
    a.modes(2)
    assert "computed: modes" in repr(a) and "Diesel" in repr(a)


def test_lateral_analyses_once_with_the_rings_on_the_hub():
    from torsion.errors import AnalysisError
    from torsion.rotor.campbell import lateral_campbell_diagram
    from torsion.rotor.modes import lateral_modes
    from torsion.rotor.parts import lateral_rotor
    from torsion.rotor.unbalance import unbalance_response

    model = torsion.load_model("example:seed004-rotor-damper")
    a = torsion.Analysis(model)
    rotor = lateral_rotor(model)
    assert a.lateral_rotor == rotor and a.lateral_rotor != model.rotor  # rings on HUB
    assert a.lateral_modes(500.0, 6) == lateral_modes(rotor, 500.0, 6)
    assert a.lateral_modes(500.0, 6) is a.lateral_modes(500.0, 6)
    speeds = np.linspace(10.0, 1000.0, 13)
    c = a.lateral_campbell(speeds)
    assert c is a.lateral_campbell(list(speeds))
    assert c.critical_speeds == lateral_campbell_diagram(rotor, speeds).critical_speeds
    u = a.unbalance_response(speeds)
    assert u is a.unbalance_response(speeds)
    assert np.array_equal(u.radius, unbalance_response(rotor, speeds).radius)
    with pytest.raises(AnalysisError, match="no lateral rotor"):
        torsion.Analysis(torsion.load_model("example:turbine-generator")).lateral_modes()
