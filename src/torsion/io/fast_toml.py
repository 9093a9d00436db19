"""A fast reader for the plain TOML that large model files are written in: table headers
and ``key = number`` / ``key = "string"`` lines.  Any other line (arrays, inline tables,
dotted or quoted keys, escapes, dates, ``inf``, hex, a redefined table or key) gives None,
and :mod:`tomllib` reads the text; on the subset the result is :func:`tomllib.loads`'s."""

from __future__ import annotations

import re

_KEY = r"[A-Za-z0-9_\-]+"
_LINE = re.compile(
    r"[ \t]*(?:"
    r"\[\[[ \t]*(?P<array>" + _KEY + r")[ \t]*\]\]"
    r"|\[[ \t]*(?P<table>" + _KEY + r")[ \t]*\]"
    r"|(?P<key>" + _KEY + r")[ \t]*=[ \t]*(?:"
    r"\"(?P<str>[^\"\\\x00-\x08\x0a-\x1f\x7f]*)\""
    r"|(?P<num>-?(?:0|[1-9][0-9]*)(?P<frac>(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?))"
    r"|(?P<bool>true|false))"
    r")?[ \t]*(?:#[^\x00-\x08\x0a-\x1f\x7f]*)?\r?")
_BARE_KEY = re.compile(_KEY)
_NUMBER = re.compile(r"-?(?:0|[1-9][0-9]*)((?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)")
_BAD_CHARS = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]|\r(?!\n)")


def parse(text: str) -> tuple[dict, dict[str, list[int]]] | None:
    """``(document, header lines)`` of ``text`` as :func:`tomllib.loads` and
    :func:`torsion.io.tables.header_lines` give them, or None if a line is outside the subset.

    Parameters
    ----------
    text : str
        TOML text.
    """
    if _BAD_CHARS.search(text):
        return None
    doc: dict = {}
    lines: dict[str, list[int]] = {}
    current = doc
    arrays: set[str] = set()
    match, bare, number = _LINE.fullmatch, _BARE_KEY.fullmatch, _NUMBER.fullmatch
    known: set[str] = set()     # keys seen bare already
    for n, line in enumerate(text.split("\n"), 1):
        if not line:
            continue
        key, eq, v = line.partition(" = ")  # the quick case: key = "text" or key = number
        if eq and "#" not in line and (key in known or bare(key) and not known.add(key)):
            if key in current:
                return None
            if v[:1] == '"':
                s = v[1:-1]
                if v[-1] == '"' and s and '"' not in s and "\\" not in s:
                    current[key] = s
                    continue
            else:
                m = number(v)
                if m is not None:
                    current[key] = float(v) if m.group(1) else int(v)
                    continue
        m = match(line)
        if m is None:
            return None
        array, table, key, s, num, frac, flag = m.groups()
        if key is not None:
            if key in current:
                return None
            current[key] = (s if s is not None else flag == "true" if flag is not None
                            else float(num) if frac else int(num))
        elif array is not None:
            if array in doc and array not in arrays:
                return None
            arrays.add(array)
            current = {}
            doc.setdefault(array, []).append(current)
            lines.setdefault(array, []).append(n)
        elif table is not None:
            if table in doc:
                return None
            current = doc[table] = {}
            lines.setdefault(table, []).append(n)
    return doc, lines
