"""The ``torsion`` command: a thin layer that parses, calls the public API and formats.

Every error caused by input is printed as one line ``torsion: error: ...`` (at most
:data:`MAX_MESSAGE` characters) on stderr with exit code 2; numpy's RuntimeWarnings are
not printed (results that are not finite are an error instead).  An exception that is
not an input error is also one line, ``torsion: internal error: ...`` with exit code 2,
asking for a report.  Set ``TORSION_DEBUG=1`` to see a traceback instead.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from .errors import AnalysisError, TorsionError

#: Longest error line printed (characters, with the ``torsion: error: `` prefix).
MAX_MESSAGE = 300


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

    analysis = Analysis(_load(args.model))
    system = analysis.system
    large = len(system.stations) > LARGE_MODEL_STATIONS
    want_shapes = bool(getattr(args, "shapes", False))
    total = system.reduced_graph[0].n_nodes - system.rigid_body_count
    count = args.count
    if count is None and large:
        count = min(LARGE_MODEL_COUNT, max(total, 1))
    # Complex modes (dense QZ, O(n^3) time and 64 n^2 bytes) only where they are quick;
    # above, the damping ratios are the modal approximation and "method" says so.
    damped = None if system.n_dofs <= LARGE_MODEL_QZ_DOFS else False
    result = analysis.modes(count, method=getattr(args, "method", "eigen"), damped=damped)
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
    write_report(analysis, out)
    print(f"report written to {out}")
    return 0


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
    op = operating_from_options(model.operating, args.sweep, args.range, args.margin,
                                args.orders)
    if op is None:
        raise TorsionError(f"{model.source or model.name}: no speeds to analyse: add "
                           "[operating] sweep = [\"0 rpm\", \"... rpm\"] to the model or "
                           "give --sweep LO:HI (rpm)")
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
    op = operating_from_options(model.operating, args.sweep, None, None, args.orders)
    if op is None:
        raise TorsionError(f"{model.source or model.name}: no speeds to analyse: add "
                           "[operating] sweep = [\"LO rpm\", \"HI rpm\"] or give --sweep")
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


# ------------------------------------------------------------------------ parser
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``torsion`` command."""
    p = argparse.ArgumentParser(
        prog="torsion",
        description="Torsional vibration analysis of shaft trains. MODEL is a TOML model "
                    "file or example:NAME for a bundled example (see 'torsion examples').")
    from . import __version__

    p.add_argument("--version", action="version", version=f"torsion {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    m = sub.add_parser("modes", help="natural frequencies, mode shapes and nodes")
    m.add_argument("model", metavar="MODEL")
    m.add_argument("--json", action="store_true", help="one JSON object on stdout")
    m.add_argument("--plot", metavar="FILE", help="write a mode-shape plot (png, svg, pdf)")
    m.add_argument("--count", type=_positive_int, metavar="N",
                   help=f"number of lowest elastic modes (default: all, or the lowest "
                        f"{LARGE_MODEL_COUNT} for models of more than "
                        f"{LARGE_MODEL_STATIONS} stations)")
    m.add_argument("--shapes", action="store_true",
                   help="text: the whole mode-shape table and every node; JSON: the "
                        "shapes, energies and sensitivities also for models of more than "
                        f"{LARGE_MODEL_STATIONS} stations")
    m.add_argument("--method", choices=["eigen", "holzer", "tmm"], default="eigen",
                   help="eigen-analysis (default), Holzer's method or transfer matrices")
    m.set_defaults(func=cmd_modes)

    me = sub.add_parser("mass-elastic", help="the resolved mass-elastic table in SI")
    me.add_argument("model", metavar="MODEL")
    me.add_argument("--json", action="store_true", help="one JSON object on stdout")
    me.set_defaults(func=cmd_mass_elastic)

    h = sub.add_parser("holzer", help="Holzer's table at a trial frequency (a chain) and "
                                      "the residual-torque curve")
    h.add_argument("model", metavar="MODEL")
    h.add_argument("--omega", metavar="W",
                   help="trial frequency, e.g. 100 (rad/s) or '16 Hz' (default: the first "
                        "natural frequency, where the residual is ~0)")
    h.add_argument("--json", action="store_true", help="one JSON object on stdout")
    h.add_argument("--plot", metavar="FILE", help="write the residual curve R(w)")
    h.set_defaults(func=cmd_holzer)

    r = sub.add_parser("report", help="write the self-contained HTML report")
    r.add_argument("model", metavar="MODEL")
    r.add_argument("-o", "--output", default="report.html", metavar="FILE",
                   help="output file (default report.html)")
    r.add_argument("--all-speeds", action="store_true",
                   help="judge limits without a range over the whole sweep, not only the "
                        "[operating] range")
    r.set_defaults(func=cmd_report)

    c = sub.add_parser("campbell", help="Campbell diagram: critical speeds and "
                                        "separation margins")
    c.add_argument("model", metavar="MODEL")
    c.add_argument("--json", action="store_true", help="one JSON object on stdout")
    c.add_argument("--plot", metavar="FILE", help="write the diagram (png, svg, pdf)")
    c.add_argument("--sweep", metavar="LO:HI", help="speeds analysed, rpm (overrides "
                                                    "[operating] sweep)")
    c.add_argument("--range", metavar="LO:HI", help="operating range, rpm (LO:HI or one "
                                                    "speed; overrides [operating] range)")
    c.add_argument("--margin", metavar="PERCENT", help="required separation margin, "
                                                       "percent (default 10)")
    c.add_argument("--orders", metavar="N,N,...", help="orders of the reference speed "
                                                       "(default: those the sources make)")
    c.add_argument("--count", type=_positive_int, metavar="N",
                   help="number of lowest elastic modes (default all, at most 20)")
    c.add_argument("--significance", type=float, metavar="FRACTION",
                   help="relative strength from which an order counts for a mode "
                        "(default 0.02)")
    c.set_defaults(func=cmd_campbell)

    rs = sub.add_parser("response", help="steady-state forced response: angles, torques, "
                                         "stresses and heat by speed and order")
    rs.add_argument("model", metavar="MODEL")
    rs.add_argument("--json", action="store_true", help="one JSON object on stdout")
    rs.add_argument("--csv", metavar="DIR", help="write CSV tables into DIR")
    rs.add_argument("--plot", metavar="DIR", help="write response plots (png) into DIR")
    rs.add_argument("--station", action="append", metavar="NAME",
                    help="with --plot: draw the angle of this station (repeatable; "
                         "default: the station with the largest synthesised angle)")
    rs.add_argument("--element", action="append", metavar="NAME",
                    help="with --plot: draw the torque (and stress) of this shaft or mesh, "
                         "or the mesh torque of this gear (repeatable; default: the one "
                         "with the largest synthesised amplitude of each quantity)")
    rs.add_argument("--sweep", metavar="LO:HI", help="speeds analysed, rpm (overrides "
                                                     "[operating] sweep)")
    rs.add_argument("--orders", metavar="N,N,...", help="orders kept (default: all the "
                                                        "sources make)")
    rs.add_argument("--points", type=_points, metavar="N",
                    help="number of speeds (overrides [operating] points)")
    rs.add_argument("--method", choices=["direct", "modal"], default="direct",
                    help="direct solve (default) or modal superposition")
    rs.add_argument("--all-speeds", action="store_true",
                    help="speeds below the [operating] range also set the largest figures "
                         "and verdicts (default: they are shown, not judged)")
    rs.set_defaults(func=cmd_response)

    e = sub.add_parser("examples", help="list the bundled example models")
    e.add_argument("--copy", metavar="NAME", help="copy example NAME to a file")
    e.add_argument("--to", metavar="FILE", help="destination for --copy (default "
                                                "NAME.toml)")
    e.add_argument("--force", action="store_true",
                   help="let --copy overwrite an existing file")
    e.set_defaults(func=cmd_examples)
    return p


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def _points(text: str) -> int:
    from .io.excitation_file import MAX_POINTS

    v = _positive_int(text)
    if v > MAX_POINTS:
        raise argparse.ArgumentTypeError(f"at most {MAX_POINTS} speeds, got {v}")
    return v


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success, 2 for bad input.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    debug = bool(os.environ.get("TORSION_DEBUG"))
    try:
        return _run(args)
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silence the flush at exit
        except OSError:
            pass
        return 0
    except (TorsionError, OSError, MemoryError, RecursionError) as exc:
        if debug:
            raise
        _error_line("error", _input_message(exc))
        return 2
    except KeyboardInterrupt:
        _error_line("error", "interrupted")
        return 130
    except Exception as exc:  # a bug (torsion should have refused the input): one line
        if debug:
            raise
        _error_line("internal error", f"{type(exc).__name__}: {exc} (please report it "
                                      "with the model; TORSION_DEBUG=1 shows where)")
        return 2


def _run(args) -> int:
    """Run the command with numpy's floating-point warnings off (results are checked)."""
    import warnings

    import numpy as np

    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        return int(args.func(args) or 0)


def _input_message(exc: BaseException) -> str:
    """The text of an input error (an OSError names its file)."""
    if isinstance(exc, TorsionError):
        return str(exc)
    if isinstance(exc, OSError):
        return f"{exc.filename}: {exc.strerror or exc}" if exc.filename else str(exc)
    return ("the model is too large to compute (" + type(exc).__name__
            + "); reduce 'points', the number of orders or of stations")


def _error_line(kind: str, message: str) -> None:
    """Print ``torsion: KIND: MESSAGE`` as one line of at most :data:`MAX_MESSAGE`."""
    line = f"torsion: {kind}: " + " ".join(str(message).split())
    if len(line) > MAX_MESSAGE:
        line = line[:MAX_MESSAGE - 3] + "..."
    print(line, file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
