"""All modes of a long chain: MRRR on the formed matrix plus bisection of the lowest
modes (the fast path) against bisection on the Golub-Kahan matrix throughout (the path
verified against 40-digit mpmath in test_wide_spread.py / test_random_trees.py).

Tolerance: 1e-12 relative on frequencies.  The fast path keeps MRRR eigenvalues only
where lambda >= 1e-3 lambda_max, where their absolute error ~ eps lambda_max is at most
~2e-13 relative in lambda (1e-13 in omega); below that it uses the same bisection as the
reference.  Shapes: 1 - MAC below 1e-10 (well-separated modes).
"""

import numpy as np
import pytest

import torsion
from torsion.analysis import modal_undamped


def _chain(n, spread, seed):
    rng = np.random.default_rng(seed)
    J = rng.uniform(0.5, 1.5, n)
    k = 1e6 * 10 ** rng.uniform(0.0, np.log10(spread), n - 1) if spread > 1 else \
        rng.uniform(0.5e6, 1.5e6, n - 1)
    ground = rng.random() < 0.5
    inertias = [torsion.Inertia(f"D{i}", float(J[i])) for i in range(n)]
    shafts = [torsion.Shaft(f"S{i}", f"D{i}", f"D{i + 1}", float(k[i])) for i in range(n - 1)]
    if ground:
        shafts.append(torsion.Shaft("fix", "ground", "D0", 2e6))
    return torsion.assemble(torsion.Train("chain", inertias, shafts))


@pytest.mark.parametrize("n, spread, seed", [(800, 1.0, 1), (600, 1e3, 2), (300, 1e9, 3)])
def test_fast_all_modes_equal_bisection(n, spread, seed, monkeypatch):
    system = _chain(n, spread, seed)
    fast = torsion.natural_modes(system, damped=False)
    assert "tridiagonal" in fast.method
    monkeypatch.setattr(modal_undamped, "_HYBRID_MIN", 10**9)  # bisection for every mode
    ref = torsion.natural_modes(system, damped=False)
    assert len(fast) == len(ref) == n - system.rigid_body_count
    np.testing.assert_allclose(fast.omega, ref.omega, rtol=1e-12)
    mac = (np.sum(fast.shapes * ref.shapes, axis=0) ** 2
           / np.sum(fast.shapes**2, axis=0) / np.sum(ref.shapes**2, axis=0))
    assert np.max(1 - mac) < 1e-10
