"""The bundled engine-driven example's report renders in headless Chromium with every
section and every image decoded (issue 5, "What it must show").

Two renderings: ``--dump-dom`` of a copy of the report with a probe script that, on the
load event, writes the number of <img> elements, how many decoded (complete and
naturalWidth > 0) and the section ids into the DOM; and ``--screenshot`` of the report
itself, checked to be a non-blank page.  Chromium is the Debian package (.ci/run
installs it); outside CI the test skips when it is missing, in CI (CI=true) it fails.
"""

import json
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from torsion.cli import main
from torsion.io.model_file import bundled_examples, loads
from torsion.report.html import build_report

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars"]

PROBE = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var out = document.createElement('pre');
  out.id = 'probe';
  out.textContent = JSON.stringify({
    images: imgs.length,
    decoded: imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length,
    widths: imgs.map(function (i) { return i.naturalWidth; }),
    sections: Array.prototype.map.call(document.querySelectorAll('h2[id]'),
                                       function (h) { return h.id; })
  });
  document.body.appendChild(out);
});
</script>"""

SECTIONS = ["overall", "verdicts", "summary", "mass-elastic", "modes", "campbell", "response",
            "limits"]


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        exe = shutil.which(name)
        if exe:
            return exe
    if os.environ.get("CI") == "true":
        pytest.fail("chromium not found in CI: .ci/run must install the Debian 'chromium' "
                    "package")
    pytest.skip("chromium not installed (apt-get install chromium); CI installs it")


def _run(exe, args, timeout=180):
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run([exe, *FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=timeout)


def _report(tmp_path) -> tuple[Path, str]:
    path = tmp_path / "report.html"
    if "diesel-generator" in bundled_examples():
        # the command of the README: torsion report MODEL -o report.html
        assert main(["report", "example:diesel-generator", "-o", str(path)]) == 0
        doc = path.read_text(encoding="utf-8")
        assert "verdicts" in doc and 'class="verdicts"' in doc
    else:  # until the engine-driven example is bundled: a test train with a response
        from report_models import ENGINE_LIKE, engine_like_response

        model = loads(ENGINE_LIKE)
        doc = build_report(model, response=engine_like_response(model))
        path.write_text(doc, encoding="utf-8")
    return path, doc


def test_report_renders_in_chromium(tmp_path):
    exe = chromium()
    path, doc = _report(tmp_path)
    n_img = len(re.findall(r"<img\b", doc))
    assert n_img >= 5
    probe = tmp_path / "probe.html"
    probe.write_text(doc.replace("</body>", PROBE + "</body>"), encoding="utf-8")
    r = _run(exe, ["--virtual-time-budget=20000", "--dump-dom", probe.as_uri()])
    assert r.returncode == 0, r.stderr[-2000:]
    m = re.search(r'<pre id="probe">(.*?)</pre>', r.stdout, re.S)
    assert m, "probe did not run: " + r.stdout[-500:]
    import html

    result = json.loads(html.unescape(m.group(1)))
    assert [i for i in result["sections"] if i != "excitation"] == SECTIONS
    assert result["images"] == n_img
    assert result["decoded"] == n_img, result["widths"]
    assert min(result["widths"]) >= 300

    shot = tmp_path / "report.png"
    r = _run(exe, ["--window-size=1200,3000", f"--screenshot={shot}", path.as_uri()])
    assert r.returncode == 0 and shot.exists(), r.stderr[-2000:]
    import matplotlib.image as mpimg

    px = mpimg.imread(shot)[..., :3]
    assert px.shape[0] >= 2000 and px.shape[1] >= 1000
    ink = (px.min(axis=2) < 0.8).mean()     # share of pixels that are not near-white
    assert 0.02 < ink < 0.9, ink
    assert np.unique((px * 255).astype(np.uint8).reshape(-1, 3), axis=0).shape[0] > 50
    keep = os.environ.get("TORSION_KEEP_SCREENSHOT")
    if keep:
        shutil.copy(shot, keep)
