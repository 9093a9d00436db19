"""Coupled flexural-torsional transients of a rotor: ``simulate_coupled`` (issue 14).

The equations of :mod:`torsion.rotor.coupled` in first-order form, with the state
``y = [q, u_f, q', u_f', E_in, E_d]``: the lateral coordinates, the free torsional
angles relative to the reference rotation (the scenario's kinematic drive, or the
initial speed without one), their speeds and the two energy quadratures (the work of
the drive and the external torques, and the dissipated energy).  The driven station
follows its profile exactly; its reaction torque is ``(M Q'')_d - F_d``.

Integrator: scipy's Radau IIA (order 5, L-stable), restarted at the scenario's
breakpoints (the drive's knots, events).  The system is stiff: the bending modes of the
finite elements (slopes at nodes with only the beam's rotary inertia) and the bearing
springs reach 10^5 rad/s while the run is resolved at the spin, and these modes are
nearly undamped.  BDF of orders 3-5 is not stable near the imaginary axis, so scipy's
BDF crawled (seed 004's model: 24,000 steps for 0.05 s, against 174 for Radau, the
same answer to 1e-6).  The Jacobian is a forward-difference one over the coordinates
and speeds (:meth:`_Run.jac`): the mass matrix
``M(theta)`` couples every coordinate of a disk to its angle, so ``M^-1`` makes the
Jacobian dense anyway, and a rotor has tens of coordinates (a finite-difference
Jacobian costs ``2 n`` evaluations of some tens of microseconds, and Radau keeps it
over many steps; it is handed over sparse, for SuperLU).  scipy's Radau does not count
its rejected steps: ``rejected_steps`` is reported as 0.  Each evaluation solves
``M(theta) a = F`` (dense Cholesky, n of ~50), compiled by numba when it is there
(:mod:`._coupled_kernel`), else with numpy (:meth:`_Run.fun_python`).
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np
import scipy.sparse as _sp
from scipy.linalg.lapack import dposv as _posv

from ..errors import AnalysisError, ModelError
from .coupled import build_coupled
from .coupled_forces import CoupledForces

_SQRT_EPS = float(np.sqrt(np.finfo(float).eps))


class _Run:
    """The right-hand side of one run: model, reference rotation, drive and forcing."""

    def __init__(self, cm, forcing, duration):
        self.cm = cm
        self.fc = CoupledForces(cm)
        self.forcing = forcing
        nt, nl = cm.nt, cm.nl
        theta0, omega0 = forcing.initial_state()
        self.theta0 = np.asarray(theta0, float)
        self.omega0 = np.asarray(omega0, float)
        drive = getattr(forcing, "drive", None)
        self.drive = drive
        if drive is not None:
            if np.isfinite(getattr(drive, "trip", np.inf)) and drive.trip < duration:
                raise ModelError("a coupled rotor transient keeps its drive: trips are not "
                                 "supported (docs/rotor.md)")
            self.d = int(drive.station)
            self._kt = [float(x) for x in drive.times]
            self._kw = [float(x) for x in drive.speeds]
            self._ks = [float(x) for x in drive._slope]
            self._kc = [float(x) for x in drive._cum]
            self._a0 = float(drive.angle0)
            free = np.ones(nt, bool)
            free[self.d] = False
            self.free = np.flatnonzero(free)
        else:
            self.d = None
            self.free = np.arange(nt)
            ref = cm.system.station_map[cm.system.train.reference_station]
            self.w_ref = float(self.omega0[ref])
        self.nf = self.free.size
        self.fi = np.r_[np.arange(nl), nl + self.free]
        n = nl + nt
        self._ff = (self.fi[:, None] * n + self.fi[None, :]).ravel()  # M_ff by one take
        self.n_y = 2 * (nl + self.nf) + 2
        self.n_jac = 0
        self.state_free = bool(getattr(forcing, "state_free", False))
        self._setup_kernel()

    def _setup_kernel(self):
        """The arrays of the compiled right-hand side (:mod:`._coupled_kernel`)."""
        from . import _coupled_kernel as kern

        self.kernel = kern.rhs if kern.AVAILABLE else None
        if self.kernel is None:
            return
        cm, fc = self.cm, self.fc
        fpos = np.full(cm.nt, -1, np.int64)
        fpos[self.free] = np.arange(self.nf)
        f64 = np.ascontiguousarray
        i64 = np.int64
        terms = getattr(self.forcing, "_terms", None)
        self._forced = terms is None or len(terms) > 0
        self._zero = np.zeros(cm.nt)
        self._args = (
            cm.nl, cm.nt, self.free.astype(i64), fpos, self.fi.astype(i64),
            -1 if self.d is None else int(self.d), f64(cm.M0), f64(fc.KG), f64(cm.C_lat),
            f64(cm.K_t), f64(cm.C_t), f64(fc.c_abs, float), cm.cpl_k.astype(i64),
            cm.cpl_j.astype(i64), f64(cm.cpl_p), f64(cm.cpl_s), f64(cm.cpl_b),
            cm.cub_i.astype(i64), cm.cub_o.astype(i64), f64(cm.cub_k3), f64(cm.B_el),
            f64(cm.k3_el), f64(cm.c3_el))

    def _compiled(self, t, y, out):
        th_r, w_r, a_r = self.ref(t)
        if self._forced:
            _, _, _, theta, omega, _ = self.unpack(t, y)
            tau = np.asarray(self.forcing.torque(t, theta, omega), float)
        else:
            tau = self._zero
        r, p_in, p_d = self.kernel(y, float(th_r), float(w_r), float(a_r), tau,
                                   *self._args, out)
        if not np.isfinite(r):
            raise AnalysisError("the coupled mass matrix is singular: give every lateral "
                                "coordinate mass (disks' transverse inertia, beams' "
                                "density)")
        return r

    def reaction(self, t, y) -> float:
        """The drive's reaction torque at a state, N*m (0 without a drive)."""
        if self.d is None:
            return 0.0
        if self.kernel is not None:
            return self._compiled(t, y, np.empty_like(y))
        return self.evaluate(t, y)[1]

    def ref(self, t):
        """Reference angle, speed and acceleration (the drive's, else uniform)."""
        if self.drive is None:
            return self.w_ref * t, self.w_ref, 0.0
        # the drive's profile (DriveProfile's piecewise-linear speed), as scalars
        k = min(max(bisect_right(self._kt, t) - 1, 0), len(self._kt) - 1)
        dt = t - self._kt[k]
        a = self._ks[k]
        w = self._kw[k] + a * dt
        if k == len(self._kt) - 1:
            a = 0.0
            w = self._kw[k]
        return (self._a0 + self._kc[k] + self._kw[k] * dt + 0.5 * a * dt * dt, w, a)

    def unpack(self, t, y):
        """Lateral q, q', relative u, absolute theta and omega of a state."""
        nl, nf, nt = self.cm.nl, self.nf, self.cm.nt
        q = y[:nl]
        qd = y[nl + nf:2 * nl + nf]
        u = np.zeros(nt)
        ud = np.zeros(nt)
        u[self.free] = y[nl:nl + nf]
        ud[self.free] = y[2 * nl + nf:2 * nl + 2 * nf]
        th_r, w_r, a_r = self.ref(t)
        self._w_r, self._ud = w_r, ud
        return q, qd, u, th_r + u, w_r + ud, a_r

    def evaluate(self, t, y):
        """Accelerations, the drive's torque and the input and dissipated powers."""
        cm, fc = self.cm, self.fc
        nl = cm.nl
        q, qd, u, theta, omega, a_r = self.unpack(t, y)
        self._a_r = a_r
        cval, dcval = fc.couplings(theta) if fc.has_cpl else (None, None)
        M = fc.mass(theta, cval)
        F, p_d = fc.forces(q, qd, u, self._ud, self._w_r, dcval)
        tau = np.asarray(self.forcing.torque(t, theta, omega), float)
        F[nl:] += tau
        a = np.empty(cm.n)
        a[nl:] = a_r
        fi = self.fi
        rhs = F[fi]
        if self.d is not None:
            rhs = rhs - M[fi, nl + self.d] * a_r
        nf = fi.size
        Mff = M.ravel().take(self._ff).reshape(nf, nf)
        _, x, info = _posv(Mff, rhs, overwrite_a=True, overwrite_b=True)  # M is SPD
        a[fi] = x
        if info != 0:
            raise AnalysisError("the coupled mass matrix is singular: give every lateral "
                                "coordinate mass (disks' transverse inertia, beams' "
                                "density)")
        p_in = float(tau @ omega)
        r = 0.0
        if self.d is not None:
            di = nl + self.d
            r = float(M[di] @ a - F[di])
            p_in += r * float(omega[self.d])
        return a, r, p_in, p_d

    def fun(self, t, y):
        if self.kernel is not None:
            out = np.empty_like(y)
            self._compiled(t, y, out)
            return out
        return self.fun_python(t, y)

    def fun_python(self, t, y):
        """The state derivative by :meth:`evaluate` (numpy; the compiled kernel's
        reference)."""
        a, _, p_in, p_d = self.evaluate(t, y)
        nl = self.cm.nl
        nf = self.nf
        out = np.empty_like(y)
        out[:nl + nf] = y[nl + nf:2 * (nl + nf)]
        out[nl + nf:2 * nl + nf] = a[:nl]
        out[2 * nl + nf:2 * (nl + nf)] = a[nl + self.free] - self._a_r
        out[-2] = p_in
        out[-1] = p_d
        return out

    def jac(self, t, y):
        """Forward-difference Jacobian over the coordinates and speeds (the energy
        quadratures feed nothing back: their columns are zero; scipy's own estimate
        grows its step without bound on such columns), as a sparse matrix: Radau then
        factorises with SuperLU (its dense LU went through a multithreaded BLAS that
        took 70 ms per factorisation of a 100 x 100 matrix on a loaded machine)."""
        n = self.n_y
        J = np.zeros((n, n))
        f0 = self.fun(t, y)
        yy = y.copy()
        h = _SQRT_EPS * np.maximum(np.abs(y[:n - 2]), 1e-4)
        for i in range(n - 2):
            yy[i] = y[i] + h[i]
            J[:, i] = (self.fun(t, yy) - f0) / (yy[i] - y[i])
            yy[i] = y[i]
        self.n_jac += 1
        return _sp.csc_matrix(J)

    def y0(self):
        th_r, w_r, _ = self.ref(0.0)
        nl = self.cm.nl
        y = np.zeros(self.n_y)
        y[nl:nl + self.nf] = (self.theta0 - th_r)[self.free]
        y[2 * nl + self.nf:2 * (nl + self.nf)] = (self.omega0 - w_r)[self.free]
        return y


def simulate_coupled(model, scenario, *, rtol=1e-6, atol=1e-8, progress=False,
                     forcing=None, method="auto", damping_frequency=None):
    """Simulate a scenario of a model with a lateral rotor, flexure and torsion coupled.

    Parameters
    ----------
    model : torsion.Model
        A model with ``[[disk]]``/``[[beam]]``/``[[bearing]]`` tables whose torsional
        train is the rotor's own (with ``[[broadband_damper]]`` tables attached to
        disks).
    scenario : Scenario or str
        The scenario (its drive, initial speed, loads, the model's excitations).
    rtol, atol : float, optional
        Radau error tolerances (atol on m, rad, m/s and rad/s).
    progress : bool, optional
        A tqdm progress bar of the simulated time.
    forcing : Forcing, optional
        Default ``build_forcing(model, system, scenario)``.
    damping_frequency : float, optional
        Reference frequency, Hz, of frequency-dependent torsional damping (default the
        scenario's ``damping_frequency``, else each element's mode; as ``simulate``).
    method : {"auto", "radau"}, optional
        The integrator (Radau IIA only; ``"bdf"`` is taken as a request for it).

    Returns
    -------
    TransientResult
        With ``lateral`` (:class:`torsion.rotor.coupled_result.LateralHistory`).
    """
    from scipy.integrate import Radau

    from ..analysis.transient.elements import _bar
    from ..analysis.transient.forcing import build_forcing
    from ..analysis.transient.result import TransientResult
    from .coupled_result import lateral_history

    if method not in ("auto", "bdf", "radau"):
        raise ModelError(f"method {method!r}: a coupled rotor transient integrates with "
                         "'radau' (or 'auto')")
    if isinstance(scenario, str):
        scenario = model.scenario(scenario)
    if damping_frequency is None:
        damping_frequency = getattr(scenario, "damping_frequency", None)
    cm = build_coupled(model, damping_frequency)
    if forcing is None:
        forcing = build_forcing(model, cm.system, scenario)
    duration = float(scenario.duration)
    fs = float(scenario.sample_rate)
    if not (np.isfinite(duration) and duration > 0 and np.isfinite(fs) and fs > 0):
        raise ModelError(f"scenario {scenario.name!r}: duration and sample_rate must be "
                         "positive")
    n_t = int(np.floor(duration * fs * (1 + 1e-12))) + 1
    t_out = np.arange(n_t) / fs
    run = _Run(cm, forcing, duration)
    bp = np.asarray(getattr(forcing, "breakpoints", ()), float).ravel()
    edges = np.r_[np.unique(bp[(bp > 0) & (bp < duration)]), duration]
    Y = np.empty((n_t, run.n_y))
    y = run.y0()
    Y[0] = y
    i_out = 1
    nl, nf = cm.nl, run.nf
    # the energy quadratures to a tolerance on the scale of the run's kinetic energy
    w_top = float(np.max(np.abs(run.drive.speeds))) if run.drive is not None else abs(
        run.w_ref)
    scale_e = max(1.0, 0.5 * float(np.sum(cm.system.station_inertia)) * w_top ** 2)
    atol_v = np.r_[np.full(2 * (nl + nf), atol), atol * scale_e, atol * scale_e]
    steps = nfev = njev = nlu = 0
    bar = _bar(progress, duration)
    t = 0.0
    h = None  # a restart at a knot goes on with the largest of the last steps
    recent: list = []
    for t_end in edges:
        if t_end <= t:
            continue
        solver = Radau(run.fun, t, y, float(t_end), rtol=rtol, atol=atol_v, jac=run.jac,
                       first_step=None if h is None else min(h, float(t_end) - t))
        while solver.status == "running":
            t_old = solver.t
            msg = solver.step()
            if solver.status == "failed":
                raise AnalysisError(f"the Radau integrator failed at t = {t_old:.6g} s: "
                                    f"{msg}")
            steps += 1
            recent = (recent + [solver.t - t_old])[-3:]
            j0 = i_out
            while i_out < n_t and t_out[i_out] <= solver.t * (1 + 1e-15):
                i_out += 1
            if i_out > j0:
                dense = solver.dense_output()
                Y[j0:i_out] = dense(t_out[j0:i_out]).T
            if bar is not None:
                bar.update(solver.t - t_old)
        h = max(recent) if recent else None
        nfev += solver.nfev
        njev += solver.njev
        nlu += solver.nlu
        t, y = float(solver.t), solver.y.copy()
    if bar is not None:
        bar.close()
    Y[i_out:] = y
    solver_d = {"method": "radau", "steps": int(steps), "rejected_steps": 0,
                "rtol": float(rtol), "atol": float(atol)}
    stats = {"function_evaluations": int(nfev), "jacobian_evaluations": int(njev),
             "lu_decompositions": int(nlu), "coupled": True}
    return _result(run, scenario, t_out, Y, solver_d, stats, TransientResult,
                   lateral_history)


def _result(run, scenario, t_out, Y, solver_d, stats, TransientResult, lateral_history):
    """The TransientResult (with its lateral part) of the sampled states."""
    cm, fc = run.cm, run.fc
    n_t = t_out.size
    nt = cm.nt
    Q = np.empty((n_t, cm.nl))
    QD = np.empty((n_t, cm.nl))
    U = np.empty((n_t, nt))
    TH = np.empty((n_t, nt))
    W = np.empty((n_t, nt))
    R = np.zeros(n_t)
    for k in range(n_t):
        q, qd, u, th, w, _ = run.unpack(t_out[k], Y[k])
        Q[k], QD[k], U[k], TH[k], W[k] = q, qd, u, th, w
        R[k] = run.reaction(t_out[k], Y[k])
    e_k = (fc.kinetic(QD[-1], TH[-1], W[-1]) - fc.kinetic(QD[0], TH[0], W[0]))
    e_s = fc.strain(Q[-1], U[-1]) - fc.strain(Q[0], U[0])
    e_in = float(Y[-1, -2])
    e_d = float(Y[-1, -1])
    energy = {"input_j": e_in, "kinetic_j": float(e_k), "strain_j": float(e_s),
              "dissipated_j": e_d, "residual_j": float(e_in - e_k - e_s - e_d)}
    s = cm.system
    drive_w = (np.asarray(run.drive.speed(t_out), float) if run.drive is not None
               else np.full(n_t, run.ref(0.0)[1]))
    lat = lateral_history(cm, t_out, Q, TH, W, R, drive_w, run, U)
    result = TransientResult(
        scenario=getattr(scenario, "name", ""), time_s=t_out, stations=tuple(s.stations),
        angle_rad=TH, speed_rad_s=W, elements=tuple(s.element_names),
        torque_n_m=fc.element_torque(U, W), energy=energy, solver=solver_d,
        reference_station=s.train.reference_station,
        speed_ratio=np.asarray(s.speed_ratio, float), events=(), lateral=lat)
    object.__setattr__(result, "solver_stats", dict(stats))
    return result
