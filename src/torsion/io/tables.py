"""Reading one TOML table with checks: the building block of the model-file loader.

A :class:`Table` is the dict of one ``[section]`` or ``[[array]]`` entry with its place
in the file.  Each accessor converts and checks one key and marks it read;
:meth:`Table.finish` refuses any key nobody read, with a did-you-mean.  Every message
names the file, the line of the table header, the table, the part's name and the key.
A table made with ``keys`` (all it may hold) names an unknown key *first*, whatever
other error it meets, so that a misspelt ``stifness`` is not reported as a missing
``material``.  Values echoed in messages are cut short (:func:`torsion.units.short`).
"""

from __future__ import annotations

import difflib
import math
import re

from ..errors import ModelError, ModelFileError, UnitError, did_you_mean
from ..units import _RATE_KINDS, LIMITS, short, to_si

REQUIRED = object()

#: Largest plain number read (magnitude) unless a reader says otherwise.
MAX_NUMBER = 1e6
#: Largest whole number (a count: throws, elements, orders ...) unless a reader says so.
MAX_COUNT = 1000

#: Longest list of valid keys spelt out in an unknown-key message (characters).
_LIST_LIMIT = 110


def unknown_key_message(key, valid) -> str:
    """``unknown key (did you mean 'x'?); valid keys here: ...`` (the list cut short).

    Parameters
    ----------
    key, valid : str, iterable of str
        The unknown key; the keys that are valid where it stands.
    """
    valid = sorted(valid)
    listed = ", ".join(valid)
    if len(listed) > _LIST_LIMIT:
        listed = listed[:_LIST_LIMIT].rsplit(", ", 1)[0] + ", ..."
    return f"unknown key{did_you_mean(key, valid)}; valid keys here: {listed}"


def header_lines(text: str) -> dict[str, list[int]]:
    """Map each table name to the line numbers (1-based) of its headers, in order.

    Parameters
    ----------
    text : str
        The TOML text.
    """
    out: dict[str, list[int]] = {}
    pat = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\-\"' ]+?)\s*\]\]?\s*(#.*)?$")
    for n, line in enumerate(text.splitlines(), start=1):
        m = pat.match(line)
        if m:
            out.setdefault(m.group(1).strip().strip('"').strip("'"), []).append(n)
    return out


class Table:
    """One table of a model file, read key by key.

    Parameters
    ----------
    data, section, index : dict, str, int or None
        The parsed table; its name in the file (``"shaft"``); its position in an
        array of tables (0-based; None: a plain table).
    file, line : str, int or None
        File name and line of the table header, for messages.
    keys : iterable of str, optional
        Every key the table may hold (all its variants): an unknown key is reported
        before any other error of the table.
    outer : Table, optional
        The table this one belongs to (``[[scenario]]`` of a ``[[scenario.load]]``),
        named before it in messages.
    lines : dict, optional
        The file's header lines (:func:`header_lines`), for its ``[[section.sub]]``
        tables; :attr:`subs` holds those read (by key), for placing a later error.
    """

    def __init__(self, data: dict, section: str, index: int | None = None,
                 file: str = "<model>", line: int | None = None, keys=None, outer=None,
                 lines=None):
        if not isinstance(data, dict):
            loc = f"{file}: " + (f"[[{section}]] #{index + 1}" if index is not None
                                 else f"[{section}]")
            raise ModelFileError(f"{loc}: expected a table, got {type(data).__name__}")
        self.data, self.section, self.index = data, section, index
        self.file, self.line, self.outer, self.lines = file, line, outer, lines
        self._used: set[str] = set()
        self.subs: dict = {}
        self.keys = None if keys is None else frozenset(keys)
        self._in: tuple | None = None   # (table, key path) of a nested table

    # ------------------------------------------------------------- location
    @property
    def name(self) -> str | None:
        """The table's ``name`` value, if it has a string one."""
        n = self.data.get("name")
        return n if isinstance(n, str) else None

    def unknown_key_error(self) -> ModelFileError | None:
        """The error for the first key outside :attr:`keys` (None: none, or no ``keys``),
        that of the table this one is nested in first."""
        bad = next((k for k in self.data if self.keys is not None and k not in self.keys
                    and k not in self._used), None)
        return (self._in and self._in[0].unknown_key_error()) or (None if bad is None else (
            ModelFileError(f"{self.where(bad)}: " + unknown_key_message(bad, self.keys))))

    def sub(self, data, key: str, index: int | None = None, keys=None) -> Table:
        """The table ``key = {...}`` (``key[index]`` of a list) nested in this one, located
        through it (``key 'key.sub'``; an unknown key of this one is named first).

        Parameters
        ----------
        data, key, index, keys : dict, str, int or None, iterable of str
            The nested table, its key here, its place in a list; every key it may hold.
        """
        if not isinstance(data, dict):
            raise self.error(f"expected a table {{...}}, got {short(data)}", key)
        t = Table(data, self.section, self.index, self.file, self.line, keys)
        t._in = self, key if index is None else f"{key}[{index}]"
        return t

    def where(self, key: str | None = None) -> str:
        """A location string: file, line, table, part name and key.

        Parameters
        ----------
        key : str, optional
            The key, if the location is one key.
        """
        if self._in is not None:
            return self._in[0].where(self._in[1] + (f".{key}" if key is not None else ""))
        loc = self.file + (f":{self.line}" if self.line else "")
        return f"{loc}: {self._label()}" + (f", key {short(key)}" if key is not None else "")

    def _label(self) -> str:
        """``[[shaft]] #2 'S1'``, after the outer table's label."""
        tab = f"[{self.section}]" if self.index is None else (
            f"[[{self.section}]] #{self.index + 1}" + (f" {short(self.name)}" if self.name
                                                       else ""))
        return tab if self.outer is None else f"{self.outer._label()}, {tab}"

    def error(self, message: str, key: str | None = None) -> ModelFileError:
        """A ModelFileError at this table and key (an unknown key's error first).

        Parameters
        ----------
        message, key : str, str or None
            What is wrong; the offending key.
        """
        return self.unknown_key_error() or ModelFileError(f"{self.where(key)}: {message}")

    # ------------------------------------------------------------ accessors
    def has(self, key: str) -> bool:
        """True if a key is present (and marks it read).

        Parameters
        ----------
        key : str
            The key.
        """
        self._used.add(key)
        return key in self.data

    def raw(self, key: str, default=REQUIRED):
        """The value of a key unconverted (and marks it read).

        Parameters
        ----------
        key, default : str, object
            The key; the value returned if it is absent (none given: it is required).
        """
        self._used.add(key)
        if key in self.data:
            return self.data[key]
        if default is REQUIRED:
            typo = difflib.get_close_matches(key, [str(k) for k in self.data], n=1)
            raise self.error("is missing" + (f" (is {typo[0]!r} a misspelling of it?)"
                                             if typo else ""), key)
        return default

    def string(self, key: str, default=REQUIRED, choices=None) -> str:
        """A non-empty string value.

        Parameters
        ----------
        key, default : as for :meth:`raw`
        choices : sequence of str, optional
            The allowed values (a wrong one gets a did-you-mean).
        """
        v = self.raw(key, default)
        if v is default is not REQUIRED:
            return v
        if not isinstance(v, str) or not v.strip():
            raise self.error(f"expected a non-empty string, got {short(v)}", key)
        if choices is not None and v not in choices:
            raise self.error(f"expected one of {', '.join(map(repr, choices))}, got {short(v)}"
                             + did_you_mean(v, choices), key)
        return v

    def number(self, key: str, default=REQUIRED, *, minimum: float | None = None,
               positive: bool = False, integer: bool = False,
               maximum: float | None = None):
        """A plain, finite number (no units).

        Parameters
        ----------
        key, default : as for :meth:`raw`
        minimum, positive, integer : float or None, bool, bool
            Smallest allowed value; require a value > 0; require a whole number
            (returned as int).
        maximum : float, optional
            Largest allowed value (default :data:`MAX_COUNT` for a whole number, else
            :data:`MAX_NUMBER` in magnitude: far beyond any real value, no overflow).
        """
        v = self.raw(key, default)
        if v is default is not REQUIRED:
            return v
        bad = ("a number" if isinstance(v, bool) or not isinstance(v, int | float) else
               "a finite number" if not math.isfinite(v) else
               "a whole number" if integer and not float(v).is_integer() else "")
        if bad:
            raise self.error(f"expected {bad}, got {short(v)}", key)
        self._check_sign(v, key, minimum, positive)
        top = maximum if maximum is not None else (MAX_COUNT if integer else MAX_NUMBER)
        if (v if maximum is not None or integer else abs(v)) > top:
            raise self.error(f"{v:g} is too large: at most {top:g}"
                             + ("" if maximum is not None or integer else " in magnitude"),
                             key)
        return int(v) if integer else float(v)

    def quantity(self, key: str, kind: str, default=REQUIRED, *,
                 minimum: float | None = None, positive: bool = False) -> float:
        """A quantity in SI (:func:`torsion.units.to_si`).

        Parameters
        ----------
        key, default, minimum, positive : as for :meth:`number` (``minimum`` in SI)
        kind : str
            A key of :data:`torsion.units.KINDS` (fixes the dimension).  A speed or a
            frequency needs its unit (``"800 rpm"``): a bare number other than 0 is refused.
        """
        v = self.raw(key, default)
        if v is default is not REQUIRED:
            return v
        x = self._si(v, kind, self.where(key))
        self._check_sign(x, key, minimum, positive)
        return x

    def quantity_list(self, key: str, kind: str, default=REQUIRED, *,
                      length: int | None = None) -> list[float]:
        """A list of quantities in SI.

        Parameters
        ----------
        key, kind, default : as for :meth:`quantity`
        length : int, optional
            Required number of values.
        """
        v = self.raw(key, default)
        if v is default is not REQUIRED:
            return v
        if not isinstance(v, list):
            raise self.error(f"expected a list, got {short(v)}", key)
        if length is not None and len(v) != length:
            raise self.error(f"expected {length} values, got {len(v)}", key)
        if kind in _RATE_KINDS and any(type(x) in (int, float) and x != 0 for x in v):
            unit = "rpm" if kind == "speed" else "Hz"
            shown = ", ".join(f"'{x:g} {unit}'" if isinstance(x, int | float) else short(x)
                              for x in v[:3]) + (", ..." if len(v) > 3 else "")
            raise self.error(f"{short(v)} has no unit: write e.g. [{shown}] (or rad/s)",
                             key)
        return [self._si(x, kind, f"{self.where(key)}[{i}]") for i, x in enumerate(v)]

    def _si(self, v, kind: str, where: str) -> float:
        """One value of ``kind`` in SI (a bare SI number in range: no parsing)."""
        if type(v) is float or type(v) is int:
            x, (lo, hi) = float(v), LIMITS[kind]
            a = abs(x)
            if (a == 0 or ((lo is None or a >= lo) and a <= hi)) and (
                    kind not in _RATE_KINDS or x == 0):
                return x
        try:
            return to_si(v, kind, where, bare=kind not in _RATE_KINDS)
        except UnitError as exc:
            raise self.unknown_key_error() or ModelFileError(str(exc)) from None

    def _check_sign(self, x: float, key: str, minimum, positive) -> None:
        """Refuse ``x`` not > 0 (``positive``) or below ``minimum``."""
        if positive and not x > 0:
            raise self.error(f"must be positive, got {x:g} (in SI)", key)
        if minimum is not None and x < minimum:
            raise self.error(("must not be negative" if minimum == 0 else
                              f"must be at least {minimum:g}") + f", got {x:g} (in SI)", key)

    def finish(self) -> None:
        """Refuse keys that no accessor read."""
        key = next((k for k in self.data if k not in self._used), None)
        if key is not None:     # an unknown key of :attr:`keys` is named first
            raise self.unknown_key_error() or ModelFileError(
                f"{self.where(key)}: " + unknown_key_message(key, self._used))


def call(t: Table, fn, *args, at_key: str | None = None, catch=ModelError, **kw):
    """``fn(*args, **kw)``, a ModelError (or ``catch``) from it as a ModelFileError at
    ``t``: at the key it names (its ``bare`` message), else at ``at_key``; at the table
    of :attr:`Table.subs` its ``index`` ``(key, i)`` names.

    Parameters
    ----------
    t, fn, *args, **kw : Table, callable
        The table being read; a model class or function, and its arguments.
    at_key, catch : str, type, optional
        The key an error is placed at if it names none; the exceptions to place (a
        ModelFileError is passed on as it is).
    """
    try:
        return fn(*args, **kw)
    except ModelFileError:
        raise
    except catch as exc:
        sub, i = getattr(exc, "index", None) or (None, None)
        raise (t.subs[sub][i] if sub in t.subs else t).error(
            getattr(exc, "bare", None) or str(exc), getattr(exc, "key", None) or at_key
        ) from None


def array_tables(data: dict, key: str, source: str, lines, keys=None) -> list[Table]:
    """The ``[[key]]`` tables of a parsed file, each a :class:`Table` at its header line.

    Parameters
    ----------
    data, key, source, lines : dict, str, str, dict
        The parsed file, the array's name, the file name for messages and the header
        lines (:func:`header_lines`).
    keys : iterable of str, optional
        Every key each table may hold (see :class:`Table`).
    """
    v = data.get(key, [])
    if isinstance(v, dict):
        raise ModelFileError(f"{source}: '{key}' must be an array of tables: write "
                             f"[[{key}]], not [{key}]")
    if not isinstance(v, list):
        raise ModelFileError(f"{source}: '{key}' must be an array of tables [[{key}]]")
    at = lines.get(key, [])
    return [Table(item, key, i, source, at[i] if i < len(at) else None, keys, lines=lines)
            for i, item in enumerate(v)]


def plain_table(data: dict, key: str, source: str, lines, keys=None) -> Table:
    """The ``[key]`` table of a parsed file (empty if absent) at its header line.

    Parameters
    ----------
    data, key, source, lines, keys : as for :func:`array_tables` (``key``: one table)
    """
    v = data.get(key, {})
    if not isinstance(v, dict):
        raise ModelFileError(f"{source}: '{key}' must be a table [{key}]")
    return Table(v, key, None, source, (lines.get(key) or [None])[0], keys=keys)
