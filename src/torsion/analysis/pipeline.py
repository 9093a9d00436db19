"""One analysis pipeline: a model assembled once, each analysis computed once.

:class:`Analysis` holds no physics.  It calls the public free functions
(:func:`torsion.assemble`, :func:`torsion.natural_modes`, :func:`torsion.campbell`,
:func:`torsion.analysis.response_run.response_over`, :func:`torsion.assess`) with one
:class:`~torsion.assembly.system.System` and keeps every result, so the HTML report and
every ``torsion`` command that needs several results (the report needs modes, the
Campbell diagram, the forced response and the verdicts, which need the Campbell
diagram again) compute each one once.  In the spirit of PyBaMM's ``Simulation`` and
pvlib's ``ModelChain``; the free functions stay the reference API.

It takes typed values (an :class:`~torsion.excitation.Operating`, SI units); the
command line parses its options into those (``torsion.cli``).
"""

from __future__ import annotations

from functools import cached_property

from .campbell import SIGNIFICANCE

_SPEEDS = (None, "sweep", "operating")


class Analysis:
    """A model's analyses: assembled once, each result computed on first use and kept.

    Parameters
    ----------
    model : Model
        The model (``torsion.load_model`` or built in Python).
    operating : Operating, optional
        Speeds, operating range, margin and orders to use instead of the model's
        ``[operating]`` (for the Campbell diagram, the forced response and the speed
        window of the limits).
    damping : object, optional
        System-level damping to use instead of the model's ``[damping]`` (in the
        assembled system, so in the modes and the forced response alike).
    method : {"direct", "modal"}, optional
        Forced-response solver (:func:`torsion.harmonic_response`).
    speeds : {None, "sweep", "operating"}, optional
        Speed window of the limits without their own ``range``: ``"sweep"`` judges
        every speed analysed; default each limit's ``speeds`` key (the operating range),
        as :func:`torsion.assess`.

    Attributes
    ----------
    model : Model
        The model (with ``operating`` replaced when one was given).
    operating : Operating or None
        The speeds analysed.

    Examples
    --------
    >>> import torsion
    >>> a = torsion.Analysis(torsion.load_model("example:turbine-generator"))
    >>> round(float(a.modes().frequency_hz[0]), 2)
    16.27
    >>> a.modes() is a.modes()          # computed once
    True
    >>> a.system is a.system            # assembled once
    True
    """

    def __init__(self, model, *, operating=None, damping=None, method: str = "direct",
                 speeds: str | None = None):
        if speeds not in _SPEEDS:
            raise ValueError(f"speeds must be 'sweep' or 'operating', got {speeds!r}")
        if method not in ("direct", "modal"):
            raise ValueError(f"method must be 'direct' or 'modal', got {method!r}")
        if operating is not None and operating is not model.operating:
            from dataclasses import replace

            model = replace(model, operating=operating)
        self.model = model
        self.operating = model.operating
        self.damping = model.damping if damping is None else damping
        self.method = method
        self.speeds = speeds
        self._results: dict = {}

    def __repr__(self) -> str:
        done = ", ".join(sorted({k[0] for k in self._results} - {"kept"})) or "nothing"
        return f"Analysis({self.model.train.name!r}; computed: {done})"

    # ------------------------------------------------------------------ cache
    def _once(self, key, compute):
        """``compute()`` the first time ``key`` is asked for; its result (or its
        error, raised again) afterwards."""
        if key not in self._results:
            try:
                self._results[key] = (True, compute())
            except Exception as exc:
                self._results[key] = (False, exc)
        ok, value = self._results[key]
        if not ok:
            raise value
        return value

    # --------------------------------------------------------------- analyses
    @cached_property
    def system(self):
        """The assembled system, ``torsion.assemble(model.train, damping)`` (built once):
        the modes, the Campbell diagram and the forced response see the same damping,
        the parts' own and the system-level ``[damping]`` (Rayleigh, modal).

        Returns
        -------
        System
        """
        from ..assembly.system import assemble

        return assemble(self.model.train, self.damping)

    def mass_elastic(self):
        """The resolved mass-elastic table (:func:`torsion.mass_elastic`).

        Returns
        -------
        MassElasticTable
        """
        from .mass_elastic import mass_elastic

        return self._once(("mass_elastic",), lambda: mass_elastic(self.system))

    def modes(self, count: int | None = None, *, method: str = "eigen",
              damped: bool | None = None, speed: float | None = None):
        """Natural frequencies and mode shapes, once per set of arguments.

        Parameters
        ----------
        count : int, optional
            Number of lowest elastic modes (default: as :func:`torsion.natural_modes`).
        method : {"eigen", "holzer", "tmm"}, optional
            Eigen-analysis, Holzer's method or transfer matrices
            (:func:`torsion.analysis.methods.modes_by`).
        damped : bool, optional
            Complex modes for the damping ratios (default: as
            :func:`torsion.natural_modes`); ``False``: the modal approximation.
        speed : float, optional
            Reference speed, rad/s, at which a speed-dependent stiffness (a pendulum
            absorber's) is evaluated (default below; ignored without one).

        Returns
        -------
        ModeResult
            A train with speed-dependent stiffness (pendulum absorbers) at
            :func:`torsion.assembly.speed.modal_speed`: the top of the operating range
            (of the sweep without one; standstill without ``[operating]``).
        """
        def compute():
            from ..assembly.speed import modal_speed

            auto = modal_speed(self.model, system=self.system)  # None: nothing depends
            sp = None if auto is None else (auto if speed is None else speed)
            if method == "eigen":
                from .modal import natural_modes

                return natural_modes(self.system, count=count, damped=damped, speed=sp)
            from ..assembly.speed import system_at_speed
            from .methods import modes_by

            system = self.system if sp is None else system_at_speed(self.system, sp)
            return modes_by(method, system, count=count, damped=damped)

        return self._once(("modes", count, method, damped, speed), compute)

    def campbell(self, *, count: int | None = None, significance: float = SIGNIFICANCE):
        """Campbell diagram, critical speeds and separation margins
        (:func:`torsion.campbell` over :attr:`operating`), once per set of arguments.

        Parameters
        ----------
        count : int, optional
            Number of lowest elastic modes (default: all, at most 20).
        significance : float, optional
            Relative strength from which a crossing is significant.

        Returns
        -------
        CampbellResult

        Raises
        ------
        AnalysisError
            Without an operating sweep, or without any order.
        """
        from .campbell import campbell

        return self._once(("campbell", count, significance),
                          lambda: campbell(self.model, self.system, self.operating,
                                           count=count, significance=significance))

    def response(self, operating=None, *, orders_where: str | None = None):
        """The steady-state forced response over the speed grid
        (:func:`torsion.analysis.response_run.response_over`), once per ``operating``.

        Parameters
        ----------
        operating : Operating, optional
            Speeds and orders of this response only (default :attr:`operating`); the
            Campbell margins and limit windows of :meth:`verdicts` stay those of
            :attr:`operating`.
        orders_where : str, optional
            Where ``operating.orders`` came from, named when an order has no source
            (default: the model's ``[operating] orders``).

        Returns
        -------
        ResponseResult

        Raises
        ------
        AnalysisError
            Without speeds, without excitation, or when no periodic order remains.
        """
        from .response_run import response_over

        op = self.operating if operating is None else operating

        def compute():
            result = response_over(self.model, op, system=self.system,
                                   damping=self.damping, method=self.method,
                                   orders_where=orders_where)
            from ..criteria.angle import system_of

            system_of(result, self.model.train, self.system)  # the limits' checks use it
            return result

        try:
            hash(op)
            key = op
        except TypeError:       # an operating of your own that is not hashable
            self._results.setdefault(("kept", id(op)), (True, op))  # keeps its id unique
            key = ("id", id(op))
        return self._once(("response", key, orders_where), compute)

    def scenario(self, name: str | None = None, where: str = "scenario"):
        """One of the model's ``[[scenario]]`` tables, by name.

        Parameters
        ----------
        name : str, optional
            The scenario's name; default: the model's only scenario.
        where : str, optional
            Named in the error (e.g. ``"option --scenario"``).

        Returns
        -------
        Scenario

        Raises
        ------
        ModelError
            When the model has no scenario, when ``name`` is not one of them (with the
            closest name), or when ``name`` is None and there are several.
        """
        from ..errors import ModelError, did_you_mean

        scenarios = tuple(getattr(self.model, "scenarios", ()) or ())
        src = self.model.source or self.model.name
        if not scenarios:
            raise ModelError(f"{src}: the model has no [[scenario]]: add one (name, "
                             "duration, sample_rate; docs/model-format-scenario.md) to "
                             "simulate it")
        names = [s.name for s in scenarios]
        if name is None:
            if len(scenarios) == 1:
                return scenarios[0]
            raise ModelError(f"{src}: the model has {len(scenarios)} scenarios; give "
                             f"{where} NAME, one of " + ", ".join(names))
        for s in scenarios:
            if s.name == name:
                return s
        raise ModelError(f"{where} {name!r}: no such scenario in {src}"
                         + did_you_mean(name, names) + "; scenarios: " + ", ".join(names))

    def simulate(self, scenario=None, **options):
        """A time-domain simulation of one scenario
        (:func:`torsion.analysis.transient.simulate.simulate` with this analysis's
        assembled system), once per scenario and options.

        Parameters
        ----------
        scenario : Scenario or str, optional
            The scenario, or its name in the model (default: the model's only one).
        **options
            ``rtol``, ``atol``, ``method``, ``progress``, ``forcing`` (see ``simulate``).

        Returns
        -------
        TransientResult

        Raises
        ------
        ModelError
            For a scenario the model does not have (:meth:`scenario`).
        """
        if scenario is None or isinstance(scenario, str):
            scenario = self.scenario(scenario)

        def compute():
            try:
                from .transient.simulate import simulate
            except ImportError as exc:      # a partial installation
                from ..errors import AnalysisError

                raise AnalysisError(f"time-domain simulation is not available: {exc}"
                                    ) from None
            if getattr(self.model, "rotor", None) is not None:  # flexure + torsion
                from ..rotor.coupled_sim import simulate_coupled

                return simulate_coupled(self.model, scenario, **options)
            return simulate(self.model, scenario, system=self.system, **options)

        try:
            key = ("simulate", scenario, tuple(sorted(options.items())))
            hash(key)
        except TypeError:       # a scenario or forcing that is not hashable: by identity
            self._results.setdefault(("kept", id(scenario)), (True, scenario))
            key = ("simulate", id(scenario), tuple(sorted(
                (k, id(v)) for k, v in options.items())))
        return self._once(key, compute)

    # ------------------------------------------------------- lateral rotor
    @cached_property
    def lateral_rotor(self):
        """The model's lateral rotor with its broadband dampers' rings on their hubs
        (:func:`torsion.rotor.parts.lateral_rotor`), or None without ``[[disk]]``s.

        Returns
        -------
        LateralRotor or None
        """
        from ..rotor.parts import lateral_rotor

        return lateral_rotor(self.model)

    def _rotor(self):
        if self.lateral_rotor is None:
            from ..errors import AnalysisError

            raise AnalysisError("the model has no lateral rotor ([[disk]], [[beam]], "
                                "[[bearing]]; docs/rotor.md)")
        return self.lateral_rotor

    def lateral_modes(self, speed: float = 0.0, count: int | None = None, *,
                      heavily_damped: bool = False):
        """Lateral modes with forward/backward whirl at a spin speed
        (:func:`torsion.rotor.modes.lateral_modes` of :attr:`lateral_rotor`), once per
        arguments.

        Parameters
        ----------
        speed : float, optional
            Spin speed, rad/s.
        count : int, optional
            Number of lowest modes (default all).
        heavily_damped : bool, optional
            Also the roots with a damping ratio of 1/sqrt(2) or more.

        Returns
        -------
        list of dict
        """
        from ..rotor.modes import lateral_modes

        return self._once(("lateral_modes", float(speed), count, heavily_damped),
                          lambda: lateral_modes(self._rotor(), speed, count,
                                                heavily_damped))

    def lateral_speeds(self, points: int, mode: int):
        """The default speed grid of the lateral analyses: the ``[operating]`` sweep,
        else 0 to 1.5 times the ``mode``-th lateral frequency at rest, rad/s.

        Parameters
        ----------
        points : int
            Number of speeds.
        mode : int
            The lateral mode (1-based) whose frequency sets the top without a sweep.

        Returns
        -------
        numpy.ndarray
        """
        import numpy as np

        if self.model.operating is not None:
            return np.linspace(*self.model.operating.sweep, points)
        f = self.lateral_modes(0.0, mode)[-1]["frequency_hz"]
        return np.linspace(0.0, 1.5 * 2 * np.pi * f, points)

    def lateral_campbell(self, speeds, count: int = 6):
        """The lateral Campbell diagram and critical speeds over a speed grid
        (:func:`torsion.rotor.campbell.lateral_campbell_diagram`), once per grid.

        Parameters
        ----------
        speeds : array_like
            Spin speeds, rad/s, increasing.
        count : int, optional
            Number of whirl lines.

        Returns
        -------
        LateralCampbell
        """
        from ..rotor.campbell import lateral_campbell_diagram

        grid = tuple(float(v) for v in speeds)
        return self._once(("lateral_campbell", grid, count),
                          lambda: lateral_campbell_diagram(self._rotor(), grid, count))

    def unbalance_response(self, speeds):
        """The steady unbalance response over a speed grid
        (:func:`torsion.rotor.unbalance.unbalance_response`), once per grid.

        Parameters
        ----------
        speeds : array_like
            Spin speeds, rad/s.

        Returns
        -------
        UnbalanceResponse
        """
        from ..rotor.unbalance import unbalance_response

        grid = tuple(float(v) for v in speeds)
        return self._once(("unbalance_response", grid),
                          lambda: unbalance_response(self._rotor(), grid))

    def margins_campbell(self):
        """The Campbell result whose separation margins :meth:`verdicts` include.

        As :func:`torsion.assess`: the default :meth:`campbell` when the operating has
        a ``range`` and there are orders (excitation sources or ``orders``), else None;
        None also when that Campbell diagram cannot be made.

        Returns
        -------
        CampbellResult or None
        """
        from ..errors import TorsionError

        op = self.operating
        if op is None or op.range is None:
            return None
        if not self.model.excitations and op.orders is None:
            return None
        try:
            return self.campbell()
        except TorsionError:
            return None

    def verdicts(self, response=None):
        """Every check: the separation margins and each ``[[limit]]``
        (:func:`torsion.assess`), once per response.

        Parameters
        ----------
        response : ResponseResult or False, optional
            The forced response to judge; default :meth:`response` (only the margins
            when the model has none); ``False``: only the margins.

        Returns
        -------
        Verdicts
        """
        from ..criteria import assess
        from ..errors import AnalysisError

        if response is None:
            try:
                response = self.response()
            except AnalysisError:
                response = None
        elif response is False:
            response = None
        key = ("verdicts", id(response))

        def compute():
            camp = self.margins_campbell()
            # keep the response alive with its verdicts: the key is its id
            return response, assess(self.model, response,
                                    campbell=False if camp is None else camp,
                                    speeds=self.speeds)

        return self._once(key, compute)[1]


def analysis_of(model_or_analysis, **options) -> Analysis:
    """``model_or_analysis`` if it is an :class:`Analysis`, else ``Analysis(model,
    **options)``.

    Parameters
    ----------
    model_or_analysis : Model or Analysis
        What a report section or command was given.
    **options
        Options of :class:`Analysis` for a new one.

    Returns
    -------
    Analysis
    """
    if isinstance(model_or_analysis, Analysis):
        return model_or_analysis
    return Analysis(model_or_analysis, **options)
