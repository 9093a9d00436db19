"""The commands of ``torsion`` (``modes``, ``mass-elastic``, ``holzer``, ``report``,
``campbell``, ``response``, ``examples``): each calls the public API and formats.

The parser and the error handling are in :mod:`torsion.cli`, which re-exports every
name here (tests patch ``torsion.cli.cmd_*``: the parser reads them from there).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .errors import AnalysisError, TorsionError


def _load(path):
    from .io.model_file import load_model

    return load_model(path)


def _emit_json(obj) -> None:
    try:
        text = json.dumps(obj, indent=2, allow_nan=False)
    except ValueError:  # nan or inf somewhere in the results
        raise AnalysisError(_NOT_FINITE) from None
    sys.stdout.write(text + "\n")


_NOT_FINITE = ("the results are not finite (nan or inf): the model's values are too "
               "extreme for the computation; check its stiffnesses, inertias and ratios")


# ---------------------------------------------------------------------- commands
#: Models with more stations than this are "large" for ``torsion modes``: by default
#: only the lowest :data:`LARGE_MODEL_COUNT` modes, and no per-station JSON entries
#: unless ``--shapes`` asks for them (all modes of a 2,000-station chain with every
#: per-station entry are about 0.7 GB of JSON).
LARGE_MODEL_STATIONS = 100
LARGE_MODEL_COUNT = 20
#: Above this many coordinates ``torsion modes`` gives the modal approximation of the
#: damping ratios instead of solving the dense complex eigenproblem (O(n^3): about
#: 0.3 s at 200 coordinates, 5 s at 500).
LARGE_MODEL_QZ_DOFS = 200
#: Text output: nodes listed per mode, and modes per mode-shape table, without --shapes.
_TEXT_NODES = 8
_TEXT_SHAPE_MODES = 8
_TEXT_SHAPE_STATIONS = 30


def cmd_modes(args) -> int:
    """``torsion modes``: natural frequencies, mode shapes and nodes.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .analysis.pipeline import Analysis
    from .assembly.speed import at_speed_option

    analysis = Analysis(_load(args.model))
    system = analysis.system
    # a pendulum absorber's stiffness: at --speed, or the top of the operating range
    speed, msys = at_speed_option(analysis.model, system, getattr(args, "speed", None))
    large = len(system.stations) > LARGE_MODEL_STATIONS
    want_shapes = bool(getattr(args, "shapes", False))
    total = msys.reduced_graph[0].n_nodes - msys.rigid_body_count
    count = args.count
    if count is None and large:
        count = min(LARGE_MODEL_COUNT, max(total, 1))
    # Complex modes (dense QZ, O(n^3) time and 64 n^2 bytes) only where they are quick;
    # above, the damping ratios are the modal approximation and "method" says so.
    damped = None if system.n_dofs <= LARGE_MODEL_QZ_DOFS else False
    result = analysis.modes(count, method=getattr(args, "method", "eigen"), damped=damped,
                            speed=speed)
    if args.plot:
        from .plot._mpl import save

        save(result.plot(), args.plot)
    if args.json:
        d = result.to_dict(shapes=want_shapes or not large)
        d["elastic_modes_total"] = int(total)
        d["shapes_included"] = bool(want_shapes or not large)
        _emit_json(d)
        return 0
    print(modes_text(result, total=total, shapes=want_shapes))
    if args.plot:
        print(f"\nplot written to {args.plot}")
    return 0


def modes_text(result, *, total: int | None = None, shapes: bool = False) -> str:
    """The text of ``torsion modes``: the frequency table and the mode-shape table.

    Parameters
    ----------
    result : ModeResult
        The modes.
    total : int, optional
        Number of elastic modes of the model (to say how many are not listed).
    shapes : bool, optional
        Print every station and every listed mode in the mode-shape table, and every
        node (default: at most 30 stations and 8 modes, 8 nodes per mode, saying what is
        left out).

    Returns
    -------
    str
    """
    import numpy as np

    n_modes, n_st = len(result), len(result.stations)
    rb = result.rigid_body_modes
    head = f"Natural frequencies of {result.model!r} ({result.method})"
    if rb:
        head += f"; {rb} rigid-body mode(s) not listed"
    lines = [head]
    if total is not None and total > n_modes:
        lines.append(f"lowest {n_modes} of {total} elastic modes (--count N for more)")
    lines.append(f"{'mode':>4} {'f Hz':>12} {'omega rad/s':>13} {'1x rpm':>11} "
                 f"{'zeta':>8}  nodes")
    for i in range(n_modes):
        nd = result.nodes[i]
        show = nd if shapes else nd[:_TEXT_NODES]
        nodes = ", ".join(f"{n.element} @ {n.fraction:.3f}" if n.element
                          else f"at {n.station}" for n in show) or "-"
        if len(show) < len(nd):
            nodes += f", ... ({len(nd) - len(show)} more; --shapes for all)"
        lines.append(f"{i + 1:>4} {result.frequency_hz[i]:>12.6g} {result.omega[i]:>13.6g} "
                     f"{result.frequency_rpm[i]:>11.6g} {result.damping_ratio[i]:>8.4g}  "
                     f"{nodes}")
    if not n_modes:
        return "\n".join(lines)
    if n_st > _TEXT_SHAPE_STATIONS and not shapes:
        lines.append(f"\n(mode-shape table of {n_st} stations not printed: --shapes prints "
                     "it, --json gives the numbers, --plot draws them)")
        return "\n".join(lines)
    shown = n_modes if shapes else min(n_modes, _TEXT_SHAPE_MODES)
    lines.append("\nMode shapes (reference station = 1)")
    width = max(20, max(len(s) for s in result.stations) + 2)
    lines.append(f"{'station':<{width}}"
                 + "".join(f"{'mode ' + str(i + 1):>11}" for i in range(shown)))
    from .analysis.modal import NODE_THRESHOLD

    # amplitudes the node rule takes as standing still print as 0, not as rounding noise
    big = np.max(np.abs(result.shapes[:, :shown]), axis=0)
    table = np.where(np.abs(result.shapes[:, :shown]) <= NODE_THRESHOLD * big, 0.0,
                     result.shapes[:, :shown])
    for s, row in zip(result.stations, table, strict=True):
        lines.append(f"{s:<{width}}" + "".join(f"{v:>11.4g}" for v in row))
    if shown < n_modes:
        lines.append(f"(showing modes 1-{shown} of {n_modes}; --shapes for all)")
    if np.any(table == 0):
        lines.append("(0: at most 1e-6 of the mode's largest amplitude, standing still)")
    return "\n".join(lines)


def cmd_mass_elastic(args) -> int:
    """``torsion mass-elastic``: the resolved mass-elastic table.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .analysis.pipeline import Analysis

    table = Analysis(_load(args.model)).mass_elastic()
    if args.json:
        _emit_json(table.to_dict())
    else:
        print(table.to_text())
    return 0


def cmd_holzer(args) -> int:
    """``torsion holzer``: Holzer's table at a trial frequency, and the residual curve.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options (model, omega, json, plot).
    """
    import numpy as np

    from .analysis.holzer import holzer_table, residual_curve
    from .analysis.pipeline import Analysis
    from .units import to_si

    analysis = Analysis(_load(args.model))
    system = analysis.system
    # Only the frequencies are used: no complex modes; the lowest few of a large model.
    count = LARGE_MODEL_COUNT if len(system.stations) > LARGE_MODEL_STATIONS else None
    modes = analysis.modes(count, method="holzer", damped=False)
    if args.omega is None:
        w = float(modes.omega[0])
    else:
        try:
            w = float(args.omega)            # a bare number is rad/s
        except ValueError:
            w = to_si(args.omega, "frequency", "--omega")
    table = holzer_table(system, w)
    if args.plot:
        from .plot._mpl import save

        top = 1.25 * float(modes.omega[min(len(modes) - 1, 7)])
        save(residual_curve(system, np.linspace(0.0, top, 1200)).plot(), args.plot)
    if args.json:
        d = table.to_dict()
        d["natural_frequencies_rad_s"] = [float(x) for x in modes.omega]
        _emit_json(d)
        return 0
    print(table.to_text())
    print("\nnatural frequencies by Holzer (rad/s): "
          + ", ".join(f"{x:.6g}" for x in modes.omega[:12])
          + (" ..." if len(modes) > 12 else ""))
    if args.plot:
        print(f"residual curve written to {args.plot}")
    return 0


def cmd_report(args) -> int:
    """``torsion report``: the self-contained HTML report.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .analysis.pipeline import Analysis
    from .report.html import write_report

    analysis = Analysis(_load(args.model), speeds="sweep" if args.all_speeds else None)
    out = Path(args.output)
    if out.parent and not out.parent.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
    write_report(analysis, out, transients=not getattr(args, "no_transients", False))
    print(f"report written to {out}")
    return 0


def _operating(model, op):
    """The operating conditions of a command, or the one-line error when there are none."""
    if op is None:
        raise TorsionError(f"{model.source or model.name}: no speeds to analyse: add "
                           "[operating] sweep = [\"LO rpm\", \"HI rpm\"] to the model or "
                           "give --sweep LO:HI (rpm)")
    return op


def cmd_campbell(args) -> int:
    """``torsion campbell``: Campbell diagram, critical speeds and separation margins.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .analysis.pipeline import Analysis
    from .cli_options import operating_from_options

    model = _load(args.model)
    op = _operating(model, operating_from_options(model.operating, args.sweep, args.range,
                                                  args.margin, args.orders))
    kw = {} if args.significance is None else {"significance": args.significance}
    result = Analysis(model, operating=op).campbell(count=args.count, **kw)
    if args.plot:
        from .plot._mpl import save

        save(result.plot(), args.plot)
    if args.json:
        _emit_json(result.to_dict())
        return 0
    from .cli_options import campbell_text

    print(campbell_text(result))
    if args.plot:
        print(f"\nplot written to {args.plot}")
    return 0


def cmd_advise(args) -> int:
    """``torsion advise``: the smallest change of each parameter that restores the margins.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .cli_options import factor_range, operating_from_options, required_margin
    from .study.advise import FACTORS, advice_text, advise
    from .study.candidates import read_candidates

    margin = required_margin(args.margin)
    factors = FACTORS if args.factors is None else factor_range(args.factors)
    model = _load(args.model)
    op = _operating(model, operating_from_options(model.operating, args.sweep, args.range,
                                                  None, args.orders))
    if op.range is None:
        raise TorsionError(f"{model.source or model.name}: no operating range to keep the "
                           "margin from: add [operating] range = [\"LO rpm\", \"HI rpm\"] "
                           "or give --range LO:HI (rpm)")
    cands = () if args.candidates is None else read_candidates(args.candidates, model)
    kw = {} if args.significance is None else {"significance": args.significance}
    if args.points is not None:
        kw["points"] = args.points
    result = advise(model, margin, args.vary, candidates=cands, operating=op,
                    factors=factors, count=args.count, **kw)
    if args.json:
        _emit_json(result.to_dict())
        return 0
    print(advice_text(result))
    return 0


def cmd_response(args) -> int:
    """``torsion response``: steady-state forced response by speed and order.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .analysis.pipeline import Analysis
    from .analysis.response_run import counted_from_rpm, response_text
    from .cli_options import operating_from_options

    model = _load(args.model)
    op = _operating(model, operating_from_options(model.operating, args.sweep, None, None,
                                                  args.orders))
    if args.points is not None:
        op = op.replace(points=args.points)
    analysis = Analysis(model, method=args.method,
                        speeds="sweep" if args.all_speeds else None)
    where = "option --orders" if args.orders is not None else None
    result = analysis.response(op, orders_where=where)
    written = []
    if args.csv:
        written += [str(p) for p in result.to_csv(args.csv)]
    if args.plot:
        from .plot.response import save_response_plots_described

        for p, q, item, why in save_response_plots_described(
                result, args.plot, stations=args.station or (),
                elements=args.element or ()):
            what = {"angle": "angle of", "torque": "torque in", "stress": "stress in",
                    "gear_torque": "mesh torque of"}[q]
            hint = {"angle": "--station", "gear_torque": "--element"}.get(q, "--element")
            note = ("chosen" if why == "chosen"
                    else f"{why}; {hint} NAME to choose")
            written.append(f"{p} ({what} {item!r}: {note})")
    elif args.station or args.element:
        raise TorsionError("--station and --element choose what --plot draws: give "
                           "--plot DIR with them")
    if args.json:
        d = result.to_dict()
        d["verdicts"] = [v.to_dict() if hasattr(v, "to_dict") else v
                         for v in analysis.verdicts(result)]
        _emit_json(d)
        return 0
    print(response_text(result, counted_from_rpm(model, args.all_speeds), model.train))
    for p in written:
        print(f"written: {p}")
    return 0


def cmd_examples(args) -> int:
    """``torsion examples``: list (or copy out) the bundled example models.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from .io.model_file import bundled_examples, example_path

    if args.copy:
        src = example_path(args.copy)
        dest = Path(args.to or f"{args.copy}.toml")
        if dest.exists() and not args.force:
            raise TorsionError(f"{dest}: the file exists; give --force to overwrite it, "
                               "or --to another file")
        dest.write_text(src.read_text(encoding="utf-8"), encoding="utf-8")
        print(f"copied example {args.copy!r} to {dest}")
        return 0
    for name in bundled_examples():
        print(f"example:{name}")
    return 0
