"""Sum every periodic excitation source of a model into one HarmonicLoad."""

from __future__ import annotations

import numpy as np

from . import _common
from .base import HarmonicLoad


def evaluate(model, system, speeds) -> HarmonicLoad:
    """Harmonic torques of all periodic sources of ``model`` at reference speeds.

    Parameters
    ----------
    model : Model
        Its ``excitations`` tuple is summed (sources whose class has ``periodic =
        False``, e.g. a motor start-up or a short circuit, are skipped: they are time
        functions for transient analysis).
    system : System
        ``assemble(model.train)``: fixes the stations and the speed ratios.
    speeds : array_like
        Reference-shaft speeds, rad/s.

    Returns
    -------
    HarmonicLoad
        Orders are multiples of the reference speed: a source on a geared shaft
        whose speed is ``r`` times the reference speed contributes its own order
        ``n`` at order ``n * r`` (``system.speed_ratio[station]``).  Equal orders
        (to 1e-9) of different sources are summed as phasors.  With no periodic
        source the load has no orders.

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
    for src in model.excitations:
        if not getattr(type(src), "periodic", True):
            continue
        total = total + src.harmonics(system, speeds)
    labels = tuple(f"{o:g}" for o in total.orders)
    return HarmonicLoad(total.speeds, total.orders, total.torque, total.stations,
                        total.mean, labels)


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
