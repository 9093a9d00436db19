"""Amplitude-versus-speed curves per order and synthesised, from plain arrays."""

from __future__ import annotations

import numpy as np

from ._mpl import axes, order_style, outside_legend


def plot_order_curves(speeds_rpm, orders, per_order, synthesised=None, *, factor=1.0,
                      ylabel="amplitude", title="", max_orders=12, ax=None):
    """Plot the amplitude of each order and of the synthesis against speed.

    Parameters
    ----------
    speeds_rpm : array_like, shape (n_s,)
        Speeds of the reference shaft, rpm.
    orders : array_like, shape (n_o,)
        Orders.
    per_order : array_like, shape (n_s, n_o)
        Amplitude of each order (SI; complex values are taken in magnitude).
    synthesised : array_like, shape (n_s,), optional
        Synthesised amplitude (SI).
    factor : float, optional
        Display factor (display = SI * factor).
    ylabel, title : str, optional
        Labels.
    max_orders : int, optional
        Show only the orders with the largest peaks (default 12).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = axes(ax, figsize=(8, 4))
    amp = np.abs(np.asarray(per_order)) * factor
    orders = np.asarray(orders, dtype=float)
    if amp.size:
        peaks = np.nanmax(amp, axis=0)
        keep = np.argsort(-np.nan_to_num(peaks))[:max_orders]
        for r, k in enumerate(sorted(keep, key=lambda k: orders[k])):
            color, ls = order_style(r)
            ax.plot(speeds_rpm, amp[:, k], lw=1.0, color=color, ls=ls,
                    label=f"order {orders[k]:g}")
    if synthesised is not None:
        ax.plot(speeds_rpm, np.asarray(synthesised) * factor, "k", lw=2.0,
                label="synthesised")
    _log_if_wide(ax, amp, synthesised, factor)
    ax.set_xlabel("speed of the reference shaft (rpm)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    outside_legend(ax)
    if amp.size and len(orders) > max_orders:
        ax.text(1.01, 0.0, f"{max_orders} of {len(orders)}\norders shown\n(largest peaks)",
                transform=ax.transAxes, fontsize="x-small", va="bottom", color="0.35")
    return fig


def _log_if_wide(ax, amp, synthesised, factor) -> None:
    """Use a log scale when the curves span more than three decades."""
    y = amp if synthesised is None else np.asarray(synthesised) * factor
    y = np.asarray(y, dtype=float)
    y = y[np.isfinite(y) & (y > 0)]
    if y.size and y.max() / np.median(y) > 1e3:
        ax.set_yscale("log")
        ax.set_ylim(np.median(y) / 1e3, None)
