"""Walks over the tree of a train, and the expansion of components into parts.

One module owns the graph work on *named parts* (the model layer): the union-find
that proves a train is a tree, the path that closes a loop, the order of the stations
along a simple chain, and placing the stations and springs a component yields
(:class:`Expansion`) among the parts the user listed.  The assembly stage works on dof
numbers instead (:mod:`torsion.assembly.graph`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..errors import ModelError, did_you_mean
from .parts import GROUND, Inertia, Shaft


@dataclass(frozen=True)
class Expansion:
    """The parts a component yields, and where they go.

    Parameters
    ----------
    inertias : tuple of Inertia, optional
        New stations.
    shafts : tuple of Shaft, optional
        New springs.
    lumps : tuple of (str, float, str), optional
        Inertia (kg*m^2) added to an existing station, with a source text.
    after : str, optional
        Insert the new stations after this station ...
    before : str, optional
        ... or before this one (when ``after`` is None).
    refs : tuple of (str, str), optional
        ``(key, station)``: the stations the component joins, checked to exist.
    """

    inertias: tuple = ()
    shafts: tuple = ()
    lumps: tuple = ()
    after: str | None = None
    before: str | None = None
    refs: tuple = ()


def finder(parent: dict):
    """The ``find`` of a union-find over ``parent`` (with path halving).

    Parameters
    ----------
    parent : dict
        Node -> parent node (roots map to themselves); updated in place.

    Returns
    -------
    callable
        ``find(node) -> root``.
    """
    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    return find


def adjacency(connections, skip=None) -> dict[str, list[tuple[str, str]]]:
    """Station -> [(neighbour, connection name)] over connections not to ground.

    Parameters
    ----------
    connections : iterable of Shaft or Gear
        The connections.
    skip : object, optional
        A connection to leave out.

    Returns
    -------
    dict
    """
    adj: dict[str, list[tuple[str, str]]] = {}
    for c in connections:
        if c is skip or GROUND in (c.from_, c.to):
            continue
        adj.setdefault(c.from_, []).append((c.to, c.name))
        adj.setdefault(c.to, []).append((c.from_, c.name))
    return adj


def loop_through(connections, closing) -> list[str]:
    """Names of the connections of the loop that ``closing`` closes (breadth first).

    Parameters
    ----------
    connections : iterable of Shaft or Gear
        All connections.
    closing : Shaft or Gear
        The connection whose ends are already joined by the others.

    Returns
    -------
    list of str
        ``closing.name`` then the path back.
    """
    from collections import deque

    adj = adjacency(connections, skip=closing)
    prev: dict[str, tuple[str, str] | None] = {closing.to: None}
    queue = deque([closing.to])
    while queue:
        a = queue.popleft()
        for b, cname in adj.get(a, []):
            if b not in prev:
                prev[b] = (a, cname)
                queue.append(b)
    path = [closing.name]
    node = closing.from_
    while prev.get(node) is not None:
        a, cname = prev[node]
        path.append(cname)
        node = a
    return path


def chain_order(inertias, shafts, gears) -> list | None:
    """Stations along the train if it is a simple chain, else None.

    Parameters
    ----------
    inertias, shafts, gears : sequence
        The parts.

    Returns
    -------
    list of str or None
        Station names along the chain, oriented as most connections run (``from`` to
        ``to``), or with the first listed station as early as possible.
    """
    names = [p.name for p in inertias]
    conns = list(shafts) + list(gears)
    adj: dict[str, list[str]] = {n: [] for n in names}
    for c in conns:
        if GROUND in (c.from_, c.to) or c.from_ not in adj or c.to not in adj:
            continue
        adj[c.from_].append(c.to)
        adj[c.to].append(c.from_)
    if any(len(v) > 2 for v in adj.values()) or len(names) < 2:
        return None
    ends = [n for n in names if len(adj[n]) == 1]
    if len(ends) != 2:
        return None
    pos = {n: i for i, n in enumerate(names)}
    order, prev, cur = [ends[0]], None, ends[0]
    while True:
        nxt = [m for m in adj[cur] if m != prev]
        if not nxt:
            break
        prev, cur = cur, nxt[0]
        order.append(cur)
    a = order
    if len(a) != len(names):
        return None
    b = a[::-1]
    at = {n: i for i, n in enumerate(a)}
    fwd = sum(1 if at[c.from_] < at[c.to] else -1 for c in conns
              if c.from_ in at and c.to in at)
    if fwd != 0:
        return a if fwd > 0 else b
    first = names[0]
    return a if a.index(first) < b.index(first) or (
        a.index(first) == b.index(first) and pos[a[0]] <= pos[b[0]]) else b


def _insert(out: list, new, after: str | None, before: str | None = None) -> None:
    if not new:
        return
    at = len(out)
    for k, p in enumerate(out):
        if after is not None and p.name == after:
            at = k + 1
            break
        if after is None and before is not None and p.name == before:
            at = k
            break
    out[at:at] = new


_suggest = did_you_mean


def expand(inertias, shafts, components, gears=()):
    """Merge the listed parts with what components yield into the train's part lists.

    Parameters
    ----------
    inertias : sequence of Inertia or BodyInertia
        The stations the user listed (a
        :class:`~torsion.model.components.BodyInertia` becomes its station in place).
    shafts : sequence of Shaft or component
        Springs; an entry that is not a :class:`~torsion.model.parts.Shaft` (a
        :class:`~torsion.model.geometry.GeometricShaft`) is replaced in place by the
        springs it yields, its stations go after its ``from`` station.
    components : sequence of component
        Cranks, couplings, dampers, rotors (each with ``parts()`` and a ``table``
        name); their springs follow the shafts, their stations go after the station
        they attach to.
    gears : sequence of Gear, optional
        Gear meshes (unchanged; used to order a simple chain).

    Returns
    -------
    inertias, shafts : list
        The parts of the train; lumped inertia added to the stations it belongs to.
        If components added stations and the train is a simple chain, the stations
        are listed along it.
    first : str or None
        The first listed station if the ordering moved it from the front (so that
        the reference station stays what it was), else None.
    origins : dict
        Part name -> ``(table, index)`` of what the part came from (for messages).

    Raises
    ------
    ModelError
        For a component naming a station that does not exist (with ``key``,
        ``part_kind`` and ``part_index`` set).
    """
    out_i = [p if isinstance(p, Inertia) else p.parts().inertias[0] for p in inertias]
    out_s: list = []
    origins: dict[str, tuple[str, int]] = {p.name: ("inertia", k) for k, p in enumerate(out_i)}
    from_shafts: list = []
    for k, s in enumerate(shafts):
        if isinstance(s, Shaft):
            out_s.append(s)
            origins.setdefault(s.name, ("shaft", k))
            continue
        ex = s.parts()
        out_s += ex.shafts
        from_shafts.append(ex)
        for p in ex.shafts + ex.inertias:
            origins.setdefault(p.name, ("shaft", k))
    lumps: list = []
    for ex in from_shafts:
        lumps += ex.lumps
        _insert(out_i, ex.inertias, ex.after, ex.before)
    counts: dict[str, int] = {}
    made = []
    for c in components:
        index = counts.get(c.table, 0)
        counts[c.table] = index + 1
        ex = c.parts()
        made.append((c, index, ex))
        lumps += ex.lumps
        out_s += ex.shafts
        _insert(out_i, ex.inertias, ex.after)
        for p in ex.shafts + ex.inertias:
            origins.setdefault(p.name, (c.table, index))
    names = {p.name: k for k, p in enumerate(out_i)}
    for c, index, ex in made:
        for key, station in ex.refs:
            if isinstance(station, str) and station != GROUND and station not in names:
                bare = f"no inertia is called {station!r}" + _suggest(station, names)
                exc = ModelError(f"{c.table} {c.name!r}, key {key!r}: {bare}")
                exc.key, exc.bare, exc.part, exc.part_kind, exc.part_index = (
                    key, bare, c.name, c.table, index)
                raise exc
    for station, j, text in lumps:
        if station not in names:
            continue  # the Train reports the unknown station
        k = names[station]
        p = out_i[k]
        out_i[k] = replace(p, inertia=p.inertia + j,
                           source=f"{p.source}; + {j:.6g} kg*m^2 {text}")
    first = None
    if len(out_i) != len(inertias) and (from_shafts or made):
        order = chain_order(out_i, out_s, gears)
        if order is not None:
            was = out_i[0].name
            at = {p.name: p for p in out_i}
            out_i = [at[n] for n in order]
            if out_i[0].name != was:
                first = was
    return out_i, out_s, first, origins


__all__ = ["Expansion", "adjacency", "chain_order", "expand", "finder", "loop_through"]
