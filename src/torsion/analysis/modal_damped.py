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
from .modal_result import DampedModes
from .modal_undamped import _solve


class _Fallback(Exception):
    """The refined damped-mode solver gave up (the reason is the message)."""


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


class _Pencil:
    """``Q(s) = s^2 M + s C(w) + K(w)`` of the system in a banded ordering, batched."""

    def __init__(self, system: System, laws):
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        self.laws = laws
        n = system.n_dofs
        BT = (system.B @ system.T).tocsr()
        self.BT = BT
        coo = BT.tocoo()
        e_of, q_of, v_of = coo.row, coo.col, coo.data
        # element stiffness pattern: entries (i, j, e, u_i u_j)
        order = np.argsort(e_of, kind="stable")
        e_of, q_of, v_of = e_of[order], q_of[order], v_of[order]
        starts = np.searchsorted(e_of, np.arange(BT.shape[0] + 1))
        rows, cols, eidx, vals = [], [], [], []
        for e in range(BT.shape[0]):
            qs, us = q_of[starts[e]:starts[e + 1]], v_of[starts[e]:starts[e + 1]]
            for a in range(qs.size):
                for b in range(qs.size):
                    rows.append(qs[a])
                    cols.append(qs[b])
                    eidx.append(e)
                    vals.append(us[a] * us[b])
        r = np.asarray(rows, int)
        c = np.asarray(cols, int)
        perm = np.arange(n)
        bw0 = int(np.max(np.abs(r - c))) if r.size else 0
        if bw0 > 1:
            A = sp.csr_matrix((np.ones(r.size), (r, c)), shape=(n, n))
            p = np.asarray(reverse_cuthill_mckee(A, symmetric_mode=True))
            pos = np.empty(n, int)
            pos[p] = np.arange(n)
            if np.max(np.abs(pos[r] - pos[c])) < bw0:
                perm = p
        pos = np.empty(n, int)
        pos[perm] = np.arange(n)
        self.perm, self.pos = perm, pos
        pr, pc = pos[r], pos[c]
        self.bw = max(1, int(np.max(np.abs(pr - pc))) if pr.size else 1)
        if self.bw > max(1, int(0.4 * n)):
            raise _Fallback("no banded structure")
        # unique band entries (permuted i, j) and the map element value -> entry
        key = pr * n + pc
        uniq, inv = np.unique(key, return_inverse=True)
        self.ui, self.uj = uniq // n, uniq % n
        self.S = sp.csr_matrix((np.asarray(vals, float), (inv, np.asarray(eidx, int))),
                               shape=(uniq.size, BT.shape[0]))
        self.diag_entry = np.searchsorted(uniq, np.arange(n) * n + np.arange(n))
        self.m = system.M.diagonal()[perm]
        cq = (system.T.T @ sp.diags(laws.c_station) @ system.T).diagonal()
        self.cq = cq[perm]
        self.BTp = BT[:, perm].tocsr()
        self.BTpT = self.BTp.T.tocsr()
        self.n = n
        self.varying = laws.frequency_dependent
        # constant laws: the band entries of K and C, and C itself, once
        self.Kb = self.S @ laws.k0
        self.Cb = self.S @ laws.c0
        self.Cb[self.diag_entry] += self.cq
        self.Mb = np.zeros(uniq.size)
        self.Mb[self.diag_entry] = self.m
        self.Cp = (self.BTpT @ sp.diags(laws.c0) @ self.BTp + sp.diags(self.cq)).tocsr()
        self.up = np.flatnonzero(self.uj == self.ui + 1)
        self.dg = np.flatnonzero(self.ui == self.uj)
        if self.bw == 1:   # chain: the three diagonals of K, C, M by position
            self.tri = {}
            for name, b in (("K", self.Kb), ("C", self.Cb), ("M", self.Mb)):
                d = np.zeros(n)
                du = np.zeros(n)
                d[self.ui[self.dg]] = b[self.dg]
                du[self.ui[self.up]] = b[self.up]
                self.tri[name] = (d, du)
            self.c_off = bool(np.any(self.tri["C"][1] != 0))   # C not diagonal

    def coefficients(self, w):
        """Element stiffness (R, ne) and viscous coefficient (R, ne) at frequencies w;
        None, None for constant laws."""
        if not self.varying:
            return None, None
        k, d = self.laws.element(w)
        return k, d / w[:, None]

    def entries(self, s, k, c):
        """Band entries of Q(s) for each row: (R, n_uniq) complex."""
        if k is None:
            if self.bw == 1:  # (d, du) of every row directly
                (kd, ku), (cd, cu), (md, _) = self.tri["K"], self.tri["C"], self.tri["M"]
                sc = s[:, None]
                d = sc * md           # ((s m + c) s + k), in place
                d += cd
                d *= sc
                d += kd
                if self.c_off:
                    du = sc * cu
                    du += ku
                else:
                    du = np.broadcast_to(ku.astype(complex), d.shape)
                return ("tri", d, du)
            return (self.Kb[None, :] + s[:, None] * self.Cb[None, :]
                    + (s * s)[:, None] * self.Mb[None, :])
        v = (self.S @ (k + s[:, None] * c).T).T.astype(complex)
        v[:, self.diag_entry] += (s * s)[:, None] * self.m + s[:, None] * self.cq
        return v

    @staticmethod
    def _tri_mul(d, du, x):
        """Symmetric tridiagonal (diagonal d, superdiagonal du[:-1]) times each row."""
        y = d * x
        y[:, :-1] += du[..., :-1] * x[:, 1:]
        y[:, 1:] += du[..., :-1] * x[:, :-1]
        return y

    def apply_dq(self, s, c, x):
        """``Q'(s) x = (2 s M + C) x`` for each row (x: (R, n) in permuted order)."""
        if c is None:
            if self.bw == 1:
                cd, cu = self.tri["C"]
                t = s[:, None] * (2 * self.m)
                t += cd
                t *= x
                if self.c_off:
                    t[:, :-1] += cu[:-1] * x[:, 1:]
                    t[:, 1:] += cu[:-1] * x[:, :-1]
                return t
            return 2 * s[:, None] * self.m * x + (self.Cp @ x.T).T
        tw = (self.BTp @ x.T).T
        return 2 * s[:, None] * self.m * x + (self.BTpT @ (c * tw).T).T + self.cq * x

    def apply_q(self, s, k, c, x):
        """``Q(s) x`` for each row."""
        if k is None and self.bw == 1:
            _, d, du = self.entries(s, None, None)
            return self._tri_mul(d, du, x)
        if k is None:
            k = np.broadcast_to(self.laws.k0, (s.size, self.laws.k0.size))
            c = np.broadcast_to(self.laws.c0, (s.size, self.laws.c0.size))
        tw = (self.BTp @ x.T).T
        kx = (self.BTpT @ ((k + s[:, None] * c) * tw).T).T
        return (s * s)[:, None] * self.m * x + s[:, None] * self.cq * x + kx

    def max_coefficients(self, k, c):
        """Largest |k| and |c| (for the residual scale)."""
        if k is None:
            return np.max(np.abs(self.laws.k0)), np.max(np.abs(self.laws.c0), initial=0.0)
        return np.max(np.abs(k)), np.max(np.abs(c), initial=0.0)

    def solve(self, vals, rhs):
        """Solve Q x = rhs for every row: one LAPACK call on the block-diagonal band."""
        from scipy.linalg import lapack

        R, n = rhs.shape
        if self.bw == 1:
            if isinstance(vals, tuple):
                _, d, du = vals
                du = np.array(du, dtype=complex)   # a fresh, writable copy
            else:
                d = np.zeros((R, n), complex)
                du = np.zeros((R, n), complex)
                d[:, self.ui[self.dg]] = vals[:, self.dg]
                du[:, self.ui[self.up]] = vals[:, self.up]  # du[i] = Q[i, i+1]
            du[:, -1] = 0.0                                 # no coupling between rows
            du = du.reshape(-1)[:-1]
            _, _, _, x, info = lapack.zgtsv(du.copy(), d.reshape(-1), du,
                                            rhs.reshape(-1), overwrite_d=1, overwrite_du=1,
                                            overwrite_dl=1, overwrite_b=1)
        else:
            b = self.bw
            ab = np.zeros((3 * b + 1, R, n), complex)
            ab[2 * b + self.ui - self.uj, :, self.uj] = vals.T
            _, _, x, info = lapack.zgbsv(b, b, ab.reshape(3 * b + 1, R * n),
                                         rhs.reshape(-1))
        if info < 0:
            raise _Fallback(f"LAPACK argument error {info}")
        return np.asarray(x).reshape(R, n)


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
