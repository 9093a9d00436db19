"""Plots of the lateral rotor: the Campbell diagram and the unbalance response (issue 14).

Speeds are drawn in rpm (the results hold rad/s), frequencies in Hz.
"""

from __future__ import annotations

import math

import numpy as np

from ..units import RPM
from ._mpl import axes, outside_legend
from .campbell import _spread

_WHIRL_STYLE = {"forward": ("C0", "-"), "backward": ("C3", "--")}


def _mark_criticals(ax, critical_speeds, label: bool = True) -> None:
    """Vertical lines at the critical speeds (forward solid, backward dashed)."""
    seen = set()
    for c in critical_speeds:
        colour, style = _WHIRL_STYLE.get(c["whirl"], ("0.4", ":"))
        lab = None
        if label and c["whirl"] not in seen:
            lab = f"critical speed ({c['whirl']})"
            seen.add(c["whirl"])
        ax.axvline(c["speed_rad_s"] / RPM, color=colour, ls=style, lw=0.8, alpha=0.6,
                   label=lab)


def plot_lateral_campbell(result, ax=None):
    """Whirl frequencies against speed, the 1x line and the critical speeds.

    Forward whirl lines are blue and solid, backward ones red and dashed; the
    synchronous line ``f = N / 60`` is black; each critical speed (a crossing of the 1x
    line with a whirl line) is a circle, labelled with its speed in rpm where no label of
    the same whirl is within 5 % of the speed range.  The frequency axis runs to 1.15
    times the higher of the 1x line's end and the lines' frequencies at the lowest speed
    (lines that climb further leave the frame).

    Parameters
    ----------
    result : torsion.rotor.campbell.LateralCampbell
        The diagram.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = axes(ax)
    rpm = result.speeds / RPM
    seen = set()
    top = 0.0
    ends = []   # (frequency at the line's end, number, rpm there, colour)
    for i, m in enumerate(result.modes, 1):
        colour, style = _WHIRL_STYLE.get(m["whirl"], ("0.4", ":"))
        f = np.asarray(m["frequency_hz"], dtype=float)
        lab = None if m["whirl"] in seen else f"{m['whirl']} whirl"
        seen.add(m["whirl"])
        ax.plot(rpm, f, color=colour, ls=style, lw=1.4, label=lab)
        ok = np.flatnonzero(np.isfinite(f))
        if ok.size:
            ends.append((float(f[ok[-1]]), i, rpm[ok[-1]], colour))
            top = max(top, float(np.nanmax(f)))
    sync = result.speeds / (2 * math.pi)
    ax.plot(rpm, sync, color="k", lw=1.0, label="1x (synchronous)")
    labelled = {"forward": [], "backward": []}
    gap = 0.05 * (rpm[-1] - rpm[0])
    for c in result.critical_speeds:
        s = c["speed_rad_s"]
        colour = _WHIRL_STYLE.get(c["whirl"], ("0.4", ":"))[0]
        ax.plot(s / RPM, s / (2 * math.pi), "o", ms=7, mfc="none", mec=colour, mew=1.5)
        fw = c["whirl"] == "forward"  # forward labels above-left, backward below-right
        side = labelled["forward" if fw else "backward"]
        if any(abs(s / RPM - x) < gap for x in side):
            continue  # a label close by already: the circle alone
        side.append(s / RPM)
        ax.annotate(f"{s / RPM:.0f} rpm", (s / RPM, s / (2 * math.pi)),
                    xytext=(-5, 5) if fw else (5, -10), textcoords="offset points",
                    fontsize=7, ha="right" if fw else "left", color=colour)
    ax.set_xlim(rpm[0], rpm[-1])
    # up to the higher of the 1x line's end and the lines at the lowest speed: a
    # forward line that climbs far keeps the others readable (it leaves the frame)
    start = [float(np.asarray(m["frequency_hz"], float)[0]) for m in result.modes]
    start = [f for f in start if math.isfinite(f)]
    hi = max([float(sync[-1])] + start)
    ax.set_ylim(0, 1.15 * min(hi, top) if top else (1.15 * hi if hi > 0 else 1))
    # line numbers at the right ends, moved apart (a forward/backward pair a few Hz
    # apart had its two numbers drawn on top of each other)
    fig.canvas.draw()
    y0, y1 = ax.get_ylim()
    h_pt = ax.get_window_extent().height * 72.0 / fig.dpi
    ends = sorted(e for e in ends if e[0] <= y1)
    want = [(f - y0) / (y1 - y0) * h_pt for f, *_ in ends]
    for (f, i, x, colour), p in zip(ends, _spread(want, 8.0, 0.0, h_pt), strict=True):
        ax.annotate(f"{i}", (x, f), xytext=(3, p - (f - y0) / (y1 - y0) * h_pt),
                    textcoords="offset points", fontsize=7, va="center", color=colour)
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel("whirl frequency (Hz)")
    ax.set_title("lateral Campbell diagram")
    ax.grid(alpha=0.3)
    outside_legend(ax)
    return fig


def plot_unbalance_response(result, ax=None, stations=None):
    """Orbit radius of each station against speed (log scale), criticals marked.

    Parameters
    ----------
    result : torsion.rotor.unbalance.UnbalanceResponse
        The response.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.
    stations : list of str, optional
        Stations drawn (default every station whose radius is not zero throughout).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = axes(ax)
    rpm = result.speeds / RPM
    r = result.radius
    names = stations if stations is not None else [
        s for i, s in enumerate(result.stations) if np.any(r[i] > 0)]
    for k, name in enumerate(names):
        ax.plot(rpm, r[result.station(name)] * 1e6, color=f"C{k % 10}",
                ls=("-", "--", ":", "-.")[(k // 10) % 4], lw=1.4, label=name)
    _mark_criticals(ax, result.critical_speeds)
    if np.any(r > 0):
        ax.set_yscale("log")
        # six decades below the peak: the near-zero radii of the lowest speeds (0 at
        # standstill) stretched the axis over ten decades and flattened the peaks
        peak = float(np.max([np.max(r[result.station(n)]) for n in names] or [0.0])) * 1e6
        if peak > 0:
            ax.set_ylim(bottom=max(ax.get_ylim()[0], 1e-6 * peak))
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel("orbit radius (µm)")
    ax.set_title("steady unbalance response")
    ax.grid(alpha=0.3, which="both")
    outside_legend(ax)
    return fig
