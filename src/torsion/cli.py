"""The ``torsion`` command: a thin layer that parses, calls the public API and formats.

Every error caused by input is printed as one line ``torsion: error: ...`` (at most
:data:`MAX_MESSAGE` characters) on stderr with exit code 2; numpy's RuntimeWarnings are
not printed (results that are not finite are an error instead).  An exception that is
not an input error is also one line, ``torsion: internal error: ...`` with exit code 2,
asking for a report.  Set ``TORSION_DEBUG=1`` to see a traceback instead.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path  # noqa: F401  (importable here before the split)

from .cli_commands import (  # noqa: F401  (re-exported)
    _NOT_FINITE,
    _TEXT_NODES,
    _TEXT_SHAPE_MODES,
    _TEXT_SHAPE_STATIONS,
    LARGE_MODEL_COUNT,
    LARGE_MODEL_QZ_DOFS,
    LARGE_MODEL_STATIONS,
    _emit_json,
    _load,
    cmd_advise,
    cmd_campbell,
    cmd_examples,
    cmd_holzer,
    cmd_mass_elastic,
    cmd_modes,
    cmd_report,
    cmd_response,
    modes_text,
)
from .cli_simulate import (  # noqa: F401  (re-exported)
    LARGE_SIMULATION_VALUES,
    cmd_simulate,
    simulation_text,
)
from .cli_study import cmd_study  # noqa: F401  (re-exported)
from .cli_validation import cmd_confidence, cmd_update  # noqa: F401  (re-exported)
from .errors import AnalysisError, TorsionError  # noqa: F401  (importable here before the split)

#: Longest error line printed (characters, with the ``torsion: error: `` prefix).
MAX_MESSAGE = 300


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
    m.add_argument("--lateral", action="store_true",
                   help="the lateral (bending) modes of the [[disk]]/[[beam]]/[[bearing]] "
                        "rotor, with forward/backward whirl (docs/rotor.md)")
    m.add_argument("--speed", metavar="S",
                   help="with --lateral: the spin speed (rad/s, or e.g. '3000 rpm'; "
                        "default 0)")
    m.set_defaults(func=_modes)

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
    r.add_argument("--no-transients", action="store_true",
                   help="leave out the transient section (no [[scenario]] is simulated)")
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

    a = sub.add_parser("advise", help="detuning advisor: the smallest change of each "
                                      "inertia or stiffness that restores the margins")
    a.add_argument("model", metavar="MODEL")
    a.add_argument("--margin", metavar="PERCENT", required=True,
                   help="required separation margin, percent (> 0)")
    a.add_argument("--vary", action="append", metavar="PATH",
                   help="a parameter NAME.KEY to vary, e.g. HP-LP.stiffness (repeatable; "
                        "default every inertia and stiffness)")
    a.add_argument("--candidates", metavar="FILE",
                   help="a TOML file of [[candidate]] remedies to assess")
    a.add_argument("--json", action="store_true", help="one JSON object on stdout")
    a.add_argument("--sweep", metavar="LO:HI", help="speeds analysed, rpm (overrides "
                                                    "[operating] sweep)")
    a.add_argument("--range", metavar="LO:HI", help="operating range, rpm (LO:HI or one "
                                                    "speed; overrides [operating] range)")
    a.add_argument("--orders", metavar="N,N,...", help="orders of the reference speed "
                                                       "(default: those the sources make)")
    a.add_argument("--factors", metavar="LO:HI", help="factors searched (default 0.25:4)")
    a.add_argument("--points", type=_grid_points, metavar="N",
                   help="grid points over the factor range (default 49)")
    a.add_argument("--count", type=_positive_int, metavar="N",
                   help="number of lowest elastic modes (default all, at most 20)")
    a.add_argument("--significance", type=float, metavar="FRACTION",
                   help="relative strength from which a crossing counts (default 0.02)")
    a.set_defaults(func=cmd_advise)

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

    _add_validation_parsers(sub)

    sm = sub.add_parser("simulate", help="time-domain simulation of a [[scenario]]: "
                                         "time histories, energy, peaks, order cuts")
    sm.add_argument("model", metavar="MODEL")
    sm.add_argument("--scenario", metavar="NAME",
                    help="the [[scenario]] to simulate (default: the model's only one)")
    sm.add_argument("--json", action="store_true", help="one JSON object on stdout")
    sm.add_argument("-o", "--output", metavar="FILE",
                    help="write the time histories to FILE.csv or FILE.npz")
    sm.add_argument("--plot", metavar="DIR", help="write the plots (png) into DIR")
    sm.add_argument("--orders", metavar="N,N,...",
                    help="order cuts of these orders of the reference speed, e.g. 2,4,6 "
                         "or 0.5,1.5")
    sm.add_argument("--revolutions", type=_positive_int, metavar="N",
                    help="revolutions of the reference per order-cut window (default 4, "
                         "or twice the orders' common cycle)")
    sm.add_argument("--rtol", metavar="R", help="relative tolerance of the integrator "
                                                "(default 1e-6)")
    sm.add_argument("--atol", metavar="A", help="absolute tolerance of the integrator "
                                                "(default 1e-8)")
    sm.add_argument("--method", choices=["auto", "linear", "bdf", "cvode", "exact", "newmark",
                                         "radau"],
                    default="auto",
                    help="integrator (default auto: linear for a linear train, else bdf; "
                         "linear is exact discretisation for small trains, else Newmark; "
                         "radau: a lateral rotor's coupled transients, docs/rotor.md)")
    sm.add_argument("--damping-frequency", metavar="HZ",
                    help="reference frequency of frequency-dependent element damping "
                         "(dynamic magnifier, loss factor, tables) in the time domain "
                         "(default: each element's own mode)")
    sm.add_argument("--station", action="append", metavar="NAME",
                    help="include (and plot) this station (repeatable; default: all, or "
                         f"for models of more than {LARGE_MODEL_STATIONS} stations the "
                         "reference and the one that vibrates most)")
    sm.add_argument("--element", action="append", metavar="NAME",
                    help="include (and plot) this element (repeatable; default: all, or "
                         "for large models the one with the largest peak torque)")
    sm.add_argument("--all", action="store_true", dest="all_items",
                    help="every station and element in the outputs, however large")
    sm.set_defaults(func=cmd_simulate)
    st = sub.add_parser("study", help="a Monte Carlo, grid or optimise study of the model "
                                      "(docs/studies.md)")
    st.add_argument("model", metavar="MODEL")
    st.add_argument("study", metavar="STUDY.toml", help="the study file")
    st.add_argument("-o", "--output", metavar="OUT.csv",
                    help="write the table (one row per case, written as cases finish); "
                         "run again with the same file to resume")
    st.add_argument("--json", action="store_true", help="one JSON object on stdout")
    st.add_argument("--workers", type=_positive_int, metavar="N",
                    help="local processes (default: every core)")
    st.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the cases on a Dask cluster, e.g. tcp://host:8786 (needs "
                         "the 'distributed' package)")
    st.add_argument("--plot", metavar="DIR",
                    help="write the variability plots (png) into DIR: percentile bands on "
                         "the Campbell diagram and the response, and a tornado chart")
    st.set_defaults(func=cmd_study)

    e = sub.add_parser("examples", help="list the bundled example models")
    e.add_argument("--copy", metavar="NAME", help="copy example NAME to a file")
    e.add_argument("--to", metavar="FILE", help="destination for --copy (default "
                                                "NAME.toml)")
    e.add_argument("--force", action="store_true",
                   help="let --copy overwrite an existing file")
    e.set_defaults(func=cmd_examples)

    from .cli_measure import add_measure_parser

    add_measure_parser(sub)
    return p


def _add_validation_parsers(sub) -> None:
    """``torsion confidence`` and ``torsion update`` (docs/validation.md)."""
    cf = sub.add_parser("confidence", help="model confidence: the model's modes against "
                                           "reference modes, paired by MAC")
    cf.add_argument("model", metavar="MODEL",
                    help="a model file (with --reference), or a levels file of [[level]] "
                         "tables (build levels, each with its model and reference)")
    cf.add_argument("--reference", metavar="REF",
                    help="reference modes: CSV (mode, frequency_hz, one column per "
                         "station) or UFF dataset 55 (.uff, .unv)")
    cf.add_argument("--tolerance", metavar="PERCENT",
                    help="largest frequency error accepted, percent (default 5)")
    cf.add_argument("--mac-threshold", metavar="X",
                    help="least MAC of a pair, 0 to 1 (default 0.8)")
    cf.add_argument("--json", action="store_true", help="one JSON object on stdout")
    cf.add_argument("--plot", metavar="FILE", help="write the MAC matrix (png, svg, pdf)")
    cf.set_defaults(func=cmd_confidence)

    up = sub.add_parser("update", help="model updating: adjust parameters so the paired "
                                       "frequencies match reference modes")
    up.add_argument("model", metavar="MODEL")
    up.add_argument("--reference", metavar="REF", required=True,
                    help="reference modes (CSV or UFF dataset 55, as for confidence)")
    up.add_argument("--vary", metavar="PATH", nargs="+", action="extend",
                    help="parameters to adjust, NAME.KEY (e.g. HP-LP.stiffness "
                         "GEN.inertia; repeatable)")
    up.add_argument("--shapes", action="store_true",
                    help="fit the mode shapes at the reference's stations too")
    up.add_argument("--tolerance", metavar="PERCENT",
                    help="frequency tolerance of the before/after verdicts (default 5)")
    up.add_argument("--mac-threshold", metavar="X",
                    help="least MAC of a pair, 0 to 1 (default 0.8)")
    up.add_argument("--json", action="store_true", help="one JSON object on stdout")
    up.add_argument("-o", "--output", metavar="FILE", help="write the updated model file")
    up.set_defaults(func=cmd_update)


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def _grid_points(text: str) -> int:
    v = _positive_int(text)
    if not 2 <= v <= 2001:
        raise argparse.ArgumentTypeError(f"expected 2 to 2001 points, got {v}")
    return v


def _points(text: str) -> int:
    from .io.excitation_file import MAX_POINTS

    v = _positive_int(text)
    if v > MAX_POINTS:
        raise argparse.ArgumentTypeError(f"at most {MAX_POINTS} speeds, got {v}")
    return v


def _modes(args) -> int:
    """``torsion modes``: lateral with ``--lateral`` (issue 14), else torsional."""
    from .rotor.cli import modes_dispatch

    return modes_dispatch(args, cmd_modes)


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
