"""Campbell (interference) diagram: natural frequencies against speed, excitation
orders, critical speeds and separation margins.

For a linear train the natural frequencies do not depend on speed, so mode ``m`` is a
horizontal line ``f_m`` and order ``n`` (of the reference speed) a ray ``f = n N / 60``
(``N`` in rpm).  They cross at the critical speed ``N_c = 60 f_m / n``.  A
speed-dependent train can pass its frequencies on the speed grid instead
(``frequencies=``); crossings are then found by linear interpolation.

Strength of a crossing.  For mode shape ``phi`` (station angles, each in its own
shaft's rotation) and the complex order-``n`` torques ``T_s`` of every source at every
station at the critical speed, the modal excitation is the phase-vector sum
``|sum_s T_s phi_s|`` (Ker Wilson's "vector sum" of the phase diagram; Den Hartog,
*Mechanical Vibrations*, sec. 5.7), reported in N*m for the shape scaled to a largest
amplitude of 1 (``strength_n_m``).  An identical-cylinder minor order whose phasors
cancel along a node-free crank has a small strength; a misfire raises it.

Significance.  A crossing is judged by the vibratory torque it would cause at
resonance in each element, in the single-mode approximation with the same dynamic
magnifier ``Q = 1 / (2 zeta)`` in every mode (its common factor cancels)::

    torque_e = |k_e (phi_a - phi_b)_e| * |phi^T T_n| / (w_r^2 phi^T J phi)

(any scaling of ``phi``; ``resonant_torque_n_m_per_q`` is its largest over the
elements).  Each element's *reference* is its largest torque over the *train's*
crossings -- every order the sources make against every mode (up to 20) -- whose
critical speed lies from standstill to the top of the margin band ``N_max (1 +
margin)`` (to the top of the sweep without an operating range).
``relative_strength`` is the largest, over the elements, of the crossing's torque
over that element's reference, and ``element`` names the element.  So a soft
coupling's large resonant torque cannot mask a stiff crank's resonance: each shaft
is compared with the most that shaft sees.  Elements whose reference, referred to the
reference shaft (times the speed ratio, as power), is below :data:`ELEMENT_FLOOR`
(1e-3) of the largest element's are not used: no crossing loads them, and their
ratios would be round-off over round-off.  The reference set does not depend on where
the sweep starts, nor on the orders or mode count shown; a crossing above the band
can have a relative strength over 1.  A crossing is *significant* when its relative
strength is at least ``significance`` (default 0.02) and its modal excitation is
above :data:`EXCITATION_FLOOR` (1e-9) times the largest source harmonic at its speed,
so a mode the sources cannot excite is never significant; always, when no source
gives a strength (orders given by hand, or a typed order no source makes).

Separation margin (API 684 and API 617/618 practice).  With the operating
range ``[N_min, N_max]`` (reference shaft, rpm) and a critical speed ``N_c``::

    margin = (N_min - N_c) / N_min x 100   if N_c < N_min   (below the range)
    margin = (N_c - N_max) / N_max x 100   if N_c > N_max   (above the range)
    margin = 0                             inside the range

i.e. ``|N_c - N_op| / N_op x 100`` with ``N_op`` the nearer range edge.  A margin
passes when it is at least the required margin (``[operating] margin``, default 10 %).
Margins are listed for every crossing in the sweep and for every crossing in the
margin band ``N_min (1 - margin) .. N_max (1 + margin)`` even past the sweep's ends
(for a speed-independent train the critical speeds are exact, wherever they lie).
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError
from ..model.parts import GROUND
from ..units import RPM
from .campbell_result import (  # noqa: F401  (re-exported: public names of this module)
    ELEMENT_FLOOR,
    EXCITATION_FLOOR,
    ORDER_THRESHOLD,
    SIGNIFICANCE,
    CampbellResult,
    Crossing,
    Margin,
)
from .campbell_speed import absorber_note, crossing_modes, is_absorber_crossing, prepare


def separation_margin(critical_speed: float, operating_range) -> tuple[float, str]:
    """Separation margin of a critical speed from an operating range (API 684).

    Parameters
    ----------
    critical_speed : float
        rad/s (or any unit, the same as the range).
    operating_range : tuple of float
        ``(lo, hi)`` in the same unit.

    Returns
    -------
    (margin_percent, side) : tuple of float and str
        Percent of the nearer edge; side ``"below"``, ``"above"`` or ``"inside"``.

    Examples
    --------
    >>> separation_margin(976.0, (1500.0, 1500.0))[0]  # doctest: +ELLIPSIS
    34.93...
    """
    lo, hi = operating_range
    if critical_speed < lo:
        return (lo - critical_speed) / lo * 100.0, "below"
    if critical_speed > hi:
        return (critical_speed - hi) / hi * 100.0, "above"
    return 0.0, "inside"


def default_orders(model, system, speed: float, threshold: float = ORDER_THRESHOLD):
    """Orders the model's periodic sources produce, and their largest station amplitude.

    Parameters
    ----------
    model : Model
        Its ``excitations`` are evaluated.
    system : System
        Assembled train.
    speed : float
        Reference speed at which amplitudes are judged, rad/s.
    threshold : float, optional
        Keep orders whose largest station amplitude is at least this fraction of the
        largest of all.

    Returns
    -------
    (orders, strength) : numpy.ndarray and dict
    """
    from ..excitation.evaluation import evaluate

    load = evaluate(model, system, [speed])
    if len(load.orders) == 0:
        return np.zeros(0), {}
    amp = np.abs(load.torque[0]).max(axis=1)
    top = amp.max() if amp.size else 0.0
    if top <= 0:
        return np.zeros(0), {}
    keep = amp >= threshold * top
    return load.orders[keep], {float(o): float(a) for o, a in
                               zip(load.orders[keep], amp[keep], strict=True)}


def campbell(model, system=None, operating=None, *, orders=None, count: int | None = None,
             frequencies=None, significance: float = SIGNIFICANCE) -> CampbellResult:
    """Campbell diagram, critical speeds and separation margins of a model.

    Parameters
    ----------
    model : Model
        The model; its ``excitations`` give the orders and strengths, its
        ``operating`` the sweep, range and margin unless ``operating`` is given.
    system : System, optional
        ``assemble(model.train)`` (built if not given).
    operating : Operating, optional
        Overrides ``model.operating``.
    orders : sequence of float, optional
        Orders of the reference speed to show; default ``operating.orders``, else
        those the sources produce (above :data:`ORDER_THRESHOLD`).  A typed order
        within 0.1 % of a source's order is taken for it
        (:func:`torsion.excitation.evaluation.match_orders`).
    count : int, optional
        Number of lowest elastic modes (default: all, at most 20).
    frequencies : array_like, shape (n_speeds, n_modes), optional
        Speed-dependent natural frequencies on ``operating.speed_grid()``, rad/s
        (the mode shapes are still those of the linear train).  The sweep must then
        cover the margin band.  (A model with a pendulum absorber needs none: its
        frequencies are solved at each speed of the grid and each crossing's strength
        uses the mode shape at its own speed.)
    significance : float, optional
        Relative strength from which a crossing counts as significant.

    Returns
    -------
    CampbellResult

    Raises
    ------
    AnalysisError
        Without an operating sweep, or without any order.
    """
    from ..analysis.modal import natural_modes
    from ..assembly.system import assemble
    from ..excitation.evaluation import evaluate, match_orders

    if not 0.0 <= significance <= 1.0:
        raise AnalysisError(f"significance must be a fraction in [0, 1], got {significance}")
    op = operating if operating is not None else model.operating
    if op is None:
        raise AnalysisError("no speeds to analyse: add [operating] sweep = [\"0 rpm\", "
                            "\"... rpm\"] to the model or pass operating=Operating("
                            "sweep=(lo, hi)) (rad/s)")
    if system is None:
        system = assemble(model.train)
    speedy = None if frequencies is not None else prepare(model, system, op)
    standstill = system
    if speedy is not None:  # pendulum absorbers: per-speed frequencies (campbell_speed)
        op, system, per_speed, describe = speedy
    grid = op.speed_grid()
    rng = op.range
    top = rng[1] if rng is not None else op.sweep[1]
    has_src = any(getattr(type(s), "periodic", True) for s in model.excitations)
    o_src, strength = default_orders(model, system, top)
    src_all = evaluate(model, system, [top]).orders if has_src else np.zeros(0)
    if orders is None:
        orders = op.orders
    matching = []
    if orders is None:
        orders = o_src
    elif src_all.size:
        typed = np.asarray(orders, dtype=float)
        matched, nearest = match_orders(typed, src_all)
        matching = [{"typed": float(t), "order": None if np.isnan(m) else float(m),
                     "nearest_source_order": float(n)}
                    for t, m, n in zip(typed, matched, nearest, strict=True)]
        orders = np.where(np.isnan(matched), typed, matched)
    orders = np.unique(np.asarray(orders, dtype=float))
    unmatched = {g["typed"] for g in matching if g["order"] is None}
    has_lines = any(hasattr(s, "campbell_line") for s in model.excitations)
    if orders.size == 0 and not has_lines:
        raise AnalysisError("no excitation orders: add [[excitation]] sources or "
                            "[operating] orders = [...] to the model (or orders to the "
                            "operating conditions analysed)")
    n_el = max(1, system.n_dofs - system.rigid_body_count)
    if count is None:
        count = min(20, n_el)
    # the significance reference runs over all modes (up to 20) whatever ``count``
    modes = natural_modes(system, count=max(count, min(20, n_el)))
    nm = min(count, len(modes))
    if speedy is not None:
        frequencies, share = per_speed(nm)
    if frequencies is None:
        freq = np.tile(modes.omega[:nm], (len(grid), 1))
    else:
        freq = np.asarray(frequencies, dtype=float)
        if freq.shape != (len(grid), nm):
            raise AnalysisError(f"frequencies must have shape {(len(grid), nm)}, got "
                                f"{freq.shape}")
    band = None
    if rng is not None:
        band = (max(0.0, rng[0] * (1 - op.margin / 100)), rng[1] * (1 + op.margin / 100))
        if frequencies is not None and (band[0] < grid[0] or band[1] > grid[-1]):
            raise AnalysisError(
                "speed-dependent frequencies are known on the sweep only: widen the "
                f"sweep to cover the margin band {band[0] / RPM:.6g} to "
                f"{band[1] / RPM:.6g} rpm")
    ref_top = band[1] if band is not None else op.sweep[1]

    def listed(sp):
        in_sweep = grid[0] * (1 - 1e-12) <= sp <= grid[-1] * (1 + 1e-12)
        in_band = band is not None and band[0] * (1 - 1e-12) <= sp <= band[1] * (1 + 1e-12)
        return bool(in_sweep or in_band), bool(in_sweep)

    # crossings shown: (order, mode index, speed, frequency, in sweep)
    raw = []
    for n in orders:
        for m in range(nm):
            if frequencies is None:
                cand = [(modes.omega[m] / n, modes.omega[m])]
            else:
                cand = _crossings(grid, freq[:, m], n)
            for sp, fr in cand:
                show, in_sweep = listed(sp)
                if show:
                    raw.append((float(n), m, float(sp), float(fr), in_sweep))
    raw.sort(key=lambda c: (c[2], c[1]))
    # the sweep-independent reference set: every source order against every mode, from
    # standstill to the top of the margin band (of the sweep without a range)
    ref = []
    if has_src and src_all.size:
        if frequencies is None:
            om = modes.omega
            sp = om[None, :] / src_all[:, None]
            kk, mm = np.nonzero(sp <= ref_top * (1 + 1e-12))
            ref = [(float(src_all[k]), int(m), float(sp[k, m]), float(om[m]))
                   for k, m in zip(kk, mm, strict=True)]
        else:
            ref = [(float(n), m, s_, f_) for n in src_all for m in range(nm)
                   for s_, f_ in _crossings(grid, freq[:, m], n) if s_ <= ref_top]
    strengths = [None] * len(raw)
    torques = [None] * len(raw)
    rel = [None] * len(raw)
    sig = [True] * len(raw)
    names = [None] * len(raw)
    info = {"threshold": float(significance), "excitation_floor": EXCITATION_FLOOR,
            "element_floor": ELEMENT_FLOOR,
            "interval_rpm": [0.0, float(ref_top / RPM)], "reference": None,
            "element_references": {}}
    if src_all.size and raw:
        items = [(n, m, sp, fr) for n, m, sp, fr, _ in raw] + ref
        shapes_of, col_mode = modes, np.arange(len(modes))   # a column per mode
        if speedy is not None:   # a column per crossing: its shape at its own speed
            shapes_of = crossing_modes(standstill, items, nm)
            col_mode = np.array([it[1] for it in items], dtype=int)
        cols = (list(range(len(items))) if speedy is not None
                else [it[1] for it in items])
        st, torque, floor, gain = _modal_excitation(
            model, system, shapes_of,
            [(n, c, sp, fr) for (n, _m, sp, fr), c in zip(items, cols, strict=True)],
            src_all.size)
        # per-element resonant torque per unit Q: torque_{c,e} = gain_c * K[e, m_c]
        kt = np.abs(shapes_of.element_stiffness[:, None] * shapes_of.twist)
        ref_mode = np.array(cols[len(raw):], dtype=int)
        ref_gain = gain[len(raw):]
        at = {s_: i for i, s_ in enumerate(system.stations)}
        n_e = np.array([system.speed_ratio[at[e.to if e.from_ == GROUND else e.from_]]
                        for e in system.elements])
        best, load_em, e_ref, r_mode, e_mode = _per_element(kt, ref_mode, ref_gain,
                                                            speed=n_e)
        if ref:
            j = len(raw) + int(np.argmax(torque[len(raw):]))
            e_top = int(np.argmax(kt[:, cols[j]]))
            info["reference"] = {"mode": items[j][1] + 1, "order": items[j][0],
                                 "speed_rpm": items[j][2] / RPM,
                                 "resonant_torque_n_m_per_q": float(torque[j]),
                                 "element": modes.elements[e_top]}
        used = set()
        for i, (n, _m, _sp, _fr, _) in enumerate(raw):
            if n in unmatched:  # no source makes it: checked like a hand-given order
                continue
            m = cols[i]
            strengths[i] = float(st[i])
            torques[i] = float(torque[i])
            rel[i] = float(gain[i] * r_mode[m]) if r_mode[m] > 0 else 0.0
            if r_mode[m] > 0:
                names[i] = modes.elements[int(e_mode[m])]
                used.add(int(e_mode[m]))
            sig[i] = bool(st[i] > floor[i] and rel[i] >= significance)
        for e in sorted(used):
            mm = int(np.argmax(load_em[e]))
            j = len(raw) + int(best[mm])
            info["element_references"][modes.elements[e]] = {
                "mode": int(col_mode[mm]) + 1, "order": items[j][0], "speed_rpm": items[j][2] / RPM,
                "resonant_torque_n_m_per_q": float(e_ref[e])}
    if speedy is not None:
        info["absorbers"] = describe(share)
        info["absorber_crossings"] = []
        for i, (n, m, sp_, _fr, _) in enumerate(raw):
            if is_absorber_crossing(grid, share, m, sp_):
                sig[i] = False
                info["absorber_crossings"].append(absorber_note(n, m, sp_))
    crossings = []
    for (n, m, sp, fr, in_sweep), s_, r_, g_, t_, e_ in zip(raw, strengths, rel, sig,
                                                             torques, names, strict=True):
        inside = rng is not None and rng[0] - 1e-9 <= sp <= rng[1] + 1e-9
        crossings.append(Crossing(n, m + 1, sp, fr, bool(inside), s_, r_, g_, in_sweep,
                                  t_, e_))
    margins = []
    if rng is not None:
        for c in crossings:
            mp, side = separation_margin(c.speed, rng)
            margins.append(Margin(c.mode, c.order, c.speed, mp, side, op.margin,
                                  mp >= op.margin, c.significant, c.relative_strength))
        margins.sort(key=lambda g: (g.mode, g.order))
    lines, lcross = _other_lines(model, system, grid, freq)
    return CampbellResult(model.train.name, system.train.reference_station, grid, freq,
                          orders, tuple(crossings), tuple(margins), rng, op.margin,
                          strength, lines, lcross, info, tuple(matching))


def _per_element(kt, ref_mode, ref_gain, element_floor=None, speed=None):
    """Per-element references of the significance measure.

    Element ``e`` carries ``gain_c * kt[e, m_c]`` at crossing ``c`` (N*m per unit
    Q).  Its reference is the largest of that over the reference set; elements
    whose reference, referred to the reference shaft (times the element's speed
    ratio ``speed``, i.e. as power), is below ``element_floor`` times the largest
    element's (or zero) are not used.  The relative strength of a crossing of mode
    ``m`` with gain ``g`` is then ``g * r_mode[m]``, set by element ``e_mode[m]``.

    Parameters
    ----------
    kt : numpy.ndarray, shape (n_elements, n_modes)
        ``|k_e dphi_e|`` of every mode shape, N*m per rad.
    ref_mode : numpy.ndarray of int
        Mode index of each reference crossing.
    ref_gain : numpy.ndarray
        Modal gain ``|phi^T T| / (w^2 phi^T J phi)`` of each reference crossing.
    element_floor : float, optional
        Default :data:`ELEMENT_FLOOR`.
    speed : numpy.ndarray, optional
        Speed of each element's shaft over the reference shaft's (default 1).

    Returns
    -------
    (best, load, e_ref, r_mode, e_mode) : tuple of numpy.ndarray
        Index (into the reference set) of each mode's strongest reference crossing
        (-1: none); each element's torque at it, shape ``kt.shape``; each element's
        reference; per mode the largest ratio ``kt[e, m] / e_ref[e]`` over the usable
        elements (0 if none) and the element that gives it (of equal ratios, the one
        with the largest ``kt``).
    """
    floor_ = ELEMENT_FLOOR if element_floor is None else element_floor
    n_el, n_modes = kt.shape
    best = np.full(n_modes, -1)
    for j in np.argsort(ref_gain, kind="stable"):  # the largest last: it stays
        best[ref_mode[j]] = j
    a_mode = np.zeros(n_modes)
    has = best >= 0
    a_mode[has] = ref_gain[best[has]]
    load = kt * a_mode[None, :]
    e_ref = load.max(axis=1, initial=0.0)
    power = e_ref * (1.0 if speed is None else np.abs(speed))
    top = float(power.max(initial=0.0))
    usable = (power >= floor_ * top) & (e_ref > 0)
    ratio = np.where(usable[:, None], kt / np.where(usable, e_ref, 1.0)[:, None], 0.0)
    r_mode = ratio.max(axis=0, initial=0.0)
    # one mode in the reference set gives every element the same ratio: then name the
    # element that the crossing loads most
    tie = usable[:, None] & (ratio >= r_mode[None, :] * (1 - 1e-9))
    e_mode = (np.argmax(np.where(tie, kt, -1.0), axis=0) if n_el
              else np.zeros(n_modes, dtype=int))
    return best, load, e_ref, r_mode, e_mode


def _modal_excitation(model, system, modes, items, n_orders):
    """Modal excitation of crossings ``(order, mode index, speed, frequency)``.

    Returns ``(strength, torque, floor, gain)``: ``|phi^T T_n|`` with ``max |phi| = 1``
    (N*m); the resonant vibratory torque at a unit dynamic magnifier,
    ``max_e |k_e dphi_e| |phi^T T_n| / (w^2 phi^T J phi)`` (N*m, free of the shape's
    scaling); the absolute floor ``EXCITATION_FLOOR * max |T|`` at that speed; and the
    modal gain ``|phi^T T_n| / (w^2 phi^T J phi)`` (rad per unit shape, for the shape
    ``modes.shapes``), so that element ``e`` carries ``gain * |k_e dphi_e|``.
    The load is evaluated in chunks of speeds so that a long train with many orders
    does not hold every order at every speed at once.
    """
    from ..excitation.evaluation import evaluate

    phi = modes.shapes
    scale = np.max(np.abs(phi), axis=0)
    # largest elastic torque of each scaled shape over its elements, N*m per rad
    k_twist = np.max(np.abs(modes.element_stiffness[:, None] * modes.twist), axis=0,
                     initial=0.0)
    n = len(items)
    strength, torque, floor, gain = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    speeds = np.array([it[2] for it in items])
    order_of = np.array([it[0] for it in items])
    mode_of = np.array([it[1] for it in items], dtype=int)
    freq_of = np.array([it[3] for it in items])
    chunk = max(1, int(2e6 // (max(1, n_orders) * max(1, phi.shape[0]))))
    for a in range(0, n, chunk):
        b = min(n, a + chunk)
        load = evaluate(model, system, speeds[a:b])
        if load.orders.size == 0:
            continue
        k = np.argmin(np.abs(load.orders[None, :] - order_of[a:b, None]), axis=1)
        hit = np.abs(load.orders[k] - order_of[a:b]) <= 1e-9 * np.abs(order_of[a:b])
        rows = np.arange(b - a)
        tq = load.torque[rows, k, :]                       # (chunk, n_stations)
        f = np.abs(np.einsum("ij,ji->i", tq, phi[:, mode_of[a:b]]))
        f = np.where(hit, f, 0.0)
        strength[a:b] = f / scale[mode_of[a:b]]
        mo = mode_of[a:b]
        gain[a:b] = f / (freq_of[a:b] ** 2 * modes.modal_inertia[mo])
        torque[a:b] = gain[a:b] * k_twist[mo]
        floor[a:b] = EXCITATION_FLOOR * np.abs(load.torque).reshape(b - a, -1).max(axis=1)
    return strength, torque, floor, gain


def _crossings(grid, f, n):
    """Speeds where ``f(speed) = n * speed`` on the grid (linear interpolation)."""
    g = f - n * grid
    out = []
    if np.all(f == f[0]):  # constant: exact
        sp = f[0] / n
        if grid[0] <= sp <= grid[-1]:
            out.append((float(sp), float(f[0])))
        return out
    s = np.sign(g)
    idx = np.flatnonzero(s[:-1] * s[1:] < 0)
    for i in idx:
        t = g[i] / (g[i] - g[i + 1])
        sp = grid[i] + t * (grid[i + 1] - grid[i])
        out.append((float(sp), float(f[i] + t * (f[i + 1] - f[i]))))
    for i in np.flatnonzero(g == 0):
        out.append((float(grid[i]), float(f[i])))
    return out


def _other_lines(model, system, grid, freq):
    """Frequency lines of non-order sources (``campbell_line(system, speeds)``)."""
    lines, cross = [], []
    for src in model.excitations:
        fn = getattr(src, "campbell_line", None)
        if fn is None:
            continue
        label = getattr(src, "name", "") or src.type
        f = np.asarray(fn(system, grid), dtype=float)
        lines.append((label, f))
        for m in range(freq.shape[1]):
            g = f - freq[:, m]
            s = np.sign(g)
            for i in np.flatnonzero(s[:-1] * s[1:] < 0):
                t = g[i] / (g[i] - g[i + 1])
                sp = grid[i] + t * (grid[i + 1] - grid[i])
                fr = freq[i, m] + t * (freq[i + 1, m] - freq[i, m])
                cross.append({"source": label, "mode": m + 1,
                              "speed_rpm": float(sp / RPM),
                              "frequency_hz": float(fr / (2 * np.pi))})
    return tuple(lines), tuple(cross)
