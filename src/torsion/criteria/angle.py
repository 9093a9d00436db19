"""Angle limits: the angle amplitude at a station (absolute or vibratory) and the twist
between two stations, per order or synthesised over all orders.

The common engine-shafting criterion is 0.1 deg at the crank front end, applied to each
harmonic order's amplitude: seed 001 (hybrid-vehicle engine shafting paper, section 4.1
and conclusions) judges the 4th- and 6th-order amplitudes at the front end of the
crankshaft, 0.42 deg and 0.14 deg, as "exceeding the industry standard limit of 0.1 deg".

Rolling and vibratory parts.  The response of a free train (no spring to ground) to an
order contains a rigid-body part: the whole train swings as one body, ``-T / (J w^2)``
for a net torque ``T`` on a total inertia ``J`` (seed 001, Eq. (14) as corrected in
ERRATA), large at low speed.  Seed 001 (section 4.1, Fig. 7) calls it *rolling
vibration*: "the amplitude of the 2nd harmonic is relatively large, mainly due to the
occurrence of rolling vibration.  Rolling vibration has no relative torsion and poses
little harm to the crankshaft."  Here the rolling part of an order at a station is the
response projected on the rigid-body mode(s) with the inertia as weight::

    rolling_s = rho_s * sum_j J_j rho_j theta_j / sum_j J_j rho_j^2

(``rho`` the speed ratio of each station to the reference, so angles on a geared branch
are referred through the gear ratios; one such term per group of stations joined by
springs or dampers that no spring ties to ground); the vibratory part is
``theta - rolling``.
Being the modal coordinate of the rigid-body mode (the modes are orthogonal in the
inertia), the rolling part causes no twist and the vibratory part has no rigid-body
content.  A train tied to ground by a spring has no rigid-body mode: vibratory =
absolute.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from ..errors import AnalysisError
from ._common import (
    bad_limit,
    index_of,
    per_order_verdict,
    rpm_window,
    synthesis_amplitude,
    window_extra,
)
from .base import Series, speed_mask, verdict_from_curve

#: Seed 001: 0.1 deg at the crank front end, per order.
CRANK_FRONT_END = float(np.deg2rad(0.1))

#: Parts of a station angle an angle limit can judge.
PARTS = ("absolute", "vibratory")


def rigid_body_modes(system) -> np.ndarray:
    """The rigid-body modes of an assembled train, as station angles.

    Parameters
    ----------
    system : System
        ``torsion.assemble(train)``.

    Returns
    -------
    numpy.ndarray, shape (n_stations, n_rigid)
        One column per group of stations joined by springs or dampers that no spring
        ties to ground: the speed ratio ``rho_s`` of each of its stations (0
        elsewhere), i.e. the station angles when the group turns rigidly by one radian
        at the reference speed.  No columns for a train tied to ground.  (A viscous
        damper's ring, joined to its hub by fluid damping only, turns with the train.)
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    n = len(system.stations)
    nq = system.n_dofs
    if system.rigid_body_count == 0:
        return np.zeros((n, 0))
    BT = (system.B @ system.T).tocoo()
    k = np.asarray(system.element_stiffness, dtype=float)
    c = np.asarray(system.element_damping, dtype=float)
    live = (BT.data != 0) & ((k[BT.row] > 0) | (c[BT.row] > 0))
    rows, cols = BT.row[live], BT.col[live]
    # an element with two coordinates joins them (a spring or a damper: a viscous
    # damper's ring turns with the train); a spring with one ties it to ground (node nq)
    order = np.argsort(rows, kind="stable")
    rows, cols = rows[order], cols[order]
    first = np.r_[True, rows[1:] != rows[:-1]] if rows.size else np.zeros(0, bool)
    last = np.r_[rows[1:] != rows[:-1], True] if rows.size else np.zeros(0, bool)
    single = (first & last)[last]
    a = cols[first]
    b = np.where(first & last, nq, cols)[last]
    keep = ~single | (k[rows[last]] > 0)      # a damper to ground does not tie
    a, b = a[keep], b[keep]
    adj = sp.csr_matrix((np.ones(a.size), (a, b)), shape=(nq + 1, nq + 1))
    _, label = connected_components(adj, directed=False)
    free = np.setdiff1d(np.unique(label[:nq]), [label[nq]])
    station_label = label[:nq][system.T.tocsr().indices]   # one coordinate per station
    rho = np.asarray(system.speed_ratio, dtype=float)
    R = np.where(station_label[:, None] == free[None, :], rho[:, None], 0.0)
    return R


def system_of(response, train, system=None):
    """The assembled system of ``train``, kept with ``response`` (assembled once).

    The checks of every angle and twist limit of a response share it.

    Parameters
    ----------
    response : ResponseResult
        A forced response of the train (its cache keeps the system; an object without
        one, e.g. an array-only stand-in, keeps nothing).
    train : Train
        The model's train.
    system : System, optional
        ``assemble(train)`` when the caller has it already (kept for later calls);
        default: the one kept, else assembled.

    Returns
    -------
    System
    """
    key = ("criteria.system", id(train))
    memo = getattr(response, "_memo", None)
    if memo is not None and key in memo and memo[key].train is train:
        return memo[key]
    if system is None:
        from ..assembly.system import assemble

        system = assemble(train)
    if memo is not None:
        memo[key] = system
    return system


def angle_parts(response, train, group=None) -> tuple[np.ndarray, np.ndarray]:
    """Rolling (rigid-body) and vibratory parts of every station angle of a response.

    Parameters
    ----------
    response : ResponseResult
        Forced response with ``angle`` (n_s, n_o, n_stations) for every station.
    train : Train
        The model's train (inertias, speed ratios).
    group : sequence of str, optional
        Stations whose common motion is the rolling part (e.g. the crankshaft's: seed
        001's "no relative torsion of the crankshaft"), for a train where that body is
        not free as a whole (an engine behind a dual-mass flywheel or a soft coupling
        swings rigidly against the rest in an elastic mode of the train).  Then
        ``rolling_s = rho_s sum_g J_g rho_g theta_g / sum_g J_g rho_g^2`` over the
        group, at every station.  Default: the train's rigid-body mode(s).

    Returns
    -------
    rolling, vibratory : numpy.ndarray of complex, shape (n_s, n_o, n_stations)
        ``rolling = R (R^T J R)^-1 R^T J theta`` (R: :func:`rigid_body_modes`, or the
        group's rigid rotation, J: the station inertias) and ``vibratory = theta -
        rolling``, in the response's station order, rad.  Rolling + vibratory = the
        response's angle exactly.
    """
    group = tuple(group) if group else None
    key = ("criteria.angle_parts", id(train), group)
    memo = getattr(response, "_memo", None)
    if memo is not None and key in memo:
        return memo[key]
    system = system_of(response, train)
    theta = np.asarray(response.angle)
    names = list(response.stations)
    pos = {n: i for i, n in enumerate(system.stations)}
    missing = [n for n in system.stations if n not in set(names)]
    if missing:
        raise AnalysisError(f"the rolling/vibratory split needs the angle of every station;"
                            f" the response lacks {', '.join(missing[:5])}")
    take = np.array([pos[n] for n in names])
    if group is None:
        R = rigid_body_modes(system)[take]              # (n_st, n_rb), response order
    else:
        unknown = [g for g in group if g not in pos]
        if unknown:
            raise AnalysisError(f"rolling_stations: no station called {unknown[0]!r}")
        rho = np.asarray(system.speed_ratio, dtype=float)[take]
        Rall = rho[:, None]                             # the group's rigid rotation ...
        inside = np.isin(np.asarray(names), np.asarray(group))
        J = np.asarray(system.station_inertia, dtype=float)[take]
        if not np.any(J[inside] > 0):
            raise AnalysisError("rolling_stations: the stations named carry no inertia")
        W = np.where(inside, J, 0.0)[:, None] * Rall   # ... weighted over the group only
        coef = (theta @ W) / float(Rall[:, 0] @ W[:, 0])
        rolling = coef * Rall[:, 0]
        parts = (rolling, theta - rolling)
        if memo is not None:
            memo[key] = parts
        return parts
    if R.shape[1] == 0:
        parts = (np.zeros_like(theta), theta.copy())
    else:
        J = np.asarray(system.station_inertia, dtype=float)[take]
        W = R * J[:, None]                              # J R
        G = R.T @ W                                     # R^T J R (diagonal: groups)
        coef = np.linalg.solve(G, (theta @ W).reshape(-1, R.shape[1]).T).T
        rolling = (coef @ R.T).reshape(theta.shape)
        parts = (rolling, theta - rolling)
    if memo is not None:
        memo[key] = parts
    return parts


def twist_between(response, train, a: str, b: str) -> np.ndarray:
    """Twist of every order between stations ``a`` and ``b``, referred to ``a``'s shaft.

    Parameters
    ----------
    response : ResponseResult
        Forced response.
    train : Train
        The model's train (speed ratios).
    a, b : str
        Station names.

    Returns
    -------
    numpy.ndarray of complex, shape (n_s, n_o)
        ``theta_a - (rho_a / rho_b) theta_b``, rad: ``b``'s angle (in its own rotation)
        is referred to ``a``'s rotation through the speed ratio, so a rigid rotation of
        a geared train gives no twist.
    """
    system = system_of(response, train)
    ia = index_of(response.stations, a, "station")
    ib = index_of(response.stations, b, "station")
    rho = np.asarray(system.speed_ratio, dtype=float)
    ra, rb = rho[system.station_index(a)], rho[system.station_index(b)]
    th = np.asarray(response.angle)
    return th[:, :, ia] - (ra / rb) * th[:, :, ib]


def synthesised_angles(response, angles) -> np.ndarray:
    """Synthesised amplitude (half peak-to-peak) of per-order angles, by the response's
    own synthesis.

    Parameters
    ----------
    response : ResponseResult
        The response (its orders and cycle); array-only stand-ins use
        :func:`torsion.criteria.synthesised_amplitude`.
    angles : array_like, complex, shape (n_s, n_o, n_items)
        Per-order angles, e.g. the vibratory part of :func:`angle_parts`.

    Returns
    -------
    numpy.ndarray, shape (n_s, n_items)
    """
    from dataclasses import is_dataclass

    x = np.asarray(angles)
    if not is_dataclass(response):
        from .base import synthesised_amplitude

        return np.asarray(synthesised_amplitude(x, response.orders), dtype=float)
    names = tuple(f"item {i}" for i in range(x.shape[2]))
    one = replace(response, angle=x, stations=names)
    return np.asarray(one.synthesis("angle").amplitude, dtype=float)


def _synthesised(response, per_order: np.ndarray, name: str) -> np.ndarray:
    """Synthesised amplitude of one complex per-order curve (n_s, n_o)."""
    return synthesised_angles(response, np.asarray(per_order)[:, :, None])[:, 0]


def _at(i_speed, order_index, curves, basis):
    """Values of each curve at the worst point (per order: the worst order)."""
    out = {}
    for key, c in curves.items():
        if basis == "order":
            out[key] = float(np.abs(c[0][i_speed, order_index]))
        else:
            out[key] = float(c[1][i_speed])
    return out


def _angle_rows(item, what, unit_value, response, curves, part, basis, limit, window):
    """Verdict of ``curves[part]`` with the other parts at its worst point in extras.

    ``curves`` maps a part name to ``(per_order complex (n_s, n_o), synthesised (n_s,))``.
    """
    speeds = response.speeds_rpm
    per, syn = curves[part]
    if basis == "order":
        v = per_order_verdict(item, f"{what} per order", unit_value, speeds, response.orders,
                              np.abs(per), limit, window)
    else:
        v = verdict_from_curve(item, f"{what}, synthesised", unit_value, speeds, syn, limit,
                               mask=speed_mask(speeds, window),
                               series_label="synthesised amplitude")
    if v.speed_rpm is not None:
        i = int(np.argmin(np.abs(np.asarray(speeds) - v.speed_rpm)))
        k = None
        if basis == "order":
            k = int(np.flatnonzero(np.asarray(response.orders) == v.extras["order"])[0])
        v.extras["at_worst"] = _at(i, k, curves, basis)
    return v


@dataclass(frozen=True)
class AngleLimit:
    """Maximum angle amplitude at a station.

    Parameters
    ----------
    at : str
        Station (inertia) name.
    max : float
        Largest allowed amplitude (0-peak), rad.
    basis : str, optional
        ``"order"`` (default): each order's amplitude; ``"combined"``: the amplitude of
        the synthesised waveform (half its peak-to-peak).
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) where the limit applies; default: see
        ``speeds``.
    part : str, optional
        ``"absolute"`` (default): the station's whole angle, rigid-body swing included;
        ``"vibratory"``: without the rolling (rigid-body) part (module docstring).  Rows
        of either carry the absolute, rolling and vibratory values at the worst point
        (extra ``at_worst``); absolute rows also the worst vibratory value.
    speeds : str, optional
        Without ``range``: ``"operating"`` (default) judges the ``[operating] range``
        when the model has one (else the whole sweep); ``"sweep"``: every speed analysed.
    rolling_stations : tuple of str, optional
        Stations whose common motion is the rolling part (the crankshaft's, for an
        engine behind a dual-mass flywheel or a soft coupling); default the train's
        rigid-body mode(s).  See :func:`angle_parts`.
    """

    at: str
    max: float
    basis: str = "order"
    range: tuple | None = None
    part: str = "absolute"
    speeds: str = "operating"
    rolling_stations: tuple | None = None
    type: ClassVar[str] = "angle"

    def __post_init__(self):
        if self.rolling_stations is not None and self.part != "vibratory":
            raise bad_limit(self, "rolling_stations",
                            "rolling_stations needs part = \"vibratory\"")

    def check(self, response, train) -> list:
        """Verdict rows for a forced response (see :class:`torsion.criteria.Verdict`).

        Parameters
        ----------
        response : ResponseResult
            Forced response with ``angle`` (n_s, n_o, n_stations) rad.
        train : Train
            The model\'s train (inertias and speed ratios for the rolling part).

        Returns
        -------
        list of Verdict
        """
        if self.part not in PARTS:
            raise AnalysisError(f"angle limit at {self.at!r}: part must be one of "
                                f"{', '.join(PARTS)}, got {self.part!r}")
        s = index_of(response.stations, self.at, "station")
        window = rpm_window(self.range)
        absolute = np.asarray(response.angle)[:, :, s]
        if self.basis == "order":
            syn_abs = None
        else:
            syn_abs = synthesis_amplitude(response, "angle", s)
        try:
            rolling, vibratory = (p[:, :, s] for p in angle_parts(
                response, train, self.rolling_stations))
        except AnalysisError:
            if self.part == "vibratory":
                raise
            rolling = vibratory = None
        curves = {"absolute": (absolute, syn_abs)}
        if rolling is not None:
            if self.basis == "order":
                curves["rolling"] = (rolling, None)
                curves["vibratory"] = (vibratory, None)
            else:
                curves["rolling"] = (rolling, _synthesised(response, rolling, self.at))
                curves["vibratory"] = (vibratory, _synthesised(response, vibratory, self.at))
        what = "angle" if self.part == "absolute" else "vibratory angle"
        v = _angle_rows(self.at, what, "rad", response, curves, self.part, self.basis,
                        self.max, window)
        v.extras["part"] = self.part
        if rolling is not None:
            other = "vibratory" if self.part == "absolute" else "absolute"
            w = _angle_rows(self.at, other, "rad", response, curves, other, self.basis,
                            self.max, window)
            if self.part == "absolute":
                v.extras["vibratory_worst"] = w.worst if w.speed_rpm is not None else None
                v.extras["vibratory_speed_rpm"] = w.speed_rpm
            # the other part drawn for comparison (no limit line: it is not judged)
            s0 = w.series[0]
            label = ("vibratory part (not judged)" if other == "vibratory" else
                     "absolute, rolling included (not judged)")
            v = replace(v, series=v.series + (Series(label, s0.speeds_rpm, s0.value,
                                                     np.full(len(s0.value), np.nan)),))
        v.extras.update(window_extra(window))
        return [v]


@dataclass(frozen=True)
class TwistLimit:
    """Maximum twist (relative angle) between two stations.

    Parameters
    ----------
    between : (str, str)
        The two stations ``(a, b)``; the twist is ``theta_a - (rho_a / rho_b) theta_b``,
        referred to ``a``'s shaft (``rho``: speed ratios), so across a gear the angle of
        ``b`` is referred through the ratio.
    max : float
        Largest allowed amplitude (0-peak), rad.
    basis : str, optional
        ``"order"`` (default) or ``"combined"`` (synthesised), as for :class:`AngleLimit`.
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) where the limit applies.
    speeds : str, optional
        ``"operating"`` (default) or ``"sweep"``, as for :class:`AngleLimit`.
    """

    between: tuple
    max: float
    basis: str = "order"
    range: tuple | None = None
    speeds: str = "operating"
    type: ClassVar[str] = "twist"

    def __post_init__(self):
        b = self.between
        if isinstance(b, str) or len(b) != 2:
            raise bad_limit(self, "between", "expected two station names, e.g. [\"A\", "
                            f"\"B\"], got {list(b) if isinstance(b, tuple) else b!r}")
        if b[0] == b[1]:
            raise bad_limit(self, "between", "a twist needs two different stations, got "
                            f"{b[0]!r} twice")

    def check(self, response, train) -> list:
        """Verdict rows for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Forced response with ``angle`` of both stations.
        train : Train
            The model's train (speed ratios).

        Returns
        -------
        list of Verdict
        """
        a, b = self.between
        tw = twist_between(response, train, a, b)
        syn = None if self.basis == "order" else _synthesised(response, tw, f"{a}-{b}")
        window = rpm_window(self.range)
        v = _angle_rows(f"{a} to {b}", "twist", "rad", response, {"twist": (tw, syn)},
                        "twist", self.basis, self.max, window)
        v.extras.pop("at_worst", None)
        v.extras["between"] = [a, b]
        v.extras.update(window_extra(window))
        return [v]
