"""The damped (complex) mode solvers of :func:`torsion.analysis.modal.damped_modes`:
Newton refinement of the poles of ``(s^2 M + s C + K) x = 0`` from the undamped modes
(batched tridiagonal or banded complex solves), and the dense first-order pencil (QZ)
as the fallback and the reference.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .._numba import switched_off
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
_ONE_STEP_ZETA = 0.05  # estimated damping ratio up to which one step may be accepted
_ONE_STEP_SAFETY = 100.0  # factor on the a-posteriori pole error estimate
_CHUNK = 1 << 15       # unknowns of one batched solve (its arrays stay in cache)
_ONE_STEP_ITER = 3    # closing steps (after the first) before a mode goes to Newton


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
    omega, uT = _starts(reduced, n_el, n_rb)
    P = _Pencil(system, laws)
    x0 = _start_rows(P, ratio, E_u, uT)                # (n_el, n), P's order, real
    del uT
    m = P.m
    k, c = P.coefficients(omega)
    chain = c is None and P.bw == 1
    if chain:       # constant C of a chain: C x of every mode by its diagonals
        Cx = P._tri_mul(*P.tri["C"], x0) if P.c_off else x0 * P.tri["C"][0]
    elif c is None:   # constant C: C x of every mode by one sparse product
        Cx = np.asarray(P.Cp @ x0.T).T
    if c is None:
        def coupling(j):
            return np.vecdot(x0[:-j], Cx[j:])
        num = np.vecdot(x0, Cx)
    else:           # the laws at each mode's frequency
        tw = (P.BTp @ x0.T).T

        def coupling(j):
            return (np.einsum("re,re,re->r", c[:-j], tw[:-j], tw[j:])
                    + (P.cq * x0[:-j] * x0[j:]).sum(axis=1))
        num = np.einsum("re,re->r", c, tw * tw) + (P.cq * x0 * x0).sum(axis=1)
    den = 2 * omega * np.vecdot(x0, x0 * m)
    zeta = num / den
    if np.any(zeta > _REFINE_ZETA):
        raise _Fallback(f"strongly damped (estimated zeta up to {zeta.max():.2g})")
    s0 = omega * (-zeta + 1j * np.sqrt(np.maximum(1 - zeta**2, 0.0)))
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
    ritz = {}
    for a, b in zip(edges[0::2], edges[1::2], strict=True):   # modes a..b-1
        if b - a > _CLUSTER_MAX:
            raise _Fallback(f"{b - a} modes coupled by the damping")
        lo, hi = max(0, a - 2), min(n_el, b + 2)
        ritz_s, ritz_x = _ritz_starts(P, omega[lo:hi], x0[lo:hi])
        s0[a:b] = ritz_s[a - lo:b - lo]
        ritz[(a, b)] = ritz_x[a - lo:b - lo]
    real = np.zeros(0)
    if n_rb:
        real = _rigid_poles(P, system, P.n, n_rb, float(np.median(omega)))
    chunk = max(1, _CHUNK // P.n)
    poles = np.empty(n_el, complex)
    X = np.empty((n_el, P.n), complex)
    # One step where it is enough: a chain with constant laws, modes neither coupled
    # nor heavily damped (the a-posteriori estimate assumes light damping); the rest,
    # and any mode the estimate does not accept, by the Newton iteration.
    newton = np.ones(n_el, bool)
    if chain:
        one = ~flag & (zeta <= _ONE_STEP_ZETA)
        near = _neighbour_poles(s0, real)
    T = system.T
    ident = (T.shape[0] == T.shape[1] == T.nnz and np.all(T.data == 1.0)
             and np.array_equal(T.indices, np.arange(T.shape[0])))
    ref = system.station_index(system.train.reference_station)
    scaled = np.zeros(n_el, bool)     # rows of X already scaled to the reference
    if chain and _use_kernel():
        from .damped_kernel import _kernel_steps

        scaled = _kernel_steps(P, s0, x0, np.flatnonzero(one), near, poles, X,
                               int(P.pos[ref]) if ident else -1, _REFINE_TOL,
                               _ONE_STEP_SAFETY, _RESIDUAL, _ONE_STEP_ITER)
        newton[scaled] = False
        if not ident:
            scaled[:] = False
    elif chain:
        for a in range(0, n_el, chunk):
            sl = slice(a, min(n_el, a + chunk))
            sel = np.flatnonzero(one[sl]) + a
            if not sel.size:
                continue
            if sel.size == sl.stop - a:      # the whole chunk: views, no copies
                ps, ok = _rf_steps(P, s0[sl], x0[sl], near[0][sl], near[1][sl], X[sl])
            else:
                xs = np.empty((sel.size, P.n), complex)
                ps, ok = _rf_steps(P, s0[sel], x0[sel], near[0][sel], near[1][sel], xs)
                X[sel[ok]] = xs[ok]
            poles[sel[ok]] = ps[ok]
            newton[sel[ok]] = False
    rest = np.flatnonzero(newton)
    for a in range(0, rest.size, chunk):
        sel = rest[a:a + chunk]
        xs = x0[sel].astype(complex)
        for (ra, rb), rx in ritz.items():
            inside = (sel >= ra) & (sel < rb)
            xs[inside] = rx[sel[inside] - ra]
        if chain and _use_kernel():
            from .damped_kernel import _kernel_newton

            poles[sel], X[sel] = _kernel_newton(P, s0[sel], xs, _REFINE_TOL,
                                               _REFINE_ITER, _RESIDUAL)
        else:
            poles[sel], X[sel] = _newton(P, s0[sel], xs)
    # completeness: n_el distinct poles with Im s > 0 are all of them (the 2n eigenvalues
    # of a real quadratic pencil come in conjugate pairs, n_rb of them at s = 0)
    if np.any(poles.imag <= 0):
        raise _Fallback("a mode converged to a real pole (overdamped)")
    o = np.argsort(np.abs(poles))
    ps = poles[o]
    gap = np.abs(np.diff(ps))
    if np.any(gap <= 1e-8 * np.abs(ps[1:])):
        raise _Fallback("two modes converged to the same pole")
    if ident:  # scale the rows (contiguous), then one transpose into station order
        rows = np.arange(n_el)
        same = np.array_equal(o, rows)
        Xo = X if same else X[o]   # X is ours: scaled in place
        if not np.array_equal(P.perm, np.arange(P.n)):
            Xo = Xo[:, P.pos]
        todo = np.flatnonzero(~(scaled if same else scaled[o]))   # the kernel's are
        if todo.size:
            Xt = Xo[todo]
            mag2 = np.square(Xt.real)
            mag2 += np.square(Xt.imag)
            big = np.argmax(mag2, axis=1)
            at = np.arange(todo.size)
            use_ref = mag2[:, ref] > 1e-4 * mag2[at, big]
            piv = np.where(use_ref, Xt[:, ref], Xt[at, big])
            del mag2
            Xo[todo] = Xt / piv[:, None]
        shapes = Xo.T
    else:
        q = np.empty((P.n, n_el), complex)
        q[P.perm] = X[o].T
        shapes = _scale_shapes(system, T @ q)
    return DampedModes(poles=ps, shapes=shapes, real_poles=real,
                       stations=system.stations, solver="refined")


def _starts(graph, n_el: int, n_rb: int):
    """Undamped modes as starting points: ``omega`` and the mass-scaled shapes ``u`` as
    rows, (n_el, n_nodes).

    A chain takes MRRR on its formed tridiagonal ``M^-1/2 K M^-1/2`` (LAPACK ``stemr``,
    absolute accuracy ~ eps lambda_max: enough for a start, Newton gives the accuracy);
    other graphs the undamped solver.
    """
    path = graph.path_order()
    if path is None or graph.n_nodes <= 2:
        omega, v, _ = _solve(graph, n_el, n_rb, "auto")
        return omega, np.ascontiguousarray(v.T)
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
    vt = vec[:, first:].T                       # (n_el, n) rows, chain order
    u = np.empty((n_el, graph.n_nodes))
    if np.array_equal(order, np.arange(n)):
        np.divide(vt, np.sqrt(m), out=u)
    else:
        u[:, order] = vt / np.sqrt(m)
    return np.sqrt(np.maximum(lam[first:], 0.0)), u


def _start_rows(P: _Pencil, ratio: np.ndarray, E_u, uT: np.ndarray) -> np.ndarray:
    """The undamped starts in the pencil's coordinates and order, one mode a row.

    ``q = ratio * (E_u u)`` (referred shapes to coordinates), permuted to ``P.perm``; a
    selection ``E_u`` (one unit entry a row) is a column gather, no sparse product.
    """
    E = E_u.tocsr()
    sel = (E.shape[0] == E.nnz and np.all(E.data == 1.0)
           and np.array_equal(E.indptr, np.arange(E.shape[0] + 1)))
    if not sel:
        q0 = ratio[:, None] * (E @ uT.T)
        return np.ascontiguousarray(q0[P.perm].T)
    cols = E.indices[P.perm]
    scale = ratio[P.perm]
    x = uT if np.array_equal(cols, np.arange(uT.shape[1])) else uT[:, cols]
    if np.all(scale == 1.0):
        return x if x is not uT else uT
    return x * scale


def _neighbour_poles(s0: np.ndarray, real: np.ndarray):
    """For each mode, the pole pairs of the nearest other modes (its two neighbours each
    side, and their conjugates) and of the rigid-body modes (``0`` and the decay pole):
    ``(p1, p2)`` of shape (n_el, k), ``inf`` where there is none."""
    n_el = s0.size
    cols1, cols2 = [], []
    for off in (-2, -1, 1, 2):
        idx = np.arange(n_el) + off
        ok = (idx >= 0) & (idx < n_el)
        p = np.full(n_el, np.inf, complex)
        p[ok] = s0[idx[ok]]
        cols1.append(p)
        cols2.append(np.conj(p))
    rb = np.sort(np.asarray(real, float))
    zeros = rb[np.abs(rb) == 0]
    decays = rb[rb != 0]
    # a rigid-body mode contributes s (s m + c): the pair (0, -c/m); undamped (0, 0)
    for j in range(max(zeros.size, 1) if rb.size else 0):
        cols1.append(np.zeros(n_el, complex))
        cols2.append(np.full(n_el, decays[j] if j < decays.size else 0.0, complex))
    return np.array(cols1).T.copy(), np.array(cols2).T.copy()


def _ritz_starts(P: _Pencil, omega: np.ndarray, V: np.ndarray):
    """Ritz values and vectors of the quadratic problem on the span of modes ``V``.

    ``V`` (m, n): undamped shapes (rows).  The laws are taken at each mode's own
    frequency, symmetrised (only a start: Newton makes it consistent).  Returns the m
    oscillatory Ritz pairs of lowest ``|s|``.
    """
    m = V.shape[0]
    k, c = P.coefficients(omega)
    tw = (P.BTp @ V.T)                        # (ne, m)
    if c is None:   # constant laws: the projected C itself (no (ne, m, m) means)
        Cm = (tw.T * P.laws.c0) @ tw + (V * P.cq) @ V.T
    else:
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


def _use_kernel() -> bool:
    """Whether the compiled kernel runs (numba importable, not switched off by
    ``TORSION_NO_NUMBA=1``)."""
    if switched_off():
        return False
    from .damped_kernel import rf_chain

    return rf_chain is not None


def _bilinear(a, b):
    """``sum_i a_i b_i`` of each row (no conjugation: the pencil is complex symmetric)."""
    return np.einsum("ri,ri->r", a, b)


def _rf_steps(P: _Pencil, s: np.ndarray, x: np.ndarray, near1: np.ndarray,
              near2: np.ndarray, out: np.ndarray):
    """Newton steps closed by the Rayleigh functional and an a-posteriori error estimate,
    for a chain with constant laws (rows of one batch).

    The first step is the Newton step of :func:`_newton` (``y = Q(s)^-1 Q'(s) x``,
    ``s <- s - x^H x / x^H y``).  Each further step solves again and takes as the pole the
    root ``rho`` of ``y^T Q(rho) y = 0`` nearest the Newton update (the two-sided
    Rayleigh functional: ``Q`` is complex symmetric, so its error is second order in the
    error of ``y``).  With ``r = Q(rho) y`` the first-order error of ``y`` is
    ``Q_perp(rho)^-1 r`` and the error of ``rho`` about
    ``|r^T Q_perp^-1 r| / |y^T Q'(rho) y|``; for light damping
    ``||Q_perp(rho)^-1|| <= 1 / (min m  min_j |rho - s_j| |rho - conj s_j|)`` over the
    other modes ``j`` (a rigid-body mode: ``|rho| |rho - p_decay|``), so

        ``est = ||r||^2 / (|y^T Q'(rho) y| min(m) sep)``  (``||y|| = 1``).

    A mode is accepted when ``_ONE_STEP_SAFETY * est <= _REFINE_TOL |rho|`` and its
    relative residual ``||r|| / (||Q|| ||y||)`` is below ``_RESIDUAL`` (the residual
    check of every returned mode).  This replaces the confirming third solve of
    :func:`_newton` (whose test needs two successive steps).  Accepted vectors are
    written to the rows of ``out``; returns ``(poles, accepted)``; rows not accepted
    after ``_ONE_STEP_ITER`` steps are left to :func:`_newton`.
    """
    (kd, ku), (cd, cu), _ = P.tri["K"], P.tri["C"], P.tri["M"]
    m = P.m
    mmin, mmax = float(np.min(m)), float(np.max(m))
    kmax, cmax = P.max_coefficients(None, None)
    cqmax = float(np.max(P.cq, initial=0.0))
    R = s.size
    poles = np.array(s, complex)
    ok = np.zeros(R, bool)
    # the first step: Newton, on every row
    y = P.solve(P.entries(poles, None, None), P.apply_dq(poles, None, x))
    poles -= np.vecdot(x, x) / np.vecdot(x, y)
    y *= (1.0 / np.sqrt(np.vecdot(y, y).real))[:, None]
    act = np.arange(R)
    sa, xa = poles, y
    for _ in range(_ONE_STEP_ITER):
        y = P.solve(P.entries(sa, None, None), P.apply_dq(sa, None, xa))
        s_new = sa - 1.0 / np.vecdot(xa, y)            # ||xa|| = 1
        My = y * m
        Cy = P._tri_mul(cd, cu, y) if P.c_off else y * cd
        r = P._tri_mul(kd, ku, y)                      # K y, then Q(rho) y in place
        qa, qb, qc = _bilinear(y, My), _bilinear(y, Cy), _bilinear(y, r)
        disc = np.sqrt(qb * qb - 4 * qa * qc)
        r1, r2 = (-qb + disc) / (2 * qa), (-qb - disc) / (2 * qa)
        rho = np.where(np.abs(r1 - s_new) <= np.abs(r2 - s_new), r1, r2)
        Cy *= rho[:, None]
        r += Cy
        My *= (rho * rho)[:, None]
        r += My
        del My, Cy
        yy = np.vecdot(y, y).real
        rr = np.vecdot(r, r).real / yy
        del r
        a = np.abs(rho)
        res = np.sqrt(rr) / (a * a * mmax + a * (4 * cmax + cqmax) + 4 * kmax)
        dq = np.abs(2 * rho * qa + qb) / yy
        sep = np.min(np.abs(rho[:, None] - near1[act]) * np.abs(rho[:, None] - near2[act]),
                     axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            est = rr / (dq * mmin * sep)
        good = ((_ONE_STEP_SAFETY * est <= _REFINE_TOL * a) & (res <= _RESIDUAL)
                & np.isfinite(est) & np.isfinite(res) & (rho.imag > 0))
        if np.all(good) and act.size == R:
            poles[:] = rho
            out[:] = y
            ok[:] = True
            break
        poles[act[good]] = rho[good]
        out[act[good]] = y[good]
        ok[act[good]] = True
        keep = ~good & np.isfinite(rho) & np.isfinite(yy) & (yy > 0)
        if not np.any(keep):
            break
        act = act[keep]
        sa = rho[keep]
        xa = y[keep] / np.sqrt(yy[keep])[:, None]
    return poles, ok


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
