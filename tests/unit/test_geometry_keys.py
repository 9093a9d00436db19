"""Model-file keys for geometry and components: values, sources, errors, round trips."""

import math
import subprocess
import sys

import pytest

import torsion
from torsion.io.model_file import TOP_LEVEL

BASE = """
[model]
name = "t"
[[inertia]]
name = "A"
inertia = 10.0
[[inertia]]
name = "B"
inertia = 5.0
"""

SHAFT = """
[[shaft]]
name = "S"
from = "A"
to = "B"
"""


def load(extra: str):
    return torsion.loads(BASE + extra, source="m.toml")


def test_top_level_tables():
    assert {"crank", "coupling", "damper", "rotor"} <= set(TOP_LEVEL)


def test_uniform_shaft_from_geometry_and_source():
    m = load(SHAFT + 'diameter = "0.2 m"\nlength = "1.5 m"\nmaterial = "steel"\n')
    s = m.train.connection("S")
    jp = math.pi * 0.2**4 / 32
    assert s.stiffness == pytest.approx(79.3e9 * jp / 1.5, rel=1e-14)
    assert s.diameter == 0.2   # also the stress section
    assert "solid section D=0.2 m, L=1.5 m, G=79.3 GPa" in s.source and "steel" in s.source
    half = 7800 * jp * 1.5 / 2
    assert m.train.inertia("A").inertia == pytest.approx(10 + half, rel=1e-14)
    assert "half of shaft 'S'" in m.train.inertia("A").source


def test_explicit_modulus_no_own_inertia():
    m = load(SHAFT + 'diameter = "0.2 m"\nlength = "1.5 m"\nshear_modulus = "80 GPa"\n'
             "own_inertia = false\n")
    assert m.train.inertia("A").inertia == 10.0
    assert "G=80 GPa" in m.train.connection("S").source


def test_stepped_and_tapered_sections_and_hub():
    m = load(SHAFT + 'material = "steel"\nsections = [\n'
             '  {length = "0.5 m", diameter = "0.2 m"},\n'
             '  {length = "1.0 m", diameter = "0.2 m", end_diameter = "0.1 m", '
             'inner_diameter = "0.05 m"},\n]\nhub_length_to = "0.3 m"\n')
    s = m.train.connection("S")
    assert "2 sections" not in s.source and "3 sections in series" in s.source
    assert "1/3 penetration" in s.source
    # hub adds 0.1 m of the end section (D 0.1, bore 0.05)
    from torsion.model.geometry import Piece, ShaftGeometry, material
    g = ShaftGeometry((Piece(0.5, 0.2, 0.2), Piece(1.0, 0.2, 0.1, 0.05, 0.05),
                       Piece(0.1, 0.1, 0.1, 0.05, 0.05)), material("steel"))
    assert s.stiffness == pytest.approx(g.stiffness(), rel=1e-14)


def test_inertia_geometry():
    m = torsion.loads(BASE.replace("inertia = 5.0", 'geometry = {shape = "disc", '
                                   'diameter = "0.5 m", length = "0.1 m"}\n'
                                   'material = "steel"') + SHAFT + "stiffness = 1e6\n")
    b = m.train.inertia("B")
    mass = 7800 * math.pi * 0.25**2 * 0.1
    assert b.inertia == pytest.approx(mass * 0.25 / 8, rel=1e-14)
    assert "disc D=0.5 m" in b.source


BAD = [
    (SHAFT + 'stiffness = 1e6\nlength = "1 m"\ndiameter = "0.1 m"\nmaterial = "steel"\n',
     r"\[\[shaft\]\] #1 'S', key 'stiffness': give 'stiffness' or the shaft's geometry"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\n', r"key 'material'.*needs 'material'"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nmaterial = "unobtainium"\n',
     r"key 'material': unknown material"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nmaterial = "steel"\nshear_modulus = 8e10\n',
     r"key 'shear_modulus': give 'material' or 'shear_modulus', not both"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nmaterial = "steel"\ndensity = 7000\n',
     r"key 'density': 'material' sets the density"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nshear_modulus = 8e10\n',
     r"needs 'density'"),
    (SHAFT + 'length = "1 m"\nmaterial = "steel"\n', r"needs 'diameter' and 'length'"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nmaterial = "steel"\nelements = 0\n',
     r"key 'elements': must be at least 1"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nmaterial = "steel"\nelement = 3\n',
     r"key 'element': unknown key \(did you mean 'elements'\?\)"),
    (SHAFT + 'material = "steel"\nlength = "1 m"\nsections = [{length = "1 m", diameter = '
     '"0.1 m"}]\n', r"key 'length': with 'sections'"),
    (SHAFT + 'material = "steel"\nsections = [{length = "1 m", diametr = "0.1 m"}]\n',
     r"key 'sections\[0\]\.(diameter|diametr)'"),
    (SHAFT + 'diameter = "0.1 m"\ninner_diameter = "0.1 m"\nlength = "1 m"\n'
     'material = "steel"\n', r"smaller than"),
    (SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\nmaterial = "steel"\nown_inertia = 1\n',
     r"key 'own_inertia': expected true or false"),
    ('[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\nstiffness = 1e5\n'
     'dynamic_magnifier = 8\n', r"needs 'frequency'"),
    ('[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\nstiffness = 1e5\n'
     'dynamic_magnifier = 8\nrelative_damping = 0.8\nfrequency = \"100 rad/s\"\n', r"give one of"),
    ('[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\nstiffness = 1e5\ntolerance = 120\n',
     r"percentages"),
    ('[[damper]]\nname = "D"\nhousing_inertia = 1\nring_inertia = 2\ndamping = "optimum"\n',
     r"'optimum' needs 'frequency'"),
    ('[[damper]]\nname = "D"\nhousing_inertia = 1\nring_inertia = 2\n', r"key 'damping'"),
    ('[[crank]]\nname = "K"\nthrows = 2\nmaterial = "steel"\n', r"radius"),
    ('[[coupling]]\nname = "C"\nfrom = "A"\nto = "BB"\nstiffness = 1e5\n',
     r"m.toml:\d+: \[\[coupling\]\] #1 'C', key 'to': no inertia is called 'BB' "
     r"\(did you mean 'B'\?\)"),
    ('[[rotor]]\nname = "R"\ninertia = 1\nmasses = 2\ncore_length = 1\nshaft_diameter = 0.1\n'
     'material = "steel"\nstiffening = 1.2\nequivalent_diameter = 0.12\n', r"not both"),
]


@pytest.mark.parametrize("extra,pattern", BAD)
def test_bad_inputs(extra, pattern):
    with pytest.raises(torsion.ModelError, match=pattern):
        load(extra)


def test_bad_inertia_geometry():
    with pytest.raises(torsion.ModelError, match="give 'inertia' or 'geometry'"):
        torsion.loads(BASE.replace("inertia = 5.0", 'inertia = 5.0\ngeometry = {shape = '
                                   '"disc", diameter = 1, length = 1}'))
    with pytest.raises(torsion.ModelError, match=r"geometry.shape.*(hexagon|expected one)"):
        torsion.loads(BASE.replace("inertia = 5.0", 'geometry = {shape = "hexagon"}'))
    with pytest.raises(torsion.ModelError, match="needs 'mass'"):
        torsion.loads(BASE.replace("inertia = 5.0", 'geometry = {shape = "disc", '
                                   'diameter = 1, length = 1}'))


def test_cli_bad_geometry_exit_2(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(BASE + SHAFT + 'diameter = "0.1 m"\nlength = "1 m"\n')
    r = subprocess.run([sys.executable, "-m", "torsion", "modes", str(p)], capture_output=True,
                       text=True)
    assert r.returncode == 2
    assert r.stderr.startswith("torsion: error:") and "Traceback" not in r.stderr
    assert "bad.toml:" in r.stderr and "'S'" in r.stderr


CRANK = """
[model]
name = "engine"
[[inertia]]
name = "FLYWHEEL"
geometry = {shape = "ring", diameter = "1.2 m", inner_diameter = "0.3 m", length = "0.15 m"}
material = "cast_iron"
[[crank]]
name = "CRANK"
throws = 3
material = "steel"
journal_diameter = "13 in"
journal_length = "6.625 in"
pin_diameter = "12 in"
pin_length = "7 in"
web_thickness = "5.1875 in"
web_width = "25 in"
radius = "10.5 in"
throw_inertia = "1150 lb*in^2"
rod_mass = "96 lb"
reciprocating_mass = ["346 lb", "345 lb", "348 lb"]
front = "DAMPER"
rear = "FLYWHEEL"
rear_stub = {length = "0.3 m", diameter = "0.33 m", hub_length = "0.24 m"}
[[damper]]
name = "DAMPER"
housing_inertia = "2 kg*m^2"
ring_inertia = "6 kg*m^2"
damping = "optimum"
frequency = "60 Hz"
"""


def test_crank_component():
    t = torsion.loads(CRANK).train
    names = t.station_names
    assert names == ("DAMPER.ring", "DAMPER", "CRANK.1", "CRANK.2", "CRANK.3", "FLYWHEEL")
    assert t.reference_station == "FLYWHEEL"   # the first [[inertia]] stays the reference
    k = t.connection("CRANK[1-2]").stiffness
    assert "mean of Carter" in t.connection("CRANK[1-2]").source
    assert t.connection("CRANK[front]").stiffness == pytest.approx(2 * k, rel=1e-15)
    from torsion.model.components import series
    from torsion.model.geometry import Piece, ShaftGeometry, material
    stub = ShaftGeometry((Piece(0.3, 0.33, 0.33), Piece(0.08, 0.33, 0.33)),
                         material("steel")).stiffness()
    assert t.connection("CRANK[rear]").stiffness == pytest.approx(series(stub, 2 * k),
                                                                  rel=1e-14)
    fluid = t.connection("DAMPER[fluid]")
    assert fluid.stiffness == 0 and fluid.damping == pytest.approx(6 * 2 * math.pi * 60)
    lb_in2 = 0.45359237 * 0.0254**2
    assert t.inertia("CRANK.1").inertia / lb_in2 == pytest.approx(
        1150 + 2 / 3 * 96 * 10.5**2 + 0.5 * 378 * 10.5**2, rel=1e-12)


@pytest.mark.parametrize("text", [
    CRANK,
    BASE + SHAFT + 'diameter = "0.2 m"\nlength = "1.5 m"\nmaterial = "steel"\nelements = 4\n',
    BASE + SHAFT + 'material = "aluminium"\nsections = [{length = "1 m", diameter = "0.1 m", '
    'end_diameter = "0.2 m"}]\n',
    BASE + '[[coupling]]\nname = "C"\nfrom = "A"\nto = "B"\nstiffness = "1e5 N*m/rad"\n'
    'tolerance = 15\nuse = "max"\nrelative_damping = 0.9\nfrequency = "30 Hz"\n',
    BASE + SHAFT + 'stiffness = 1e6\n[[rotor]]\nname = "R"\ninertia = 4\nmasses = 3\n'
    'core_length = 0.5\nshaft_diameter = 0.1\nmaterial = "steel"\n[[coupling]]\nname = "C"'
    '\nfrom = "B"\nto = "R.1"\nstiffness = 2e5\n',
    BASE + SHAFT + 'stiffness = 1e6\n[[damper]]\nname = "D"\nmodel = "lumped"\nattach = "B"\n'
    'housing_inertia = 1\nring_inertia = 2\ndamping = 300\nfrequency = \"200 rad/s\"\n',
    BASE + SHAFT + 'stiffness = 1e6\n[[damper]]\nname = "D"\nattach = "B"\n'
    'housing_inertia = 1\nring_inertia = 2\ndamping = 300\n',
])
def test_round_trip_writes_the_spec(text):
    m = torsion.loads(text)
    out = torsion.dumps(m)
    again = torsion.loads(out)
    assert again.train == m.train
    assert [p.source for p in again.train.inertias] == [p.source for p in m.train.inertias]
    assert torsion.dumps(again) == out
    # what the user wrote, not derived numbers: every table comes back as the same
    # table with the same keys (values in SI), no expanded part is written
    import tomllib
    wrote, saved = tomllib.loads(text), tomllib.loads(out)
    for key in ("inertia", "shaft", "gear", "crank", "coupling", "damper", "rotor"):
        rows, again_rows = wrote.get(key, []), saved.get(key, [])
        assert [set(r) for r in again_rows] == [set(r) for r in rows], key


def test_changed_train_is_written_as_numbers():
    m = torsion.loads(CRANK)
    from dataclasses import replace
    t = m.train
    changed = t.replace(inertias=[replace(p, inertia=p.inertia * 2) for p in t.inertias])
    out = torsion.dumps(changed)
    assert "[[crank]]" not in out or "inertia = " in out
    assert torsion.loads(out).train == changed


def test_mass_elastic_shows_sources():
    from torsion.analysis.mass_elastic import mass_elastic
    t = mass_elastic(torsion.assemble(torsion.loads(CRANK).train)).to_text()
    for s in ("Ker Wilson", "seed 002 eq. 3", "Den Hartog optimum", "shrink-fit hub",
              "ring D=1.2 m"):
        assert s in t


def test_crank_throw_inertia_from_geometry():
    """throw_geometry: pin (disc at the throw radius, parallel axis), two webs, journal."""
    text = CRANK.replace('throw_inertia = "1150 lb*in^2"\n', '''throw_geometry = [
    {shape = "disc", diameter = "12 in", length = "7 in", offset = "10.5 in"},
    {shape = "web", width = 0.635, height = 0.5588, thickness = 0.1318, offset = 0.127, count = 2},
    {shape = "disc", diameter = "13 in", length = "6.625 in"},
]
''')
    t = torsion.loads(text).train
    from torsion.model import components as comp
    IN = 0.0254
    rho = 7800.0
    pin = comp.Body("disc", rho, diameter=12 * IN, length=7 * IN, offset=10.5 * IN).inertia()
    web = comp.Body("web", rho, width=0.635, height=0.5588, thickness=0.1318,
                    offset=0.127, count=2).inertia()
    jou = comp.Body("disc", rho, diameter=13 * IN, length=6.625 * IN).inertia()
    crank = pin.value + web.value + jou.value
    v = comp.throw_inertia(crank, 10.5 * IN, rod_mass=96 * 0.45359237,
                           reciprocating_mass=346 * 0.45359237)
    assert t.inertia("CRANK.1").inertia == pytest.approx(v.value, rel=1e-13)
    assert "crank throw from geometry" in t.inertia("CRANK.1").source
    assert torsion.loads(torsion.dumps(torsion.loads(text))).train == t
    with pytest.raises(torsion.ModelError, match="not both"):
        torsion.loads(CRANK.replace('rod_mass', 'throw_geometry = {shape = "disc", diameter '
                                    '= 1, length = 1}\nrod_mass'))


GEAR = '\n[[gear]]\nname = "g"\nfrom = "A"\nto = "B"\nratio = 2.0\n'


def test_gear_mesh_stiffness_on_the_line_of_action():
    g = load(GEAR + 'mesh_stiffness_linear = "1e8 N/m"\nbase_radius = "0.1 m"\n').train.gears[0]
    assert g.mesh_stiffness == pytest.approx(1e6)
    assert g.source == "given; mesh 1e+08 N/m x base radius 0.1 m squared"
    assert g == torsion.Gear.from_linear_mesh("g", "A", "B", 2.0, mesh_stiffness_linear=1e8,
                                              base_radius=0.1)
    assert torsion.Gear.from_linear_mesh("g", "A", "B", 2.0) == torsion.Gear("g", "A", "B", 2.0)


@pytest.mark.parametrize("keys, key, message", [
    ("mesh_stiffness_linear = 1e8\n", "mesh_stiffness_linear", "needs 'base_radius'"),
    ("base_radius = 0.1\n", "base_radius", "only used with 'mesh_stiffness_linear'"),
    ("mesh_stiffness_linear = 1e8\nbase_radius = 0.1\nmesh_stiffness = 5\n",
     "mesh_stiffness_linear", "not both"),
    ("mesh_stiffness_linear = 0\nbase_radius = 0.1\n", "mesh_stiffness_linear",
     "must be positive"),
])
def test_gear_linear_mesh_errors_are_placed(keys, key, message):
    with pytest.raises(torsion.ModelFileError, match=message) as exc:
        load(GEAR + keys)
    assert f"[[gear]] #1 'g', key '{key}'" in str(exc.value)


@pytest.mark.parametrize("kw, key", [
    ({"mesh_stiffness_linear": 1e8}, "base_radius"),
    ({"base_radius": 0.1}, "base_radius"),
    ({"mesh_stiffness_linear": 1e8, "base_radius": 0.1, "mesh_stiffness": 5.0},
     "mesh_stiffness_linear"),
])
def test_gear_linear_mesh_checked_in_python(kw, key):
    with pytest.raises(torsion.ModelError) as exc:
        torsion.Gear.from_linear_mesh("g", "A", "B", 2.0, **kw)
    assert exc.value.key == key


def test_material_from_keys():
    from torsion.model.sections import Material, material

    assert Material.from_keys("Steel") == material("steel")
    assert Material.from_keys(shear_modulus=8e10, density=7e3) == Material(8e10, 7e3, "given")
    assert Material.from_keys(density=7e3) == Material(0.0, 7e3, "given density")
    assert Material.from_keys() is None
    with pytest.raises(torsion.ModelError, match="unknown material") as exc:
        Material.from_keys("stel")
    assert exc.value.key == "material"
