"""Peaks of a forced-response curve: :class:`Resonance` and the half-power method.

:meth:`torsion.analysis.forced_result.ResponseResult.resonances` finds every local
maximum of one quantity's curve against speed, refines it by a parabola through the
three highest grid points and measures its amplification factor ``Q`` by the
half-power method (the speeds where the curve falls to ``peak / sqrt(2)``, by linear
interpolation), so that ``1 / (2 Q)`` is the damping ratio the peak implies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..units import RPM


def _num(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


@dataclass(frozen=True, eq=False)
class Resonance:
    """A peak of a response curve.

    Attributes
    ----------
    order : float
        The order whose curve peaks.
    speed : float
        Critical speed (reference shaft), rad/s, refined by a parabola through the
        three highest grid points.
    amplitude : float
        Peak amplitude (unit of the quantity: rad, N*m or Pa).
    q_factor : float
        Amplification factor by the half-power method, ``speed / (speed_hi -
        speed_lo)`` where the curve falls to ``amplitude / sqrt(2)``; NaN if a
        half-power point lies outside the grid.
    speed_lo, speed_hi : float
        The half-power speeds, rad/s (NaN if outside the grid).
    """

    order: float
    speed: float
    amplitude: float
    q_factor: float
    speed_lo: float
    speed_hi: float

    @property
    def speed_rpm(self) -> float:
        """Critical speed, rpm."""
        return self.speed / RPM

    @property
    def frequency_hz(self) -> float:
        """Frequency of the resonance ``order * speed / 2 pi``, Hz."""
        return self.order * self.speed / (2 * math.pi)

    @property
    def damping_ratio(self) -> float:
        """``1 / (2 Q)``, the damping ratio the peak implies (light damping)."""
        return 1.0 / (2.0 * self.q_factor)

    def to_dict(self) -> dict:
        """Return a JSON-ready dict (NaN as None)."""
        return {"order": float(self.order), "speed_rpm": _num(self.speed_rpm),
                "frequency_hz": _num(self.frequency_hz), "amplitude": _num(self.amplitude),
                "q_factor": _num(self.q_factor), "speed_lo_rpm": _num(self.speed_lo / RPM),
                "speed_hi_rpm": _num(self.speed_hi / RPM)}


def _peaks(speeds, y, order, min_relative) -> list[Resonance]:
    """Local maxima of ``y(speeds)`` with half-power Q (linear interpolation)."""
    out: list[Resonance] = []
    if y.size < 3 or not np.any(np.isfinite(y)):
        return out
    yy = np.where(np.isfinite(y), y, -np.inf)
    top = np.nanmax(np.where(np.isfinite(y), y, np.nan))
    idx = np.flatnonzero((yy[1:-1] > yy[:-2]) & (yy[1:-1] >= yy[2:])) + 1
    for i in idx:
        if yy[i] < min_relative * top:
            continue
        # parabola through the three highest points for the peak
        xs = speeds[i - 1:i + 2]
        a, b, c = np.polyfit(xs - xs[1], yy[i - 1:i + 2], 2)
        xp, yp = float(xs[1]), float(yy[i])
        if a < 0 and abs(b / (2 * a)) <= (xs[2] - xs[0]) / 2:
            xp, yp = float(xs[1] - b / (2 * a)), float(c - b * b / (4 * a))
        half = yp / math.sqrt(2.0)
        lo_s = hi_s = math.nan
        j = i
        while j > 0 and half < yy[j] <= yp:
            j -= 1
        if yy[j] <= half and j < i:
            lo_s = speeds[j] + (half - yy[j]) * (speeds[j + 1] - speeds[j]) / (yy[j + 1] - yy[j])
        j = i
        while j < y.size - 1 and half < yy[j] <= yp:
            j += 1
        if yy[j] <= half and j > i:
            hi_s = speeds[j - 1] + (yy[j - 1] - half) * (speeds[j] - speeds[j - 1]) / (
                yy[j - 1] - yy[j])
        q = xp / (hi_s - lo_s) if math.isfinite(lo_s) and math.isfinite(hi_s) else math.nan
        out.append(Resonance(order, float(xp), float(yp), float(q), float(lo_s), float(hi_s)))
    return out
