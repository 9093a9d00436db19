"""The schema of the ``[operating]`` and ``[[excitation]]`` tables (issue 10: each key
declared once; it drives reading, writing and the docs' key tables).

Independent checks: the class fields (``dataclasses.fields``) against the declared keys,
the docs page against a fresh rendering, and a model built in Python with a non-default
value in every declared field against the file it saves (each key written, read back to
the same object).
"""

import dataclasses
import inspect
import math
from pathlib import Path

import pytest

import torsion
from torsion.excitation.schema import SOURCE_SCHEMA
from torsion.io.docs_tables import PAGES, _classes, docs_table, render_docs
from torsion.io.excitation_file import EXCITATION_KEYS

ROOT = Path(__file__).resolve().parents[2]
CLASSES = _classes()
#: Keys that are no field of the class (alternatives and derived inputs, which are
#: parameters of its ``from_*`` constructors; defaults of the throws).
NOT_FIELDS = {"rated_power", "rated_apparent_power", "pole_pairs", "rated_speed", "firing_order",
              "mechanical_efficiency", "crank_angles", "bank", "bank_angle",
              "suction_pressure", "discharge_pressure", "exponent", "rated_torque"}
#: Class fields that are no key: the synthetic cycle takes the engine's crank, bore and
#: cycle (and ``fired`` is its motored twin's).
NOT_KEYS = {"excitation.synthetic": {"crank", "bore", "period", "fired"},
            "load": {"where"}}   # a load's place in the file, for its messages


@pytest.mark.parametrize("page", PAGES)
def test_every_generated_table_is_current(page):
    """Regenerate with ``python -m torsion.io.docs_tables``."""
    text = (ROOT / page).read_text(encoding="utf-8")
    assert render_docs(text) == text


@pytest.mark.parametrize("table", sorted(SOURCE_SCHEMA))
def test_the_docs_show_every_table(table):
    text = (ROOT / "docs/model-format-excitation.md").read_text(encoding="utf-8")
    assert docs_table(table) in text


@pytest.mark.parametrize("table", sorted(SOURCE_SCHEMA))
def test_the_schema_covers_the_class_fields(table):
    cls = CLASSES[table]
    names = {f.name for f in dataclasses.fields(cls)}
    attrs = {f.name for f in SOURCE_SCHEMA[table]}
    assert names - attrs == NOT_KEYS.get(table, set()), names - attrs
    plain = {f.name for f in SOURCE_SCHEMA[table] if f.kind != "special"}
    assert plain <= names | NOT_FIELDS
    for name in plain - names:   # a plain key of no field: an input of a from_* of the class
        assert any(name in inspect.signature(getattr(cls, m)).parameters
                   for m in dir(cls) if m.startswith("from_")), name
    assert {f.name for f in SOURCE_SCHEMA[table] if f.kind == "special"} <= names | NOT_FIELDS
    keys = [f.key for f in SOURCE_SCHEMA[table]]
    assert len(keys) == len(set(keys))
    if table.startswith("excitation.") and table not in ("excitation.synthetic",
                                                         "excitation.throw"):
        assert set(keys) <= EXCITATION_KEYS                # sub-tables are read apart


def _model(sources):
    train = torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 2.0)],
                          [torsion.Shaft("s", "A", "B", 1e5)])
    return torsion.Model(train=train, excitations=tuple(sources))


def _every_field_set():
    from torsion.excitation.cardan import CardanSource
    from torsion.excitation.electric import MotorStartup, ShortCircuit, VFDHarmonics
    from torsion.excitation.harmonic import HarmonicSource
    from torsion.excitation.propeller import PropellerSource, RippleSource

    return [
        HarmonicSource(at="B", order=2.5, amplitude=120.0, phase=0.3, name="h",
                       speed_exponent=2.0, reference_speed=100.0),
        PropellerSource(at="B", blades=4, fractions=(0.1, 0.05), rated_torque=5e3,
                        rated_speed=20.0, exponent=2.5, phases=(0.1, 0.2), name="p"),
        RippleSource(at="A", orders=(6.0, 12.0), amplitudes=(10.0, 5.0),
                     phases=(0.5, 1.0), name="r"),
        VFDHarmonics(at="A", pole_pairs=2, amplitudes=(30.0, 10.0), pulse_number=12,
                     slip=0.01, line_frequency=50.0, name="v"),
        CardanSource(at="B", angle=math.radians(12), torque=300.0, driven_inertia=0.5,
                     phase=0.2, max_order=6.0, name="c"),
        MotorStartup(at="A", line_frequency=60.0, pole_pairs=4, slip=(1.0, 0.5, 0.05),
                     average=(100.0, 200.0, 50.0), pulsating=(300.0, 150.0, 20.0),
                     name="m"),
        ShortCircuit(at="A", kind="line-to-line", x_subtransient=0.15, base_torque=9e3,
                     line_frequency=50.0, armature_time_constant=0.1, voltage=1.05,
                     start=0.02, name="sc"),
    ]


@pytest.mark.parametrize("src", _every_field_set(), ids=lambda s: s.type)
def test_a_source_built_in_python_saves_every_field_and_reloads_equal(src):
    import tomllib

    text = torsion.dumps(_model([src]))
    table = tomllib.loads(text)["excitation"][0]
    declared = {f.key for f in SOURCE_SCHEMA[f"excitation.{src.type}"]
                if f.kind != "special" and hasattr(src, f.name)}   # else an input
    assert set(table) == declared | {"type"}          # every field differs from its default
    again = torsion.loads(text, source="m.toml")
    assert again.excitations == (src,)
    assert torsion.dumps(again) == text


@pytest.mark.parametrize(("table", "message"), [
    ('type = "harmonic"\nat = "B"\norder = -1\namplitude = "1 N*m"',
     r"m.toml:9: \[\[excitation\]\] #1, key 'order': .*positive"),
    ('type = "propeller"\nat = "B"\nblades = 3\nrated_torque = "1 kN*m"\n'
     'rated_speed = "100 rpm"',
     r"key 'fractions': is missing \(amplitude of orders z, 2z"),
    ('type = "vfd"\nat = "A"\npole_pairs = 2\namplitudes = [0.1]',
     r"key 'amplitudes': plain numbers are fractions of 'rated_torque'"),
    ('type = "motor_startup"\nat = "A"\nline_frequency = 50\npole_pairs = 2\n'
     'slip = [1]\naverage = ["1 N*m"]\npulsating = ["1 N*m"]',
     r"key 'line_frequency': write the unit, e.g. \"50 Hz\""),
    ('type = "ripple"\nat = "A"\norders = [6, 12]\namplitudes = ["1 N*m"]',
     r"key 'amplitudes': expected 2 values \(one per order\)"),
    ('type = "cardan"\nat = "B"\nangle = "10 deg"\ndriven_inertia = "-1 kg*m^2"',
     r"key 'driven_inertia'"),
])
def test_errors_name_the_file_line_table_and_key(table, message):
    text = ('[[inertia]]\nname = "A"\ninertia = 1\n[[inertia]]\nname = "B"\ninertia = 2\n'
            '[[shaft]]\nname = "s"\nfrom = "A"\nto = "B"\nstiffness = 1e5\n')
    text = text.replace('stiffness = 1e5\n', 'stiffness = 1e5\n[[excitation]]\n' + table
                        + "\n")
    line = text.splitlines().index("[[excitation]]") + 1
    with pytest.raises(torsion.ModelFileError, match=message.replace("m.toml:9",
                                                                     f"m.toml:{line}")):
        torsion.loads(text, source="m.toml")


# --- [[limit]] ---------------------------------------------------------------------
def test_the_limit_keys_are_the_schema_keys():
    """The loader's key set of ``[[limit]]`` (``TABLE_KEYS``, which names an unknown key
    first) is exactly what the limit schema declares."""
    from torsion.criteria.schema import LIMIT_SCHEMA
    from torsion.io.model_file import TABLE_KEYS

    declared = set().union(*({f.key for f in v} for v in LIMIT_SCHEMA.values()))
    assert TABLE_KEYS["limit"] == declared


@pytest.mark.parametrize("table", [t for t in __import__(
    "torsion.criteria.schema", fromlist=["LIMIT_SCHEMA"]).LIMIT_SCHEMA if t != "limit"])
def test_the_limit_schema_covers_the_criterion_fields(table):
    from torsion.criteria.schema import LIMIT_SCHEMA
    from torsion.io.docs_tables import _classes

    cls = _classes()[table]
    names = {f.name for f in dataclasses.fields(cls)}
    fields = LIMIT_SCHEMA[table]
    plain = {f.name for f in fields if f.kind != "special"}
    assert plain <= names
    # the rest are common keys (range, speeds), names checked against the train, or
    # fixed by the type (dema's stresses and label; a C_K feature's name)
    rest = names - {f.name for f in fields} - {"range", "speeds"}
    expected = {"limit.dema": {"per_order", "combined", "label"},
                "limit.iacs_m68": {"feature"}, "limit.twist": set()}
    assert rest == expected.get(table, set()), rest


def _limits_model():
    from torsion.criteria import CK_FACTORS
    from torsion.criteria.angle import AngleLimit, TwistLimit
    from torsion.criteria.classification import IacsM68Limit
    from torsion.criteria.coupling import CouplingLimit
    from torsion.criteria.endurance import GoodmanLimit
    from torsion.criteria.gear import GearLimit
    from torsion.criteria.heat import HeatLimit
    from torsion.criteria.stress import StressLimit

    train = torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 2.0),
                                torsion.Inertia("C", 3.0)],
                          [torsion.Shaft("s", "A", "B", 1e5, diameter=0.05)],
                          [torsion.Gear("g", "B", "C", 2.0)])
    limits = (
        AngleLimit("A", 0.002, basis="combined", part="vibratory", range=(10.0, 50.0),
                   rolling_stations=("A", "B")),
        TwistLimit(("A", "B"), 0.003, basis="combined", speeds="sweep"),
        HeatLimit(1200.0, element="s"), HeatLimit(50.0, at="B"),
        StressLimit("s", 3e7, 4e7, nominal=True, label="rule"),
        StressLimit("s", 34.47e6, 48.26e6, label="DEMA"),
        GoodmanLimit("s", 6e8, finish="ground", surface_factor=0.9, size_factor=0.8,
                     reliability=0.95, misc_factor=0.9, safety_factor=1.5,
                     mean_stress=2e7),
        IacsM68Limit("s", 6e8, 0.6, 12.0, diameter=0.06),
        IacsM68Limit("s", 6e8, CK_FACTORS["keyway_tapered"], 12.0,
                     feature="keyway_tapered", speeds="operating"),
        CouplingLimit("s", tkw=500.0, pkw=80.0, tkmax=2000.0, frequency_factor=True,
                      temperature_factor=1.2),
        GearLimit("g", 800.0, fraction=0.3, transmitted_torque=600.0),
    )
    return torsion.Model(train=train, limits=limits)


def test_limits_built_in_python_save_and_reload_equal():
    model = _limits_model()
    text = torsion.dumps(model)
    again = torsion.loads(text, source="m.toml")
    assert again.limits == model.limits
    assert torsion.dumps(again) == text
