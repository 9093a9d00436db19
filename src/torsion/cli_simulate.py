"""``torsion simulate``: the command of the time-domain transients (split from
:mod:`torsion.cli_commands`; :mod:`torsion.cli` re-exports it)."""

from __future__ import annotations

import sys
from pathlib import Path

from .cli_commands import LARGE_MODEL_STATIONS, _emit_json, _load
from .errors import TorsionError

#: Outputs of ``torsion simulate`` larger than this many values (samples x columns), or
#: of a model of more than :data:`LARGE_MODEL_STATIONS` stations, hold by default only
#: the reference station, the station that vibrates most and the element with the
#: largest peak torque (``--station``/``--element`` choose, ``--all`` keeps everything):
#: the JSON of 10^5 stations x 10^4 samples would be about 40 GB.
LARGE_SIMULATION_VALUES = 2_000_000


def cmd_simulate(args) -> int:
    """``torsion simulate``: time-domain simulation of one ``[[scenario]]``.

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
    from .analysis.transient.orders import _cycle
    from .cli_options import order_list, tolerance

    model = _load(args.model)
    # every option is checked before the (possibly long) run
    orders = None if args.orders is None else order_list(args.orders, "--orders")
    if orders is not None:
        c = _cycle(orders, "option --orders")
        if args.revolutions is not None and args.revolutions % c:
            raise TorsionError(f"option --revolutions {args.revolutions}: the orders "
                               f"{args.orders} repeat every {c} revolutions; give a "
                               f"multiple of {c}")
    elif args.revolutions is not None:
        raise TorsionError("--revolutions sets the order-cut windows: give --orders with it")
    opts = {"method": args.method}
    if args.rtol is not None:
        opts["rtol"] = tolerance(args.rtol, "--rtol")
    if args.atol is not None:
        opts["atol"] = tolerance(args.atol, "--atol")
    if getattr(args, "damping_frequency", None) is not None:
        opts["damping_frequency"] = tolerance(args.damping_frequency, "--damping-frequency")
    if args.output is not None and Path(args.output).suffix.lower() not in (".csv", ".npz"):
        raise TorsionError(f"-o {args.output}: the time histories are written as .csv or "
                           ".npz; give FILE.csv or FILE.npz")
    analysis = Analysis(model)
    scenario = analysis.scenario(args.scenario, "--scenario")
    system = analysis.system
    from .analysis.transient.orders import _indices

    _indices(system.stations, args.station, "station")
    _indices(system.element_names, args.element, "element")
    opts["progress"] = not args.json and sys.stderr.isatty()
    result = analysis.simulate(scenario, **opts)

    stations, elements, note = _simulation_items(result, args)
    cuts = None
    if orders is not None:
        cuts = result.order_cuts(orders, stations=stations, elements=elements,
                                 revolutions=args.revolutions, where="option --orders")
    written = []
    if args.output:
        written.append(str(result.write(args.output, stations, elements, cuts)))
    if args.plot:
        written += _simulation_plots(result, args.plot, stations, elements, cuts, analysis)
        if getattr(result, "lateral", None) is not None:  # a coupled rotor run
            from .plot.rotor_transient import save_coupled_plots

            written += [f"{p} ({what})" for p, what in save_coupled_plots(result,
                                                                          args.plot)]
    if args.json:
        if note:
            print(f"torsion: note: {note}", file=sys.stderr)
        _emit_json(result.to_json(stations, elements, cuts))
        return 0
    print(simulation_text(result, cuts))
    if note:
        print(f"\n{note}")
    for p in written:
        print(f"written: {p}")
    return 0


def _simulation_plots(result, directory, stations, elements, cuts, analysis) -> list:
    """Write the plots of ``torsion simulate --plot DIR``; what each file shows."""
    from .analysis.transient.orders import order_spectrum, steady_state_response
    from .plot.transient import save_transient_plots

    response, why, spectrum = None, "", None
    if cuts is not None:
        response, why = steady_state_response(analysis, cuts)
        item = (cuts.elements[0] if cuts.elements else
                cuts.stations[0] if cuts.stations else None)
        if cuts.elements:
            import numpy as np

            item = cuts.elements[int(np.argmax(np.max(cuts.element_amplitude,
                                                      axis=(0, 1))))]
        if item is not None:
            spectrum = order_spectrum(result, item,
                                      max_order=max(12.0, 1.5 * float(max(cuts.orders))))
    try:
        natural_hz = [float(f) for f in analysis.modes().frequency_hz]
    except TorsionError:  # modes refused (e.g. no elastic mode): no mode lines
        natural_hz = []
    return [f"{p} ({what})" for p, what in save_transient_plots(
        result, directory, stations=stations, elements=elements, cuts=cuts,
        response=response, why=why, spectrum=spectrum, natural_hz=natural_hz)]


def _simulation_items(result, args):
    """The stations and elements of the outputs (None: all) and a note when a large
    output was cut down: ``--station``/``--element`` replace the default of their kind;
    the default is every item, or for a large output the prominent ones."""
    chosen_st, chosen_el = args.station, args.element
    n_st, n_el, n_t = len(result.stations), len(result.elements), len(result.time_s)
    small = (n_st <= LARGE_MODEL_STATIONS
             and (2 * n_st + n_el) * n_t <= LARGE_SIMULATION_VALUES)
    if args.all_items or small:
        return chosen_st, chosen_el, ""
    st, el = result.prominent(1, 1)
    parts = []
    if chosen_st is None:
        chosen_st = st
        parts.append("the stations " + ", ".join(map(repr, st)))
    if chosen_el is None:
        chosen_el = el
        parts.append("the element " + ", ".join(map(repr, el)))
    note = ""
    if parts:
        note = (f"{n_st} stations, {n_el} elements x {n_t} samples: the outputs hold "
                + " and ".join(parts) + " (peaks: every element); --station NAME / "
                "--element NAME choose, --all keeps every one")
    return chosen_st, chosen_el, note


def simulation_text(result, cuts=None, *, rows: int = 12) -> str:
    """The text of ``torsion simulate``: run, energy balance, peak torques, order cuts.

    Parameters
    ----------
    result : TransientResult
        The simulation.
    cuts : OrderCuts, optional
        Order cuts: the largest amplitude of each order and item, and its speed.
    rows : int, optional
        Elements listed in the peak-torque table (largest first).

    Returns
    -------
    str
    """
    import numpy as np

    from .analysis.transient.orders import order_key
    from .units import RPM

    t = np.asarray(result.time_s, float)
    sv = result.solver
    r = list(result.stations).index(result.reference_station)
    w = np.asarray(result.speed_rad_s, float)[:, r]
    out = [f"Simulation of scenario {result.scenario!r}: {t[0]:g} to {t[-1]:g} s, "
           f"{t.size} samples"
           + (f" at {1.0 / (t[1] - t[0]):.6g} Hz" if t.size > 1 else ""),
           f"solver {sv.get('method', '?')}: {sv.get('steps', '?')} steps, "
           f"{sv.get('rejected_steps', '?')} rejected; rtol {sv.get('rtol', '?')}, "
           f"atol {sv.get('atol', '?')}",
           *([("damping reference frequencies (Hz): " + ", ".join(
               f"{k} {v:.5g}" for k, v in result.solver_stats["damping_reference_hz"].items()))]
             if getattr(result, "solver_stats", {}).get("damping_reference_hz") else []),
           f"reference station {result.reference_station!r}: {w[0] / RPM:.6g} rpm at the "
           f"start, {w[-1] / RPM:.6g} rpm at the end ({w.min() / RPM:.6g} to "
           f"{w.max() / RPM:.6g} rpm)"]
    e = result.energy
    if e:
        through = max(abs(e.get("input_j", 0.0)), abs(e.get("kinetic_j", 0.0))
                      + abs(e.get("strain_j", 0.0)) + abs(e.get("dissipated_j", 0.0)))
        rel = (f" ({abs(e.get('residual_j', 0.0)) / through:.2g} of the throughput)"
               if through > 0 else "")
        out.append("energy (J): " + ", ".join(
            f"{k.removesuffix('_j')} {float(v):.6g}" for k, v in e.items()) + rel)
    peaks = result.peaks()
    if peaks:
        out.append("")
        width = max(8, max(len(n) for n in peaks) + 2)
        out.append(f"{'element':<{width}}{'max N m':>13} {'at s':>10} {'min N m':>13} "
                   f"{'at s':>10}")
        big = sorted(peaks, key=lambda n: -max(abs(peaks[n]["max_n_m"]),
                                               abs(peaks[n]["min_n_m"])))
        for n in big[:rows]:
            p = peaks[n]
            out.append(f"{n:<{width}}{p['max_n_m']:>13.6g} {p['max_time_s']:>10.4g} "
                       f"{p['min_n_m']:>13.6g} {p['min_time_s']:>10.4g}")
        if len(big) > rows:
            out.append(f"({len(big) - rows} more elements: --json gives every peak)")
    if getattr(result, "lateral", None) is not None:
        out += _lateral_text(result.lateral)
    if cuts is not None:
        out.append("")
        out.append(f"order cuts ({cuts.window} windows of {cuts.revolutions} revolutions, "
                   f"{len(cuts.speed_rpm)} windows, {cuts.speed_rpm.min():.6g} to "
                   f"{cuts.speed_rpm.max():.6g} rpm): largest amplitude and its speed")
        items = ([(n, "rad", cuts.station_amplitude[:, :, j])
                  for j, n in enumerate(cuts.stations)]
                 + [(n, "N m", cuts.element_amplitude[:, :, j])
                    for j, n in enumerate(cuts.elements)])
        for n, unit, amp in items[:rows]:
            i = np.argmax(amp, axis=0)
            out.append(f"  {n} ({unit}): " + "; ".join(
                f"order {order_key(o)} {amp[i[k], k]:.4g} @ {cuts.speed_rpm[i[k]]:.5g} rpm"
                for k, o in enumerate(cuts.orders)))
        if len(items) > rows:
            out.append(f"  ({len(items) - rows} more items: --json gives every cut)")
    return "\n".join(out)


def _lateral_text(lat) -> list:
    """The lines of a coupled rotor run: largest radii, criticals, torsional measure."""
    import numpy as np

    out = ["", f"lateral (start-up to {lat.start_up_end_s:.4g} s): largest geometric-centre "
           "radius of each station"]
    big = np.max(lat.radius_m, axis=0) if lat.radius_m.size else []
    out.append("  " + ", ".join(f"{s} {1e3 * r:.4g} mm" for s, r in zip(lat.stations, big,
                                                                         strict=True)))
    for c in lat.criticals:
        out.append(f"  critical of {c['station']}: {c['speed_rad_s']:.5g} rad/s, radius "
                   f"{1e3 * c['radius_m']:.4g} mm")
    out.append("torsional vibration velocity (range of the speed relative to the drive, "
               "rad/s): start-up / after it")
    for s, m in lat.torsional_velocity_range_rad_s.items():
        a, b = m["start_up"], m["steady"]
        out.append(f"  {s}: {'-' if a is None else f'{a:.4g}'} / "
                   f"{'-' if b is None else f'{b:.4g}'}")
    return out
