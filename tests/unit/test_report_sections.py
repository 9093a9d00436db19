"""The HTML report: every section present, says so when the model lacks an input,
self-contained (no network), verdicts coloured."""

import re

from report_models import ENGINE_LIKE, engine_like_response

from torsion.io.model_file import load_model, loads
from torsion.report.html import build_report

SECTIONS = ["overall", "verdicts", "summary", "mass-elastic", "modes", "campbell", "response",
            "limits"]


def _ids(doc):
    """Section ids, without the optional 'excitation' list (models with sources)."""
    return [i for i in re.findall(r'<h2 id="([^"]+)"', doc) if i != "excitation"]


def _no_network(doc):
    refs = re.findall(r'(?:src|href)\s*=\s*["\']([^"\']+)', doc)
    assert refs, "expected embedded images"
    for r in refs:
        assert r.startswith(("data:", "#")), r
    assert "http://" not in doc and "https://" not in doc
    assert "<link" not in doc and "@import" not in doc


def test_report_without_excitation_or_limits_says_so():
    doc = build_report(load_model("example:turbine-generator"))
    assert _ids(doc) == SECTIONS
    assert "no [[excitation]]" in doc
    assert "no [[limit]]" in doc
    assert "no Campbell diagram" in doc
    _no_network(doc)


def test_report_with_response_and_limits_has_curves_and_verdicts():
    model = loads(ENGINE_LIKE)
    response = engine_like_response(model, n_speeds=101)
    doc = build_report(model, response=response)
    assert _ids(doc) == SECTIONS
    _no_network(doc)
    imgs = re.findall(r'<img alt="([^"]*)" src="data:image/png;base64,', doc)
    assert "mode shapes" in imgs
    assert any(a.startswith("angle at damper") for a in imgs)
    assert any(a.startswith("shear stress in crankshaft") for a in imgs)
    assert any("IACS UR M68" in a for a in imgs)
    verdicts = doc[doc.index('id="verdicts"'):]
    assert 'class="verdicts"' in verdicts
    assert re.search(r'<td class="(pass|fail) l">', verdicts)
    for crit in ("angle per order", "stress per order (DEMA)", "stress combined (DEMA)",
                 "endurance (UTS, Goodman)", "IACS UR M68 continuous (tau_C)",
                 "coupling vibratory torque (T_KW)", "coupling damping power (P_KW)"):
        assert crit in verdicts, crit
