"""The torque axis of a response plot: N m when the largest amplitude is below 1 kN m
(a clutch torque of 2 N m was drawn as 0.0025 kN m), kN m above."""

import numpy as np
import pytest

import torsion
from torsion.plot.response import plot_response


@pytest.fixture(scope="module")
def response():
    import matplotlib

    matplotlib.use("Agg")
    from test_campbell_speed_strength import ENGINE

    return torsion.Analysis(torsion.loads(ENGINE)).response()


def _ylabel_and_top(fig):
    ax = fig.axes[0]
    return ax.get_ylabel(), max(np.nanmax(line.get_ydata()) for line in ax.get_lines())


def test_small_torque_in_newton_metres(response):
    import matplotlib.pyplot as plt

    j = list(response.elements).index("clutch")
    peak = float(np.nanmax(response.synthesis("torque").amplitude[:, j]))
    assert peak < 1e3
    fig = plot_response(response, "torque", "clutch")
    try:
        label, top = _ylabel_and_top(fig)
        assert label == "dynamic torque amplitude (N m)"
        assert top == pytest.approx(peak, rel=1e-12)
    finally:
        plt.close(fig)


def test_large_torque_in_kilonewton_metres():
    import matplotlib.pyplot as plt

    r = torsion.Analysis(torsion.load_model("example:diesel-generator")).response()
    syn = r.synthesis("torque").amplitude
    j = int(np.argmax(np.nanmax(syn, axis=0)))
    assert np.nanmax(syn[:, j]) >= 1e3
    fig = plot_response(r, "torque", r.elements[j])
    try:
        label, top = _ylabel_and_top(fig)
        assert label == "dynamic torque amplitude (kN m)"
        assert top == pytest.approx(np.nanmax(syn[:, j]) * 1e-3, rel=1e-12)
    finally:
        plt.close(fig)
