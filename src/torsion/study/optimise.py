"""Optimise studies (``kind = "optimise"``): the parameter values that minimise one
output quantity, global search first, then a local polish.

The parameters are searched within their bounds (``range`` or ``factor`` times the
nominal), each mapped to ``u`` in ``[0, 1]`` (on a log scale when the bounds are
positive and span a factor of 10 or more), so that parameters of very different size
weigh alike.  The global stage is scipy's :func:`~scipy.optimize.differential_evolution`
(default; ``seed`` the study's, ``iterations`` generations, no polish) or
:func:`~scipy.optimize.dual_annealing`; the local stage is bounded Nelder-Mead
(:func:`scipy.optimize.minimize`), derivative-free because a peak over speeds
(a minimax objective) has no gradient where two peaks are equal -- the optimum of a
tuned absorber.  Every objective value is one case: the model with the values set by
path and one :class:`torsion.Analysis` (:mod:`torsion.study.outputs`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import TorsionError

#: Bounds spanning at least this factor are searched on a log scale.
LOG_SPAN = 10.0
#: Most objective evaluations of the local stage.
LOCAL_EVALUATIONS = 600
#: Population size multiplier of differential evolution (scipy's ``popsize``).
POPSIZE = 10
#: Relative tolerance of the local stage on ``u`` (the scaled parameters).
XTOL = 1e-5


@dataclass(frozen=True, eq=False)
class OptimiseResult:
    """The outcome of an optimise study.

    Attributes
    ----------
    study : Study
        The study.
    best : dict of str to float
        ``path -> value`` (SI) of the best case found.
    objective : float
        The objective there (unit of its quantity, :data:`torsion.study.outputs.UNITS`).
    nominal_objective : float
        The objective of the nominal model.
    evaluations : int
        Objective evaluations (cases) of both stages.
    global_best : dict of str to float
        The best point of the global stage (before the polish).
    global_objective : float
        The objective there.
    elapsed : float
        Wall time, s.
    message : str
        The local optimiser's message.
    outputs : dict of str to float
        Every ``[[study.output]]`` at ``best``.
    notes : tuple of str
        Remarks on the nominal model's forced response (e.g. no damping), from
        :func:`torsion.study.outputs.check_outputs`.
    """

    study: object
    best: dict
    objective: float
    nominal_objective: float
    evaluations: int
    global_best: dict
    global_objective: float
    elapsed: float = 0.0
    message: str = ""
    outputs: dict = field(default_factory=dict)
    notes: tuple = ()

    def to_dict(self) -> dict:
        """JSON-ready dict: ``study``, ``kind``, ``best`` {path: value, SI},
        ``objective``, ``objective_quantity``, ``nominal_objective``, ``evaluations``,
        ``global`` (``best``, ``objective``), ``outputs`` (every output at ``best``),
        ``elapsed_s``, ``message``, ``notes``.

        Returns
        -------
        dict
        """
        o = self.study.objective
        return {"study": self.study.name, "kind": "optimise",
                "best": {k: float(v) for k, v in self.best.items()},
                "objective": _num(self.objective),
                "objective_quantity": o.quantity, "objective_at": o.at,
                "nominal_objective": _num(self.nominal_objective),
                "evaluations": int(self.evaluations),
                "global": {"method": self.study.method,
                           "best": {k: float(v) for k, v in self.global_best.items()},
                           "objective": _num(self.global_objective)},
                "outputs": {k: _num(v) for k, v in self.outputs.items()},
                "elapsed_s": float(self.elapsed), "message": self.message,
                "notes": list(self.notes)}


def _num(v):
    return float(v) if math.isfinite(v) else None


class Objective:
    """The objective of an optimise study as a function of the scaled parameters ``u``.

    Picklable (for parallel differential evolution).

    Parameters
    ----------
    model : Model
        The nominal model.
    study : Study
        The study.
    resolved : tuple of Resolved
        Its parameters with their bounds.
    """

    def __init__(self, model, study, resolved):
        self.model, self.study, self.resolved = model, study, resolved
        self.log = np.array([r.lo > 0 and r.hi / r.lo >= LOG_SPAN for r in resolved])
        self.lo = np.array([math.log(r.lo) if g else r.lo for r, g in zip(resolved, self.log,
                                                                           strict=True)])
        self.hi = np.array([math.log(r.hi) if g else r.hi for r, g in zip(resolved, self.log,
                                                                           strict=True)])

    def values(self, u) -> np.ndarray:
        """Parameter values (SI) of the scaled point ``u``.

        Parameters
        ----------
        u : array_like
            One number in [0, 1] per parameter.

        Returns
        -------
        numpy.ndarray
        """
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        x = self.lo + u * (self.hi - self.lo)
        return np.where(self.log, np.exp(x), x)

    def scaled(self, values) -> np.ndarray:
        """The scaled point of parameter values (the inverse of :meth:`values`).

        Parameters
        ----------
        values : array_like
            SI values.

        Returns
        -------
        numpy.ndarray
        """
        v = np.asarray(values, dtype=float)
        x = np.where(self.log, np.log(np.where(self.log, v, 1.0)), v)
        return (x - self.lo) / (self.hi - self.lo)

    def analysis(self, values):
        """The analysis of the model with ``values`` set.

        Parameters
        ----------
        values : array_like
            SI values, one per parameter.

        Returns
        -------
        torsion.Analysis
        """
        from ..analysis.pipeline import Analysis
        from .paths import set_values
        from .sampling import assignments

        m = set_values(self.model, assignments(self.resolved, values))
        return Analysis(m)

    def __call__(self, u) -> float:
        """The objective at the scaled point ``u`` (+inf where the case fails).

        Parameters
        ----------
        u : array_like
            One number in [0, 1] per parameter.

        Returns
        -------
        float
        """
        import warnings

        from .outputs import compute

        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            try:
                y = compute(self.analysis(self.values(u)), self.study.objective)
            except (TorsionError, np.linalg.LinAlgError):
                return math.inf
        return float(y) if math.isfinite(y) else math.inf


def optimise(model, study, *, workers: int | None = None) -> OptimiseResult:
    """Run an optimise study: global search, then a bounded local polish.

    Parameters
    ----------
    model : Model
        The nominal model.
    study : Study
        A study of ``kind = "optimise"``.
    workers : int, optional
        Local processes for the global stage (differential evolution only; default 1,
        this process).

    Returns
    -------
    OptimiseResult

    Raises
    ------
    ModelError
        For a path, mode, station or element the model does not have.
    """
    from scipy import optimize

    from ..analysis.pipeline import Analysis
    from .outputs import check_outputs, compute
    from .sampling import resolve

    if study.kind != "optimise":
        raise TorsionError(f"{study.source}: kind {study.kind!r} is not an optimisation")
    t0 = time.perf_counter()
    resolved = resolve(study, model)
    nominal = Analysis(model)
    notes = check_outputs(nominal, (study.objective, *study.outputs))
    f = Objective(model, study, resolved)
    counter = _Counted(f)
    n = len(resolved)
    bounds = [(0.0, 1.0)] * n
    if study.method == "dual_annealing":
        g = optimize.dual_annealing(counter, bounds, seed=study.seed,
                                    maxiter=study.iterations, no_local_search=True)
    else:
        kw = {}
        pool = None
        if workers is not None and workers > 1:
            from concurrent.futures import ProcessPoolExecutor

            pool = ProcessPoolExecutor(max_workers=workers)
            kw = {"workers": pool.map, "updating": "deferred"}
        try:
            g = optimize.differential_evolution(
                counter if pool is None else f, bounds, seed=study.seed,
                maxiter=study.iterations, popsize=POPSIZE, tol=1e-8, polish=False,
                init="sobol", **kw)
        finally:
            if pool is not None:
                pool.shutdown()
        if pool is not None:
            counter.count += int(g.nfev)
    u0 = np.clip(g.x, 0.0, 1.0)
    loc = optimize.minimize(counter, u0, method="Nelder-Mead", bounds=bounds,
                            options={"xatol": XTOL, "fatol": 1e-9 * max(abs(g.fun), 1.0),
                                     "maxfev": LOCAL_EVALUATIONS,
                                     "initial_simplex": _simplex(u0)})
    u = loc.x if loc.fun <= g.fun else u0
    best_val = float(min(loc.fun, g.fun))
    paths = [r.path for r in resolved]
    best = dict(zip(paths, (float(v) for v in f.values(u)), strict=True))
    a = f.analysis(f.values(u))
    outs = {o.name: compute(a, o) for o in study.outputs}
    return OptimiseResult(study, best, best_val, compute(nominal, study.objective),
                          counter.count, dict(zip(paths, (float(v) for v in f.values(u0)),
                                                  strict=True)),
                          float(g.fun), time.perf_counter() - t0, str(loc.message), outs,
                          notes)


def _simplex(u0) -> np.ndarray:
    """A small starting simplex around ``u0`` (2 % of each bound interval), inside
    ``[0, 1]``."""
    n = len(u0)
    s = np.tile(u0, (n + 1, 1))
    for k in range(n):
        step = 0.02 if u0[k] <= 0.98 else -0.02
        s[k + 1, k] += step
    return s


class _Counted:
    """The objective with a count of its calls."""

    def __init__(self, f):
        self.f, self.count = f, 0

    def __call__(self, u):
        self.count += 1
        return self.f(u)
