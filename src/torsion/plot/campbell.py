"""Plot of a Campbell (interference) diagram."""

from __future__ import annotations

import numpy as np

from ..units import RPM
from ._mpl import axes

#: Smallest gap between two order labels along a frame edge, points (7-pt text).
_LABEL_GAP = 8.5


def _order_style(n: float) -> str:
    """Line style of an order ray: integer solid, half order dashed, other dotted."""
    if abs(n - round(n)) < 1e-9:
        return "-"
    if abs(2 * n - round(2 * n)) < 1e-9:
        return "--"
    return ":"


def _order_label(n: float) -> str:
    """``3``, ``7.5``, ``10/3`` (a simple fraction, denominator up to 12) or ``3.142``."""
    from fractions import Fraction

    if abs(2 * n - round(2 * n)) < 1e-9:
        return f"{n:g}"
    fr = Fraction(n).limit_denominator(12)
    if abs(float(fr) - n) <= 1e-6 * abs(n):
        return f"{fr.numerator}/{fr.denominator}"
    return f"{n:.4g}"


def _spread(wanted, gap, lo, hi):
    """Move sorted positions apart to at least ``gap`` within ``[lo, hi]`` (points)."""
    pos = np.array(wanted, dtype=float)
    for i in range(1, len(pos)):
        pos[i] = max(pos[i], pos[i - 1] + gap)
    if len(pos) and pos[-1] > hi:  # pushed past the top: shift down, keep the gaps
        pos[-1] = hi
        for i in range(len(pos) - 2, -1, -1):
            pos[i] = min(pos[i], pos[i + 1] - gap)
    return np.maximum(pos, lo)


def plot_campbell(result, ax=None, *, max_label_orders: int = 40):
    """Draw natural frequencies, order rays, crossings and the operating range.

    Modes are horizontal lines (for a linear train) labelled at the right end, orders
    are rays from the origin ``f = n N / 60`` (integer orders solid, half orders
    dashed, others dotted) labelled where they leave the frame -- integer orders
    first, then the others where there is room.  Each crossing is a circle whose area
    grows with its relative strength: red where its separation margin fails and it is
    significant, orange where it passes and is significant, grey and hollow where it
    is not significant.  The operating range is shaded and the margin band around it
    outlined; crossings past the end of the sweep inside the margin band are drawn
    too (the speed axis is widened to them).

    Parameters
    ----------
    result : CampbellResult
        From :func:`torsion.analysis.campbell.campbell`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in (default: a new figure).
    max_label_orders : int, optional
        Label at most this many order rays.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = axes(ax, figsize=(8, 5))
    rpm = result.speeds / RPM
    hz = result.frequencies / (2 * np.pi)
    x0 = float(rpm[0])
    x1 = max([float(rpm[-1])] + [c.speed / RPM * 1.03 for c in result.crossings
                                 if not c.in_sweep])
    orders = np.asarray(result.orders, dtype=float)
    top = float(np.max(orders)) * x1 / 60.0 if orders.size else 0.0
    for _label, f in result.lines:
        if np.any(np.isfinite(f)):
            top = max(top, float(np.nanmax(f)) / (2 * np.pi))
    fc = max((c.frequency / (2 * np.pi) for c in result.crossings), default=0.0)
    fmax = 1.1 * max(top, fc, float(hz.min()) if hz.size else 1.0)
    margins = {(g.mode, g.order): g for g in result.margins}
    if result.operating_range is not None:
        lo, hi = (x / RPM for x in result.operating_range)
        m = result.required_margin / 100.0
        ax.axvspan(max(0.0, lo * (1 - m)), hi * (1 + m), facecolor="none",
                   edgecolor="tab:green", hatch="////", lw=0, alpha=0.35,
                   label=f"margin band ({result.required_margin:g} %)")
        if hi - lo < 1e-9 * max(hi, 1.0):
            ax.axvline(lo, color="tab:green", lw=2, alpha=0.5, label="operating speed")
        else:
            ax.axvspan(lo, hi, color="tab:green", alpha=0.2, label="operating range")
    # geometry of the axes in points, to keep labels apart
    fig.canvas.draw()
    box = ax.get_window_extent()
    w_pt, h_pt = box.width * 72.0 / fig.dpi, box.height * 72.0 / fig.dpi
    # modes: horizontal lines, labels at the right end stacked so they never overlap
    shown = [m_ for m_ in range(hz.shape[1]) if hz[:, m_].min() <= fmax]
    for m_ in shown:
        if len(rpm) and x1 > rpm[-1] and np.all(hz[:, m_] == hz[0, m_]):
            ax.plot([x0, x1], [hz[0, m_]] * 2, color="tab:blue", lw=1.4)
        else:
            ax.plot(rpm, hz[:, m_], color="tab:blue", lw=1.4)
    y_end = [hz[-1, m_] for m_ in shown]
    want = [y / fmax * h_pt + 2.0 for y in y_end]
    placed = _spread(want, 10.0, 0.0, h_pt - 9.0)
    # a pendulum absorber's own mode (speed-dependent: named at the sweep's end)
    absorber = {a["mode"][-1]: a for a in result.significance.get("absorbers", ())
                if a["mode"] and a["mode"][-1]}
    for m_, y, p in zip(shown, y_end, placed, strict=True):
        a = absorber.get(m_ + 1)
        # the label sits at the right end: the frequency there (a speed-dependent
        # line, e.g. beside a pendulum absorber, is not at its start value)
        text = (f"mode {m_ + 1}: {hz[-1, m_]:.4g} Hz" if a is None else
                f"mode {m_ + 1}: absorber {a['name']} (order {a['order']:.4g})")
        ax.annotate(text, (x1, y),
                    textcoords="offset points", xytext=(-4, p - y / fmax * h_pt),
                    ha="right", va="bottom", fontsize=8, color="tab:blue", zorder=2.5,
                    bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none",
                          "alpha": 0.75})
    hidden = [m_ for m_ in range(hz.shape[1]) if m_ not in shown]
    if hidden:
        a, b = hidden[0], hidden[-1]
        which = f"mode {a + 1}" if a == b else f"modes {a + 1}-{b + 1}"
        f_lo, f_hi = float(np.min(hz[:, hidden])), float(np.max(hz[:, hidden]))
        freq = (f"{f_lo:.4g}" if f"{f_lo:.4g}" == f"{f_hi:.4g}"
                else f"{f_lo:.4g}-{f_hi:.4g}")
        ax.text(0.995, 0.995, f"{which} ({freq} Hz) above the "
                "frame: no order shown reaches them", transform=ax.transAxes,
                ha="right", va="top", fontsize=7, color="tab:blue",
                bbox={"boxstyle": "square,pad=0.15", "fc": "white", "ec": "none",
                      "alpha": 0.85})
    # orders: rays, labels where they leave the frame (top edge or right edge)
    edge = []   # (priority, edge, position in points, order, x, y)
    for n in orders:
        ax.plot([0.0, x1], [0.0, n * x1 / 60.0], color="0.45", lw=0.8,
                ls=_order_style(n))
        x_end = min(x1, fmax * 60.0 / n)
        y = n * x_end / 60.0
        integer = abs(n - round(n)) < 1e-9
        if x_end < x1:
            edge.append((0 if integer else 1, "top", (x_end - x0) / (x1 - x0) * w_pt,
                         n, x_end, y))
        else:
            edge.append((0 if integer else 1, "right", y / fmax * h_pt, n, x_end, y))
    taken = {"top": [], "right": []}
    count = 0
    for _pri, side, pos, n, x, y in sorted(edge, key=lambda e: (e[0], e[3])):
        if count >= max_label_orders:
            break
        gap = 2.2 * _LABEL_GAP if side == "top" else _LABEL_GAP
        if any(abs(pos - q) < gap for q in taken[side]):
            continue
        taken[side].append(pos)
        count += 1
        off = (0, 3) if side == "top" else (3, -3)
        ax.annotate(_order_label(n), (x, y), fontsize=7, color="0.25",
                    textcoords="offset points", xytext=off,
                    ha="center" if side == "top" else "left", va="bottom")
    for label, f in result.lines:
        ax.plot(rpm, f / (2 * np.pi), color="tab:purple", lw=1.2, label=label)
    # crossings
    legend = set()
    for c in result.crossings:
        x, y = c.speed / RPM, c.frequency / (2 * np.pi)
        g = margins.get((c.mode, c.order))
        rel = c.relative_strength
        size = 25 + 175 * (min(1.0, rel) ** 0.5 if rel is not None else 0.3)
        if not c.significant:
            kw = {"facecolors": "none", "edgecolors": "0.55", "linewidths": 0.8}
            name = "not significant"
        elif g is not None and not g.passed:
            kw = {"facecolors": "tab:red", "edgecolors": "tab:red"}
            name = "significant, margin fails"
        else:
            kw = {"facecolors": "tab:orange", "edgecolors": "tab:orange"}
            name = "significant" + (", margin passes" if g is not None else "")
        if rel is None and c.significant:
            kw["facecolors"] = "none"   # no source gives a strength
            kw["linewidths"] = 1.5
            name += " (no source)"
        ax.scatter([x], [y], s=size, zorder=3, label=None if name in legend else name,
                   **kw)
        legend.add(name)
    for lc in result.line_crossings:
        ax.scatter([lc["speed_rpm"]], [lc["frequency_hz"]], marker="x", s=60,
                   color="tab:purple", zorder=3)
    if x1 > rpm[-1]:
        ax.axvline(rpm[-1], color="0.6", lw=0.8, ls=":")
        ax.annotate("end of sweep", (rpm[-1], 0), textcoords="offset points",
                    xytext=(-3, 3), ha="right", va="bottom", fontsize=7, color="0.4",
                    rotation=90)
    ax.set_xlim(x0, x1)
    ax.set_ylim(0, fmax)
    ax.set_xlabel(f"speed of {result.reference} (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(f"Campbell diagram: {result.model}")
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        leg = ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
        for h in getattr(leg, "legend_handles", ()):
            if hasattr(h, "set_sizes"):
                h.set_sizes([40.0])   # one marker size in the key, not the first drawn
    return fig
