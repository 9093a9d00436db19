"""The Train: a named, validated tree of inertias joined by shafts and gears."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

from ..errors import ModelError, TopologyError, did_you_mean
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
    components : iterable, optional
        Components that yield parts (:class:`~torsion.model.components.Crank`,
        :class:`~torsion.model.components.Coupling`,
        :class:`~torsion.model.components.ViscousDamper`,
        :class:`~torsion.model.components.MotorRotor`).  ``shafts`` may also hold a
        :class:`~torsion.model.geometry.GeometricShaft`.  Both are expanded
        (:func:`torsion.model.topology.expand`): ``inertias`` and ``shafts`` of the
        Train are the expanded parts, the components are kept (and saved), and
        ``given`` holds the inertias and shafts as listed.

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
    # not init fields: dataclasses.replace(train, ...) rebuilds from the parts (the
    # copy then holds no components), Train.replace re-expands them
    components: tuple = field(default=(), init=False)
    given: tuple | None = field(default=None, compare=False, repr=False, init=False)

    def __init__(self, name: str, inertias: Iterable[Inertia], shafts: Iterable = (),
                 gears: Iterable[Gear] = (), reference: str | None = None,
                 description: str = "", components: Iterable = ()):
        inertias, shafts, components = tuple(inertias), tuple(shafts), tuple(components)
        object.__setattr__(self, "name", str(name))
        object.__setattr__(self, "gears", tuple(gears))
        object.__setattr__(self, "description", description)
        object.__setattr__(self, "components", components)
        origins = None
        if components or not (all(isinstance(s, Shaft) for s in shafts)
                              and all(isinstance(p, Inertia) for p in inertias)):
            from .topology import expand

            out_i, out_s, first, origins = expand(inertias, shafts, components, self.gears)
            if reference is None and first is not None:
                reference = first
            object.__setattr__(self, "given", (inertias, shafts))
            inertias, shafts = tuple(out_i), tuple(out_s)
        else:
            object.__setattr__(self, "given", None)
        object.__setattr__(self, "inertias", inertias)
        object.__setattr__(self, "shafts", shafts)
        object.__setattr__(self, "reference", reference)
        try:
            self._validate()
        except ModelError as exc:
            where = None if origins is None else origins.get(getattr(exc, "part", None))
            if where is not None and getattr(exc, "part_kind", None) is not None:
                exc.part_kind, exc.part_index = where
            raise

    @classmethod
    def from_arrays(cls, name: str, names, inertia, stiffness, *, damping=None,
                    shaft_damping=None, reference: str | None = None,
                    description: str = "") -> Train:
        """A chain of stations joined in order by shafts, from arrays.

        Parameters
        ----------
        name : str
            The model's name.
        names : sequence of str
            Station names (n).
        inertia : array_like
            Inertias, kg*m^2 (n).
        stiffness : array_like
            Stiffness of the shaft from station i to station i + 1, N*m/rad (n - 1);
            the shafts are named ``"A-B"`` after their ends.
        damping : array_like, optional
            Absolute damping of each station, N*m*s/rad (n).
        shaft_damping : array_like, optional
            Relative damping of each shaft, N*m*s/rad (n - 1).
        reference : str, optional
            The reference station.
        description : str, optional
            Free text.

        Returns
        -------
        Train

        Examples
        --------
        >>> Train.from_arrays("c", ["A", "B", "C"], [1.0, 2.0, 3.0], [1e4, 2e4]).shafts[1]
        Shaft(name='B-C', from_='B', to='C', stiffness=20000.0, damping=0.0, ...)
        """
        import numpy as np

        names = [str(n) for n in names]
        n = len(names)
        J = np.asarray(inertia, dtype=float).reshape(-1)
        k = np.asarray(stiffness, dtype=float).reshape(-1)
        c = np.zeros(n) if damping is None else np.asarray(damping, float).reshape(-1)
        cs = np.zeros(max(n - 1, 0)) if shaft_damping is None else np.asarray(
            shaft_damping, float).reshape(-1)
        for what, a, m in (("inertia", J, n), ("damping", c, n), ("stiffness", k, n - 1),
                           ("shaft_damping", cs, n - 1)):
            if a.size != m:
                raise ModelError(f"{what}: expected {m} values, got {a.size}")
        inertias = [Inertia(a, j, d) for a, j, d in zip(names, J.tolist(), c.tolist(),
                                                        strict=True)]
        shafts = [Shaft(f"{a}-{b}", a, b, kk, dd) for a, b, kk, dd in zip(
            names[:-1], names[1:], k.tolist(), cs.tolist(), strict=True)]
        return cls(name, inertias, shafts, reference=reference, description=description)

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
            ``reference``, ``description`` or ``components``.  New ``inertias``,
            ``shafts`` or ``gears`` without ``components`` are taken as the train's
            parts: the copy then holds no components (the parts are what it is).
        """
        inertias, shafts = self.given if self.given is not None else (self.inertias,
                                                                       self.shafts)
        kw = dict(name=self.name, inertias=inertias, shafts=shafts, gears=self.gears,
                  reference=self.reference, description=self.description,
                  components=self.components)
        if "components" not in changes and {"inertias", "shafts", "gears"} & set(changes):
            kw.update(inertias=self.inertias, shafts=self.shafts, components=())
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
            if not (_fine(part.inertia) and _fine(part.damping)):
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
                    if not (_fine(part.stiffness) and _fine(part.damping)):
                        _check_number(part.stiffness, f"{where}, key 'stiffness'")
                        _check_number(part.damping, f"{where}, key 'damping'")
                    if (part.stiffness == 0 and part.damping == 0
                            and getattr(part, "dynamic_table", None) is None
                            and not getattr(part, "friction_torque", 0.0)
                            and not getattr(part, "speed_stiffness", 0.0)
                            and getattr(part, "characteristic", None) is None):
                        raise ModelError(f"{where}: stiffness and damping are both zero, "
                                         "so it connects nothing; remove it or give a value")
                    if not (part.diameter is None and _fine(part.inner_diameter)
                            and part.inner_diameter == 0 and _fine(part.scf)
                            and part.scf == 1):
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
        self._check_bounds()
        if self.reference is not None and self.reference not in names:
            raise _located(ModelError(f"[model], key 'reference': no inertia is called "
                                      f"{self.reference!r}" + _suggest(self.reference, names)),
                           self.reference, 0, "model")
        self._check_tree()

    def _check_bounds(self) -> None:
        """Hold the values (also those derived from geometry and components) to the
        magnitudes of :data:`torsion.units.LIMITS`, so that no assembled matrix
        overflows (one vectorised test per quantity; the message names the part, the
        key and where a derived value came from)."""
        import numpy as np

        from ..errors import UnitError
        from ..units import LIMITS, check_magnitude, short

        for kind, parts, attr, unit in (("inertia", self.inertias, "inertia", "inertia"),
                                        ("shaft", self.shafts, "stiffness", "stiffness"),
                                        ("shaft", self.shafts, "damping", "damping"),
                                        ("inertia", self.inertias, "damping", "damping"),
                                        ("gear", self.gears, "mesh_stiffness", "stiffness")):
            a = np.abs(np.array([getattr(p, attr) or 0.0 for p in parts], dtype=float))
            lo, hi = LIMITS[unit]
            bad = np.flatnonzero(~((a == 0) | ((a >= (lo or 0.0)) & (a <= hi))))
            if not bad.size:
                continue
            part = parts[int(bad[0])]
            try:
                check_magnitude(float(getattr(part, attr)), unit, "")
            except UnitError as exc:
                src = getattr(part, "source", "given")
                derived = f" (source: {short(src, 70)})" if src and src != "given" else ""
                raise _located(UnitError(f"{kind} {short(part.name)}, key {attr!r}{exc}"
                                         f"{derived}".replace(": :", ":")),
                               part.name, None, kind) from None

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
        from .topology import loop_through

        return loop_through(self.connections, closing)


def _fine(v) -> bool:
    """True for a finite, non-negative float or int (the quick check of _check_number)."""
    return (type(v) is float or type(v) is int) and 0 <= v < math.inf


def _finder(parent: dict[str, str]):
    """The ``find`` of a union-find over ``parent`` (see :func:`.topology.finder`)."""
    from .topology import finder

    return finder(parent)


def _located(exc: ModelError, part: str, index: int | None, kind: str) -> ModelError:
    """Attach the offending part to an error, so a file loader can add its line."""
    exc.part = part
    exc.part_kind = kind
    exc.part_index = index
    return exc


def _kind(c) -> str:
    return "gear" if isinstance(c, Gear) else "shaft"


_suggest = did_you_mean
