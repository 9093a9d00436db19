"""The quantities a study computes of each case, from one :class:`torsion.Analysis`.

=============  ===========================================================  ======
quantity       value                                                        unit
=============  ===========================================================  ======
frequency      natural frequency of elastic mode ``mode`` (undamped)        Hz
min_margin     smallest separation margin of the significant crossings      %
               (of mode ``mode`` only, if given), Campbell over the
               model's ``[operating]``; +inf when no crossing is near
peak_angle     largest synthesised angle amplitude at station ``at``        rad
               (default: the largest station) over the speeds
peak_torque    largest synthesised dynamic torque in element ``at``         N*m
peak_stress    largest synthesised shear stress in element ``at``           Pa
heat           largest heat (mean power dissipated, summed over orders)     W
               in element ``at`` (default: the whole train's)
transient_     largest absolute torque in element ``at`` (default: the         N*m
peak_torque    largest element) in the time simulation of ``scenario``
transient_     range (max - min) of the relative speed of station ``at``       rad/s
speed_range    against the scenario's driven station (the reference station
               without a drive), speed ratios applied, over ``time`` (default:
               the whole run): seed 004's "range of the torsional vibration
               velocity"; default ``at``: the largest range of any station
=============  ===========================================================  ======

A transient metric simulates the scenario once per case
(:meth:`torsion.Analysis.simulate`, shared by the case's outputs that name the same
scenario): its cost is the simulation's, milliseconds to seconds a case (see
``docs/studies.md``), against well under a millisecond for a frequency.

"Over the speeds" is every speed of the sweep (``speeds = "sweep"``, the default), or
only those in the operating range (``speeds = "operating"``); ``points`` sets the number
of speeds.  A peak on the grid is refined by the vertex of the parabola through it and
its two neighbours (exact for a curve that is quadratic there; for a resonance sampled
at ``points`` speeds it removes most of the error of the nearest grid point).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import AnalysisError, ModelError
from ..units import short

#: Unit of each quantity's column (docs and the text summary).
UNITS = {"frequency": "Hz", "min_margin": "%", "peak_angle": "rad", "peak_torque": "N*m",
         "peak_stress": "Pa", "heat": "W", "transient_peak_torque": "N*m",
         "transient_speed_range": "rad/s"}


def _vertex(y: np.ndarray, k: int) -> float:
    """The height of the parabola through ``y[k-1], y[k], y[k+1]`` at its vertex
    (``y[k]`` at an end of the grid or where the three points are not a maximum)."""
    if k <= 0 or k >= len(y) - 1:
        return float(y[k])
    a, b, c = float(y[k - 1]), float(y[k]), float(y[k + 1])
    den = a - 2 * b + c
    if not den < 0:
        return b
    return b - (a - c) ** 2 / (8 * den)


def _speed_mask(analysis, op, output) -> np.ndarray | None:
    if output.speeds != "operating":
        return None
    if op.range is None:
        raise ModelError(f"{output.where}, key 'speeds': 'operating' needs an [operating] "
                         "range in the model")
    s = op.speed_grid()
    lo, hi = op.range
    return (s >= lo * (1 - 1e-12)) & (s <= hi * (1 + 1e-12))


def _pick(items, at, what, output) -> int | None:
    if at is None:
        return None
    if at not in items:
        from ..errors import did_you_mean

        raise ModelError(f"{output.where}, key 'at': no {what} {short(at)}"
                         f"{did_you_mean(at, items)}; {what}s: {', '.join(items)[:120]}")
    return items.index(at)


def compute(analysis, output) -> float:
    """One output quantity of one case.

    Parameters
    ----------
    analysis : torsion.Analysis
        The case's analysis (its results are computed once and shared by the outputs).
    output : torsion.study.file.Output
        What to compute.

    Returns
    -------
    float
        In the unit of :data:`UNITS`.

    Raises
    ------
    ModelError
        For a mode, station or element the model does not have.
    AnalysisError
        When the analysis cannot be made (no sweep, no excitation).
    """
    q = output.quantity
    if q.startswith("transient_"):
        return _transient(analysis, output)
    if q == "frequency":
        modes = analysis.modes(damped=False)
        if output.mode > len(modes):
            raise ModelError(f"{output.where}, key 'mode': the model has {len(modes)} "
                             f"elastic mode(s), not {output.mode}")
        return float(modes.frequency_hz[output.mode - 1])
    op = analysis.operating
    if op is None:
        raise AnalysisError(f"{output.where}: {q!r} needs speeds: the model has no "
                            "[operating] sweep")
    if q == "min_margin":
        camp = analysis.campbell()
        if camp.operating_range is None:
            raise AnalysisError(f"{output.where}: 'min_margin' needs an [operating] range "
                                "in the model")
        ms = [m.margin_percent for m in camp.margins if m.significant
              and (output.mode is None or m.mode == output.mode)]
        return float(min(ms)) if ms else math.inf
    op = _op(op, output)
    result = analysis.response(op)
    mask = _speed_mask(analysis, op, output)
    if q == "heat":
        j = _pick(list(result.elements), output.at, "element", output)
        if j is None:  # the whole train: elements, stations and modal damping
            y = result.dissipated_power.sum(axis=1)
        else:
            y = np.nansum(result.heat[:, :, j], axis=1)
    else:
        kind = {"peak_angle": "angle", "peak_torque": "torque", "peak_stress": "stress"}[q]
        syn = result.synthesis(kind)
        items = list(syn.items)
        j = _pick(items, output.at, "station" if kind == "angle" else "element", output)
        amp = syn.amplitude
        if j is None:
            y = np.nanmax(amp, axis=1) if amp.size else np.zeros(len(result.speeds))
        else:
            y = amp[:, j]
            if kind == "stress" and np.all(np.isnan(y)):
                raise ModelError(f"{output.where}, key 'at': {output.at!r} has no stress "
                                 "(a shaft needs a 'diameter')")
    y = np.asarray(y, dtype=float)
    if mask is not None:
        y = np.where(mask, y, -np.inf)
    if not np.any(np.isfinite(y)):
        return math.nan
    k = int(np.nanargmax(y))
    if mask is not None and not (0 < k < len(y) - 1 and mask[k - 1] and mask[k + 1]):
        return float(y[k])
    return _vertex(y, k)


def _transient(analysis, output) -> float:
    """A time-domain metric of one case (see the module's table)."""
    try:
        analysis.scenario(output.scenario)
    except ModelError as exc:
        raise ModelError(f"{output.where}, key 'scenario': {exc}") from None
    train = analysis.model.train
    if output.quantity == "transient_speed_range":      # before the (costly) simulation
        _pick(list(train.station_names), output.at, "station", output)
    else:
        _pick([c.name for c in train.connections], output.at, "element", output)
    res = analysis.simulate(output.scenario)
    t = np.asarray(res.time_s)
    sel = np.ones(len(t), dtype=bool)
    if output.time is not None:
        t0, t1 = output.time
        sel = (t >= t0 - 1e-12) & (t <= t1 + 1e-12)
        if not np.any(sel):
            raise ModelError(f"{output.where}, key 'time': no sample of scenario "
                             f"{output.scenario!r} (0 to {t[-1]:g} s) lies in "
                             f"[{t0:g}, {t1:g}] s")
    if output.quantity == "transient_peak_torque":
        j = _pick(list(res.elements), output.at, "element", output)
        y = np.abs(np.asarray(res.torque_n_m)[sel])
        return float(np.max(y) if j is None else np.max(y[:, j]))
    stations = list(res.stations)
    j = _pick(stations, output.at, "station", output)
    sc = analysis.scenario(output.scenario)
    ref = sc.drive.at if getattr(sc, "drive", None) is not None else res.reference_station
    r = stations.index(ref)
    w = np.asarray(res.speed_rad_s)[sel]
    ratio = np.asarray(res.speed_ratio, dtype=float)
    rel = w - np.outer(w[:, r] / ratio[r], ratio)
    rng = rel.max(axis=0) - rel.min(axis=0)
    return float(np.max(rng) if j is None else rng[j])


def _op(op, output):
    """The operating speeds of a response output (its own ``points``)."""
    if output.points is not None and output.points != op.points:
        return op.replace(points=output.points)
    return op


def check_outputs(analysis, outputs) -> tuple[str, ...]:
    """Compute every output once on the nominal model, so that a bad ``mode`` or
    ``at`` is one error before any case runs.

    Parameters
    ----------
    analysis : torsion.Analysis
        The nominal model's analysis.
    outputs : sequence of Output
        The study's outputs (and objective).

    Returns
    -------
    tuple of str
        The notes of the nominal model's forced responses (``ResponseResult.notes``:
        no damping, a pendulum swinging beyond the small-swing model), each once.
    """
    notes: dict = {}
    for o in outputs:
        compute(analysis, o)
        if o.quantity in ("peak_angle", "peak_torque", "peak_stress", "heat"):
            notes.update(dict.fromkeys(analysis.response(_op(analysis.operating, o)).notes))
    return tuple(notes)
