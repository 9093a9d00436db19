"""Forced-response curves: amplitude per order and synthesised, against speed in rpm."""

from __future__ import annotations

import numpy as np

from ._mpl import axes, order_style, outside_legend

_UNITS = {
    "angle": ("deg", np.degrees(1.0), "angle amplitude"),
    "torque": ("kN m", 1e-3, "dynamic torque amplitude"),
    "stress": ("MPa", 1e-6, "shear stress amplitude"),
    "gear_torque": ("kN m", 1e-3, "mesh torque amplitude"),
}


def plot_response(result, quantity: str = "angle", item: str | None = None, ax=None, *,
                  orders=None, synthesis: bool = True, max_orders: int = 12):
    """Plot the response of one station or element against speed.

    Parameters
    ----------
    result : ResponseResult
        From :func:`torsion.analysis.forced.harmonic_response`.
    quantity : str, optional
        ``"angle"`` (shown in deg), ``"torque"`` (kN m; N m when its largest
        amplitude is below 1 kN m), ``"stress"`` (MPa) or ``"gear_torque"`` (as
        ``"torque"``).
    item : str, optional
        Station/element/gear name; default: the one with the largest synthesised
        amplitude.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new figure otherwise.
    orders : sequence of float, optional
        Orders to draw (default: the ``max_orders`` largest).
    synthesis : bool, optional
        Also draw the synthesised amplitude (half peak-to-peak of all orders).
    max_orders : int, optional
        Number of orders drawn when ``orders`` is not given.

    Returns
    -------
    matplotlib.figure.Figure
    """
    unit, factor, label = _UNITS[quantity]
    x, items = result._quantity(quantity)
    syn = result.synthesis(quantity) if (synthesis or item is None) else None
    if item is None:
        amp = np.nan_to_num(syn.amplitude, nan=-np.inf)
        j = int(np.argmax(np.max(amp, axis=0))) if amp.size else 0
    else:
        j = list(items).index(item)
    fig, ax = axes(ax)
    rpm = result.speeds_rpm
    if factor == 1e-3:   # a torque: in N m below 1 kN m (0.0025 kN m is hard to read)
        peak = np.nanmax(np.abs(x[:, :, j]), initial=0.0)
        if syn is not None and syn.amplitude.size:
            peak = max(peak, float(np.nanmax(syn.amplitude[:, j], initial=0.0)))
        if peak < 1e3:
            unit, factor = "N m", 1.0
    mag = np.abs(x[:, :, j]) * factor
    if orders is None:
        top = (np.max(np.nan_to_num(mag, nan=0.0), axis=0) if mag.size
               else np.zeros(mag.shape[1]))
        ks = sorted(np.argsort(-top)[:max_orders].tolist())
    else:
        ks = [int(np.argmin(np.abs(result.orders - o))) for o in orders]
    for r, k in enumerate(ks):
        color, ls = order_style(r)
        ax.plot(rpm, mag[:, k], lw=1.0, color=color, ls=ls,
                label=f"order {result.orders[k]:g}")
    if synthesis and syn is not None:
        ax.plot(rpm, syn.amplitude[:, j] * factor, color="k", lw=2.0, label="synthesised")
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel(f"{label} ({unit})")
    ax.set_title(f"{result.model}: {items[j] if len(items) else ''}")
    ax.grid(True, alpha=0.3)
    if ks or synthesis:
        outside_legend(ax)
    return fig


def save_response_plots(result, directory, *, stations=(), elements=()) -> list:
    """Write the standard response plots as PNG files.

    Parameters
    ----------
    result : ResponseResult
        The response.
    directory : str or pathlib.Path
        Created if missing.
    stations : sequence of str, optional
        Stations whose angle is drawn (``angle_NAME.png`` each); default: the one with
        the largest synthesised angle (``angle.png``).
    elements : sequence of str, optional
        Shafts, flexible meshes or gears whose torque (and stress, for a shaft with a
        diameter; mesh torque for a gear) is drawn (``torque_NAME.png`` ...); default:
        the one with the largest synthesised amplitude of each quantity.

    Returns
    -------
    list of pathlib.Path
        ``angle.png`` (station with the largest synthesised angle), ``torque.png``
        (element with the largest synthesised torque), ``stress.png`` (if any shaft has
        a diameter) and ``gear_torque.png`` (if the train has gears), or the files of
        the chosen items; :func:`response_plot_plan` says which item each file shows.

    Raises
    ------
    ModelError
        If a station or element is not in the result.
    """
    return [p for p, _, _, _ in _save(result, directory, stations, elements)]


def response_plot_plan(result, stations=(), elements=()) -> list:
    """Which plots :func:`save_response_plots` draws, of which item, and why.

    Parameters
    ----------
    result : ResponseResult
        The response.
    stations : sequence of str, optional
        Chosen stations (see :func:`save_response_plots`).
    elements : sequence of str, optional
        Chosen elements or gears.

    Returns
    -------
    list of (str, str, str, str)
        ``(file name, quantity, item, reason)``, reason ``"chosen"`` or ``"largest
        synthesised amplitude"``.

    Raises
    ------
    ModelError
        If a station or element is not in the result.
    """
    from ..errors import ModelError

    plan = []
    f = result.stress_factor
    stressed = set() if f is None else {
        n for n, x in zip(result.elements, np.asarray(f, dtype=float), strict=True)
        if np.isfinite(x)}
    for name in stations:
        if name not in result.stations:
            raise ModelError(f"--station {name!r}: no such station; stations: "
                             + ", ".join(result.stations))
        plan.append((f"angle_{_safe(name)}.png", "angle", name, "chosen"))
    chosen_el = [n for n in elements if n in result.elements]
    chosen_gear = [n for n in elements if n in result.gears]
    for name in elements:
        if name not in result.elements and name not in result.gears:
            raise ModelError(f"--element {name!r}: no such shaft, mesh or gear; elements: "
                             + ", ".join(list(result.elements) + list(result.gears)))
    for name in chosen_el:
        plan.append((f"torque_{_safe(name)}.png", "torque", name, "chosen"))
        if name in stressed:
            plan.append((f"stress_{_safe(name)}.png", "stress", name, "chosen"))
    for name in chosen_gear:
        plan.append((f"gear_torque_{_safe(name)}.png", "gear_torque", name, "chosen"))
    wanted = [] if stations else ["angle"]
    if not elements:
        wanted.append("torque")
        if stressed:
            wanted.append("stress")
        if result.gears:
            wanted.append("gear_torque")
    for q in wanted:
        plan.append((f"{q}.png", q, largest_item(result, q), "largest synthesised amplitude"))
    return plan


def largest_item(result, quantity: str) -> str:
    """The station, element or gear with the largest synthesised amplitude.

    Parameters
    ----------
    result : ResponseResult
        The response.
    quantity : str
        ``"angle"``, ``"torque"``, ``"stress"`` or ``"gear_torque"``.

    Returns
    -------
    str
    """
    _, items = result._quantity(quantity)
    amp = np.nan_to_num(result.synthesis(quantity).amplitude, nan=-np.inf)
    return items[int(np.argmax(np.max(amp, axis=0))) if amp.size else 0]


def _safe(name: str) -> str:
    """A file-name-safe spelling of an item name."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _save(result, directory, stations, elements) -> list:
    from pathlib import Path

    from ._mpl import save

    plan = response_plot_plan(result, stations, elements)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    done = []
    for fname, q, item, why in plan:
        p = out / fname
        save(plot_response(result, q, item), p)
        done.append((p, q, item, why))
    return done


def save_response_plots_described(result, directory, *, stations=(), elements=()) -> list:
    """:func:`save_response_plots` with what each file shows, for the command line.

    Parameters
    ----------
    result : ResponseResult
        The response.
    directory : str or pathlib.Path
        Created if missing.
    stations : sequence of str, optional
        Chosen stations.
    elements : sequence of str, optional
        Chosen elements or gears.

    Returns
    -------
    list of (pathlib.Path, str, str, str)
        ``(file, quantity, item, reason)``.
    """
    return _save(result, directory, stations, elements)
