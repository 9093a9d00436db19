"""The forced response says when no damping bounds its resonant amplitudes."""

import pytest

import torsion
from torsion.analysis.forced_result import UNDAMPED_NOTE
from torsion.io.model_file import loads

FAN = """
[model]
name = "fan"
[[inertia]]
name = "MOTOR"
inertia = "12 kg*m^2"{station}
[[inertia]]
name = "FAN"
inertia = "95 kg*m^2"
[[shaft]]
name = "fan shaft"
from = "MOTOR"
to = "FAN"
stiffness = "4.0e5 N*m/rad"{shaft}
[[excitation]]
type = "harmonic"
at = "MOTOR"
order = 2
amplitude = "150 N*m"
[operating]
sweep = ["300 rpm", "1800 rpm"]
"""


@pytest.mark.parametrize("station, shaft, undamped", [
    ("", "", True),
    ("", '\ndamping = "20 N*m*s/rad"', False),
    ('\ndamping = "2 N*m*s/rad"', "", False),
    ("", "\ndynamic_magnifier = 8", False),
])
def test_undamped_note(station, shaft, undamped):
    r = torsion.Analysis(loads(FAN.format(station=station, shaft=shaft))).response()
    assert (UNDAMPED_NOTE in r.notes) is undamped
    assert (UNDAMPED_NOTE in r.to_dict()["notes"]) is undamped
