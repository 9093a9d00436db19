"""Issue 9, items 8 and 15: text, CSV and JSON output an engineer can sign.

One test (or a few) per defect: no ``nan`` in the stress column, no "0 rigid-body" line,
the mode-shape table says what it leaves out, no noise nodes, CSV headers with units,
``response --plot --station``, loss-factor damping in ``mass-elastic``, and a small,
fast ``modes --json`` for a 2,000-station chain.
"""

import csv
import json
import math
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.analysis.modal import NODE_THRESHOLD, mode_result
from torsion.cli import main

DATA = Path(__file__).resolve().parent.parent / "data"
GEARED = DATA / "response-geared.toml"   # 'coupling' has no diameter; M = 8 coupling


def _run(args, capsys):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def _chain_toml(n, *, grounded=False, beta=None, name="chain"):
    """A chain of n stations (J = 1 +- 0.5, k = 1e6 * (1.5 +- 1)), as a model file;
    with ``beta`` every shaft has the damping ``beta * k`` (C = beta K)."""
    lines = ["[model]", f'name = "{name}-{n}"', 'reference = "S0"', ""]
    for i in range(n):
        lines += ["[[inertia]]", f'name = "S{i}"', f"inertia = {1.0 + 0.5 * math.sin(i):.4f}",
                  ""]
    for i in range(n - 1):
        k = round(1e6 * (1.5 + math.cos(0.3 * i)), 1)
        lines += ["[[shaft]]", f'name = "K{i}"', f'from = "S{i}"', f'to = "S{i + 1}"',
                  f"stiffness = {k!r}"]
        if beta is not None:
            lines.append(f"damping = {beta * k!r}")
        lines.append("")
    if grounded:
        lines += ["[[shaft]]", 'name = "G"', f'from = "S{n - 1}"', 'to = "ground"',
                  "stiffness = 2e6", ""]
    return "\n".join(lines)


# ----------------------------------------------------------------- response text
def test_response_text_has_no_nan_stress_for_shafts_without_diameter(capsys):
    code, out, _ = _run(["response", GEARED], capsys)
    assert code == 0
    assert "nan" not in out.lower()
    row = next(line for line in out.splitlines() if line.startswith("coupling"))
    assert row.split()[3] == "-"                         # the stress column
    assert "no shaft 'diameter'" in out and "coupling" in out.split("no shaft")[1]
    # a shaft with a diameter still shows its stress: the JSON maximum, in MPa
    _, js, _ = _run(["response", GEARED, "--json"], capsys)
    peak = max(v for v in json.loads(js)["stress"]["pinion shaft"] if v is not None)
    row = next(line for line in out.splitlines() if line.startswith("pinion shaft"))
    assert float(row.split()[4]) == pytest.approx(peak / 1e6, rel=5e-4)  # 4 digits printed


# ------------------------------------------------------------------ modes text
def test_grounded_train_has_no_zero_rigid_body_line(tmp_path, capsys):
    p = tmp_path / "g.toml"
    p.write_text(_chain_toml(4, grounded=True))
    code, out, _ = _run(["modes", p], capsys)
    assert code == 0 and "rigid-body" not in out
    assert "4 of" not in out                   # all 4 elastic modes listed, nothing left out
    # a free train still says so
    _, out, _ = _run(["modes", "example:turbine-generator"], capsys)
    assert "1 rigid-body mode(s) not listed" in out


def test_mode_shape_table_says_what_it_leaves_out(tmp_path, capsys):
    p = tmp_path / "c13.toml"
    p.write_text(_chain_toml(13))           # 12 elastic modes, 13 stations
    _, out, _ = _run(["modes", p], capsys)
    header = next(line for line in out.splitlines() if line.startswith("station"))
    assert header.split()[-1] == "8"         # "mode 8": 8 columns ...
    assert "showing modes 1-8 of 12; --shapes for all" in out     # ... and says so
    _, out, _ = _run(["modes", p, "--shapes"], capsys)
    header = next(line for line in out.splitlines() if line.startswith("station"))
    assert header.split()[-1] == "12" and "showing modes" not in out
    p40 = tmp_path / "c40.toml"
    p40.write_text(_chain_toml(40))
    _, out, _ = _run(["modes", p40, "--count", "3"], capsys)
    assert "mode-shape table of 40 stations not printed: --shapes prints it" in out
    _, out, _ = _run(["modes", p40, "--count", "3", "--shapes"], capsys)
    assert sum(line.startswith("S") for line in out.splitlines()) == 40


# ------------------------------------------------------------------------ nodes
def _seven():
    names = [f"S{i}" for i in range(7)]
    return torsion.assemble(torsion.Train(
        "seven", [torsion.Inertia(n, 1.0) for n in names],
        [torsion.Shaft(f"K{i}", names[i], names[i + 1], 1e6) for i in range(6)]))


def test_no_noise_nodes_about_an_exact_zero():
    # Mode 3 of a uniform symmetric free chain of 7 has an exact zero at the centre S3
    # (closed form: phi_j = cos(3 pi (j + 1/2) / 7) -> cos(pi/2) = 0 at j = 3).  Rounding
    # leaves ~1e-9 of the largest there; the node is at S3, not beside it.
    system = _seven()
    j = np.arange(7)
    phi = np.cos(3 * np.pi * (j + 0.5) / 7)
    phi[3] = 3e-9 * np.max(np.abs(phi))           # the "zero" as rounding leaves it
    w = 2 * math.sqrt(1e6) * math.sin(3 * math.pi / 14)
    nodes = mode_result(system, [w], phi[:, None], method="test").nodes[0]
    assert nodes[0].station == "S3"
    assert [n.element for n in nodes[1:]] == ["K0", "K5"]   # the other two sign changes
    assert len(nodes) == 3                        # three nodes: mode 3 of a free chain


def test_no_noise_nodes_where_the_mode_does_not_reach():
    # A mode that stands still (1e-8 of its largest) over the end of the train, with
    # noise of alternating sign there: one node where the motion stops, none in the noise.
    system = _seven()
    phi = np.array([1.0, 0.5, -0.5, -1.0, 2e-8, -2e-8, 2e-8])
    nodes = mode_result(system, [100.0], phi[:, None], method="test").nodes[0]
    assert [(n.element, n.station) for n in nodes] == [(None, "S4"), ("K1", None)]
    assert nodes[1].fraction == pytest.approx(0.5)      # 0.5 / (0.5 + 0.5)
    assert NODE_THRESHOLD == 1e-6


# --------------------------------------------------------------------------- CSV
def test_csv_headers_carry_units_consistent_with_json(tmp_path, capsys):
    _run(["response", GEARED, "--csv", tmp_path / "c"], capsys)
    _, js, _ = _run(["response", GEARED, "--json"], capsys)
    d = json.loads(js)
    units = {"angle": "angle_rad", "torque": "torque_n_m", "stress": "stress_pa"}
    for q, unit in units.items():
        rows = list(csv.reader((tmp_path / "c" / f"{q}.csv").open()))
        assert rows[0][0] == "speed_rpm"
        assert all(h.endswith(" " + unit) for h in rows[0][1:]), rows[0]
    for q in ("angle", "torque"):
        head = next(csv.reader((tmp_path / "c" / f"{q}_orders.csv").open()))
        assert head[:2] == ["speed_rpm", "order"]
        assert all(h.endswith(" " + units[q]) for h in head[2:])
    # the values are SI, as the JSON: angle.csv of PUMP (rad) against JSON "stations"
    rows = list(csv.reader((tmp_path / "c" / "angle.csv").open()))
    col = rows[0].index("PUMP angle_rad")
    got = [float(r[col]) for r in rows[1:]]
    assert got == pytest.approx(d["stations"]["PUMP"], rel=1e-9)   # written with 10 digits


# -------------------------------------------------------------- response --plot
def test_response_plot_draws_the_chosen_station(tmp_path, capsys):
    from torsion.analysis.response_run import run_response
    from torsion.plot.response import response_plot_plan

    code, out, _ = _run(["response", GEARED, "--plot", tmp_path / "p", "--station", "PUMP",
                         "--element", "pump shaft"], capsys)
    assert code == 0
    assert (tmp_path / "p" / "angle_PUMP.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "p" / "torque_pump_shaft.png").exists()
    assert "angle of 'PUMP': chosen" in out
    assert not (tmp_path / "p" / "angle.png").exists()   # the chosen replace the default
    # the figure drawn is that of PUMP: its synthesised curve is PUMP's amplitude
    result = run_response(torsion.load_model(GEARED))
    assert response_plot_plan(result, ["PUMP"])[0] == ("angle_PUMP.png", "angle", "PUMP",
                                                       "chosen")
    fig = result.plot("angle", "PUMP")
    y = fig.axes[0].lines[-1].get_ydata()
    assert np.allclose(y, np.degrees(result.synthesis("angle").amplitude[:, 4]))
    # by default: the station with the largest synthesised angle, and the output says so
    _, out, _ = _run(["response", GEARED, "--plot", tmp_path / "d"], capsys)
    _, js, _ = _run(["response", GEARED, "--json"], capsys)
    st = json.loads(js)["stations"]
    top = max(st, key=lambda n: max(v for v in st[n] if v is not None))
    assert f"angle of {top!r}: largest synthesised amplitude; --station NAME to choose" in out


def test_response_plot_unknown_station_is_one_line(tmp_path, capsys):
    code, _, err = _run(["response", GEARED, "--plot", tmp_path / "p", "--station", "NOPE"],
                        capsys)
    assert code == 2 and len(err.splitlines()) == 1 and "'NOPE'" in err
    code, _, err = _run(["response", GEARED, "--station", "PUMP"], capsys)
    assert code == 2 and "--plot" in err


# ------------------------------------------------------------------ mass-elastic
def test_mass_elastic_shows_the_loss_factor(tmp_path, capsys):
    body = _chain_toml(4).replace('to = "S1"\n', 'to = "S1"\nloss_factor = 0.1\n')
    body = body.replace('to = "S2"\n',
                        'to = "S2"\nloss_factor = 0.1\ndamping_frequency = "50 Hz"\n')
    assert body.count("loss_factor") == 2       # K0 at the excitation frequency, K1 at 50 Hz
    k1 = round(1e6 * (1.5 + math.cos(0.3)), 1)
    p = tmp_path / "lf.toml"
    p.write_text(body)
    code, out, _ = _run(["mass-elastic", p], capsys)
    assert code == 0
    k0 = next(line for line in out.splitlines() if line.strip().startswith("K0 "))
    assert "eta 0.1" in k0 and "loss_factor" in k0       # c column and source
    assert "eta = 0.1" in out and "at the excitation frequency" in out
    _, js, _ = _run(["mass-elastic", p, "--json"], capsys)
    conns = {r["name"]: r for r in json.loads(js)["connections"]}
    law = conns["K0"]["damping_law"]
    assert law["kind"] == "loss_factor" and law["loss_factor"] == 0.1
    assert law["frequency_rad_s"] is None and law["coefficient_n_m_s_per_rad"] is None
    assert conns["K0"]["source"] == "given; damping: loss_factor"
    # at a fixed 50 Hz: c = eta k / w_ref, by hand
    c = 0.1 * k1 / (2 * math.pi * 50)
    assert conns["K1"]["damping_n_m_s_per_rad"] == pytest.approx(c, rel=1e-12)
    assert conns["K1"]["damping_law"]["coefficient_n_m_s_per_rad"] == pytest.approx(c)
    assert conns["K2"]["damping_law"] is None and conns["K2"]["source"] == "given"


# ------------------------------------------------------------- output size (15)
@pytest.fixture(scope="module")
def chain2000(tmp_path_factory):
    p = tmp_path_factory.mktemp("big") / "chain2000.toml"
    p.write_text(_chain_toml(2000))
    return p


@pytest.mark.parametrize("method", ["eigen", "holzer"])
def test_modes_json_of_a_2000_station_chain_is_small_and_fast(chain2000, capsys, method):
    # Before: 691 MB of JSON, 58 s and 5.9 GB (eigen); 831 MB, 76 s, 6.2 GB (holzer).
    # (Time is measured in bench/, not asserted here: measured 2 s (eigen), 5 s (holzer);
    # the size and the traced memory bound what made it slow.)
    tracemalloc.start()
    code, out, _ = _run(["modes", chain2000, "--json", "--method", method], capsys)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert code == 0
    assert len(out) < 1_000_000                  # measured 21 kB
    assert peak < 300e6                          # traced Python + numpy; measured < 100 MB
    d = json.loads(out)
    assert len(d["modes"]) == 20 and d["elastic_modes_total"] == 1999
    assert d["shapes_included"] is False and "shape" not in d["modes"][0]
    # nodes are kept: mode n of a free chain has n nodes
    assert [len(m["nodes"]) for m in d["modes"]] == list(range(1, 21))


def test_large_model_shapes_on_request_and_small_model_contract(tmp_path, capsys):
    p = tmp_path / "c150.toml"
    p.write_text(_chain_toml(150))
    _, out, _ = _run(["modes", p, "--json", "--count", "2", "--shapes"], capsys)
    d = json.loads(out)
    assert d["shapes_included"] is True and len(d["modes"][0]["shape"]) == 150
    # small models keep every key of docs/cli.md, for every mode
    _, out, _ = _run(["modes", "example:turbine-generator", "--json"], capsys)
    d = json.loads(out)
    assert d["shapes_included"] is True and d["elastic_modes_total"] == 2
    assert set(d["modes"][0]) == {"number", "frequency_hz", "omega_rad_s",
                                  "critical_speed_rpm", "damping_ratio", "shape", "nodes",
                                  "strain_energy", "kinetic_energy",
                                  "sensitivity_hz_per_stiffness",
                                  "sensitivity_hz_per_inertia"}


def test_large_damped_model_uses_the_modal_approximation_also_by_holzer(tmp_path, capsys):
    # Proportional damping C = beta K: the modal approximation is exact,
    # zeta_r = beta omega_r / 2.  Above 200 coordinates no dense complex modes are
    # solved; Holzer's path used to give zeta = 0 without them.
    n, beta = 250, 1e-4
    p = tmp_path / "d.toml"
    p.write_text(_chain_toml(n, beta=beta))
    for method in ("eigen", "holzer"):
        _, out, _ = _run(["modes", p, "--json", "--method", method, "--count", "3"], capsys)
        d = json.loads(out)
        assert "modal damping approximation" in d["method"]
        for m in d["modes"]:
            assert m["damping_ratio"] == pytest.approx(beta * m["omega_rad_s"] / 2, rel=1e-8)


# ------------------------------------------------------------------- plots (9)
def test_order_curves_distinct_styles_and_legend_off_the_curves():
    from torsion.plot.curves import plot_order_curves

    rpm = np.linspace(100, 2000, 60)
    orders = np.arange(1, 13, dtype=float)                # 12 orders: > 10 colours
    per_order = np.array([1.0 / (1 + ((rpm - 150 * o) / 40) ** 2) for o in orders]).T
    fig = plot_order_curves(rpm, orders, per_order, per_order.sum(axis=1))
    ax = fig.axes[0]
    styles = [(line.get_color(), line.get_linestyle()) for line in ax.lines[:12]]
    assert len(set(styles)) == 12                         # no two orders look alike
    fig.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    assert legend.x0 >= ax.get_window_extent().x1         # beside the axes, not on a peak
    torsion_plot_close(fig)


def test_mode_shape_plot_of_a_long_chain_is_quick(tmp_path):
    from torsion.io.model_file import loads

    p = _chain_toml(2000)
    result = torsion.natural_modes(torsion.assemble(loads(p).train), count=4)
    fig = result.plot()                                   # measured 0.5 s; was 11 s
    fig.savefig(tmp_path / "m.png", dpi=50)
    # one collection of segments per mode, not one line per shaft (was 8,000 lines)
    assert len(fig.axes[0].lines) < 20 and len(fig.axes[0].collections) <= 8
    torsion_plot_close(fig)


def torsion_plot_close(fig):
    from torsion.plot._mpl import pyplot

    pyplot().close(fig)
