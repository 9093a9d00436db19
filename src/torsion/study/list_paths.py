"""Items of list-valued keys addressed by path: ``NAME.KEY[i]`` and ``NAME.KEY[i].SUBKEY``.

Used by :mod:`torsion.study.paths`.  ``i`` counts from 0 (the first item is ``[0]``, as
in Python and in the TOML arrays' order).

* ``NAME.KEY[i]``: one item of a list of numbers, e.g. ``CRANK.throw_inertia[2]`` (the
  third throw's inertia).  A per-throw key the file gives as one value for every throw
  is spread over the throws first, so only throw ``i`` changes.
* ``NAME.KEY[i].SUBKEY``: one key of one table of a list of tables, e.g.
  ``S.sections[1].diameter`` (a ``[[shaft]]``'s second section), ``BB.rings[0].stiffness``
  (a ``[[broadband_damper]]`` ring), ``DMF.stages[1].angle`` (a ``[[dmf]]`` stage),
  ``CRANK.throw_geometry[0].mass``, ``FLY.geometry[0].diameter`` (an ``[[inertia]]``'s
  bodies).  Setting a uniform section's ``diameter`` (``inner_diameter``) sets its
  ``end_diameter`` (``end_inner_diameter``) too, as the file's default does; a tapered
  section keeps its other end.  The shaft's stress section (its own ``diameter``) is
  not changed.

The unit kinds of the sub-keys are :data:`ITEM_KEYS`.
"""

from __future__ import annotations

import dataclasses
import re

from ..errors import ModelError, did_you_mean

_BODY = {"diameter": "length", "inner_diameter": "length", "length": "length",
         "width": "length", "height": "length", "thickness": "length",
         "offset": "length", "mass": "mass", "density": "density"}
_PIECE = {"length": "length", "diameter": "length", "inner_diameter": "length",
          "end_diameter": "length", "end_inner_diameter": "length"}

#: ``(table, key) -> (attribute, {subkey: unit kind})`` of the lists of tables; a
#: ``[[dmf]]`` stage is a pair (its subkeys are positions 0 and 1).
ITEM_KEYS = {
    ("shaft_geometry", "sections"): ("sections", _PIECE),
    ("broadband_damper", "rings"): ("rings", {"inertia": "inertia",
                                              "stiffness": "stiffness",
                                              "damping": "damping"}),
    ("dmf", "stages"): ("stages", {"stiffness": "stiffness", "angle": "angle"}),
    ("crank", "throw_geometry"): ("throw_geometry", _BODY),
    ("inertia", "geometry"): ("bodies", _BODY),
}
_PAIR = {"stiffness": 0, "angle": 1}
# a section's end diameters follow its diameters where they were equal (the file's
# default: `end_diameter` is `diameter`), so a uniform section stays uniform
_ENDS = {"diameter": "end_diameter", "inner_diameter": "end_inner_diameter"}

_INDEXED = re.compile(r"(?P<name>.+)\.(?P<key>[A-Za-z_]\w*)\[(?P<index>[^\]]*)\]"
                      r"(?:\.(?P<sub>[A-Za-z_]\w*))?")


def split(path: str):
    """``(name, key, index text, subkey)`` of an indexed path, else None.

    Parameters
    ----------
    path : str

    Returns
    -------
    tuple or None
        ``subkey`` is None for ``NAME.KEY[i]``.
    """
    m = _INDEXED.fullmatch(path)
    if m is None:
        return None
    return m["name"], m["key"], m["index"], m["sub"]


def index_of(path: str, text: str, key: str, n: int) -> int:
    """The item number ``text`` of a list of ``n`` items (0-based), checked.

    Parameters
    ----------
    path : str
        The whole path (for the message).
    text : str
        What is between the brackets.
    key : str
        The list's key.
    n : int
        Its length.

    Returns
    -------
    int

    Raises
    ------
    ModelError
        For a number that is not a whole number from 0 to ``n - 1``.
    """
    t = text.strip()
    span = f"indices 0 to {n - 1}" if n > 1 else "index 0"
    if not re.fullmatch(r"\d+", t):
        raise ModelError(f"parameter {path!r}: the index of {key!r} must be a whole "
                         f"number >= 0 (0 is the first item), got [{text}]; {key!r} has "
                         f"{n} item(s): {span}")
    i = int(t)
    if i >= n:
        raise ModelError(f"parameter {path!r}: index {i} is out of range: {key!r} has "
                         f"{n} item(s), {span} (0 is the first)")
    return i


def number_item(path, key, value, n_throws=None):
    """Getter and setter of item ``[i]`` of a list of numbers.

    Parameters
    ----------
    path : str
    key : str
    value : tuple or float
        The key's value; a float with ``n_throws`` is one value for every throw.
    n_throws : int, optional

    Returns
    -------
    (getter, setter)
        ``getter(whole) -> float``, ``setter(whole, item) -> new whole``.
    """
    _, _, text, sub = split(path)
    if sub is not None:
        raise ModelError(f"parameter {path!r}: the items of {key!r} are numbers, not "
                         f"tables: address one as '{path.rsplit('.', 1)[0]}'")
    if not isinstance(value, tuple):
        if n_throws is None:
            raise ModelError(f"parameter {path!r}: {key!r} is one number, not a list: "
                             f"address it as '{path.rsplit('[', 1)[0]}'")
        value = (value,) * n_throws
    i = index_of(path, text, key, len(value))

    def spread(whole):
        return whole if isinstance(whole, tuple) else (whole,) * len(value)

    def get(whole):
        return float(spread(whole)[i])

    def put(whole, item):
        w = list(spread(whole))
        w[i] = float(item)
        return tuple(w)

    return get, put


def table_item(path, table, key, items):
    """Unit kind, getter and setter of ``KEY[i].SUBKEY`` of a list of tables.

    Parameters
    ----------
    path : str
    table : str
        The schema table of the part (``"shaft_geometry"`` ...).
    key : str
        The list's key as written in the file.
    items : tuple
        The list's value on the part.

    Returns
    -------
    (kind, getter, setter)
    """
    attr, subs = ITEM_KEYS[(table, key)]
    _, _, text, sub = split(path)
    i = index_of(path, text, key, len(items))
    if sub is None:
        raise ModelError(f"parameter {path!r}: the items of {key!r} are tables: add one "
                         f"of their keys, e.g. '{path}.{next(iter(subs))}'; keys: "
                         f"{', '.join(subs)}")
    if sub not in subs:
        raise ModelError(f"parameter {path!r}: an item of {key!r} has no numeric key "
                         f"{sub!r}{did_you_mean(sub, subs)}; keys: {', '.join(subs)}")
    pair = table == "dmf"

    def get(whole):
        it = whole[i]
        v = it[_PAIR[sub]] if pair else getattr(it, sub)
        if v is None:
            raise ModelError(f"parameter {path!r}: item {i} of {key!r} has no {sub!r}")
        return float(v)

    def put(whole, value):
        w = list(whole)
        if pair:
            it = list(w[i])
            it[_PAIR[sub]] = float(value)
            w[i] = tuple(it)
        else:
            kw = {sub: float(value)}
            end = _ENDS.get(sub) if table == "shaft_geometry" else None
            if end is not None and getattr(w[i], end) == getattr(w[i], sub):
                kw[end] = float(value)   # a uniform section stays uniform
            w[i] = dataclasses.replace(w[i], **kw)
        return tuple(w)

    get(items)   # a body without that key (a point mass's diameter) is refused now
    return subs[sub], get, put


def list_keys(table: str) -> dict:
    """``key -> attribute`` of the lists of tables of ``table``.

    Parameters
    ----------
    table : str
        A schema table name.

    Returns
    -------
    dict
    """
    return {k: a for (t, k), (a, _) in ITEM_KEYS.items() if t == table}
