"""Forced response of a whole model: speeds and orders from ``[operating]``, loads from
the excitation sources, damping from ``[damping]`` -- what ``torsion response`` runs."""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError
from ..units import RPM
from .forced import ResponseResult, harmonic_response


def run_response(model, *, sweep: str | None = None, orders: str | None = None,
                 points: int | None = None, method: str = "direct") -> ResponseResult:
    """Evaluate the model's excitation over its speed grid and solve the response.

    Parameters
    ----------
    model : Model
        With ``operating`` (or ``sweep`` given) and periodic ``excitations``.
    sweep : str, optional
        ``"LO:HI"`` in rpm, overriding ``[operating] sweep``.
    orders : str, optional
        Comma-separated orders to keep (overriding ``[operating] orders``); an order no
        source produces is kept with zero amplitude.
    points : int, optional
        Number of speeds, overriding ``[operating] points``.
    method : str, optional
        ``"direct"`` or ``"modal"``.

    Returns
    -------
    ResponseResult
    """
    from ..assembly.system import assemble
    from ..excitation import evaluate
    from ..excitation.cli_options import operating_from_options

    op = operating_from_options(model.operating, sweep, None, None, orders)
    if op is None:
        raise AnalysisError(f"{model.source or model.name}: no speeds to analyse: add "
                            "[operating] sweep = [\"LO rpm\", \"HI rpm\"] or give --sweep")
    if points is not None:
        op = op.replace(points=points)
    if not model.excitations:
        raise AnalysisError(f"{model.source or model.name}: the model has no "
                            "[[excitation]], so there is nothing to respond to")
    system = assemble(model.train, model.damping)
    speeds = op.speed_grid()
    load = evaluate(model, system, speeds)
    if op.orders is not None:
        load = _select_orders(load, np.asarray(op.orders, float))
    if load.orders.size == 0:
        raise AnalysisError(f"{model.source or model.name}: the excitation sources give no "
                            "periodic order")
    return harmonic_response(system, load, damping=model.damping, method=method,
                             model=model.name)


def _select_orders(load, wanted):
    from ..excitation.base import HarmonicLoad

    tq = np.zeros(load.torque.shape[:1] + (wanted.size,) + load.torque.shape[2:], complex)
    for j, o in enumerate(wanted):
        hit = np.flatnonzero(np.abs(load.orders - o) < 1e-9)
        if hit.size:
            tq[:, j] = load.torque[:, hit[0]]
    return HarmonicLoad(load.speeds, wanted, tq, load.stations, load.mean,
                        tuple(f"{o:g}" for o in wanted))


def verdicts(model, result) -> list:
    """Verdicts of the criteria module on a response, as JSON-ready dicts.

    The hook between ``torsion response --json`` and :mod:`torsion.criteria`: until that
    module provides ``assess(model, result)`` the list is empty.

    Parameters
    ----------
    model : Model
        The model (its ``limits``).
    result : ResponseResult
        The response.

    Returns
    -------
    list of dict
    """
    try:
        from ..criteria import assess
    except ImportError:
        return []
    return [v.to_dict() if hasattr(v, "to_dict") else v for v in assess(model, result)]


def response_text(result: ResponseResult) -> str:
    """A plain-text summary: largest synthesised amplitudes and where they occur.

    Parameters
    ----------
    result : ResponseResult
        The response.

    Returns
    -------
    str
    """
    rpm = result.speeds_rpm
    lines = [f"Forced response of {result.model!r} ({result.method}): {rpm.size} speeds "
             f"{rpm[0]:g}..{rpm[-1]:g} rpm, {result.orders.size} orders "
             f"({', '.join(f'{o:g}' for o in result.orders[:12])}"
             f"{', ...' if result.orders.size > 12 else ''})",
             "Largest synthesised amplitudes (half peak-to-peak over the cycle):",
             f"{'station':<20}{'angle deg':>12}{'at rpm':>10}"]

    def worst(a):
        a = np.where(np.isfinite(a), a, -np.inf)
        i = int(np.argmax(a))
        return (a[i], rpm[i]) if np.isfinite(a[i]) else (np.nan, np.nan)

    ang = result.synthesis("angle").amplitude
    for j, n in enumerate(result.stations):
        v, at = worst(ang[:, j])
        lines.append(f"{n:<20}{np.degrees(v):>12.4g}{at:>10.5g}")
    tq = result.synthesis("torque").amplitude
    st = result.synthesis("stress").amplitude
    heat = np.nansum(result.heat, axis=1)
    lines.append(f"{'element':<20}{'torque N m':>12}{'at rpm':>10}{'stress MPa':>12}"
                 f"{'heat W':>10}")
    for j, n in enumerate(result.elements):
        v, at = worst(tq[:, j])
        s, _ = worst(st[:, j])
        h, _ = worst(heat[:, j])
        lines.append(f"{n:<20}{v:>12.4g}{at:>10.5g}"
                     f"{(s / 1e6 if np.isfinite(s) else float('nan')):>12.4g}{h:>10.4g}")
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
                     f"reference shaft at {rpm[i]:g} rpm): no load torque absorbs the "
                     "driver's, so mean_torque is that of an accelerating train")
    if np.isnan(result.angle[0]).all() and result.speeds[0] == 0:
        lines.append(f"(at {0:g} rpm the free train has no bounded response: shown as NaN)")
    _ = RPM
    return "\n".join(lines)
