"""Model-file keys of the components with nonlinear laws: ``[[dmf]]``, ``[[clutch]]``,
``[[broadband_damper]]``, and the torque- and temperature-dependent stiffness of a
``[[coupling]]`` (``stiffness_table``, ``temperature_factor``).

Each reader reads a table into its model object (:mod:`torsion.model.dmf`,
:mod:`torsion.model.clutch`, :class:`~torsion.model.components.Coupling`); each
writer gives the table back (SI values, defaults left out).  Re-exported by
:mod:`torsion.io.geometry_keys`, which registers the tables.
"""

from __future__ import annotations

from ..model.clutch import BroadbandDamper, Clutch, DamperRing
from ..model.dmf import DualMassFlywheel
from .material_keys import _make
from .schema import SCHEMA, read_fields, read_table, write_fields
from .tables import SubTable, Table

#: The tables of this module, with what they are for.
NONLINEAR_TABLES = {
    "dmf": "a dual-mass flywheel: primary, secondary, staged arc springs, friction, stop",
    "clutch": "a slipping friction clutch (capacity torque, disc damper spring)",
    "broadband_damper": "seed 004's broadband damper: hub and rings with cubic laws",
}


def _list_table(t: Table, key: str, names: tuple[str, str], kinds: tuple[str, str]):
    """``key = {a = [...], b = [...]}`` as two tuples of SI values (or None if absent)."""
    if not t.has(key):
        return None
    st = SubTable(t.raw(key), t, key)
    out = []
    for name, kind in zip(names, kinds, strict=True):
        if kind == "number":
            v = st.raw(name)
            if not isinstance(v, list) or not v:
                raise st.error("expected a non-empty list of numbers", name)
            vals = []
            for i in range(len(v)):
                sub = SubTable({"v": v[i]}, st, name, i)
                vals.append(sub.number("v"))
            out.append(tuple(vals))
        else:
            v = st.quantity_list(name, kind)
            if not v:
                raise st.error("expected a non-empty list", name)
            out.append(tuple(v))
    st.finish()
    if len(out[0]) != len(out[1]):
        raise t.error(f"'{names[0]}' and '{names[1]}' must have the same length "
                      f"({len(out[0])} and {len(out[1])})", key)
    return tuple(out)


def read_coupling_tables(t: Table) -> dict:
    """The ``stiffness_table`` and ``temperature_factor`` of a ``[[coupling]]``.

    Parameters
    ----------
    t : Table
        The coupling's table.

    Returns
    -------
    dict
        Keyword arguments of :class:`~torsion.model.components.Coupling` (absent keys
        left out).
    """
    out = {}
    tab = _list_table(t, "stiffness_table", ("torque", "stiffness"), ("torque", "stiffness"))
    if tab is not None:
        out["stiffness_table"] = tab
    fac = _list_table(t, "temperature_factor", ("temperature", "factor"),
                      ("number", "number"))
    if fac is not None:
        out["temperature_factor"] = fac
    return out


def write_coupling_tables(c) -> dict:
    """The ``stiffness_table`` / ``temperature_factor`` keys of a coupling.

    Parameters
    ----------
    c : torsion.model.components.Coupling
        The coupling.

    Returns
    -------
    dict
    """
    out = {}
    if c.stiffness_table is not None:
        out["stiffness_table"] = {"torque": list(c.stiffness_table[0]),
                                  "stiffness": list(c.stiffness_table[1])}
    if c.temperature_factor is not None:
        out["temperature_factor"] = {"temperature": list(c.temperature_factor[0]),
                                     "factor": list(c.temperature_factor[1])}
    return out


def _read_dmf(t: Table) -> DualMassFlywheel:
    """A ``[[dmf]]`` table as a :class:`~torsion.model.dmf.DualMassFlywheel`."""
    return read_table(t, SCHEMA["dmf"], DualMassFlywheel)


def _read_clutch(t: Table) -> Clutch:
    """A ``[[clutch]]`` table as a :class:`~torsion.model.clutch.Clutch`."""
    kw = read_fields(t, SCHEMA["clutch"], Clutch)
    t.finish()
    return _make(t, Clutch, kw)


def _read_broadband_damper(t: Table) -> BroadbandDamper:
    """A ``[[broadband_damper]]`` table as a :class:`~torsion.model.clutch.BroadbandDamper`."""
    kw = read_fields(t, SCHEMA["broadband_damper"], BroadbandDamper)
    raw = t.raw("rings")
    if not isinstance(raw, list) or not 1 <= len(raw) <= 3:
        raise t.error("expected a list of one to three tables {inertia = ..., ...}",
                      "rings")
    rings = []
    for i, item in enumerate(raw):
        st = SubTable(item, t, "rings", i)
        r = {"inertia": st.quantity("inertia", "inertia", positive=True),
             "on": st.number("on", 0, integer=True, minimum=0, maximum=i)}
        for key in ("stiffness", "damping"):
            r[key] = st.quantity(key, key, 0.0, minimum=0.0)
        for key in ("cubic_stiffness", "cubic_damping"):
            r[key] = st.number(key, 0.0, minimum=0.0)
        r["mass"] = st.quantity("mass", "mass", 0.0, minimum=0.0)
        r["transverse_inertia"] = st.quantity("transverse_inertia", "inertia", 0.0,
                                              minimum=0.0)
        st.finish()
        if not (r["stiffness"] > 0 or r["damping"] > 0):
            raise st.error("needs a linear 'stiffness' or 'damping' (the linearised "
                           "damper must join the ring)")
        rings.append(DamperRing(**r))
    kw["rings"] = tuple(rings)
    t.finish()
    return _make(t, BroadbandDamper, kw)


def write_nonlinear(c) -> dict:
    """A ``[[dmf]]``, ``[[clutch]]`` or ``[[broadband_damper]]`` as its table's keys.

    Parameters
    ----------
    c : DualMassFlywheel, Clutch or BroadbandDamper
        The component.

    Returns
    -------
    dict
    """
    out = write_fields(c, SCHEMA[c.table])
    if c.table == "broadband_damper":
        rings = []
        for r in c.rings:
            d = {"inertia": r.inertia}
            if r.on:
                d["on"] = r.on
            for key in ("stiffness", "cubic_stiffness", "damping", "cubic_damping", "mass",
                        "transverse_inertia"):
                if getattr(r, key):
                    d[key] = getattr(r, key)
            rings.append(d)
        out["rings"] = rings
    return out


#: The reader of each table of this module.
NONLINEAR_READERS = {"dmf": _read_dmf, "clutch": _read_clutch,
                     "broadband_damper": _read_broadband_damper}
