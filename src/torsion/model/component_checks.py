"""Field checks shared by the component dataclasses (located ModelErrors by model-file key)."""

from __future__ import annotations

import math

from ..errors import ModelError

# ====================================================== components as model objects
# Each component below is what one component table of a model file says
# (docs/model-format.md, "Geometry and components"), in SI.  ``parts()`` yields the
# stations and springs it stands for (a :class:`torsion.model.topology.Expansion`);
# a Train given the component in ``components=`` expands it, keeps it, and a saved
# file writes the component back as its table.

def _bad(message: str, key: str | None = None) -> ModelError:
    """A ModelError about one field (``key``: the model-file key), for located messages."""
    exc = ModelError(message)
    exc.key = key
    return exc


def _name(value, what: str) -> None:
    if not isinstance(value, str) or not value.strip():
        raise _bad(f"{what}: 'name' must be a non-empty string, got {value!r}", "name")


def _number(value, key: str, *, positive: bool = False, optional: bool = False) -> None:
    if value is None and optional:
        return
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
            value):
        raise _bad(f"expected a finite number, got {value!r}", key)
    if positive and not value > 0:
        raise _bad(f"must be positive, got {value:g} (in SI)", key)
    if value < 0:
        raise _bad(f"must not be negative, got {value:g} (in SI)", key)


def _per_throw(value, key: str, n: int, optional: bool = False):
    """A value or one value per throw, as a float or a tuple of floats."""
    if value is None and optional:
        return None
    if isinstance(value, list | tuple):
        if len(value) != n:
            raise _bad(f"expected one value per throw ({n}), got {len(value)}", key)
        for v in value:
            _number(v, key)
        return tuple(float(v) for v in value)
    _number(value, key)
    return float(value)


def _each(value, n: int) -> list:
    return list(value) if isinstance(value, tuple) else [value] * n


def _pre(source: str | None) -> str:
    return (source + "; ") if source else ""
