"""Shared matplotlib set-up: a headless backend and a fresh figure/axes pair."""

from __future__ import annotations


def pyplot():
    """Return matplotlib.pyplot using the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def axes(ax=None, figsize=(8, 4.5)):
    """Return ``(fig, ax)``: the given axes' figure, or a new figure."""
    if ax is not None:
        return ax.figure, ax
    plt = pyplot()
    fig, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return fig, ax


def save(fig, path) -> None:
    """Save a figure (format from the suffix) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or pathlib.Path
        Destination; the suffix (``.png``, ``.svg``, ``.pdf`` ...) picks the format.

    Raises
    ------
    TorsionError
        If the suffix is not a format matplotlib can write.
    """
    from pathlib import Path

    from ..errors import TorsionError

    suffix = Path(path).suffix.lstrip(".").lower()
    formats = fig.canvas.get_supported_filetypes()
    if suffix not in formats:
        pyplot().close(fig)
        what = f"{suffix!r}" if suffix else "a file without a suffix"
        raise TorsionError(f"{path}: cannot write a plot as {what}; use one of "
                           + ", ".join("." + f for f in sorted(formats)))
    fig.savefig(path, dpi=110)
    pyplot().close(fig)


def order_style(k: int) -> tuple:
    """Colour and line style of the ``k``-th curve of a plot of orders.

    Ten colours (matplotlib's ``tab10``), then the same colours dashed, dotted and
    dash-dotted: forty curves before a style repeats (matplotlib's default cycle
    repeats its colours after ten).

    Parameters
    ----------
    k : int
        Position of the curve among those drawn (0 for the first).

    Returns
    -------
    (str, str)
        Colour and line style.
    """
    return f"C{k % 10}", ("-", "--", ":", "-.")[(k // 10) % 4]


def outside_legend(ax) -> None:
    """Put the legend to the right of the axes, where it cannot hide a curve or peak.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes with labelled artists.
    """
    import textwrap

    handles, labels = ax.get_legend_handles_labels()
    # wrap long labels, so that the legend does not squeeze the axes
    labels = ["\n".join(textwrap.wrap(t, 24)) if len(t) > 24 and "\n" not in t else t
              for t in labels]
    ax.legend(handles, labels, fontsize="small", loc="upper left",
              bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
              ncol=1 if len(handles) <= 14 else 2, frameon=False)
