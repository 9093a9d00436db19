"""Seed 004: coupled flexural-torsional start-up of a two-disk rotor with a torsional damper.

Run:  PYTHONPATH=src python examples/08_seed004_coupled.py [OUTPUT_DIR]
      TORSION_SEED004_FULL=1 PYTHONPATH=src python examples/08_seed004_coupled.py DIR

Plots go to OUTPUT_DIR, else to $TORSION_OUT (default: a temporary directory).
The models are ``example:seed004-rotor`` (no damper) and ``example:seed004-rotor-damper``
(the parallel broadband damper of seed 004's Table 2, variant x1); docs/seed004.md says
what was reconstructed and compares the results with the paper's Table 1.

1. the linear lateral Campbell diagram (forward whirl against the 1x line) of the rotor
   without damper and with the damper variants x1-x4 (ring 1's inertia, mass and
   rubber stiffness 1-4 times Table 2's): the linear critical speeds, the calibration
   of the reconstructed layout -> ``seed004_campbell.png``;
2. the first torsional mode of the machine without damper, drive held: 20 Hz;
3. the coupled start-up of Fig. 3 (half-sine acceleration to 1000 rad/s in 2.5 s)
   followed by the 20 Hz speed oscillation of Fig. 4, without damper (shaft linear and
   progressive), with the damper x1-x4 and with the rubber stiffness at 75-175 %:
   the radius of the mass centre P and the geometric centre C of both rotors against
   their speed (Figs. 5, 6, 11) -> ``seed004_radius.png``; the twist of the rotors
   against the drive and their speed relative to it (Figs. 7, 8, 12) ->
   ``seed004_torsion.png``; seed 004's measure, the range of the torsional vibration
   velocity during the start-up and at nominal speed over the no-damper value (Figs.
   13-15) -> ``seed004_variants.png``; and a Table-1-like comparison.

By default (CI) step 3 runs only the rotor without damper and with the damper x1, over
the passage through the critical zone (0.95-1.75 s of the start-up, from rest
laterally) at a coarse tolerance: about 15 s of CPU.  ``TORSION_SEED004_FULL=1`` runs
every variant over the whole 3.5 s scenario (about a minute of CPU a variant, 10 variants:
the figures of docs/seed004.md); each variant's histories are kept in
``OUTPUT_DIR/seed004_<variant>.npz`` and reused by the next run (delete them to rerun);
``TORSION_SEED004_ONLY=x2,x3`` only fills that cache with the variants named (to run
them in several processes) and stops.  Variants: ``none-linear`` (no damper, no cubic
stiffness), ``none``, ``x1``-``x4``, ``k75``, ``k125``, ``k150``, ``k175`` (rubber
stiffness in % of Table 2's).
"""

import dataclasses
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

import torsion
from torsion.plot._mpl import pyplot
from torsion.rotor.modes import lateral_modes
from torsion.rotor.parts import lateral_rotor

if len(sys.argv) > 1:
    out = Path(sys.argv[1])
else:
    out = Path(os.environ.get("TORSION_OUT") or tempfile.mkdtemp(prefix="torsion-"))
out.mkdir(parents=True, exist_ok=True)
FULL = os.environ.get("TORSION_SEED004_FULL", "") not in ("", "0")

none = torsion.load_model("example:seed004-rotor")
damped = torsion.load_model("example:seed004-rotor-damper")
ROTORS = ("ROTOR1", "ROTOR2")

# Table 1 of seed 004: (omega_kr rad/s, A_kr mm) of rotors 1 and 2
TABLE1 = {"none": ((520.8, 5.96), (522.1, 6.34)), "x1": ((469.3, 4.82), (470.0, 5.64)),
          "x2": ((458.7, 4.49), (454.8, 5.28)), "x3": ((445.5, 4.19), (446.1, 5.04)),
          "x4": ((434.2, 3.89), (437.4, 4.35))}


def variant(ring_factor=1.0, stiffness_factor=1.0):
    """The damped model with ring 1 (the rubber damper) scaled: its inertia, mass and
    transverse inertia by ``ring_factor``, its rubber stiffness by ``ring_factor *
    stiffness_factor`` (seed 004 section 5: x2-x4 keep k/J; Fig. 13 varies k alone)."""
    train = damped.train
    comps = []
    for c in train.components:
        if getattr(c, "table", "") == "broadband_damper":
            r1, *rest = c.rings
            r1 = dataclasses.replace(
                r1, inertia=r1.inertia * ring_factor, mass=r1.mass * ring_factor,
                transverse_inertia=r1.transverse_inertia * ring_factor,
                stiffness=r1.stiffness * ring_factor * stiffness_factor)
            c = dataclasses.replace(c, rings=(r1, *rest))
        comps.append(c)
    return dataclasses.replace(damped, train=train.replace(components=comps))


def linear_shaft(model):
    """The model with every beam's cubic stiffness removed (Fig. 5)."""
    rotor = model.rotor
    beams = tuple(dataclasses.replace(b, cubic_stiffness=0.0) for b in rotor.beams)
    return dataclasses.replace(model, rotor=dataclasses.replace(rotor, beams=beams))


def forward(rotor, speed):
    """Forward-whirl frequencies, rad/s, of the lightly damped modes (zeta < 0.3)."""
    return [2 * math.pi * m["frequency_hz"] for m in lateral_modes(rotor, speed, 14)
            if m["whirl"] == "forward" and m["damping_ratio"] < 0.3]


def linear_critical(rotor, lo=300.0, hi=700.0):
    """The lowest 1x crossing of the forward whirl (bisection on w_f(W) - W)."""
    def g(w):
        return forward(rotor, w)[0] - w
    a, b = lo, hi
    for _ in range(30):
        c = 0.5 * (a + b)
        a, b = (c, b) if g(c) > 0 else (a, c)
    return 0.5 * (a + b)


# 1. linear Campbell diagram and critical speeds ---------------------------------------
cases = {"none": none.rotor}
for n in (1, 2, 3, 4):
    cases[f"x{n}"] = lateral_rotor(variant(n))  # the rings move with the hub
crit_lin = {k: linear_critical(r) for k, r in cases.items()}
print("linear critical speed (1x crossing of the first forward whirl), rad/s")
for k, w in crit_lin.items():
    ratio = w / crit_lin["none"]
    paper = TABLE1[k][0][0] / TABLE1["none"][0][0]
    print(f"  {k:5s} {w:7.1f}   / none {ratio:.3f}   (Table 1, rotor 1: {paper:.3f})")

speeds = np.linspace(0, 1000, 26 if FULL else 11)
fig, ax = pyplot().subplots(figsize=(6.5, 4.5))
for k, r in cases.items():
    f = np.array([forward(r, s)[:2] for s in speeds])
    ax.plot(speeds, f[:, 0], label=f"{k}: {crit_lin[k]:.0f} rad/s")
    ax.plot(speeds, f[:, 1], color=ax.lines[-1].get_color(), ls=":", lw=0.8)
ax.plot(speeds, speeds, "k--", lw=0.8, label="1x")
ax.set(xlabel="rotor speed, rad/s", ylabel="forward whirl, rad/s", ylim=(0, 1200),
       title="Seed 004 rotor: linear forward whirl (two lowest)")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "seed004_campbell.png", dpi=110)

# 2. first torsional mode, drive held ---------------------------------------------------
system = torsion.assemble(none.train, damping=none.damping)
keep = [i for i, s in enumerate(system.stations) if s != "DRIVE"]
K = system.K.toarray()[np.ix_(keep, keep)]
J = np.diag(np.asarray(system.station_inertia, float)[keep])
f_t = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(J, K)).real)) / (2 * math.pi)
print(f"torsional modes without damper, drive held: {', '.join(f'{x:.2f}' for x in f_t)} Hz"
      " (the text: 20 Hz)")

# 3. coupled transients -------------------------------------------------------------------
VARIANTS = {"none-linear": lambda: linear_shaft(none), "none": lambda: none,
            "x1": lambda: variant(1)}
if FULL:
    VARIANTS.update({f"x{n}": (lambda n=n: variant(n)) for n in (2, 3, 4)})
    VARIANTS.update({f"k{p}": (lambda p=p: variant(1, p / 100)) for p in (75, 125, 150, 175)})
else:
    del VARIANTS["none-linear"]


def window(scenario, t0, t1):
    """The scenario from t0 to t1, shifted to start at 0 (quick mode)."""
    d = scenario.drive
    t, w = np.asarray(d.time), np.asarray(d.speed)
    inside = (t > t0) & (t < t1)
    tt = np.r_[t0, t[inside], t1]
    ww = np.interp(tt, t, w)
    drive = dataclasses.replace(d, time=tuple(tt - t0), speed=tuple(ww))
    return dataclasses.replace(scenario, duration=t1 - t0, drive=drive)


def run(name):
    cache = out / f"seed004_{name}.npz"
    if FULL and cache.exists():
        return dict(np.load(cache))
    model = VARIANTS[name]()
    sc = model.scenario("start-up")
    if not FULL:
        sc = window(sc, 0.95, 1.75)
    r = torsion.Analysis(model).simulate(sc, rtol=1e-4 if FULL else 1e-3)
    lat = r.lateral
    st = list(lat.stations)
    ts = list(r.stations)
    drive = r.angle_rad[:, ts.index("DRIVE")]
    d = {"t": r.time_s, "drive_speed": r.speed_rad_s[:, ts.index("DRIVE")],
         "start_up_end": lat.start_up_end_s}
    for s in ROTORS:
        d[f"C_{s}"] = lat.radius_m[:, st.index(s)]
        d[f"P_{s}"] = lat.mass_centre_radius_m[s]
        d[f"speed_{s}"] = r.speed_rad_s[:, ts.index(s)]
        d[f"twist_{s}"] = r.angle_rad[:, ts.index(s)] - drive
        c = next(c for c in lat.criticals if c["station"] == s)
        d[f"crit_{s}"] = np.array([c["speed_rad_s"], c["radius_m"]])
        rng = lat.torsional_velocity_range_rad_s[s]
        d[f"range_{s}"] = np.array([rng["start_up"] or np.nan, rng["steady"] or np.nan])
    print(f"  {name}: {r.solver['steps']} steps")
    if FULL:
        np.savez(cache, **d)
    return d


print("coupled start-up" + ("" if FULL else " (quick: 0.95-1.75 s, the critical zone)"))
ONLY = [k for k in os.environ.get("TORSION_SEED004_ONLY", "").split(",") if k]
if FULL and ONLY:  # fill the cache with some variants (e.g. in parallel) and stop
    for k in ONLY:
        run(k)
    sys.exit(0)
res = {k: run(k) for k in VARIANTS}

print("\ncritical speed and largest radius of the geometric centre in the start-up "
      "(Table 1)")
print(f"{'variant':12s} {'rotor 1: w_kr':>14s} {'A_kr':>6s} {'paper':>14s}   "
      f"{'rotor 2: w_kr':>14s} {'A_kr':>6s} {'paper':>14s}")
for k, d in res.items():
    row = f"{k:12s}"
    for i, s in enumerate(ROTORS):
        w, a = d[f"crit_{s}"]
        p = TABLE1.get(k, TABLE1["none"] if k == "none-linear" else None)
        paper = f"{p[i][0]:7.1f} {p[i][1]:5.2f}" if p and not k.startswith("k") else ""
        row += f" {w:14.1f} {a * 1e3:6.2f} {paper:>14s}  "
    print(row)

if FULL:
    print("\ntorsional vibration velocity range over the no-damper value (Figs. 13-15)")
    print("(start-up: to the end of the ramp; nominal: all of the 20 Hz oscillation, and "
          "its last 0.5 s, 3.0-3.5 s, as docs/studies.md measures the torsion-only model)")
    ref = res["none"]

    def late(d, s):
        k = d["t"] >= 3.0
        return float(np.ptp(d[f"speed_{s}"][k] - d["drive_speed"][k]))

    for k, d in res.items():
        rs = [d[f"range_{s}"] / ref[f"range_{s}"] for s in ROTORS]
        lt = [late(d, s) / late(ref, s) for s in ROTORS]
        print(f"  {k:12s} start-up {rs[0][0]:.3f} {rs[1][0]:.3f}   nominal "
              f"{rs[0][1]:.3f} {rs[1][1]:.3f}   3.0-3.5 s {lt[0]:.3f} {lt[1]:.3f}   "
              f"(rotor 1: {d['range_ROTOR1'][0]:.2f}, {d['range_ROTOR1'][1]:.2f}, "
              f"{late(d, 'ROTOR1'):.2f} rad/s)")

# figures -----------------------------------------------------------------------------------
panels = [k for k in ("none-linear", "none", "x1") if k in res]
titles = {"none-linear": "no damper, linear shaft (Fig. 5)",
          "none": "no damper, progressive shaft (Fig. 6)",
          "x1": "damper x1 (Fig. 11)"}
fig, axes = pyplot().subplots(len(panels), 2, figsize=(10, 3.2 * len(panels)),
                              squeeze=False, sharex=True)
for row, k in zip(axes, panels, strict=True):
    d = res[k]
    for ax, s in zip(row, ROTORS, strict=True):
        ax.plot(d[f"speed_{s}"], d[f"C_{s}"] * 1e3, lw=0.6, label="C (geometric centre)")
        ax.plot(d[f"speed_{s}"], d[f"P_{s}"] * 1e3, lw=0.6, label="P (mass centre)")
        w, a = d[f"crit_{s}"]
        ax.plot([w], [a * 1e3], "k+", ms=10)
        ax.set(title=f"{s}: {titles[k]}", ylabel="radius, mm")
        ax.grid(alpha=0.3)
    row[0].legend(fontsize=8)
for ax in axes[-1]:
    ax.set_xlabel("rotor speed, rad/s")
fig.tight_layout()
fig.savefig(out / "seed004_radius.png", dpi=110)

panels = [k for k in ("none", "x1") if k in res]
fig, axes = pyplot().subplots(len(panels), 3, figsize=(15, 3.2 * len(panels)),
                              squeeze=False)
for row, k in zip(axes, panels, strict=True):
    d = res[k]
    up = d["t"] <= d["start_up_end"]
    for s in ROTORS:
        rel = d[f"speed_{s}"] - d["drive_speed"]
        row[0].plot(d["t"], np.degrees(d[f"twist_{s}"]), lw=0.6, label=s)
        row[1].plot(d["t"], rel, lw=0.6, label=s)
        row[2].plot(d["drive_speed"][up], rel[up], lw=0.6, label=s)
    row[0].set(title=f"{k}: twist against the drive (Fig. 7)", ylabel="twist, deg")
    row[1].set(title=f"{k}: torsional vibration velocity (Figs. 8, 12)",
               ylabel="speed - drive speed, rad/s")
    row[2].set(title=f"{k}: the same in the start-up", xlabel="drive speed, rad/s")
    for ax in row[:2]:
        ax.axvline(d["start_up_end"], color="k", lw=0.5, ls=":")
        ax.set_xlabel("time, s" + ("" if FULL else " (from 0.95 s of the start-up)"))
    for ax in row:
        ax.grid(alpha=0.3)
    row[0].legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "seed004_torsion.png", dpi=110)

if FULL:
    ref = res["none"]

    def dimless(k, phase):
        return [res[k][f"range_{s}"][phase] / ref[f"range_{s}"][phase] for s in ROTORS]

    fig, axes = pyplot().subplots(1, 3, figsize=(13, 3.8))
    pct = [75, 100, 125, 150, 175]
    keys = ["k75", "x1", "k125", "k150", "k175"]
    axes[0].plot(pct, [dimless(k, 1) for k in keys], "o-")
    axes[0].set(xlabel="rubber stiffness, % of 52 N m/rad",
                title="nominal speed, 20 Hz oscillation (Fig. 13)")
    n = [1, 2, 3, 4]
    for ax, phase, what in ((axes[1], 1, "nominal speed (Fig. 14)"),
                            (axes[2], 0, "start-up (Fig. 15)")):
        ax.plot(n, [dimless(f"x{i}", phase) for i in n], "o-")
        ax.set(xlabel="ring 1 inertia and stiffness factor (k/J constant)", title=what)
    for ax in axes:
        ax.set_ylabel("range / range without damper")
        ax.legend(ROTORS, fontsize=8)
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(out / "seed004_variants.png", dpi=110)
print(f"\nplots in {out}")
