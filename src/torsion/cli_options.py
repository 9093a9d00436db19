"""Option strings of the command line (rpm, percent, order lists) and the campbell text.

The parsing of ``--sweep``/``--range``/``--margin``/``--orders`` and the text table of
``torsion campbell``: command-line concerns, kept next to :mod:`torsion.cli` (which
stays a thin layer) and out of the core, whose functions take typed values (an
:class:`~torsion.excitation.Operating`, speeds in rad/s).
"""

from __future__ import annotations

import math

from .errors import ModelError
from .excitation.operating import DEFAULT_MARGIN, Operating
from .units import RPM, check_magnitude


def _rpm_pair(text: str, option: str, allow_single: bool) -> tuple[float, float]:
    parts = text.split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ModelError(f"option {option}: expected LO:HI in rpm, got {text!r}") from None
    if len(vals) == 1 and allow_single:
        vals = vals * 2
    if len(vals) != 2 or not all(math.isfinite(v) for v in vals):
        raise ModelError(f"option {option}: expected LO:HI in rpm, got {text[:60]!r}")
    for v in vals:
        check_magnitude(v * RPM, "speed", f"option {option}", f"{v:g} rpm")
    return vals[0], vals[1]


def operating_from_options(operating, sweep=None, range_=None, margin=None, orders=None):
    """Merge ``--sweep/--range/--margin/--orders`` (rpm, percent) into an Operating.

    Parameters
    ----------
    operating : Operating or None
        The model file's ``[operating]``.
    sweep, range_ : str, optional
        ``"LO:HI"`` in rpm (``range_`` may be one speed).
    margin : str, optional
        Percent.
    orders : str, optional
        Comma-separated orders.

    Returns
    -------
    Operating or None
        None when neither the file nor the options give a sweep.

    Raises
    ------
    ModelError
        For a malformed option value.
    """
    if sweep is not None:
        lo, hi = _rpm_pair(sweep, "--sweep", False)
        if not 0 <= lo < hi:
            raise ModelError(f"option --sweep: expected 0 <= LO < HI (rpm), got {sweep!r}")
        sw = (lo * RPM, hi * RPM)
    elif operating is not None:
        sw = operating.sweep
    else:
        if any(v is not None for v in (range_, margin, orders)):
            raise ModelError("no speeds to analyse: the model has no [operating] sweep; "
                             "give --sweep LO:HI (rpm)")
        return None
    rng = operating.range if operating is not None else None
    if range_ is not None:
        a, b = _rpm_pair(range_, "--range", True)
        if not 0 < a <= b:
            raise ModelError(f"option --range: expected 0 < LO <= HI (rpm), got {range_!r}")
        rng = (a * RPM, b * RPM)
    mg = operating.margin if operating is not None else DEFAULT_MARGIN
    if margin is not None:
        try:
            mg = float(margin)
        except ValueError:
            raise ModelError(f"option --margin: expected a percentage, got "
                             f"{margin!r}") from None
        if not math.isfinite(mg) or mg < 0:
            raise ModelError(f"option --margin: expected a percentage >= 0, got {margin!r}")
    ords = operating.orders if operating is not None else None
    if orders is not None:
        try:
            ords = tuple(float(x) for x in orders.split(",") if x.strip())
        except ValueError:
            raise ModelError(f"option --orders: expected numbers like 1,2,4.5, got "
                             f"{orders!r}") from None
        if not ords or any(not math.isfinite(o) or o <= 0 for o in ords):
            raise ModelError(f"option --orders: expected positive numbers, got {orders!r}")
    points = operating.points if operating is not None else 601
    return Operating(sw, rng, mg, points, ords)


def campbell_text(result) -> str:
    """The human-readable summary printed by ``torsion campbell``.

    Parameters
    ----------
    result : CampbellResult

    Returns
    -------
    str
    """
    import numpy as np

    out = [f"Campbell diagram of {result.model!r} (speed of {result.reference!r})"]
    sw = result.speeds
    out.append(f"sweep {sw[0] / RPM:g} to {sw[-1] / RPM:g} rpm; orders "
               + ", ".join(f"{o:g}" for o in result.orders))
    for g in result.order_matching:
        if g["order"] is None:
            out.append(f"order {g['typed']:g}: no source makes it (nearest "
                       f"{g['nearest_source_order']:.6g}); checked as significant")
        elif g["order"] != g["typed"]:
            out.append(f"order {g['typed']:g} taken for the source order "
                       f"{g['order']:.6g} (within 0.1 %)")
    f0 = result.frequencies[0] / (2 * np.pi)
    out.append("modes (Hz): " + ", ".join(f"{i + 1}: {f:.5g}" for i, f in enumerate(f0)))
    for a in result.significance.get("absorbers", ()):
        out.append(f"speed-dependent modes (pendulum absorber {a['name']!r}, order "
                   f"{a['order']:.4g}): frequencies above at {sw[0] / RPM:g} rpm; "
                   "crossings on its own mode are not significant")
    if result.operating_range is None:
        out.append("no operating range: margins not checked")
    else:
        lo, hi = (x / RPM for x in result.operating_range)
        out.append(f"operating range {lo:g} to {hi:g} rpm; required margin "
                   f"{result.required_margin:g} %")
    out.append("")
    out.append(f"{'order':>8} {'mode':>4} {'speed rpm':>11} {'f Hz':>10} {'in range':>8} "
               f"{'rel. strength':>13}")
    for c in result.crossings:
        rs = "-" if c.relative_strength is None else f"{c.relative_strength:.3f}"
        inside = "yes" if c.in_operating_range else "no"
        out.append(f"{c.order:>8.6g} {c.mode:>4} {c.speed / RPM:>11.2f} "
                   f"{c.frequency / (2 * np.pi):>10.4g} {inside:>8} {rs:>13}"
                   + ("" if c.in_sweep else "  (past the sweep, in the margin band)")
                   + ("  (absorber mode)" if any(
                       a["mode"] == c.mode and abs(a["speed_rpm"] - c.speed / RPM) < 1e-6
                       for a in result.significance.get("absorber_crossings", ())) else ""))
    sg = result.significance
    if sg.get("reference"):
        ref = sg["reference"]
        out.append(f"rel. strength: each crossing's resonant torque in an element over the "
                   f"most that element carries in any crossing from "
                   f"{sg['interval_rpm'][0]:g} to {sg['interval_rpm'][1]:g} rpm, largest "
                   f"over the elements (the train's largest: mode {ref['mode']}, order "
                   f"{ref['order']:g} at {ref['speed_rpm']:.1f} rpm"
                   + (f", in {ref['element']}" if ref.get("element") else "")
                   + f"); significant from {sg['threshold']:g}")
    if result.margins:
        out.append("")
        out.append(f"{'mode':>4} {'order':>8} {'N_c rpm':>10} {'margin %':>9} "
                   f"{'side':>7} {'result':>7}  significant")
        for m in result.margins:
            res = "pass" if m.passed else "FAIL"
            if not m.significant:
                res = f"({res.lower()})"        # listed, sets no verdict
            out.append(f"{m.mode:>4} {m.order:>8.6g} {m.critical_speed / RPM:>10.2f} "
                       f"{m.margin_percent:>9.2f} {m.side:>7} {res:>7}  "
                       f"{'yes' if m.significant else 'no'}")
        if not all(m.significant for m in result.margins):
            out.append("(in parentheses: not significant; the margin is listed and sets "
                       "no verdict)")
        out.append("")
        out.append("verdict: " + ("PASS" if result.passed else "FAIL")
                   + " (significant orders only)")
    for lc in result.line_crossings:
        out.append(f"{lc['source']}: crosses mode {lc['mode']} at {lc['speed_rpm']:.1f} rpm "
                   f"({lc['frequency_hz']:.4g} Hz)")
    return "\n".join(out)


def required_margin(text: str) -> float:
    """``--margin PERCENT`` of ``torsion advise``: a percentage > 0.

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    float
        Percent.

    Raises
    ------
    ModelError
        For anything but a finite number > 0.
    """
    try:
        v = float(text)
    except ValueError:
        raise ModelError(f"option --margin: expected a percentage > 0, got "
                         f"{text[:60]!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise ModelError(f"option --margin: expected a percentage > 0, got {text[:60]!r}")
    return v


def factor_range(text: str) -> tuple[float, float]:
    """``--factors LO:HI`` of ``torsion advise``: ``0 < LO <= 1 <= HI``, ``LO < HI``.

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    (float, float)

    Raises
    ------
    ModelError
        For a malformed range.
    """
    parts = text.split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ModelError(f"option --factors: expected LO:HI, e.g. 0.25:4, got "
                         f"{text[:60]!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= 1 <= hi and lo < hi):
        raise ModelError(f"option --factors: expected 0 < LO <= 1 <= HI and LO < HI, got "
                         f"{text[:60]!r}")
    return lo, hi


def order_list(text: str, option: str = "--orders") -> tuple[float, ...]:
    """Parse a comma-separated list of orders (``"2,4,6"``, ``"0.5,1.5"``).

    Parameters
    ----------
    text : str
        The option's value.
    option : str, optional
        The option, named in the error.

    Returns
    -------
    tuple of float
        The orders, each positive and finite, in the order given.

    Raises
    ------
    ModelError
        For an empty list, a word that is not a number, or an order that is not positive.

    Examples
    --------
    >>> order_list("2,4, 0.5")
    (2.0, 4.0, 0.5)
    """
    words = [w.strip() for w in str(text).split(",")]
    try:
        ords = tuple(float(w) for w in words if w)
    except ValueError:
        raise ModelError(f"option {option}: expected numbers like 2,4,6 or 0.5, got "
                         f"{text[:60]!r}") from None
    if not ords or any(not math.isfinite(o) or o <= 0 for o in ords):
        raise ModelError(f"option {option}: expected positive numbers like 2,4,6 or 0.5, "
                         f"got {text[:60]!r}")
    return ords


def tolerance(text: str, option: str) -> float:
    """An integrator tolerance (``--rtol``, ``--atol``): a positive finite number.

    Parameters
    ----------
    text : str
        The option's value.
    option : str
        The option, named in the error.

    Returns
    -------
    float

    Raises
    ------
    ModelError
        If it is not a positive finite number.

    Examples
    --------
    >>> tolerance("1e-6", "--rtol")
    1e-06
    """
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not math.isfinite(v) or v <= 0:
        raise ModelError(f"option {option}: expected a positive number like 1e-6, got "
                         f"{str(text)[:60]!r}")
    return v
