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
