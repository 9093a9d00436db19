"""Readers of the list kinds of :mod:`torsion.io.schema` (names, numbers, torques, Hz) and
of the pressure cards and coefficients of the engine and compressor tables."""

from __future__ import annotations

import math
import re
from pathlib import Path

from ..errors import ModelError, ModelFileError
from ..units import short, si_text, to_si
from .key_rules import one_of
from .tables import Table, call

_PLAIN_HZ = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([kM]?)Hz\s*")
_PREFIX = {"": 1.0, "k": 1e3, "M": 1e6}


def _hz_text(f: float) -> str:
    return f"{float(f)!r} Hz"


def _hz(t: Table, key: str) -> float:
    """A frequency in Hz, with its unit (a bare number is refused); "50 Hz" read exactly."""
    v = t.raw(key)
    if isinstance(v, int | float) and not isinstance(v, bool):
        raise t.error(f"write the unit, e.g. \"{v:g} Hz\" or \"{v / 1e3:g} kHz\": a bare "
                      "number would be read as rad/s", key)
    f = t.quantity(key, "frequency", positive=True) / (2 * math.pi)
    m = _PLAIN_HZ.fullmatch(v) if isinstance(v, str) else None
    return float(m.group(1)) * _PREFIX[m.group(2)] if m else f


def _strings(t: Table, key: str) -> list[str]:
    v = t.raw(key)
    v = [v] if isinstance(v, str) else v
    if not isinstance(v, list) or not v or not all(isinstance(x, str) and x.strip()
                                                   for x in v):
        raise t.error(f"expected a list of names, got {short(v)}", key)
    return v


def _numbers(t: Table, key: str, *, integer=False, positive=False, maximum=None,
             most=None) -> list:
    v = t.raw(key)
    if not isinstance(v, list) or not v:
        raise t.error(f"expected a non-empty list of numbers, got {short(v)}", key)
    if most is not None and len(v) > most:
        raise t.error(f"{len(v)} values: at most {most}", key)
    for x in v:
        if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
            raise t.error(f"expected numbers, got {short(x)}", key)
        bad = ("whole numbers" if integer and not float(x).is_integer() else
               "positive numbers" if positive and not x > 0 else
               f"numbers at most {maximum:g}" if maximum is not None and x > maximum else "")
        if bad:
            raise t.error(f"expected {bad}, got {short(x)}", key)
    return [int(x) if integer else float(x) for x in v]


def read_csv_card(path: Path, units=("deg", "bar"), where: str = "card") -> tuple:
    """A two-column CSV pressure card (crank angle, pressure) as ``(angles, pressures)``,
    tuples in radians and pascals; ``#`` lines and a first non-numeric (header) line skipped.

    Parameters
    ----------
    path, units, where : pathlib.Path, tuple of str, str
        The CSV file; the units of its two columns; the location for messages.
    """
    import csv

    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{where}: cannot read the card {str(path)!r} ({exc})") from None
    scale = to_si(f"1 {units[0]}", "angle", where), to_si(f"1 {units[1]}", "pressure", where)
    rows = []
    for n, row in enumerate(csv.reader(text.splitlines()), start=1):
        if not "".join(row).strip() or row[0].lstrip().startswith("#"):
            continue
        try:
            vals = [float(x) for x in row if x.strip()]
        except ValueError:
            if not rows:
                continue  # header
            raise ModelFileError(f"{path}:{n}: expected two numbers, got {short(row)}") from None
        if len(vals) != 2 or not all(math.isfinite(x) for x in vals):
            raise ModelFileError(f"{path}:{n}: expected two finite numbers (angle, "
                                 f"pressure), got {short(row)}")
        rows.append((vals[0] * scale[0], vals[1] * scale[1]))
    if len(rows) < 4:
        raise ModelFileError(f"{path}: a pressure card needs at least 4 rows of angle, "
                             "pressure")
    return tuple(zip(*rows, strict=True))


def _card(t: Table, base: Path, period: float, prefix: str = "card"):
    """A PressureCard from ``card`` (CSV file) or ``card_angle``/``card_pressure``, or None."""
    from ..excitation.pressure import PressureCard

    given, units = one_of(t, (prefix, f"{prefix}_angle")), t.raw(f"{prefix}_units", None)
    if given == [prefix]:
        f = t.string(prefix)
        if units is not None and (not isinstance(units, list) or len(units) != 2
                                  or not all(isinstance(u, str) for u in units)):
            raise t.error("expected two unit names, e.g. [\"deg\", \"bar\"]",
                          f"{prefix}_units")
        ang, pre = read_csv_card(base / f, tuple(units or ("deg", "bar")), t.where(prefix))
    elif units is not None:
        raise t.error("only for a CSV card; give units in the values", f"{prefix}_units")
    elif given:
        ang = tuple(t.quantity_list(f"{prefix}_angle", "angle"))
        pre = tuple(t.quantity_list(f"{prefix}_pressure", "pressure", length=len(ang)))
    return call(t, PressureCard, ang, pre, period, at_key=given[0]) if given else None


def _coef(x, rel: bool, where: str, kind: str = "pressure") -> float:
    """A quantity of ``kind`` at ``where`` (with ``rel``: a plain fraction)."""
    if not rel:
        try:
            return to_si(x, kind, where)
        except ModelError as exc:
            raise ModelFileError(str(exc)) from None
    if isinstance(x, bool) or not isinstance(x, int | float):
        raise ModelFileError(f"{where}: relative coefficients are plain fractions, "
                             f"got {short(x)}")
    return float(x)


def _amplitudes(t: Table, key: str, rated: float | None) -> list[float]:
    """A list of torques (with units) or, with ``rated_torque``, plain fractions."""
    v = t.raw(key)
    if not isinstance(v, list) or not v:
        raise t.error(f"expected a non-empty list, got {short(v)}", key)
    out = []
    for k, x in enumerate(v):
        if isinstance(x, bool):
            raise t.error(f"expected a torque or a fraction, got {short(x)}", key)
        if isinstance(x, int | float) and rated is None:
            raise t.error("plain numbers are fractions of 'rated_torque', which is "
                          "not given; write torques with units (\"120 N*m\") or add "
                          "'rated_torque'", key)
        out.append(float(x) * rated if isinstance(x, int | float)
                   else _coef(x, False, f"{t.where(key)}[{k}]", "torque"))
        if not math.isfinite(out[-1]) or out[-1] < 0:
            raise t.error(f"entry {k + 1} must be >= 0", key)
    return out


def _write_card(card, prefix: str = "card") -> dict:
    return {f"{prefix}_angle": [si_text(x, "angle") for x in card.angle],
            f"{prefix}_pressure": [si_text(x, "pressure") for x in card.pressure]}
