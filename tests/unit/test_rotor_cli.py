"""``torsion campbell --lateral`` and ``torsion response --lateral`` (issue 14)."""

import json
import math

import numpy as np
import pytest
from test_rotor_file import ROTOR

from torsion.cli import main
from torsion.errors import ModelError
from torsion.io.model_file import loads
from torsion.rotor.campbell import lateral_campbell_diagram
from torsion.rotor.cli_analyses import parse_speeds
from torsion.rotor.unbalance import unbalance_response


@pytest.fixture
def rotor_file(tmp_path):
    p = tmp_path / "r.toml"
    p.write_text(ROTOR)
    return p


def test_parse_speeds_units_and_points():
    np.testing.assert_allclose(parse_speeds("0:6000 rpm:3", 10),
                               [0.0, 100 * math.pi, 200 * math.pi])
    # a bare LO takes HI's unit; a bare number alone is rad/s
    assert parse_speeds("1000:2000 rpm", 2)[0] == pytest.approx(1000 * math.pi / 30)
    np.testing.assert_allclose(parse_speeds("10:20:3", 5), [10.0, 15.0, 20.0])
    assert parse_speeds("0 Hz:1 Hz", 5).size == 5
    for bad, what in (("100", "LO:HI"), ("5:1", "LO < HI"), ("0:10:x", "whole"),
                      ("0:10:1", "2 to"), ("0:10 kg", "")):
        with pytest.raises(ModelError, match="--speeds"):
            parse_speeds(bad, 5)
        assert what in str(pytest.raises(ModelError, parse_speeds, bad, 5).value)


def test_campbell_lateral_json_and_plot(rotor_file, tmp_path, capsys):
    png = tmp_path / "c.png"
    assert main(["campbell", str(rotor_file), "--lateral", "--speeds", "0:20000 rpm:11",
                 "--count", "4", "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)["lateral_campbell"]
    assert png.stat().st_size > 10_000
    assert len(out["speeds_rad_s"]) == 11
    assert [m["whirl"] for m in out["modes"]] == ["backward", "forward"] * 2
    ref = lateral_campbell_diagram(loads(ROTOR).rotor,
                                   np.linspace(0, 2000 * math.pi / 3, 11), 4)
    assert out == json.loads(json.dumps(ref.to_dict()))
    assert {"speed_rad_s", "whirl", "mode"} == set(out["critical_speeds"][0])
    assert main(["campbell", str(rotor_file), "--lateral", "--speeds", "0:20000 rpm:11"]) == 0
    text = capsys.readouterr().out
    assert "critical speeds" in text and "forward" in text and "backward" in text


def test_response_lateral_json_and_plot(rotor_file, tmp_path, capsys):
    png = tmp_path / "r.png"
    assert main(["response", str(rotor_file), "--lateral", "--speeds", "100:30000 rpm:21",
                 "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert png.stat().st_size > 10_000
    rows = out["unbalance_response"]
    assert [r["station"] for r in rows] == ["B1", "M", "B2", "D"]
    ref = unbalance_response(loads(ROTOR).rotor, np.linspace(100, 30000, 21) * math.pi / 30)
    assert rows[3]["radius_m"] == pytest.approx(ref.radius[3].tolist(), rel=1e-12)
    assert out["drive_torque_n_m"] == pytest.approx(ref.drive_torque.tolist(), rel=1e-12)
    assert out["critical_speeds"]
    assert main(["response", str(rotor_file), "--lateral", "--speeds", "100:30000 rpm:21"]) == 0
    assert "largest radius" in capsys.readouterr().out


def test_default_speeds_and_one_line_errors(rotor_file, capsys):
    assert main(["response", str(rotor_file), "--lateral", "--json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["speeds_rad_s"]) == 201
    cases = [
        (["campbell", "example:turbine-generator", "--lateral"], "--lateral needs a lateral"),
        (["campbell", str(rotor_file), "--speeds", "0:10"], "--speeds is for --lateral"),
        (["response", str(rotor_file), "--speeds", "0:10"], "--speeds is for --lateral"),
        (["campbell", str(rotor_file), "--lateral", "--sweep", "0:100"],
         "--sweep is for the torsional campbell"),
        (["response", str(rotor_file), "--lateral", "--csv", "x"],
         "--csv is for the torsional response"),
        (["response", str(rotor_file), "--lateral", "--speeds", "0:-5"], "--speeds"),
        (["campbell", str(rotor_file), "--lateral", "--plot", "x.nope"], "cannot write"),
    ]
    for argv, msg in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert msg in err and err.count("\n") == 1, (argv, err)


def test_the_operating_sweep_is_the_default_grid(rotor_file, capsys):
    rotor_file.write_text(ROTOR + '\n[operating]\nsweep = ["0 rpm", "6000 rpm"]\n')
    assert main(["campbell", str(rotor_file), "--lateral", "--count", "2", "--json"]) == 0
    sp = json.loads(capsys.readouterr().out)["lateral_campbell"]["speeds_rad_s"]
    assert len(sp) == 61 and sp[-1] == pytest.approx(200 * math.pi)


def test_lateral_modes_text_lists_the_lowest_and_says_so(rotor_file, capsys):
    """Without --count the text listed every lateral mode (4 per node: 68 lines up to
    45 kHz for a 5-disk rotor); it lists the lowest 12 and says how many there are, the
    JSON keeps all of them; the speed is also given in rpm."""
    from torsion.rotor.cli import TEXT_COUNT

    assert main(["modes", str(rotor_file), "--lateral", "--json"]) == 0
    total = len(json.loads(capsys.readouterr().out)["lateral_modes"])
    assert total > TEXT_COUNT
    assert main(["modes", str(rotor_file), "--lateral", "--speed", "3000 rpm"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "(3000 rpm)" in out[0]
    assert out[-1] == f"lowest {TEXT_COUNT} of {total} lateral modes (--count N for more)"
    assert len(out) == TEXT_COUNT + 3
    assert main(["modes", str(rotor_file), "--lateral", "--count", "3"]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 5


TWO_DISKS = """
[model]
name = "two-disk rotor on three bearings"
format_version = 1

[[disk]]
name = "B1"

[[disk]]
name = "D1"
mass = "15 kg"
polar_inertia = "0.12 kg*m^2"
transverse_inertia = "0.06 kg*m^2"
unbalance = ["0.05 mm", "15 kg"]

[[disk]]
name = "B2"

[[disk]]
name = "D2"
mass = "25 kg"
polar_inertia = "0.3 kg*m^2"
transverse_inertia = "0.15 kg*m^2"

[[disk]]
name = "B3"

[[beam]]
from = "B1"
to = "D1"
diameter = "50 mm"
length = "0.3 m"
material = "steel"

[[beam]]
from = "D1"
to = "B2"
diameter = "50 mm"
length = "0.3 m"
material = "steel"

[[beam]]
from = "B2"
to = "D2"
diameter = "60 mm"
length = "0.4 m"
material = "steel"

[[beam]]
from = "D2"
to = "B3"
diameter = "60 mm"
length = "0.4 m"
material = "steel"

[[bearing]]
at = "B1"
stiffness = "5e7 N/m"
damping = "500 N*s/m"

[[bearing]]
at = "B2"
kxx = "8e7 N/m"
kyy = "4e7 N/m"
damping = "800 N*s/m"

[[bearing]]
at = "B3"
stiffness = "5e7 N/m"
damping = "500 N*s/m"
"""


def test_lateral_plots_readable(rotor_file, tmp_path):
    """The line numbers of a close forward/backward pair were drawn on top of each other;
    the CLI's figures name the model; the response's log axis spans six decades below
    its peak, not the ten that the near-zero radii at standstill made."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from torsion.rotor.cli_analyses import _titled

    model = loads(rotor_file.read_text())
    two = loads(TWO_DISKS)    # its pairs 1-2 and 3-4 run 2.4 and 14 Hz apart
    res = lateral_campbell_diagram(two.rotor, np.linspace(0.0, 1257.0, 13), 4)
    fig = _titled(res.plot(), "my rotor")
    try:
        ax = fig.axes[0]
        assert ax.get_title() == "lateral Campbell diagram: my rotor"
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        nums = [t.get_window_extent(r) for t in ax.texts if t.get_text().isdigit()]
        assert len(nums) == 4
        for i, a in enumerate(nums):
            for b in nums[i + 1:]:
                assert not a.overlaps(b)
    finally:
        plt.close(fig)
    resp = unbalance_response(model.rotor, np.linspace(0.0, 1200.0, 61))
    fig = resp.plot()
    try:
        lo, hi = fig.axes[0].get_ylim()
        assert hi / lo < 1e7
    finally:
        plt.close(fig)
