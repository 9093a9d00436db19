"""Post-processing of the forced response (see :mod:`torsion.analysis.forced`): stress
factors, the torques of rigid meshes from the station force balance, and the static
mean torques of elements and meshes (one cumulative sum over a depth-first order for a
tree; the stiffness matrix for a statically indeterminate train).  Stations and elements
are mapped by index arrays built once per system, never by a name search per station.
"""

from __future__ import annotations

import math

import numpy as np

from ..assembly.element_data import derived
from ..assembly.system import System
from ..errors import ModelError
from ..excitation.base import HarmonicLoad
from ..model.parts import GROUND
from ..model.topology import cut_side, rooted_tree, subtree_sizes
from .forced_kernels import _Operator


def _stress_factor(system: System) -> np.ndarray:
    """``scf / Zp`` of every element, 1/m^3 (NaN for meshes and shafts without diameter)."""
    made = system._element_data.get("stress_factor")   # made by assemble()
    if made is not None:
        return made.copy()
    factor = np.full(len(system.elements), np.nan)
    shafts = system.train.shafts
    # assemble() makes the shafts the first elements, in model order.  Zp as
    # Shaft.polar_modulus computes it, pi (D^4 - d^4) / (16 D), written out (scalar
    # pow, so the same numbers; no property call per shaft)
    nan, pi = float("nan"), math.pi
    factor[:len(shafts)] = [
        nan if (d := p.diameter) is None
        else p.scf / (pi * (d**4 - p.inner_diameter**4) / (16.0 * d)) for p in shafts]
    return factor


def _rigid_mesh_weights(system: System):
    """Weights giving each rigid mesh's torque from the station force balance.

    For a rigid mesh ``from`` a, ``to`` b with ratio n (speed a / speed b), cut the
    tree at the mesh and let S be the part on b's side.  A rotation of S proportional
    to the speeds (``rho_s = speed_s / speed_b``) twists no element inside S, so its
    virtual work gives the mesh torque referred to the ``from`` side::

        T_mesh = -(1/n) sum_{s in S} rho_s g_s,
        g_s = tau_s - J_s theta_s'' - c_s theta_s' - (B^T T_el)_s,

    (``B^T T_el``: the restoring torques of the elements on the stations; only elements
    to ground inside S contribute).  Modal damping ratios belong to no station and are
    not included.  Sign: as for a flexible mesh, positive when the ``from`` gear leads.

    Returns
    -------
    W : numpy.ndarray, shape (n_stations, n_rigid)
    rigid_cols, flex_cols : list of int
        Gear indices of rigid / flexible meshes.
    flex_el : list of int
        Element index of each flexible mesh.
    """
    train = system.train
    rigid_cols, flex_cols, flex_el = [], [], []
    rigid = []
    for g_i, g in enumerate(train.gears):
        if g.rigid:
            rigid_cols.append(g_i)
            rigid.append(g)
        else:
            flex_cols.append(g_i)
            flex_el.append(system.element_index(g.name))
    W = np.zeros((len(system.stations), len(rigid)))
    if not rigid:
        return W, rigid_cols, flex_cols, flex_el
    # cut the tree of connections (not to ground) at each rigid mesh: the side of its
    # 'to' gear is a subtree or the complement of one in a depth-first order
    conns = [c for c in train.connections if GROUND not in (c.from_, c.to)]
    ca = system.station_indices([c.from_ for c in conns])
    cb = system.station_indices([c.to for c in conns])
    tree = rooted_tree(len(system.stations), ca, cb, 0, depth_first=True)
    size = subtree_sizes(tree.order, tree.parent)
    edge_of = {c.name: e for e, c in enumerate(conns)}
    ratio = system.speed_ratio
    gto = system.station_indices([g.to for g in rigid])
    side = np.stack([cut_side(tree, size, edge_of[g.name], int(b0))
                     for g, b0 in zip(rigid, gto, strict=True)], axis=1)
    gr = np.array([g.ratio for g in rigid], dtype=float)
    W = np.where(side, -(ratio[:, None] / ratio[gto][None, :]) / gr[None, :], 0.0)
    return W, rigid_cols, flex_cols, flex_el


def _net_mean(system: System, load: HarmonicLoad) -> np.ndarray:
    """Net mean torque referred to the reference shaft, N*m, per speed.

    ``sum_s rho_s mean_s``; a net below ``1e-12`` of the gross ``sum_s |rho_s mean_s|``
    is round-off of a balanced train (e.g. a ``balance`` load) and reported as 0.
    """
    if load.mean is None:
        return np.zeros(len(load.speeds))
    rho = np.asarray(system.speed_ratio, float)[_load_index(system, load)]
    return _balanced(np.asarray(load.mean, float), rho)


def _balanced(mean: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """``mean @ rho``, with a net below 1e-12 of the gross set to 0 (round-off)."""
    net = mean @ rho
    gross = np.abs(mean) @ np.abs(rho)
    return np.where(np.abs(net) <= 1e-12 * gross, 0.0, net)


def _load_index(system: System, load: HarmonicLoad) -> np.ndarray:
    """Indices of the load's stations among the system's (no list search per station)."""
    if tuple(load.stations) == tuple(system.stations):
        return np.arange(len(system.stations))
    try:
        return system.station_indices(load.stations)
    except ModelError as exc:
        name = str(exc).split("called ", 1)[-1]
        raise ModelError(f"the load acts on {name}, which is no station of "
                         "the system") from None


def _station_indices(system: System, names) -> np.ndarray:
    """Indices of the named stations (no list search per station)."""
    return system.station_indices(names)


def _mean_tree(system: System):
    """The topology for the static mean torques, or None if it is not a tree (made once
    per system: kept with it while its element arrays, speed ratios and train are the
    same objects; see :func:`_make_mean_tree`)."""
    arr = system.element_arrays
    return derived(system, "mean_tree", (arr["from"], arr["to"], arr["ratio"],
                                         arr["stiffness"], system.speed_ratio, system.train,
                                         system.stations),
                   lambda: _make_mean_tree(system))


def _make_mean_tree(system: System):
    """The topology for the static mean torques, or None if it is not a tree.

    Nodes are the stations and ground; edges every element (shafts, flexible meshes)
    and rigid mesh.  An element to ground without stiffness (a dashpot) carries no
    mean torque and is left out.  The train is statically determinate when these edges
    form a tree (at most one tie to ground); the torque of every edge is then the sum
    of the mean torques on one side of it.

    Returns
    -------
    dict or None
        ``root`` (the ground node ``n`` or the reference station), ``pos`` and
        ``size`` (each node's place in the depth-first preorder and its subtree's
        size: the subtree is ``order[pos:pos + size]``), ``order``, and per edge:
        ``kind`` (0 element, 1 rigid mesh), ``col`` (element or gear index),
        ``child`` (the end away from the root), ``child_is_to``, ``rho_from`` (speed
        ratio of the ``from`` side; the ``to`` side's for a shaft from ground).
    """
    n = len(system.stations)
    rho = np.asarray(system.speed_ratio, float)
    arr = system.element_arrays
    ea, eb = (np.where(arr[k] < 0, n, arr[k]) for k in ("from", "to"))  # ground: node n
    er, ek = arr["ratio"], arr["stiffness"]
    use = ~(((ea == n) | (eb == n)) & (ek == 0))  # a dashpot to ground carries none
    rigid = [(g_i, g) for g_i, g in enumerate(system.train.gears) if g.rigid]
    ga = system.station_indices([g.from_ for _, g in rigid])  # (gears: never ground)
    gb = system.station_indices([g.to for _, g in rigid])
    ends = np.concatenate([np.stack([ea[use], eb[use]], axis=1),
                           np.stack([ga, gb], axis=1)])
    kind = np.concatenate([np.zeros(int(use.sum()), int), np.ones(len(rigid), int)])
    col = np.concatenate([np.flatnonzero(use), np.array([g_i for g_i, _ in rigid], int)])
    ratio = np.concatenate([er[use], np.array([g.ratio for _, g in rigid], float)])
    ab = ends.reshape(-1, 2)
    grounded = bool(np.any(ab == n))
    nodes = n + 1 if grounded else n
    if len(ends) != nodes - 1:
        return None
    root = n if grounded else int(system.station_indices([system.train.reference_station])[0])
    try:
        tree = rooted_tree(n + 1, ab[:, 0], ab[:, 1], root, depth_first=True)
    except ValueError:          # two edges between one pair: statically indeterminate
        return None
    order = tree.order
    if order.size != nodes:
        return None
    pos = tree.position
    size = subtree_sizes(order, tree.parent)
    child = np.where(pos[ab[:, 0]] > pos[ab[:, 1]], ab[:, 0], ab[:, 1])
    rho_g = np.concatenate([rho, [0.0]])
    rho_from = np.where(ab[:, 0] == n, rho_g[ab[:, 1]] * np.asarray(ratio, float),
                        rho_g[ab[:, 0]])
    return {"root": root, "grounded": grounded, "order": order, "pos": pos, "size": size,
            "kind": kind, "col": col, "child": child,
            "child_is_to": child == ab[:, 1], "rho_from": rho_from}


def _subtree_sizes(order: np.ndarray, pred: np.ndarray, nodes: int) -> np.ndarray:
    """Size of every node's subtree (:func:`torsion.model.topology.subtree_sizes`)."""
    return subtree_sizes(order, np.asarray(pred)[:nodes])


def _mean_torque(system: System, op: _Operator, load: HarmonicLoad, W, rigid_cols,
                 flex_cols, flex_el):
    """Static element and mesh torques from the mean torques of drivers and loads.

    For a tree (see :func:`_mean_tree`) the torque of an edge is the sum of the mean
    torques on its side away from the root, referred through the speed ratios:
    cutting edge ``e`` (``from`` a) and rotating the part ``S`` beyond it by the speed
    ratios twists nothing in ``S``, so ``T_e = -+ sum_{s in S} rho_s g_s / rho_a`` (minus
    when ``S`` holds the ``to`` end).  ``g_s = tau_s - J_s rho_s alpha`` with the
    rigid-body acceleration ``alpha = net / sum_s J_s rho_s^2`` of a free train whose
    mean torques do not balance (d'Alembert; ``alpha = 0`` when tied to ground or when
    ``net = 0``, the steady operating point).  One cumulative sum over the depth-first
    order gives every subtree at every speed: O(n) per speed.  A statically
    indeterminate train (ties to ground at both ends, parallel elements) is solved on
    the stiffness matrix instead.
    """
    ns = len(load.speeds)
    ne = len(system.elements)
    ng = len(system.train.gears)
    mean = np.zeros((ns, ne))
    gmean = np.zeros((ns, ng))
    if load.mean is None:
        return mean, gmean
    tau = np.zeros((ns, len(system.stations)))
    tau[:, _load_index(system, load)] = np.asarray(load.mean, dtype=float)
    topo = _mean_tree(system)
    if topo is None:
        return _mean_torque_stiffness(system, op, tau, W, rigid_cols, flex_cols, flex_el)
    n = len(system.stations)
    rho = np.asarray(system.speed_ratio, float)
    J = np.asarray(system.station_inertia, float)
    if topo["grounded"]:
        alpha = np.zeros(ns)
    else:
        idx = _load_index(system, load)
        if np.unique(idx).size == idx.size:  # the load's own stations, not all of them
            net = _balanced(np.asarray(load.mean, dtype=float), rho[idx])
        else:
            net = _balanced(tau, rho)
        jr = float(J @ rho**2)
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.where(net == 0, 0.0, net / jr) if jr > 0 else \
                np.where(net == 0, 0.0, np.nan)
    # stations along the first axis: the gathers below take whole rows
    u = np.zeros((n + 1, ns))
    u[:n] = rho[:, None] * (tau.T - np.outer(J * rho, alpha))
    cs = np.zeros((topo["order"].size + 1, ns))
    np.cumsum(u[topo["order"]], axis=0, out=cs[1:])
    c = topo["child"]
    p0 = topo["pos"][c]
    U = cs[p0 + topo["size"][c]] - cs[p0]
    T = (np.where(topo["child_is_to"][:, None], -U, U) / topo["rho_from"][:, None]
         + 0.0).T  # + 0.0: no -0 in the output
    k = topo["kind"]
    mean[:, topo["col"][k == 0]] = T[:, k == 0]
    gmean[:, topo["col"][k == 1]] = T[:, k == 1]
    if flex_cols:
        gmean[:, flex_cols] = mean[:, flex_el]
    return mean, gmean


def _mean_torque_stiffness(system: System, op: _Operator, tau, W, rigid_cols, flex_cols,
                           flex_el):
    """Static torques of a statically indeterminate train from ``K q = f`` (d'Alembert
    for a net torque: each free group accelerates as a rigid body)."""
    import scipy.linalg as sla

    ns = tau.shape[0]
    mean = np.zeros((ns, len(system.elements)))
    gmean = np.zeros((ns, len(system.train.gears)))
    f = np.zeros((ns, op.nq))
    np.add.at(f.T, op.col, (tau * op.fac).T)
    K = system.K.toarray()
    Mq = op.mq
    acc = np.zeros_like(f)
    if system.rigid_body_count:
        R = sla.null_space(K, rcond=1e-10)
        MR = R.T @ (Mq[:, None] * R)
        acc = (R @ np.linalg.solve(MR, R.T @ f.T)).T
    f_el = f - acc * Mq
    q = np.linalg.lstsq(K, f_el.T, rcond=None)[0].T
    tw = op.twist(q)
    tq = op.k0 * tw
    mean[:] = tq
    if rigid_cols:
        th_acc = acc[:, op.col] * op.fac
        G = tau - op.J * th_acc - (system.B.T @ tq.T).T
        gmean[:, rigid_cols] = G @ W
    if flex_cols:
        gmean[:, flex_cols] = tq[:, flex_el]
    return mean, gmean


def _pendulum_pairs(system: System):
    """Names, hub and pendulum station indices and swing ratios of the train's
    ``[[pendulum_absorber]]`` components (the swing is ``kappa (theta_p - theta_hub)``)."""
    from ..model.pendulum import PendulumAbsorber

    ps = [p for p in getattr(system.train, "components", ())
          if isinstance(p, PendulumAbsorber)]
    return (tuple(p.name for p in ps),
            np.array([system.station_index(p.attach) for p in ps], dtype=int),
            np.array([system.station_index(f"{p.name}.pendulum") for p in ps], dtype=int),
            np.array([p.swing_ratio for p in ps], dtype=float))
