"""Plots of checked curves against their limits (verdict rows)."""

from __future__ import annotations

import numpy as np

from ._mpl import axes, outside_legend

#: Display unit and factor (display = SI * factor) for each SI unit of a verdict.
DISPLAY = {"rad": ("deg", 180.0 / np.pi), "Pa": ("MPa", 1e-6), "N*m": ("kN·m", 1e-3),
           "W": ("W", 1.0), "rpm": ("rpm", 1.0), "": ("", 1.0)}


def display(value, unit: str) -> tuple[float, str]:
    """An SI value of ``unit`` in its display unit: ``(value, display_unit)``.

    Parameters
    ----------
    value : float
        SI value.
    unit : str
        Its SI unit (``"rad"``, ``"Pa"``, ``"N*m"``, ``"W"``).

    Returns
    -------
    (float, str)
    """
    name, f = DISPLAY.get(unit, (unit, 1.0))
    return (float("nan") if value is None else value * f), name


def plot_verdict(verdict, ax=None):
    """Plot the curve(s) of one verdict row against its limit over speed.

    Parameters
    ----------
    verdict : torsion.criteria.Verdict
        A row with ``series``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in (default a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = axes(ax, figsize=(8, 3.6))
    name, f = DISPLAY.get(verdict.unit, (verdict.unit, 1.0))
    limit_drawn = False
    for k, s in enumerate(verdict.series):
        ax.plot(s.speeds_rpm, np.asarray(s.value) * f, lw=1.4, label=s.label,
                color=f"C{k % 10 if k % 10 != 3 else 9}")   # C3 (red) is the limit's
        lim = np.asarray(s.limit, dtype=float) * f
        if np.isfinite(lim).any():
            ax.plot(s.speeds_rpm, lim, "--", color="C3", lw=1.2,
                    label=None if limit_drawn else "limit")
            limit_drawn = True
    _zoom(ax, verdict, f)
    for lo, hi in verdict.extras.get("barred_ranges_rpm", []):
        ax.axvspan(lo, hi, color="C3", alpha=0.12, lw=0)
    if (verdict.speed_rpm is not None and verdict.series and verdict.worst is not None
            and np.isfinite(verdict.worst)):
        ax.plot([verdict.speed_rpm], [verdict.worst * f], "o",
                color="C3" if not verdict.passed else "C2", ms=6,
                label=f"worst: {verdict.worst * f:.4g} {name}\nat {verdict.speed_rpm:.5g} rpm")
    ax.set_xlabel("speed of the reference shaft (rpm)")
    what = _QUANTITY.get(verdict.unit, "value")
    ax.set_ylabel(f"{what} ({name})" if name else what)
    ax.set_title(f"{verdict.item}: {verdict.criterion} — "
                 f"{'pass' if verdict.passed else 'FAIL'}", fontsize=10)
    ax.grid(True, alpha=0.3)
    outside_legend(ax)
    return fig


_QUANTITY = {"rad": "angle amplitude", "Pa": "shear stress amplitude",
             "N*m": "torque amplitude", "W": "power", "rpm": "speed", "": "value"}


def _zoom(ax, verdict, f) -> None:
    """Limit the view to the speeds where the limit applies (with a 10 % border)."""
    if not verdict.series:
        return
    s = verdict.series[0]
    speeds = np.asarray(s.speeds_rpm, dtype=float)
    lim = np.asarray(s.limit, dtype=float)
    on = np.isfinite(lim)
    if not on.any() or on.all():
        return
    lo, hi = speeds[on].min(), speeds[on].max()
    pad = 0.1 * max(hi - lo, 0.02 * (speeds.max() - speeds.min()))
    ax.set_xlim(lo - pad, hi + pad)
    view = (speeds >= lo - pad) & (speeds <= hi + pad)
    vals = [np.asarray(x.value, dtype=float)[view] * f for x in verdict.series]
    vals += [lim[view] * f]
    top = max(np.nanmax(v) if np.isfinite(v).any() else 0.0 for v in vals)
    if top > 0:
        ax.set_ylim(0, 1.1 * top)
