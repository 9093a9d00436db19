"""Reading and writing a model-file table from its declared keys.

The keys are declared once, next to the model (:data:`torsion.model.schema.SCHEMA`,
:data:`torsion.excitation.schema.SOURCE_SCHEMA`, :data:`torsion.criteria.schema.LIMIT_SCHEMA`,
:data:`torsion.model.schema.DAMPING_SCHEMA`): each a :class:`Field` with its key, unit
dimension, bounds, choices and doc string, the default being the model class's own.
This module only translates:

* :func:`read_fields` / :func:`read_source`: a table's plain keys into the class's
  keyword arguments, with the file:line / table / key messages of
  :class:`~.tables.Table` (absent optional keys left out: they keep the class default),
* :func:`write_fields` / :func:`write_source`: an object's fields as model-file values,
  defaults left out, so anything built in Python is saved as what it means,
* :func:`keys`: the set of keys a table may hold (unknown keys are named first).

Besides the one-value kinds, a :class:`SourceField` may be ``"names"`` (a list of station
names; one string is a list of one), ``"numbers"`` / ``"integers"`` (a non-empty list of
plain numbers), ``"KIND[]"`` (a list of quantities, of a fixed ``length`` or as long as
another key's list, ``length_of``), ``"(KIND, KIND)"`` (a list of one value of each
kind, e.g. ``"(length, mass)"``), ``"hz"`` (a frequency written with its unit, kept in
Hz) or ``"torques"`` (torques, or plain fractions of the table's ``rated_torque``).  A
quantity key with ``choices`` may also hold one of those words (``damping =
"optimum"``); a key with ``same_as`` is not written when it equals that attribute (a
section's ``end_diameter``); nested tables are written as their table is.  Keys of
``kind = "special"`` are read by the table's own reader.  The docs' key tables are
made by :mod:`torsion.io.docs_tables`.
"""

from __future__ import annotations

import dataclasses

from ..model.schema import SCHEMA, Field, SourceField  # noqa: F401  (re-exported)
from ..units import _RATE_KINDS, KINDS, si_text
from .excitation_tables import _amplitudes, _hz, _hz_text, _numbers, _strings
from .key_rules import check_rules, one_of, together  # noqa: F401  (re-exported)


def _required(f, cls) -> bool:
    """A key the file must hold: a class field without default (``f.required`` if no
    class is given or the key is no field of it: an input of a constructor)."""
    if cls is None or (isinstance(cls, type) and f.name not in _names(cls)):
        return f.required
    return _default(cls, f.name) is dataclasses.MISSING


def _names(cls) -> tuple:
    if not dataclasses.is_dataclass(cls):       # a NamedTuple
        return getattr(cls, "_fields", ())
    return tuple(f.name for f in dataclasses.fields(cls))


def _default(cls, attr: str):
    """The class default of ``attr``; MISSING if required or no field of the class."""
    if cls is None or not isinstance(cls, type):
        return dataclasses.MISSING
    if not dataclasses.is_dataclass(cls):       # a NamedTuple
        return getattr(cls, "_field_defaults", {}).get(attr, dataclasses.MISSING)
    field = {f.name: f for f in dataclasses.fields(cls)}.get(attr)
    return dataclasses.MISSING if field is None else field.default


def read_fields(t, fields, cls, skip=()) -> dict:
    """The plain keys of a table as keyword arguments of ``cls`` (absent keys left out).

    Parameters
    ----------
    t : torsion.io.tables.Table
        The table being read.
    fields : sequence of Field
        Its schema.
    cls : type or None
        The model class (for the required keys: a dataclass field without default;
        None: the fields' own ``required``).
    skip : iterable of str, optional
        Keys the caller reads itself.

    Returns
    -------
    dict
        ``attr -> SI value``.
    """
    out: dict = {}
    for f in fields:
        if f.kind == "special" or f.key in skip:
            continue
        required = _required(f, cls)
        if not required and f.key not in t.data:
            t.has(f.key)
            continue
        if required and f.key not in t.data and getattr(f, "missing", ""):
            raise t.error(f"is missing ({f.missing})", f.key)
        if f.kind in _NESTED:
            out[f.name] = _read_nested(t, f)
        elif f.kind == "string":
            out[f.name] = t.string(f.key, choices=f.choices or None)
        elif f.kind == "bool":
            v = t.raw(f.key)
            if not isinstance(v, bool):
                raise t.error(f"expected true or false, got {v!r}", f.key)
            out[f.name] = v
        elif f.choices and t.data.get(f.key) in f.choices:   # a quantity or a word
            out[f.name] = t.raw(f.key)
        elif f.kind in ("integer", "number"):
            out[f.name] = t.number(f.key, integer=f.kind == "integer", minimum=f.minimum,
                                   positive=f.positive, maximum=f.maximum)
        elif f.per_throw and isinstance(t.data.get(f.key), list):
            v = t.raw(f.key)
            n_throws = out.get("throws")
            if n_throws is not None and len(v) != n_throws:
                raise t.error(f"expected one value per throw ({n_throws}), got {len(v)}",
                              f.key)
            out[f.name] = tuple(t.quantity_list(f.key, f.kind, length=len(v)))
        else:
            out[f.name] = t.quantity(f.key, f.kind, minimum=f.minimum, positive=f.positive)
    return out


_NESTED = ("table", "table[]")


def _read_one_table(t, f, raw, index=None):
    from .tables import SubTable, call

    sub = SubTable(raw, t, f.key, index)
    check_rules(sub, f.rules)
    make = f.make if isinstance(f.make, type) else None
    kw = read_source(sub, f.fields, make)
    sub.finish()
    return kw if f.make is None else call(sub, f.make, **kw)


def _read_nested(t, f):
    """A nested table (``kind = "table"``) or list of tables (``"table[]"``) of ``t``."""
    raw = t.raw(f.key)
    if f.kind == "table":
        return _read_one_table(t, f, raw)
    if f.single and isinstance(raw, dict):
        return (_read_one_table(t, f, raw),)
    keys = ", ".join(f"{g.key} = ..." for g in f.fields[:2])
    if (not isinstance(raw, list) or len(raw) < f.least
            or (f.most is not None and len(raw) > f.most)):
        many = ("a non-empty list of" if f.most is None and f.least == 1 else
                f"a list of {f.least} to {f.most}" if f.most is not None else
                f"a list of at least {f.least}")
        raise t.error(f"expected {'a table or ' if f.single else ''}{many} tables "
                      f"{{{keys}}}", f.key)
    return tuple(_read_one_table(t, f, item, i) for i, item in enumerate(raw))


def _write_nested(f, v, write):
    """A nested table written as its parent is (:func:`write_fields` or
    :func:`write_source`)."""
    if f.kind == "table":
        return write(v, f.fields) if f.make is not None else dict(v)
    return [write(x, f.fields) for x in v]


def _value(kind: str, v):
    if isinstance(v, tuple | list):    # of one kind ("speed[]"), or one of each kind
        kinds = _kinds(kind) or [kind.removesuffix("[]")] * len(v)
        return [_value(k, x) for k, x in zip(kinds, v, strict=True)]
    if kind in ("string", "bool", "names") or isinstance(v, str):   # a quantity key's word too
        return v
    if kind in _RATE_KINDS:
        return si_text(v, kind)
    if kind == "hz":
        return _hz_text(v)
    if kind == "integer":
        return int(v)
    return float(v)


def _kinds(kind: str) -> list:
    """The kinds of a ``"(length, mass)"`` list (one value of each), else []."""
    return kind[1:-1].split(", ") if kind.startswith("(") else []


def _tuple(t, key: str, kinds) -> list:
    """A list of one value of each of ``kinds``, in SI."""
    from ..errors import UnitError
    from ..units import short, to_si

    v = t.raw(key)
    if not isinstance(v, list) or len(v) != len(kinds):
        raise t.error(f"expected a list of {len(kinds)} values [{', '.join(kinds)}], got "
                      f"{short(v)}", key)
    try:
        return [to_si(x, k, f"{t.where(key)}[{i}]", bare=k not in _RATE_KINDS)
                for i, (x, k) in enumerate(zip(v, kinds, strict=True))]
    except UnitError as exc:
        raise t._located(exc) from None


def write_fields(obj, fields) -> dict:
    """The plain fields of a model object as model-file values (defaults left out).

    Parameters
    ----------
    obj : dataclass instance
        The component.
    fields : sequence of Field
        Its schema.

    Returns
    -------
    dict
        ``key -> value`` (SI numbers; speeds and frequencies as ``"... rad/s"``).
    """
    out: dict = {}
    for f in fields:
        if f.kind == "special":
            continue
        v = getattr(obj, f.name, None)   # None: an input the object does not keep
        d = _default(type(obj), f.name)
        if v is None or (d is not dataclasses.MISSING and _same(v, d)) or (
                f.same_as and _same(v, getattr(obj, f.same_as))):
            continue
        out[f.key] = (_write_nested(f, v, write_fields) if f.kind in _NESTED
                      else _value(f.kind, v))
    return out


def write_material(mat) -> dict:
    """``material = NAME`` for a tabulated material, else ``shear_modulus`` (+ density).

    Parameters
    ----------
    mat : torsion.model.geometry.Material
        The material.

    Returns
    -------
    dict
    """
    from ..model.geometry import MATERIALS, Material

    entry = MATERIALS.get(mat.label)
    if entry is not None and Material(entry[0], entry[1], mat.label) == mat:
        return {"material": mat.label}
    out: dict = {"shear_modulus": float(mat.shear_modulus)}
    if mat.density is not None:
        out["density"] = float(mat.density)
    return out


def keys(table) -> frozenset:
    """Every key a table may hold (its declared keys).

    Parameters
    ----------
    table : str or sequence of Field
        A key of :data:`SCHEMA`, or a table's fields.
    """
    return frozenset(f.key for f in (SCHEMA[table] if isinstance(table, str) else table))


_LISTS = ("names", "numbers", "integers", "hz", "torques")


def _is_list_kind(kind: str) -> bool:
    return kind in _LISTS or kind.endswith("[]") or kind.startswith("(")


def read_source(t, fields, cls, skip=(), rated=None, given=None) -> dict:
    """The plain keys of an excitation table as keyword arguments of ``cls``.

    Parameters
    ----------
    t : torsion.io.tables.Table
        The table being read.
    fields : sequence of SourceField
        Its schema (in reading order).
    cls : type
        The source class (a field without default is a required key).
    skip : iterable of str, optional
        Keys the caller reads itself.
    rated : float, optional
        The table's ``rated_torque``, N*m, for ``"torques"`` given as fractions.
    given : dict, optional
        Values read before (``attr -> value``), for a list as long as one of them.

    Returns
    -------
    dict
        ``attr -> SI value`` (lists as tuples); absent optional keys left out, so that
        they keep the class's default.
    """
    out: dict = {}
    for f in fields:
        if f.kind == "special" or f.key in skip:
            continue
        if not _is_list_kind(f.kind) or f.kind in _NESTED:
            out.update(read_fields(t, (f,), cls))
            continue
        required = _required(f, cls)
        if not required and not t.has(f.key):
            continue
        if f.kind == "hz":
            out[f.name] = _hz(t, f.key)
            continue
        if required and f.key not in t.data and f.missing:
            raise t.error(f"is missing ({f.missing})", f.key)
        if f.kind.startswith("("):
            v = _tuple(t, f.key, _kinds(f.kind))
        elif f.kind == "names":
            v = _strings(t, f.key)
        elif f.kind in ("numbers", "integers"):
            v = _numbers(t, f.key, integer=f.kind == "integers", positive=f.positive,
                         maximum=f.maximum, most=f.length)
        elif f.kind == "torques":
            v = _amplitudes(t, f.key, rated)
        else:
            n = f.length if f.length_of is None else len(
                {**(given or {}), **out}[f.length_of])
            v = t.quantity_list(f.key, f.kind[:-2], length=n)
        out[f.name] = tuple(v)
    return out


def write_source(obj, fields, skip=()) -> dict:
    """The plain fields of a source as model-file values (defaults left out).

    Parameters
    ----------
    obj : dataclass instance
        The source (or a part of it: a throw, a synthetic cycle).
    fields : sequence of SourceField
        Its schema.
    skip : iterable of str, optional
        Keys the caller writes itself.

    Returns
    -------
    dict
        ``key -> value``: quantities as SI text (``"0.14 m"``) that reads back to the
        same float, frequencies in Hz as ``"50.0 Hz"``.
    """
    out: dict = {}
    for f in fields:
        if f.kind == "special" or f.key in skip or not hasattr(obj, f.name):
            continue        # no attribute: an input of a constructor (a rating)
        v = getattr(obj, f.name)
        d = _default(type(obj), f.name)
        if v is None or (d is not dataclasses.MISSING and _same(v, d)):
            continue
        if f.kind in _NESTED:
            out[f.key] = _write_nested(f, v, write_source)
        elif f.kind == "hz":
            out[f.key] = _hz_text(v)
        elif f.kind == "torques":
            out[f.key] = [si_text(x, "torque") for x in v]
        elif f.kind.endswith("[]"):
            out[f.key] = [si_text(x, f.kind[:-2]) for x in v]
        elif f.kind == "names":
            out[f.key] = list(v)
        elif f.kind in ("numbers", "integers"):
            out[f.key] = [int(x) if f.kind == "integers" else float(x) for x in v]
        elif f.kind in KINDS:
            out[f.key] = si_text(v, f.kind)
        else:
            out.update(write_fields(obj, (f,)))
    return out


def _same(v, d) -> bool:
    try:
        return bool(v == d)
    except ValueError:   # an array field against its default
        return False


def read_inline(t, key: str, fields, cls=None):
    """The inline table ``key = {...}`` of ``t``, read by its fields into ``cls``.

    Parameters
    ----------
    t : torsion.io.tables.Table
        The table that holds it.
    key : str
        Its key.
    fields : sequence of SourceField
        Its keys (unknown keys are refused; located as ``key 'key.sub'``).
    cls : type, optional
        The class made of them (a ModelError of it is placed at ``key``); None: the
        keyword arguments are returned.
    """
    from .tables import SubTable, call, unknown_key_message

    spec = t.raw(key)
    if not isinstance(spec, dict):
        raise t.error("expected an inline table {" + ", ".join(
            f"{f.key} = ..." for f in fields) + "}", key)
    valid = [f.key for f in fields]
    for k in spec:
        if k not in valid:
            raise t.error(unknown_key_message(k, valid), f"{key}.{k}")
    sub = SubTable(spec, t, key)
    kw = read_source(sub, fields, cls)
    if cls is None:
        return kw
    return call(t, cls, at_key=key, **kw)



def read_table(t, fields, cls, rules=(), skip=(), **extra):
    """A whole table read by its declarations: rules, keys, unknown keys refused, and
    ``cls`` called (a ModelError of it placed at the table).

    Parameters
    ----------
    t : torsion.io.tables.Table
        The table.
    fields : sequence of Field
        Its keys.
    cls : callable
        What they make (a dataclass: its fields without default are required keys).
    rules : sequence of Rule, optional
        Rules between the keys (:func:`~.key_rules.check_rules`).
    skip : iterable of str, optional
        Keys the caller has read.
    **extra
        More keyword arguments of ``cls`` (the caller's reading of special keys).
    """
    from .tables import call

    check_rules(t, rules)
    kw = read_source(t, fields, cls if isinstance(cls, type) else None, skip)
    t.finish()
    return call(t, cls, **kw, **extra)
