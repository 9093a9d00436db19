"""``torsion modes MODEL --lateral [--speed S]``: the lateral modes of the model's rotor."""

from __future__ import annotations

from ..errors import AnalysisError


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
    from ..cli_commands import _emit_json, _load
    from ..units import to_si
    from .modes import lateral_modes

    model = _load(args.model)
    if model.rotor is None:
        raise AnalysisError(f"{args.model}: --lateral needs a lateral rotor "
                            "([[disk]], [[beam]], [[bearing]]; docs/rotor.md)")
    speed = to_si(args.speed, "speed", "--speed") if args.speed is not None else 0.0
    modes = lateral_modes(model.rotor, speed, args.count)
    if args.json:
        _emit_json({"model": model.name, "speed_rad_s": speed, "lateral_modes": modes})
        return 0
    print(f"lateral modes of {model.name} at {speed:g} rad/s")
    print(f"{'mode':>4}  {'frequency (Hz)':>14}  {'whirl':<8}  damping ratio")
    for i, m in enumerate(modes, 1):
        print(f"{i:>4}  {m['frequency_hz']:>14.4f}  {m['whirl']:<8}  "
              f"{m['damping_ratio']:.4g}")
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
