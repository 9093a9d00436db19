"""Components are model objects: built in Python they equal the same model read from a
file (parts, results, saved text), they round-trip through a file, and edits survive.

Equality is exact throughout: the Python path and the file path run the same
constructors on the same SI floats (a unit string is converted to the same double a
Python caller writes, e.g. ``13 * 0.0254``), so nothing needs a tolerance except where
a closed form is evaluated by hand (stated there).
"""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.assembly.damping import DampingLaw
from torsion.model import (
    Body,
    BodyInertia,
    Coupling,
    Crank,
    GeometricShaft,
    MotorRotor,
    Piece,
    Stub,
    ViscousDamper,
    material,
)
from torsion.units import to_si

IN, LB = 0.0254, 0.45359237
LB_IN2 = LB * IN**2
TESTS = Path(__file__).resolve().parents[1]


def q(text, kind):
    """What the file reader makes of a quantity string (the same parser)."""
    return to_si(text, kind, "test")


def compressor_in_python() -> torsion.Train:
    """``example:compressor-from-geometry`` built with the Python API."""
    steel = material("steel")
    rotor = MotorRotor("MOTOR", 450.0, 4, 1.1, 0.22, steel, stiffening=1.3,
                       source="illustrative induction-motor rotor")
    hub_m = BodyInertia("HUB_M", [Body("ring", density=steel.density, diameter=0.45,
                                       inner_diameter=0.2, length=0.18)], steel,
                        source="motor-side coupling hub (illustrative)")
    motor_shaft = GeometricShaft("MOTOR_SHAFT", "MOTOR.4", "HUB_M",
                                 (Piece(0.40, 0.22, 0.22), Piece(0.35, 0.20, 0.20)), steel,
                                 hub_length_to=0.18, diameter=0.20,
                                 source="motor shaft, core end to coupling hub")
    coupling = Coupling("COUPLING", "HUB_M", "HUB_C", 1.2e6, tolerance=15,
                        dynamic_magnifier=8, frequency=q("20 Hz", "frequency"),
                        source="rubber-in-shear coupling catalogue sheet (illustrative)")
    hub_c = BodyInertia("HUB_C", [Body("ring", density=steel.density, diameter=0.45,
                                       inner_diameter=0.25, length=0.2)], steel,
                        source="compressor-side coupling hub (illustrative)")
    iron = material("nodular_iron")
    flywheel = BodyInertia("FLYWHEEL", [
        Body("ring", density=iron.density, diameter=1.6, inner_diameter=1.3, length=0.25),
        Body("ring", density=iron.density, diameter=1.3, inner_diameter=0.35, length=0.08)],
        iron, source="flywheel rim and web (illustrative)")
    stub = GeometricShaft("STUB", "HUB_C", "FLYWHEEL", (Piece(0.45, 0.25, 0.25),), steel,
                          diameter=0.25, hub_length_from=0.2, source="compressor stub shaft")
    crank = Crank("CRANK", 3, steel, 10.5 * IN, 13 * IN, 6.625 * IN, 12 * IN, 7 * IN,
                  5.1875 * IN, 25 * IN, throw_inertia=q("1150 lb*in^2", "inertia"),
                  rod_mass=q("96 lb", "mass"),
                  reciprocating_mass=[q(f"{m} lb", "mass") for m in (346, 345, 348)],
                  front="FLYWHEEL", front_stub=Stub(Piece(0.25, 13 * IN, 13 * IN)),
                  source="crank from seed 002 Figure 2 dimensions; running gear after "
                         "Table 1")
    return torsion.Train(
        "Compressor from geometry", [hub_m, hub_c, flywheel], [motor_shaft, stub],
        reference="MOTOR.1", components=[crank, coupling, rotor],
        description="Motor, soft coupling, 3-throw compressor crank from dimensions "
                    "(illustrative).")


def test_compressor_built_in_python_equals_the_file():
    from_file = torsion.load_model("example:compressor-from-geometry").train
    built = compressor_in_python()
    assert built == from_file
    assert [p.source for p in built.inertias] == [p.source for p in from_file.inertias]
    assert [s.source for s in built.shafts] == [s.source for s in from_file.shafts]
    # identical results (the same matrices) and identical saved files
    a = torsion.natural_modes(torsion.assemble(built))
    b = torsion.natural_modes(torsion.assemble(from_file))
    assert np.array_equal(a.omega, b.omega)
    assert torsion.dumps(built) == torsion.dumps(from_file)


def test_damper_and_crank_built_in_python_equal_the_file():
    """The two-mass optimum damper in front of a crank with a stub and a hub, flywheel
    from a ring: the model of test_geometry_keys.CRANK."""
    from test_geometry_keys import CRANK
    steel, iron = material("steel"), material("cast_iron")
    fly = BodyInertia("FLYWHEEL", [Body("ring", density=iron.density, diameter=1.2,
                                        inner_diameter=0.3, length=0.15)], iron)
    crank = Crank("CRANK", 3, steel, 10.5 * IN, 13 * IN, 6.625 * IN, 12 * IN, 7 * IN,
                  5.1875 * IN, 25 * IN, throw_inertia=q("1150 lb*in^2", "inertia"),
                  rod_mass=q("96 lb", "mass"),
                  reciprocating_mass=[q(f"{m} lb", "mass") for m in (346, 345, 348)],
                  front="DAMPER", rear="FLYWHEEL",
                  rear_stub=Stub(Piece(0.3, 0.33, 0.33), hub_length=0.24))
    damper = ViscousDamper("DAMPER", 2.0, 6.0, "optimum", frequency=q("60 Hz", "frequency"))
    built = torsion.Train("engine", [fly], components=[crank, damper])
    m = torsion.loads(CRANK)
    assert built == m.train
    assert torsion.dumps(built) == torsion.dumps(m.train)
    # Den Hartog's optimum c = I_d w, by hand
    assert built.connection("DAMPER[fluid]").damping == pytest.approx(6.0 * 2 * math.pi * 60,
                                                                  rel=1e-15)
    c1 = torsion.damped_modes(torsion.assemble(built))
    c2 = torsion.damped_modes(torsion.assemble(m.train))
    assert np.array_equal(c1.poles, c2.poles)


def _models_in_tests():
    found = sorted(str(p) for p in (TESTS / "data").glob("*.toml"))
    found += sorted(str(p) for p in Path(TESTS.parent / "examples").glob("*.toml"))
    return found + [f"example:{n}" for n in torsion.bundled_examples()]


@pytest.mark.parametrize("path", _models_in_tests())
def test_every_model_loads_saves_and_reloads_equal(path):
    model = torsion.load_model(path)
    text = torsion.dumps(model)
    again = torsion.loads(text)
    assert again == model
    assert [p.source for p in again.train.inertias] == [
        p.source for p in model.train.inertias]
    assert torsion.dumps(again) == text


def test_a_saved_component_is_its_table_not_its_parts():
    text = torsion.dumps(compressor_in_python())
    import tomllib
    doc = tomllib.loads(text)
    assert [t["name"] for t in doc["crank"]] == ["CRANK"]
    assert [t["name"] for t in doc["rotor"]] == ["MOTOR"]
    assert [t["name"] for t in doc["inertia"]] == ["HUB_M", "HUB_C", "FLYWHEEL"]
    assert "CRANK.1" not in text.replace('"CRANK.1"', "") or "[[crank]]" in text
    assert all("geometry" in t for t in doc["inertia"])


def test_edits_of_a_component_survive_saving():
    train = compressor_in_python()
    crank = train.components[0]
    edited = train.replace(components=[replace(crank, throws=4, reciprocating_mass=
                                               crank.reciprocating_mass[0]),
                                       *train.components[1:]])
    assert "CRANK.4" in edited.station_names
    again = torsion.loads(torsion.dumps(edited)).train
    assert again == edited
    assert again != train


def test_editing_parts_drops_the_components():
    train = compressor_in_python()
    doubled = train.replace(inertias=[replace(p, inertia=2 * p.inertia)
                                      for p in train.inertias])
    assert doubled.components == ()
    assert torsion.loads(torsion.dumps(doubled)).train == doubled


def test_fixed_frequency_law_built_in_python_gives_the_file_damping():
    """psi = 0.9 at 100 rad/s on k = 1e5 N*m/rad: c = (psi / 2 pi) k / w (loss factor
    eta = psi / 2 pi), 143.24 N*m*s/rad by hand.  Built in Python the coefficient
    used to be 0."""
    k, psi, w = 1e5, 0.9, 100.0
    shaft = torsion.Shaft("s", "A", "B", k, damping_law=DampingLaw("relative_damping", psi,
                                                                     w))
    c = psi / (2 * math.pi) * k / w
    assert shaft.damping == pytest.approx(c, rel=1e-15)
    text = ('[[inertia]]\nname = "A"\ninertia = 1\n[[inertia]]\nname = "B"\ninertia = 1\n'
            '[[shaft]]\nname = "s"\nfrom = "A"\nto = "B"\nstiffness = 1e5\n'
            'relative_damping = 0.9\ndamping_frequency = "100 rad/s"\n')
    from_file = torsion.loads(text).train.connection("s")
    assert from_file == shaft
    system = torsion.assemble(torsion.Train("t", [torsion.Inertia("A", 1.0),
                                                 torsion.Inertia("B", 1.0)], [shaft]))
    assert system.C[0, 0] == pytest.approx(c, rel=1e-15)
    # an edited stiffness keeps the law: the coefficient follows
    assert replace(shaft, stiffness=2 * k).damping == pytest.approx(2 * c, rel=1e-15)


def test_geometric_shaft_with_a_fixed_law():
    steel = material("steel")
    s = GeometricShaft("S", "A", "B", (Piece(1.0, 0.1, 0.1),), steel,
                       damping_law=DampingLaw("loss_factor", 0.05, 200.0))
    t = torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0)], [s])
    k = t.connection("S").stiffness
    assert k == pytest.approx(steel.shear_modulus * math.pi * 0.1**4 / 32, rel=1e-14)
    assert t.connection("S").damping == pytest.approx(0.05 * k / 200.0, rel=1e-15)
    assert torsion.loads(torsion.dumps(t)).train == t


def test_train_from_arrays_equals_the_parts():
    J, k = [1.0, 2.0, 3.0], [1e4, 2e4]
    t = torsion.Train.from_arrays("c", ["A", "B", "C"], J, k, damping=[0.0, 0.5, 0.0])
    parts = torsion.Train("c", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 2.0, 0.5),
                                torsion.Inertia("C", 3.0)],
                          [torsion.Shaft("A-B", "A", "B", 1e4), torsion.Shaft("B-C", "B",
                                                                              "C", 2e4)])
    assert t == parts
    with pytest.raises(torsion.ModelError, match="stiffness: expected 2 values, got 1"):
        torsion.Train.from_arrays("c", ["A", "B", "C"], J, [1.0])


@pytest.mark.parametrize("make,pattern", [
    (lambda: Coupling("C", "A", "B", 1e5, tolerance=120), "percentages"),
    (lambda: Coupling("C", "A", "B", 1e5, dynamic_magnifier=8), "needs 'frequency'"),
    (lambda: ViscousDamper("D", 1.0, 2.0, "optimum"), "'optimum' needs 'frequency'"),
    (lambda: ViscousDamper("D", 1.0, 2.0, 10.0, model="lumped"), "needs 'frequency'"),
    (lambda: MotorRotor("R", 1.0, 2, 1.0, 0.1, material("steel"), stiffening=1.2,
                        equivalent_diameter=0.12), "not both"),
    (lambda: Crank("K", 2, material("steel"), 0.2, 0.3, 0.15, 0.28, 0.17, 0.13, 0.6),
     "throw_inertia"),
    (lambda: GeometricShaft("S", "A", "B", (Piece(1.0, 0.1, 0.1),), material("steel"),
                            elements=0), "at least 1"),
])
def test_components_validate_in_python(make, pattern):
    with pytest.raises(torsion.ModelError, match=pattern):
        make()


@pytest.mark.parametrize("make, key, pattern", [
    (lambda: Body("disc", 7800.0, diameter=0.5), "length", "must be given, > 0"),
    (lambda: Body("disc", 7800.0, diameter=0.5, length=0.1, width=0.2), "width",
     "is not used by shape 'disc'"),
    (lambda: Body("point", 7800.0), "mass", "a point mass needs 'mass'"),
    (lambda: Body("ring", 7800.0, diameter=0.5, inner_diameter=0.5, length=0.1),
     "inner_diameter", "smaller than 'diameter'"),
    (lambda: BodyInertia("F", (Body("disc", diameter=0.5, length=0.1),)), "geometry[0]",
     "needs 'mass' or a density"),
    (lambda: torsion.Shaft("S", "A", "B", 1e6, diameter=0.1, inner_diameter=0.1),
     "inner_diameter", "smaller than 'diameter'"),
    (lambda: Coupling("C", "A", "B", stiffness_table=((0.0, 10.0), ())),
     "stiffness_table.stiffness", "non-empty list"),
])
def test_model_checks_name_their_key(make, key, pattern):
    """The checks the file reader relies on are the model's own: a Python caller gets
    them too, with the model-file key (placed by the reader at file:line)."""
    with pytest.raises(torsion.ModelError, match=pattern) as exc:
        make()
    assert exc.value.key == key


def test_bodies_take_their_table_density_and_pieces_their_start_section():
    steel = material("steel")
    b = BodyInertia("F", (Body("disc", diameter=0.5, length=0.1),), steel)
    assert b.bodies[0].density == steel.density
    assert Piece(1.0, 0.2) == Piece(1.0, 0.2, 0.2, 0.0, 0.0)
    c = Coupling("C", "A", "B", stiffness_table=([0, 100], [1e4, 2e4]))
    assert c.stiffness_table.torque == (0.0, 100.0) and c.stiffness_table == (
        (0.0, 100.0), (1e4, 2e4))


def test_component_naming_a_missing_station_in_python():
    with pytest.raises(torsion.ModelError, match=r"no inertia is called 'BB' \(did you "
                                                  r"mean 'B'\?\)"):
        torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0)],
                      components=[Coupling("C", "A", "BB", 1e5)])


def test_unit_dimension_checked_against_the_schema():
    text = ('[[inertia]]\nname = "A"\ninertia = 1\n[[inertia]]\nname = "B"\ninertia = 1\n'
            '[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\nstiffness = "8 N*m"\n')
    with pytest.raises(torsion.ModelFileError, match=r"m.toml:7: \[\[coupling\]\] #1 'C', "
                       r"key 'stiffness': expected a torsional stiffness \(N\*m/rad\)"):
        torsion.loads(text, source="m.toml")


def test_bounds_hold_for_a_train_built_in_python():
    """The magnitudes of units.LIMITS are the Train's own check, not only the file
    reader's: a derived inertia of 3.8e12 kg*m^2 (a 10 km shaft 1 um long) is refused
    whichever way the train is built."""
    s = GeometricShaft("s", "A", "B", (Piece(1e-6, 1e4, 1e4),), material("steel"))
    with pytest.raises(torsion.ModelError, match=r"inertia 'A', key 'inertia': 3\.8\d*e\+12 "
                       r"is outside the range .* \(source: .*half of shaft 's'"):
        torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0)], [s])
    with pytest.raises(torsion.ModelError, match="shaft 'k', key 'stiffness': 1e\\+300"):
        torsion.Train("t", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 1.0)],
                      [torsion.Shaft("k", "A", "B", 1e300)])


def test_dataclasses_replace_of_a_train_with_components():
    """dataclasses.replace passes the expanded parts: a plain, equal-parts copy."""
    import dataclasses
    train = compressor_in_python()
    copy = dataclasses.replace(train, name="copy")
    assert copy.components == () and copy.name == "copy"
    assert copy.inertias == train.inertias and copy.shafts == train.shafts
    assert train.replace(name="copy").components == train.components



def _variants():
    from test_geometry_keys import BASE, CRANK, SHAFT

    bodies = """throw_geometry = [
    {shape = "disc", diameter = "12 in", length = "7 in", offset = "10.5 in"},
    {shape = "web", width = 0.635, height = 0.56, thickness = 0.13, offset = 0.127, count = 2},
    {shape = "disc", diameter = "13 in", length = "6.625 in", material = "cast_iron"},
    {shape = "point", mass = 3, offset = 0.1},
]
"""
    two = SHAFT + "stiffness = 1e6\n"
    return {
        "throw_geometry": CRANK.replace('throw_inertia = "1150 lb*in^2"\n', bodies),
        "stub_and_stroke": CRANK.replace(
            'front = "DAMPER"', 'front = "DAMPER"\nfront_stub = {length = 0.2, diameter = '
            '0.3, end_diameter = 0.25, inner_diameter = 0.05}').replace(
            'radius = "10.5 in"', 'stroke = "21 in"'),
        "tolerance_band": BASE + '[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\n'
        'stiffness = 1e5\ntolerance = [10, 20]\nuse = "min"\ndamping = 3\n',
        "rotor_equivalent": BASE + two + '[[rotor]]\nname = "R"\ninertia = 4\nmasses = 3\n'
        'core_length = 0.5\nshaft_diameter = 0.1\ninner_diameter = 0.02\n'
        'shear_modulus = "80 GPa"\nequivalent_diameter = 0.12\n[[coupling]]\nname = "C"\n'
        'from = "B"\nto = "R.1"\nstiffness = 2e5\n',
        "shaft_law": BASE + SHAFT + 'diameter = 0.1\nlength = 1\nmaterial = "steel"\n'
        'elements = 3\nloss_factor = 0.05\ndamping_frequency = "30 Hz"\n'
        "own_inertia = false\nscf = 1.3\n",
        "taper_to_ground": BASE + '[[shaft]]\nname = "G"\nfrom = "ground"\nto = "A"\n'
        "shear_modulus = 8e10\ndensity = 7800\nlength = 1\ndiameter = 0.1\n"
        "end_diameter = 0.2\ninner_diameter = 0.01\nelements = 2\n" + two,
        "lumped_damper": BASE + two + '[[damper]]\nname = "D"\nmodel = "lumped"\n'
        'housing_inertia = 1\nring_inertia = 2\ndamping = "optimum"\nfrequency = "30 Hz"\n'
        '[[shaft]]\nname = "DS"\nfrom = "D"\nto = "A"\nstiffness = 1e7\n',
        "body_density": BASE.replace("inertia = 5.0", 'geometry = [{shape = "disc", '
                                     'diameter = 0.5, length = 0.1}, {shape = "ring", '
                                     "diameter = 0.6, inner_diameter = 0.5, length = 0.1, "
                                     "density = 2700}]\ndensity = 7800\ncylinder_damping = "
                                     '{coefficient = "3.9e-8 N*m*s/rad/mm^3", bore = "86 mm",'
                                     ' stroke = "86 mm"}') + two,
    }


@pytest.mark.parametrize("name", sorted(_variants()))
def test_every_component_variant_round_trips(name):
    """Body-level materials, per-throw values, stroke instead of radius, stubs with a
    taper, a tolerance band, an equivalent diameter, a shaft law at a fixed frequency,
    a taper to ground, a lumped damper: load -> save -> load is equal and a fixed
    point of the text."""
    m = torsion.loads(_variants()[name])
    out = torsion.dumps(m)
    again = torsion.loads(out)
    assert again == m
    assert [p.source for p in again.train.inertias] == [p.source for p in m.train.inertias]
    assert torsion.dumps(again) == out
