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
    w /= sq[:, None]   # in place: every solver above made w afresh
    return omega, w, solver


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
        if np.array_equal(order, np.arange(n)) and graph.n_nodes == n:
            w = vec_a   # the MRRR vectors in chain order: the lowest replaced in place
            rows = slice(None)
        else:
            w = np.empty((graph.n_nodes, count), order="F")
            w[order, low:] = vec_a[:, low:]
            rows = order
        if low:
            lam_b = sla.eigh_tridiagonal(np.zeros(size), e, eigvals_only=True, select="i",
                                         select_range=(lo, lo + low - 1), tol=_TINY)
            nodes_b = _gk_inverse_iteration(e, size, start, n, lam_b, vec_a[:, :low],
                                            omega[low] if low < omega.size else np.inf)
            if nodes_b is None:   # not accepted: inverse iteration with stein
                lam_b, vec_b = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                                    select_range=(lo, lo + low - 1),
                                                    tol=_TINY)
                nodes_b = vec_b[start::2][:n]
            omega = np.concatenate([lam_b, omega[low:]])
            w[rows, :low] = nodes_b
        return omega, w
    lam, vec = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                    select_range=(lo, lo + count - 1), tol=_TINY)
    w = np.empty((graph.n_nodes, count))
    w[order] = vec[start::2][:n]
    return lam, w


_GK_ACCEPT = 1e-8   # residual over the gap (sine of the vector's error angle) accepted


def _gk_inverse_iteration(e, size, start, n, sigma, v_start, sigma_next=np.inf):
    """Eigenvectors of the Golub-Kahan matrix for the singular values ``sigma`` (from
    bisection, full relative accuracy) by two steps of inverse iteration, batched.

    The start of each is the MRRR vector ``v`` of the formed matrix on the nodes and
    ``G v / sigma`` on the edges (the Golub-Kahan eigenvector of ``+sigma``); one
    stacked tridiagonal solve (``dgtsv``) per step for all of them.  LAPACK's ``stein``
    orthogonalises every vector against all earlier ones of its cluster -- for the
    nearly evenly spaced low modes of a long chain, all of them: O(k^2 n) -- where the
    exact shifts make that unnecessary.  Each vector is accepted if its residual over
    the gap to the nearest other eigenvalue (``+-sigma_j``, or ``0``: a bound on the
    sine of its error angle) is below ``_GK_ACCEPT``, and its two neighbours are
    orthogonal to it to that level; otherwise ``None`` (the caller uses ``stein``).
    ``sigma_next``: the next singular value above the last of ``sigma``.  Returns the
    node entries, (n, k).
    """
    from scipy.linalg import lapack

    k = sigma.size
    z = np.zeros((k, size))
    z[:, start::2][:, :n] = v_start.T
    # edge entries: (T x)_edges / sigma, T x = e[p-1] x[p-1] + e[p] x[p+1]
    tx = np.zeros((k, size))
    tx[:, 1:] += e * z[:, :-1]
    tx[:, :-1] += e * z[:, 1:]
    edge = np.ones(size, bool)
    edge[start + 2 * np.arange(n)] = False    # nodes at start, start + 2, ...
    z[:, edge] = tx[:, edge] / sigma[:, None]
    del tx
    sub = np.broadcast_to(e, (k, size - 1)).copy()
    sub = np.concatenate([sub, np.zeros((k, 1))], axis=1).reshape(-1)[:-1]
    for _ in range(2):
        z /= np.linalg.norm(z, axis=1)[:, None]
        d = np.repeat(-sigma, size)
        _, _, _, y, info = lapack.dgtsv(sub.copy(), d, sub.copy(), z.reshape(-1),
                                        overwrite_b=1)
        if info != 0:
            return None
        z = np.asarray(y).reshape(k, size)
        if not np.all(np.isfinite(z)):
            return None
    z /= np.linalg.norm(z, axis=1)[:, None]
    # residual ||T z - sigma z|| against the gap to the nearest other eigenvalue
    r = -sigma[:, None] * z
    r[:, 1:] += e * z[:, :-1]
    r[:, :-1] += e * z[:, 1:]
    res = np.linalg.norm(r, axis=1)
    others = np.concatenate([[0.0], sigma, [sigma_next]])
    gap = np.minimum(np.minimum(sigma - others[:-2], others[2:] - sigma), 2 * sigma)
    if not np.all(res <= _GK_ACCEPT * gap):
        return None
    for j in (1, 2):
        if k > j and np.max(np.abs(np.einsum("ij,ij->i", z[:-j], z[j:]))) > _GK_ACCEPT:
            return None
    nodes = z[:, start::2][:, :n]
    return (nodes / np.linalg.norm(nodes, axis=1)[:, None]).T
