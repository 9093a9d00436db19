"""Forced response of a whole model: speeds and orders from ``[operating]``, loads from
the excitation sources, damping from ``[damping]`` -- what ``torsion response`` runs."""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError
from ..units import RPM
from .forced import ResponseResult, harmonic_response


def run_response(model, *, operating=None, points: int | None = None,
                 method: str = "direct") -> ResponseResult:
    """Evaluate the model's excitation and loads over its speed grid and solve the response.

    Parameters
    ----------
    model : Model
        With ``operating`` (or ``operating`` given) and periodic ``excitations``.
    operating : Operating, optional
        Speeds and orders analysed, replacing the model's ``[operating]`` (e.g.
        ``model.operating.replace(sweep=(lo, hi))``, rad/s).  Its ``orders`` are kept
        (a typed order is the source order within 0.1 % of it,
        :func:`torsion.excitation.evaluation.match_orders`, so ``3.333`` is 10/3); an
        order no source produces is refused with the nearest one.
    points : int, optional
        Number of speeds, overriding the operating ``points``.
    method : str, optional
        ``"direct"`` or ``"modal"``.

    Returns
    -------
    ResponseResult
    """
    op = operating if operating is not None else model.operating
    if op is not None and points is not None:
        op = op.replace(points=points)
    where = None
    if op is not None and op.orders is not None:
        from_file = model.operating is not None and op.orders == model.operating.orders
        where = f"{model.source or model.name}: [operating] orders" if from_file else "orders"
    return response_over(model, op, method=method, orders_where=where)


def response_over(model, operating, *, system=None, damping=None, method: str = "direct",
                  orders_where: str | None = None) -> ResponseResult:
    """The forced response of a model over the speeds and orders of ``operating``.

    :func:`run_response` with typed values (what :class:`torsion.Analysis` calls).

    Parameters
    ----------
    model : Model
        With periodic ``excitations``.
    operating : Operating or None
        Speeds (``speed_grid()``) and, when ``orders`` is set, the orders kept; None:
        an error (no speeds to analyse).
    system : System, optional
        ``assemble(model.train, damping)`` (built if not given).
    damping : object, optional
        System-level damping (default ``model.damping``).
    method : str, optional
        ``"direct"`` or ``"modal"``.
    orders_where : str, optional
        Where ``operating.orders`` came from, for the error naming an order no source
        produces (default: the model's ``[operating] orders``).

    Returns
    -------
    ResponseResult
    """
    from ..assembly.system import assemble
    from ..excitation import evaluate

    op = operating
    if op is None:
        raise AnalysisError(f"{model.source or model.name}: no speeds to analyse: add "
                            "[operating] sweep = [\"LO rpm\", \"HI rpm\"] to the model "
                            "or pass operating=Operating(sweep=(lo, hi)) (rad/s)")
    if not model.excitations:
        raise AnalysisError(f"{model.source or model.name}: the model has no "
                            "[[excitation]], so there is nothing to respond to")
    if system is None:
        system = assemble(model.train, model.damping if damping is None else damping)
    speeds = op.speed_grid()
    load = evaluate(model, system, speeds, loads=True)
    if op.orders is not None:
        where = orders_where or f"{model.source or model.name}: [operating] orders"
        load = _select_orders(load, np.asarray(op.orders, float), where)
    if load.orders.size == 0:
        raise AnalysisError(f"{model.source or model.name}: the excitation sources give no "
                            "periodic order")
    result = harmonic_response(system, load,
                               damping=model.damping if damping is None else damping,
                               method=method, model=model.name)
    _check_finite(result, model)
    return result


def _check_finite(result, model) -> None:
    """Refuse a response that is not finite at any speed above zero.

    NaN marks a speed with no bounded response (0 rpm for a free train, a grid speed
    exactly on an undamped resonance); a result with no finite value at any speed
    above zero is not an answer but the sign of values too extreme to compute with.
    """
    moving = np.asarray(result.speeds) > 0
    if not moving.any():
        return
    for name in ("angle", "torque"):
        a = np.asarray(getattr(result, name))[moving]
        if a.size and not np.isfinite(a).reshape(a.shape[0], -1).all(axis=1).any():
            raise AnalysisError(f"{model.source or model.name}: the forced response "
                                f"({name}) is not finite at any speed: the model's "
                                "values are too extreme to compute with; check its "
                                "stiffnesses, inertias, damping and excitation")


def _select_orders(load, wanted, where="orders"):
    from ..errors import ModelError
    from ..excitation.base import HarmonicLoad
    from ..excitation.evaluation import ORDER_RTOL, match_orders

    matched, nearest = match_orders(wanted, load.orders)
    bad = np.flatnonzero(np.isnan(matched))
    if bad.size:
        o = wanted[bad[0]]
        near = (f"the nearest is {nearest[bad[0]]:.6g}" if np.isfinite(nearest[bad[0]])
                else "they give none")
        raise ModelError(f"{where}: no excitation source produces order {o:g} (within "
                         f"{ORDER_RTOL * 100:g} %); {near}")
    wanted = np.unique(matched)
    tq = np.zeros(load.torque.shape[:1] + (wanted.size,) + load.torque.shape[2:], complex)
    for j, o in enumerate(wanted):
        hit = np.flatnonzero(np.abs(load.orders - o) < 1e-9)
        if hit.size:
            tq[:, j] = load.torque[:, hit[0]]
    return HarmonicLoad(load.speeds, wanted, tq, load.stations, load.mean,
                        tuple(f"{o:g}" for o in wanted))


def verdicts(model, result, speeds: str | None = None) -> list:
    """Verdicts of the criteria module on a response, as JSON-ready dicts.

    The hook between ``torsion response --json`` and :mod:`torsion.criteria`: the
    separation margins and the rows of every limit (:func:`torsion.criteria.assess`).

    Parameters
    ----------
    model : Model
        The model (its ``limits`` and ``[operating]``).
    result : ResponseResult
        The response.
    speeds : str, optional
        ``"sweep"``: judge limits without a ``range`` over every speed analysed
        (``--all-speeds``); default their ``speeds`` key (the operating range).

    Returns
    -------
    list of dict
    """
    try:
        from ..criteria import assess
    except ImportError:
        return []
    return [v.to_dict() if hasattr(v, "to_dict") else v
            for v in assess(model, result, speeds=speeds)]


def counted_from_rpm(model, all_speeds: bool = False) -> float | None:
    """Lowest speed that sets a "largest" figure: the ``[operating] range``'s low edge.

    Parameters
    ----------
    model : Model
        The model (its ``operating``).
    all_speeds : bool, optional
        True: every speed counts (None is returned).

    Returns
    -------
    float or None
        rpm; None when every speed counts (no operating range, or ``all_speeds``).
    """
    op = getattr(model, "operating", None)
    if all_speeds or op is None or op.range is None:
        return None
    return float(op.range[0] / RPM)


def response_text(result: ResponseResult, from_rpm: float | None = None,
                  train=None) -> str:
    """A plain-text summary: largest synthesised amplitudes and where they occur.

    Parameters
    ----------
    result : ResponseResult
        The response.
    from_rpm : float, optional
        Only speeds from this one up set the "largest" figures (the operating range's
        low edge, :func:`counted_from_rpm`); default every speed.
    train : Train, optional
        The model's train: adds the largest *vibratory* angle (without the rolling,
        rigid-body part; :func:`torsion.criteria.angle_parts`) of every station.

    Returns
    -------
    str
        The tables, then a ``note:`` line for each of the result's ``notes`` (a pendulum
        absorber swinging beyond the small-swing model's range).
    """
    rpm = result.speeds_rpm
    counted = np.ones(rpm.shape, dtype=bool)
    if from_rpm is not None:
        counted = rpm >= from_rpm - 1e-9 * max(1.0, from_rpm)
        if not counted.any():
            counted[:] = True
            from_rpm = None
    lines = [f"Forced response of {result.model!r} ({result.method}): {rpm.size} speeds "
             f"{rpm[0]:g}..{rpm[-1]:g} rpm, {result.orders.size} orders "
             f"({', '.join(f'{o:g}' for o in result.orders[:12])}"
             f"{', ...' if result.orders.size > 12 else ''})",
             "Largest synthesised amplitudes (half peak-to-peak over the cycle)"
             + ("" if from_rpm is None or not (rpm < from_rpm).any() else
                f", from {from_rpm:g} rpm (the operating range; the "
                f"{int((~counted).sum())} speeds below it are not counted, "
                "--all-speeds counts them)") + ":",
             f"{'station':<20}{'angle deg':>12}{'at rpm':>10}"]

    def worst(a):
        a = np.where(np.isfinite(a) & counted, a, -np.inf)
        i = int(np.argmax(a))
        return (a[i], rpm[i]) if np.isfinite(a[i]) else (np.nan, np.nan)

    ang = result.synthesis("angle").amplitude
    vib = None
    if train is not None:
        from ..criteria.angle import angle_parts, synthesised_angles

        try:
            vib = synthesised_angles(result, angle_parts(result, train)[1])
        except AnalysisError:  # a response without every station: no split
            vib = None
    if vib is not None:
        lines[-1] += f"{'vibratory deg':>15}{'at rpm':>10}"
    for j, n in enumerate(result.stations):
        v, at = worst(ang[:, j])
        line = f"{n:<20}{np.degrees(v):>12.4g}{at:>10.5g}"
        if vib is not None:
            w, wat = worst(vib[:, j])
            line += f"{np.degrees(w):>15.4g}{wat:>10.5g}"
        lines.append(line)
    tq = result.synthesis("torque").amplitude
    st = result.synthesis("stress").amplitude
    heat = np.nansum(result.heat, axis=1)
    lines.append(f"{'element':<20}{'torque N m':>12}{'at rpm':>10}{'stress MPa':>12}"
                 f"{'heat W':>10}")
    no_stress = []
    for j, n in enumerate(result.elements):
        v, at = worst(tq[:, j])
        s, _ = worst(st[:, j])
        h, _ = worst(heat[:, j])
        if np.isfinite(s):
            stress = f"{s / 1e6:>12.4g}"
        else:   # no diameter (or a mesh): no stress, not a number that is not one
            stress = f"{'-':>12}"
            no_stress.append(n)
        lines.append(f"{n:<20}{v:>12.4g}{at:>10.5g}{stress}{h:>10.4g}")
    if no_stress:
        lines.append("(stress '-': no shaft 'diameter' to compute it from: "
                     + ", ".join(no_stress[:6]) + (", ..." if len(no_stress) > 6 else "")
                     + ")")
    if result.gears:
        g = result.synthesis("gear_torque").amplitude
        lines.append(f"{'gear mesh':<20}{'torque N m':>12}{'at rpm':>10}")
        for j, n in enumerate(result.gears):
            v, at = worst(g[:, j])
            lines.append(f"{n:<20}{v:>12.4g}{at:>10.5g}")
    net = result.net_mean_torque
    if net is not None and np.any(np.abs(net) > 0):
        i = int(np.argmax(np.abs(net)))
        lines.append(f"note: the mean torques do not balance (net {net[i]:.4g} N m on the "
                     f"reference shaft at {rpm[i]:g} rpm): the loads do not absorb the "
                     "drivers' torque (add a [[load]], e.g. law = \"balance\"), so "
                     "mean_torque is that of an accelerating train")
    lines += [f"note: {n}" for n in getattr(result, "notes", ())]
    if np.isnan(result.angle[0]).all() and result.speeds[0] == 0:
        lines.append(f"(at {0:g} rpm the free train has no bounded response: shown as NaN)")
    _ = RPM
    return "\n".join(lines)
