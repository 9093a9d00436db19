"""Rules between the keys of one table: keys that exclude each other, keys that go
together (used by the schema reader and the readers of special keys)."""

from __future__ import annotations


def one_of(t, keys) -> list:
    """The keys of ``keys`` that ``t`` holds: at most one, else an error at the second.

    Parameters
    ----------
    t : torsion.io.tables.Table
        The table.
    keys : sequence of str
        Keys that exclude each other.

    Returns
    -------
    list of str
        The one key given, or none.
    """
    given = [k for k in keys if t.has(k)]
    if len(given) > 1:
        raise t.error(f"give one of {', '.join(map(repr, keys))}, not {given[0]!r} and "
                      f"{given[1]!r}", given[1])
    return given


def together(t, keys, why: str = "") -> bool:
    """True if ``t`` holds all of ``keys``, False if none; some only is an error.

    Parameters
    ----------
    t : torsion.io.tables.Table
        The table.
    keys : sequence of str
        Keys that go together.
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
    t : torsion.io.tables.Table
        The table.
    rules : sequence of Rule
        Its rules, in order (the first broken one is reported).
    """
    for r in rules:
        given = [k for k in r.keys if t.has(k)]
        if r.kind == "one_of":
            if len(given) > 1:
                raise t.error(r.message or f"give one of {', '.join(map(repr, r.keys))}, "
                              f"not {given[0]!r} and {given[1]!r}", r.at or given[1])
        elif r.kind == "exactly_one":
            if len(given) > 1:
                raise t.error(f"give one of {', '.join(map(repr, r.keys))}, not "
                              f"{given[0]!r} and {given[1]!r}", given[1])
            if not given:
                raise t.error(r.message or "give one of " + ", ".join(map(repr, r.keys)),
                              r.at or r.keys[0])
        elif r.kind == "together":
            together(t, r.keys, r.message)
        elif r.kind == "requires":
            if r.keys[0] in given:
                missing = [k for k in r.keys[1:] if k not in given]
                if missing:
                    raise t.error(r.message or f"needs {missing[0]!r}", r.at or r.keys[0])
        elif r.kind == "excludes":
            if r.keys[0] in given and len(given) > 1:
                other = next(k for k in given if k != r.keys[0])
                raise t.error(r.message or f"give {r.keys[0]!r} or {other!r}, not both",
                              r.at or other)
        else:  # pragma: no cover - a declaration error
            raise ValueError(f"unknown rule kind {r.kind!r}")
