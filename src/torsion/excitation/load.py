"""Load torques: what the driven machines absorb, for the steady operating point.

A ``[[load]]`` table of a model file (or a :class:`Load` built in Python) puts a steady
*resisting* torque on one station.  Its torque ``T_L >= 0`` is given in the station's
own shaft and acts against the sense of rotation, so the station's mean torque is
``-T_L`` (drivers such as an engine have a positive mean, see ``docs/nomenclature.md``).
The laws, with ``Omega`` the station's own speed:

``constant``
    ``T_L = torque``.
``quadratic``
    ``T_L = torque * (Omega / speed)^2``: a propeller or a fan, ``torque`` at ``speed``.
``table``
    ``T_L`` interpolated linearly in the table ``torque = [...]`` against ``speed =
    [...]`` (strictly increasing).  A speed outside the table is refused: no
    extrapolation.
``balance``
    ``T_L`` is whatever makes the net mean torque zero at each speed: the station absorbs
    the mean torque of all drivers and other loads, as a generator does in steady
    running.  Referred to the reference shaft (speed ratios ``rho``)::

        -rho_b T_L + sum_{s != b} rho_s tau_s = 0.

    When the other stations absorb more than they drive (loads only), ``T_L`` comes out
    negative: the station then drives, as a motor holding the speed does.

    One ``balance`` load per model (two would leave the split unstated: refused).

:func:`load_means` turns the loads into station mean torques; :func:`apply_loads` adds
them to a :class:`~torsion.excitation.base.HarmonicLoad`, after which the forced
response finds the mean torque of every shaft, coupling and mesh from the static
equilibrium of the train (``docs/theory-response.md``).  The same laws give the load
torque of a transient scenario (:meth:`Load.torque_at`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..errors import ModelError, did_you_mean
from ._common import invalid
from .base import HarmonicLoad

LAWS = ("constant", "quadratic", "table", "balance")
"""The load laws, as spelt in ``[[load]] law``."""


@dataclass(frozen=True)
class Load:
    """A steady resisting torque on one station.

    Parameters
    ----------
    at : str
        The station (an inertia's name).
    law : str
        ``"constant"``, ``"quadratic"``, ``"table"`` or ``"balance"``.
    torque : float or tuple of float, optional
        Absorbed torque, N*m, >= 0: the value (``constant``), the value at ``speed``
        (``quadratic``) or the table's values (``table``); not for ``balance``.
    speed : float or tuple of float, optional
        The station's own speed, rad/s: where ``torque`` holds (``quadratic``, > 0) or
        the table's speeds (``table``, strictly increasing, >= 0).
    name : str, optional
        Label.
    where : str, optional
        Its place in the model file, for messages (not compared).

    Examples
    --------
    >>> from torsion.excitation.load import Load
    >>> float(Load("PROP", "quadratic", 1000.0, 10.0).torque_at(5.0))
    250.0
    """

    laws: ClassVar[tuple[str, ...]] = LAWS

    at: str
    law: str
    torque: float | tuple | None = None
    speed: float | tuple | None = None
    name: str = ""
    where: str = field(default="", compare=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.at, str) or not self.at:
            raise invalid("at", f"a load needs 'at' (a station name), got {self.at!r}")
        if self.law not in LAWS:
            more = did_you_mean(self.law, LAWS)
            raise invalid("law", f"unknown load law {self.law!r}{more}; laws: "
                          + ", ".join(LAWS))
        if self.law == "balance":
            if self.torque is not None or self.speed is not None:
                raise invalid("torque" if self.torque is not None else "speed",
                              "law 'balance' takes no torque or speed: it absorbs "
                              "whatever mean torque the drivers deliver")
            return
        if self.torque is None:
            raise invalid("torque", f"law {self.law!r} needs 'torque'")
        if self.law == "table":
            t = np.atleast_1d(np.asarray(self.torque, float))
            if self.speed is None:
                raise invalid("speed", "law 'table' needs 'speed' (the table's speeds)")
            s = np.atleast_1d(np.asarray(self.speed, float))
            if t.ndim != 1 or s.ndim != 1 or t.size < 2 or t.size != s.size:
                raise invalid("torque", f"law 'table' needs 'torque' and 'speed' lists of "
                              f"the same length >= 2, got {t.size} and {s.size}")
            if not (np.all(np.isfinite(t)) and np.all(np.isfinite(s))):
                raise invalid("torque", "the table's values must be finite")
            if np.any(np.diff(s) <= 0):
                raise invalid("speed", "the speeds must be strictly increasing")
            if np.any(s < 0):
                raise invalid("speed", "the speeds must not be negative")
            if np.any(t < 0):
                raise invalid("torque", "the torques must not be negative (a load torque "
                              "resists the rotation; give its size)")
            object.__setattr__(self, "torque", tuple(float(x) for x in t))
            object.__setattr__(self, "speed", tuple(float(x) for x in s))
            return
        for k in ("torque", "speed"):
            if isinstance(getattr(self, k), tuple | list):
                raise invalid(k, f"law {self.law!r} takes one {k}, not a list (a list: "
                              "law 'table')")
        tq = float(self.torque)
        if not np.isfinite(tq) or tq < 0:
            raise invalid("torque", f"'torque' must be finite and not negative (a load "
                          f"torque resists the rotation), got {tq:g}")
        object.__setattr__(self, "torque", tq)
        if self.law == "quadratic":
            if self.speed is None or not float(self.speed) > 0 or \
                    not np.isfinite(float(self.speed)):
                raise invalid("speed", "law 'quadratic' needs 'speed' > 0 (where 'torque' "
                              "holds)")
            object.__setattr__(self, "speed", float(self.speed))
        elif self.speed is not None:
            raise invalid("speed", "law 'constant' takes no 'speed'")

    def station_names(self) -> tuple[str, ...]:
        """Stations this load acts on."""
        return (self.at,)

    def torque_at(self, speed) -> np.ndarray:
        """Absorbed torque (N*m, >= 0, resisting) at the station's own speeds.

        Parameters
        ----------
        speed : array_like
            The station's own speed, rad/s.

        Returns
        -------
        numpy.ndarray
            Same shape as ``speed``.

        Raises
        ------
        ModelError
            For law ``balance`` (it depends on the drivers: see :func:`load_means`) and
            for a speed outside a table.
        """
        w = np.asarray(speed, float)
        if self.law == "constant":
            return np.full(w.shape, self.torque)
        if self.law == "quadratic":
            return self.torque * (w / self.speed) ** 2
        if self.law == "table":
            s = np.asarray(self.speed)
            lo, hi = s[0], s[-1]
            out = (w < lo * (1 - 1e-12)) | (w > hi * (1 + 1e-12))
            if np.any(out):
                bad = float(w[out].flat[0])
                place = f"{self.where}, key 'speed': " if self.where else ""
                raise ModelError(f"{place}the load table covers {lo / _RPM:g} to "
                                 f"{hi / _RPM:g} rpm of its station, the analysis needs "
                                 f"{bad / _RPM:.6g} rpm: extend the table (it is not "
                                 "extrapolated)")
            return np.interp(w, s, np.asarray(self.torque))
        raise ModelError("a 'balance' load has no torque of its own: it absorbs the net "
                         "mean torque of the drivers (see load_means)")


_RPM = 2 * np.pi / 60


def load_means(loads, system, speeds, mean=None) -> np.ndarray:
    """Station mean torques of the loads at reference speeds, N*m (resisting: <= 0).

    Parameters
    ----------
    loads : sequence of Load
        The loads.
    system : System
        ``assemble(train)``: its stations and speed ratios.
    speeds : array_like
        Reference-shaft speeds, rad/s.
    mean : numpy.ndarray, shape (n_speeds, n_stations), optional
        The mean torques of the drivers (excitation sources), which a ``balance`` load
        absorbs.

    Returns
    -------
    numpy.ndarray, shape (n_speeds, n_stations)
        The loads' own mean torques (not including ``mean``).

    Raises
    ------
    ModelError
        For a station that does not exist or turns at no known speed, two ``balance``
        loads, or a speed outside a load table.
    """
    from . import _common

    speeds = _common.as_speeds(speeds)
    nst = len(system.stations)
    out = np.zeros((speeds.size, nst))
    ratio = np.asarray(system.speed_ratio, float)
    balance = []
    for ld in loads:
        where = ld.where or f"load {ld.name or ld.at!r}"
        i = _common.station_index(system, ld.at, where)
        r = _common.own_ratio(system, i, where)
        if ld.law == "balance":
            balance.append((ld, i, r))
            continue
        out[:, i] -= ld.torque_at(r * speeds)
    if len(balance) > 1:
        names = ", ".join(repr(b[0].at) for b in balance)
        raise ModelError(f"{balance[1][0].where or 'load'}: {len(balance)} 'balance' loads "
                         f"({names}): the split of the drivers' torque between them is "
                         "not defined; keep one and give the others a law of their own")
    if balance:
        _, i, r = balance[0]
        total = out if mean is None else out + np.asarray(mean, float)
        out[:, i] -= (total @ ratio) / r
    return out


def apply_loads(load: HarmonicLoad, loads, system) -> HarmonicLoad:
    """Add the loads' mean torques to a harmonic load (orders unchanged).

    Parameters
    ----------
    load : HarmonicLoad
        The excitation's harmonic load (its ``mean`` are the drivers' torques).
    loads : sequence of Load
        The loads.
    system : System
        The assembled system (stations in the order of ``load.stations``).

    Returns
    -------
    HarmonicLoad
        ``load`` with ``mean`` = drivers + loads.
    """
    if not loads:
        return load
    if tuple(load.stations) != tuple(system.stations):
        raise ModelError("internal: the harmonic load must be on the system's stations")
    m = load.mean
    lm = load_means(loads, system, load.speeds, m)
    total = lm if m is None else np.asarray(m, float) + lm
    return HarmonicLoad(load.speeds, load.orders, load.torque, load.stations, total,
                        load.labels)
