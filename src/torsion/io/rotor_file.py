"""``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables: the lateral rotor (issue 14).

```toml
[[disk]]
name = "D1"
mass = "20 kg"
polar_inertia = "0.25 kg*m^2"      # about the mass centre
transverse_inertia = "0.125 kg*m^2"
unbalance = ["0.1 mm", "20 kg"]    # optional (e, m)
skew = ["0.001 rad", "0 rad"]      # optional (gamma, angle)

[[beam]]
from = "B1"                        # beams run from -> to along +z, as one chain
to = "D1"
diameter = "50 mm"
inner_diameter = "0 mm"            # optional
length = "0.4 m"
youngs_modulus = "210 GPa"         # with shear_modulus and density, or material = "steel"
shear_modulus = "81 GPa"
density = "7850 kg/m^3"
elements = 4                       # optional, default 4
cubic_stiffness = 0.0              # optional, N/m^3

[[bearing]]
at = "B1"
stiffness = "1e8 N/m"              # or kxx and kyy
damping = "100 N*s/m"              # or cxx and cyy; optional
mass = "10 kg"                     # optional housing mass, with
housing_stiffness = "1e8 N/m"      # its support stiffness and
housing_damping = "0 N*s/m"        # damping to ground
angular_damping = ["0 N*m*s/rad", "0 N*m*s/rad"]   # optional, about x and y
```

See docs/rotor.md.  The lateral model is kept beside the torsional train (it is not yet
coupled to it); a model file that has only these tables gets a torsional train of one
inertia per disk (its polar inertia) and one shaft per beam (G J / L) when every disk has
a polar inertia.  :func:`write_rotor` writes the tables back (SI numbers, every beam with
its ``youngs_modulus``, ``shear_modulus`` and ``density``), so that a saved model reads
back equal.
"""

from __future__ import annotations

from ..errors import ModelError, ModelFileError
from ..model.geometry import material as _material
from ..rotor.parts import Beam, Bearing, Disk, LateralRotor
from .tables import Table

#: Every key of each lateral table.
ROTOR_KEYS = {
    "disk": frozenset(("name", "mass", "polar_inertia", "transverse_inertia", "unbalance",
                       "skew")),
    "beam": frozenset(("name", "from", "to", "diameter", "inner_diameter", "length",
                       "youngs_modulus", "shear_modulus", "density", "material",
                       "elements", "cubic_stiffness")),
    "bearing": frozenset(("at", "stiffness", "kxx", "kyy", "damping", "cxx", "cyy",
                          "mass", "housing_stiffness", "housing_damping",
                          "angular_damping")),
}

#: What each table is for (the model file's list of top-level tables).
ROTOR_TABLES = {
    "disk": "lateral rotor: disks and nodes (docs/rotor.md)",
    "beam": "lateral rotor: Timoshenko shaft segments (docs/rotor.md)",
    "bearing": "lateral rotor: bearings and housings (docs/rotor.md)",
}

#: Poisson's ratio assumed to get E = 2 G (1 + nu) from a named ``material``.
POISSON = 0.3


def _pair(t: Table, key: str, kinds: tuple):
    v = t.raw(key, None)
    if v is None:
        return None
    if not isinstance(v, list) or len(v) != 2:
        raise t.error("must be a list of two values", key)
    from ..units import to_si

    try:
        return tuple(float(to_si(x, kind)) for x, kind in zip(v, kinds, strict=True))
    except ModelError as exc:
        raise t.error(str(exc), key) from None


def _disk(t: Table) -> Disk:
    d = Disk(t.string("name"), t.quantity("mass", "mass", 0.0, minimum=0),
             t.quantity("polar_inertia", "inertia", 0.0, minimum=0),
             t.quantity("transverse_inertia", "inertia", 0.0, minimum=0),
             _pair(t, "unbalance", ("length", "mass")), _pair(t, "skew", ("angle", "angle")))
    return d


def _beam(t: Table) -> Beam:
    mat = t.string("material", None)
    E = t.quantity("youngs_modulus", "pressure", None, positive=True)
    if mat is not None:
        for k in ("shear_modulus", "density"):
            if t.has(k):
                raise t.error(f"give 'material' or '{k}', not both", k)
        try:
            m = _material(mat)
        except ModelError as exc:
            raise t.error(str(exc), "material") from None
        G, rho = m.shear_modulus, m.density
        if E is None:
            E = 2 * G * (1 + POISSON)
    else:
        if E is None:
            raise t.error("needs 'youngs_modulus' (or 'material')", "youngs_modulus")
        G = t.quantity("shear_modulus", "pressure", positive=True)
        rho = t.quantity("density", "density", positive=True)
    d = t.quantity("diameter", "length", positive=True)
    di = t.quantity("inner_diameter", "length", 0.0, minimum=0)
    if di >= d:
        raise t.error("must be smaller than 'diameter'", "inner_diameter")
    return Beam(t.string("from"), t.string("to"), d, t.quantity("length", "length",
                                                                positive=True),
                E, G, rho, di, t.number("elements", 4, integer=True, minimum=1,
                                        maximum=10000),
                t.number("cubic_stiffness", 0.0, minimum=0, maximum=1e20), t.string("name", ""))


def _one_or_two(t: Table, both: str, x: str, y: str, kind: str, default):
    if t.has(both):
        if t.has(x) or t.has(y):
            raise t.error(f"give '{both}' or '{x}'/'{y}', not both", both)
        v = t.quantity(both, kind, minimum=0)
        return v, v
    return (t.quantity(x, kind, default, minimum=0), t.quantity(y, kind, default, minimum=0))


def _bearing(t: Table) -> Bearing:
    kxx, kyy = _one_or_two(t, "stiffness", "kxx", "kyy", "linear_stiffness", None)
    cxx, cyy = _one_or_two(t, "damping", "cxx", "cyy", "linear_damping", 0.0)
    hm = t.quantity("mass", "mass", 0.0, minimum=0)
    hk = t.quantity("housing_stiffness", "linear_stiffness", 0.0 if hm == 0 else None,
                    minimum=0)
    if hm > 0 and hk is None:
        raise t.error("a housing 'mass' needs 'housing_stiffness'", "mass")
    hc = t.quantity("housing_damping", "linear_damping", 0.0, minimum=0)
    ang = _pair(t, "angular_damping", ("damping", "damping")) or (0.0, 0.0)
    if kxx is None or kyy is None:
        raise t.error("needs 'stiffness' (or 'kxx' and 'kyy')", "stiffness")
    return Bearing(t.string("at"), kxx, kyy, cxx, cyy, hm, hk or 0.0, hc, ang)


def read_rotor(tables: dict, source: str) -> LateralRotor | None:
    """The lateral rotor of a model file, or None if it has no lateral table.

    Parameters
    ----------
    tables : dict
        Table name -> list of :class:`~torsion.io.tables.Table` (``disk``, ``beam``,
        ``bearing``).
    source : str
        The file, for messages.

    Returns
    -------
    LateralRotor or None
    """
    made = {}
    for key, make in (("disk", _disk), ("beam", _beam), ("bearing", _bearing)):
        made[key] = []
        for t in tables[key]:
            try:
                made[key].append(make(t))
            except ModelError as exc:
                if str(exc).startswith(source):
                    raise
                raise t.error(str(exc)) from None
            t.finish()
    if not any(made.values()):
        return None
    names = {d.name for d in made["disk"]}
    seen = {}
    for t in tables["disk"]:
        n = t.string("name")
        if n in seen:
            raise t.error(f"a second [[disk]] named {n!r}", "name")
        seen[n] = t
    starts, ends = set(), set()
    for t, b in zip(tables["beam"], made["beam"], strict=True):
        for key, s in (("from", b.from_), ("to", b.to)):
            if s not in names:
                raise t.error(f"no [[disk]] named {s!r}", key)
        if b.from_ in starts:
            raise t.error(f"station {b.from_!r} starts two beams; the lateral model is "
                          "one chain, from -> to along +z", "from")
        if b.to in ends:
            raise t.error(f"station {b.to!r} ends two beams; the lateral model is one "
                          "chain, from -> to along +z", "to")
        starts.add(b.from_)
        ends.add(b.to)
    for t, b in zip(tables["bearing"], made["bearing"], strict=True):
        if b.at not in names:
            raise t.error(f"no [[disk]] named {b.at!r}", "at")
    try:
        rotor = LateralRotor(tuple(made["disk"]), tuple(made["beam"]),
                             tuple(made["bearing"]))
        from ..rotor.assembly import _chain

        _chain(rotor)
    except ModelError as exc:
        raise ModelFileError(f"{source}: {exc}") from None
    return rotor


def torsional_parts(rotor: LateralRotor, keep=()) -> tuple[list, list]:
    """The torsional stations and shafts of a lateral rotor.

    Each disk with a polar inertia is an :class:`~torsion.model.parts.Inertia`; the
    beams between two such disks are one :class:`~torsion.model.parts.Shaft` of
    stiffness ``1 / sum(L / (G J))`` (nodes of zero polar inertia in between are
    springs in series); beam pieces beyond the last disk carry no torque and are left
    out.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    keep : collection of str, optional
        Disks that are torsional stations even without a polar inertia (the disks a
        ``[[broadband_damper]]`` hub is attached to: the hub's inertia is added there).

    Returns
    -------
    inertias, shafts : list
        The torsional parts.
    """
    from ..model.parts import Inertia, Shaft
    from ..rotor.assembly import _chain

    keep = set(keep)
    polar = {d.name: (d.polar_inertia if d.polar_inertia > 0 or d.name not in keep
                      else -1.0) for d in rotor.disks}  # -1: a kept station
    inertias = [Inertia(d.name, d.polar_inertia, source="[[disk]] polar_inertia")
                for d in rotor.disks if polar[d.name] != 0]
    shafts, last, flex, names = [], None, 0.0, []
    for b in _chain(rotor):
        if last is None and polar[b.from_] != 0:
            last = b.from_
        if last is not None:
            flex += 1 / b.torsional_stiffness
            names.append(b.name or f"{b.from_}-{b.to}")
        if polar[b.to] != 0:
            if last is not None:
                shafts.append(Shaft("+".join(names), last, b.to, 1 / flex,
                                    source="[[beam]] G J / L"))
            last, flex, names = b.to, 0.0, []
    return inertias, shafts


def _disk_table(d: Disk) -> dict:
    out = {"name": d.name}
    for key in ("mass", "polar_inertia", "transverse_inertia"):
        if getattr(d, key):
            out[key] = float(getattr(d, key))
    for key in ("unbalance", "skew"):
        v = getattr(d, key)
        if v is not None:
            out[key] = [float(x) for x in v]
    return out


def _beam_table(b: Beam) -> dict:
    out = {"from": b.from_, "to": b.to}
    if b.name:
        out["name"] = b.name
    out.update(diameter=float(b.diameter), length=float(b.length),
               youngs_modulus=float(b.youngs_modulus), shear_modulus=float(b.shear_modulus),
               density=float(b.density), elements=int(b.elements))
    if b.inner_diameter:
        out["inner_diameter"] = float(b.inner_diameter)
    if b.cubic_stiffness:
        out["cubic_stiffness"] = float(b.cubic_stiffness)
    return out


def _bearing_table(b: Bearing) -> dict:
    out = {"at": b.at}
    if b.kxx == b.kyy:
        out["stiffness"] = float(b.kxx)
    else:
        out.update(kxx=float(b.kxx), kyy=float(b.kyy))
    if b.cxx == b.cyy:
        if b.cxx:
            out["damping"] = float(b.cxx)
    else:
        out.update(cxx=float(b.cxx), cyy=float(b.cyy))
    if b.housing_mass:
        out.update(mass=float(b.housing_mass), housing_stiffness=float(b.housing_stiffness))
    elif b.housing_stiffness:
        out["housing_stiffness"] = float(b.housing_stiffness)
    if b.housing_damping:
        out["housing_damping"] = float(b.housing_damping)
    if any(b.angular_damping):
        out["angular_damping"] = [float(x) for x in b.angular_damping]
    return out


def write_rotor(rotor: LateralRotor, train=None) -> tuple[dict, bool]:
    """The ``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables of a lateral rotor.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    train : Train, optional
        The model's torsional train, to tell whether it is the one the rotor's tables
        make (:func:`torsional_parts`).

    Returns
    -------
    tables : dict
        ``{"disk": [...], "beam": [...], "bearing": [...]}`` (the empty ones left out),
        values in SI that :func:`read_rotor` reads back to an equal rotor.
    derived : bool
        True when ``train`` is exactly the train the rotor makes: then the writer leaves
        out its ``[[inertia]]``/``[[shaft]]`` tables, which reading would make again
        (written out, they would read back as a train given beside the rotor).
    """
    tables = {"disk": [_disk_table(d) for d in rotor.disks],
              "beam": [_beam_table(b) for b in rotor.beams],
              "bearing": [_bearing_table(b) for b in rotor.bearings]}
    derived = False
    comps = train.components if train is not None else ()
    # the reader makes the rotor's own train also with [[broadband_damper]]s on its disks
    on_disks = all(getattr(c, "table", None) == "broadband_damper"
                   and getattr(c, "attach", None) for c in comps)
    if train is not None and not train.gears and on_disks:
        try:
            inertias, shafts = torsional_parts(rotor, keep={c.attach for c in comps})
            if comps:
                from ..model.train import Train
                made = Train(train.name, inertias, shafts, components=comps)
                inertias, shafts = list(made.inertias), list(made.shafts)
        except ModelError:
            inertias, shafts = None, None
        derived = (inertias is not None and list(train.inertias) == inertias
                   and list(train.shafts) == shafts)
    return {k: v for k, v in tables.items() if v}, derived
