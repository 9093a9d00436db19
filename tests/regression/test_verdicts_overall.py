"""One verdict table with every check, the report opening with the overall result, and
speeds below the operating range setting neither verdicts nor "largest" figures."""

import re
from dataclasses import replace

import numpy as np
import pytest

import torsion
from torsion.cli import main
from torsion.excitation import Operating
from torsion.io.model_file import loads
from torsion.report.html import build_report
from torsion.units import RPM


def _sections(doc):
    return re.findall(r'<h2 id="([^"]+)"', doc)


def _section(doc, sid):
    i = doc.index(f'<h2 id="{sid}"')
    j = doc.find("<h2 ", i + 1)
    return doc[i:j if j > 0 else None]


@pytest.fixture(scope="module")
def turbine_with_margins():
    """Seed 003 sec. 4.5: 1500 rpm, 1x excitation, margins 34.94 % (pass) and 7.89 %
    (fails 10 %)."""
    model = torsion.load_model("example:turbine-generator")
    op = Operating((0.0, 3000 * RPM), (1500 * RPM, 1500 * RPM), 10.0, orders=(1.0,))
    return replace(model, operating=op)


def test_margins_enter_the_verdicts(turbine_with_margins):
    v = torsion.criteria.assess(turbine_with_margins)
    assert [r.criterion for r in v] == ["separation margin (Campbell)"] * 2
    m1, m2 = v.rows
    assert m1.passed and m1.worst == pytest.approx(34.937, abs=1e-3)
    assert not m2.passed and m2.worst == pytest.approx(7.8907, abs=1e-3)
    assert m2.limit == 10.0 and m2.unit == "%" and m2.item == "mode 2, order 1"
    assert m2.speed_rpm == pytest.approx(1618.36, abs=0.01)
    # a minimum: margin_percent = 100 (actual / required - 1)
    assert m2.margin_percent == pytest.approx(100 * (7.8907 / 10 - 1), abs=1e-2)
    assert v.summary() == "FAIL: 1 of 2 checks fail" and v.worst(1) == [m2]


def test_report_opens_with_the_overall_verdict_and_margin_checks(turbine_with_margins):
    doc = build_report(turbine_with_margins)
    ids = _sections(doc)
    assert ids[:2] == ["overall", "verdicts"]
    overall = _section(doc, "overall")
    assert "FAIL — 1 of 2 checks fail" in overall
    assert "mode 2, order 1" in overall            # the worst item
    table = _section(doc, "verdicts")
    rows = re.findall(r"<tr[^>]*>(.*?)</tr>", table)[1:]
    assert len(rows) == 2
    assert all("separation margin (Campbell)" in r for r in rows)
    assert "7.891" in rows[1] and "FAIL" in rows[1] and "pass" in rows[0]


def test_limits_and_margins_share_one_table():
    from report_models import ENGINE_LIKE, engine_like_response

    text = ENGINE_LIKE + """
[operating]
sweep = ["300 rpm", "1575 rpm"]
range = ["1400 rpm", "1500 rpm"]
orders = [1, 2, 3, 4, 5, 6]
"""
    model = loads(text)
    response = engine_like_response(model, n_speeds=101)
    v = torsion.criteria.assess(model, response)
    kinds = {r.criterion.split(" (")[0] for r in v}
    assert "separation margin" in kinds and "angle per order" in kinds
    doc = build_report(model, response=response)
    table = _section(doc, "verdicts")
    n_rows = len(re.findall(r"<tr[^>]*>", table)) - 1
    assert n_rows == len(v)
    n_fail = len(v.failed)
    word = "PASS" if n_fail == 0 else f"FAIL — {n_fail} of {len(v)} checks fail"
    assert word in _section(doc, "overall")
    assert f"{n_fail} of {len(v)} checks fail" in table or n_fail == 0


FREE = """
[model]
name = "free train from rest"
reference = "A"
[[inertia]]
name = "A"
inertia = 2.0
[[inertia]]
name = "B"
inertia = 6.0
[[shaft]]
name = "AB"
from = "A"
to = "B"
stiffness = 1e5
damping = 20
[operating]
sweep = ["30 rpm", "3000 rpm"]
range = ["1500 rpm", "1800 rpm"]
points = 100
[[excitation]]
type = "harmonic"
at = "A"
order = 1
amplitude = "100 N*m"
[[excitation]]
type = "harmonic"
at = "A"
order = 2
amplitude = "60 N*m"
[[limit]]
type = "angle"
at = "A"
max = "0.2 deg"
"""


def _largest(out, station):
    for line in out.splitlines():
        parts = line.split()
        if parts and parts[0] == station and len(parts) >= 3:
            return float(parts[1]), float(parts[2])
    raise AssertionError(out)


def test_low_speeds_set_no_largest_figure_unless_asked(tmp_path, capsys):
    p = tmp_path / "free.toml"
    p.write_text(FREE, encoding="utf-8")
    model = torsion.load_model(str(p))
    from torsion.analysis.response_run import run_response

    r = run_response(model)
    amp = np.degrees(r.synthesis("angle").amplitude[:, 0])
    on = r.speeds_rpm >= 1500 - 1e-9
    assert main(["response", str(p)]) == 0
    out = capsys.readouterr().out
    v, at = _largest(out, "A")
    assert at >= 1500 and v == pytest.approx(amp[on].max(), rel=1e-3)
    assert "not counted" in out
    assert main(["response", str(p), "--all-speeds"]) == 0
    v_all, at_all = _largest(capsys.readouterr().out, "A")
    assert at_all == pytest.approx(r.speeds_rpm[0], abs=0.5)
    assert v_all == pytest.approx(amp.max(), rel=1e-3) and v_all > 100 * v
    # verdicts: the operating range by default, the sweep when asked
    import json

    assert main(["response", str(p), "--json"]) == 0
    row = json.loads(capsys.readouterr().out)["verdicts"][-1]
    assert 1500 - 1e-6 <= row["speed_rpm"] <= 1800 + 1e-6
    assert main(["response", str(p), "--json", "--all-speeds"]) == 0
    row_all = json.loads(capsys.readouterr().out)["verdicts"][-1]
    assert row_all["speed_rpm"] == pytest.approx(r.speeds_rpm[0]) and not row_all["pass"]


def test_bundled_examples_sweep_from_idle_and_print_no_low_speed_figures(capsys):
    from torsion.io.model_file import bundled_examples

    for name in bundled_examples():
        m = torsion.load_model(f"example:{name}")
        if m.operating is not None:
            assert m.operating.sweep[0] > 0, name
    assert main(["response", "example:diesel-generator"]) == 0
    out = capsys.readouterr().out
    assert "2.294e+04" not in out
    # station lines: name, angle deg, at rpm, vibratory deg, at rpm
    table = out.split("vibratory deg")[1].split("\nelement")[0]
    ats = [float(ln.split()[-3]) for ln in table.splitlines()[1:]]
    assert len(ats) == 11 and min(ats) >= 1450


def test_report_plot_scale_ignores_speeds_below_the_range():
    from torsion.plot._mpl import pyplot
    from torsion.report.analysis import _scale_to

    speeds = np.linspace(0.0, 1800.0, 181)
    per = np.where(speeds[:, None] < 1450, 1e4, 0.4) * np.ones((1, 2))
    fig, ax = pyplot().subplots()
    ax.plot(speeds, per[:, 0])
    ax.set_yscale("log")
    _scale_to(ax, speeds, per, per[:, 0], 1.0, 1450.0)
    lo, hi = ax.get_ylim()
    assert hi <= 0.5 and ax.get_yscale() == "linear"
    pyplot().close(fig)
