"""``torsion modes MODEL --lateral [--speed S]``: the lateral modes of the model's rotor."""

from __future__ import annotations

from math import pi

from ..errors import AnalysisError

#: Lateral modes the text lists without ``--count`` (the JSON has all of them): a
#: finite-element rotor has four per node, the upper ones of no practical interest.
TEXT_COUNT = 12


def cmd_lateral_modes(args) -> int:
    """Print (or emit as JSON) the lateral modes of the model's ``[[disk]]``/``[[beam]]``
    rotor at one speed.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (``model``, ``speed``, ``count``, ``json``).

    Returns
    -------
    int
        Exit code (0).
    """
    from ..analysis.pipeline import Analysis
    from ..cli_commands import _emit_json, _load
    from ..units import to_si
    from .modes import RESONANT_ZETA

    model = _load(args.model)
    if model.rotor is None:
        raise AnalysisError(f"{args.model}: --lateral needs a lateral rotor "
                            "([[disk]], [[beam]], [[bearing]]; docs/rotor.md)")
    speed = to_si(args.speed, "speed", "--speed") if args.speed is not None else 0.0
    analysis = Analysis(model)  # its lateral rotor: the dampers' rings on their hubs
    modes = analysis.lateral_modes(speed, args.count)
    damped = (len(analysis.lateral_modes(speed, heavily_damped=True))
              - len(analysis.lateral_modes(speed)))
    if args.json:
        _emit_json({"model": model.name, "speed_rad_s": speed, "lateral_modes": modes,
                    "heavily_damped_roots": damped})
        return 0
    shown = modes if args.count is not None else modes[:TEXT_COUNT]
    print(f"lateral modes of {model.name} at {speed:g} rad/s ({speed * 30 / pi:g} rpm)")
    print(f"{'mode':>4}  {'frequency (Hz)':>14}  {'whirl':<8}  damping ratio")
    for i, m in enumerate(shown, 1):
        print(f"{i:>4}  {m['frequency_hz']:>14.4f}  {m['whirl']:<8}  "
              f"{m['damping_ratio']:.4g}")
    if len(shown) < len(modes):
        print(f"lowest {len(shown)} of {len(modes)} lateral modes (--count N for more)")
    if damped:
        print(f"left out: {damped} heavily damped root(s), damping ratio >= "
              f"{RESONANT_ZETA:.3f}, which have no resonance peak (docs/rotor.md)")
    return 0


def modes_dispatch(args, torsional) -> int:
    """``torsion modes``: the lateral modes with ``--lateral``, else the torsional ones.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    torsional : callable
        The torsional ``modes`` command (``torsion.cli.cmd_modes``, passed in so that
        this module does not import the command line).

    Returns
    -------
    int
        Exit code.
    """
    if getattr(args, "lateral", False):
        return cmd_lateral_modes(args)
    return torsional(args)   # --speed: refused there unless the stiffness depends on it
