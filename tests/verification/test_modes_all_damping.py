"""Damped modes see every damping model (issue 10 item 5) and the refined solver
(item 6) agrees with QZ.

References:
* Rayleigh damping C = alpha M + beta K is proportional: every mode keeps its
  undamped shape and has zeta = alpha / (2 w) + beta w / 2 exactly (any text on
  proportional damping, e.g. Clough & Penzien, Dynamics of Structures, ch. 12).
* Modal damping: the given ratios, exactly.
* Hysteretic law (loss factor eta = 1 / M): the consistent pole of J s^2 +
  s eta k / |s| + k = 0 is |s| = sqrt(k / J), cos(arg s) = -eta / 2, i.e. zeta = eta / 2
  exactly (write s = r e^{i t}; the imaginary part gives r^2 = k / J, the real part
  2 k cos t = -eta k).
* The forced response's half-power estimate zeta = 1 / (2 Q): within 1 % (2 zeta Q =
  1 - 2 zeta^2 + O(zeta^4) for viscous damping; for the hysteretic law the half-power
  band is sqrt(1 + eta) - sqrt(1 - eta) = eta (1 + eta^2 / 8 + ...), 0.2 % at eta =
  0.125).
"""

import json

import numpy as np
import pytest

import torsion
from torsion import Gear, Inertia, Shaft, Train
from torsion.analysis.forced import frequency_response
from torsion.analysis.modal import damped_modes
from torsion.assembly.damping import DampingLaw, ModalDamping, RayleighDamping
from torsion.cli import main
from torsion.errors import AnalysisError

F3 = """
[model]
name = "rayleigh only"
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
stiffness = 1e4
[[shaft]]
name = "g"
from = "ground"
to = "A"
stiffness = 1e4
[damping]
type = "rayleigh"
alpha = 2.0
beta = 1e-4
"""


def _half_power_zetas(system, modes, count=None):
    """zeta = 1 / (2 Q) of the drive-point receptance peak of each mode, at the station
    with the largest share of that mode's kinetic energy (so that the other modes'
    background, which biases the half-power points, is smallest); dense grid."""
    out = []
    count = count or len(modes.omega)
    for j in range(count):
        w, z = modes.omega[j], modes.damping_ratio[j]
        station = modes.stations[int(np.argmax(modes.kinetic_energy[:, j]))]
        grid = np.linspace(w * (1 - 6 * z), w * (1 + 6 * z), 6001)
        r = frequency_response(system, grid, station)
        peaks = [p for p in r.resonances("angle", station) if abs(p.speed / w - 1) < z]
        assert len(peaks) == 1
        out.append(1.0 / (2.0 * peaks[0].q_factor))
    return np.array(out)


def test_f3_rayleigh_in_the_modes_table(tmp_path, capsys):
    p = tmp_path / "f3.toml"
    p.write_text(F3, encoding="utf-8")
    assert main(["modes", str(p), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    w = np.array([m["omega_rad_s"] for m in d["modes"]])
    z = np.array([m["damping_ratio"] for m in d["modes"]])
    np.testing.assert_allclose(z, 2.0 / (2 * w) + 1e-4 * w / 2, rtol=1e-9)
    # the damped poles have the same ratios (proportional damping)
    zd = np.array([m["damping_ratio"] for m in d["damped_modes"]])
    np.testing.assert_allclose(zd, z, rtol=1e-9)


@pytest.mark.parametrize("damping", [RayleighDamping(2.0, 1e-4),
                                     ModalDamping(ratios=(0.02, 0.035))])
def test_system_damping_modes_match_forced_half_power(damping):
    tr = Train("t", [Inertia("A", 1.0), Inertia("B", 2.0)],
               [Shaft("s", "A", "B", 1e4), Shaft("g", "ground", "A", 1e4)])
    system = torsion.assemble(tr, damping)
    m = torsion.natural_modes(system)
    if isinstance(damping, RayleighDamping):
        expect = damping.alpha / (2 * m.omega) + damping.beta * m.omega / 2
    else:
        expect = np.array(damping.ratios)
    np.testing.assert_allclose(m.damping_ratio, expect, rtol=1e-9)
    hp = _half_power_zetas(system, m)
    np.testing.assert_allclose(hp, m.damping_ratio, rtol=0.01)


@pytest.mark.parametrize("kind,value", [("dynamic_magnifier", 8.0), ("loss_factor", 0.05)])
def test_hysteretic_law_one_dof_exact(kind, value):
    J, k = 2.0, 5e5
    law = DampingLaw(kind, value)
    tr = Train("h", [Inertia("J", J)], [Shaft("c", "ground", "J", k, damping_law=law)])
    system = torsion.assemble(tr)
    d = damped_modes(system)
    assert d.poles.size == 1
    assert abs(d.poles[0]) == pytest.approx(np.sqrt(k / J), rel=1e-12)
    assert d.damping_ratio[0] == pytest.approx(law.eta / 2, rel=1e-10)
    m = torsion.natural_modes(system)
    assert m.damping_ratio[0] == pytest.approx(law.eta / 2, rel=1e-10)
    # the modal approximation (no complex modes) evaluates the law at the mode too
    assert torsion.natural_modes(system, damped=False).damping_ratio[0] == \
        pytest.approx(law.eta / 2, rel=1e-10)


def test_coupling_magnifier_in_a_train_matches_forced_half_power():
    """Flywheel on a stiff crank to ground, coupling (M = 8) to a generator: the coupling
    mode's ratio is near 1/(2M) = 0.0625 (the crank barely moves) and equals the
    forced response's half-power estimate to 1 %."""
    law = DampingLaw("dynamic_magnifier", 8.0)
    tr = Train("c", [Inertia("F", 20.0), Inertia("G", 30.0)],
               [Shaft("crank", "ground", "F", 4e7, damping=20.0),
                Shaft("coupling", "F", "G", 2e5, damping_law=law)])
    system = torsion.assemble(tr)
    m = torsion.natural_modes(system)
    assert m.damping_ratio[0] == pytest.approx(0.0625, rel=0.02)  # was 0 (law ignored)
    hp = _half_power_zetas(system, m, 1)
    np.testing.assert_allclose(hp, m.damping_ratio[:1], rtol=0.01)
    # the hysteretic half-power band is (sqrt(1 + eta) - sqrt(1 - eta)) / 2 = 0.06262


def _random_chain(n, seed, ground=False, law=None):
    rng = np.random.default_rng(seed)
    J = rng.uniform(0.5, 1.5, n)
    k = rng.uniform(0.5e6, 1.5e6, n - 1)
    ins = [Inertia(f"D{i}", J[i], damping=float(rng.uniform(0, 4))) for i in range(n)]
    sh = [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", k[i], damping=float(rng.uniform(0, 2)),
                damping_law=law if i % 7 == 3 else None) for i in range(n - 1)]
    if ground:
        sh.append(Shaft("G", "ground", "D0", 1e6))
    return Train("r", ins, sh)


@pytest.mark.parametrize("ground", [False, True])
@pytest.mark.parametrize("law", [None, DampingLaw("loss_factor", 0.02)])
def test_refined_equals_qz(ground, law):
    """The refined solver (banded Newton from the undamped modes) against QZ on the
    2n pencil (plus, with a law, QZ's per-mode consistency iteration): relative 1e-9
    (QZ's own error on the lowest poles is ~ eps |s_max| / |s_min| ~ 1e-12 here)."""
    system = torsion.assemble(_random_chain(80, 3, ground, law))
    a = damped_modes(system, solver="refined")
    b = damped_modes(system, solver="dense")
    assert a.poles.size == b.poles.size == 80 - (0 if ground else 1)
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-9)
    if not ground and law is None:
        np.testing.assert_allclose(a.real_poles, b.real_poles, atol=1e-8)
    # residual of every returned mode with the laws at |s|
    from torsion.assembly.damping import DampingAtFrequency

    laws = DampingAtFrequency(system)
    M, BT = system.M.toarray(), (system.B @ system.T).toarray()
    cst = np.diag(system.station_damping)
    for s, x in zip(a.poles[::9], a.shapes[:, ::9].T, strict=True):
        kk, d = laws.element(np.array([abs(s)]))
        Q = s * s * M + s * ((BT.T * (d[0] / abs(s))) @ BT + cst) + (BT.T * kk[0]) @ BT
        assert np.linalg.norm(Q @ x) <= 1e-9 * np.linalg.norm(Q) * np.linalg.norm(x)


def test_refined_tree_with_gear_equals_qz():
    rng = np.random.default_rng(7)
    ins = [Inertia(f"A{i}", float(rng.uniform(1, 2)), damping=1.0) for i in range(40)]
    ins += [Inertia(f"B{i}", float(rng.uniform(1, 2)), damping=0.5) for i in range(30)]
    sh = [Shaft(f"a{i}", f"A{i}", f"A{i + 1}", float(rng.uniform(1e6, 2e6)), damping=3.0)
          for i in range(39)]
    sh += [Shaft(f"b{i}", f"B{i}", f"B{i + 1}", float(rng.uniform(1e6, 2e6)))
           for i in range(29)]
    sh += [Shaft("branch", "A20", "B0", 8e5, damping=2.0)]
    # a rigid 2.5:1 gear to a damped third branch (coordinates referred by T)
    ins += [Inertia(f"C{i}", float(rng.uniform(1, 2)), damping=0.8) for i in range(12)]
    sh += [Shaft(f"c{i}", f"C{i}", f"C{i + 1}", float(rng.uniform(1e6, 2e6)), damping=1.0)
           for i in range(11)]
    gears = [Gear("g", "A39", "C0", 2.5)]
    system = torsion.assemble(Train("tree", ins, sh, gears))
    assert system.T.nnz == len(system.stations) and system.n_dofs < len(system.stations)
    a = damped_modes(system, solver="refined")
    b = damped_modes(system, solver="dense")
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-9)


def test_refined_refuses_massless_and_auto_falls_back():
    tr = Train("m", [Inertia("A", 1.0), Inertia("B", 0.0), Inertia("C", 1.0)],
               [Shaft("s", "A", "B", 1e4, damping=1.0), Shaft("t", "B", "C", 1e4)])
    system = torsion.assemble(tr)
    with pytest.raises(AnalysisError, match="massless"):
        damped_modes(system, solver="refined")
    assert damped_modes(system).poles.size == 1


def test_overdamped_mode_falls_back_to_qz():
    """A 70-station chain with one heavily damped end: auto still returns the QZ answer."""
    tr = _random_chain(70, 5, ground=True)
    tr = Train("o", [Inertia(i.name, i.inertia, damping=(5e4 if i.name == "D69" else
                                                          i.damping))
                     for i in tr.inertias], list(tr.shafts))
    system = torsion.assemble(tr)
    a = damped_modes(system)
    b = damped_modes(system, solver="dense")
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-12)
    np.testing.assert_allclose(a.real_poles, b.real_poles, rtol=1e-12)


def test_heavily_damped_low_modes_take_the_refined_path():
    """A free chain with strong disk damping (lowest modes zeta ~ 0.6, non-proportional
    since the inertias differ): the Ritz starts of the heavily damped group keep the
    refined solver on track; equal to QZ to 1e-9."""
    rng = np.random.default_rng(2)
    n = 150
    J = rng.uniform(0.5, 1.5, n)
    k = rng.uniform(0.5e6, 1.5e6, n - 1)
    tr = Train("h", [Inertia(f"D{i}", J[i], damping=20.0) for i in range(n)],
               [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", k[i]) for i in range(n - 1)])
    system = torsion.assemble(tr)
    a = damped_modes(system)
    assert a.solver == "refined"
    assert a.damping_ratio.max() > 0.5
    b = damped_modes(system, solver="dense")
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-9)
    np.testing.assert_allclose(a.real_poles, b.real_poles, atol=1e-8)


def test_benchmark_chain_1000_refined_with_small_residuals():
    """The benchmark's 1,000-station chain (issue: 136 s through QZ): refined, 999
    oscillatory poles, each mode's residual checked here again with the dense
    matrices (relative 1e-10)."""
    rng = np.random.default_rng(1000)
    n = 1000
    J = rng.uniform(0.5, 1.5, n)
    k = rng.uniform(0.5e6, 1.5e6, n - 1)
    tr = Train("b", [Inertia(f"D{i}", J[i], damping=5.0) for i in range(n)],
               [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", k[i]) for i in range(n - 1)])
    system = torsion.assemble(tr)
    d = damped_modes(system)
    assert d.solver == "refined" and d.poles.size == n - 1
    assert np.all(np.diff(np.abs(d.poles)) > 0)
    M, C, K = (system.M.toarray(), system.C.toarray(), system.K.toarray())
    nK = np.linalg.norm(K, 2)
    for j in range(0, n - 1, 37):
        s, x = d.poles[j], d.shapes[:, j]
        r = (s * s * M + s * C + K) @ x
        scale = abs(s) ** 2 * 1.5 + abs(s) * 5.0 + nK
        assert np.linalg.norm(r) <= 1e-10 * scale * np.linalg.norm(x)


def test_mode_beyond_a_damping_table_holds_its_end_value():
    """A viscous table over 1..10 Hz and a mode at ~16 Hz: the modes hold the table's
    last coefficient (c = 40 N m s/rad) and say so; a 1-DOF with that constant c has
    zeta = c / (2 sqrt(k J)), and the forced response still refuses the range."""
    from torsion.assembly.damping import DynamicTable

    J, k = 10.0, 1e5
    tab = DynamicTable(frequency=tuple(2 * np.pi * np.array([1.0, 10.0])),
                       damping_kind="damping", damping=(20.0, 40.0))
    tr = Train("t", [Inertia("J", J)], [Shaft("c", "ground", "J", k, dynamic_table=tab)])
    system = torsion.assemble(tr)
    m = torsion.natural_modes(system)
    assert m.damping_ratio[0] == pytest.approx(40.0 / (2 * np.sqrt(k * J)), rel=1e-9)
    assert "held at their end values" in m.method and "c" in m.method
    with pytest.raises(torsion.TorsionError):
        frequency_response(system, [2 * np.pi * 16.0], "J")
