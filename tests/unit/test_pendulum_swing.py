"""The pendulum absorber's swing in the forced response and the note beyond the
small-swing model's range (0.4 rad: the tuning order A^2/16 = 1 % high): on the result,
in ``torsion response`` text and JSON, and in the report's response section.  The swing
against the closed form is in tests/verification/test_pendulum_absorber_reference.py."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.analysis.pipeline import Analysis
from torsion.analysis.swing import SMALL_SWING, swing_notes
from torsion.cli import main

ROOT = Path(__file__).resolve().parents[2]
ENGINE = ROOT / "examples" / "studies" / "pendulum-engine.toml"

#: pendulum-engine.toml swings 0.0524 rad at 60 N*m (its largest, at 800 rpm): ten
#: times the excitation swings 0.524 rad, beyond 0.4 rad.
NOTE = ("pendulum absorber 'CPVA' swings up to 0.524 rad (30.0 deg) at 800 rpm: beyond "
        "0.4 rad the small-swing model's tuning order is more than 1 % high (A^2/16 = "
        "1.7 %); check with `torsion simulate` (the exact large-swing pendulum)")


def engine(tmp_path, amplitude):
    text = ENGINE.read_text(encoding="utf-8").replace('amplitude = "60 N*m"',
                                                      f'amplitude = "{amplitude} N*m"')
    assert f'"{amplitude} N*m"' in text
    path = tmp_path / f"engine-{amplitude}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_large_swing_note_on_result_text_and_json(tmp_path, capsys):
    path = engine(tmp_path, 600)
    model = torsion.load_model(path)
    r = Analysis(model).response()
    sw = r.pendulum_swing["CPVA"]
    assert sw.shape == r.speeds.shape
    i = int(np.nanargmax(sw))
    assert sw[i] == pytest.approx(0.5235, abs=1e-4) and sw[i] > SMALL_SWING
    # one order: the swing is (R + r) / r times the pendulum's angle relative to the hub
    p = model.train.components[0]
    s_pend = r.stations.index("CPVA.pendulum")
    s_hub = r.stations.index("FLYWHEEL")
    twist = r.angle[:, 0, s_pend] - r.angle[:, 0, s_hub]
    assert np.allclose(sw, p.swing_ratio * np.abs(twist), rtol=1e-12)
    assert r.notes == (NOTE,)
    assert main(["response", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"note: {NOTE}" in out
    assert main(["response", str(path), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["notes"] == [NOTE]
    peak = d["pendulum_swing_rad"]["CPVA"]
    assert peak["peak"] == pytest.approx(sw[i]) and peak["speed_rpm"] == pytest.approx(800)
    assert {"stations", "elements", "synthesis", "verdicts"} <= set(d)


def test_small_swing_no_note(tmp_path, capsys):
    path = engine(tmp_path, 60)
    r = Analysis(torsion.load_model(path)).response()
    assert np.nanmax(r.pendulum_swing["CPVA"]) == pytest.approx(0.05235, abs=1e-5)
    assert r.notes == ()
    assert main(["response", str(path)]) == 0
    assert "small-swing" not in capsys.readouterr().out
    assert main(["response", str(path), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["notes"] == []
    assert d["pendulum_swing_rad"]["CPVA"]["peak"] < SMALL_SWING


def test_no_pendulum_no_swing():
    r = Analysis(torsion.load_model("example:diesel-generator")).response()
    assert r.pendulums == () and r.pendulum_swing == {} and r.notes == ()
    d = r.to_dict()
    assert d["pendulum_swing_rad"] == {} and d["notes"] == []


def test_note_in_the_report_response_section(tmp_path, monkeypatch):
    import torsion.report.analysis as report_analysis
    from torsion.plot._mpl import pyplot

    def quick(fig, alt):
        pyplot().close(fig)
        return f"<img alt='{alt}'>"

    monkeypatch.setattr(report_analysis, "figure_html", quick)
    a = Analysis(torsion.load_model(engine(tmp_path, 600)))
    sec = report_analysis.response_section(a, a.response())
    assert "swings up to 0.524 rad (30.0 deg) at 800 rpm" in sec.body
    assert "A^2/16 = 1.7 %" in sec.body
    small = Analysis(torsion.load_model(engine(tmp_path, 60)))
    assert "small-swing" not in report_analysis.response_section(
        small, small.response()).body


def test_note_wording_and_threshold():
    """The note's figures: degrees, rpm and A^2/16; exactly 0.4 rad is within range."""

    class Stub:
        pendulums = ("P",)
        speeds = np.array([100.0, 200.0, 300.0]) * math.pi / 30

        def __init__(self, peak):
            self.peak = peak

        def synthesis(self, quantity):
            assert quantity == "swing"
            return type("S", (), {"peak": np.array([[0.1], [self.peak], [np.nan]])})()

    (n,) = swing_notes(Stub(0.62))
    assert n.startswith("pendulum absorber 'P' swings up to 0.62 rad (35.5 deg) at 200 rpm")
    assert "(A^2/16 = 2.4 %)" in n
    assert swing_notes(Stub(0.4)) == ()
