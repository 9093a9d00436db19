"""Helpers shared by the criteria: reading arrays out of a forced-response result."""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError, ModelError, did_you_mean
from .base import Verdict, speed_mask, verdict_from_curve


def bad_limit(lim, key: str, message: str) -> ModelError:
    """A ModelError about ``key`` of a limit (``bare`` and ``key`` kept for a file reader)."""
    exc = ModelError(f"{lim.type} limit, key {key!r}: {message}")
    exc.key, exc.bare = key, message
    return exc


def index_of(names, name: str, what: str) -> int:
    """Position of ``name`` in ``names`` or an AnalysisError naming the choices."""
    names = list(names)
    if name not in names:
        more = did_you_mean(name, names)
        raise AnalysisError(f"limit on {what} {name!r}: the response has no such {what}"
                            f"{more}; it has: {', '.join(names)}")
    return names.index(name)


def synthesis_amplitude(response, quantity: str, index: int) -> np.ndarray:
    """Synthesised amplitude (half peak-to-peak) of one item at every speed, SI."""
    return np.asarray(response.synthesis(quantity).amplitude, dtype=float)[:, index]


def per_order_verdict(item: str, criterion: str, unit: str, speeds_rpm, orders, per_order,
                      limit, window=None) -> Verdict:
    """Verdict on the largest single-order amplitude at each speed.

    Parameters
    ----------
    item, criterion, unit : str
        Row labels; ``unit`` is the SI unit.
    speeds_rpm : array_like, shape (n_s,)
        Speeds of the reference shaft, rpm.
    orders : array_like, shape (n_o,)
        Orders.
    per_order : array_like, shape (n_s, n_o)
        Amplitude of each order at each speed (>= 0), SI.
    limit : float
        The single-order limit, SI.
    window : (float, float), optional
        Speed range (rpm) where the limit applies.

    Returns
    -------
    Verdict
        With extra ``order``: the order of the worst amplitude.
    """
    amp = np.abs(np.asarray(per_order))
    env = amp.max(axis=1) if amp.shape[1] else np.zeros(amp.shape[0])
    v = verdict_from_curve(item, criterion, unit, speeds_rpm, env, limit,
                           mask=speed_mask(speeds_rpm, window),
                           series_label="largest single order")
    if v.speed_rpm is not None and amp.shape[1]:
        i = int(np.argmin(np.abs(np.asarray(speeds_rpm) - v.speed_rpm)))
        k = int(np.argmax(amp[i]))
        v.extras["order"] = float(np.asarray(orders)[k])
    return v


def rpm_window(window):
    """A speed window in rad/s as (low, high) rpm, or None."""
    if window is None:
        return None
    from ..units import RPM

    return (window[0] / RPM, window[1] / RPM)


def window_extra(window) -> dict:
    """JSON extra describing the speed window (rpm) of a limit."""
    return {} if window is None else {"range_rpm": [float(window[0]), float(window[1])]}
