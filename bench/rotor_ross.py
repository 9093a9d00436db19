"""Peer check of the lateral modes against ROSS (issue 14, item 4).

ROSS (``pip install ross-rotordynamics``, run here with 2.3.0) is not a dependency of
torsion: run this script in an environment that has both, e.g.::

    python3 -m venv /tmp/rossenv && /tmp/rossenv/bin/pip install ross-rotordynamics 'plotly<6'
    PYTHONPATH=src /tmp/rossenv/bin/python bench/rotor_ross.py

(with ``pytest`` in that venv, ``tests/verification/test_rotor_ross.py`` runs the Campbell
comparison instead of being skipped).

The rotor is ROSS's own documentation example (``ross.rotor_example()``): six steel
Timoshenko elements of 0.25 m x 50 mm, two disks from geometry (70 mm wide, 50/280 mm)
at nodes 2 and 4, bearings kxx = 1e6, kyy = 0.8e6 N/m at the ends.  The same rotor is
built with torsion's tables (disk mass and inertias taken from ROSS's disk elements)
and the damped natural frequencies and whirl of the lowest eight modes are compared at
0, 2000 and 4000 rpm.  Prints one line per mode and the largest relative difference.

The Campbell diagram (:func:`campbell_check`): ROSS's ``run_campbell`` against
:func:`torsion.rotor.campbell.lateral_campbell_diagram` on the same rotor, the whirl
frequencies of the lowest eight lateral modes at each of 11 speeds from 0 to 1000 rad/s
(with their forward/backward labels where ROSS gives one), and the critical speeds
against ROSS's ``run_critical_speed`` (Newton iteration to rtol 1e-10).
"""

from __future__ import annotations

import math
import sys

import numpy as np
import ross as rs

from torsion.rotor.modes import lateral_modes
from torsion.rotor.parts import Beam, Bearing, Disk, LateralRotor


def torsion_rotor(ross_rotor) -> LateralRotor:
    """The ROSS example rotor in torsion's parts.

    Parameters
    ----------
    ross_rotor : ross.Rotor
        ``ross.rotor_example()``.

    Returns
    -------
    LateralRotor
    """
    steel = rs.materials.steel
    disks = {d.n: d for d in ross_rotor.disk_elements}
    names = [f"N{i}" for i in range(7)]
    parts = [Disk(n, float(disks[i].m), float(disks[i].Ip), float(disks[i].Id))
             if i in disks else Disk(n) for i, n in enumerate(names)]
    beams = [Beam(names[i], names[i + 1], 0.05, 0.25, steel.E, steel.G_s, steel.rho,
                  elements=1) for i in range(6)]
    bearings = [Bearing(names[i], 1e6, 0.8e6) for i in (0, 6)]
    return LateralRotor(tuple(parts), tuple(beams), tuple(bearings))


#: ROSS's ``whirl_values``: 0 forward, 1 backward (0.5 mixed, NaN axial/torsional).
_ROSS_WHIRL = {0.0: "forward", 1.0: "backward"}


def campbell_check(speeds=None, lines: int = 8, criticals: bool = True,
                   verbose: bool = True) -> dict:
    """The lateral Campbell diagram of ROSS's example rotor against ROSS.

    Parameters
    ----------
    speeds : array_like, optional
        Spin speeds, rad/s (default 11 from 0 to 1000).
    lines : int, optional
        Lowest lateral modes compared at each speed.
    criticals : bool, optional
        Also compare the critical speeds with ``run_critical_speed`` (slower).
    verbose : bool, optional
        Print one line per speed and per critical speed.

    Returns
    -------
    dict
        ``worst_frequency`` (largest relative difference of a whirl frequency),
        ``whirl_disagreements`` (labels that differ where ROSS says forward or
        backward), ``worst_critical`` (largest relative difference of a critical speed,
        NaN without ``criticals``) and ``critical_speeds`` (ours, rad/s).
    """
    from torsion.rotor.campbell import lateral_campbell_diagram

    speeds = np.linspace(0.0, 1000.0, 11) if speeds is None else np.asarray(speeds, float)
    rr = rs.rotor_example()
    ours = lateral_campbell_diagram(torsion_rotor(rr), speeds, count=lines)
    theirs = rr.run_campbell(speeds, frequencies=lines + 8)
    worst, disagree = 0.0, 0
    for i, w in enumerate(speeds):
        keep = np.isfinite(theirs.whirl_values[i])  # lateral modes only
        rf = np.asarray(theirs.wd[i])[keep] / (2 * math.pi)
        rw = np.asarray(theirs.whirl_values[i])[keep]
        order = np.argsort(rf)[:lines]
        mine = sorted((float(m["frequency_hz"][i]), m["whirl"]) for m in ours.modes)
        diffs = [f / rf[j] - 1 for (f, _), j in zip(mine, order, strict=True)]
        worst = max(worst, max(abs(d) for d in diffs))
        for (_, label), j in zip(mine, order, strict=True):
            want = _ROSS_WHIRL.get(float(rw[j]))
            disagree += want is not None and w > 0 and want != label
        if verbose:
            print(f"campbell {w:7.1f} rad/s: largest difference {max(map(abs, diffs)):.2e}")
    worst_c = math.nan
    if criticals:
        cs = rr.run_critical_speed(num_modes=2 * lines + 8, rtol=1e-10)
        ref = [float(x) for x, d in zip(cs.wd(), cs.whirl_direction, strict=True)
               if str(d) != "None" and speeds[0] < x < speeds[-1]]
        worst_c = 0.0
        for c in ours.critical_speeds:
            near = min(ref, key=lambda x, s=c["speed_rad_s"]: abs(x - s))
            d = c["speed_rad_s"] / near - 1
            worst_c = max(worst_c, abs(d))
            if verbose:
                print(f"critical speed {c['speed_rad_s']:10.4f} rad/s {c['whirl']:<8} "
                      f"ROSS {near:10.4f} rad/s  diff {d:+.2e}")
        if len(ref) != len(ours.critical_speeds):
            worst_c = math.inf  # a crossing one of the two missed
    return {"worst_frequency": float(worst), "whirl_disagreements": int(disagree),
            "worst_critical": worst_c,
            "critical_speeds": [c["speed_rad_s"] for c in ours.critical_speeds]}


def main() -> int:
    """Compare and print; exit 1 if a frequency or critical speed differs by more than
    1 % or a whirl label disagrees.

    Returns
    -------
    int
        Exit code.
    """
    rr = rs.rotor_example()
    tr = torsion_rotor(rr)
    worst, disagree = 0.0, 0
    for rpm in (0.0, 2000.0, 4000.0):
        w = rpm * math.pi / 30
        modal = rr.run_modal(speed=w, num_modes=24)
        # ROSS 2 has 6 DOF per node: its axial and torsional modes have whirl None
        pairs = [(float(f) / (2 * math.pi), str(d)) for f, d in
                 zip(modal.wd, modal.whirl_direction(), strict=True) if str(d) != "None"]
        ours = lateral_modes(tr, w, 8)
        for i, (m, (rf, rw)) in enumerate(zip(ours, pairs[:8], strict=True)):
            d = m["frequency_hz"] / rf - 1
            worst = max(worst, abs(d))
            same = rw.lower() == m["whirl"] or rw == "Mixed" or m["whirl"] == "planar"
            disagree += not same
            print(f"{rpm:6.0f} rpm  mode {i + 1}: torsion {m['frequency_hz']:9.4f} Hz "
                  f"{m['whirl']:<8}  ROSS {rf:9.4f} Hz {rw:<8}  diff {d:+.2e}")
    print(f"largest relative difference: {worst:.2e}; whirl labels that disagree "
          f"(ROSS 'Mixed' and torsion 'planar' excepted): {disagree}")
    c = campbell_check()
    print(f"Campbell diagram: largest relative difference of a whirl frequency "
          f"{c['worst_frequency']:.2e}, of a critical speed {c['worst_critical']:.2e}; "
          f"whirl labels that disagree: {c['whirl_disagreements']}")
    ok = c["worst_frequency"] < 0.01 and c["worst_critical"] < 0.01
    return 0 if worst < 0.01 and not disagree and ok and not c["whirl_disagreements"] else 1


if __name__ == "__main__":
    sys.exit(main())
