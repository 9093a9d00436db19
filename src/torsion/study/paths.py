"""Model parameters addressed by path: ``NAME.KEY``, ``NAME.KEY[i]``, ``NAME.KEY[i].SUBKEY``.

A path names a part or component as the model file names it (an ``[[inertia]]``,
``[[shaft]]``, ``[[gear]]``, ``[[coupling]]``, ``[[crank]]``, ``[[damper]]``,
``[[rotor]]``, ``[[dmf]]``, ``[[clutch]]``, ``[[broadband_damper]]``) and one of its keys
as written in that table: ``HP-LP.stiffness``, ``GEN.inertia``, ``TVA.ring_inertia``,
``CRANK.journal_diameter``.  The name is everything before the last dot (station names
may hold dots; keys never do).  An item of a list-valued key is ``NAME.KEY[i]`` (0 is
the first), a key of a table in a list ``NAME.KEY[i].SUBKEY`` (a shaft's sections, a
damper's rings; :mod:`torsion.study.list_paths`); an index out of range is refused
with the list's length.

The key's unit is the kind its table's schema declares (:data:`torsion.model.schema.SCHEMA`),
so ``set_values(model, {"GEN.inertia": "2200 kg*m^2"})`` checks the dimension, and a
changed component is rebuilt with :func:`dataclasses.replace` and expanded again into
its stations and springs: the result is the model a user editing the file would load.

Cost: one change rebuilds the :class:`~torsion.model.train.Train` (expansion and
validation, linear in the parts; ~0.1 ms for the bundled examples, no file is parsed).
For thousands of cases on a large model that only vary plain stiffnesses and inertias,
update the assembled matrices instead: an inertia is one diagonal entry of ``M`` and a
shaft stiffness adds ``(f - 1) k b b^T`` to ``K`` (see :mod:`torsion.study.advise`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..errors import ModelError, did_you_mean
from ..model.geometry import GeometricShaft
from ..model.parts import Gear, Inertia, Shaft
from ..model.schema import SCHEMA
from ..units import KINDS, si_text, to_si
from .list_paths import list_keys, number_item, split, table_item

# keys the schema reads itself ("special") that hold one plain SI number on the object
_SPECIAL_KINDS = {("inertia", "damping"): "damping", ("shaft", "damping"): "damping",
                  ("shaft_geometry", "damping"): "damping",
                  ("damper", "damping"): "damping",
                  # plain numbers with a meaning: varied as dimensionless values
                  ("pendulum_absorber", "order"): "dimensionless"}
# keys whose attribute is not what the file's key means (a geometric shaft's
# `diameter` with `length` is also its section: not addressable by path)
_EXCLUDED = {("shaft_geometry", "diameter"), ("shaft_geometry", "inner_diameter")}


@dataclass(frozen=True)
class Parameter:
    """One model parameter addressed by path.

    Parameters
    ----------
    path : str
        ``NAME.KEY``.
    value_si : float
        Its value in SI (a per-throw list: its mean).
    kind : str
        The unit kind of its key (:data:`torsion.units.KINDS`), e.g. ``"inertia"``.
    unit_text : str
        The SI unit, e.g. ``"kg*m^2"``.
    """

    path: str
    value_si: float
    kind: str
    unit_text: str


def _table(obj) -> str:
    if isinstance(obj, Inertia):
        return "inertia"
    if isinstance(obj, Shaft):
        return "shaft"
    if isinstance(obj, Gear):
        return "gear"
    if isinstance(obj, GeometricShaft):
        return "shaft_geometry"
    return getattr(type(obj), "table", "")


def _parts(model):
    """``[(slot, index, object)]`` of the parts and components as the user listed them."""
    train = model.train
    inertias, shafts = train.given if train.given is not None else (train.inertias,
                                                                    train.shafts)
    out = [("inertias", k, o) for k, o in enumerate(inertias)]
    out += [("shafts", k, o) for k, o in enumerate(shafts)]
    out += [("gears", k, o) for k, o in enumerate(train.gears)]
    out += [("components", k, o) for k, o in enumerate(train.components)]
    return out


def _numeric(v) -> bool:
    if isinstance(v, bool) or v is None:
        return False
    if isinstance(v, tuple):
        return bool(v) and all(_numeric(x) for x in v)
    return isinstance(v, int | float) and math.isfinite(v)


def _keys(obj) -> dict[str, tuple[str, object]]:
    """``key -> (kind, field)`` of the numeric keys with a unit this object holds."""
    table = _table(obj)
    out = {}
    for f in SCHEMA.get(table, ()):
        if (table, f.key) in _EXCLUDED:
            continue
        kind = _SPECIAL_KINDS.get((table, f.key), f.kind)
        if kind not in KINDS or not hasattr(obj, f.name):
            continue
        if _numeric(getattr(obj, f.name)):
            out[f.key] = (kind, f)
    return out


class _Index:
    """Name -> (slot, index, object) of one model (built once per call)."""

    def __init__(self, model):
        self.model = model
        self.by_name = {}
        self.objects = {}
        for slot, k, o in _parts(model):
            self.objects[(slot, k)] = o
            self.by_name.setdefault(o.name, (slot, k, o))

    def resolve(self, path: str):
        """``(slot, index, object, attribute, kind, get, put)`` of ``path``: ``get(whole)``
        is the value addressed in the attribute's value, ``put(whole, value)`` the new
        attribute value (the identity for ``NAME.KEY``)."""
        if not isinstance(path, str) or "." not in path:
            raise ModelError(f"parameter {path!r}: expected NAME.KEY, e.g. "
                             "'HP-LP.stiffness' or 'GEN.inertia' (or NAME.KEY[i], "
                             "NAME.KEY[i].SUBKEY for an item of a list)")
        parts = split(path)
        name, _, key = path.rpartition(".")
        if parts is not None and (parts[0] in self.by_name or name not in self.by_name):
            if parts[0] in self.by_name:
                return self._item(path, *parts)
            name = parts[0]
        hit = self.by_name.get(name)
        if hit is None:
            names = list(self.by_name)
            owner, _, lkey = name.rpartition(".")
            if owner in self.by_name:
                o = self.by_name[owner][2]
                attr = list_keys(_table(o)).get(lkey)
                if attr is not None and hasattr(o, attr):
                    raise ModelError(f"parameter {path!r}: {lkey!r} of {owner!r} is a "
                                     f"list: address one of its items, "
                                     f"'{owner}.{lkey}[i].{key}' (0 is the first)")
            generated = ""
            if name in {i.name for i in self.model.train.inertias} | {
                    s.name for s in self.model.train.shafts}:
                generated = " (a station or spring a component generates: vary the " \
                            "component's keys)"
            raise ModelError(f"parameter {path!r}: model {self.model.name!r} has no part "
                             f"or component {name!r}{generated}"
                             f"{did_you_mean(name, names)}; names: {', '.join(names)}")
        slot, k, obj = hit
        keys = _keys(obj)
        if key not in keys:
            raise self._no_key(path, obj, key, keys)
        kind, field = keys[key]
        return slot, k, obj, field.name, kind, _whole, _replace

    def _no_key(self, path, obj, key, keys):
        table = _table(obj)
        lists = [f"{k}[i].KEY" for k, a in list_keys(table).items() if hasattr(obj, a)]
        field = next((f for f in SCHEMA.get(table, ()) if f.key == key), None)
        if field is not None and getattr(obj, field.name, 0) is None:
            return ModelError(f"parameter {path!r}: {key!r} is not given for "
                              f"{obj.name!r} in the model (a key given instead sets "
                              f"it), so it cannot be varied: give {key!r} in the model "
                              f"file, or vary one of {', '.join(list(keys) + lists)}")
        return ModelError(f"parameter {path!r}: [[{table.replace('shaft_geometry', 'shaft')}]]"
                          f" {obj.name!r} has no numeric key {key!r}"
                          f"{did_you_mean(key, list(keys) + lists)}; keys: "
                          f"{', '.join(list(keys) + lists) or '(none)'}")

    def _item(self, path, name, key, _text, _sub):
        """``NAME.KEY[i]`` and ``NAME.KEY[i].SUBKEY`` (:mod:`torsion.study.list_paths`)."""
        slot, k, obj = self.by_name[name]
        table = _table(obj)
        attr = list_keys(table).get(key)
        if attr is not None and hasattr(obj, attr):
            kind, get, put = table_item(path, table, key, getattr(obj, attr))
            return slot, k, obj, attr, kind, get, put
        keys = _keys(obj)
        if key not in keys:
            raise self._no_key(path, obj, key, keys)
        kind, field = keys[key]
        n = getattr(obj, "throws", None) if field.per_throw else None
        get, put = number_item(path, key, getattr(obj, field.name), n)
        return slot, k, obj, field.name, kind, get, put


def _whole(v):
    return v


def _replace(_old, new):
    return new


def _value_si(v) -> float:
    return float(sum(v) / len(v)) if isinstance(v, tuple) else float(v)


def parameter(model, path: str) -> Parameter:
    """The parameter at ``path``.

    Parameters
    ----------
    model : torsion.model.Model
        The model.
    path : str
        ``NAME.KEY`` (e.g. ``"HP-LP.stiffness"``).

    Returns
    -------
    Parameter

    Raises
    ------
    ModelError
        For an unknown name or key (one line, with did-you-mean and the valid ones).

    Examples
    --------
    >>> from torsion.io.model_file import load_model
    >>> m = load_model("example:turbine-generator")
    >>> parameter(m, "GEN.inertia")
    Parameter(path='GEN.inertia', value_si=2000.0, kind='inertia', unit_text='kg*m^2')
    """
    _, _, obj, attr, kind, get, _ = _Index(model).resolve(path)
    return Parameter(path, _value_si(get(getattr(obj, attr))), kind, KINDS[kind][0])


def get(model, path: str) -> float:
    """The SI value of the parameter at ``path``.

    Parameters
    ----------
    model : torsion.model.Model
        The model.
    path : str
        ``NAME.KEY``.

    Returns
    -------
    float
        SI (a per-throw list: its mean).

    Examples
    --------
    >>> from torsion.io.model_file import load_model
    >>> get(load_model("example:turbine-generator"), "HP-LP.stiffness")
    20000000.0
    """
    return parameter(model, path).value_si


def _rebuild(model, changed: dict):
    """The model with the listed objects replaced (``(slot, index) -> object``)."""
    train = model.train
    inertias, shafts = train.given if train.given is not None else (train.inertias,
                                                                    train.shafts)
    lists = {"inertias": list(inertias), "shafts": list(shafts),
             "gears": list(train.gears), "components": list(train.components)}
    for (slot, k), obj in changed.items():
        lists[slot][k] = obj
    new = train.replace(**lists)
    return dataclasses.replace(model, train=new)


def _apply(model, updates) -> object:
    """``updates``: ``[(path, function(old_value, kind, where) -> new_value)]``."""
    if not updates:
        return model
    index = _Index(model)
    pending: dict = {}
    for path, fn in updates:
        slot, k, obj, attr, kind, get, put = index.resolve(path)
        whole = pending.get((slot, k), {}).get(attr, getattr(obj, attr))
        pending.setdefault((slot, k), {})[attr] = put(whole, fn(get(whole), kind, path))
    changed = {}
    for (slot, k), kw in pending.items():
        obj = index.objects[(slot, k)]
        try:
            changed[(slot, k)] = dataclasses.replace(obj, **kw)
        except ModelError as exc:
            raise ModelError(f"parameter of {obj.name!r}: {exc}") from None
    try:
        return _rebuild(model, changed)
    except ModelError as exc:
        raise ModelError(f"parameters {', '.join(p for p, _ in updates)}: {exc}") from None


def _set(v):
    def fn(old, kind, path):
        x = to_si(v, kind, f"parameter {path!r}")
        return tuple(x for _ in old) if isinstance(old, tuple) else x
    return fn


def set_values(model, values: dict):
    """A new model with parameters set.

    Parameters
    ----------
    model : torsion.model.Model
        The model (not changed).
    values : dict of str to float or str
        ``path -> value``: a number is SI, a string is parsed with its unit
        (``"12 kg*m^2"``) and its dimension checked against the key's kind.  A
        per-throw key set to one value gives every throw that value.

    Returns
    -------
    torsion.model.Model
        What loading the file with those keys edited gives.

    Raises
    ------
    ModelError
        For an unknown path, a value of the wrong dimension (:class:`UnitError`) or
        a value the part refuses.

    Examples
    --------
    >>> from torsion.io.model_file import load_model
    >>> m = set_values(load_model("example:turbine-generator"),
    ...                {"GEN.inertia": "2200 kg*m^2"})
    >>> m.train.inertia("GEN").inertia
    2200.0
    """
    return _apply(model, [(p, _set(v)) for p, v in values.items()])


def _scale(f):
    def fn(old, kind, path):
        if isinstance(f, bool) or not isinstance(f, int | float) or not (
                math.isfinite(f) and f > 0):
            raise ModelError(f"parameter {path!r}: a scale factor must be a positive "
                             f"number, got {f!r}")
        if isinstance(old, tuple):
            return tuple(float(x) * f for x in old)
        return float(old) * f
    return fn


def scale(model, factors: dict):
    """A new model with parameters multiplied by factors.

    Parameters
    ----------
    model : torsion.model.Model
        The model (not changed).
    factors : dict of str to float
        ``path -> factor`` (> 0); a per-throw list is scaled throughout.

    Returns
    -------
    torsion.model.Model

    Raises
    ------
    ModelError
        For an unknown path or a factor that is not a positive number.

    Examples
    --------
    >>> from torsion.io.model_file import load_model
    >>> m = scale(load_model("example:turbine-generator"), {"HP-LP.stiffness": 1.1})
    >>> round(get(m, "HP-LP.stiffness"))
    22000000
    """
    return _apply(model, [(p, _scale(f)) for p, f in factors.items()])


def default_paths(model, kinds=("inertia", "stiffness")) -> list[str]:
    """Every parameter of the given unit kinds a user can vary, in model order.

    Parameters
    ----------
    model : torsion.model.Model
        The model.
    kinds : sequence of str, optional
        Unit kinds of :data:`torsion.units.KINDS` (default inertias and stiffnesses).

    Returns
    -------
    list of str
        Paths ``NAME.KEY`` whose value is not zero.

    Examples
    --------
    >>> from torsion.io.model_file import load_model
    >>> default_paths(load_model("example:turbine-generator"))
    ['HP.inertia', 'LP.inertia', 'GEN.inertia', 'HP-LP.stiffness', 'LP-GEN.stiffness']
    """
    kinds = tuple(kinds)
    out = []
    seen = set()
    for _, _, obj in _parts(model):
        if obj.name in seen:
            continue
        seen.add(obj.name)
        for key, (kind, field) in _keys(obj).items():
            if kind in kinds and _value_si(getattr(obj, field.name)) != 0.0:
                out.append(f"{obj.name}.{key}")
    return out


def value_text(value_si: float, kind: str) -> str:
    """A parameter value as model-file text (``"2.2e+07 N*m/rad"``).

    Parameters
    ----------
    value_si : float
        SI.
    kind : str
        Its unit kind.

    Returns
    -------
    str
    """
    if kind in ("speed", "frequency"):
        return si_text(value_si, kind)
    unit = KINDS[kind][0]
    return f"{value_si:.6g} {unit}".strip()
