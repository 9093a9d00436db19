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
