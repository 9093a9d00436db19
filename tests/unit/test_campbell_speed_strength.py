"""Campbell strengths of a speed-dependent train (a pendulum absorber) use each
crossing's mode shape at its own speed.

They used the shapes at the top of the operating range. A pendulum tuned to order 2 on
the flywheel of a four-cylinder train (pulley, crank, flywheel, a gearbox on a soft
clutch, the vehicle): order 2 crosses the gearbox mode (87 Hz) at 2619 rpm, where that
mode leaves the flywheel and crank nearly at rest (the pendulum holds the flywheel: the
crank's amplitude is 2e-4 of the largest), while at 6000 rpm, with the pendulum far
off that frequency, it moves them (0.015): the crossing was rated 1.0 (significant,
failing), 75 times too strong.
"""

import numpy as np
import pytest

import torsion
from torsion.analysis.campbell import campbell
from torsion.excitation.evaluation import evaluate
from torsion.units import RPM

ENGINE = """
[model]
name = "four-cylinder with a CPVA"
[[inertia]]
name = "PULLEY"
inertia = 0.02
[[inertia]]
name = "CRANK"
inertia = 0.15
[[inertia]]
name = "FLYWHEEL"
inertia = 0.3
[[inertia]]
name = "TRANS"
inertia = 0.04
[[inertia]]
name = "CAR"
inertia = 8
[[shaft]]
name = "nose"
from = "PULLEY"
to = "CRANK"
stiffness = 2e5
damping = 1
[[shaft]]
name = "crank"
from = "CRANK"
to = "FLYWHEEL"
stiffness = 5e5
damping = 2
[[shaft]]
name = "clutch"
from = "FLYWHEEL"
to = "TRANS"
stiffness = 2000
damping = 0.5
[[shaft]]
name = "halfshafts"
from = "TRANS"
to = "CAR"
stiffness = 1e4
damping = 3
[[pendulum_absorber]]
name = "CPVA"
attach = "FLYWHEEL"
mass = 0.2
count = 3
radius = 0.09
order = 2
damping = 0.003
[operating]
sweep = ["700 rpm", "6500 rpm"]
range = ["900 rpm", "6000 rpm"]
[[excitation]]
type = "harmonic"
at = "CRANK"
order = 2
amplitude = 80
[[excitation]]
type = "harmonic"
at = "CRANK"
order = 4
amplitude = 20
"""


@pytest.fixture(scope="module")
def result():
    model = torsion.loads(ENGINE)
    return model, campbell(model)


def test_strength_is_the_modal_excitation_at_the_crossing_speed(result):
    """Each crossing's strength |phi^T T_n| / max |phi| with the shape of
    natural_modes(system, speed=N_c) (the public solve at that speed) and the sources
    at N_c, to 1e-9 (two evaluations of the same sums)."""
    model, res = result
    system = torsion.assemble(model.train)
    assert len(res.crossings) == 3
    for c in res.crossings:
        md = torsion.natural_modes(system, speed=c.speed, count=5, damped=False)
        phi = np.real(md.shapes[:, c.mode - 1])
        load = evaluate(model, system, [c.speed])
        k = int(np.argmin(np.abs(load.orders - c.order)))
        ref = abs(load.torque[0, k, :] @ phi) / np.max(np.abs(phi))
        assert c.strength == pytest.approx(ref, rel=1e-9), (c.order, c.mode)


def test_the_hub_at_rest_crossing_is_weak(result):
    """Order 2 on the gearbox mode at 2619 rpm: relative strength 0.053 (it was 1.0);
    the order-4 crossings stay the references of their elements (1.0)."""
    _, res = result
    by = {(c.order, c.mode): c for c in res.crossings}
    weak = by[(2.0, 2)]
    assert weak.speed / RPM == pytest.approx(2619.4, abs=1.0)   # on the grid, interpolated
    assert weak.relative_strength < 0.1
    assert by[(4.0, 3)].relative_strength == pytest.approx(1.0)
    assert by[(4.0, 4)].relative_strength == pytest.approx(1.0)
    refs = res.significance["element_references"]
    assert refs["crank"]["mode"] == 4 and refs["halfshafts"]["mode"] == 3
