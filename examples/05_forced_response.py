"""Example 05: steady-state forced response.

Part 1 builds a HarmonicLoad by hand on a two-inertia dual-mass flywheel (seed 001
section 3) and checks the receptance against the closed form of Eq. (12) (as corrected
in the seeds' ERRATA).  Part 2 runs the bundled diesel generator set through its engine
excitation, with damping added (a dynamic magnifier of 6 in the rubber coupling, 2 %
modal damping elsewhere), and prints the worst synthesised values, the resonances at
the crank front end and where the coupling heat peaks.

Run: ``python examples/05_forced_response.py``.  Plots go to $TORSION_OUT (default: a
temporary directory).  Takes a few seconds.
"""

import os
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

import torsion
from torsion.analysis.forced import harmonic_response
from torsion.analysis.response_run import run_response
from torsion.assembly.damping import DampingLaw, ModalDamping
from torsion.excitation.base import HarmonicLoad

# ------------------------------------------------------------------ part 1: by hand
J1, J2, K, C = 0.35, 0.12, 4.0e3, 3.0  # kg m^2, N m/rad, N m s/rad
train = torsion.Train("DMF", [torsion.Inertia("primary", J1), torsion.Inertia("secondary", J2)],
                      [torsion.Shaft("spring", "primary", "secondary", K, damping=C)])
system = torsion.assemble(train)
speeds = np.linspace(100, 6000, 400) * torsion.units.RPM  # engine speed, rad/s
orders = np.array([2.0, 4.0])  # the main orders of a four-cylinder four-stroke
torque = np.zeros((speeds.size, orders.size, 2), complex)
torque[:, :, 0] = [40.0, 12.0]  # N m at the primary mass
load = HarmonicLoad(speeds, orders, torque, system.stations)
r = harmonic_response(system, load)

w = speeds * 2.0
den = (K - J1 * w**2 + 1j * C * w) * (K - J2 * w**2 + 1j * C * w) - (K + 1j * C * w) ** 2
err = np.max(np.abs(r.angle[:, 0, 1] - 40.0 * (K + 1j * C * w) / den))
print(f"DMF: order-2 secondary angle vs seed 001 Eq. (12) corrected: max error {err:.1e} rad")
for p in r.resonances("angle", "secondary"):
    print(f"  resonance: order {p.order:g} at {p.speed_rpm:.0f} rpm, "
          f"{np.degrees(p.amplitude):.3f} deg, Q = {p.q_factor:.1f}")

# ------------------------------------------------------- part 2: a bundled model
model = torsion.load_model("example:diesel-generator")
shafts = [replace(s, damping_law=DampingLaw("dynamic_magnifier", 6.0))
          if s.name == "coupling" else s for s in model.train.shafts]
model = replace(model, train=model.train.replace(shafts=shafts),
                damping=ModalDamping(ratio=0.02))
sweep = (300 * torsion.units.RPM, 1800 * torsion.units.RPM)  # rad/s
res = run_response(model, operating=model.operating.replace(sweep=sweep), points=301)
syn_a = res.synthesis("angle").amplitude
syn_t = res.synthesis("torque").amplitude
print(f"\n{model.name}: {res.speeds.size} speeds x {res.orders.size} orders ({res.method})")
i, j = np.unravel_index(np.argmax(syn_a), syn_a.shape)
print(f"  largest synthesised angle: {np.degrees(syn_a[i, j]):.3f} deg at "
      f"{res.stations[j]}, {res.speeds_rpm[i]:.0f} rpm")
i, j = np.unravel_index(np.argmax(syn_t), syn_t.shape)
print(f"  largest synthesised torque: {syn_t[i, j] / 1e3:.2f} kN m in {res.elements[j]!r}, "
      f"{res.speeds_rpm[i]:.0f} rpm")
front = res.stations[0]
top = sorted(res.resonances("angle", front), key=lambda p: -p.amplitude)[:3]
for p in top:
    print(f"  {front}: order {p.order:g} peak at {p.speed_rpm:.0f} rpm "
          f"({p.frequency_hz:.1f} Hz), {np.degrees(p.amplitude):.4f} deg, Q = {p.q_factor:.1f}")
c = res.elements.index("coupling")
heat = res.heat[:, :, c].sum(axis=1)
print(f"  coupling heat: up to {heat.max():.0f} W at {res.speeds_rpm[np.argmax(heat)]:.0f} rpm")
balance = np.max(np.abs(res.input_power - res.dissipated_power)) / np.max(res.input_power)
print(f"  power in vs dissipated: largest relative difference {balance:.1e}")

from torsion.plot.response import save_response_plots  # noqa: E402

out = Path(os.environ.get("TORSION_OUT") or tempfile.mkdtemp(prefix="torsion-"))
for path in save_response_plots(res, out):
    print(f"  plot: {path}")
