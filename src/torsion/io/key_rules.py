"""Rules between the keys of one table: keys that exclude each other, keys that go
together (used by the schema reader and the readers of special keys)."""

from __future__ import annotations


def one_of(t, keys, message: str = "", at: str | None = None) -> list:
    """The keys of ``keys`` that ``t`` holds: a list of one or none (two: an error at the second).

    Parameters
    ----------
    t, keys : torsion.io.tables.Table, sequence of str
        The table; keys that exclude each other.
    message, at : str, optional
        The error instead of the standard one; the key it is placed at.
    """
    given = [k for k in keys if t.has(k)]
    if len(given) > 1:
        raise t.error(message or f"give one of {', '.join(map(repr, keys))}, not "
                      f"{given[0]!r} and {given[1]!r}", at or given[1])
    return given


def together(t, keys, why: str = "") -> bool:
    """True if ``t`` holds all of ``keys``, False if none; some only is an error.

    Parameters
    ----------
    t, keys : torsion.io.tables.Table, sequence of str
        The table; keys that go together.
    why : str, optional
        Added to the message (`` (a spring in series with a dashpot)``).
    """
    given = [k for k in keys if t.has(k)]
    if given and len(given) < len(keys):
        missing = next(k for k in keys if k not in given)
        raise t.error(f"is needed with {given[0]!r}{why}", missing)
    return bool(given)


def check_rules(t, rules) -> None:
    """Check the declared :class:`~torsion.model.schema.Rule` s of a table.

    Parameters
    ----------
    t, rules : torsion.io.tables.Table, sequence of Rule
        The table; its rules, in order (the first broken one is reported).
    """
    for r in rules:
        if r.kind == "one_of":
            one_of(t, r.keys, r.message, r.at)
        elif r.kind == "exactly_one":
            if not one_of(t, r.keys):
                raise t.error(r.message or "give one of " + ", ".join(map(repr, r.keys)),
                              r.at or r.keys[0])
        elif r.kind == "together":
            together(t, r.keys, r.message)
        elif r.kind not in ("requires", "excludes"):  # pragma: no cover - a declaration error
            raise ValueError(f"unknown rule kind {r.kind!r}")
        elif r.keys[0] in (given := [k for k in r.keys if t.has(k)]):
            other = [k for k in r.keys[1:] if (k in given) == (r.kind == "excludes")]
            if other and r.kind == "requires":
                raise t.error(r.message or f"needs {other[0]!r}", r.at or r.keys[0])
            if other:
                raise t.error(r.message or f"give {r.keys[0]!r} or {other[0]!r}, not both",
                              r.at or other[0])
