"""Mode-shape plot: station amplitudes of each mode, nodes marked."""

from __future__ import annotations

import numpy as np

from ..model.parts import GROUND
from ._mpl import axes, outside_legend


def plot_modes(result, modes=None, ax=None, *, max_labels: int = 40):
    """Plot mode shapes against station position with nodes marked.

    Parameters
    ----------
    result : torsion.analysis.modal.ModeResult
        The modes to draw.
    modes : sequence of int, optional
        1-based mode numbers (default: up to the first four).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new figure is made if omitted.
    max_labels : int, optional
        Station names are written on the axis up to this many stations.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (never shown).

    Notes
    -----
    Stations are placed one unit apart in model order.  Each connection is drawn as
    its own segment (shafts and flexible meshes solid, rigid meshes dotted, a fixed end
    as a short segment to zero), so branches show as branches; a node is marked at its
    fraction along its element (for a mesh, along the line of action: the drawn
    segment joins own-rotation amplitudes, so its zero crossing can differ).
    """
    from matplotlib.collections import LineCollection

    fig, ax = axes(ax)
    if modes is None:
        modes = list(range(1, min(4, len(result.omega)) + 1))
    x = np.arange(len(result.stations))
    pos = {s: i for i, s in enumerate(result.stations)}
    ends = dict(zip(result.elements, result.element_ends, strict=False))
    # Draw each connection as its own segment, so a branched train is not drawn as
    # if its stations were in one line: shafts and flexible meshes solid, rigid
    # meshes dotted, fixed ends as a segment to zero.  One collection per mode and
    # style, so that a long chain draws in a moment.
    links = [(a, b, "-") for a, b, _ in result.element_ends]
    links += [(a, b, ":") for a, b in getattr(result, "rigid_links", ())]
    many = len(x) > max_labels
    for k, m in enumerate(modes):
        color = f"C{k % 10}"
        y = result.shapes[:, m - 1]
        y = y / np.max(np.abs(y))
        if not many:
            ax.plot(x, y, marker="o", ms=4, ls="none", color=color)
        ax.plot([], [], marker=None if many else "o", ms=4, lw=1.2, color=color,
                label=f"mode {m}: {result.frequency_hz[m - 1]:.4g} Hz")   # legend entry
        for style in ("-", ":"):
            segs = []
            for a, b, st in links:
                if st != style:
                    continue
                if GROUND in (a, b):
                    s = pos[b if a == GROUND else a]
                    segs.append([(s, y[s]), (s + (0.3 if a != GROUND else -0.3), 0.0)])
                else:
                    segs.append([(pos[a], y[pos[a]]), (pos[b], y[pos[b]])])
            if segs:
                ax.add_collection(LineCollection(segs, colors=color, linestyles=style,
                                                 linewidths=1.2))
        xn = []
        for node in result.nodes[m - 1]:
            if node.station is not None:
                xn.append(pos[node.station])
            else:
                a, b, _ = ends[node.element]
                xn.append(pos[a] + node.fraction * (pos[b] - pos[a]))
        if xn and not many:
            ax.plot(xn, np.zeros(len(xn)), ls="none", marker="x", ms=8, mew=1.8,
                    color=color)
    ax.axhline(0.0, color="0.6", lw=0.8)
    if not many:
        # names upright up to 6 stations, slanted up to 12, then vertical in a smaller
        # font, so that neighbouring names do not overlap (40 fit at 7 pt in 8 in)
        n = len(x)
        rot, ha, fs = ((0, "center", 10) if n <= 6 else (45, "right", 10) if n <= 12
                       else (90, "center", 8 if n <= 25 else 7))
        ax.set_xticks(x, result.stations, rotation=rot, ha=ha, fontsize=fs)
        ax.set_xlabel("station")
        ax.plot([], [], ls="none", marker="x", ms=8, mew=1.8, color="0.3", label="node")
    else:
        ax.autoscale_view()
        ax.set_xlabel(f"station index along the train (0..{len(x) - 1}; names and nodes "
                      f"not drawn above {max_labels} stations)")
    ax.autoscale_view()
    ax.set_ylabel("relative amplitude (own shaft's rotation)")
    ax.set_title(f"Mode shapes of {result.model}")
    outside_legend(ax)
    ax.grid(True, alpha=0.3)
    return fig
