"""The Train: a named, validated tree of inertias joined by shafts and gears."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

from ..errors import ModelError, TopologyError
from .parts import GROUND, Gear, Inertia, Shaft


def _check_number(value, where: str, *, minimum: float | None = 0.0, strict: bool = False,
                  optional: bool = False) -> None:
    if value is None and optional:
        return
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(f"{where}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise ModelError(f"{where}: expected a finite number, got {value!r}")
    if minimum is not None:
        if strict and not value > minimum:
            raise ModelError(f"{where}: must be greater than {minimum:g}, got {value:g}")
        if not strict and value < minimum:
            raise ModelError(f"{where}: must not be negative, got {value:g}")


@dataclass(frozen=True)
class Train:
    """A shaft train: inertias (stations) joined by shafts and gears into a tree.

    Parameters
    ----------
    name : str
        The model's name.
    inertias : iterable of Inertia
        The stations, in the order they are reported.
    shafts : iterable of Shaft, optional
        Springs (with relative damping) between stations or to ground.
    gears : iterable of Gear, optional
        Gear meshes, rigid or flexible.
    reference : str, optional
        The station whose shaft speed is "the speed" of the train; default the
        first inertia.
    description : str, optional
        Free text (not part of equality).

    Raises
    ------
    ModelError
        For a duplicate or unknown name, a negative or non-finite value.
    TopologyError
        For a closed loop or parts not connected to the rest.

    Examples
    --------
    >>> t = Train("two discs", [Inertia("A", 1.0), Inertia("B", 2.0)],
    ...           [Shaft("A-B", "A", "B", 1e4)])
    >>> t.station_names
    ('A', 'B')
    """

    name: str
    inertias: tuple[Inertia, ...]
    shafts: tuple[Shaft, ...] = ()
    gears: tuple[Gear, ...] = ()
    reference: str | None = None
    description: str = field(default="", compare=False)

    def __init__(self, name: str, inertias: Iterable[Inertia], shafts: Iterable[Shaft] = (),
                 gears: Iterable[Gear] = (), reference: str | None = None,
                 description: str = ""):
        object.__setattr__(self, "name", str(name))
        object.__setattr__(self, "inertias", tuple(inertias))
        object.__setattr__(self, "shafts", tuple(shafts))
        object.__setattr__(self, "gears", tuple(gears))
        object.__setattr__(self, "reference", reference)
        object.__setattr__(self, "description", description)
        self._validate()

    # ------------------------------------------------------------------ access
    @property
    def station_names(self) -> tuple[str, ...]:
        """Names of the inertias, in model order."""
        return tuple(i.name for i in self.inertias)

    @property
    def connections(self) -> tuple[Shaft | Gear, ...]:
        """Shafts then gears, in model order."""
        return self.shafts + self.gears

    @property
    def reference_station(self) -> str:
        """The reference station (``reference`` or the first inertia)."""
        return self.reference if self.reference is not None else self.inertias[0].name

    def inertia(self, name: str) -> Inertia:
        """Return an inertia by name.

        Parameters
        ----------
        name : str
            The inertia's name.
        """
        for i in self.inertias:
            if i.name == name:
                return i
        raise KeyError(name)

    def connection(self, name: str) -> Shaft | Gear:
        """Return a shaft or gear by name.

        Parameters
        ----------
        name : str
            The connection's name.
        """
        for c in self.connections:
            if c.name == name:
                return c
        raise KeyError(name)

    def replace(self, **changes) -> Train:
        """Return a copy with some fields replaced (validated again).

        Parameters
        ----------
        **changes
            New values of ``name``, ``inertias``, ``shafts``, ``gears``,
            ``reference`` or ``description``.
        """
        kw = dict(name=self.name, inertias=self.inertias, shafts=self.shafts,
                  gears=self.gears, reference=self.reference, description=self.description)
        kw.update(changes)
        return Train(**kw)

    # -------------------------------------------------------------- validation
    def _validate(self) -> None:
        if not self.inertias:
            raise ModelError("the model has no inertia: add at least one [[inertia]]")
        names: dict[str, str] = {}
        for k, part in enumerate(self.inertias):
            if not isinstance(part, Inertia):
                raise ModelError(f"inertias[{k}]: expected an Inertia, got {part!r}")
            where = f"inertia {part.name!r}"
            if not isinstance(part.name, str) or not part.name.strip():
                raise ModelError(f"inertia #{k + 1}: key 'name' must be a non-empty string")
            if part.name == GROUND:
                raise ModelError(f"{where}: the name 'ground' is reserved for fixed ends")
            if part.name in names:
                raise _located(ModelError(f"{where}, key 'name': the name is used twice"),
                               part.name, k, "inertia")
            names[part.name] = "inertia"
            _check_number(part.inertia, f"{where}, key 'inertia'")
            _check_number(part.damping, f"{where}, key 'damping'")
        conn_names: set[str] = set()
        for kind, parts, cls in (("shaft", self.shafts, Shaft), ("gear", self.gears, Gear)):
            for k, part in enumerate(parts):
                if not isinstance(part, cls):
                    raise ModelError(f"{kind}s[{k}]: expected a {cls.__name__}, got {part!r}")
                where = f"{kind} {part.name!r}"
                if not isinstance(part.name, str) or not part.name.strip():
                    raise ModelError(f"{kind} #{k + 1}: key 'name' must be a non-empty string")
                if part.name in conn_names or part.name in names:
                    raise _located(ModelError(f"{where}, key 'name': the name is used "
                                              "twice"), part.name, k, kind)
                conn_names.add(part.name)
                ends = (part.from_, part.to)
                for key, end in zip(("from", "to"), ends, strict=True):
                    if end == GROUND and kind == "shaft":
                        continue
                    if end == GROUND:
                        raise _located(ModelError(
                            f"{where}, key {key!r}: a gear cannot end at 'ground'; a fixed "
                            "end is a [[shaft]] to 'ground'"), part.name, k, kind)
                    if end not in names:
                        raise _located(ModelError(
                            f"{where}, key {key!r}: no inertia is called {end!r}"
                            + _suggest(end, names)
                        ), part.name, k, kind)
                if part.from_ == part.to:
                    raise _located(ModelError(f"{where}, key 'to': 'from' and 'to' are the "
                                              f"same ({part.to!r})"), part.name, k, kind)
                if isinstance(part, Shaft):
                    _check_number(part.stiffness, f"{where}, key 'stiffness'")
                    _check_number(part.damping, f"{where}, key 'damping'")
                    if (part.stiffness == 0 and part.damping == 0
                            and getattr(part, "dynamic_table", None) is None):
                        raise ModelError(f"{where}: stiffness and damping are both zero, "
                                         "so it connects nothing; remove it or give a value")
                    _check_number(part.diameter, f"{where}, key 'diameter'", strict=True,
                                  optional=True)
                    _check_number(part.inner_diameter, f"{where}, key 'inner_diameter'")
                    _check_number(part.scf, f"{where}, key 'scf'", minimum=1.0)
                    if part.diameter is not None and part.inner_diameter >= part.diameter:
                        raise ModelError(f"{where}: 'inner_diameter' must be smaller than "
                                         "'diameter'")
                else:
                    _check_number(part.ratio, f"{where}, key 'ratio'", strict=True)
                    _check_number(part.mesh_stiffness, f"{where}, key 'mesh_stiffness'",
                                  strict=True, optional=True)
                    _check_number(part.mesh_damping, f"{where}, key 'mesh_damping'")
        if self.reference is not None and self.reference not in names:
            raise _located(ModelError(f"[model], key 'reference': no inertia is called "
                                      f"{self.reference!r}" + _suggest(self.reference, names)),
                           self.reference, 0, "model")
        self._check_tree()

    def _check_tree(self) -> None:
        # A graph with n nodes, m edges and c components is a forest iff m = n - c.
        # Ground ends are separate leaves, so two fixed ends are not a loop.  The
        # union-find below runs only to name the offending parts.
        import numpy as np
        import scipy.sparse as sp
        from scipy.sparse.csgraph import connected_components

        idx = {n: i for i, n in enumerate(self.station_names)}
        ends = [(idx[c.from_], idx[c.to]) for c in self.connections
                if GROUND not in (c.from_, c.to)]
        n = len(idx)
        a = np.array([x for x, _ in ends], dtype=int)
        b = np.array([y for _, y in ends], dtype=int)
        n_comp, _ = connected_components(
            sp.csr_matrix((np.ones(a.size), (a, b)), shape=(n, n)), directed=False)
        if len(ends) == n - n_comp and n_comp == 1:
            self._check_massless()
            return
        parent = {n: n for n in self.station_names}
        find = _finder(parent)

        for c in self.connections:
            if GROUND in (c.from_, c.to):
                continue
            ra, rb = find(c.from_), find(c.to)
            if ra == rb:
                loop = self._loop_through(c)
                raise _located(TopologyError(
                    f"{_kind(c)} {c.name!r} closes a loop ({' -> '.join(loop)}); a train must "
                    "be a tree: remove one of these connections"
                ), c.name, None, _kind(c))
            parent[ra] = rb
        groups: dict[str, list[str]] = {}
        for n in self.station_names:
            groups.setdefault(find(n), []).append(n)
        if len(groups) > 1:
            main = groups[find(self.inertias[0].name)]
            rest = [n for n in self.station_names if n not in main]
            raise _located(TopologyError(
                "parts not connected to the rest of the train: inertia(s) "
                + ", ".join(repr(n) for n in rest)
                + f" (not joined to {main[0]!r}); connect them with a [[shaft]] or [[gear]]"
            ), rest[0], None, "inertia")
        self._check_massless()

    def _check_massless(self) -> None:
        # A zero inertia is fine where static condensation can remove it: its
        # stiffness-connected group (shafts and meshes with stiffness, rigid gears)
        # must hold a mass or a fixed end.
        if all(p.inertia > 0 for p in self.inertias):
            return
        names = self.station_names
        parent = {n: n for n in names + (GROUND,)}
        find = _finder(parent)

        for c in self.connections:
            stiff = (c.stiffness > 0) if isinstance(c, Shaft) else (
                c.mesh_stiffness is None or c.mesh_stiffness > 0)
            if stiff:
                parent[find(c.from_)] = find(c.to)
        held = {find(GROUND)} | {find(p.name) for p in self.inertias if p.inertia > 0}
        loose = [n for n in names if find(n) not in held]
        if loose:
            raise _located(ModelError(
                "inertia " + ", ".join(repr(n) for n in loose) + ": key 'inertia' is zero "
                "but no spring holds it to a mass or to ground, so it cannot be "
                "eliminated; give it an inertia or connect it with a stiffness"
            ), loose[0], None, "inertia")

    def _loop_through(self, closing) -> list[str]:
        adj: dict[str, list[tuple[str, str]]] = {}
        for c in self.connections:
            if c is closing or GROUND in (c.from_, c.to):
                continue
            adj.setdefault(c.from_, []).append((c.to, c.name))
            adj.setdefault(c.to, []).append((c.from_, c.name))
        # BFS from closing.to to closing.from_
        prev: dict[str, tuple[str, str] | None] = {closing.to: None}
        queue = [closing.to]
        while queue:
            a = queue.pop(0)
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


def _finder(parent: dict[str, str]):
    """The ``find`` of a union-find over ``parent`` (with path halving)."""
    def find(a: str) -> str:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    return find


def _located(exc: ModelError, part: str, index: int | None, kind: str) -> ModelError:
    """Attach the offending part to an error, so a file loader can add its line."""
    exc.part = part
    exc.part_kind = kind
    exc.part_index = index
    return exc


def _kind(c) -> str:
    return "gear" if isinstance(c, Gear) else "shaft"


def _suggest(word: str, choices) -> str:
    from ..errors import did_you_mean

    return did_you_mean(word, choices)
