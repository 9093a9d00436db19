"""The report's lateral-rotor section (torsion.report.rotor_sections)."""

import math
import re

import torsion
from torsion.report.html import build_report
from torsion.rotor.campbell import CAMPBELL_POINTS, LINES


def _section(html: str) -> str:
    i = html.index('<h2 id="lateral">')
    j = html.find("<h2", i + 10)
    return html[i:j if j > 0 else None]


def test_rotor_model_gets_the_lateral_section():
    a = torsion.Analysis(torsion.load_model("example:seed004-rotor"))
    sec = _section(build_report(a, transients=False))
    # the same critical speeds as `torsion campbell --lateral` (the sweep, 61 speeds)
    crit = a.lateral_campbell(a.lateral_speeds(CAMPBELL_POINTS, LINES), LINES)
    forward = [c["speed_rad_s"] for c in crit.critical_speeds if c["whirl"] == "forward"]
    assert forward and math.isclose(forward[0], 453.1, rel_tol=5e-3)
    text = re.sub(r"<[^>]+>", " ", sec)
    assert f"{forward[0]:.6g}" in text
    assert "Lateral modes at rest" in text and "largest radius" in text
    assert sec.count("<img") == 2              # Campbell diagram, unbalance response
    # the seed 004 rotor's six heavily damped roots are left out of the modes table
    assert "0.707" in text


def test_torsion_only_model_has_no_lateral_section():
    html = build_report(torsion.load_model("example:turbine-generator"))
    assert 'id="lateral"' not in html
