"""Forced response: second methods and conservation laws.

* the batched banded/dense solver against a plain per-frequency ``numpy.linalg.solve``
  of the core's assembled ``K - w^2 M + i w C`` (and, for frequency-dependent elements,
  of trains re-assembled with that frequency's stiffness and damping);
* modal superposition with all modes against the direct solve;
* power in = power dissipated at every speed and order;
* rigid-mesh torque from equilibrium against a very stiff flexible mesh and against the
  equilibrium of the other side;
* massless stations against the series-spring closed form.

Tolerances: all of these are the same linear algebra done two ways in double
precision; relative differences of 1e-10 leave room for the condition number of the
dynamic stiffness near resonances (~1e4 here) times 1e-16 with a margin.
"""

import numpy as np
import pytest
from forced_models import chain, geared_tree, random_load

import torsion
from torsion import Gear, Inertia, Shaft, Train
from torsion.analysis.forced import harmonic_response
from torsion.assembly.damping import ModalDamping, RayleighDamping

SPEEDS = np.linspace(0.0, 320.0, 17)
ORDERS = np.array([0.5, 1.0, 1.5, 2.0, 6.0])
RTOL = 1e-10


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    ok = np.isfinite(a) & np.isfinite(b)
    return np.max(np.abs(a[ok] - b[ok])) / np.max(np.abs(b[ok]))


def _reference(system, load, extra_c=None):
    """Per-frequency dense solve from the core's matrices (constant coefficients)."""
    K, M, C = system.K.toarray(), system.M.toarray(), system.C.toarray()
    if extra_c is not None:
        C = C + extra_c
    T = system.T.toarray()
    out = np.full(load.torque.shape, np.nan, complex)
    for i, sp in enumerate(load.speeds):
        for k, o in enumerate(load.orders):
            w = sp * o
            if w == 0:
                continue
            q = np.linalg.solve(K - w * w * M + 1j * w * C, T.T @ load.torque[i, k])
            out[i, k] = T @ q
    return out


def _reference_varying(train, load):
    """Per-frequency solve of trains re-assembled with k(w), c(w) of every element."""
    from dataclasses import replace

    out = np.full(load.torque.shape, np.nan, complex)
    for i, sp in enumerate(load.speeds):
        for k, o in enumerate(load.orders):
            w = sp * o
            if w == 0:
                continue
            shafts = []
            for s in train.shafts:
                kk, c = s.stiffness, s.damping
                if s.dynamic_table is not None:
                    kk = float(np.interp(w, s.dynamic_table.frequency,
                                         s.dynamic_table.stiffness))
                if s.damping_law is not None and s.damping_law.frequency is None:
                    c = s.damping_law.eta * kk / w
                shafts.append(replace(s, stiffness=kk, damping=c, damping_law=None,
                                      dynamic_table=None))
            sysw = torsion.assemble(train.replace(shafts=shafts))
            Z = sysw.K.toarray() - w * w * sysw.M.toarray() + 1j * w * sysw.C.toarray()
            T = sysw.T.toarray()
            out[i, k] = T @ np.linalg.solve(Z, T.T @ load.torque[i, k])
    return out


@pytest.mark.parametrize("make", [chain, lambda: chain(ground=True),
                                  lambda: chain(absolute=False)])
def test_direct_matches_per_frequency_solve_chain(make):
    s = torsion.assemble(make())
    load = random_load(s, SPEEDS, ORDERS)
    r = harmonic_response(s, load)
    assert r.method == "direct/tridiagonal"
    assert _rel(r.angle, _reference(s, load)) < RTOL


def test_direct_matches_per_frequency_solve_tree():
    tr = geared_tree()
    s = torsion.assemble(tr)
    load = random_load(s, SPEEDS, ORDERS)
    r = harmonic_response(s, load)
    assert r.method == "direct/banded"
    ref = _reference_varying(tr, load)
    assert _rel(r.angle, ref) < RTOL
    # w = 0 of a free train: NaN, never a number
    assert np.all(np.isnan(r.angle[0]))


def test_rayleigh_matches_alpha_m_beta_k():
    s = torsion.assemble(chain())
    ray = RayleighDamping(alpha=0.7, beta=2e-5)
    load = random_load(s, SPEEDS, ORDERS)
    r = harmonic_response(s, load, damping=ray)
    extra = ray.alpha * s.M.toarray() + ray.beta * s.K.toarray()
    assert _rel(r.angle, _reference(s, load, extra)) < RTOL


def test_modal_damping_matrix_gives_the_ratios():
    """Damped eigenvalues of M, C_modal, K (no other damping) have exactly the ratios."""
    from torsion.analysis.forced import _modal_damping_matrix
    from torsion.analysis.modal import natural_modes

    s = torsion.assemble(chain(absolute=False, relative=False))
    zetas = (0.01, 0.03, 0.05)
    C = _modal_damping_matrix(s, ModalDamping(ratio=0.02, ratios=zetas))
    K, M = s.K.toarray(), s.M.toarray()
    n = K.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    ev = np.linalg.eigvals(A)
    # the free-free chain's rigid-body pair is a defective double zero: rounding moves it
    # off zero by about sqrt(eps) of the spectrum, in any direction, so drop it by size
    ev = ev[(ev.imag > 0) & (np.abs(ev) > 1e-4 * np.abs(ev).max())]
    ev = ev[np.argsort(np.abs(ev))]
    z = -ev.real / np.abs(ev)
    np.testing.assert_allclose(z, list(zetas) + [0.02] * (n - 1 - 3), rtol=1e-9)
    np.testing.assert_allclose(np.abs(ev), natural_modes(s).omega, rtol=1e-9)


@pytest.mark.parametrize("case", ["chain", "chain-modal", "chain-rayleigh", "tree",
                                  "tree-rayleigh", "tree-modal"])
def test_modal_with_all_modes_equals_direct(case):
    if case.startswith("chain"):
        tr = chain()
    else:
        # the modal method condenses the massless flange: give it a little inertia and
        # keep damping off massless stations (refused otherwise, see below)
        tr = geared_tree()
        tr = tr.replace(inertias=[Inertia("FL", 0.05) if p.name == "FL" else p
                                  for p in tr.inertias])
    damping = {"modal": ModalDamping(ratio=0.02), "rayleigh": RayleighDamping(0.5, 1e-5)
               }.get(case.split("-")[-1])
    s = torsion.assemble(tr)
    load = random_load(s, SPEEDS, ORDERS)
    rd = harmonic_response(s, load, damping=damping)
    rm = harmonic_response(s, load, damping=damping, method="modal")
    assert rm.method == "modal"
    for q in ("angle", "torque", "gear_torque"):
        if getattr(rd, q).size == 0:
            continue
        assert _rel(getattr(rm, q), getattr(rd, q)) < RTOL, q
    assert _rel(rm.heat, rd.heat) < RTOL


def test_modal_refuses_damped_massless_station():
    s = torsion.assemble(geared_tree())
    load = random_load(s, SPEEDS[:3], ORDERS[:2])
    with pytest.raises(torsion.AnalysisError, match="massless"):
        harmonic_response(s, load, method="modal")


def test_modal_truncation_converges():
    """Keeping more modes brings the truncated superposition to the direct solve (no
    residual flexibility: the error falls with the omitted modes' frequencies)."""
    s = torsion.assemble(chain(n=12, ground=True))
    load = random_load(s, np.linspace(5, 60, 12), [1.0, 2.0], stations=["J0"])
    rd = harmonic_response(s, load, damping=ModalDamping(ratio=0.02))
    errs = [_rel(harmonic_response(s, load, damping=ModalDamping(ratio=0.02),
                                   method="modal", modes=m).angle, rd.angle)
            for m in (4, 8, 12)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < RTOL


@pytest.mark.parametrize("damping", [None, RayleighDamping(0.4, 3e-5), ModalDamping(0.03)])
@pytest.mark.parametrize("make", [chain, geared_tree])
def test_power_in_equals_power_dissipated(make, damping):
    """Mean input power 1/2 w Im(F . conj(theta)) equals the heat of every element and
    station (and of the modal damping) at every speed and order, to round-off."""
    s = torsion.assemble(make())
    load = random_load(s, SPEEDS, ORDERS)
    r = harmonic_response(s, load, damping=damping)
    pin, pout = r.input_power[1:], r.dissipated_power[1:]
    assert np.all(pin > 0)
    np.testing.assert_allclose(pout, pin, rtol=1e-9)
    if damping is None or isinstance(damping, RayleighDamping):
        assert np.all(r.modal_heat == 0)


def test_rigid_mesh_torque_equals_stiff_flexible_mesh():
    """The rigid-mesh torque from equilibrium is the limit of a flexible mesh whose
    stiffness grows: k = 1e12 N m/rad differs by ~k_system/k_mesh ~ 1e-7."""
    tr = geared_tree()
    s = torsion.assemble(tr)
    load = random_load(s, SPEEDS[1:], ORDERS)
    r = harmonic_response(s, load)
    stiff = tr.replace(gears=[Gear("mesh-rigid", "G1", "G2", 2.0, mesh_stiffness=1e12)
                              if g.name == "mesh-rigid" else g for g in tr.gears])
    r2 = harmonic_response(torsion.assemble(stiff), load)
    gi = r.gears.index("mesh-rigid")
    assert _rel(r.gear_torque[..., gi], r2.gear_torque[..., gi]) < 1e-5
    assert _rel(r.angle, r2.angle) < 1e-5


def test_rigid_mesh_torque_from_both_sides():
    """Equilibrium of the 'to' side (what is reported) equals that of the 'from' side:
    -T_mesh from the from-side sum (rho relative to the from gear, no 1/n)."""
    from torsion.analysis.forced import _rigid_mesh_weights

    tr = geared_tree()
    s = torsion.assemble(tr)
    load = random_load(s, SPEEDS[1:4], ORDERS)
    r = harmonic_response(s, load)
    W, _, _, _ = _rigid_mesh_weights(s)
    to_side = W[:, 0] != 0
    st = {n: i for i, n in enumerate(s.stations)}
    rho = s.speed_ratio / s.speed_ratio[st["G1"]]
    w = (load.speeds[:, None] * load.orders[None, :])[..., None]
    th = r.angle
    G = (load.torque + w**2 * s.station_inertia * th - 1j * w * s.station_damping * th
         - np.einsum("soe,ei->soi", r.torque, s.B.toarray()))
    from_side = np.sum(np.where(~to_side, rho, 0.0) * G, axis=2)
    # mesh on the from gear is -T: sum_from rho g - T = 0
    np.testing.assert_allclose(from_side, r.gear_torque[..., 0], rtol=1e-9)


def test_massless_station_between_springs_is_series_spring():
    """A massless flange between k1 and k2 (undamped) behaves as k1 k2 / (k1 + k2); its
    angle is the static split of the twist."""
    k1, k2, J = 3e4, 5e4, 2.0
    tr = Train("m", [Inertia("J", J), Inertia("F", 0.0)],
               [Shaft("a", "J", "F", k1), Shaft("b", "F", "ground", k2)])
    w = np.linspace(1, 300, 500)
    w = w[np.abs(w - np.sqrt(k1 * k2 / (k1 + k2) / J)) > 0.3]
    from torsion.analysis.forced import frequency_response

    r = frequency_response(torsion.assemble(tr), w, "J")
    ks = k1 * k2 / (k1 + k2)
    np.testing.assert_allclose(r.angle[:, 0, 0], 1 / (ks - J * w**2), rtol=1e-12)
    np.testing.assert_allclose(r.angle[:, 0, 1], r.angle[:, 0, 0] * k1 / (k1 + k2),
                               rtol=1e-12)
    # torque is the same in both springs
    np.testing.assert_allclose(r.torque[:, 0, 0], r.torque[:, 0, 1], rtol=1e-12)


def test_mean_torque_balanced_chain_and_gears():
    """Balanced mean torques: each element carries the sum of the torques upstream;
    through a rigid 2:1 mesh the downstream shaft carries twice the torque."""
    tr = Train("g", [Inertia("E", 1.0), Inertia("G1", 0.2), Inertia("G2", 0.4),
                     Inertia("L", 3.0)],
               [Shaft("s1", "E", "G1", 1e5), Shaft("s2", "G2", "L", 5e4)],
               [Gear("m", "G1", "G2", 2.0)])
    s = torsion.assemble(tr)
    speeds = np.array([100.0, 200.0])
    mean = np.array([[1000.0, 0, 0, -2000.0], [500.0, 0, 0, -1000.0]])
    from torsion.excitation.base import HarmonicLoad

    load = HarmonicLoad(speeds, np.array([1.0]), np.zeros((2, 1, 4), complex),
                        s.stations, mean)
    r = harmonic_response(s, load)
    np.testing.assert_allclose(r.mean_torque, [[1000.0, 2000.0], [500.0, 1000.0]],
                               rtol=1e-10)
    np.testing.assert_allclose(r.gear_mean_torque[:, 0], [1000.0, 500.0], rtol=1e-10)


def test_mean_torque_net_torque_accelerates_rigidly():
    """A net mean torque accelerates a free chain: the element torques follow from
    d'Alembert (torque upstream minus the inertia torque of the stations upstream)."""
    tr = chain(n=4, absolute=False, relative=False)
    s = torsion.assemble(tr)
    from torsion.excitation.base import HarmonicLoad

    mean = np.array([[800.0, 0.0, 0.0, 0.0]])
    load = HarmonicLoad(np.array([10.0]), np.array([1.0]), np.zeros((1, 1, 4), complex),
                        s.stations, mean)
    r = harmonic_response(s, load)
    J = s.station_inertia
    acc = 800.0 / J.sum()
    expected = 800.0 - np.cumsum(J)[:-1] * acc
    np.testing.assert_allclose(r.mean_torque[0], expected, rtol=1e-10)


def test_stress_from_section():
    s = torsion.assemble(chain())
    load = random_load(s, SPEEDS[1:3], ORDERS[:2])
    r = harmonic_response(s, load)
    sh = s.train.shafts[0]
    zp = np.pi * sh.diameter**3 / 16
    np.testing.assert_allclose(r.stress[..., 0], r.torque[..., 0] / zp * sh.scf, rtol=1e-14)
    t = torsion.assemble(geared_tree())
    r2 = harmonic_response(t, random_load(t, SPEEDS[1:3], ORDERS[:2]))
    i = r2.elements.index("coupling")
    assert np.all(np.isnan(r2.stress[..., i]))
    assert np.all(np.isnan(r2.stress[..., r2.elements.index("mesh-flex")]))


@pytest.mark.parametrize("storage", ["banded", "dense"])
@pytest.mark.parametrize("seed", range(6))
def test_random_trees_match_per_frequency_solve(seed, storage, monkeypatch):
    """Random branched trains (random parents, some rigid and flexible meshes, some
    grounded shafts, massless stations): the banded (RCM-ordered ``zgbsv``) and the
    batched dense paths both equal a plain per-frequency solve."""
    from torsion.analysis import forced_kernels

    monkeypatch.setattr(forced_kernels, "_BAND_LIMIT", 1.0 if storage == "banded" else 0.0)
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(8, 30))
    inertias = [Inertia(f"N{i}", 0.0 if (i and rng.random() < 0.15) else rng.uniform(0.2, 3),
                        damping=rng.uniform(0, 2)) for i in range(n)]
    shafts, gears = [], []
    for i in range(1, n):
        p = int(rng.integers(0, i))
        u = rng.random()
        if u < 0.15 and inertias[i].inertia > 0:
            gears.append(Gear(f"g{i}", f"N{p}", f"N{i}", rng.uniform(0.3, 3)))
        elif u < 0.3:
            gears.append(Gear(f"g{i}", f"N{p}", f"N{i}", rng.uniform(0.3, 3),
                              mesh_stiffness=rng.uniform(1e5, 1e6),
                              mesh_damping=rng.uniform(0, 5)))
        else:
            shafts.append(Shaft(f"s{i}", f"N{p}", f"N{i}", rng.uniform(1e4, 1e5),
                                damping=rng.uniform(0, 10)))
    shafts.append(Shaft("base", f"N{n - 1}", "ground", 1e4, damping=1.0))
    try:
        tr = Train("rt", inertias, shafts, gears)
        s = torsion.assemble(tr)
        s.condensed()
    except torsion.ModelError:
        pytest.skip("random train not valid (massless station not held)")
    load = random_load(s, SPEEDS[1:9], ORDERS[:3])
    r = harmonic_response(s, load)
    assert r.method == f"direct/{storage}"
    assert _rel(r.angle, _reference(s, load)) < RTOL
    np.testing.assert_allclose(r.dissipated_power, r.input_power, rtol=1e-9)


def test_net_mean_torque_is_reported():
    tr = Train("g", [Inertia("E", 1.0), Inertia("G1", 0.2), Inertia("G2", 0.4),
                     Inertia("L", 3.0)],
               [Shaft("s1", "E", "G1", 1e5), Shaft("s2", "G2", "L", 5e4)],
               [Gear("m", "G1", "G2", 2.0)])
    s = torsion.assemble(tr)
    from torsion.excitation.base import HarmonicLoad

    mean = np.array([[1000.0, 0, 0, -2000.0], [1000.0, 0, 0, -1000.0]])
    load = HarmonicLoad(np.array([100.0, 200.0]), np.array([1.0]),
                        np.zeros((2, 1, 4), complex), s.stations, mean)
    r = harmonic_response(s, load)
    # L turns at half the speed: 2000 N m there balance 1000 N m at E
    np.testing.assert_allclose(r.net_mean_torque, [0.0, 500.0], atol=1e-9)
    assert r.to_dict()["net_mean_torque"][1] == pytest.approx(500.0)
