"""Report sections of the analyses: forced response, stresses against limits and the
verdict table (and the note that stands in for a Campbell diagram a model cannot have).

Each section is built from the public analysis functions; a section whose input the
model lacks (no excitation, no operating speeds, no limits) says so instead of failing.
"""

from __future__ import annotations

import html

import numpy as np

from ..analysis.pipeline import Analysis, analysis_of
from ..errors import AnalysisError
from ..model.model import Model
from ..units import RPM
from .elements import Section, figure_html, table_html
from .elements import note as _note


# ----------------------------------------------------------------- computations
def forced_response(model: Model | Analysis):
    """The forced response of ``model`` over its operating sweep.

    Parameters
    ----------
    model : Model or Analysis
        A model with ``[operating]`` and ``[[excitation]]`` (or its analysis, which
        computes the response once: :meth:`torsion.Analysis.response`).

    Returns
    -------
    (ResponseResult or None, str)
        The response, or None and the reason there is none.
    """
    analysis = analysis_of(model)
    model = analysis.model
    if not model.excitations:
        return None, ("The model has no [[excitation]], so no forced response, stresses "
                      "or verdicts were computed.")
    if model.operating is None:
        return None, ("The model has no [operating] sweep, so no forced response, stresses "
                      "or verdicts were computed.")
    from ..excitation import evaluate

    probe = evaluate(model, analysis.system, model.operating.speed_grid()[:1])
    if np.asarray(probe.orders).size == 0:
        return None, ("The model's excitation has no periodic orders, so no forced "
                      "response was computed.")
    try:
        return analysis.response(), ""
    except AnalysisError as exc:
        return None, f"No forced response: {exc}"


def campbell_placeholder(model: Model) -> Section:
    """The "Campbell diagram" section of a model that cannot have one, saying why.

    Parameters
    ----------
    model : Model
        The model (without ``[operating]`` or ``[[excitation]]``).

    Returns
    -------
    Section
    """
    if model.operating is None:
        why = ("The model has no [operating] speeds, so no Campbell diagram was drawn.")
    else:
        why = "No Campbell diagram was drawn."
    if not model.excitations:
        why = ("The model has no [operating] speeds and [[excitation]] orders, so no "
               "Campbell diagram was drawn." if model.operating is None else
               "The model has no [[excitation]], so no Campbell diagram was drawn.")
    return Section("campbell", "Campbell diagram", _note(why))


def response_section(model: Model | Analysis, response, all_speeds: bool = False) -> Section:
    """Response curves per order and synthesised: angles, torques and stresses.

    Parameters
    ----------
    model : Model or Analysis
        The model (its angle limits choose the stations shown), or its analysis.
    response : ResponseResult or None
        The forced response (None: a note).
    all_speeds : bool, optional
        True: speeds below the operating range also set the vertical scale.

    Returns
    -------
    Section
    """
    title = "Forced response (per order and synthesised)"
    analysis = analysis_of(model)
    model = analysis.model
    if response is None:
        return Section("response", title, _note("No forced response."))
    speeds = np.asarray(response.speeds_rpm)
    low = _judged_from(model, speeds, all_speeds)
    parts = []
    stations = _stations_to_show(model, response)
    ang = response.synthesis("angle").amplitude
    vib = _vibratory_synthesis(analysis, response)
    for s in stations:
        i = list(response.stations).index(s)
        extra = None if vib is None else (vib[:, i], "synthesised, vibratory (no rolling)")
        parts.append(_curve_fig(speeds, response.orders, response.angle[:, :, i], ang[:, i],
                                180 / np.pi, "angle amplitude (deg)",
                                f"angle at {s}", low, extra))
    tq = response.synthesis("torque").amplitude
    st = response.synthesis("stress").amplitude
    shown = _elements_to_show(model, response, tq)
    for e in shown:
        name = response.elements[e]
        stress = np.asarray(response.stress)[:, :, e]
        if np.all(np.isnan(stress)):
            parts.append(_curve_fig(speeds, response.orders, response.torque[:, :, e],
                                    tq[:, e], 1e-3, "torque amplitude (kN·m)",
                                    f"dynamic torque in {name}", low))
        else:
            parts.append(_curve_fig(speeds, response.orders, stress, st[:, e], 1e-6,
                                    "shear stress amplitude (MPa)",
                                    f"shear stress in {name} (with SCF)", low))
    if len(shown) < len(response.elements):
        parts.append(_note(f"{len(response.elements) - len(shown)} more elements not "
                           f"plotted (the {MAX_ELEMENT_PLOTS} shown: those with limits, "
                           "then the largest synthesised torques)."))
    below = ("" if low is None else
             f" Speeds below the operating range ({low:.0f} rpm, shaded) are shown but do "
             "not set the vertical scale or any verdict.")
    rolling = ("" if vib is None else
               " Dashed: the synthesised vibratory angle, without the rolling (rigid-body) "
               "part of the free train (docs/criteria.md).")
    body = (_note(f"{len(speeds)} speeds from {speeds.min():.0f} to {speeds.max():.0f} rpm, "
                  f"{len(response.orders)} orders; synthesised = half the peak-to-peak of "
                  "the waveform summed over all orders with their phases." + below
                  + rolling)
            + "".join(_note(f"Note: {n}.") for n in getattr(response, "notes", ()))
            + "".join(parts))
    return Section("response", title, body)


MAX_ELEMENT_PLOTS = 12
"""At most this many element curves in the response section."""


def _elements_to_show(model, response, torque_amplitude) -> list[int]:
    names = list(response.elements)
    limited = [names.index(lim.element) for lim in model.limits
               if getattr(lim, "element", None) in names]
    order = list(dict.fromkeys(limited))
    a = np.asarray(torque_amplitude, dtype=float).reshape(-1, len(names))
    peak = np.where(np.isfinite(a), a, 0.0).max(axis=0, initial=0.0)
    order += [int(i) for i in np.argsort(-peak) if int(i) not in order]
    return sorted(order[:MAX_ELEMENT_PLOTS])


def _stations_to_show(model, response) -> list[str]:
    from ..criteria import AngleLimit

    named = [lim.at for lim in model.limits if isinstance(lim, AngleLimit)]
    names = list(dict.fromkeys(named)) or [model.train.reference_station]
    return [n for n in names if n in list(response.stations)]


def _judged_from(model, speeds, all_speeds: bool = False):
    """The operating range's low edge (rpm) if speeds of the sweep lie below it."""
    op = getattr(model, "operating", None)
    if all_speeds or op is None or op.range is None:
        return None
    lo = float(op.range[0] / RPM)
    return lo if np.any(np.asarray(speeds) < lo) and np.any(np.asarray(speeds) >= lo) \
        else None


def _vibratory_synthesis(analysis, response):
    """Synthesised vibratory angle of every station, or None (no rigid-body mode)."""
    from ..criteria.angle import angle_parts, rigid_body_modes, synthesised_angles, system_of

    train = analysis.model.train
    try:
        if rigid_body_modes(analysis.system).shape[1] == 0:
            return None
        system_of(response, train, analysis.system)
        vib = angle_parts(response, train)[1]
    except AnalysisError:
        return None
    return synthesised_angles(response, vib)


def _curve_fig(speeds, orders, per_order, synth, factor, ylabel, title, low=None,
               extra=None) -> str:
    from ..plot.curves import plot_order_curves

    fig = plot_order_curves(speeds, orders, per_order, synth, factor=factor, ylabel=ylabel,
                            title=title)
    ax = fig.axes[0]
    if extra is not None:
        ax.plot(speeds, np.asarray(extra[0]) * factor, "--", color="0.35", lw=1.6,
                label=extra[1])
    if low is not None:
        _scale_to(ax, speeds, per_order, synth, factor, low, extra)
    if extra is not None or low is not None:
        # beside the axes: the curves are not hidden under the legend
        fig.set_size_inches(10, 4)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return figure_html(fig, title)


def _scale_to(ax, speeds, per_order, synth, factor, low, extra=None) -> None:
    """Vertical scale from the speeds at and above ``low`` (rpm); shade those below."""
    on = np.asarray(speeds) >= low - 1e-9 * max(1.0, low)
    ys = [np.abs(np.asarray(per_order))[on] * factor]
    if synth is not None:
        ys.append(np.asarray(synth, dtype=float)[on] * factor)
    if extra is not None:
        ys.append(np.asarray(extra[0], dtype=float)[on] * factor)
    y = np.concatenate([np.ravel(v) for v in ys])
    y = y[np.isfinite(y) & (y > 0)]
    if y.size:
        top = float(y.max())
        ax.set_yscale("log" if top / float(np.median(y)) > 1e3 else "linear")
        if ax.get_yscale() == "log":
            bottom = max(float(y.min()), top * 1e-4)
            ax.set_ylim(bottom / 1.5, top * 1.5)
        else:
            ax.set_ylim(0, 1.1 * top)
    ax.axvspan(float(np.min(speeds)), low, color="0.85", alpha=0.6, lw=0, zorder=0)


def assessed(model: Model | Analysis, response, all_speeds: bool = False, campbell=None):
    """Every check of the model: Campbell margins and limits (``torsion.criteria.assess``).

    Parameters
    ----------
    model : Model or Analysis
        The model (or its analysis: :meth:`torsion.Analysis.verdicts`, the Campbell
        result computed once).
    response : ResponseResult or None
        Its forced response (None: only the separation margins).
    all_speeds : bool, optional
        Judge limits without a ``range`` over the whole sweep.
    campbell : CampbellResult, optional
        The Campbell result to take the margins from (default: computed).

    Returns
    -------
    Verdicts
    """
    speeds = "sweep" if all_speeds else None
    if isinstance(model, Analysis) and campbell is None and model.speeds == speeds:
        return model.verdicts(False if response is None else response)
    from ..criteria import assess

    model = analysis_of(model).model
    return assess(model, response, campbell=campbell, speeds=speeds)


def overall_section(model: Model, verdicts, response=None) -> Section:
    """The opening section: the overall result (PASS/FAIL, n of m checks) and the worst
    items.

    Parameters
    ----------
    model : Model
        The model (to say what was not assessed).
    verdicts : torsion.criteria.Verdicts
        Every check (:func:`assessed`).
    response : ResponseResult, optional
        The forced response (None: says the limits were not assessed).

    Returns
    -------
    Section
    """
    title = "Overall verdict"
    missing = []
    if model.limits and response is None:
        missing.append("the [[limit]] tables were not assessed (no forced response)")
    if not verdicts.rows:
        why = ("Nothing was assessed: the model has no [[limit]] tables and no Campbell "
               "separation margins ([operating] range with excitation orders).")
        if missing:
            why = "Nothing was assessed: " + "; ".join(missing) + "."
        return Section("overall", title, _note(why))
    n, m = len(verdicts.failed), len(verdicts.rows)
    head = (f"<p class='verdict-banner pass'>PASS — all {m} checks pass.</p>" if n == 0 else
            f"<p class='verdict-banner fail'>FAIL — {n} of {m} checks fail.</p>")
    kinds = _check_counts(verdicts)
    worst = verdicts.worst(5)
    label = "Worst items" if n else "Closest to their limits"
    body = (head + _note("Checks: " + ", ".join(f"{k} {c}" for k, c in kinds.items())
                         + ". Speeds below the operating range are not judged unless a "
                         "limit asks (docs/criteria.md).")
            + f"<h3>{label}</h3>" + verdict_table_html(type(verdicts)(verdicts.model,
                                                                      tuple(worst))))
    if missing:
        body += _note("Note: " + "; ".join(missing) + ".")
    return Section("overall", title, body)


def _check_counts(verdicts) -> dict:
    """Number of rows of each kind of check, in table order."""
    out: dict = {}
    for r in verdicts.rows:
        k = _kind(r)
        out[k] = out.get(k, 0) + 1
    return out


def _kind(r) -> str:
    c = r.criterion
    for word, kind in (("separation margin", "separation margins"),
                       ("twist", "twists"), ("angle", "angles"), ("heat", "heat"),
                       ("coupling", "couplings"), ("gear", "gears"),
                       ("IACS", "class-rule stresses")):
        if word in c:
            return kind
    return "stresses"


def limits_sections(model: Model | Analysis, response, verdicts=None) -> list[Section]:
    """"Stresses against limits" (plots) and "Verdicts" (the table of every check).

    Parameters
    ----------
    model : Model or Analysis
        The model and its ``limits`` (or its analysis).
    response : ResponseResult or None
        The forced response (None: the limits are listed, not assessed).
    verdicts : torsion.criteria.Verdicts, optional
        Every check (default: :func:`assessed` of the model and response).

    Returns
    -------
    list of Section
    """
    if verdicts is None:
        verdicts = assessed(model, response)
    model = analysis_of(model).model
    table = (verdict_table_html(verdicts) if verdicts.rows else "")
    overall = ("" if not verdicts.rows else
               "<p class='pass'>All checks pass.</p>" if verdicts.passed else
               f"<p class='fail'>{len(verdicts.failed)} of {len(verdicts)} checks fail.</p>")
    if not model.limits:
        msg = _note("The model has no [[limit]] tables, so no stress, angle or other limit "
                    "was assessed (see docs/model-format-limits.md).")
        return [Section("limits", "Stresses and amplitudes against limits", msg),
                Section("verdicts", "Verdicts: every check", overall + table + msg)]
    configured = "<h3>Limits in the model</h3>" + table_html(
        ["type", "applies to", "settings (SI; speeds in rpm)"],
        [[lim.type, _target(lim), _settings(lim)] for lim in model.limits], left=3)
    if response is None:
        msg = _note("Limits are configured but there is no forced response to assess.")
        return [Section("limits", "Stresses and amplitudes against limits",
                        msg + configured),
                Section("verdicts", "Verdicts: every check", overall + table + msg)]
    figs = "".join(figure_html(v.plot(), f"{v.item}: {v.criterion}")
                   for v in verdicts.rows if v.series)
    return [Section("limits", "Stresses and amplitudes against limits", configured + figs),
            Section("verdicts", "Verdicts: every check", overall + table)]


def _target(lim) -> str:
    if getattr(lim, "between", None):
        return " to ".join(lim.between)
    for key in ("at", "element", "gear"):
        if getattr(lim, key, None):
            return str(getattr(lim, key))
    return "-"


def _settings(lim) -> str:
    from dataclasses import fields

    out = []
    for f in fields(lim):
        if f.name in ("at", "element", "gear", "between"):
            continue
        v = getattr(lim, f.name)
        if v is None or v == "":
            continue
        if f.name == "range":
            out.append(f"range={v[0] / RPM:.6g}-{v[1] / RPM:.6g} rpm")
        elif f.name == "rated_speed":
            out.append(f"rated_speed={v / RPM:.6g} rpm")
        else:
            out.append(f"{f.name}={v:.6g}" if isinstance(v, float) else f"{f.name}={v}")
    return ", ".join(out)


def verdict_table_html(verdicts) -> str:
    """The verdict table with display units and pass/fail colouring.

    Parameters
    ----------
    verdicts : torsion.criteria.Verdicts
        The rows.

    Returns
    -------
    str
        An HTML table.
    """
    from ..plot.criteria import display

    rows = []
    for r in verdicts.rows:
        lim, unit = display(r.limit, r.unit)
        worst, _ = display(r.worst, r.unit)
        extra = _detail(r)
        if r.extras.get("barred_ranges_rpm"):
            extra = "barred: " + ", ".join(f"{lo:.0f}-{hi:.0f} rpm"
                                           for lo, hi in r.extras["barred_ranges_rpm"])
        if r.extras.get("assessed") is False:
            extra = "no speed assessed"
        rows.append([r.item, r.criterion, _fmt(lim), _fmt(worst), unit,
                     "-" if r.speed_rpm is None else f"{r.speed_rpm:.0f}",
                     _fmt(r.margin_percent, 3), extra, _pf(r.passed)])
    return _verdict_like_table(["item", "criterion", "limit", "worst", "unit", "at rpm",
                                "margin %", "detail", "verdict"], rows)


def _detail(r) -> str:
    """The detail column: order, rolling/vibratory split, separation side, speeds judged."""
    x = r.extras
    out = []
    if x.get("check") == "minimum":
        out.append(f"{x.get('side', '')} the range" if x.get("side") != "inside"
                   else "inside the range")
        if x.get("relative_strength") is not None:
            out.append(f"rel. strength {x['relative_strength']:.2f}")
    elif x.get("order") is not None:
        out.append(f"order {x['order']:g}")
    parts = x.get("at_worst")
    if parts and "rolling" in parts:
        out.append(f"rolling {np.degrees(parts['rolling']):.3g} deg, vibratory "
                   f"{np.degrees(parts['vibratory']):.3g} deg there")
    if x.get("part") == "absolute" and x.get("vibratory_worst") is not None:
        out.append(f"worst vibratory {np.degrees(x['vibratory_worst']):.3g} deg at "
                   f"{x['vibratory_speed_rpm']:.0f} rpm")
    if x.get("speeds") == "operating range" and x.get("range_rpm"):
        lo, hi = x["range_rpm"]
        out.append(f"judged {lo:.0f}-{hi:.0f} rpm (operating range)")
    return "; ".join(out)


def _fmt(x, digits=4) -> str:
    return "-" if x is None or not np.isfinite(x) else f"{x:.{digits}g}"


def _pf(ok) -> str:
    return "pass" if ok else "FAIL"


def _verdict_like_table(header, rows) -> str:
    head = "".join(f'<th class="l">{html.escape(str(h))}</th>' for h in header)
    body = []
    for r in rows:
        cells = []
        for v in r:
            s = html.escape(str(v))
            if s in ("pass", "FAIL"):
                cells.append(f'<td class="{"pass" if s == "pass" else "fail"} l">{s}</td>')
            else:
                cells.append(f'<td class="l">{s}</td>')
        cls = "" if "FAIL" not in [str(v) for v in r] else ' class="failrow"'
        body.append(f"<tr{cls}>{''.join(cells)}</tr>")
    return (f'<table class="verdicts"><thead><tr>{head}</tr></thead>'
            f"<tbody>{''.join(body)}</tbody></table>")


def analysis_sections(model: Model | Analysis, response=None, verdicts=None,
                      all_speeds: bool = False) -> list[Section]:
    """Forced response, limits and verdict sections of a model (the excitation and
    Campbell sections come from :mod:`torsion.report.excitation_sections`).

    Parameters
    ----------
    model : Model or Analysis
        The model, or its analysis (whose response and verdicts are reused).
    response : ResponseResult, optional
        A forced response to use (default: computed from the model, if it can be).
    verdicts : torsion.criteria.Verdicts, optional
        Every check (default: :func:`assessed`).
    all_speeds : bool, optional
        Speeds below the operating range also set scales (and, without ``verdicts``,
        verdicts).

    Returns
    -------
    list of Section
    """
    analysis = analysis_of(model, speeds="sweep" if all_speeds else None)
    if response is None:
        response, why = forced_response(analysis)
    else:
        why = ""
    if verdicts is None:
        verdicts = assessed(analysis, response, all_speeds)
    sections = []
    resp = response_section(analysis, response, all_speeds)
    if response is None:
        resp = Section(resp.id, resp.title, _note(why))
    sections.append(resp)
    sections.extend(limits_sections(analysis, response, verdicts))
    return sections
