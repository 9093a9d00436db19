"""The report's embedded figures: laid out once and drawn once, the same pixels as
matplotlib's own ``savefig`` at the report's 150 dpi (issue 10, items 3 and 8)."""

from __future__ import annotations

import base64
import io
import re

import numpy as np
import pytest

import torsion
from torsion.report.elements import FIGURE_DPI, figure_html


@pytest.fixture(scope="module")
def campbell():
    return torsion.campbell(torsion.load_model("example:diesel-generator"))


def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def test_figure_is_the_savefig_image(campbell):
    reference = io.BytesIO()
    fig = campbell.plot()
    fig.savefig(reference, format="png", dpi=FIGURE_DPI)     # matplotlib's own way
    import matplotlib.pyplot as plt

    plt.close(fig)
    tag = figure_html(campbell.plot(), "Campbell diagram")
    png = base64.b64decode(re.search(r"base64,([^\"]+)", tag).group(1))
    from PIL import Image

    assert Image.open(io.BytesIO(png)).mode == "RGB"        # opaque: no alpha channel
    got, ref = _pixels(png), _pixels(reference.getvalue())
    w, h = fig.get_size_inches()
    assert got.shape == ref.shape == (round(h * FIGURE_DPI), round(w * FIGURE_DPI), 4)
    np.testing.assert_array_equal(got, ref)                  # exactly the same image
    assert f'width="{round(w * 100)}"' in tag and 'alt="Campbell diagram"' in tag


def test_figure_is_laid_out_once(campbell, monkeypatch):
    import matplotlib.layout_engine as cl

    fig = campbell.plot()            # (the plot draws itself once, to place its labels)
    calls = []
    original = cl.do_constrained_layout

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(cl, "do_constrained_layout", counted)
    figure_html(fig, "x")
    assert len(calls) == 1                                   # savefig: 2
    import matplotlib.pyplot as plt

    assert fig.number not in plt.get_fignums()               # closed


def test_a_transparent_figure_keeps_its_alpha():
    from torsion.plot._mpl import axes

    fig, ax = axes()
    fig.patch.set_alpha(0.0)
    ax.plot([0, 1], [0, 1])
    tag = figure_html(fig, "x")
    png = base64.b64decode(re.search(r"base64,([^\"]+)", tag).group(1))
    from PIL import Image

    im = Image.open(io.BytesIO(png))
    assert im.mode == "RGBA" and _pixels(png)[..., 3].min() == 0


def test_campbell_note_defines_the_relative_strength_as_computed():
    """The report's note said 'over the largest of the train's crossings'; the strength
    is per element (the CLI, the JSON and CampbellCrossing say so): the note agrees."""
    from torsion.report.excitation_sections import excitation_sections

    secs = excitation_sections(torsion.load_model("example:diesel-generator"))
    body = next(s for s in secs if s.id == "campbell").body
    assert "in an element over the most that element carries" in body
    assert "largest of the train's crossings" not in body
