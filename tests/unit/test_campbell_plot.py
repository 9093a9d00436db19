"""The Campbell figure a reader sees: integer orders labelled, mode labels apart, the
critical speed past the sweep end drawn (issue 9, item 9, the Campbell part)."""

from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.analysis.campbell import campbell
from torsion.plot.campbell import _order_label

F5 = Path(__file__).parent.parent / "data" / "F5_campbell_sweep_edge.toml"


def _texts(fig):
    ax = fig.axes[0]
    fig.canvas.draw()
    return ax, [t for t in ax.texts if t.get_visible()]


@pytest.fixture(scope="module")
def diesel_fig():
    import matplotlib

    matplotlib.use("Agg")
    m = torsion.load_model("example:diesel-generator")
    fig = campbell(m).plot()
    yield fig
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_every_integer_order_is_labelled(diesel_fig):
    """Orders 0.5 ... 11.5: before, every 4th ray was labelled (0.5, 2.5, 4.5 ...) and
    no integer order at all."""
    _, texts = _texts(diesel_fig)
    labels = {t.get_text() for t in texts}
    assert {str(n) for n in range(1, 12)} <= labels


def test_labels_do_not_overlap(diesel_fig):
    """No two order labels and no two mode labels share any area on the canvas."""
    _, texts = _texts(diesel_fig)
    r = diesel_fig.canvas.get_renderer()
    orders = [t.get_window_extent(r) for t in texts if t.get_text()[:1].isdigit()]
    modes = [t.get_window_extent(r) for t in texts if t.get_text().startswith("mode ")]
    for group in (orders, modes):
        for i, a in enumerate(group):
            for b in group[i + 1:]:
                assert not a.overlaps(b)
    assert len(modes) == 2   # modes 1 and 2 in the frame; 3-9 named in a note
    assert any("above the frame" in t.get_text() for t in texts)


def test_close_modes_labels_stacked():
    """Two modes 1 % apart: their labels are stacked, not drawn on top of each other."""
    t = torsion.Train("two close", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0),
                                    torsion.Inertia("C", 1.0), torsion.Inertia("D", 1.0)],
                      [torsion.Shaft("ab", "A", "B", 1e4), torsion.Shaft("bc", "B", "C", 10.0),
                       torsion.Shaft("cd", "C", "D", 1.02e4)])
    op = torsion.excitation.Operating((0.0, 3000 * torsion.units.RPM), orders=(1.0, 2.0))
    fig = campbell(torsion.Model(t), operating=op).plot()
    _, texts = _texts(fig)
    r = fig.canvas.get_renderer()
    boxes = [x.get_window_extent(r) for x in texts if x.get_text().startswith("mode ")]
    assert len(boxes) == 3
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert not a.overlaps(b)


def test_critical_speed_past_the_sweep_is_in_the_frame():
    """F5: the 1600-rpm critical speed lies past the 1560-rpm sweep end but inside the
    margin band; the speed axis reaches it and the crossing marker is drawn."""
    m = torsion.load_model(F5)
    fig = campbell(m).plot()
    ax = fig.axes[0]
    assert ax.get_xlim()[1] >= 1600.0
    pts = np.vstack([c.get_offsets() for c in ax.collections if len(c.get_offsets())])
    assert np.any(np.isclose(pts[:, 0], 1600.013, atol=0.01))


@pytest.mark.parametrize("n,text", [(3.0, "3"), (7.5, "7.5"), (10 / 3, "10/3"),
                                    (0.25, "1/4"), (3.14159, "3.142")])
def test_order_label(n, text):
    assert _order_label(n) == text



_CPVA = """
[model]
name = "cpva"
[[inertia]]
name = "A"
inertia = 0.15
[[inertia]]
name = "F"
inertia = 0.3
[[inertia]]
name = "G"
inertia = 0.04
[[inertia]]
name = "V"
inertia = 8
[[shaft]]
name = "a"
from = "A"
to = "F"
stiffness = 5e5
[[shaft]]
name = "b"
from = "F"
to = "G"
stiffness = 2000
[[shaft]]
name = "c"
from = "G"
to = "V"
stiffness = 1e4
[[pendulum_absorber]]
name = "P"
attach = "F"
mass = 0.2
count = 3
radius = 0.09
order = 2
[operating]
sweep = ["700 rpm", "6500 rpm"]
[[excitation]]
type = "harmonic"
at = "A"
order = 2
amplitude = 80
"""


def test_speed_dependent_mode_labels_give_the_frequency_at_the_label(tmp_path):
    """A pendulum absorber makes the mode lines speed-dependent: each label sits at the
    right end of its line and must give the frequency there (it gave the start value:
    'mode 2: 23.56 Hz' written on a line at 87 Hz); one hidden mode is one value."""
    import matplotlib
    import matplotlib.pyplot as plt

    matplotlib.use("Agg")
    (tmp_path / "m.toml").write_text(_CPVA)
    res = campbell(torsion.load_model(tmp_path / "m.toml"))
    hz = res.frequencies / (2 * np.pi)
    fig = res.plot()
    try:
        _, texts = _texts(fig)
        labels = [t.get_text() for t in texts if t.get_text().startswith("mode ")]
        for m_ in range(hz.shape[1]):
            if hz[-1, m_] < 1.1 * 2 * 6500 / 60:
                lab = [s for s in labels if s.startswith(f"mode {m_ + 1}:")]
                assert lab, labels
                if "absorber" not in lab[0]:
                    assert lab[0] == f"mode {m_ + 1}: {hz[-1, m_]:.4g} Hz"
        assert abs(hz[0, 1] - hz[-1, 1]) > 0.5 * hz[-1, 1]   # the case is speed-dependent
        note = [s for s in labels if "above the frame" in s]
        rng = note[0].split("(")[1].split(" Hz)")[0].split("-")
        assert len(rng) == 1 or rng[0] != rng[1]     # never '550.7-550.7 Hz'
    finally:
        plt.close(fig)
