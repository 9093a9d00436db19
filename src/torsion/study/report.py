"""Text, CSV and plot files of a study, for ``torsion study`` (formatting only)."""

from __future__ import annotations

from pathlib import Path

from .outputs import UNITS


def _unit(model, study, column: str) -> str:
    from .paths import parameter

    if column in study.paths:
        try:
            return parameter(model, column).unit_text
        except Exception:  # noqa: BLE001 - a unit is only a label here
            return ""
    for o in study.outputs:
        if o.name == column:
            return UNITS[o.quantity]
    return ""


def study_text(result, model) -> str:
    """The summary printed by ``torsion study`` for a Monte Carlo or grid study.

    Parameters
    ----------
    result : StudyResult
        The table.
    model : Model
        The nominal model (for the parameters' units).

    Returns
    -------
    str
    """
    s = result.study
    head = (f"Study {s.name!r} ({s.kind}, {len(result.table)} cases"
            + (f", seed {s.seed}" if s.kind == "monte_carlo" else "")
            + f") of model {model.name!r}: {result.where}, {result.elapsed:.1f} s")
    lines = [head]
    if result.resumed:
        lines.append(f"{result.resumed} case(s) read back from the output file, "
                     f"{len(result.table) - result.resumed} run now")
    lines.append("")
    width = max([len("column")] + [len(c) for c in result.columns]) + 2
    lines.append(f"{'column':<{width}}{'unit':<10}{'mean':>12}{'std':>12}{'p5':>12}"
                 f"{'p50':>12}{'p95':>12}{'min':>12}{'max':>12}")
    for c, st in result.summary().items():
        u = _unit(model, s, c)
        if not st.get("count"):
            lines.append(f"{c:<{width}}{u:<10}{'(no finite value)':>12}")
            continue
        lines.append(f"{c:<{width}}{u:<10}" + "".join(
            f"{st[k]:>12.5g}" for k in ("mean", "std", "p5", "p50", "p95", "min", "max")))
    if result.failures:
        i, msg = result.failures[0]
        lines.append("")
        lines.append(f"{len(result.failures)} case(s) failed (their outputs are nan); "
                     f"the first, case {i}: {msg[:160]}")
    lines += _notes(result)
    return "\n".join(lines)


def _notes(result) -> list:
    """``note (nominal model): ...`` lines of the result's notes."""
    return [f"note (nominal model): {n}" for n in getattr(result, "notes", ())]


def optimise_text(result, model) -> str:
    """The summary printed by ``torsion study`` for an optimise study.

    Parameters
    ----------
    result : OptimiseResult
        The optimum.
    model : Model
        The nominal model.

    Returns
    -------
    str
    """
    from .paths import get

    s = result.study
    o = s.objective
    u = UNITS[o.quantity]
    at = f" at {o.at}" if o.at else ""
    lines = [f"Optimisation {s.name!r} of model {model.name!r}: {s.method}, then "
             f"Nelder-Mead; {result.evaluations} evaluations, {result.elapsed:.1f} s",
             f"minimise {o.quantity}{at}: {result.objective:.6g} {u} (nominal "
             f"{result.nominal_objective:.6g} {u}; global stage {result.global_objective:.6g})",
             "best:"]
    for p, v in result.best.items():
        unit = _unit(model, s, p)
        lines.append(f"  {p} = {v:.6g} {unit} (nominal {get(model, p):.6g}, "
                     f"x {v / get(model, p):.4g})" if get(model, p) else
                     f"  {p} = {v:.6g} {unit}")
    if result.outputs:
        lines.append("outputs at the best: " + ", ".join(
            f"{k} = {v:.6g} {_unit(model, s, k)}" for k, v in result.outputs.items()))
    lines += _notes(result)
    return "\n".join(lines)


def write_best_csv(result, path) -> Path:
    """Write the optimum as a one-row CSV: every parameter path, ``objective`` and every
    output (``repr`` numbers).

    Parameters
    ----------
    result : OptimiseResult
        The optimum.
    path : str or pathlib.Path
        The file.

    Returns
    -------
    pathlib.Path
    """
    p = Path(path)
    if p.parent and not p.parent.exists():
        p.parent.mkdir(parents=True, exist_ok=True)
    cols = [*result.best, "objective", *result.outputs]
    vals = [*result.best.values(), result.objective, *result.outputs.values()]
    p.write_text(",".join(cols) + "\n" + ",".join(repr(float(v)) for v in vals) + "\n",
                 encoding="utf-8")
    return p


def save_study_plots(model, result, directory) -> list:
    """Write the variability plots of a finished Monte Carlo or grid study into a
    directory: ``campbell-bands.png`` (when the model has a sweep and orders),
    ``response-bands-NAME.png`` for each peak output, ``tornado-mode-N.png`` for each
    frequency output's mode (mode 1 without one).

    Parameters
    ----------
    model : Model
        The nominal model.
    result : StudyResult
        The table.
    directory : str or pathlib.Path
        Created if missing.

    Returns
    -------
    list of pathlib.Path
    """
    from ..errors import TorsionError
    from ..plot._mpl import save
    from ..plot.study import plot_campbell_bands, plot_response_bands, plot_tornado
    from .variability import campbell_bands, response_bands, tornado

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if model.operating is not None:
        try:
            bands = campbell_bands(model, result)
        except TorsionError:
            bands = None
        if bands is not None:
            p = out / "campbell-bands.png"
            save(plot_campbell_bands(bands), p)
            written.append(p)
    for o in result.study.outputs:
        if o.quantity in ("peak_angle", "peak_torque", "peak_stress"):
            p = out / f"response-bands-{_safe(o.name)}.png"
            save(plot_response_bands(response_bands(model, result, o.name)), p)
            written.append(p)
    modes = sorted({o.mode for o in result.study.outputs if o.quantity == "frequency"}) or [1]
    for m in modes:
        t = tornado(model, result.study, m)
        if t.rows:
            p = out / f"tornado-mode-{m}.png"
            save(plot_tornado(t), p)
            written.append(p)
    return written


def _safe(name: str) -> str:
    import re

    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name) or "output"
