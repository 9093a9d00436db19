"""[[measurement]] tables: read from the declared keys, written back, bad input located."""

import pytest

import torsion
from torsion.errors import ModelError, ModelFileError
from torsion.model.measurement import Measurement

MODEL = """
[model]
name = "m"
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 2.0
[[shaft]]
name = "s"
from = "A"
to = "B"
stiffness = 1e5

[[measurement]]
file = "coast.csv"
station = "B"
orders = [6, 9.5]
signal = "angle"
tacho = "pulses"
pulses_per_rev = 2
label = "coast-down"
"""


def test_read_and_round_trip():
    model = torsion.loads(MODEL)
    (m,) = model.measurements
    assert m == Measurement("coast.csv", "B", (6.0, 9.5), "angle", tacho="pulses",
                            pulses_per_rev=2, label="coast-down")
    text = torsion.dumps(model)
    assert "orders = [6, 9.5]" in text
    assert torsion.loads(text).measurements == model.measurements


@pytest.mark.parametrize("edit, where", [
    (('station = "B"', 'station = "C"'), "key 'station': no station 'C'"),
    (('orders = [6, 9.5]', 'orders = [6, -9]'), "key 'orders': expected positive numbers"),
    (('tacho = "pulses"', 'speed = "s"\ntacho = "pulses"'), "key 'speed': give the speed"),
    (('tacho = "pulses"', ''), "key 'speed': give the speed"),
    (('pulses_per_rev = 2', 'pulses_per_rev = 0'), "key 'pulses_per_rev'"),
    (('label = "coast-down"', 'lable = "x"'), "key 'lable': unknown key (did you mean"),
])
def test_bad_input_one_located_line(edit, where):
    with pytest.raises(ModelFileError) as exc:
        torsion.loads(MODEL.replace(*edit, 1), "m.toml")
    msg = str(exc.value)
    assert msg.startswith("m.toml:16: [[measurement]] #1") and where in msg, msg


def test_one_speed_source_from_python():
    with pytest.raises(ModelError) as exc:
        Measurement("f.csv", "A", (1.0,), "angle")
    assert exc.value.key == "speed"
