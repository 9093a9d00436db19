"""Sum every periodic excitation source of a model into one HarmonicLoad."""

from __future__ import annotations

import numpy as np

from . import _common
from .base import HarmonicLoad
from .load import apply_loads


def evaluate(model, system, speeds, *, loads: bool = False) -> HarmonicLoad:
    """Harmonic torques of all periodic sources of ``model`` at reference speeds.

    Parameters
    ----------
    model : Model
        Its ``excitations`` tuple is summed (sources whose class has ``periodic =
        False``, e.g. a motor start-up or a short circuit, are skipped: they are time
        functions for transient analysis).  A ``[[load]]`` on the station of a source
        whose class has ``mean_is_load = True`` (the propeller) replaces that source's
        mean torque (its blade-pass orders stay).
    system : System
        ``assemble(model.train)``: fixes the stations and the speed ratios.
    speeds : array_like
        Reference-shaft speeds, rad/s.
    loads : bool, optional
        Also add the mean torques of the model's ``loads``
        (:func:`torsion.excitation.load.apply_loads`, a ``balance`` load absorbing the
        net of the rest), as the forced response does.  Default False: the harmonic
        orders alone (what a Campbell diagram needs; a load table need not cover its
        critical speeds).

    Returns
    -------
    HarmonicLoad
        Orders are multiples of the reference speed: a source on a geared shaft
        whose speed is ``r`` times the reference speed contributes its own order
        ``n`` at order ``n * r`` (``system.speed_ratio[station]``).  Equal orders
        (to 1e-9) of different sources are summed as phasors.  With no periodic
        source the load has no orders.  ``mean`` holds the sources' mean torques (and
        the loads' with ``loads=True``).

    Examples
    --------
    >>> import torsion
    >>> from torsion.excitation import evaluate
    >>> m = torsion.loads('''
    ... [[inertia]]
    ... name = "A"
    ... inertia = 1
    ... [[inertia]]
    ... name = "B"
    ... inertia = 1
    ... [[shaft]]
    ... name = "s"
    ... from = "A"
    ... to = "B"
    ... stiffness = 1e4
    ... [[excitation]]
    ... type = "harmonic"
    ... at = "B"
    ... order = 2
    ... amplitude = "10 N*m"
    ... ''')
    >>> load = evaluate(m, torsion.assemble(m.train), [100.0])
    >>> load.orders, float(abs(load.torque[0, 0, 1]))
    (array([2.]), 10.0)
    """
    speeds = _common.as_speeds(speeds)
    total = HarmonicLoad(speeds, np.zeros(0), np.zeros((len(speeds), 0,
                                                        len(system.stations)), complex),
                         tuple(system.stations))
    model_loads = tuple(getattr(model, "loads", ()) or ())
    loaded = {ld.at for ld in model_loads}
    for src in model.excitations:
        if not getattr(type(src), "periodic", True):
            continue
        h = src.harmonics(system, speeds)
        if getattr(type(src), "mean_is_load", False) and loaded & set(src.station_names()):
            # a [[load]] on the station states its mean torque: the source's own
            # load law (a propeller's) would count it twice
            h = HarmonicLoad(h.speeds, h.orders, h.torque, h.stations, None, h.labels)
        total = total + h
    labels = tuple(f"{o:g}" for o in total.orders)
    total = HarmonicLoad(total.speeds, total.orders, total.torque, total.stations,
                         total.mean, labels)
    return apply_loads(total, model_loads, system) if loads else total


#: Relative tolerance within which a typed order is taken for a source's order: 0.1 %,
#: so an order written to four significant digits (``3.333`` for 10/3) matches.
ORDER_RTOL = 1e-3


def match_orders(wanted, available, rtol: float = ORDER_RTOL):
    """Take typed orders for the orders the sources produce, within a tolerance.

    An order typed by hand is rounded (``3.333`` for a pump's 5 vanes behind a 1.5:1
    reduction, 10/3 of the reference speed); it is the source's order when
    ``|typed - source| <= rtol * source``, the nearest one if several qualify.

    Parameters
    ----------
    wanted : array_like
        Typed orders (of the reference speed).
    available : array_like
        Orders the sources produce (``evaluate(...).orders``).
    rtol : float, optional
        Relative tolerance, default :data:`ORDER_RTOL` (0.1 %).

    Returns
    -------
    (matched, nearest) : tuple of numpy.ndarray
        ``matched[i]`` the source order taken for ``wanted[i]``, NaN if none is within
        the tolerance; ``nearest[i]`` the nearest source order (NaN without sources).

    Examples
    --------
    >>> m, near = match_orders([3.333, 3.2, 1], [1.0, 10 / 3])
    >>> [float(x) for x in m], float(near[1])
    ([3.3333333333333335, nan, 1.0], 3.3333333333333335)
    """
    w = np.atleast_1d(np.asarray(wanted, dtype=float))
    a = np.atleast_1d(np.asarray(available, dtype=float))
    if a.size == 0:
        nan = np.full(w.shape, np.nan)
        return nan, nan.copy()
    d = np.abs(w[:, None] - a[None, :])
    k = np.argmin(d, axis=1)
    nearest = a[k]
    ok = d[np.arange(w.size), k] <= rtol * np.abs(nearest)
    return np.where(ok, nearest, np.nan), nearest
