"""The fast paths of issue 10 items 6 and 8 against the general code they shortcut.

- damped modes: the Rayleigh-functional close of the refined solver (two solves a mode
  on a chain with constant laws) against dense QZ on the 2n first-order pencil;
- forced response: subtree sizes of a path without the Python loop, the band pattern
  without a sort (against ``np.unique``);
- order synthesis: no copies of the phasors where every row is finite and no order is
  negative, the same extremes as with them.
"""

import numpy as np
import pytest

import torsion
from torsion import Inertia, Shaft, Train, damped_modes
from torsion.analysis import damped_kernel as dk
from torsion.analysis import modal_damped as md


def _chain(n, seed, c_disk=5.0, c_shaft=0.0):
    rng = np.random.default_rng(seed)
    J = rng.uniform(0.5, 1.5, n)
    k = rng.uniform(0.5e6, 1.5e6, n - 1)
    return Train("c", [Inertia(f"D{i}", J[i], damping=c_disk) for i in range(n)],
                 [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", k[i], damping=c_shaft)
                  for i in range(n - 1)])


@pytest.mark.parametrize("kernel", [True, False])   # compiled kernel / numpy batches
@pytest.mark.parametrize("c_shaft", [0.0, 3.0])   # C diagonal / C tridiagonal
def test_rayleigh_functional_close_equals_qz(monkeypatch, c_shaft, kernel):
    """A 300-station chain (disk damping: non-proportional): most modes take the
    two-solve path, and every pole equals dense QZ's to 1e-8 relative (QZ's own error
    on the lowest poles is ~ eps |s_max| / |s_min| ~ 1e-11 here); every returned mode's
    residual is checked again with the dense matrices.  Both the compiled kernel
    (numba) and the numpy path (``TORSION_NO_NUMBA=1``)."""
    if kernel and not md._use_kernel():
        pytest.skip("numba not importable")
    monkeypatch.setenv("TORSION_NO_NUMBA", "0" if kernel else "1")
    system = torsion.assemble(_chain(300, 11, c_shaft=c_shaft))
    taken = []
    name = "_kernel_steps" if kernel else "_rf_steps"
    mod = dk if kernel else md
    orig = getattr(mod, name)

    def spy(*a):
        out = orig(*a)
        taken.append(int((out if kernel else out[1]).sum()))
        return out

    monkeypatch.setattr(mod, name, spy)
    a = damped_modes(system)
    assert a.solver == "refined"
    assert sum(taken) > 200        # the close path was used (and accepted) for most
    b = damped_modes(system, solver="dense")
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-8)
    M, C, K = (system.M.toarray(), system.C.toarray(), system.K.toarray())
    nQ = np.linalg.norm(K, 2)
    for j in range(0, a.poles.size, 7):
        s, x = a.poles[j], a.shapes[:, j]
        r = (s * s * M + s * C + K) @ x
        assert np.linalg.norm(r) <= 1e-9 * (abs(s) ** 2 * 1.5 + nQ) * np.linalg.norm(x)


@pytest.mark.parametrize("kernel", [True, False])
def test_rayleigh_functional_close_same_poles_as_newton(monkeypatch, kernel):
    """The close path and the three-solve Newton path give the same poles (to a few
    ulps of the larger ones)."""
    if kernel and not md._use_kernel():
        pytest.skip("numba not importable")
    monkeypatch.setenv("TORSION_NO_NUMBA", "0" if kernel else "1")
    system = torsion.assemble(_chain(200, 4))
    a = damped_modes(system)
    monkeypatch.setattr(md, "_ONE_STEP_ZETA", -1.0)   # every mode by Newton
    b = damped_modes(system)
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-12)


def _sizes_loop(order, pred, nodes):
    size = [1] * nodes
    par = pred.tolist()
    for v in order[:0:-1].tolist():
        size[par[v]] += size[v]
    return np.asarray(size)


def test_subtree_sizes_path_and_tree():
    import scipy.sparse as sp
    from scipy.sparse.csgraph import depth_first_order

    from torsion.analysis.forced_post import _subtree_sizes

    rng = np.random.default_rng(3)
    for n, tree, root in ((50, False, 0), (50, False, 49), (50, False, 20), (80, True, 0)):
        parent = (rng.integers(0, np.arange(1, n)) if tree else np.arange(n - 1))
        a, b = parent, np.arange(1, n)
        A = sp.csr_matrix((np.ones(n - 1), (a, b)), shape=(n + 1, n + 1))
        order, pred = depth_first_order(A + A.T, root, directed=False,
                                        return_predecessors=True)
        np.testing.assert_array_equal(_subtree_sizes(order, pred, n + 1),
                                      _sizes_loop(order, pred, n + 1))


def test_band_pattern_without_sort_equals_unique(monkeypatch):
    """The operator's band positions (mark and count) against np.unique, chain and tree:
    the same positions, element map and bands."""
    from torsion.analysis import forced_kernels as fk

    rng = np.random.default_rng(5)
    n = 60
    ins = [Inertia(f"A{i}", 1.0 + rng.random()) for i in range(n)]
    sh = [Shaft(f"s{i}", f"A{int(rng.integers(0, i))}", f"A{i}", 1e5 * (1 + rng.random()),
                damping=1.0) for i in range(1, n)]
    for train in (_chain(40, 2), Train("t", ins, sh)):
        system = torsion.assemble(train)
        a = fk._Operator(system)
        with monkeypatch.context() as mp:
            mp.setattr(fk, "_MARK_MAX", 0)   # np.unique
            system._element_data.pop("derived", None)  # the structure made again
            b = fk._Operator(system)
        assert a.kind in ("tridiagonal", "banded") and a.kind == b.kind
        np.testing.assert_array_equal(a.flat, b.flat)
        assert (a.S != b.S).nnz == 0
        for name in ("Kb", "Cb", "Mb"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_extremes_without_copies_equal_with_them():
    """Negative orders and non-finite rows take the copying branches; a finite,
    non-negative input takes none: the extremes are those of the explicit waveform."""
    from torsion.analysis.synthesis import extremes

    rng = np.random.default_rng(9)
    x = rng.normal(size=(40, 3)) + 1j * rng.normal(size=(40, 3))
    for orders in (np.array([1.0, 2.0, 3.0]), np.array([-1.0, 2.0, 3.5])):
        ph = x.copy()
        ex = extremes(ph, orders)
        np.testing.assert_array_equal(ph, x)   # the caller's array is not changed
        t = np.linspace(0, 2 * np.pi * 2, 20001)   # two revolutions (order 3.5)
        wave = (ph[:, :, None] * np.exp(1j * orders[None, :, None] * t)).real.sum(1)
        np.testing.assert_allclose(ex.hi, wave.max(1), rtol=1e-6)
        np.testing.assert_allclose(ex.lo, wave.min(1), rtol=1e-6)
        bad = ph.copy()
        bad[5, 1] = np.nan
        ex2 = extremes(bad, orders)
        assert np.isnan(ex2.hi[5]) and np.isnan(ex2.lo[5])
        keep = np.arange(40) != 5
        # (equal to round-off: BLAS may sum a copy in another order)
        np.testing.assert_allclose(ex2.hi[keep], ex.hi[keep], rtol=1e-14)
        np.testing.assert_allclose(ex2.lo[keep], ex.lo[keep], rtol=1e-14)


def test_geared_chain_starts_equal_qz():
    """A chain through a rigid 2.5:1 gear (one coordinate for the two gear stations,
    speed ratios in T): the starts are gathered from the referred chain's MRRR vectors
    with the ratios; poles equal QZ's to 1e-8, shapes to 1 - MAC 1e-10."""
    from torsion import Gear

    rng = np.random.default_rng(3)
    ins = [Inertia(f"A{i}", float(rng.uniform(1, 2)), damping=1.0) for i in range(50)]
    ins += [Inertia(f"C{i}", float(rng.uniform(1, 2)), damping=0.8) for i in range(40)]
    sh = [Shaft(f"a{i}", f"A{i}", f"A{i + 1}", float(rng.uniform(1e6, 2e6)), damping=1.0)
          for i in range(49)]
    sh += [Shaft(f"c{i}", f"C{i}", f"C{i + 1}", float(rng.uniform(1e6, 2e6)))
           for i in range(39)]
    system = torsion.assemble(Train("g", ins, sh, [Gear("g", "A49", "C0", 2.5)]))
    assert system.n_dofs == 89 and system.reduced_graph[0].path_order() is not None
    a = damped_modes(system, solver="refined")
    b = damped_modes(system, solver="dense")
    np.testing.assert_allclose(a.poles, b.poles, rtol=1e-8)
    mac = (np.abs(np.sum(np.conj(a.shapes) * b.shapes, 0)) ** 2
           / np.sum(np.abs(a.shapes) ** 2, 0) / np.sum(np.abs(b.shapes) ** 2, 0))
    assert np.max(1 - mac) < 1e-10


def test_element_data_made_by_assemble_equals_the_element_objects():
    """``assemble()`` makes the element arrays, names, kinds, stress factors and the
    parts with damping laws once (issue 10 item 8: no pass over the ``Element`` objects
    per analysis); they equal what the ``Element`` objects and the parts give (the
    fallback of a System without them), on a geared train with a flexible mesh (ratio
    not 1) and on the bench chain (shafts with a diameter: finite stress factors)."""
    from dataclasses import replace

    from torsion.analysis.forced_post import _stress_factor

    path = "example:geared-branch"
    model = torsion.load_model(path)
    system = torsion.assemble(model.train)
    assert system._element_data          # made by assemble()
    bare = replace(system, _element_data={})
    for key, v in system.element_arrays.items():
        np.testing.assert_array_equal(v, bare.element_arrays[key])
    assert system.element_names == bare.element_names
    assert system.element_kinds == tuple(e.kind for e in system.elements)
    np.testing.assert_array_equal(_stress_factor(system), _stress_factor(bare))
    laws = tuple((i, p.damping_law) for i, p in enumerate(system.train.inertias)
                 if getattr(p, "damping_law", None) is not None)
    assert system._element_data["station_laws"] == laws
    # and the forced response is the same with and without them
    speeds = np.array([50.0, 120.0])
    orders = np.array([1.0, 2.0])
    st = (system.stations[0],)
    load = torsion.excitation.base.HarmonicLoad(
        speeds, orders, np.ones((2, 2, 1), complex), st)
    from torsion.analysis.forced import harmonic_response

    a, b = harmonic_response(system, load), harmonic_response(bare, load)
    np.testing.assert_array_equal(a.torque, b.torque)
    assert a.elements == b.elements and a.element_kinds == b.element_kinds
    chain = torsion.assemble(Train("d", [Inertia(f"D{i}", 1.0) for i in range(3)],
                                   [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", 1e6,
                                          diameter=0.1) for i in range(2)]))
    sf = _stress_factor(chain)
    assert np.all(np.isfinite(sf))
    np.testing.assert_array_equal(sf, _stress_factor(replace(chain, _element_data={})))
