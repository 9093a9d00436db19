"""``torsion campbell``: options, JSON keys, errors, plots, and the Hz/rpm traps."""

import json
import math

import numpy as np
import pytest

import torsion
from torsion.analysis.campbell import campbell, separation_margin
from torsion.cli import main
from torsion.excitation import Operating
from torsion.units import RPM

TWO = """
[model]
reference = "A"
[[inertia]]
name = "A"
inertia = 1
[[inertia]]
name = "B"
inertia = 1
[[shaft]]
name = "s"
from = "A"
to = "B"
stiffness = 2e4
"""


def run(capsys, *argv):
    rc = main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_json_keys(capsys):
    rc, out, _ = run(capsys, "campbell", "example:diesel-generator", "--json")
    assert rc == 0
    d = json.loads(out)
    assert {"crossings", "margins", "orders", "modes", "pass"} <= set(d)
    for c in d["crossings"]:
        assert {"order", "mode", "speed_rpm", "frequency_hz", "in_operating_range"} <= set(c)
        assert c["frequency_hz"] == pytest.approx(c["order"] * c["speed_rpm"] / 60, rel=1e-9)
    for m in d["margins"]:
        assert {"mode", "order", "margin_percent", "pass"} <= set(m)
    assert 0.5 in d["orders"]  # four-stroke half orders
    assert d["range_rpm"] == pytest.approx([1450, 1550])


def test_options_override_file(capsys):
    rc, out, _ = run(capsys, "campbell", "example:diesel-generator", "--json", "--sweep",
                     "0:6000", "--range", "1450:1550", "--margin", "15", "--orders", "1,2,4")
    d = json.loads(out)
    assert d["orders"] == [1.0, 2.0, 4.0]
    assert d["sweep_rpm"] == pytest.approx([0, 6000])
    assert d["required_margin_percent"] == 15
    assert all(m["pass"] == (m["margin_percent"] >= 15) for m in d["margins"])


def test_text_and_plot(capsys, tmp_path):
    p = tmp_path / "c.png"
    rc, out, _ = run(capsys, "campbell", "example:diesel-generator", "--plot", str(p))
    assert rc == 0 and p.stat().st_size > 1000
    assert "verdict" in out and "margin %" in out


@pytest.mark.parametrize("argv,msg", [
    (["example:turbine-generator"], "no speeds to analyse"),
    (["example:turbine-generator", "--sweep", "0:3000"], "no excitation orders"),
    (["example:turbine-generator", "--sweep", "3000:0", "--orders", "1"], "--sweep"),
    (["example:turbine-generator", "--sweep", "0:x", "--orders", "1"], "--sweep"),
    (["example:turbine-generator", "--range", "1500", "--orders", "1"],
     "no speeds to analyse"),
    (["example:turbine-generator", "--sweep", "0:3000", "--orders", "1,-2"], "--orders"),
    (["example:turbine-generator", "--sweep", "0:3000", "--orders", "1", "--margin", "x"],
     "--margin"),
    (["example:turbine-generator", "--sweep", "0:3000", "--orders", "1",
      "--significance", "2"], "significance"),
])
def test_errors_exit_2(capsys, argv, msg):
    rc, out, err = run(capsys, "campbell", *argv)
    assert rc == 2 and out == ""
    assert err.startswith("torsion: error:") and msg in err
    assert "Traceback" not in err


def test_hz_in_operating_is_cycles(tmp_path):
    """'50 Hz' as a speed is 50 rev/s = 3000 rpm, never 50 rad/s."""
    a = torsion.loads(TWO + '[operating]\nsweep = ["0 Hz", "50 Hz"]\norders = [1]\n')
    b = torsion.loads(TWO + '[operating]\nsweep = ["0 rpm", "3000 rpm"]\norders = [1]\n')
    c = torsion.loads(TWO + '[operating]\nsweep = ["0 rad/s", "314.1592653589793 rad/s"]\n'
                            'orders = [1]\n')
    assert a.operating.sweep == pytest.approx(b.operating.sweep)
    assert c.operating.sweep == pytest.approx(b.operating.sweep)
    ra = campbell(a)
    # omega = sqrt(2 k / J) = 200 rad/s = 31.83 Hz: 1x critical at 1909.86 rpm
    (cr,) = ra.crossings
    assert cr.speed / RPM == pytest.approx(200 * 60 / (2 * math.pi), rel=1e-12)
    assert cr.to_dict()["frequency_hz"] == pytest.approx(200 / (2 * math.pi), rel=1e-12)


def test_margin_definition():
    assert separation_margin(900.0, (1000.0, 1200.0)) == (pytest.approx(10.0), "below")
    assert separation_margin(1320.0, (1000.0, 1200.0)) == (pytest.approx(10.0), "above")
    assert separation_margin(1100.0, (1000.0, 1200.0)) == (0.0, "inside")


def test_speed_dependent_frequencies():
    m = torsion.loads(TWO + '[operating]\nsweep = ["0 rpm", "3000 rpm"]\norders = [1]\n'
                      'points = 11\n')
    grid = m.operating.speed_grid()
    f = (150.0 + 0.5 * grid)[:, None]  # rising with speed, rad/s
    r = campbell(m, frequencies=f)
    (c,) = r.crossings
    # 150 + 0.5 W = W  ->  W = 300 rad/s (exact for a linear line)
    assert c.speed == pytest.approx(300.0)
    with pytest.raises(torsion.AnalysisError, match="shape"):
        campbell(m, frequencies=f[:5])


def test_result_object_and_plot_axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = torsion.load_model("example:diesel-generator")
    r = campbell(m, operating=m.operating.replace(points=101))
    assert len(r.speeds) == 101
    fig, ax = plt.subplots()
    assert r.plot(ax=ax) is fig
    plt.close(fig)
    assert json.loads(r.to_json())["model"] == m.name


def test_strength_is_phasor_sum_with_mode_shape():
    m = torsion.load_model("example:diesel-generator")
    sys = torsion.assemble(m.train)
    r = campbell(m, sys, m.operating.replace(orders=(7.5,)))
    modes = torsion.natural_modes(sys, count=20)
    from torsion.excitation import evaluate

    c = [x for x in r.crossings if x.mode == 2][0]
    load = evaluate(m, sys, [c.speed])
    k = int(np.flatnonzero(load.orders == 7.5)[0])
    phi = modes.shapes[:, 1] / np.abs(modes.shapes[:, 1]).max()
    assert c.strength == pytest.approx(abs(np.sum(load.torque[0, k] * phi)), rel=1e-12)


def test_operating_validation():
    with pytest.raises(torsion.ModelError):
        Operating((10.0, 5.0))
    with pytest.raises(torsion.ModelError):
        Operating((0.0, 5.0), points=1)
    with pytest.raises(torsion.ModelError):
        Operating((0.0, 5.0), (3.0, 2.0))


def test_startup_only_model(capsys, tmp_path):
    text = TWO + """
[operating]
sweep = ["0 rpm", "1800 rpm"]
[[excitation]]
type = "motor_startup"
at = "A"
line_frequency = "60 Hz"
pole_pairs = 2
slip = [1.0, 0.0]
average = ["2 N*m", "1 N*m"]
pulsating = ["1 N*m", "0.1 N*m"]
"""
    p = tmp_path / "m.toml"
    p.write_text(text)
    rc, out, _ = run(capsys, "campbell", str(p), "--json", "--plot", str(tmp_path / "c.png"))
    d = json.loads(out)
    assert rc == 0 and d["crossings"] == [] and d["pass"] is None
    (lc,) = d["line_crossings"]
    f = 200 / (2 * math.pi)  # sqrt(2 k / J) rad/s in Hz
    assert lc["speed_rpm"] == pytest.approx(1800 * (1 - f / 120), rel=1e-9)
