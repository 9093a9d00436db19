"""The modal method with a torque on a massless station (issue 9, item 12).

The modes span only the condensed motion, in which a massless station follows its
neighbours; a torque on it also twists its own springs statically, by ``K_mm^-1 F_m``
with the stations of mass held.  With that static part added, superposing all modes is
the direct solve of the same equations.  Before, the static part was lost and the shaft
torques of the reproducer (/work/shared/cases/verdicts/F2_modal_massless_load.toml,
copied here) came out 20-77 times too low.

Tolerance 1e-6 relative: both methods are exact to round-off (measured 1e-13 here);
1e-6 leaves room for the conditioning of the modal basis (eigenvectors of a matrix
with inertias 0 and 1, frequency ratios up to 1e3) while any lost static part (a factor
20 to 77) fails it by five orders of magnitude.
"""

import numpy as np
import pytest

import torsion
from torsion.analysis.forced import harmonic_response
from torsion.analysis.response_run import run_response
from torsion.excitation import HarmonicLoad

F2 = """
[model]
name = "load on a massless station"
[[inertia]]
name = "A"
inertia = 1.0
damping = 1.0
[[inertia]]
name = "FLANGE"
inertia = 0
[[inertia]]
name = "B"
inertia = 1.0
[[shaft]]
name = "s1"
from = "A"
to = "FLANGE"
stiffness = 1e4
[[shaft]]
name = "s2"
from = "FLANGE"
to = "B"
stiffness = 1e4
[operating]
sweep = ["100 rpm", "1000 rpm"]
points = 3
[[excitation]]
type = "harmonic"
at = "FLANGE"
order = 1
amplitude = "100 N*m"
"""


def _close(a, b, rtol=1e-6):
    scale = np.abs(b).max()
    assert np.all(np.abs(a - b) <= rtol * scale), np.abs(a - b).max() / scale


def test_f2_modal_equals_direct():
    m = torsion.loads(F2)
    d = run_response(m)
    r = run_response(m, method="modal")
    assert r.method == "modal"
    for q in ("torque", "angle"):
        _close(getattr(r, q), getattr(d, q))
    # the hand value at the lowest speed (10.47 rad/s, far below the 141 rad/s mode):
    # a torque F on the flange splits equally between the two equal shafts
    assert abs(r.torque[0, 0, 0]) == pytest.approx(50.0, rel=0.01)
    assert abs(r.torque[0, 0, 1]) == pytest.approx(50.0, rel=0.01)


def test_massless_stations_in_a_geared_tree_modal_equals_direct():
    """Two massless stations in a row, a rigid mesh and a branch; torques everywhere."""
    tr = torsion.Train(
        "tree",
        [torsion.Inertia("M", 2.0, damping=3.0), torsion.Inertia("F1", 0.0),
         torsion.Inertia("F2", 0.0), torsion.Inertia("P", 0.3), torsion.Inertia("W", 1.5),
         torsion.Inertia("B", 0.7), torsion.Inertia("X", 0.0)],
        [torsion.Shaft("a", "M", "F1", 2e5), torsion.Shaft("b", "F1", "F2", 5e5),
         torsion.Shaft("c", "F2", "P", 3e5), torsion.Shaft("d", "W", "B", 1e5),
         torsion.Shaft("e", "W", "X", 4e4)],
        [torsion.Gear("g", "P", "W", 2.5)])
    s = torsion.assemble(tr)
    w = np.linspace(5.0, 900.0, 40)
    rng = np.random.default_rng(3)
    tq = (rng.normal(size=(w.size, 2, len(s.stations)))
          + 1j * rng.normal(size=(w.size, 2, len(s.stations))))
    load = HarmonicLoad(w, np.array([1.0, 2.0]), tq, tuple(s.stations))
    d = harmonic_response(s, load)
    r = harmonic_response(s, load, method="modal")
    for q in ("torque", "angle", "gear_torque"):
        _close(getattr(r, q), getattr(d, q))
