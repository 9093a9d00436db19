"""Acceptance criteria and verdicts.

Each criterion (one module per family) is a frozen dataclass with SI fields and a
``check(response, train) -> list[Verdict]`` method that calls pure array functions (tested on
hand-made arrays).  :data:`CRITERIA` registers them by the ``type`` a ``[[limit]]`` table
gives; :func:`assess` runs the limits of a model against a forced response.

========================  =========================================================
type                      criterion
========================  =========================================================
``angle``                 :class:`AngleLimit` -- angle per order or synthesised,
                          absolute or vibratory (without the rolling part)
``twist``                 :class:`TwistLimit` -- twist between two stations
``stress``                :class:`StressLimit` -- shear stress per order / combined
``dema``                  DEMA's 5,000 psi per order, 7,000 psi combined
``uts_goodman``           :class:`GoodmanLimit` -- endurance from UTS, Goodman
``iacs_m68``              :class:`IacsM68Limit` -- UR M68 tau_C, tau_T, barred ranges
``coupling``              :class:`CouplingLimit` -- T_KW, P_KW, T_Kmax
``gear``                  :class:`GearLimit` -- mesh dynamic vs rated and transmitted
``heat``                  :class:`HeatLimit` -- dissipated power of an element
========================  =========================================================

Campbell separation margins enter the same table (:func:`margin_verdicts`).  Without a
``range`` a limit is judged over the ``[operating] range`` (its ``speeds`` key, or
``assess(..., speeds="sweep")``, asks for the whole sweep instead).
"""

from __future__ import annotations

from .angle import CRANK_FRONT_END, AngleLimit, TwistLimit, angle_parts, twist_between
from .base import (
    Series,
    Verdict,
    Verdicts,
    exceedance_intervals,
    synthesised_amplitude,
    verdict_from_curve,
    worst_point,
)
from .classification import CK_FACTORS, IacsM68Limit, m68_size_factor, m68_tau_c, m68_tau_t
from .coupling import CouplingLimit
from .endurance import GoodmanLimit, goodman_allowable, shear_endurance
from .gear import GearLimit
from .heat import HeatLimit
from .separation import margin_verdicts
from .stress import DEMA_COMBINED, DEMA_PER_ORDER, PSI, StressLimit, dema

#: Criteria by the ``type`` of a ``[[limit]]`` table.  ``dema`` builds a StressLimit.
CRITERIA = {
    "angle": AngleLimit,
    "stress": StressLimit,
    "dema": StressLimit,
    "uts_goodman": GoodmanLimit,
    "iacs_m68": IacsM68Limit,
    "coupling": CouplingLimit,
    "gear": GearLimit,
    "twist": TwistLimit,
    "heat": HeatLimit,
}


def assess(model, response=None, limits=None, *, campbell=None,
           speeds: str | None = None) -> Verdicts:
    """Check a forced response and the Campbell margins against every criterion.

    Parameters
    ----------
    model : Model
        The model; its ``limits`` are used unless ``limits`` is given, its
        ``[operating] range`` is the default speed window of the limits.
    response : ResponseResult, optional
        Forced response (``torsion.analysis.forced``) of that model; without it only
        the separation margins are assessed.
    limits : sequence of criteria, optional
        Criteria to use instead of ``model.limits``.
    campbell : CampbellResult or bool, optional
        Separation margins to include: a result of
        :func:`torsion.analysis.campbell.campbell`; ``None`` (default) computes it when
        the model has an ``[operating] range`` and excitation orders; ``False``: none.
    speeds : str, optional
        ``"sweep"``: judge every limit without its own ``range`` over every speed
        analysed, whatever its ``speeds`` key says (the user asks for the whole sweep);
        default each limit's ``speeds`` (``"operating"``: the ``[operating] range``).

    Returns
    -------
    Verdicts
        The significant separation margins (:func:`margin_verdicts`), then one or more
        rows per limit, in the order of the limits.
    """
    if speeds not in (None, "sweep", "operating"):
        raise ValueError(f"speeds must be 'sweep' or 'operating', got {speeds!r}")
    rows = []
    if campbell is None:
        campbell = _campbell_of(model)
    if campbell is not None and campbell is not False:
        rows.extend(margin_verdicts(campbell))
    if response is not None:
        op_range = getattr(getattr(model, "operating", None), "range", None)
        for lim in (model.limits if limits is None else limits):
            judged = judged_limit(lim, op_range, speeds)
            where = ("limit range" if getattr(lim, "range", None) is not None else
                     "operating range" if judged is not lim else "sweep")
            for r in judged.check(response, model.train):
                r.extras.setdefault("speeds", where)
                rows.append(r)
    return Verdicts(model.train.name, tuple(rows))


def judged_limit(lim, operating_range, speeds: str | None = None):
    """The limit with the speed window it is judged over.

    Parameters
    ----------
    lim : criterion
        A limit (with ``range`` and, optionally, ``speeds``).
    operating_range : (float, float) or None
        The model's ``[operating] range``, rad/s.
    speeds : str, optional
        ``"sweep"`` or ``"operating"`` to override the limit's own ``speeds``.

    Returns
    -------
    criterion
        ``lim`` itself if it has a ``range``, or judges the whole sweep; else a copy with
        ``range = operating_range``.
    """
    from dataclasses import replace

    mode = speeds or getattr(lim, "speeds", "operating")
    if getattr(lim, "range", None) is not None or mode == "sweep" or operating_range is None:
        return lim
    if "range" not in getattr(lim, "__dataclass_fields__", {}):
        return lim  # a criterion of your own without a speed window
    return replace(lim, range=tuple(operating_range))


def _campbell_of(model):
    """The model's Campbell result when it has an operating range and orders, else None."""
    op = getattr(model, "operating", None)
    if op is None or op.range is None:
        return None
    if not model.excitations and op.orders is None:
        return None
    from ..analysis.campbell import campbell
    from ..errors import TorsionError

    try:
        return campbell(model)
    except TorsionError:
        return None


def response_dict(model, response) -> dict:
    """The response's JSON (``response.to_dict()``) with its ``verdicts`` list added.

    Parameters
    ----------
    model : Model
        The model whose margins and ``limits`` are assessed.
    response : ResponseResult
        Its forced response.

    Returns
    -------
    dict
        ``speeds_rpm``, ``stations``, ``elements`` ... and ``verdicts`` (see
        :meth:`Verdicts.to_dict`): the separation margins and the limits' rows.
    """
    d = response.to_dict()
    d["verdicts"] = assess(model, response).to_dict()
    return d


__all__ = [
    "CK_FACTORS", "CRANK_FRONT_END", "CRITERIA", "DEMA_COMBINED", "DEMA_PER_ORDER", "PSI",
    "AngleLimit", "CouplingLimit", "GearLimit", "GoodmanLimit", "HeatLimit", "IacsM68Limit",
    "Series", "StressLimit", "TwistLimit", "Verdict", "Verdicts", "angle_parts", "assess",
    "dema", "exceedance_intervals", "judged_limit", "margin_verdicts", "response_dict",
    "twist_between",
    "goodman_allowable", "m68_size_factor", "m68_tau_c", "m68_tau_t", "shear_endurance",
    "synthesised_amplitude", "verdict_from_curve", "worst_point",
]
