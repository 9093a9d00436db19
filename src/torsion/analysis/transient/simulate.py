"""``simulate()``: a scenario of a model in the time domain.

The entry point assembles the model, builds (or takes) the scenario's forcing, picks
the integrator (:mod:`.linear` for a linear train, :mod:`.nonlinear` for one with a
nonlinear element) and returns a :class:`~.result.TransientResult` on the scenario's
uniform output grid.  See ``docs/theory-transient.md``.
"""

from __future__ import annotations

import numpy as np

from ...errors import AnalysisError, ModelError
from .elements import Laws, _rows_times, element_torque
from .result import TransientResult

METHODS = ("auto", "linear", "bdf", "cvode", "exact", "newmark")
DENSE_MAX = 150
"""Up to this many coordinates the integrators use dense matrices (less overhead)."""


class Setup:
    """What every integrator needs: the system, the forcing, the grid and the drive.

    Parameters
    ----------
    system : torsion.assembly.System
        The assembled system.
    scenario : object
        A Scenario (``name``, ``duration``, ``sample_rate``).
    forcing : object
        A Forcing (``torque``, ``breakpoints``, ``drive``, ``initial_state``,
        ``engagement``).
    """

    def __init__(self, system, scenario, forcing):
        self.system = system
        self.scenario = scenario
        self.forcing = forcing
        self.T = system.T.tocsr()
        self.TT = self.T.T.tocsr()
        self.BT = (system.B @ system.T).tocsr()
        n_st, n_q = self.T.shape
        self.T_identity = bool(n_st == n_q and self.T.nnz == n_q and np.all(
            self.T.indices == np.arange(n_q)) and np.all(self.T.data == 1.0))
        self.dense = n_q <= DENSE_MAX
        self.m = np.asarray(system.M.diagonal(), float)
        self.laws = Laws(system)
        duration = float(scenario.duration)
        fs = float(scenario.sample_rate)
        if not (np.isfinite(duration) and duration > 0):
            raise ModelError(f"scenario {scenario.name!r}: duration must be positive, "
                             f"got {duration!r}")
        if not (np.isfinite(fs) and fs > 0):
            raise ModelError(f"scenario {scenario.name!r}: sample_rate must be positive, "
                             f"got {fs!r}")
        n_t = int(np.floor(duration * fs * (1 + 1e-12))) + 1
        self.duration = duration
        self.t_out = np.arange(n_t) / fs
        bp = np.asarray(getattr(forcing, "breakpoints", ()), float).ravel()
        bp = np.unique(bp[(bp > 0) & (bp < duration)])
        self.breakpoints = bp
        st = system.station_indices(system.dofs)
        self.rep = st
        theta0, omega0 = forcing.initial_state()
        theta0 = np.asarray(theta0, float)
        omega0 = np.asarray(omega0, float)
        self.q0 = theta0[st].copy()
        self.v0 = omega0[st].copy()
        drive = getattr(forcing, "drive", None)
        self.drive = drive
        if drive is not None:
            row = self.T.getrow(int(drive.station))
            self.d = int(row.indices[0])
            self.d_factor = float(row.data[0])
            self.d_angle0 = float(drive.angle(0.0))
            self.qd0 = float(self.q0[self.d])
        else:
            self.d = None
        ea = system.element_arrays
        self.k_el = ea["stiffness"]
        self.c_el = ea["damping"]

    # --------------------------------------------------------------- the drive
    def drive_on(self, t: float) -> bool:
        """True if the kinematic drive holds its station at time ``t``.

        Parameters
        ----------
        t : float
            Time, s.
        """
        if self.drive is None:
            return False
        active = getattr(self.drive, "active", None)
        return True if active is None else bool(active(t))

    def qd(self, t):
        """Drive coordinate, its speed and acceleration at ``t`` (0 without a drive).

        Parameters
        ----------
        t : float
            Time, s.

        Returns
        -------
        tuple of float
        """
        if self.drive is None:
            return 0.0, 0.0, 0.0
        f = self.d_factor
        dr = self.drive
        return (self.qd0 + (float(dr.angle(t)) - self.d_angle0) / f,
                float(dr.speed(t)) / f, float(dr.acceleration(t)) / f)

    def force_q(self, t, q, v):
        """Applied coordinate forces ``T^T tau(t, theta, omega)`` and the station torques.

        Parameters
        ----------
        t : float
            Time, s.
        q, v : numpy.ndarray
            Coordinates and speeds.

        Returns
        -------
        f_q, tau : numpy.ndarray
        """
        if self.T_identity:   # a copy: a forcing may hand back its own buffer
            tau = np.array(self.forcing.torque(t, q, v), float)
            return tau, tau
        tau = np.array(self.forcing.torque(t, self.T @ q, self.T @ v), float)
        return self.TT @ tau, tau

    @property
    def state_free(self) -> bool:
        """True if the forcing promises not to depend on the state (``state_free``)."""
        return bool(getattr(self.forcing, "state_free", False))

    def force_q_times(self, times):
        """Applied coordinate forces at many times of a state-free forcing.

        Parameters
        ----------
        times : numpy.ndarray, shape (n,)
            Times, s.

        Returns
        -------
        numpy.ndarray, shape (n, n_dofs)
        """
        times = np.asarray(times, float)
        fn = getattr(self.forcing, "torque_at_times", None)
        if fn is not None:
            tau = np.asarray(fn(times), float).reshape(times.size, -1)
        else:
            th0, w0 = self.forcing.initial_state()
            tau = np.array([np.array(self.forcing.torque(float(t), th0, w0), float)
                            for t in times]).reshape(times.size, -1)
        if self.T_identity:
            return tau
        return np.asarray(self.TT @ tau.T).T

    def engagement(self, t):
        """Engagement (0..1) of each friction element at ``t``.

        Parameters
        ----------
        t : float
            Time, s.

        Returns
        -------
        numpy.ndarray or None
            None when every element is fully engaged at all times.
        """
        laws = self.laws
        eng = getattr(self.forcing, "engagement", None)
        if eng is None or not laws.i_fric.size:
            return None
        return np.array([float(eng(laws.names[i], t)) for i in laws.i_fric])

    # --------------------------------------------------------------- energies
    def kinetic(self, v):
        """Kinetic energy ``1/2 v^T M v`` (J) of coordinate speeds (samples on axis 0).

        Parameters
        ----------
        v : numpy.ndarray
            Speeds, shape (n_dofs,) or (n_t, n_dofs).
        """
        return 0.5 * np.sum(self.m * np.asarray(v) ** 2, axis=-1)

    def strain(self, q):
        """Strain energy (J) of coordinates ``q`` (samples on axis 0): springs and laws.

        Parameters
        ----------
        q : numpy.ndarray
            Coordinates, shape (n_dofs,) or (n_t, n_dofs).
        """
        x = _rows_times(np.atleast_2d(q), self.BT)
        e = 0.5 * self.k_el * x**2
        laws = self.laws
        if laws.any:
            e[:, laws.idx] = np.array([laws.strain(xi) for xi in x[:, laws.idx]])
        out = e.sum(axis=1)
        return out if np.ndim(q) > 1 else float(out[0])


def simulate(model, scenario, *, rtol=1e-6, atol=1e-8, method="auto", progress=False,
             forcing=None, system=None, damping_frequency=None) -> TransientResult:
    """Simulate a scenario of a model in the time domain.

    Parameters
    ----------
    model : torsion.Model or torsion.Train
        The model (its excitations act through the forcing).
    scenario : Scenario or str
        The scenario, or the name of one of ``model.scenarios``.
    rtol, atol : float, optional
        Relative and absolute error tolerances of the adaptive integrator (states in rad
        and rad/s).  The linear integrator ties its step to ``rtol`` (see
        ``docs/theory-transient.md``).
    method : {"auto", "linear", "bdf", "cvode", "exact", "newmark"}, optional
        ``"auto"``: ``"linear"`` for a model without nonlinear elements, else ``"bdf"``.
        ``"linear"``: exact discretisation for a first-order-hold forcing
        (:mod:`.exact`; ``"exact"`` forces it) for trains of up to ``EXACT_MAX``
        coordinates all with inertia, else (``"newmark"`` forces it) average-acceleration
        Newmark with one banded/sparse factorisation (``solver["method"]`` is
        ``"linear"`` for both, ``solver_stats["scheme"]`` says which);
        ``"bdf"``: scipy's variable-order BDF with a sparse analytic Jacobian and event
        location; ``"cvode"``: SUNDIALS CVODE through scikit-sundae, if installed.
    progress : bool, optional
        Show a tqdm progress bar (simulated time).
    forcing : Forcing, optional
        The external torques and the drive; default
        ``torsion.analysis.transient.forcing.build_forcing(model, system, scenario)``.
    system : torsion.assembly.System, optional
        The assembled model (default: assembled here with the model's damping).
    damping_frequency : float, optional
        Reference frequency, Hz, at which every frequency-dependent element law
        (dynamic magnifier, loss factor, psi without a fixed ``damping_frequency``;
        dynamic tables, Maxwell elements) is made an equivalent viscous coefficient
        ``d(w_ref) / w_ref``.  Default: the scenario's ``damping_frequency``, else per
        element the natural frequency of the mode
        in which it carries the largest share of the strain energy
        (:mod:`torsion.analysis.transient.equivalent`).  The frequencies used are in
        ``result.solver_stats["damping_reference_hz"]``.

    Returns
    -------
    TransientResult
        Angles, speeds and element torques on the grid ``k / sample_rate``, the energy
        balance and the solver's statistics.  A model with a lateral rotor
        (``[[disk]]``/``[[beam]]``/``[[bearing]]``) and no ``system`` given is simulated
        with flexure and torsion coupled
        (:func:`torsion.rotor.coupled_sim.simulate_coupled`; ``result.lateral``).

    Raises
    ------
    ModelError
        For an unknown scenario or method, a bad scenario, a massless station that the
        integrators cannot condense.
    AnalysisError
        If the integrator fails.
    """
    from ...assembly import assemble
    from ...model.model import Model

    train = model.train if isinstance(model, Model) else model
    if (isinstance(model, Model) and getattr(model, "rotor", None) is not None
            and system is None):  # a lateral rotor: flexure and torsion coupled
        from ...rotor.coupled_sim import simulate_coupled

        return simulate_coupled(model, scenario, rtol=rtol, atol=atol, method=method,
                                progress=progress, forcing=forcing,
                                damping_frequency=damping_frequency)
    if isinstance(scenario, str):
        finder = getattr(model, "scenario", None)
        if finder is None:
            raise ModelError(f"no scenario is called {scenario!r}: the model has none")
        scenario = finder(scenario)
    if method not in METHODS:
        raise ModelError(f"unknown method {method!r}: expected one of "
                         + ", ".join(map(repr, METHODS)))
    if system is None:
        system = assemble(train, damping=getattr(model, "damping", None))
    from .equivalent import equivalent_system

    if damping_frequency is None:
        damping_frequency = getattr(scenario, "damping_frequency", None)
    system, ref_hz = equivalent_system(system, damping_frequency)
    if forcing is None:
        try:
            from .forcing import build_forcing
        except ImportError:  # pragma: no cover - until the forcing module is merged
            raise AnalysisError("no forcing is available: pass forcing=...") from None
        forcing = build_forcing(model, system, scenario)
    setup = Setup(system, scenario, forcing)
    if method == "auto":
        method = "bdf" if setup.laws.any else "linear"
    if method in ("linear", "exact", "newmark"):
        if setup.laws.any:
            raise ModelError("method 'linear' needs a linear model: elements "
                             + ", ".join(repr(n) for n in setup.laws.names[:5])
                             + " have nonlinear laws (use 'bdf' or 'auto')")
        from . import exact
        from .linear import integrate_linear

        if method == "exact" and not exact.usable(setup):
            raise ModelError(f"method 'exact' needs a linear train of at most "
                             f"{exact.EXACT_MAX} coordinates, every one with inertia "
                             "(use 'linear')")
        if method == "exact" or (method == "linear" and exact.usable(setup)):
            out = exact.integrate_exact(setup, rtol=rtol, atol=atol, progress=progress)
        else:
            out = integrate_linear(setup, rtol=rtol, atol=atol, progress=progress)
            out.setdefault("stats", {})["scheme"] = "newmark"
    elif method == "cvode":
        from .cvode import _integrate_cvode

        out = _integrate_cvode(setup, rtol=rtol, atol=atol, progress=progress)
    else:
        from .nonlinear import integrate_bdf

        out = integrate_bdf(setup, rtol=rtol, atol=atol, progress=progress,
                            method=method)
    result = _result(setup, out)
    if ref_hz:
        result.solver_stats["damping_reference_hz"] = ref_hz
    return result


def _result(setup: Setup, out: dict) -> TransientResult:
    """The TransientResult from an integrator's coordinate histories."""
    s = setup.system
    Q, V = out["q"], out["v"]
    theta = Q if setup.T_identity else _rows_times(Q, setup.T)
    omega = V if setup.T_identity else _rows_times(V, setup.T)
    e_k = setup.kinetic(V[-1]) - setup.kinetic(V[0])
    e_s = setup.strain(Q[-1]) - setup.strain(Q[0])
    e_in = float(out["input_j"])
    e_d = float(out["dissipated_j"])
    energy = {"input_j": e_in, "kinetic_j": float(e_k), "strain_j": float(e_s),
              "dissipated_j": e_d, "residual_j": float(e_in - e_k - e_s - e_d)}
    result = TransientResult(
        scenario=getattr(setup.scenario, "name", ""), time_s=setup.t_out,
        stations=tuple(s.stations), angle_rad=theta, speed_rad_s=omega,
        elements=tuple(s.element_names), torque_n_m=out["torque"], energy=energy,
        solver=out["solver"], reference_station=s.train.reference_station,
        speed_ratio=np.asarray(s.speed_ratio, float), events=tuple(out.get("events", ())))
    # the integrator's further figures (function and Jacobian evaluations, LU
    # decompositions, events; the linear step), outside the JSON contract of ``solver``
    object.__setattr__(result, "solver_stats", dict(out.get("stats", {})))
    return result


__all__ = ["simulate", "Setup", "element_torque"]
