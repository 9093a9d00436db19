"""The integrator of nonlinear trains: adaptive variable-order BDF with events.

scipy's :class:`~scipy.integrate.BDF` (orders 1-5, error control ``rtol``/``atol`` on
the angles and speeds and on two energy quadratures) is stepped here directly, with

* the unknowns of :mod:`.reduce` (drive, stuck friction elements and massless stations
  removed), so a stuck element holds its twist exactly;
* a sparse analytic Jacobian: ``-K - B^T diag(dT/dx) B`` and ``-C - B^T diag(dT/dv) B``
  over the element laws' derivatives (the state dependence of the forcing is left out of
  it: it only speeds Newton up);
* events located on the dense output (Brent's method to ~1e-13 of the step) for
  contact / separation of meshes with backlash, the kinks of characteristics, the end of
  slip and the break-away of stuck friction elements; at each event and at each
  breakpoint of the forcing the integrator restarts (order 1), so it never steps over a
  kink of a law or a jump of the forcing;
* the work of the forcing and of the drive, and the dissipated energy, as two extra
  states (quadratures): the energy balance is as accurate as the integration.
"""

from __future__ import annotations

import inspect

import numpy as np
import scipy.sparse as sp
from scipy.integrate import BDF
from scipy.optimize import brentq

from ...errors import AnalysisError
from .elements import _bar, element_torque
from .reduce import Reduction

MAX_EVENTS = 200_000


class _Segment:
    """The equations of one integration segment (modes, drive and stuck set fixed)."""

    def __init__(self, setup, mode, on, q, t):
        s = setup
        laws = s.laws
        self.s, self.laws, self.mode, self.on = s, laws, mode, on
        fr = laws.i_fric
        stuck_local = np.flatnonzero(mode["fric"] == 0) if fr.size else np.zeros(0, int)
        self.stuck_local = stuck_local
        self.stuck = laws.idx[fr[stuck_local]]
        qd0 = s.qd(t)[0] if on else 0.0
        self.red = red = Reduction(s.system, s.m, s.d if on else None, s.BT,
                                   list(self.stuck), q, qd0, nonlinear_rows=laws.idx)
        self.roots = red.roots
        self.nz = red.nz
        self.Bz = (laws.B @ red.A_m).tocsr()
        self.Bn = laws.B
        self.dense = s.dense
        if s.dense:
            red.densify()
            self.Bz = self.Bz.toarray()
            self.Bn = laws.B.toarray()
        self.I = sp.identity(self.nz, format="csr")
        self.minv = 1.0 / red.m
        if self.stuck.size:
            Bs = s.BT[self.stuck]
            rows = np.unique(Bs.indices)
            if on:
                rows = rows[rows != s.d]
            self.l_rows = rows
            self.l_pinv = np.linalg.pinv(Bs[:, rows].toarray().T)
        self.eng = s.engagement(t) is not None
        pend = getattr(s, "pendulums", None)
        self.pb = None
        if pend:   # the exact pendulum absorbers (their inertia block, .pendulum)
            from .pendulum import PendulumBlock

            self.pb = PendulumBlock(pend, red)

    # ------------------------------------------------------------------ state
    def full(self, t, y, want_lambda=False):
        """Coordinates, speeds, forces and law torques at ``(t, y)``."""
        s, red = self.s, self.red
        nz = self.nz
        z, w = y[:nz], y[nz:2 * nz]
        qd, vd, ad = s.qd(t) if self.on else (0.0, 0.0, 0.0)
        q, v = red.expand(z, w, qd, vd)
        f_q, _ = s.force_q(t, q, v)
        if red.s_idx.size:
            q, v = red.expand(z, w, qd, vd, f_q)
        laws = self.laws
        x = self.Bn @ q
        ve = self.Bn @ v
        scale = s.engagement(t) if self.eng else None
        tex, dx, dv, tdiss = laws.extra(x, ve, self.mode, scale)
        F = f_q - red.K @ q - red.C @ v
        if laws.n:
            F = F - self.Bn.T @ tex
        rhs = red.G @ F
        acc = rhs * self.minv
        if self.pb is not None:
            F = np.array(F, float)
            acc[self.pb.P], minv_p = self.pb.solve(F, rhs, q, v, ad)
        st = {"q": q, "v": v, "f_q": f_q, "x": x, "ve": ve, "tex": tex, "dx": dx,
              "dv": dv, "tdiss": tdiss, "F": F, "acc": acc, "ad": ad, "scale": scale}
        if self.pb is not None:
            st["minv_p"] = minv_p
        if want_lambda and self.stuck.size:
            a_full = red.A_m @ acc + red.a_d * ad
            r = F - s.m * a_full
            st["lam"] = self.l_pinv @ r[self.l_rows]
        return st

    def fun(self, t, y):
        """Right-hand side: speeds, accelerations, input and dissipated power."""
        st = self.full(t, y)
        v, F = st["v"], st["F"]
        p_in = float(st["f_q"] @ v)
        red = self.red
        if self.on:
            j = red.on_drive
            p_in += float(np.sum((self.s.m[j] * red.a_d[j] * st["ad"] - F[j]) * v[j]))
        p_d = float(v @ (red.C @ v))
        if self.laws.n:
            p_d += float(st["tdiss"] @ st["ve"])
        nz = self.nz
        out = np.empty(2 * nz + 2)
        out[:nz] = y[nz:2 * nz]
        out[nz:2 * nz] = st["acc"]
        out[-2] = p_in
        out[-1] = p_d
        return out

    def jac(self, t, y):
        """Jacobian of :meth:`fun` (the forcing's state dependence left out)."""
        red, nz = self.red, self.nz
        Jz = -red.K_m
        Jw = -red.C_m
        pb = self.pb
        st = self.full(t, y) if (self.laws.n or pb is not None) else None
        if self.dense:
            if self.laws.n:
                Jz = Jz - self.Bz.T @ (st["dx"][:, None] * self.Bz)
                Jw = Jw - self.Bz.T @ (st["dv"][:, None] * self.Bz)
            J = np.zeros((2 * nz + 2, 2 * nz + 2))
            J[:nz, nz:2 * nz] = np.eye(nz)
            if pb is not None:
                Jz, Jw, Dm = _with_pendulums(pb, st, Jz, Jw, self.minv, dense=True)
                J[nz:2 * nz, :nz] = Dm @ Jz
                J[nz:2 * nz, nz:2 * nz] = Dm @ Jw
                return J
            J[nz:2 * nz, :nz] = self.minv[:, None] * Jz
            J[nz:2 * nz, nz:2 * nz] = self.minv[:, None] * Jw
            return J
        if self.laws.n:
            Bz = self.Bz
            Jz = Jz - Bz.T @ sp.diags(st["dx"]) @ Bz
            Jw = Jw - Bz.T @ sp.diags(st["dv"]) @ Bz
        Dm = sp.diags(self.minv)
        if pb is not None:
            Jz, Jw, Dm = _with_pendulums(pb, st, Jz, Jw, self.minv, dense=False)
        Z2 = sp.csr_matrix((2, 2))
        top = sp.hstack([sp.csr_matrix((nz, nz)), self.I, sp.csr_matrix((nz, 2))])
        mid = sp.hstack([Dm @ Jz, Dm @ Jw, sp.csr_matrix((nz, 2))])
        bot = sp.hstack([sp.csr_matrix((2, 2 * nz)), Z2])
        return sp.vstack([top, mid, bot]).tocsc()

    def events(self, t, y):
        """The event values (see :meth:`Laws.event_values`)."""
        laws = self.laws
        if not laws.n:
            return np.zeros(0)
        st = self.full(t, y, want_lambda=bool(self.stuck.size))
        stick = np.zeros(laws.i_fric.size)
        if self.stuck.size:
            stick[self.stuck_local] = st["lam"]
        cap = laws.cap[laws.i_fric] * (st["scale"] if st["scale"] is not None else 1.0)
        return laws.event_values(st["x"], st["ve"], self.mode, stick, cap)

    def sample(self, t, y):
        """Coordinates, speeds and the law torques (stuck: the holding torque)."""
        st = self.full(t, y, want_lambda=bool(self.stuck.size))
        tex = st["tex"].copy()
        if self.stuck.size:
            tex[self.laws.i_fric[self.stuck_local]] = st["lam"]
        return st["q"], st["v"], tex

    def y0(self, q, v, e_in, e_d):
        """The segment's initial state from coordinates."""
        r = self.roots
        return np.r_[q[r], v[r], e_in, e_d]


def _with_pendulums(pb, st, Jz, Jw, minv, dense):
    """Jacobian blocks with the pendulums' forces and the inverse inertia with their
    block (the inertia's own state dependence left out: Newton's matrix only)."""
    gz, gw = pb.jacobian(st["q"], st["v"])
    P = pb.P
    ix = np.ix_(P, P)
    if dense:
        Jz, Jw = np.array(Jz, float), np.array(Jw, float)
        Jz[ix] += gz
        Jw[ix] += gw
        Dm = np.diag(minv)
        Dm[ix] = st["minv_p"]
        return Jz, Jw, Dm
    n = minv.size
    rr, cc = (a.ravel() for a in np.meshgrid(P, P, indexing="ij"))
    Jz = Jz + sp.csr_matrix((gz.ravel(), (rr, cc)), shape=(n, n))
    Jw = Jw + sp.csr_matrix((gw.ravel(), (rr, cc)), shape=(n, n))
    blk = st["minv_p"] - np.diag(minv[P])
    Dm = sp.diags(minv) + sp.csr_matrix((blk.ravel(), (rr, cc)), shape=(n, n))
    return Jz, Jw, Dm


def _copy_mode(mode):
    return {k: np.array(v, copy=True) for k, v in mode.items()}


def _consistent(setup, mode, t, q, v, on):
    """Modes whose stuck friction elements can hold: release any that cannot."""
    laws = setup.laws
    for _ in range(laws.i_fric.size + 1):
        seg = _Segment(setup, mode, on, q, t)
        if not seg.stuck.size:
            return mode, seg
        y = seg.y0(q, v, 0.0, 0.0)
        st = seg.full(t, y, want_lambda=True)
        scale = st["scale"]
        cap = laws.cap[laws.i_fric][seg.stuck_local]
        if scale is not None:
            cap = cap * scale[seg.stuck_local]
        excess = np.abs(st["lam"]) - cap
        j = int(np.argmax(excess))
        if excess[j] <= 1e-12 * max(1.0, float(np.max(cap))):
            return mode, seg
        mode = _copy_mode(mode)
        mode["fric"][seg.stuck_local[j]] = 1 if st["lam"][j] > 0 else -1
    return mode, _Segment(setup, mode, on, q, t)  # pragma: no cover


class _Counter:
    """Counts BDF's rejected steps (error test or Newton failures)."""

    def __init__(self):
        import scipy.integrate._ivp.bdf as bdf

        self.bdf = bdf
        self.count = 0
        self.lines = set()
        try:
            src, start = inspect.getsourcelines(bdf.BDF._step_impl)
            hits = [start + i for i, line in enumerate(src)
                    if "change_D(D, order, factor)" in line]
            self.lines = set(hits[:2])   # the two rejections; the third: accepted
        except (OSError, TypeError):  # pragma: no cover
            pass
        self.orig = bdf.change_D

    def __enter__(self):
        import sys

        orig = self.orig

        def counted(*args, **kw):
            if sys._getframe(1).f_lineno in self.lines:
                self.count += 1
            return orig(*args, **kw)

        self.bdf.change_D = counted
        return self

    def __exit__(self, *exc):
        self.bdf.change_D = self.orig


def _start(s):
    """Output arrays, initial coordinates (the drive's station on its profile), the
    laws' initial mode and the segment edges of a run (both nonlinear steppers)."""
    n_t, nq = s.t_out.size, s.system.n_dofs
    Qo = np.empty((n_t, nq))
    Vo = np.empty((n_t, nq))
    Xo = np.zeros((n_t, s.laws.n))
    q, v = s.q0.copy(), s.v0.copy()
    if s.drive_on(0.0):
        q[s.d], v[s.d] = s.qd(0.0)[:2]
    mode = s.laws.initial_mode(s.laws.B @ q, s.laws.B @ v)
    return Qo, Vo, Xo, q, v, mode, np.r_[s.breakpoints, s.duration]


def integrate_bdf(setup, *, rtol=1e-6, atol=1e-8, progress=False, method="bdf",
                  jacobian="analytic") -> dict:
    """Integrate a (nonlinear) train over the scenario (see the module notes).

    Parameters
    ----------
    setup : Setup
        The run (:class:`torsion.analysis.transient.simulate.Setup`).
    rtol, atol : float, optional
        Error tolerances on angles (rad), speeds (rad/s) and the energy quadratures.
    progress : bool, optional
        Show a tqdm progress bar.
    method : {"bdf", "cvode"}, optional
        ``"cvode"`` needs scikit-sundae.
    jacobian : {"analytic", "numerical"}, optional
        ``"numerical"``: let scipy estimate a dense Jacobian by finite differences (what
        a plain ``solve_ivp(method="BDF")`` does; for the benchmark only).

    Returns
    -------
    dict
        ``q``, ``v``, ``torque``, ``input_j``, ``dissipated_j``, ``solver``, ``events``.
    """
    if method == "cvode":  # simulate() calls torsion.analysis.transient.cvode
        raise ValueError("method 'cvode': use torsion.analysis.transient.cvode")
    s = setup
    t_out = s.t_out
    n_t = t_out.size
    Qo, Vo, Xo, q, v, mode, edges = _start(s)
    e_in = e_d = 0.0
    t = 0.0
    i_out = 0
    events: list = []
    steps = nfev = njev = nlu = 0
    bar = _bar(progress, s.duration)
    counter = _Counter()
    scale_e = None
    with counter:
        while t < s.duration:
            t_end = float(edges[np.searchsorted(edges, t, side="right")]) if np.any(
                edges > t) else s.duration
            on = s.drive_on(float(np.nextafter(t, np.inf)))
            mode, seg = _consistent(s, mode, t, q, v, on)
            y = seg.y0(q, v, e_in, e_d)
            st0 = seg.sample(t, y)
            q, v = st0[0], st0[1]
            if i_out == 0:
                Qo[0], Vo[0], Xo[0] = st0
                i_out = 1
            if scale_e is None:
                scale_e = max(1.0, s.kinetic(v) + s.strain(q))
            atol_v = np.r_[np.full(2 * seg.nz, atol), atol * scale_e, atol * scale_e]
            solver = BDF(seg.fun, t, y, t_end, rtol=rtol, atol=atol_v,
                         jac=seg.jac if jacobian == "analytic" else None)
            g_old = seg.events(t, y)
            tiny = 1e-12 * (1.0 + np.abs(g_old))
            g_old = np.where(np.abs(g_old) <= tiny, 0.0, g_old)
            fired = None
            while True:
                t_old = solver.t
                msg = solver.step()
                if solver.status == "failed":
                    raise AnalysisError(f"the BDF integrator failed at t = {t_old:.6g} s: "
                                        f"{msg}")
                steps += 1
                t_new, y_new = solver.t, solver.y
                g_new = seg.events(t_new, y_new) if g_old.size else g_old
                hit = np.flatnonzero((g_old > 0) & (g_new <= 0))
                dense = None
                t_stop = t_new
                if hit.size:
                    dense = solver.dense_output()
                    best = None
                    for k in hit:
                        def g(tt, k=k, seg=seg, dense=dense):
                            return float(seg.events(tt, dense(tt))[k])
                        try:
                            tk = brentq(g, t_old, t_new, xtol=1e-14 * max(1.0, abs(t_new)),
                                        rtol=4 * np.finfo(float).eps, maxiter=200)
                        except ValueError:
                            tk = t_new
                        if best is None or tk < best[0]:
                            best = (tk, int(k))
                    t_stop, kslot = best
                    fired = kslot
                # output samples in (t_old, t_stop]
                j0 = i_out
                while i_out < n_t and t_out[i_out] <= t_stop * (1 + 1e-15) + 1e-300:
                    i_out += 1
                if i_out > j0:
                    if dense is None:
                        dense = solver.dense_output()
                    for j in range(j0, i_out):
                        tj = min(t_out[j], t_stop)
                        Qo[j], Vo[j], Xo[j] = seg.sample(tj, dense(tj))
                if bar is not None:
                    bar.update(t_stop - t_old)
                if fired is not None:
                    y_ev = dense(t_stop)
                    qq, vv, _ = seg.sample(t_stop, y_ev)
                    q, v = qq, vv
                    e_in, e_d = float(y_ev[-2]), float(y_ev[-1])
                    t = t_stop
                    mode = _apply(s, seg, mode, fired, t, q, v, events)
                    break
                g_old = g_new
                if solver.status == "finished":
                    qq, vv, _ = seg.sample(t_new, y_new)
                    q, v = qq, vv
                    e_in, e_d = float(y_new[-2]), float(y_new[-1])
                    t = t_end
                    break
            nfev += solver.nfev
            njev += solver.njev
            nlu += solver.nlu
            if len(events) > MAX_EVENTS:
                raise AnalysisError(f"more than {MAX_EVENTS} events by t = {t:.6g} s: the "
                                    "contact or stick-slip chatters; add damping or "
                                    "shorten the run")
    if bar is not None:
        bar.close()
    while i_out < n_t:  # pragma: no cover - the grid ends at the duration
        Qo[i_out], Vo[i_out] = q, v
        i_out += 1
    solver = {"method": "bdf", "steps": int(steps), "rejected_steps": int(counter.count),
              "rtol": float(rtol), "atol": float(atol)}
    stats = {"function_evaluations": int(nfev), "jacobian_evaluations": int(njev),
             "lu_decompositions": int(nlu), "events": len(events)}
    return {"q": Qo, "v": Vo, "torque": element_torque(s, Qo, Vo, Xo), "input_j": e_in,
            "dissipated_j": e_d, "solver": solver, "stats": stats, "events": tuple(events)}


def _apply(setup, seg, mode, k, t, q, v, events):
    """The mode after event slot ``k`` fired at ``t``; logs the event."""
    laws = setup.laws
    kind, j = laws.slot(k)
    mode = _copy_mode(mode)
    if kind == "back":
        i = laws.i_back[j]
        name = laws.names[i]
        if mode["back"][j] == 0:
            x = float((laws.B[i] @ q)[0])
            mode["back"][j] = 1 if x > 0 else -1
            events.append({"time_s": t, "kind": "contact", "element": name})
        else:
            mode["back"][j] = 0
            events.append({"time_s": t, "kind": "separation", "element": name})
    elif kind in ("char_lo", "char_hi"):
        i = laws.i_char[j]
        mode["char"][j] += -1 if kind == "char_lo" else 1
        events.append({"time_s": t, "kind": "kink", "element": laws.names[i]})
    else:
        i = laws.i_fric[j]
        name = laws.names[i]
        if mode["fric"][j] != 0:      # the relative speed reached zero: try to stick
            mode["fric"][j] = 0
            new, _ = _consistent(setup, mode, t, q, v, setup.drive_on(float(
                np.nextafter(t, np.inf))))
            if new["fric"][j] == 0:
                events.append({"time_s": t, "kind": "stick", "element": name})
            else:
                events.append({"time_s": t, "kind": "slip", "element": name})
            mode = new
        else:                          # the holding torque reached the capacity
            st = seg.full(t, seg.y0(q, v, 0.0, 0.0), want_lambda=True)
            lam = st["lam"][int(np.flatnonzero(seg.stuck_local == j)[0])]
            mode["fric"][j] = 1 if lam > 0 else -1
            events.append({"time_s": t, "kind": "slip", "element": name})
    return mode


__all__ = ["integrate_bdf"]
