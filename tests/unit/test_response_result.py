"""ResponseResult: synthesis, resonances, exports, plots and the CLI command."""

import json

import numpy as np
import pytest

import torsion
from torsion import Inertia, Shaft, Train
from torsion.analysis.forced import harmonic_response
from torsion.cli import main
from torsion.excitation.base import HarmonicLoad


def _sdof_with(orders, phasors, speeds=(10.0,)):
    """An undamped SDOF driven by the torques whose response phasors are ``phasors``."""
    J, k = 1.0, 1.0e4
    tr = Train("s", [Inertia("J", J)], [Shaft("k", "J", "ground", k)])
    s = torsion.assemble(tr)
    speeds = np.asarray(speeds, float)
    orders = np.asarray(orders, float)
    w = np.outer(speeds, orders)
    F = (np.asarray(phasors, complex)[None, :] * (k - J * w**2))[..., None]
    return harmonic_response(s, HarmonicLoad(speeds, orders, F, s.stations))


def test_single_order_amplitude_is_modulus():
    r = _sdof_with([3.0], [0.3 - 0.4j])
    syn = r.synthesis("angle")
    assert syn.amplitude[0, 0] == pytest.approx(0.5, rel=1e-12)
    assert syn.peak[0, 0] == pytest.approx(0.5, rel=1e-12)
    assert syn.peak_to_peak[0, 0] == pytest.approx(1.0, rel=1e-12)
    assert syn.cycle_deg == 360.0


def test_two_orders_known_extremes():
    """x = cos(phi) + 0.5 cos(2 phi): max 1.5 at 0, min -0.75 at cos(phi) = -1/2."""
    r = _sdof_with([1.0, 2.0], [1.0, 0.5])
    syn = r.synthesis("angle", points=37)  # coarse grid: Newton refines the extremes
    assert syn.peak_to_peak[0, 0] == pytest.approx(2.25, rel=1e-12)
    assert syn.amplitude[0, 0] == pytest.approx(1.125, rel=1e-12)
    assert syn.peak[0, 0] == pytest.approx(1.5, rel=1e-12)


def test_half_orders_make_a_720_degree_cycle_and_waveform():
    r = _sdof_with([0.5, 1.0], [1.0, 1.0j])
    syn = r.synthesis("angle")
    assert syn.cycle_deg == 720.0
    phi, x = syn.waveform(0, points=8)
    np.testing.assert_allclose(phi, np.arange(8) * 90.0)
    ref = np.cos(np.radians(phi) * 0.5) - np.sin(np.radians(phi))
    np.testing.assert_allclose(x[:, 0], ref, atol=1e-12)


def test_resonances_finds_peaks_and_orders():
    J, k, c = 1.0, 1.0e4, 2.0
    tr = Train("s", [Inertia("J", J)], [Shaft("k", "J", "ground", k, damping=c)])
    s = torsion.assemble(tr)
    speeds = np.linspace(5, 150, 3000)
    load = HarmonicLoad(speeds, np.array([1.0, 2.0]), np.ones((speeds.size, 2, 1), complex),
                        s.stations)
    res = harmonic_response(s, load).resonances("angle")
    assert [p.order for p in res] == [2.0, 1.0]
    assert res[0].speed_rpm == pytest.approx(100 / 2 / (2 * np.pi / 60), rel=1e-3)
    d = res[0].to_dict()
    assert set(d) >= {"order", "speed_rpm", "amplitude", "q_factor"}
    with pytest.raises(torsion.ModelError):
        harmonic_response(s, load).resonances("angle", "nope")


def test_to_dict_csv_and_plot(tmp_path):
    tr = Train("c", [Inertia("A", 1.0), Inertia("B", 2.0)],
               [Shaft("s", "A", "B", 1e4, damping=3.0, diameter=0.03)],
               )
    s = torsion.assemble(tr)
    speeds = np.array([0.0, 50.0, 100.0])
    F = np.zeros((3, 2, 2), complex)
    F[:, :, 0] = 10.0
    r = harmonic_response(s, HarmonicLoad(speeds, np.array([1.0, 2.0]), F, s.stations))
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["speeds_rpm"][1] == pytest.approx(50 * 60 / (2 * np.pi))
    assert d["stations"]["A"][0] is None  # free train at zero speed
    assert d["stations"]["A"][1] == pytest.approx(r.synthesis("angle").amplitude[1, 0])
    assert d["elements"]["s"][2] == pytest.approx(r.synthesis("torque").amplitude[2, 0])
    assert "s" in d["stress"]
    files = r.to_csv(tmp_path / "csv")
    assert {p.name for p in files} == {"angle.csv", "torque.csv", "stress.csv",
                                       "angle_orders.csv", "torque_orders.csv"}
    text = (tmp_path / "csv" / "torque_orders.csv").read_text().splitlines()
    assert text[0] == "speed_rpm,order,s torque_n_m" and len(text) == 1 + 3 * 2
    fig = r.plot("torque")
    assert fig.axes[0].get_xlabel() == "speed (rpm)"


MODEL = """
[model]
name = "two"
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 2.0
[[shaft]]
name = "s"
from = "A"
to = "B"
stiffness = 1e5
dynamic_magnifier = 10
diameter = "40 mm"
[damping]
type = "modal"
ratio = 0.01
[operating]
sweep = ["100 rpm", "3000 rpm"]
points = 40
[[excitation]]
type = "harmonic"
at = "A"
order = 2
amplitude = "100 N*m"
"""


def test_cli_response_json_csv_plot(tmp_path, capsys):
    p = tmp_path / "two.toml"
    p.write_text(MODEL)
    rc = main(["response", str(p), "--json", "--csv", str(tmp_path / "c"), "--plot",
               str(tmp_path / "p")])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) >= {"speeds_rpm", "stations", "elements", "verdicts"}
    assert len(d["speeds_rpm"]) == 40 and d["verdicts"] == []
    assert (tmp_path / "p" / "angle.png").stat().st_size > 1000
    assert (tmp_path / "c" / "angle.csv").exists()
    rc = main(["response", str(p), "--sweep", "0:1000", "--orders", "2", "--points", "5"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "5 speeds" in out and "1 orders" in out


def test_cli_response_errors(tmp_path, capsys):
    rc = main(["response", "example:turbine-generator"])
    assert rc == 2
    assert "no speeds to analyse" in capsys.readouterr().err
    rc = main(["response", "example:turbine-generator", "--sweep", "0:100"])
    assert rc == 2
    assert "no [[excitation]]" in capsys.readouterr().err


def test_stations_out_and_exports():
    tr = Train("c", [Inertia("A", 1.0), Inertia("B", 2.0), Inertia("C", 1.0)],
               [Shaft("s", "A", "B", 1e4, damping=3.0), Shaft("t", "B", "C", 2e4)])
    s = torsion.assemble(tr)
    load = HarmonicLoad(np.array([50.0]), np.array([1.0]),
                        np.array([[[1.0, 0.0, 2.0]]], complex), s.stations)
    full = torsion.harmonic_response(s, load)
    part = torsion.harmonic_response(s, load, stations_out=["C", "A"])
    assert part.stations == ("C", "A")
    np.testing.assert_array_equal(part.angle[..., 0], full.angle[..., 2])
    np.testing.assert_array_equal(part.torque, full.torque)
    with pytest.raises(torsion.ModelError, match="method"):
        torsion.harmonic_response(s, load, method="fast")
    with pytest.raises(torsion.ModelError, match="no station"):
        torsion.frequency_response(s, [1.0], "Z")
