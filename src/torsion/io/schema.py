"""Reading and writing a model-file table from its declared keys.

The keys are declared once, next to the model (:data:`torsion.model.schema.SCHEMA`,
:data:`torsion.excitation.schema.SOURCE_SCHEMA`, :data:`torsion.criteria.schema.LIMIT_SCHEMA`,
:data:`torsion.model.schema.DAMPING_SCHEMA`): each a :class:`Field` (key, kind, bounds,
choices, doc; the default is the model class's own).  This module only translates:
:func:`read_keys` reads a table's keys into the class's keyword arguments (nested tables,
``[[table.key]]`` tables too; a reader's ``specials`` read the keys that need its
context) with the file:line / table / key messages of :class:`~.tables.Table`;
:func:`write_keys` writes an object's fields back, defaults left out; :func:`keys` is
the set of keys a table may hold.
"""

from __future__ import annotations

import dataclasses
import functools

from ..model.schema import SCHEMA, Field, SourceField  # noqa: F401  (re-exported)
from ..units import _RATE_KINDS, KINDS, short, si_text
from .excitation_tables import _amplitudes, _hz, _hz_text, _numbers, _strings
from .key_rules import check_rules, one_of, together  # noqa: F401  (re-exported)

_MISSING = dataclasses.MISSING
_NESTED = ("table", "table[]")
_LISTS = ("names", "numbers", "integers", "hz", "torques")
#: The kind of one value of a list kind.
_ITEM = {"names": "string", "numbers": "number", "integers": "integer", "torques": "torque"}


def _is_list_kind(kind: str) -> bool:
    """A list kind (or ``"hz"``) of a :class:`SourceField`."""
    return kind in _LISTS or kind.endswith("[]") or kind.startswith("(")


@functools.cache
def _fields_of(cls) -> dict:
    """``name -> default`` (MISSING: none) of a dataclass or NamedTuple class, else {}."""
    if not isinstance(cls, type):
        return {}
    if dataclasses.is_dataclass(cls):
        return {f.name: f.default for f in dataclasses.fields(cls)}
    given = getattr(cls, "_field_defaults", {})
    return {n: given.get(n, _MISSING) for n in getattr(cls, "_fields", ())}


def _default(cls, attr: str):
    """The class default of ``attr``; MISSING if required or no field of the class."""
    return _fields_of(cls).get(attr, _MISSING)


def _required(f, cls) -> bool:
    """A key the file must hold: a class field without default (``f.required`` if no
    class is given or the key is no field of it: an input of a constructor)."""
    if cls is None or (isinstance(cls, type) and f.name not in _fields_of(cls)):
        return f.required
    return _default(cls, f.name) is _MISSING


def read_keys(t, fields, cls, skip=(), specials=None) -> dict:
    """The declared keys of a table as keyword arguments of ``cls``: ``attr -> SI
    value`` (lists as tuples; absent optional keys left out: they keep the default).

    Parameters
    ----------
    t, fields : torsion.io.tables.Table, sequence of Field
        The table being read; its schema (in reading order).
    cls : type or None
        The model class: its fields without default are the required keys (None: the
        fields' own ``required``).
    skip : iterable of str, optional
        Keys the caller reads itself.
    specials : dict, optional
        ``key -> fn(t, kw)``, called in the key's place with the keywords read so far:
        the keywords it gives (their keys are not read again); of a nested table's key,
        that table's own such dict.
    """
    out: dict = {}
    for f in fields:
        hook = (specials or {}).get(f.key)
        if callable(hook):
            out |= hook(t, out)
        elif not (f.kind == "special" or f.key in skip or f.name in out
                  or (not _required(f, cls) and not t.has(f.key))):
            if f.key not in t.data and getattr(f, "missing", ""):
                raise t.error(f"is missing ({f.missing})", f.key)
            out[f.name] = _read_value(t, f, out, hook)
    return out


def _read_value(t, f, out: dict, specials=None):
    """The value of one key ``f`` of ``t`` (``out``: the keys read before)."""
    kind, key = f.kind, f.key
    if kind in _NESTED:
        return _read_nested(t, f, specials)
    if kind == "string":
        return t.string(key, choices=f.choices or None)
    if kind == "bool":
        v = t.raw(key)
        if not isinstance(v, bool):
            raise t.error(f"expected true or false, got {v!r}", key)
        return v
    if f.choices and t.data.get(key) in f.choices:   # a quantity or a word
        return t.raw(key)
    if kind in ("integer", "number"):
        return t.number(key, integer=kind == "integer", minimum=f.minimum,
                        positive=f.positive, maximum=f.maximum)
    if kind == "hz":
        return _hz(t, key)
    if kind.startswith("("):
        return tuple(_tuple(t, key, _kinds(kind)))
    if kind == "names":
        return tuple(_strings(t, key))
    if kind in ("numbers", "integers"):
        return tuple(_numbers(t, key, integer=kind == "integers", positive=f.positive,
                              maximum=f.maximum, most=f.length))
    if kind == "torques":
        return tuple(_amplitudes(t, key, t.quantity("rated_torque", "torque", None,
                                                    positive=True)))
    if kind.endswith("[]"):
        n = f.length if f.length_of is None else len(out[f.length_of])
        return tuple(t.quantity_list(key, kind[:-2], length=n))
    if (f.per_throw or f.listed) and isinstance(t.data.get(key), list):
        n, throws = len(t.data[key]), out.get("throws")
        if throws is not None and n != throws:
            raise t.error(f"expected one value per throw ({throws}), got {n}", key)
        return tuple(t.quantity_list(key, kind, length=n))
    return t.quantity(key, kind, minimum=f.minimum, positive=f.positive)


def _shape(f) -> str:
    """``{a = ..., b = ...}``: the first keys of a nested table, for messages."""
    shown = [f"{g.key} = ..." for g in f.fields[:3]] + ["..."] * (len(f.fields) > 3)
    return "{" + ", ".join(shown) + "}"


def _read_nested(t, f, specials=None):
    """A nested table (``kind = "table"``) or list of tables (``"table[]"``) of ``t``."""
    raw = t.raw(f.key)
    if f.header:
        return _read_headers(t, f, raw, specials)
    if f.kind == "table" or (f.single and isinstance(raw, dict)):
        one = _read_one_table(t, f, raw, None, specials)
        return one if f.kind == "table" else (one,)
    if (not isinstance(raw, list) or len(raw) < f.least
            or (f.most is not None and len(raw) > f.most)):
        many = ("a non-empty list of" if f.most is None and f.least == 1 else
                f"a list of {f.least} to {f.most}" if f.most is not None else
                f"a list of at least {f.least}")
        raise t.error(f"expected {'a table or ' if f.single else ''}{many} tables "
                      f"{_shape(f)}", f.key)
    return tuple(_read_one_table(t, f, item, i, specials) for i, item in enumerate(raw))


def _read_one_table(t, f, raw, index=None, specials=None):
    """One nested table: its unknown keys named first, then its rules, keys, ``make``."""
    if not isinstance(raw, dict):
        raise t.error(f"expected a table {_shape(f)}, got {short(raw)}",
                      f.key if index is None else f"{f.key}[{index}]")
    return read_table(t.sub(raw, f.key, index, keys(f.fields)), f.fields, f.make or dict,
                      f.rules, specials=specials)


def _read_headers(t, f, raw, specials):
    """The ``[[SECTION.key]]`` tables of ``t``, each at its own header line and named after
    ``t``, a missing ``shared`` key taken from ``t``; ``t.subs[key]``: the table of each
    object made (a ``make`` giving a tuple makes several)."""
    from .tables import Table

    section, lines = f"{t.section}.{f.key}", t.lines or {}
    if not isinstance(raw, list) or len(raw) < f.least:
        least = f"at least {f.least} " if f.least else ""
        raise t.error(f"write [[{section}]] (an array of tables), not [{section}]"
                      if isinstance(raw, dict) else
                      f"expected {least}[[{section}]] tables, got {short(raw)}", f.key)
    shared = [g for g in f.fields if g.shared]
    common, out, t.subs[f.key] = read_keys(t, shared, None), [], []
    end = min((n for n in lines.get(t.section, ()) if t.line and n > t.line), default=None)
    at = [n for n in lines.get(section, ()) if (not t.line or n > t.line)
          and (end is None or n < end)]
    for j, d in enumerate(raw):
        if not isinstance(d, dict):
            raise t.error(f"entry {j + 1}: expected a table, got {short(d)}", f.key)
        s = Table(d, section, j, t.file, at[j] if j < len(at) else t.line, keys(f.fields),
                  t, lines)
        kw = common | read_keys(s, shared, None)
        for g in (g for g in shared if g.name not in kw):
            raise s.error(f"is missing (here or in the [[{t.section}]] table)", g.key)
        made = read_table(s, f.fields, f.make or dict, f.rules, [g.key for g in shared],
                          specials, **kw)
        made = made if type(made) is tuple else (made,)
        out += made
        t.subs[f.key] += [s] * len(made)
    return tuple(out)


def _kinds(kind: str) -> list:
    """The kinds of a ``"(length, mass)"`` list (one value of each), else []."""
    return kind[1:-1].split(", ") if kind.startswith("(") else []


def _tuple(t, key: str, kinds) -> list:
    """A list of one value of each of ``kinds``, in SI."""
    v = t.raw(key)
    if not isinstance(v, list) or len(v) != len(kinds):
        raise t.error(f"expected a list of {len(kinds)} values [{', '.join(kinds)}], got "
                      f"{short(v)}", key)
    return [t._si(x, k, f"{t.where(key)}[{i}]")
            for i, (x, k) in enumerate(zip(v, kinds, strict=True))]


def write_keys(obj, fields, text: bool = False, skip=()) -> dict:
    """The declared fields of a model object as model-file values ``key -> value``
    (defaults left out).

    Parameters
    ----------
    obj, fields : dataclass instance, sequence of Field
        The object (a component, a source, a part of one); its schema.
    text, skip : bool, iterable of str, optional
        Quantities as SI text (``"0.14 m"``, reading back to the same float; default SI
        numbers: speeds and frequencies are text always, ``"hz"`` as ``"50.0 Hz"``);
        keys the caller writes itself.
    """
    out: dict = {}
    for f in fields:
        v = getattr(obj, f.name, None)   # None: an input the object does not keep
        d = _default(type(obj), f.name)
        if (f.kind == "special" or f.key in skip or v is None
                or (d is not _MISSING and not f.always and _same(v, d))
                or (f.same_as and _same(v, getattr(obj, f.same_as)))):
            continue
        if f.kind == "table":
            out[f.key] = write_keys(v, f.fields, text) if f.make is not None else dict(v)
        elif f.kind == "table[]":
            out[f.key] = [write_keys(x, f.fields, text) for x in v]
        else:
            out[f.key] = _value(f.kind, v, text)
    return out


def _value(kind: str, v, text: bool = False):
    """One value as written (``text``: quantities as SI text)."""
    if isinstance(v, tuple | list):    # of one kind, or one of each kind (SI numbers)
        kinds = _kinds(kind)
        if kinds:
            return [_value(k, x) for k, x in zip(kinds, v, strict=True)]
        item = _ITEM.get(kind, kind.removesuffix("[]"))
        return [_value(item, x, text) for x in v]
    if kind in ("string", "bool") or isinstance(v, str):   # a quantity key's word too
        return v
    if kind == "hz":
        return _hz_text(v)
    if kind in _RATE_KINDS or (text and kind in KINDS):
        return si_text(v, kind)
    return int(v) if kind == "integer" else float(v)


def _same(v, d) -> bool:
    """``v == d``, False where that is no bool (an array field against its default)."""
    try:
        return bool(v == d)
    except ValueError:
        return False


#: The keys of a train table (:func:`read_keys`).
read_fields = read_keys
#: The keys of an excitation table.
read_source = read_keys
#: The fields of a train object, quantities as SI numbers (:func:`write_keys`).
write_fields = write_keys
#: The fields of a source, quantities as SI text (:func:`write_keys`).
write_source = functools.partial(write_keys, text=True)


def read_inline(t, key: str, fields, cls=None, specials=None):
    """The inline table ``key = {...}`` of ``t`` (unknown keys named first, located as
    ``key 'key.sub'``), read by its fields into ``cls`` (None: the keyword arguments).

    Parameters
    ----------
    t, key, fields, cls : Table, str, sequence of Field, callable
        The table that holds it, its key, its keys and what they make.
    specials : dict, optional
        As for :func:`read_keys`.
    """
    return _read_nested(t, Field(key, "table", "", fields=tuple(fields), make=cls), specials)


def read_table(t, fields, cls, rules=(), skip=(), specials=None, **extra):
    """A whole table read by its declarations: rules, keys, unknown keys refused, and
    ``cls`` called (a ModelError of it placed at the table).

    Parameters
    ----------
    t, fields, skip, specials : as for :func:`read_keys`
    cls : callable
        What they make (a dataclass: its fields without default are required keys).
    rules : sequence of Rule, optional
        Rules between the keys (:func:`~.key_rules.check_rules`).
    **extra
        More keyword arguments of ``cls`` (the caller's reading of special keys).
    """
    from .tables import call

    check_rules(t, rules)
    kw = read_keys(t, fields, cls if isinstance(cls, type) else None, skip,
                   specials=specials)
    t.finish()
    return call(t, cls, **kw, **extra)


def write_material(mat) -> dict:
    """``material = NAME`` for a tabulated material, else ``shear_modulus`` (+ density).

    Parameters
    ----------
    mat : torsion.model.geometry.Material
        The material.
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
