"""``torsion campbell MODEL --lateral`` and ``torsion response MODEL --lateral``.

The lateral Campbell diagram and the steady unbalance response of the model's
``[[disk]]``/``[[beam]]``/``[[bearing]]`` rotor, with ``--speeds LO:HI[:N]``: each of LO
and HI a speed in rad/s or with a unit (``"0:6000 rpm:121"``; a bare LO takes HI's unit).
Without ``--speeds`` the model's ``[operating] sweep`` is used, else 0 to 1.5 times the
highest whirl frequency drawn (Campbell) or the fourth lateral mode at rest (response).
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..errors import AnalysisError, ModelError
from .campbell import CAMPBELL_POINTS, LINES
from .unbalance import RESPONSE_POINTS

#: Speeds of the default grid: Campbell diagram and unbalance response.
#: Most speeds ``--speeds`` may ask for.
MAX_SPEEDS = 2001

_TORSIONAL_ONLY = {
    "campbell": ("sweep", "range", "margin", "orders", "significance"),
    "response": ("csv", "station", "element", "sweep", "orders", "points", "all_speeds"),
}
_NUMBER = re.compile(r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


def parse_speeds(text: str, default_points: int) -> np.ndarray:
    """The speed grid of ``--speeds LO:HI[:N]``, rad/s.

    Parameters
    ----------
    text : str
        The option's value.
    default_points : int
        N when the option gives none.

    Returns
    -------
    ndarray
        ``N`` evenly spaced speeds from LO to HI, rad/s.

    Raises
    ------
    ModelError
        For a malformed value (one line naming the option).
    """
    from ..units import to_si

    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ModelError(f"option --speeds: expected LO:HI or LO:HI:N (e.g. "
                         f"'0:6000 rpm:121'), got {text[:60]!r}")
    lo, hi = parts[0], parts[1]
    if _NUMBER.fullmatch(lo) and not _NUMBER.fullmatch(hi):
        m = _NUMBER.match(hi)
        if m:
            lo = lo.strip() + " " + hi[m.end():].strip()
    a, b = (to_si(v.strip(), "speed", "option --speeds") for v in (lo, hi))
    n = default_points
    if len(parts) == 3:
        try:
            n = int(parts[2])
        except ValueError:
            raise ModelError(f"option --speeds: N must be a whole number, got "
                             f"{parts[2]!r}") from None
    if not 0 <= a < b:
        raise ModelError(f"option --speeds: expected 0 <= LO < HI, got {text[:60]!r}")
    if not 2 <= n <= MAX_SPEEDS:
        raise ModelError(f"option --speeds: N must be 2 to {MAX_SPEEDS}, got {n}")
    return np.linspace(a, b, n)


def _rotor(args):
    """The model of ``args.model`` and its :class:`~torsion.analysis.pipeline.Analysis`
    (whose lateral rotor has the broadband dampers' rings on their hubs)."""
    from ..analysis.pipeline import Analysis
    from ..cli_commands import _load

    model = _load(args.model)
    if model.rotor is None:
        raise AnalysisError(f"{args.model}: --lateral needs a lateral rotor "
                            "([[disk]], [[beam]], [[bearing]]; docs/rotor.md)")
    return model, Analysis(model)


def _speeds(args, analysis, points: int, mode: int) -> np.ndarray:
    """The option's grid, the model's sweep, or 0 to 1.5 x the mode-th frequency."""
    if getattr(args, "speeds", None) is not None:
        return parse_speeds(args.speeds, points)
    return analysis.lateral_speeds(points, mode)


def _refuse_torsional_options(args, command: str) -> None:
    for key in _TORSIONAL_ONLY[command]:
        if getattr(args, key, None) not in (None, False, []):
            raise AnalysisError(f"--{key.replace('_', '-')} is for the torsional "
                                f"{command}; with --lateral give --speeds LO:HI[:N]")


def cmd_lateral_campbell(args) -> int:
    """``torsion campbell MODEL --lateral``: whirl lines, 1x line and critical speeds.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (``model``, ``speeds``, ``count``, ``json``, ``plot``).

    Returns
    -------
    int
        Exit code (0).
    """
    from ..cli_commands import _emit_json

    _refuse_torsional_options(args, "campbell")
    model, analysis = _rotor(args)
    count = args.count or LINES
    result = analysis.lateral_campbell(
        _speeds(args, analysis, CAMPBELL_POINTS, count), count)
    if args.plot:
        from ..plot._mpl import save

        save(_titled(result.plot(), model.name), args.plot)
    if args.json:
        _emit_json({"model": model.name, "lateral_campbell": result.to_dict()})
        return 0
    s = result.speeds
    print(f"lateral Campbell diagram of {model.name}: {s[0]:g} to {s[-1]:g} rad/s "
          f"({s[0] * 30 / math.pi:.0f} to {s[-1] * 30 / math.pi:.0f} rpm), {s.size} speeds")
    print(f"{'line':>4}  {'whirl':<8}  {'f at low (Hz)':>13}  {'f at high (Hz)':>14}")
    for i, m in enumerate(result.modes, 1):
        f = m["frequency_hz"]
        print(f"{i:>4}  {m['whirl']:<8}  {f[0]:>13.4f}  {f[-1]:>14.4f}")
    print(_criticals_text(result.critical_speeds))
    if args.plot:
        print(f"plot written to {args.plot}")
    return 0


def _criticals_text(crit) -> str:
    if not crit:
        return "no critical speed (1x crossing) in the speed range"
    lines = ["critical speeds (1x crossings):"]
    for c in crit:
        s = c["speed_rad_s"]
        lines.append(f"  {s:12.4f} rad/s  {s * 30 / math.pi:10.1f} rpm  {c['whirl']:<8} "
                     f"line {c['mode']}")
    return "\n".join(lines)


def cmd_lateral_response(args) -> int:
    """``torsion response MODEL --lateral``: the steady unbalance response.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (``model``, ``speeds``, ``json``, ``plot``).

    Returns
    -------
    int
        Exit code (0).
    """
    from ..cli_commands import _emit_json

    _refuse_torsional_options(args, "response")
    model, analysis = _rotor(args)
    result = analysis.unbalance_response(_speeds(args, analysis, RESPONSE_POINTS, 4))
    if args.plot:
        from ..plot._mpl import save

        save(_titled(result.plot(), model.name), args.plot)
    if args.json:
        _emit_json({"model": model.name, **result.to_dict()})
        return 0
    s = result.speeds
    print(f"unbalance response of {model.name}: {s[0]:g} to {s[-1]:g} rad/s, "
          f"{s.size} speeds")
    print(f"{'station':<16}  {'largest radius (um)':>19}  {'at (rpm)':>9}")
    r = result.radius
    for i, name in enumerate(result.stations):
        j = int(np.argmax(r[i]))
        print(f"{name:<16}  {r[i, j] * 1e6:>19.4g}  {s[j] * 30 / math.pi:>9.1f}")
    j = int(np.argmax(result.drive_torque))
    print(f"largest drive torque fed to the damping: {result.drive_torque[j]:.4g} N*m "
          f"at {s[j] * 30 / math.pi:.1f} rpm")
    print(_criticals_text(result.critical_speeds))
    if args.plot:
        print(f"plot written to {args.plot}")
    return 0


def lateral_dispatch(args, torsional, command: str) -> int:
    """Route ``torsion campbell``/``response``: lateral with ``--lateral``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    torsional : callable
        The torsional command (passed in so that this module does not import the
        command line).
    command : str
        ``"campbell"`` or ``"response"``.

    Returns
    -------
    int
        Exit code.
    """
    if getattr(args, "lateral", False):
        return (cmd_lateral_campbell if command == "campbell" else cmd_lateral_response)(args)
    if getattr(args, "speeds", None) is not None:
        raise AnalysisError("--speeds is for --lateral (the torsional "
                            f"{command} takes --sweep LO:HI in rpm)")
    return torsional(args)


def _titled(fig, name):
    """Add the model's name to the figure's title (the results do not carry it)."""
    ax = fig.axes[0]
    ax.set_title(f"{ax.get_title()}: {name}")
    return fig
