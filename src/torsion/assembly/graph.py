"""The referred spring graph of an assembled system, and exact static condensation.

Referring every station to the speed of the reference shaft turns any tree of shafts,
rigid gears and flexible meshes into a plain weighted graph: with ``r_i`` the speed ratio
of station ``i`` and ``u`` the referred angle (``theta_i = r_i u``),

* a rigid mesh makes its two stations one node (same ``u``);
* an elastic element of stiffness ``k`` (referred to its ``from`` side) joins two nodes
  with the weight ``w = k r_from^2`` (N*m/rad at the reference speed), or joins a node
  to ground;
* a node's inertia is ``m = sum J_i r_i^2`` over its stations (kg*m^2).

The stiffness matrix is then ``K_u = D^T diag(w) D`` with ``D`` the signed incidence
matrix (one row per edge: ``+1`` and ``-1``, or a single ``+1`` for a ground spring).
Massless nodes are removed by Kron reduction in edge form (the star-mesh transform:
eliminating a node with edges ``w_i`` to its neighbours creates edges
``w_i w_j / sum(w)``).  It involves only products, quotients and sums of positive
numbers, so the condensed weights keep full relative accuracy however wide the
stiffness spread -- unlike ``K_mm - K_ms K_ss^-1 K_sm``, which cancels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import depth_first_order

from ..errors import ModelError


@dataclass(frozen=True, eq=False)
class SpringGraph:
    """A weighted spring graph on referred coordinates.

    Attributes
    ----------
    mass : numpy.ndarray, shape (n_nodes,)
        Referred inertia of each node, kg*m^2.
    ei, ej : numpy.ndarray of int, shape (n_edges,)
        End nodes of each edge; ``ej == -1`` is ground.
    weight : numpy.ndarray, shape (n_edges,)
        Referred stiffness of each edge, N*m/rad (> 0).
    """

    mass: np.ndarray
    ei: np.ndarray
    ej: np.ndarray
    weight: np.ndarray

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.mass)

    def incidence(self) -> sp.csr_matrix:
        """Signed incidence matrix ``D`` (n_edges, n_nodes): twist = ``D @ u``."""
        n_e = len(self.weight)
        grounded = self.ej < 0
        rows = np.concatenate([np.arange(n_e), np.flatnonzero(~grounded)])
        cols = np.concatenate([self.ei, self.ej[~grounded]])
        vals = np.concatenate([np.ones(n_e), -np.ones(int((~grounded).sum()))])
        return sp.csr_matrix((vals, (rows, cols)), shape=(n_e, self.n_nodes))

    def stiffness(self) -> sp.csr_matrix:
        """Stiffness matrix ``D^T diag(w) D`` on the nodes, N*m/rad."""
        D = self.incidence()
        return (D.T @ sp.diags(self.weight) @ D).tocsr()

    def factor(self) -> sp.csr_matrix:
        """``G = diag(sqrt(w)) D diag(m^-1/2)``, so that ``G^T G = M^-1/2 K M^-1/2``.

        Requires every node to have inertia.  The singular values of ``G`` are the
        natural frequencies in rad/s.
        """
        D = self.incidence()
        return (sp.diags(np.sqrt(self.weight)) @ D @ sp.diags(1.0 / np.sqrt(self.mass))
                ).tocsr()

    def path_order(self) -> tuple[np.ndarray, np.ndarray, float, float] | None:
        """If the graph is one chain with ground springs only at its two ends.

        Returns
        -------
        tuple or None
            ``(order, weights, w_first, w_last)``: the nodes in chain order, the edge
            weights along it (``len(order) - 1``), and the ground weights at the first
            and last node (0 if free); ``None`` if the graph is not such a chain.
        """
        n = self.n_nodes
        inner = self.ej >= 0
        a, b = self.ei[inner], self.ej[inner]
        # Merge parallel edges (the same pair twice) by adding their weights.
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        key = lo.astype(np.int64) * n + hi
        uk, inv = np.unique(key, return_inverse=True)
        w_in = np.bincount(inv, weights=self.weight[inner], minlength=len(uk))
        lo, hi = uk // n, uk % n
        if n == 1:
            order = np.zeros(1, dtype=int)
            weights = np.zeros(0)
        else:
            if len(uk) != n - 1:
                return None
            deg = np.bincount(lo, minlength=n) + np.bincount(hi, minlength=n)
            if np.any(deg > 2):
                return None
            ends = np.flatnonzero(deg == 1)
            if len(ends) != 2:
                return None
            adj = sp.csr_matrix((np.concatenate([w_in, w_in]),
                                 (np.concatenate([lo, hi]), np.concatenate([hi, lo]))),
                                shape=(n, n))
            order = depth_first_order(adj, int(ends[0]), directed=False,
                                      return_predecessors=False)
            if len(order) != n:
                return None
            weights = np.asarray(adj[order[:-1], order[1:]]).ravel()
        g = ~inner
        wg = np.bincount(self.ei[g], weights=self.weight[g], minlength=n)
        interior = np.ones(n, dtype=bool)
        interior[[order[0], order[-1]]] = False
        if np.any(wg[interior] > 0):
            return None
        if n == 1:
            return order, weights, float(wg[order[0]]), 0.0
        return order, weights, float(wg[order[0]]), float(wg[order[-1]])


def spring_graph(system) -> tuple[SpringGraph, np.ndarray]:
    """The referred spring graph of a :class:`~torsion.assembly.system.System`.

    Parameters
    ----------
    system : System
        The assembled system.

    Returns
    -------
    graph : SpringGraph
        One node per coordinate of ``system`` (same order).
    ratio : numpy.ndarray, shape (n_dofs,)
        Speed ratio of each coordinate to the reference, so ``q = ratio * u``.
    """
    T = system.T.tocoo()
    col_of = np.empty(T.shape[0], dtype=int)
    col_of[T.row] = T.col
    r = system.speed_ratio
    n_q = system.n_dofs
    ratio_q = np.empty(n_q)
    ratio_q[T.col] = r[T.row] / T.data  # q = T_row * theta_rep: r_rep = r_i / T_i
    mass = np.bincount(col_of, weights=system.station_inertia * r**2, minlength=n_q)
    idx = {name: i for i, name in enumerate(system.stations)}
    els = [e for e in system.elements if e.stiffness > 0]
    a = np.array([idx.get(e.from_, -1) for e in els], dtype=int)
    b = np.array([idx.get(e.to, -1) for e in els], dtype=int)
    k = np.array([e.stiffness for e in els], dtype=float)
    # Twist referred to the from side; a shaft from ground has ratio 1, so its
    # weight uses the speed of its other end.  Ground always goes second.
    first = np.where(a >= 0, a, b)
    other = np.where(a >= 0, b, -1)
    w = k * r[first] ** 2
    ei = col_of[first]
    ej = np.where(other >= 0, col_of[np.maximum(other, 0)], -1)
    graph = SpringGraph(mass=mass, ei=np.asarray(ei, dtype=int), ej=np.asarray(ej, dtype=int),
                        weight=np.asarray(w, dtype=float))
    return graph, ratio_q


def kron_reduce(graph: SpringGraph, names=None) -> tuple[SpringGraph, np.ndarray, sp.csr_matrix]:
    """Eliminate the massless nodes of a spring graph (exact static condensation).

    Parameters
    ----------
    graph : SpringGraph
        The full graph.
    names : sequence of str, optional
        Node names for the error message.

    Returns
    -------
    reduced : SpringGraph
        The graph on the nodes with inertia.
    keep : numpy.ndarray of int
        Their indices in ``graph``.
    E : scipy.sparse.csr_matrix, shape (n_nodes, n_kept)
        Static expansion ``u = E @ u_kept`` (rows of massless nodes are the weighted
        averages of their neighbours that static equilibrium gives).

    Raises
    ------
    ModelError
        If a massless node is held by no spring to a mass or to ground.
    """
    n = graph.n_nodes
    massless = graph.mass == 0.0
    keep = np.flatnonzero(~massless)
    if keep.size == 0:
        raise ModelError("every inertia of the model is zero: give the stations inertia")
    new_index = -np.ones(n, dtype=int)
    new_index[keep] = np.arange(keep.size)
    if not massless.any():
        E = sp.identity(n, format="csr")
        return graph, keep, E
    ei, ej, w = graph.ei, graph.ej, graph.weight
    touch = massless[ei] | ((ej >= 0) & massless[np.maximum(ej, 0)])
    out_i, out_j, out_w = [ei[~touch]], [ej[~touch]], [w[~touch]]
    adj: dict[int, dict[int, float]] = {int(s): {} for s in np.flatnonzero(massless)}
    for a, b, x in zip(ei[touch].tolist(), ej[touch].tolist(), w[touch].tolist(),
                       strict=True):
        for p, q in ((a, b), (b, a)):
            if p >= 0 and massless[p]:
                adj[p][q] = adj[p].get(q, 0.0) + x
    fill_i, fill_j, fill_w = [], [], []
    expand: list[tuple[int, list[int], list[float]]] = []
    for s in list(adj):
        nbrs = adj.pop(s)
        total = sum(nbrs.values())
        if not total > 0:
            # Train validation refuses this with the full list of parts; a guard for
            # graphs built by hand.
            who = names[s] if names is not None else f"#{s}"
            raise ModelError(f"inertia {who!r}: key 'inertia' is zero but no spring holds "
                             "it to a mass or to ground, so it cannot be eliminated")
        items = list(nbrs.items())
        expand.append((s, [t for t, _ in items if t >= 0],
                       [x / total for t, x in items if t >= 0]))
        for t, _ in items:
            if t >= 0 and t in adj:
                del adj[t][s]
        for k in range(len(items)):
            ta, xa = items[k]
            for tb, xb in items[k + 1:]:
                x = xa * xb / total
                if ta < 0 and tb < 0:
                    continue
                if (ta >= 0 and ta in adj) or (tb >= 0 and tb in adj):
                    for p, q in ((ta, tb), (tb, ta)):
                        if p >= 0 and p in adj:
                            adj[p][q] = adj[p].get(q, 0.0) + x
                else:
                    hi_, lo_ = (tb, ta) if ta < 0 else (ta, tb)  # ground goes second
                    fill_i.append(hi_)
                    fill_j.append(lo_)
                    fill_w.append(x)
    ri = np.concatenate(out_i + [np.asarray(fill_i, dtype=int)])
    rj = np.concatenate(out_j + [np.asarray(fill_j, dtype=int)])
    rw = np.concatenate(out_w + [np.asarray(fill_w, dtype=float)])
    reduced = SpringGraph(mass=graph.mass[keep], ei=new_index[ri],
                          ej=np.where(rj >= 0, new_index[np.maximum(rj, 0)], -1), weight=rw)
    # Expansion rows, back-substituted in reverse elimination order.
    rows: dict[int, dict[int, float]] = {}
    for s, ts, fs in reversed(expand):
        row: dict[int, float] = {}
        for t, f in zip(ts, fs, strict=True):
            if massless[t]:
                for c, v in rows[t].items():
                    row[c] = row.get(c, 0.0) + f * v
            else:
                c = int(new_index[t])
                row[c] = row.get(c, 0.0) + f
        rows[s] = row
    er = list(keep)
    ec = list(range(keep.size))
    ev = [1.0] * keep.size
    for s, row in rows.items():
        for c, v in row.items():
            er.append(s)
            ec.append(c)
            ev.append(v)
    E = sp.csr_matrix((ev, (er, ec)), shape=(n, keep.size))
    return reduced, keep, E
