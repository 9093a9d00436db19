"""The compiled column passes of the mode result (:mod:`torsion.analysis.modal_kernel`)
against the numpy expressions they replace: the scaled shapes and element twists are
bit-identical (the same divisions; at most two terms per twist, whose sum does not
depend on their order), the modal inertias and the modal damping ratios agree to
rounding of their sums (1e-13 relative: sums of ~1,000 positive terms in another
order)."""

from __future__ import annotations

import numpy as np
import pytest

import torsion
from torsion import Gear, Inertia, Shaft, Train, natural_modes
from torsion.analysis import modal_kernel as mk
from torsion.analysis.modal_result import mode_result

pytestmark = pytest.mark.skipif(mk._kernels() is None, reason="numba not importable")


def _chain(n, seed=4):
    rng = np.random.default_rng(seed)
    ins = [Inertia(f"D{i}", float(rng.uniform(0.5, 1.5)), damping=0.5) for i in range(n)]
    sh = [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", float(rng.uniform(5e5, 1.5e6)),
                damping=float(rng.uniform(2, 20))) for i in range(n - 1)]
    return Train(f"c{n}", ins, sh)


def _both(monkeypatch, system, count=None):
    a = natural_modes(system, count, damped=False)
    monkeypatch.setenv("TORSION_NO_NUMBA", "1")
    b = natural_modes(system, count, damped=False)
    monkeypatch.delenv("TORSION_NO_NUMBA")
    return a, b


def _same(a, b):
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.shapes, b.shapes)
    np.testing.assert_array_equal(a.twist, b.twist)
    np.testing.assert_allclose(a.modal_inertia, b.modal_inertia, rtol=1e-13)
    np.testing.assert_allclose(a.damping_ratio, b.damping_ratio, rtol=1e-13)
    assert a.method == b.method
    for j in (0, len(a) // 2, len(a) - 1):
        assert a.nodes[j] == b.nodes[j]


def test_all_modes_of_a_long_chain_compiled_equal_numpy(monkeypatch):
    """1,100 stations, all 1,099 modes (1.2e6 shape numbers, the compiled size lowered to
    2^20 for the test): the hybrid MRRR + bisection vectors, Fortran-ordered."""
    monkeypatch.setattr(mk, "_MIN_SIZE", 1 << 20)
    system = torsion.assemble(_chain(1100))
    a, b = _both(monkeypatch, system)
    assert a.shapes.size >= mk._MIN_SIZE and mk.use_kernel(a.shapes)
    _same(a, b)


def test_geared_grounded_model_compiled_equal_numpy(monkeypatch):
    """Speed ratios (a 2.5:1 mesh with its own stiffness), an element to ground and a
    rigid gear: :func:`mode_result`'s compiled passes (every size let through,
    ``_MIN_SIZE = 0``) equal its numpy path."""
    monkeypatch.setattr(mk, "_MIN_SIZE", 0)
    rng = np.random.default_rng(7)
    ins = [Inertia(f"A{i}", float(rng.uniform(1, 2)), damping=0.3) for i in range(30)]
    ins += [Inertia(f"C{i}", float(rng.uniform(1, 2))) for i in range(20)]
    ins += [Inertia(f"E{i}", float(rng.uniform(1, 2))) for i in range(5)]
    sh = [Shaft(f"a{i}", f"A{i}", f"A{i + 1}", float(rng.uniform(1e6, 2e6)), damping=2.0)
          for i in range(29)]
    sh += [Shaft(f"c{i}", f"C{i}", f"C{i + 1}", float(rng.uniform(1e6, 2e6)))
           for i in range(19)]
    sh += [Shaft(f"e{i}", f"E{i}", f"E{i + 1}", 3e5) for i in range(4)]
    sh += [Shaft("g", "A0", "ground", 1e5, damping=1.0)]
    gears = [Gear("m", "A29", "C0", 2.5, mesh_stiffness=5e6, mesh_damping=3.0),
             Gear("r", "C19", "E0", 0.8)]
    system = torsion.assemble(Train("g", ins, sh, gears))
    b = natural_modes(system, damped=False)
    # the shapes unscaled again (any column scale), Fortran-ordered: mode_result's
    # compiled path, in place, against its numpy path
    theta = np.asfortranarray(b.shapes * np.linspace(-3.0, 2.0, len(b))[None, :]
                              + 0.0)
    fresh = theta.copy(order="F")
    x = mode_result(system, b.omega, theta, method="m", overwrite=True)
    assert x.shapes is theta or np.shares_memory(x.shapes, theta)
    monkeypatch.setenv("TORSION_NO_NUMBA", "1")
    y = mode_result(system, b.omega, fresh, method="m")
    _same(x, y)
    np.testing.assert_allclose(x.shapes, b.shapes, rtol=1e-14, atol=1e-15)


def test_ell_form_and_quadratic_forms():
    """The ELL form pads with exact zeros; ``A @ X`` and ``diag(X^T A X)`` of a random
    sparse matrix with empty rows equal scipy's to rounding."""
    import scipy.sparse as sp

    rng = np.random.default_rng(1)
    A = sp.random(40, 40, density=0.1, random_state=2, format="csr")
    keep = np.ones(40)
    keep[5] = 0.0
    A = (sp.diags(keep) @ (A + A.T)).tocsr()
    A.eliminate_zeros()
    assert np.diff(A.indptr)[5] == 0
    X = np.asfortranarray(rng.standard_normal((40, 7)))
    np.testing.assert_allclose(mk.csr_columns(A, X), A @ X, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(mk.quad_columns(A, X), np.einsum("ij,ij->j", X, A @ X),
                               rtol=1e-13, atol=1e-13)
