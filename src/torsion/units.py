"""Quantities with units at the edges of torsion (model files, CLI options, display).

Inside torsion every number is a float in SI (kg, m, s, rad, N).  This module turns
what a user writes -- ``"1000 lb*in^2"``, ``"1500 rpm"``, ``2e7`` -- into those
floats, checking the dimension, and back into display units.

pint (https://pint.readthedocs.io) is used because its unit syntax is what engineers
already type ("in*lbf/rad", "psi", "rpm") and its registry is well kept.  One trap of
pint is handled here: pint treats the radian as dimensionless, so ``"50 Hz"`` would
silently convert to ``50 rad/s``.  For angular speeds and frequencies a unit made of
cycles (Hz, 1/s, rpm, rev/s) is converted with the factor 2*pi it needs; see
:func:`to_si`.
"""

from __future__ import annotations

import math
from functools import lru_cache

from .errors import UnitError

#: The SI unit each kind of quantity is stored in, with a one-line description.
KINDS: dict[str, tuple[str, str]] = {
    "inertia": ("kg*m^2", "a mass moment of inertia"),
    "stiffness": ("N*m/rad", "a torsional stiffness"),
    "damping": ("N*m*s/rad", "a torsional damping coefficient"),
    "linear_stiffness": ("N/m", "a linear (mesh) stiffness"),
    "linear_damping": ("N*s/m", "a linear (mesh) damping coefficient"),
    "speed": ("rad/s", "an angular speed"),
    "frequency": ("rad/s", "a frequency"),
    "angle": ("rad", "an angle"),
    "torque": ("N*m", "a torque"),
    "length": ("m", "a length"),
    "area": ("m^2", "an area"),
    "mass": ("kg", "a mass"),
    "pressure": ("Pa", "a pressure or stress"),
    "density": ("kg/m^3", "a density"),
    "power": ("W", "a power"),
    "time": ("s", "a time"),
    "temperature_rise": ("K", "a temperature difference"),
    "damping_per_volume": ("N*m*s/rad/m^3", "a damping per volume"),
    "rate": ("1/s", "a rate"),
    "dimensionless": ("", "a plain number"),
}

# Kinds that are angular rates: a cycle-based unit needs the factor 2*pi.
_RATE_KINDS = {"speed", "frequency"}

#: Power of the radian in the SI unit of each kind (absent: 0).  pint treats the radian
#: as dimensionless, so ``"8 N*m"`` would convert to N*m/rad without complaint; the
#: power of ``radian`` in the base units is checked against this instead.  A rate
#: kind also takes a cycle unit (power 0: ``Hz``, ``1/s``).
ANGLE_POWER: dict[str, int] = {"stiffness": -1, "damping": -1, "speed": 1,
                               "frequency": 1, "angle": 1, "damping_per_volume": -1}

#: The magnitudes torsion accepts for each kind, in SI: ``(smallest, largest)`` of
#: ``abs(value)`` for a value other than zero (``None``: no lower bound).  Far beyond
#: any machine (a 10 km shaft, 1e16 N*m/rad) yet far from the floating-point limits,
#: so that the assembled matrices and the results stay finite: a stiffness of 1e308
#: or an inertia of 1e-300 is refused here rather than overflowing later.
LIMITS: dict[str, tuple[float | None, float]] = {
    "inertia": (1e-12, 1e12),
    "stiffness": (1e-9, 1e16),
    "damping": (None, 1e14),
    "linear_stiffness": (1e-6, 1e16),
    "linear_damping": (None, 1e14),
    "speed": (1e-9, 1e7),
    "frequency": (1e-9, 1e8),
    "angle": (None, 1e6),
    "torque": (None, 1e13),
    "length": (1e-6, 1e4),
    "area": (1e-12, 1e8),
    "mass": (1e-9, 1e9),
    "pressure": (None, 1e13),
    "density": (1e-3, 1e6),
    "power": (None, 1e13),
    "time": (None, 1e9),
    "temperature_rise": (None, 1e4),
    "damping_per_volume": (None, 1e20),
    "rate": (None, 1e9),
    "dimensionless": (None, 1e12),
}

#: Longest quantity string read (characters).  pint's parser takes time quadratic in
#: the length of an unknown unit name, and no real quantity comes near this.
MAX_QUANTITY_LENGTH = 200


def short(value, limit: int = 60) -> str:
    """``repr(value)`` cut to at most ``limit`` characters, for error messages.

    Parameters
    ----------
    value : object
        What to show.
    limit : int, optional
        Longest result; a longer repr ends in ``...``.

    Returns
    -------
    str

    Examples
    --------
    >>> short("x" * 100, 12)
    "'xxxxxxxx..."
    >>> short([1, 2])
    '[1, 2]'
    """
    text = repr(value)
    return text if len(text) <= limit else text[:max(limit - 3, 1)] + "..."


def si_text(value: float, kind: str) -> str:
    """A float in SI as a quantity string that reads back exactly, e.g. ``'314.0 rad/s'``.

    Parameters
    ----------
    value : float
        The value in the SI unit of ``kind``.
    kind : str
        A key of :data:`KINDS`.

    Returns
    -------
    str
        For writing model files where a bare number is refused (speeds, frequencies).

    Examples
    --------
    >>> si_text(314.0, "speed")
    '314.0 rad/s'
    """
    return f"{float(value)!r} {KINDS[kind][0]}".strip()


def _angle_power(unit) -> int:
    """Power of the radian in ``unit``'s base units (``rpm`` 1, ``N*m/rad`` -1)."""
    ureg = registry()
    base = ureg.Quantity(1.0, unit).to_base_units().units
    return int(round(base._units.get("radian", 0)))


def _has_angle(unit) -> bool:
    """True if ``unit`` contains an angle (rad, deg, rev, rpm, rps ...).

    pint keeps the radian as a (dimensionless) base unit, so an angle in any spelling
    -- ``rpm``, ``rps``, ``rev/min``, ``deg/s`` -- shows up as ``radian`` in the base
    units, whereas a cycle unit (``Hz``, ``1/s``, ``kHz``) has none.
    """
    ureg = registry()
    base = ureg.Quantity(1.0, unit).to_base_units().units
    return "radian" in base._units


@lru_cache(maxsize=1)
def registry():
    """Return the shared pint unit registry (created on first use)."""
    import pint

    try:  # pint's on-disk cache of its parsed definitions: ~10x faster start-up
        ureg = pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # no writable cache directory (or an old pint): parse them
        ureg = pint.UnitRegistry()
    ureg.define("rev = revolution")
    return ureg


def _describe(kind: str) -> str:
    unit, text = KINDS[kind]
    return f"{text} ({unit})" if unit else text


#: Quantity strings already parsed: ``(text, kind) -> (SI value, unitless)``.  A large
#: model file repeats the same few strings ("4.5e6 N*m/rad"); pint parses each once.
_PARSED: dict[tuple[str, str], tuple[float, bool]] = {}
_PARSED_MAX = 10_000


def to_si(value, kind: str, where: str = "value", *, bare: bool = True) -> float:
    """Convert a number or a quantity string to a float in SI.

    Parameters
    ----------
    value : float, int or str
        A bare number (taken to be in SI already) or a string such as
        ``"1000 lb*in^2"`` in pint's syntax.
    kind : str
        One of the keys of :data:`KINDS`, e.g. ``"inertia"``; fixes the expected
        dimension and the SI unit of the result.
    where : str, optional
        Where the value came from, for the error message.
    bare : bool, optional
        Accept a number without a unit (taken to be SI).  With ``bare=False`` a number
        other than 0 is refused with a hint to write the unit (the model-file readers
        do this for speeds and frequencies, where a bare number is a trap).

    Returns
    -------
    float
        The value in the SI unit of ``kind``.

    Raises
    ------
    UnitError
        If the value cannot be parsed, has the wrong dimension (including the power of
        the radian: ``"8 N*m"`` is not a stiffness), is longer than
        :data:`MAX_QUANTITY_LENGTH` characters, is not finite, or is outside the
        magnitudes of :data:`LIMITS`.

    Notes
    -----
    For ``kind`` ``"speed"`` or ``"frequency"`` a unit without an angle (``Hz``,
    ``1/s``) counts cycles: ``"50 Hz"`` gives ``2*pi*50 rad/s``, ``"3000 rpm"`` gives
    ``314.16 rad/s``.  A bare number is rad/s (when ``bare`` is true).

    Examples
    --------
    >>> to_si("1500 rpm", "speed")
    157.07963267948966
    >>> to_si("50 Hz", "frequency")
    314.1592653589793
    >>> to_si("8 N*m", "stiffness")
    Traceback (most recent call last):
    ...
    torsion.errors.UnitError: value: expected a torsional stiffness (N*m/rad), got '8 N*m' \
which has no angle in it (write e.g. '8 N*m/rad')
    """
    if kind not in KINDS:
        raise ValueError(f"unknown quantity kind {kind!r}")
    if isinstance(value, bool):
        raise UnitError(f"{where}: expected {_describe(kind)}, got the boolean {value!r}")
    if isinstance(value, int | float):
        x = float(value)
        unitless = True
    elif isinstance(value, str):
        hit = _PARSED.get((value, kind))
        if hit is None:
            hit = _parse_string(value, kind, where)
            if len(_PARSED) < _PARSED_MAX:
                _PARSED[(value, kind)] = hit
        x, unitless = hit
    else:
        raise UnitError(
            f"{where}: expected {_describe(kind)} as a number or a string with units, "
            f"got {type(value).__name__} {short(value)}"
        )
    if not math.isfinite(x):
        raise UnitError(f"{where}: expected a finite value for {_describe(kind)}, "
                        f"got {short(value)}")
    if unitless and not bare and x != 0:
        raise UnitError(f"{where}: {short(value)} has no unit: {_unit_hint(kind, x)}")
    check_magnitude(x, kind, where, value)
    return x


def check_magnitude(x: float, kind: str, where: str = "value", given=None) -> None:
    """Refuse a value outside :data:`LIMITS` for its kind (zero passes).

    Parameters
    ----------
    x : float
        The value in SI.
    kind : str
        A key of :data:`KINDS`.
    where : str, optional
        Where the value came from, for the message.
    given : object, optional
        What the user wrote (shown in the message), default ``x``.

    Raises
    ------
    UnitError
        If ``abs(x)`` is outside the accepted range.
    """
    lo, hi = LIMITS[kind]
    a = abs(x)
    if a == 0 or ((lo is None or a >= lo) and a <= hi):
        return
    unit = KINDS[kind][0]
    span = f"{lo:g} to {hi:g}" if lo is not None else f"at most {hi:g}"
    shown = f"{x:.6g}" if given is None else short(given)
    raise UnitError(f"{where}: {shown} is outside the range accepted for "
                    f"{_describe(kind).split(' (')[0]} ({span} {unit}".rstrip()
                    + " in magnitude)")


def _unit_hint(kind: str, x: float) -> str:
    """The hint for a number given without a unit where one is required."""
    if kind == "speed":
        return f"write e.g. '{x:g} rpm' (or '{x:g} rad/s')"
    if kind == "frequency":
        return f"write e.g. '{x:g} Hz' (or '{x:g} rad/s', '{x:g} rpm')"
    unit = KINDS[kind][0]
    return f"write e.g. '{x:g} {unit}'"


@lru_cache(maxsize=4096)
def _parse_quantity(text: str):
    """pint's reading of a quantity string (cached: model files repeat their units)."""
    return registry().Quantity(text)


def _parse_string(text: str, kind: str, where: str) -> tuple[float, bool]:
    """A quantity string in the SI unit of ``kind``, and whether it had no unit."""
    import pint

    ureg = registry()
    unit, _ = KINDS[kind]
    text = text.strip()
    if len(text) > MAX_QUANTITY_LENGTH:
        raise UnitError(f"{where}: a quantity string of {len(text)} characters "
                        f"({short(text, 30)}); at most {MAX_QUANTITY_LENGTH} are read")
    try:
        q = _parse_quantity(text)
    except Exception as exc:  # pint's parser raises many types on garbage
        reason = f" ({str(exc)[:80]})" if str(exc) else ""
        raise UnitError(f"{where}: cannot read {short(text)} as {_describe(kind)}"
                        + reason) from None
    if not isinstance(q, pint.Quantity) or q.unitless:  # a bare number inside a string
        try:
            x = float(q.to("dimensionless").magnitude if isinstance(q, pint.Quantity)
                      else q)
        except (TypeError, ValueError, OverflowError):
            raise UnitError(f"{where}: cannot read {short(text)} as "
                            f"{_describe(kind)}") from None
        return x, True
    try:
        target = ureg.Unit(unit) if unit else ureg.dimensionless
        x = float(q.to(target).magnitude)
        power = _angle_power(q.units)
    except pint.errors.DimensionalityError:
        raise UnitError(
            f"{where}: expected {_describe(kind)}, got {short(text)} "
            f"which is {q.dimensionality}"
        ) from None
    except (TypeError, ValueError, OverflowError, ArithmeticError) as exc:
        raise UnitError(f"{where}: cannot read {short(text)} as {_describe(kind)} "
                        f"({short(str(exc), 80)})") from None
    want = ANGLE_POWER.get(kind, 0)
    cycles = kind in _RATE_KINDS and power == 0
    if power != want and not cycles:
        raise UnitError(f"{where}: expected {_describe(kind)}, got {short(text)} "
                        + _angle_hint(text, power, want))
    if cycles:
        x *= 2.0 * math.pi
    return x, False


def _angle_hint(text: str, power: int, want: int) -> str:
    """Why the radian's power is wrong, with the spelling that is right."""
    if want == -1 and power == 0:
        return f"which has no angle in it (write e.g. '{text}/rad')"
    if want == 0 and power == -1 and text.endswith("/rad"):
        return f"which is per radian (write e.g. '{text[:-4]}')"
    if want == 0:
        return f"which has an angle (radian^{power}) in it"
    return f"whose angle is radian^{power}, not radian^{want}"


def from_si(value: float, unit: str, kind: str | None = None) -> float:
    """Convert an SI float to a display unit.

    Parameters
    ----------
    value : float
        The value in SI.
    unit : str
        The display unit, e.g. ``"rpm"``, ``"Hz"``, ``"deg"``, ``"lbf*in"``.
    kind : str, optional
        A key of :data:`KINDS`.  For ``"speed"``/``"frequency"`` a cycle unit
        (``Hz``) divides by 2*pi.

    Returns
    -------
    float
        The value in ``unit``.
    """
    ureg = registry()
    if kind in _RATE_KINDS:
        q = ureg.Quantity(value, "rad/s")
        target = ureg.Unit(unit)
        if not _has_angle(target):
            return float(q.to(target).magnitude) / (2.0 * math.pi)
        return float(q.to(target).magnitude)
    si = KINDS[kind][0] if kind else None
    q = ureg.Quantity(value, si) if si else ureg.Quantity(value)
    return float(q.to(unit).magnitude)


RPM = 2.0 * math.pi / 60.0
"""One revolution per minute in rad/s."""
