"""The Campbell diagram of a train with speed-dependent stiffness (pendulum absorbers).

A centrifugal pendulum absorber's stiffness grows with the square of the speed
(:mod:`torsion.assembly.speed`), so the natural frequencies depend on the speed: each
speed of the grid is solved on its own, ``K(Omega) = K_0 + Omega^2 K_2`` against ``M``
(one dense symmetric eigen-solve per speed in the reduced coordinates; a train with
massless coordinates is re-assembled at each speed and solved by
:func:`~torsion.analysis.modal.natural_modes`).  The mode shapes used for the crossings'
strengths are those at each crossing's own speed (:func:`crossing_modes`; the shapes
change with the speed, e.g. a mode that leaves the hub at rest near the absorber's
tuned order).

The absorber's own mode runs along ``n x speed`` (its tuning order; exactly so on a
rigid hub, nearly so when the absorber is light).  It is not a structural resonance of
concern: a mode whose kinetic energy at a crossing lies mostly (> 1/2) in pendulum
stations is labelled the *absorber mode* -- its crossings are listed in
``significance["absorber_crossings"]`` and never significant, and
``significance["absorbers"]`` names each absorber with its order and, per grid speed,
the absorber mode's number (:func:`absorber_modes`).
"""

from __future__ import annotations

import numpy as np

from ..assembly.speed import has_speed_stiffness, modal_speed, speed_elements, system_at_speed
from ..units import RPM

#: A mode is the absorber's where this share of its kinetic energy is in pendulum stations.
ABSORBER_SHARE = 0.5


def prepare(model, system, op):
    """What :func:`torsion.analysis.campbell.campbell` needs for a speed-dependent train.

    Parameters
    ----------
    model : Model
    system : System
        Assembled at standstill (the speed terms not in ``K``).
    op : Operating

    Returns
    -------
    None or (Operating, System, callable, callable)
        None without speed-dependent elements.  Else the operating conditions with the
        sweep widened to cover the margin band, the system linearised at the modal
        speed, ``frequencies(nm) -> (freq, share)`` on the widened grid
        (:func:`speed_frequencies`) and ``describe(share)`` (:func:`absorber_modes`).
    """
    if not has_speed_stiffness(system):
        return None
    from dataclasses import replace

    lo, hi = op.sweep
    if op.range is not None:
        lo = min(lo, max(0.0, op.range[0] * (1 - op.margin / 100)))
        hi = max(hi, op.range[1] * (1 + op.margin / 100))
    if (lo, hi) != tuple(op.sweep):
        op = replace(op, sweep=(lo, hi))
    ref = system_at_speed(system, modal_speed(model, op, system))

    def frequencies(nm: int):
        return speed_frequencies(system, op.speed_grid(), nm, ref.rigid_body_count)

    def describe(share):
        return absorber_modes(model.train, system, share)

    return op, ref, frequencies, describe


def _pendulums(system):
    """``[(station index, coefficient)]`` of the speed-dependent springs' free ends."""
    ea = system.element_arrays
    out = []
    for e, c in speed_elements(system):
        st = int(ea["to"][e]) if ea["to"][e] >= 0 else int(ea["from"][e])
        out.append((st, c))
    return out


def speed_frequencies(system, speeds, nm: int, n_rigid: int):
    """Natural frequencies and pendulum energy shares at each speed.

    Parameters
    ----------
    system : System
        At standstill.
    speeds : numpy.ndarray
        Reference speeds, rad/s.
    nm : int
        Number of lowest elastic modes.
    n_rigid : int
        Rigid-body modes of the running train (dropped; at standstill a pendulum's
        zero frequency is kept: its absorber line starts at 0).

    Returns
    -------
    freq : numpy.ndarray, shape (n_speeds, nm)
        rad/s.
    share : numpy.ndarray, shape (n_speeds, nm, n_absorbers)
        The fraction of each mode's kinetic energy in each absorber's station (in the
        order of :func:`~torsion.assembly.speed.speed_elements`).
    """
    from scipy.linalg import eigh

    speeds = np.asarray(speeds, float)
    pend = np.array([i for i, _ in _pendulums(system)], dtype=int)
    J = np.asarray(system.station_inertia, float)
    freq = np.full((speeds.size, nm), np.nan)
    share = np.zeros((speeds.size, nm, pend.size))
    M = system.M.toarray()
    if np.all(np.diag(M) > 0):
        BT = (system.B @ system.T).tocsr()
        K0 = system.K.toarray()
        K2 = np.zeros_like(K0)
        for e, c in speed_elements(system):
            b = BT[e].toarray().ravel()
            K2 += c * np.outer(b, b)
        T = system.T.tocsr()
        for i, s in enumerate(speeds):
            lam, v = eigh(K0 + s * s * K2, M)
            lam, v = lam[n_rigid:n_rigid + nm], v[:, n_rigid:n_rigid + nm]
            freq[i, :lam.size] = np.sqrt(np.maximum(lam, 0.0))
            th = T @ v
            ke = J[:, None] * th * th
            share[i, :lam.size] = (ke[pend] / ke.sum(axis=0)).T
        return freq, share
    from .modal import natural_modes  # massless coordinates: condensed per speed

    for i, s in enumerate(speeds):
        sy = system_at_speed(system, s)
        extra = max(0, sy.rigid_body_count - n_rigid)   # free pendulums at standstill
        md = natural_modes(sy, count=max(1, nm - extra), damped=False)
        sh = np.asarray(md.shapes, float)
        ke = J[:, None] * sh * sh
        sh_p = (ke[pend] / ke.sum(axis=0)).T
        om = np.concatenate([np.zeros(extra), md.omega])
        sh_p = np.concatenate([np.full((extra, pend.size), 1.0 / max(pend.size, 1)),
                               sh_p])
        k = min(nm, om.size)
        freq[i, :k], share[i, :k] = om[:k], sh_p[:k]
    return freq, share


def absorber_modes(train, system, share) -> list[dict]:
    """Per absorber: its name, order and absorber mode (1-based) at each speed.

    Parameters
    ----------
    train : Train
        The model's train (with its components, for the names and orders).
    system : System
        The assembled train.
    share : numpy.ndarray, shape (n_speeds, nm, n_absorbers)
        From :func:`speed_frequencies`.

    Returns
    -------
    list of dict
        ``{"name", "station", "order", "mode"}``: ``order`` of the reference speed
        (``sqrt(coefficient / J_a)``, the tuning order times the hub's speed ratio),
        ``mode`` a list over the speeds, 0 where no mode is mostly this absorber's.
    """
    comps = {f"{c.name}.pendulum": c.name for c in train.components
             if getattr(c, "table", "") == "pendulum_absorber"}
    out = []
    J = system.station_inertia
    for j, (st, c) in enumerate(_pendulums(system)):
        sh = share[:, :, j]
        best = np.argmax(sh, axis=1)
        on = sh[np.arange(sh.shape[0]), best] > ABSORBER_SHARE
        station = system.stations[st]
        out.append({"name": comps.get(station, station), "station": station,
                    "order": float(np.sqrt(c / J[st])),
                    "mode": [int(m) + 1 if ok else 0
                             for m, ok in zip(best, on, strict=True)]})
    return out


def is_absorber_crossing(grid, share, mode: int, speed: float) -> bool:
    """True if mode ``mode`` is mostly the absorbers' at ``speed``.

    Parameters
    ----------
    grid : numpy.ndarray
        The speeds of ``share``, rad/s.
    share : numpy.ndarray, shape (n_speeds, nm, n_absorbers)
        From :func:`speed_frequencies`.
    mode : int
        Mode index, 0-based.
    speed : float
        Speed of the crossing, rad/s (the nearest grid speed is used).

    Returns
    -------
    bool
    """
    i = int(np.argmin(np.abs(np.asarray(grid) - speed)))
    return bool(share[i, mode].sum() > ABSORBER_SHARE)


def absorber_note(order: float, mode: int, speed: float) -> dict:
    """The JSON entry of an absorber-mode crossing.

    Parameters
    ----------
    order : float
        The crossing's order.
    mode : int
        Mode index, 0-based (reported 1-based).
    speed : float
        Its speed, rad/s.

    Returns
    -------
    dict
        ``order``, ``mode``, ``speed_rpm`` and ``note``.
    """
    return {"order": float(order), "mode": mode + 1, "speed_rpm": float(speed / RPM),
            "note": "absorber mode (the pendulum's own line, n x speed): not a "
                    "structural resonance"}


def crossing_modes(system, items, count: int):
    """The mode shapes of each crossing at its own speed, one column per crossing.

    For the strengths of a speed-dependent train: a mode's shape changes with the speed
    (near an absorber's veering, a mode can move the hub at one speed and leave it at
    rest at another), so the shape of the top of the range misjudges a crossing far
    below it.

    Parameters
    ----------
    system : System
        At standstill (the speed terms not in ``K``).
    items : list of (order, mode index, speed, frequency)
        The crossings (speeds rad/s, > 0).
    count : int
        Modes solved at each speed (at least the largest mode index + 1).

    Returns
    -------
    types.SimpleNamespace
        ``shapes`` (n_stations, n_items), ``twist`` (n_elements, n_items) **times the
        element stiffness at the crossing's speed** (so ``element_stiffness`` is 1:
        the pendulum spring's stiffness depends on the speed), ``modal_inertia``
        (n_items), ``elements``; column ``j`` is mode ``items[j][1]`` at speed
        ``items[j][2]``, of the functions' ``modes`` argument in
        :mod:`torsion.analysis.campbell`.
    """
    from types import SimpleNamespace

    from .modal import natural_modes

    shapes = twist = None
    modal_inertia = np.ones(len(items))
    solved = {}
    names = ()
    for j, (_n, m, sp, _f) in enumerate(items):
        md = solved.get(sp)
        if md is None:
            md = solved[sp] = natural_modes(system_at_speed(system, sp), count=count,
                                            damped=False)
        if shapes is None:
            names = md.elements
            shapes = np.zeros((md.shapes.shape[0], len(items)))
            twist = np.zeros((md.twist.shape[0], len(items)))
        if m < len(md):
            shapes[:, j] = np.real(md.shapes[:, m])
            twist[:, j] = md.element_stiffness * np.real(md.twist[:, m])
            modal_inertia[j] = md.modal_inertia[m]
    if shapes is None:
        shapes, twist = np.zeros((len(system.stations), 0)), np.zeros((0, 0))
    return SimpleNamespace(shapes=shapes, twist=twist, modal_inertia=modal_inertia,
                           element_stiffness=np.ones(twist.shape[0]), elements=names)
