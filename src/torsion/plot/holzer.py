"""Holzer residual-torque curve: R(w) with the natural frequencies marked."""

from __future__ import annotations

import numpy as np

from ._mpl import axes, outside_legend


def plot_residual(curve, ax=None, *, symlog: bool = True):
    """Plot Holzer's residual ``R(w)`` against the trial frequency.

    Parameters
    ----------
    curve : torsion.analysis.holzer.HolzerCurve
        From :func:`torsion.analysis.holzer.residual_curve`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new figure is made if omitted.
    symlog : bool, optional
        Symmetric-log residual axis (default True), since ``R`` grows like ``w^(2n)``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (never shown).
    """
    fig, ax = axes(ax)
    r = curve.residual
    ax.plot(curve.omega, r, lw=1.2, label="residual R(w)")
    ax.axhline(0.0, color="0.5", lw=0.8)
    for w in curve.roots:
        ax.axvline(w, color="C3", lw=0.8, ls="--")
    if len(curve.roots):
        ax.plot(curve.roots, np.zeros(len(curve.roots)), "o", color="C3",
                label="natural frequencies")
    if symlog and np.any(r != 0) and not curve.scaled:   # a scaled residual: sign only
        finite = np.abs(r[np.isfinite(r) & (r != 0)])
        ax.set_yscale("symlog", linthresh=float(np.percentile(finite, 10)) if finite.size
                      else 1.0)
    ax.set_xlabel("trial frequency w (rad/s)")
    ax.set_ylabel("residual, scaled (sign and zeros only)" if curve.scaled
                  else "residual torque (N·m)")
    ax.set_title(f"Holzer residual of {curve.model}")
    outside_legend(ax)
    ax.grid(True, alpha=0.3)
    return fig
