"""The undamped eigensolvers of :mod:`torsion.analysis.modal` on the referred spring
graph: bisection on the Golub-Kahan matrix of a chain (with MRRR for the upper part of
many modes), SVD of the factor ``G``, shift-invert Lanczos for large trees.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ..assembly.modal_basis import all_modes  # noqa: F401  (re-exported)
from ..errors import AnalysisError

_DENSE_LIMIT = 2500  # coordinates up to which the dense SVD is used (and damped modes)

_TINY = 2.0 * np.finfo(float).tiny  # LAPACK's abstol for the highest relative accuracy
_HYBRID_MIN = 64  # from this many chain modes on, MRRR + bisection of the lowest ones


def _solve(graph, count: int, n_rb: int, solver: str):
    """Lowest ``count`` elastic frequencies (rad/s) and mass-scaled shapes ``u``.

    Returns ``(omega, u, solver)`` with ``u`` of shape (n_nodes, count) in referred
    angles (any scaling).
    """
    n = graph.n_nodes
    sq = np.sqrt(graph.mass)
    n_el = n - n_rb
    path = None
    if solver in ("auto", "tridiagonal"):
        path = graph.path_order()
        if solver == "tridiagonal" and path is None:
            raise AnalysisError("solver 'tridiagonal' needs a plain chain (every station "
                                "joined to at most two others, fixed ends only at the "
                                "ends); use solver 'dense' or 'sparse'")
    if solver == "auto":
        if path is not None and n > 2:
            solver = "tridiagonal"
        elif n <= _DENSE_LIMIT or count > n // 2:
            solver = "dense"
        else:
            solver = "sparse"
    if solver == "tridiagonal":
        omega, w = _golub_kahan(graph, path, count, n_el)
    elif solver == "dense":
        G = graph.factor().toarray()
        _, sig, vt = sla.svd(G, full_matrices=False, lapack_driver="gesdd")
        # Elastic modes are the n_el largest singular values (the rest are rigid-body
        # zeros); take the lowest `count` of those, rising.
        sel = np.arange(n_el - 1, n_el - 1 - count, -1)
        omega, w = sig[sel], vt[sel].T
    elif solver == "sparse":
        from scipy.sparse.linalg import eigsh

        G = graph.factor()
        A = (G.T @ G).tocsc()
        want = count + n_rb
        if want >= n:
            raise AnalysisError(f"solver 'sparse' finds fewer than all {n_el} modes; ask "
                                f"for fewer (count < {n - n_rb}) or use solver 'dense'")
        scale = float(np.max(np.abs(A.diagonal())))
        sigma = -1e-9 * scale
        lam, w = eigsh(A, k=want, sigma=sigma, which="LM")
        order = np.argsort(lam)[n_rb:want]
        w = w[:, order]
        # Rayleigh quotient in factored form, ||G w||^2 / ||w||^2: no cancellation.
        omega = np.linalg.norm(G @ w, axis=0) / np.linalg.norm(w, axis=0)
        s = np.argsort(omega)
        omega, w = omega[s], w[:, s]
    else:
        raise ValueError(f"unknown solver {solver!r}; use auto, tridiagonal, dense or sparse")
    return omega, w / sq[:, None], solver


def _golub_kahan(graph, path, count: int, n_el: int, hybrid: bool = True):
    """Lowest singular values of the bidiagonal factor of a chain, by bisection.

    The chain's factor ``G`` (edges x nodes) is bidiagonal in chain order.  The
    Golub-Kahan matrix ``[[0, G^T], [G, 0]]``, ordered node, edge, node, ..., is
    tridiagonal with a zero diagonal and eigenvalues ``+-sigma``; bisection on it
    (LAPACK ``stebz`` with ``abstol`` at the underflow threshold) gives every singular
    value to high *relative* accuracy whatever the spread of stiffnesses (Demmel and
    Kahan 1990).  Eigenvectors by inverse iteration (``stein``).  For many modes
    (``count >= max(_HYBRID_MIN, n_el / 4)``) the upper part of the spectrum comes from MRRR on the
    formed matrix instead (see the comment in the code); ``hybrid=False`` forces
    bisection throughout.
    """
    order, w_in, g0, g1 = path
    m = graph.mass[order]
    n = len(order)
    off = []
    if g0 > 0:
        off.append(np.sqrt(g0 / m[:1]))
    inner = np.empty(2 * (n - 1))
    inner[0::2] = np.sqrt(w_in / m[:-1])
    inner[1::2] = -np.sqrt(w_in / m[1:])   # G[e, k+1] = -sqrt(w / m_k+1)
    off.append(inner)
    if g1 > 0:
        off.append(np.sqrt(g1 / m[-1:]))
    e = np.concatenate(off)
    size = e.size + 1
    lo = size - n_el           # index of the smallest positive eigenvalue
    start = 1 if g0 > 0 else 0  # position of the first node in the interleaving
    w = np.empty((graph.n_nodes, count))
    if hybrid and count >= max(_HYBRID_MIN, n_el // 4):
        # Many modes: bisection costs O(n) per mode, so O(n^2) for all of them.  The
        # MRRR solver (LAPACK stemr) on the formed matrix A = M^-1/2 K M^-1/2 takes
        # O(n^2) in all but with a tiny constant; its eigenvalues have an absolute
        # error ~ eps * lambda_max, so they are kept only where lambda >= 1e-3 *
        # lambda_max (relative error <= ~1e-13 in omega) and the lower modes are
        # recomputed by bisection on the Golub-Kahan matrix, as for a few modes.
        d = np.zeros(n)
        d[:-1] += w_in / m[:-1]
        d[1:] += w_in / m[1:]
        d[0] += g0 / m[0]
        d[-1] += g1 / m[-1]
        offd = -w_in / np.sqrt(m[:-1] * m[1:])
        first = n - n_el
        lam_a, vec_a = sla.eigh_tridiagonal(d, offd)  # all of them: fastest in MRRR
        lam_a = np.maximum(lam_a[first:first + count], 0.0)
        vec_a = vec_a[:, first:first + count]
        bound = np.max(np.abs(d)) + 2.0 * (np.max(np.abs(offd)) if offd.size else 0.0)
        low = int(np.searchsorted(lam_a, 1e-3 * bound))
        omega = np.sqrt(lam_a)
        rows = slice(None) if np.array_equal(order, np.arange(n)) else order
        if low:
            lam_b, vec_b = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                                select_range=(lo, lo + low - 1), tol=_TINY)
            omega = np.concatenate([lam_b, omega[low:]])
            w[rows, :low] = vec_b[start::2][:n]
        w[rows, low:] = vec_a[:, low:]  # (in place: no n x count concatenation)
        return omega, w
    lam, vec = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                    select_range=(lo, lo + count - 1), tol=_TINY)
    w[order] = vec[start::2][:n]
    return lam, w


