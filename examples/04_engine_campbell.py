"""Engine excitation and the Campbell diagram of the bundled diesel generator set.

Run:  PYTHONPATH=src python examples/04_engine_campbell.py [OUTPUT.png]

The plot goes to OUTPUT.png, else to $TORSION_OUT (default: a temporary directory).

1. the harmonic orders of one cylinder (synthetic 23-bar-IMEP card) and of the engine;
2. a misfire of cylinder 3 brings the minor (half) orders back;
3. the Campbell diagram with critical speeds and separation margins.
"""

import dataclasses
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

import torsion
from torsion.analysis.campbell import campbell
from torsion.cli_options import campbell_text
from torsion.excitation import evaluate
from torsion.units import RPM

model = torsion.load_model("example:diesel-generator")
system = torsion.assemble(model.train)
engine = model.excitations[0]

gas, inertia = engine.cylinder_series(0)
speed = 1500 * RPM
print("one cylinder at 1500 rpm (gas + inertia), kN*m 0-peak:")
for n in (0.5, 1.0, 1.5, 2.0, 3.0, 4.5, 6.0):
    k = int(np.flatnonzero(np.isclose(gas.orders, n))[0])
    ki = np.flatnonzero(np.isclose(inertia.orders, n))
    c = gas.coefficients[k] + (inertia.coefficients[ki[0]] * speed**2 if ki.size else 0)
    print(f"  order {n:4g}: {abs(c) / 1e3:7.2f}")

healthy = evaluate(model, system, [speed])
misfire = dataclasses.replace(model, excitations=(dataclasses.replace(engine, misfire=(3,)),))
bad = evaluate(misfire, system, [speed])
print("\nsum over the crank (kN*m): order  healthy  cylinder 3 misfiring")
for n in (0.5, 1.0, 1.5, 3.0, 4.5, 6.0):
    k = int(np.flatnonzero(np.isclose(healthy.orders, n))[0])
    print(f"  {n:4g}  {abs(healthy.torque[0, k].sum()) / 1e3:8.2f} "
          f"{abs(bad.torque[0, k].sum()) / 1e3:8.2f}")

result = campbell(model, system)
print()
print(campbell_text(result))
if len(sys.argv) > 1:
    target = Path(sys.argv[1])
else:
    out = Path(os.environ.get("TORSION_OUT") or tempfile.mkdtemp(prefix="torsion-"))
    out.mkdir(parents=True, exist_ok=True)
    target = out / "engine_campbell.png"
fig = result.plot()
fig.savefig(target, dpi=110)
print(f"plot written to {target}")
