"""Figures of a coupled flexural-torsional run (issue 14; seed 004's Figs. 5-8).

``radius.png``: the distance of the mass centre (P) and of the geometric centre (C) of
each disk from the axis against the disk's speed (seed 004 Figs. 5/6/11);
``twist.png``: each torsional station's angle relative to the drive against time
(Fig. 7); ``relative_speed.png``: its speed relative to the drive (Figs. 8/12), the end
of the start-up marked.
"""

from __future__ import annotations

import numpy as np

from ._mpl import axes, outside_legend


def plot_radius_speed(result, ax=None):
    """Mass-centre (P) and geometric-centre (C) radius of each disk against its speed.

    Parameters
    ----------
    result : TransientResult
        A coupled run (``result.lateral`` set).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.figure.Figure
    """
    lat = result.lateral
    fig, ax = axes(ax)
    for name, p in lat.mass_centre_radius_m.items():
        i = lat.stations.index(name)
        w = lat.station_speed_rad_s.get(name)
        if w is None:
            continue
        line, = ax.plot(w, 1e3 * lat.radius_m[:, i], lw=0.8, label=f"{name} C")
        ax.plot(w, 1e3 * np.asarray(p), lw=0.8, ls="--", color=line.get_color(),
                label=f"{name} P")
    for c in lat.criticals:
        ax.plot([c["speed_rad_s"]], [1e3 * c["radius_m"]], "kx")
    ax.set_xlabel("disk speed (rad/s)")
    ax.set_ylabel("distance from the axis (mm)")
    ax.set_title(f"{result.scenario}: geometric centre C, mass centre P; x: critical")
    outside_legend(ax)
    return fig


def plot_relative(result, kind: str = "speed", ax=None):
    """Each torsional station's angle (``kind="twist"``) or speed relative to the drive.

    Parameters
    ----------
    result : TransientResult
        A coupled run.
    kind : {"speed", "twist"}, optional
        What to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.figure.Figure
    """
    lat = result.lateral
    t = np.asarray(result.time_s, float)
    fig, ax = axes(ax)
    rel = lat.relative_angle_rad if kind == "twist" else lat.relative_speed_rad_s
    for j, s in enumerate(result.stations):
        if s not in lat.torsional_velocity_range_rad_s:
            continue
        ax.plot(t, rel[:, j], lw=0.7, label=s)
    ax.axvline(lat.start_up_end_s, color="k", lw=0.6, ls=":")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("angle relative to the drive (rad)" if kind == "twist"
                  else "speed relative to the drive (rad/s)")
    ax.set_title(f"{result.scenario}: " + ("twist" if kind == "twist" else
                                          "torsional vibration velocity")
                 + "; dotted: end of the start-up")
    outside_legend(ax)
    return fig


def save_coupled_plots(result, directory) -> list:
    """Write ``radius.png``, ``twist.png`` and ``relative_speed.png``.

    Parameters
    ----------
    result : TransientResult
        A coupled run.
    directory : str or pathlib.Path
        Created if missing.

    Returns
    -------
    list of (pathlib.Path, str)
    """
    from pathlib import Path

    from ._mpl import save

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    done = []
    for name, fig, what in (
            ("radius.png", plot_radius_speed(result),
             "mass-centre (P) and geometric-centre (C) radius against disk speed"),
            ("twist.png", plot_relative(result, "twist"),
             "angle of each torsional station relative to the drive"),
            ("relative_speed.png", plot_relative(result, "speed"),
             "speed of each torsional station relative to the drive")):
        save(fig, out / name)
        done.append((out / name, what))
    return done
