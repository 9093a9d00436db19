"""The damped (complex) mode solvers of :func:`torsion.analysis.modal.damped_modes`:
Newton refinement of the poles of ``(s^2 M + s C + K) x = 0`` from the undamped modes
(batched tridiagonal or banded complex solves), and the dense first-order pencil (QZ)
as the fallback and the reference.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..assembly.system import System
from .damped_pencil import _Fallback, _Pencil  # noqa: F401  (re-exported)
from .modal_result import DampedModes
from .modal_undamped import _solve

_REFINE_ZETA = 0.9    # estimated damping ratio above which the dense solver is used
_REFINE_MIN = 60      # up to this many coordinates "auto" uses QZ
_COUPLED = 0.05       # modal damping coupling that makes neighbours a cluster
_HEAVY = 0.2          # the modes up to the last one damped more start projected
_CLUSTER_MAX = 400    # largest cluster projected (beyond it: the dense solver)
_REFINE_TOL = 1e-13   # relative Newton step at which a pole counts as converged
_REFINE_ITER = 40
_RESIDUAL = 1e-10     # relative residual accepted for a returned mode


def _refined_unsuitable(system: System, laws) -> str | None:
    if system.n_dofs < 2:
        return "fewer than two coordinates"
    if np.any(system.M.diagonal() <= 0):
        return "massless coordinates"
    if laws.modal is not None:
        return "modal damping (a full damping matrix)"
    return None


def _refined_modes(system: System, laws) -> DampedModes:
    """Every complex mode by Newton iteration from the undamped modes (banded solves)."""
    graph, ratio = system.graph
    reduced, keep, E_u = system.reduced_graph
    n_rb = system.rigid_body_count
    n_el = reduced.n_nodes - n_rb
    if n_el < 1:
        raise _Fallback("no elastic mode")
    omega, v = _starts(reduced, n_el, n_rb)
    q0 = ratio[:, None] * (E_u @ v)                    # (n_dofs, n_el)
    P = _Pencil(system, laws)
    x0 = np.ascontiguousarray(q0[P.perm].T)            # (n_el, n)
    m = P.m
    k, c = P.coefficients(omega)
    if c is None:   # constant C: C x of every mode by one sparse product
        Cx = np.asarray(P.Cp @ x0.T).T

        def coupling(j):
            return np.einsum("ri,ri->r", x0[:-j], Cx[j:])
        num = np.einsum("ri,ri->r", x0, Cx)
    else:           # the laws at each mode's frequency
        tw = (P.BTp @ x0.T).T

        def coupling(j):
            return (np.einsum("re,re,re->r", c[:-j], tw[:-j], tw[j:])
                    + (P.cq * x0[:-j] * x0[j:]).sum(axis=1))
        num = np.einsum("re,re->r", c, tw * tw) + (P.cq * x0 * x0).sum(axis=1)
    den = 2 * omega * ((x0 * x0) @ m)
    zeta = num / den
    if np.any(zeta > _REFINE_ZETA):
        raise _Fallback(f"strongly damped (estimated zeta up to {zeta.max():.2g})")
    s0 = omega * (-zeta + 1j * np.sqrt(np.maximum(1 - zeta**2, 0.0)))
    x0 = x0.astype(complex)
    del q0
    # Modes that non-proportional damping couples strongly -- neighbours whose modal
    # damping coupling |s C_rs| is not small against |w_r^2 - w_s^2|, and the lowest,
    # heavily damped modes -- could run from one undamped start to a neighbour's pole:
    # they start from the Ritz pairs of the problem projected on their group and two
    # neighbours each side (QZ, 2m x 2m).
    flag = np.zeros(n_el, bool)
    for j in (1, 2):
        if n_el > j:
            crs = coupling(j)
            gamma = np.abs(crs) * omega[j:] / np.abs(omega[j:]**2 - omega[:-j]**2)
            hit = ~(gamma < _COUPLED)
            for i in range(j + 1):
                flag[i:n_el - j + i] |= hit
    heavy = np.flatnonzero(zeta > _HEAVY)
    if heavy.size:
        flag[:heavy.max() + 1] = True
    edges = np.flatnonzero(np.diff(np.r_[0, flag.astype(int), 0]))
    for a, b in zip(edges[0::2], edges[1::2], strict=True):   # modes a..b-1
        if b - a > _CLUSTER_MAX:
            raise _Fallback(f"{b - a} modes coupled by the damping")
        lo, hi = max(0, a - 2), min(n_el, b + 2)
        ritz_s, ritz_x = _ritz_starts(P, omega[lo:hi], x0[lo:hi].real)
        s0[a:b], x0[a:b] = ritz_s[a - lo:b - lo], ritz_x[a - lo:b - lo]
    chunk = max(1, (1 << 17) // P.n)
    poles = np.empty(n_el, complex)
    X = np.empty((n_el, P.n), complex)
    for a in range(0, n_el, chunk):
        sl = slice(a, min(n_el, a + chunk))
        poles[sl], X[sl] = _newton(P, s0[sl], x0[sl])
    real = np.zeros(0)
    if n_rb:
        real = _rigid_poles(P, system, P.n, n_rb, float(np.median(omega)))
    # completeness: n_el distinct poles with Im s > 0 are all of them (the 2n eigenvalues
    # of a real quadratic pencil come in conjugate pairs, n_rb of them at s = 0)
    if np.any(poles.imag <= 0):
        raise _Fallback("a mode converged to a real pole (overdamped)")
    o = np.argsort(np.abs(poles))
    ps = poles[o]
    gap = np.abs(np.diff(ps))
    if np.any(gap <= 1e-8 * np.abs(ps[1:])):
        raise _Fallback("two modes converged to the same pole")
    T = system.T
    ident = (T.shape[0] == T.shape[1] == T.nnz and np.all(T.data == 1.0)
             and np.array_equal(T.indices, np.arange(T.shape[0])))
    if ident:  # scale the rows (contiguous), then one transpose into station order
        Xo = X[o] if np.array_equal(P.perm, np.arange(P.n)) else X[o][:, P.pos]
        ref = system.station_index(system.train.reference_station)
        mag2 = np.square(Xo.real)
        mag2 += np.square(Xo.imag)
        big = np.argmax(mag2, axis=1)
        rows = np.arange(n_el)
        use_ref = mag2[:, ref] > 1e-4 * mag2[rows, big]
        piv = np.where(use_ref, Xo[:, ref], Xo[rows, big])
        del mag2
        Xo /= piv[:, None]   # Xo is a fresh copy: scaled in place
        shapes = Xo.T
    else:
        q = np.empty((P.n, n_el), complex)
        q[P.perm] = X[o].T
        shapes = _scale_shapes(system, T @ q)
    return DampedModes(poles=ps, shapes=shapes, real_poles=real,
                       stations=system.stations, solver="refined")


def _starts(graph, n_el: int, n_rb: int):
    """Undamped modes as starting points (mass-scaled shapes ``u``).

    A chain takes MRRR on its formed tridiagonal ``M^-1/2 K M^-1/2`` (LAPACK ``stemr``,
    absolute accuracy ~ eps lambda_max: enough for a start, Newton gives the accuracy);
    other graphs the undamped solver.
    """
    path = graph.path_order()
    if path is None or graph.n_nodes <= 2:
        omega, v, _ = _solve(graph, n_el, n_rb, "auto")
        return omega, v
    order, w_in, g0, g1 = path
    m = graph.mass[order]
    n = len(order)
    d = np.zeros(n)
    d[:-1] += w_in / m[:-1]
    d[1:] += w_in / m[1:]
    d[0] += g0 / m[0]
    d[-1] += g1 / m[-1]
    offd = -w_in / np.sqrt(m[:-1] * m[1:])
    lam, vec = sla.eigh_tridiagonal(d, offd)
    first = n - n_el
    u = np.empty((graph.n_nodes, n_el))
    u[order] = vec[:, first:] / np.sqrt(m)[:, None]
    return np.sqrt(np.maximum(lam[first:], 0.0)), u


def _ritz_starts(P: _Pencil, omega: np.ndarray, V: np.ndarray):
    """Ritz values and vectors of the quadratic problem on the span of modes ``V``.

    ``V`` (m, n): undamped shapes (rows).  The laws are taken at each mode's own
    frequency, symmetrised (only a start: Newton makes it consistent).  Returns the m
    oscillatory Ritz pairs of lowest ``|s|``.
    """
    m = V.shape[0]
    k, c = P.coefficients(omega)
    if c is None:
        c = np.broadcast_to(P.laws.c0, (m, P.laws.c0.size))
    tw = (P.BTp @ V.T)                        # (ne, m)
    cm = np.sqrt(c.T[:, :, None] * c.T[:, None, :].clip(min=0))  # (ne, m, m) geometric
    Cm = np.einsum("ea,eab,eb->ab", tw, cm, tw) + (V * P.cq) @ V.T
    Km = np.diag(omega**2 * np.einsum("ai,i,ai->a", V, P.m, V))
    Mm = (V * P.m) @ V.T
    Z, I = np.zeros((m, m)), np.eye(m)
    s, X = sla.eig(np.block([[Z, I], [-Km, -Cm]]), np.block([[I, Z], [Z, Mm]]))
    osc = np.flatnonzero(np.isfinite(s) & (s.imag > 0))
    if osc.size < m:
        raise _Fallback("the projected problem has overdamped modes")
    osc = osc[np.argsort(np.abs(s[osc]))][:m]
    return s[osc], (X[:m, osc].T @ V)


def _newton(P: _Pencil, s: np.ndarray, x: np.ndarray, w_fixed: float | None = None):
    """Nonlinear inverse iteration (Newton on ``Q(s) x = 0``, ``u x = 1``), batched.

    ``y = Q(s)^-1 Q'(s) x``, ``s <- s - x^H x / x^H y``, ``x <- y / ||y||``: quadratic
    convergence to the pole nearest the start.  The laws are re-evaluated at ``|s|``
    every step, so the limit is consistent with them (or at ``w_fixed`` if given).
    Converged rows leave the batch.
    """
    s = np.asarray(s, complex).copy()
    x = np.asarray(x, complex).copy()
    x /= np.linalg.norm(x, axis=1)[:, None]   # ||x|| = 1 throughout: x^H x = 1
    done = np.zeros(s.size, bool)
    act = np.arange(s.size)
    prev = np.zeros(s.size)
    kmax, cmax = P.max_coefficients(None, None)
    mmax = float(np.max(P.m))
    cmax = max(cmax, float(np.max(P.cq, initial=0.0)))

    def floor(sv):
        # round-off floor of a pole: eps ||Q(s)|| / ||Q'(s)|| (a low pole of a stiff
        # train cannot be resolved below it)
        a = np.abs(sv)
        return 64 * np.finfo(float).eps * (4 * kmax + a * cmax + a * a * mmax) / (
            2 * a * mmax + cmax)

    for _ in range(_REFINE_ITER):
        full = act.size == s.size   # the whole batch: views, not fancy-index copies
        sa, xa = (s, x) if full else (s[act], x[act])
        k, c = P.coefficients(np.abs(sa) if w_fixed is None else np.full(act.size, w_fixed))
        y = P.solve(P.entries(sa, k, c), P.apply_dq(sa, c, xa))
        uy = np.vecdot(xa, y)   # x^H y (u = x^H of the current iterate), no copy
        uy = np.where(uy == 0, 1.0, uy)
        step = 1.0 / uy
        y *= (1.0 / np.sqrt(np.vecdot(y, y).real))[:, None]
        if full:
            s = sa - step
            x = y
        else:
            s[act] = sa - step
            x[act] = y
        a_new = np.abs(s[act])
        h = np.abs(step)
        # in the quadratic regime the error left after this step is ~ h^3 / h_prev^2
        # (e_k+1 = C e_k^2 with C = h / h_prev^2): accept when that is below the tolerance
        pa = prev[act]
        pred = np.full(h.shape, np.inf)
        np.divide(h**3, pa * pa, out=pred, where=pa * pa > 0)
        small = ((h <= np.maximum(_REFINE_TOL * a_new, floor(s[act])))
                 | ((pred <= 0.01 * _REFINE_TOL * a_new) & (h <= 1e-6 * a_new)))
        prev[act] = h
        done[act[small]] = True
        act = act[~small]
        if not act.size:
            break
    # round-off may keep the last steps just above the tolerance: the residual decides
    if act.size:
        done[act[np.abs(step[~small]) <= 1e-10 * np.abs(s[act])]] = True
    k, c = P.coefficients(np.abs(s) if w_fixed is None else np.full(s.size, w_fixed))
    r = P.apply_q(s, k, c, x)
    kmax, cmax = P.max_coefficients(k, c)
    a = np.abs(s)
    scale = a**2 * np.max(P.m) + a * (4 * cmax + np.max(P.cq, initial=0.0)) + 4 * kmax
    res = np.sqrt(np.vecdot(r, r).real) / (scale * np.sqrt(np.vecdot(x, x).real))
    if not np.all(done) or np.any(~np.isfinite(res)) or np.any(res > _RESIDUAL):
        raise _Fallback(f"a mode did not converge (relative residual {np.nanmax(res):.1e})")
    return s, x


def _rigid_poles(P: _Pencil, system: System, n: int, n_rb: int,
                 w_ref: float) -> np.ndarray:
    """Real poles of the rigid-body modes: ``0`` each, and the decay pole if damped."""
    from scipy.sparse.csgraph import connected_components

    # rigid-body shapes: the speed ratios over each stiffness-connected group that no
    # spring ties to ground (every twist is then zero)
    _, ratio = system.graph
    K = system.K.tocsr()
    ncomp, label = connected_components(abs(K) + sp.eye(n), directed=False)
    phis = []
    for g in range(ncomp):
        z = np.where(label == g, ratio, 0.0)
        z = z / np.linalg.norm(z)
        if np.linalg.norm(K @ z) <= 1e-9 * abs(K).max():
            phis.append(z)
    if len(phis) != n_rb:
        raise _Fallback("rigid-body modes not found")
    Phi = np.array(phis)[:, P.perm]
    c0 = np.einsum("ri,ri->r", Phi, P.apply_dq(np.zeros(n_rb, complex),
                                               P.coefficients(np.ones(n_rb))[1], Phi).real)

    mm = (P.m * Phi * Phi).sum(axis=1)
    s0 = -c0 / mm
    out = [0.0] * n_rb
    damped = np.abs(s0) > 0
    if np.any(damped):
        # a decay has no frequency: the laws at the median undamped frequency, as QZ
        s, _ = _newton(P, s0[damped].astype(complex), Phi[damped].astype(complex),
                       w_fixed=w_ref)
        if (np.any(np.abs(s.imag) > 1e-9 * np.abs(s))
                or np.any(np.abs(s) < 1e-3 * np.abs(s0[damped]))):
            raise _Fallback("rigid-body decay pole not real")
        out += list(s.real)
    return np.sort(np.asarray(out, float))


def _scale_shapes(system: System, theta: np.ndarray) -> np.ndarray:
    ref = system.station_index(system.train.reference_station)
    mag = np.abs(theta)
    big = mag.max(axis=0)
    at_ref = theta[ref]
    peak = theta[np.argmax(mag, axis=0), np.arange(theta.shape[1])]
    return theta / np.where(np.abs(at_ref) > 0.01 * big, at_ref, peak)


def _dense_modes(system: System, laws) -> DampedModes:
    """QZ on the first-order pencil; frequency-dependent laws by per-mode iteration."""
    n = system.n_dofs
    M = system.M.toarray()
    Tq = system.T
    BT = (system.B @ Tq).toarray()
    c_st = np.diag((Tq.T @ sp.diags(laws.c_station) @ Tq).toarray()).copy()
    Cm = (system.C.toarray() - (BT.T * system.element_damping) @ BT
          - np.diag((Tq.T @ sp.diags(system.station_damping) @ Tq).diagonal())
          if laws.modal is not None else None)

    def matrices(w):
        k, d = laws.element(np.array([w]))
        K = (BT.T * k[0]) @ BT
        C = (BT.T * (d[0] / w)) @ BT + np.diag(c_st)
        if Cm is not None:
            C = C + Cm
        return K, C

    if laws.frequency_dependent:
        from ..assembly.modal_basis import all_modes

        _, om, nrb = all_modes(system)          # the undamped frequencies, rad/s
        w_ref = float(np.median(om[nrb:])) if om.size > nrb else 1.0
        K, C = matrices(w_ref)
    else:
        K, C = system.K.toarray(), system.C.toarray()
    Z = np.zeros((n, n))
    I = np.eye(n)
    A = np.block([[Z, I], [-K, -C]])
    B = np.block([[I, Z], [Z, M]])
    s, X = sla.eig(A, B)
    finite = np.isfinite(s)
    s, X = s[finite], X[:, finite]
    scale = np.max(np.abs(s)) if s.size else 1.0
    tol = 1e-9 * scale
    osc = s.imag > tol
    real = np.abs(s.imag) <= tol
    order = np.argsort(np.abs(s[osc]))
    poles = s[osc][order]
    q = X[:n, osc][:, order]
    if laws.frequency_dependent and poles.size:
        # each oscillatory pole iterated to consistency with the laws at |s|
        for j in range(poles.size):
            sj, xj = poles[j], q[:, j]
            for _ in range(_REFINE_ITER):
                K, C = matrices(abs(sj))
                Q = sj * sj * M + sj * C + K
                try:
                    y = np.linalg.solve(Q, (2 * sj * M + C) @ xj)
                except np.linalg.LinAlgError:   # exactly singular: s is the pole
                    break
                u = q[:, j].conj()
                uy = u @ y
                step = (u @ xj) / uy
                sj, xj = sj - step, y / uy
                if abs(step) <= _REFINE_TOL * abs(sj):
                    break
            poles[j], q[:, j] = sj, xj
        order = np.argsort(np.abs(poles))
        poles, q = poles[order], q[:, order]
    theta = system.T @ q
    return DampedModes(poles=poles, shapes=_scale_shapes(system, theta),
                       real_poles=np.sort(s[real].real), stations=system.stations)
