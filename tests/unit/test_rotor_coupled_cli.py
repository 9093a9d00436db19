"""``torsion simulate`` on a model with a lateral rotor: the coupled JSON, files, plots
and the messages for what the coupled transient does not take (issue 14)."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from torsion.cli import main
from torsion.errors import ModelError
from torsion.io.model_file import loads
from torsion.rotor.coupled_sim import simulate_coupled

sys.path.insert(0, str(Path(__file__).parent))
from rotor_coupled_models import jeffcott, seed004  # noqa: E402


@pytest.fixture(scope="module")
def short_model(tmp_path_factory):
    p = tmp_path_factory.mktemp("coupled") / "seed.toml"
    p.write_text(seed004(T=0.03, t_up=0.02, w=100.0), encoding="utf-8")
    return p


def test_json_keys(short_model, capsys, tmp_path):
    assert main(["simulate", str(short_model), "--scenario", "start", "--json",
                 "-o", str(tmp_path / "run.npz"), "--plot", str(tmp_path / "figs")]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("time_s", "stations", "elements", "energy", "peaks", "solver"):
        assert key in d
    stations = ["TVD", "B1", "R1", "B2", "R2", "MOTOR"]
    for key in ("x_m", "y_m", "radius_m"):
        assert list(d[key]) == stations
        assert all(len(v) == len(d["time_s"]) for v in d[key].values())
    assert list(d["mass_centre_radius_m"]) == ["TVD", "R1", "R2", "MOTOR"]
    assert [c["station"] for c in d["criticals"]] == ["TVD", "R1", "R2", "MOTOR"]
    assert set(d["criticals"][0]) == {"station", "speed_rad_s", "radius_m"}
    tv = d["torsional_velocity_range_rad_s"]
    assert set(tv) == {"TVD", "BB.ring1", "BB.ring2", "R1", "R2"}
    assert set(tv["R1"]) == {"start_up", "steady"}
    assert d["start_up_end_s"] == pytest.approx(0.02)
    assert len(d["drive_torque_n_m"]) == len(d["time_s"])
    assert d["solver"]["method"] == "radau"
    r = np.hypot(np.array(d["x_m"]["R1"]), np.array(d["y_m"]["R1"]))
    assert np.allclose(r, d["radius_m"]["R1"])
    z = np.load(tmp_path / "run.npz")
    assert list(z["lateral_stations"]) == stations
    assert z["radius_m"].shape == (len(d["time_s"]), 6)
    for f in ("radius.png", "twist.png", "relative_speed.png", "speed.png"):
        assert (tmp_path / "figs" / f).stat().st_size > 1000


def test_text_and_csv(short_model, capsys, tmp_path):
    assert main(["simulate", str(short_model), "--scenario", "start",
                 "-o", str(tmp_path / "run.csv")]) == 0
    out = capsys.readouterr().out
    assert "critical of R1:" in out and "torsional vibration velocity" in out
    header = (tmp_path / "run.csv").read_text(encoding="utf-8").splitlines()[0]
    assert "R1 x_m" in header and "MOTOR radius_m" in header


def _bad(text, match):
    with pytest.raises(ModelError, match=match):
        simulate_coupled(loads(text), "steady")


def test_unbalance_needs_mass_and_polar_inertia():
    text = jeffcott().replace('name = "E"\nmass = "1 kg"',
                              'name = "E"\nmass = "1 kg"\nunbalance = ["1 mm", "1 kg"]')
    _bad(text, "disk 'E': an unbalance needs the disk's mass and polar inertia")


def test_skew_needs_polar_inertia():
    text = jeffcott().replace('name = "E"\nmass = "1 kg"',
                              'name = "E"\nmass = "1 kg"\nskew = ["0.01 rad", "0 rad"]')
    _bad(text, "disk 'E': a skew needs the disk's polar inertia")


def test_a_train_that_is_not_the_rotors_is_refused():
    extra = "".join(f'\n[[inertia]]\nname = "{n}"\ninertia = {j}\n'
                    for n, j in (("M", 1e-4), ("D", 0.2), ("X", 1.0)))
    extra += "".join(f'\n[[shaft]]\nname = "{a}{b}"\nfrom = "{a}"\nto = "{b}"\n'
                     'stiffness = 1e4\n' for a, b in (("M", "D"), ("D", "X")))
    text = jeffcott().replace("[damping]", extra + "\n[damping]")
    _bad(text, "station 'X' of the torsional train is neither a \\[\\[disk\\]\\]")


def test_the_integrator_is_radau():
    with pytest.raises(ModelError, match="integrates with 'radau'"):
        simulate_coupled(loads(jeffcott()), "steady", method="linear")


def test_the_cli_names_a_bad_method(short_model, capsys):
    assert main(["simulate", str(short_model), "--scenario", "start",
                 "--method", "exact"]) != 0
    assert "integrates with 'radau'" in capsys.readouterr().err


def test_simulate_and_analysis_route_a_rotor_to_the_coupled_run():
    import torsion
    from torsion.analysis.transient.simulate import simulate

    model = loads(jeffcott(T=1.05, t_ramp=0.02))
    assert simulate(model, "steady").lateral is not None
    assert torsion.Analysis(model).simulate("steady").lateral is not None
    # with an assembled torsional system given, the torsion-only integrator runs
    assert simulate(model, "steady", system=torsion.assemble(model.train)).lateral is None
