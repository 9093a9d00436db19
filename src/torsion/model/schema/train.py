"""The keys of the model file's train tables, declared once (:data:`SCHEMA`).

Each key of a table is a :class:`~.field.Field`: its key, its unit dimension (a kind of
:data:`torsion.units.KINDS`, or ``string`` / ``integer`` / ``number`` / ``bool``), its
bounds, its choices and its doc string.  The default is the model class's own (the
dataclass field's default), so it is written nowhere else.  :mod:`torsion.io.schema`
reads and writes a table from these declarations and :mod:`torsion.io.docs_tables`
makes the key tables of ``docs/model-format.md`` from them.  Keys whose reading is not
one value (``stroke``, a coupling's ``tolerance``; ``material`` / ``shear_modulus`` /
``density``, read by :data:`MATERIAL_FIELDS` into one Material) have ``kind =
"special"``: the table's reader in :mod:`torsion.io.geometry_keys` handles them; a plain
key that is no field of the class is an input of one of its ``from_*`` constructors
(a gear's ``mesh_stiffness_linear``); nested tables are ``kind = "table"`` /
``"table[]"`` and :data:`RULES` are the rules between a table's keys.
"""

from __future__ import annotations

from dataclasses import replace

from ..drive_components import StiffnessTable, TemperatureFactor
from ..nonlinear import Characteristic
from ..sections import Piece
from .body import BODY_KEYS, GEOMETRY, PIECE_FIELDS, STUB_FIELDS, _stub
from .field import Field, Rule, SourceField
from .tables import COMPONENT_SCHEMA, SCENARIO_SCHEMA

_MATERIAL_NAMES = ("`steel`, `stainless_steel`, `cast_iron`, `nodular_iron`, `malleable_iron`, "
                   "`aluminium` (`aluminum`), `titanium`, `bronze`")


def _mat(required: bool = True) -> tuple[Field, ...]:
    return (Field("material", "special", "a name from the materials table (G and density): "
                  + _MATERIAL_NAMES, attr="material",
                  type_doc="string; this or `shear_modulus` is required"
                  if required else "string"),
            Field("shear_modulus", "special", "G, instead of `material`",
                  attr="material", type_doc="Pa, > 0"),
            Field("density", "special", "with `shear_modulus` (not with `material`: it sets "
                  "the density)", attr="material", type_doc="kg/m^3, > 0"))


#: ``material`` / ``shear_modulus`` / ``density`` as read (declared ``"special"`` in the
#: tables, for the docs), into :meth:`~torsion.model.sections.Material.from_keys`.
MATERIAL_FIELDS: tuple[Field, ...] = tuple(
    replace(f, kind=kind, attr=None, positive=kind != "string")
    for f, kind in zip(_mat(), ("string", "pressure", "density"), strict=True))


#: ``[[shaft]] characteristic = {twist = [...], torque = [...]}``.
CHARACTERISTIC_FIELDS: tuple[SourceField, ...] = (
    SourceField("twist", "angle[]", "twist points, strictly increasing", required=True),
    SourceField("torque", "torque[]", "the torque at each twist point", required=True,
                length_of="twist"),
)


#: The fields of each train table: the core tables, the component tables and a
#: ``[[shaft]]`` given by geometry.
SCHEMA: dict[str, tuple[Field, ...]] = {
    "model": (
        Field("name", "string", "the model's name, shown in every result",
              default_doc="the file name without `.toml`"),
        Field("description", "string", "free text", default_doc='`""`'),
        Field("reference", "string", "the station whose shaft speed is \"the speed\" of "
              "the train: speed ratios, referred values and excitation orders are relative "
              "to it", default_doc="the first `[[inertia]]`"),
        Field("format_version", "integer", "the format this file is written in; torsion "
              "refuses a version it does not know", default_doc="`1`"),
    ),
    "inertia": (
        Field("name", "string", "unique among all parts; `\"ground\"` is reserved"),
        Field("inertia", "inertia", "mass moment of inertia about the shaft axis",
              minimum=0.0),
        Field("damping", "special", "absolute (to-ground) viscous damping: bearings, "
              "windage, a propeller", type_doc="N\\*m\\*s/rad, >= 0", default_doc="`0`"),
        Field("source", "string", "where the number came from (shown by `torsion "
              "mass-elastic`)"),
    ),
    "shaft": (
        Field("name", "string", "unique among all parts"),
        Field("from", "string", "an inertia name, or `\"ground\"` for a fixed end"),
        Field("to", "string", "an inertia name, or `\"ground\"`"),
        Field("stiffness", "stiffness", "torsional stiffness (0 only for a pure damper or "
              "a pure friction element; not given with a `characteristic`)", minimum=0.0),
        Field("damping", "special", "relative viscous damping (acts on the twist)",
              type_doc="N\\*m\\*s/rad, >= 0", default_doc="`0`"),
        Field("diameter", "length", "outer diameter of the critical section, for shear "
              "stress", positive=True, default_doc="none"),
        Field("inner_diameter", "length", "bore of the critical section", minimum=0.0,
              type_doc="m, >= 0, < `diameter`"),
        Field("scf", "number", "stress-concentration factor on the nominal shear stress",
              minimum=1.0),
        Field("source", "string", "where the stiffness came from"),
        Field("friction_torque", "torque", "Coulomb friction capacity in parallel with the "
              "spring, with true sticking (time domain; the frequency-domain analyses leave "
              "it out)", minimum=0.0),
        Field("cubic_stiffness", "number", "`k3` of `T = k x + k3 x^3` (time domain; "
              "linearised at zero twist: left out)", type_doc="N\\*m/rad^3"),
        Field("cubic_damping", "number", "`c3` of `T += c3 v^3` (time domain only)",
              minimum=0.0, type_doc="N\\*m\\*s^3/rad^3, >= 0"),
        Field("characteristic", "table", "piecewise-linear torque-twist curve `{ twist = "
              "[...], torque = [...] }` (rad, N\\*m; twist strictly increasing, at least two "
              "points) replacing `stiffness * twist` in the time domain; the end segments "
              "extend outwards (a steep end segment is a stop); `stiffness` is its slope at "
              "zero twist (leave it out)", type_doc="table", default_doc="none",
              fields=CHARACTERISTIC_FIELDS, make=Characteristic),
        Field("speed_stiffness", "number", "centrifugal stiffness: `k = stiffness + "
              "speed_stiffness * Omega^2`, `Omega` the `from` station's speed in rad/s (a "
              "`[[pendulum_absorber]]` makes it)", minimum=0.0, type_doc="N\\*m\\*s^2/rad"),
    ),
    "gear": (   # read into Gear.from_linear_mesh: its required keys marked
        Field("name", "string", "unique among all parts", required=True),
        Field("from", "string", "the gear on one side (by convention the faster)",
              required=True),
        Field("to", "string", "the gear on the other side; never `\"ground\"`",
              required=True),
        Field("ratio", "number", "speed ratio `speed(from) / speed(to)`; a step-up is < 1 "
              "(1e-4 to 1e4)", positive=True, minimum=1e-4, maximum=1e4, required=True),
        Field("mesh_stiffness", "stiffness", "mesh stiffness referred to the `from` shaft; "
              "absent: a **rigid** mesh", positive=True, default_doc="none (rigid)"),
        # inputs of Gear.from_linear_mesh (a SourceField: the docs call it optional)
        SourceField("mesh_stiffness_linear", "linear_stiffness", "mesh stiffness on the line "
                    "of action; needs `base_radius`; exclusive with `mesh_stiffness`",
                    positive=True, type_doc="N/m, > 0", default_doc="none"),
        SourceField("base_radius", "length", "base radius of the `from` gear: "
                    "`mesh_stiffness = k_linear * base_radius^2`", positive=True,
                    type_doc="m, > 0", default_doc="none"),
        Field("mesh_damping", "damping", "mesh damping referred to the `from` shaft",
              minimum=0.0),
        Field("source", "string", "where the data came from"),
        Field("backlash", "angle", "total circumferential play at the `from` gear, centred "
              "at zero twist: no torque while `abs(twist) <= backlash / 2`, mesh damping "
              "only in contact (time domain; needs `mesh_stiffness`; the frequency-domain "
              "analyses take the mesh in contact)", minimum=0.0),
    ),
    "crank": (
        Field("name", "string", "prefix of the generated stations and springs"),
        Field("throws", "integer", "number of throws", minimum=1),
        *_mat(),
        Field("radius", "length", "throw radius (or give `stroke`, exactly one)",
              positive=True),
        Field("stroke", "special", "instead of `radius`: twice the throw radius",
              attr="radius", type_doc="m, > 0"),
        Field("journal_diameter", "length", "journal diameter D_j", positive=True),
        Field("journal_length", "length", "journal length L_j between the webs",
              positive=True),
        Field("pin_diameter", "length", "crankpin diameter D_c", positive=True),
        Field("pin_length", "length", "crankpin length L_c", positive=True),
        Field("web_thickness", "length", "axial thickness of one web L_w", positive=True),
        Field("web_width", "length", "width of the web W", positive=True),
        Field("journal_bore", "length", "journal bore d_j", minimum=0.0),
        Field("pin_bore", "length", "crankpin bore d_c", minimum=0.0),
        Field("formula", "string", "`mean` (Ker Wilson's advice), `carter` or "
              "`ker_wilson`", choices=("mean", "carter", "ker_wilson")),
        Field("throw_inertia", "inertia", "rotating inertia of one crank throw (value or "
              "one per throw)", minimum=0.0, per_throw=True),
        Field("throw_geometry", "table[]", "instead of `throw_inertia`: bodies as in "
              "`[[inertia]] geometry` (the crank's `material` gives the density)",
              type_doc="table or list of tables", fields=BODY_KEYS, make=GEOMETRY.make,
              single=True, rules=GEOMETRY.rules),
        Field("rod_mass", "mass", "connecting-rod mass (value or one per throw)",
              minimum=0.0, per_throw=True),
        Field("reciprocating_mass", "mass", "reciprocating mass besides the rod's small "
              "end (value or one per throw)", minimum=0.0, per_throw=True),
        Field("rod_rotating_fraction", "number", "the rod's rotating share (default 2/3)",
              minimum=0.0),
        Field("rod_rotating_mass", "mass", "instead of the fraction: the rod's rotating "
              "mass (value or one per throw)", minimum=0.0, per_throw=True),
        Field("front", "string", "station joined to the first throw"),
        Field("rear", "string", "station joined to the last throw"),
        Field("front_stub", "table", "`{length, diameter, inner_diameter, end_diameter, "
              "end_inner_diameter, hub_length}`: a stub in series with twice the throw "
              "stiffness; without it the joint is half a throw (`2 k`)",
              type_doc="table", fields=STUB_FIELDS, make=_stub),
        Field("rear_stub", "table", "as `front_stub`, at the rear", type_doc="table",
              fields=STUB_FIELDS, make=_stub),
        Field("throw_damping", "damping", "relative damping of each throw spring",
              minimum=0.0),
        Field("source", "string", "your note, put before the derived sources"),
    ),
    "coupling": (
        Field("name", "string", "the spring's name"),
        Field("from", "string", "a station, or `\"ground\"`"),
        Field("to", "string", "a station, or `\"ground\"`"),
        Field("stiffness", "stiffness", "catalogue (nominal) dynamic stiffness; this or "
              "`stiffness_table` is required", positive=True),
        Field("stiffness_table", "table", "`{torque = [...], stiffness = [...]}`: dynamic "
              "stiffness against transmitted torque at 20 deg C (maker's curve, linear "
              "between points, constant beyond); makes the spring's characteristic "
              "`twist(T) = integral dT/k(T)`; modal analyses use `k(0)`",
              type_doc="table of two lists (N\\*m, N\\*m/rad)", default_doc="none",
              make=StiffnessTable, fields=(
                  SourceField("torque", "torque[]", "transmitted torques"),
                  SourceField("stiffness", "stiffness[]", "the stiffness at each"))),
        Field("temperature", "number", "rubber temperature, deg C (with "
              "`temperature_factor`)"),
        Field("temperature_factor", "table", "`{temperature = [...], factor = [...]}`: "
              "the maker's stiffness factor against temperature (deg C): `k = k_20 * "
              "factor(temperature)`", type_doc="table of two lists", default_doc="none",
              make=TemperatureFactor, fields=(
                  SourceField("temperature", "numbers", "deg C", maximum=1e6),
                  SourceField("factor", "numbers", "the factor at each", maximum=1e6))),
        Field("tolerance", "special", "tolerance band, symmetric (`15`) or `[minus, plus]`",
              type_doc="percent 0..100, or a list of two", default_doc="`0`"),
        Field("use", "string", "which end of the tolerance band the model uses",
              choices=("nominal", "min", "max")),
        Field("relative_damping", "number", "psi, with `frequency`: `c = psi k/(2 pi w)`",
              positive=True),
        Field("dynamic_magnifier", "number", "M, with `frequency`: `c = k/(M w)`",
              positive=True),
        Field("damping", "damping", "a damping coefficient instead", minimum=0.0),
        Field("frequency", "frequency", "where psi or M applies", positive=True),
        Field("scf", "number", "stress-concentration factor", minimum=1.0),
        Field("source", "string", "your note"),
    ),
    "damper": (
        Field("name", "string", "housing station `NAME`, ring `NAME.ring`, fluid "
              "`NAME[fluid]`"),
        Field("housing_inertia", "inertia", "I_h", minimum=0.0),
        Field("ring_inertia", "inertia", "I_d (the seismic ring)", positive=True),
        SourceField("damping", "damping", "fluid damping c, or `\"optimum\"` (Den "
                    "Hartog, `c = I_d w`, needs `frequency`)", positive=True,
                    choices=("optimum",), type_doc="N\\*m\\*s/rad, > 0, or `\"optimum\"`",
                    missing='a value or "optimum"'),
        Field("frequency", "frequency", "w for the optimum and for the lumped model",
              positive=True),
        Field("stiffness", "stiffness", "fluid stiffness (two-mass model only)",
              minimum=0.0),
        Field("model", "string", "`two_mass`: housing and ring stations; `lumped`: one "
              "inertia `I_d/(1 + (I_d w/c)^2) + I_h`", choices=("two_mass", "lumped")),
        Field("attach", "string", "an existing station the housing is bolted to (its "
              "inertia is added there)"),
        Field("source", "string", "your note"),
    ),
    "rotor": (
        Field("name", "string", "stations `NAME.1 ... NAME.<masses>`, springs `NAME[1-2]` "
              "..."),
        *_mat(),
        Field("inertia", "inertia", "total core inertia", positive=True),
        Field("masses", "integer", "number of masses", minimum=1),
        Field("core_length", "length", "core length", positive=True),
        Field("shaft_diameter", "length", "base shaft diameter", positive=True),
        Field("inner_diameter", "length", "base shaft bore", minimum=0.0),
        Field("stiffening", "number", "factor on the base-shaft stiffness (webbed or "
              "spider cores 1.1-1.4)", positive=True),
        Field("equivalent_diameter", "length", "instead of `stiffening`: an equivalent "
              "diameter", positive=True),
        Field("source", "string", "your note"),
    ),
    **SCENARIO_SCHEMA,
    "shaft_geometry": (
        Field("name", "string", "unique among all parts"),
        Field("from", "string", "an inertia name, or `\"ground\"`"),
        Field("to", "string", "an inertia name, or `\"ground\"`"),
        *_mat(),
        Field("length", "special", "a uniform (or tapered) shaft: its length",
              type_doc="m, > 0"),
        Field("diameter", "length", "outer diameter (with `length`: also the stress "
              "section; with `sections`: only the stress section)", positive=True),
        Field("inner_diameter", "length", "bore", minimum=0.0),
        Field("end_diameter", "special", "outer diameter at the `to` end (a linear taper)",
              type_doc="m, > 0", default_doc="`diameter`"),
        Field("end_inner_diameter", "special", "bore at the `to` end", type_doc="m, >= 0",
              default_doc="`inner_diameter`"),
        Field("sections", "special", "instead of `length`: a list of `{length, diameter, "
              "inner_diameter, end_diameter, end_inner_diameter}` from `from` to `to`",
              type_doc="list of tables"),
        Field("hub_length_from", "length", "engaged length of a shrink-fitted hub at the "
              "`from` end: one third of it is added at the end diameter", positive=True),
        Field("hub_length_to", "length", "the same at the `to` end", positive=True),
        Field("own_inertia", "bool", "lump the shaft's own inertia to its ends (half each)"),
        Field("elements", "integer", "split into `n` lumped-mass finite elements: "
              "stations `NAME.1 ...`, springs `NAME[1] ... NAME[n]`", minimum=1),
        Field("scf", "number", "stress-concentration factor", minimum=1.0),
        Field("damping", "special", "relative damping (or a ratio law with "
              "`damping_frequency`, docs/model-format-damping.md), shared among the "
              "elements in proportion to their stiffness", type_doc="N\\*m\\*s/rad, >= 0",
              default_doc="`0`"),
        Field("source", "string", "your note, put before the geometry's description"),
    ),
    **COMPONENT_SCHEMA,
}

#: ``[[shaft]] sections = [...]`` as read (declared ``"special"`` above, for the docs:
#: ``length`` may stand instead).
SECTIONS = Field("sections", "table[]", "the pieces", fields=PIECE_FIELDS, make=Piece)

#: ``material`` or ``shear_modulus`` (+ ``density``) of a shaft, crank or rotor.
MATERIAL_RULES: tuple[Rule, ...] = (
    Rule("excludes", ("material", "shear_modulus")),
    Rule("excludes", ("material", "density"), "'material' sets the density: give "
         "'shear_modulus' and 'density' instead of 'material' to use your own", "density"),
    Rule("requires", ("density", "shear_modulus"), "needs 'shear_modulus' too (or use "
         "'material')"),
    Rule("exactly_one", ("material", "shear_modulus"), "needs 'material' or "
         "'shear_modulus'", "material"),
)
_LENGTHS = ("length", "end_diameter", "end_inner_diameter")
_NEEDS = "a shaft from geometry needs 'diameter' and 'length' (or 'sections')"
#: The keys only a ``[[shaft]]`` given by geometry holds (any one makes it one).
GEOMETRY_KEYS = tuple(f.key for f in SCHEMA["shaft_geometry"]
                      if f.key not in {g.key for g in SCHEMA["shaft"]})

#: The rules between the keys of a table (checked before its keys are read).
RULES: dict[str, tuple[Rule, ...]] = {
    "crank": (*MATERIAL_RULES, Rule("exactly_one", ("radius", "stroke"), "give the throw "
                                    "'radius' or the 'stroke', exactly one", "radius")),
    "rotor": MATERIAL_RULES,
    "shaft_geometry": (
        Rule("excludes", ("stiffness", *GEOMETRY_KEYS), "give 'stiffness' or the shaft's "
             "geometry (length, diameter, sections, material ...), not both", "stiffness"),
        Rule("excludes", ("sections", *_LENGTHS), "with 'sections' give the lengths and "
             "diameters inside each section (here 'diameter'/'inner_diameter' only name "
             "the stress section)"),
        Rule("requires", ("length", "diameter"), _NEEDS, "diameter"),
        Rule("exactly_one", ("sections", "length"), _NEEDS, "length"),
        *MATERIAL_RULES),
    "gear": (
        Rule("excludes", ("mesh_stiffness_linear", "mesh_stiffness"), "give "
             "'mesh_stiffness' or 'mesh_stiffness_linear', not both",
             "mesh_stiffness_linear"),
        Rule("requires", ("mesh_stiffness_linear", "base_radius"), "needs 'base_radius' "
             "(of the 'from' gear) to refer it to the shaft"),
        Rule("requires", ("base_radius", "mesh_stiffness_linear"), "is only used with "
             "'mesh_stiffness_linear'")),
    "inertia_geometry": (Rule("excludes", ("material", "density")),
                         Rule("excludes", ("inertia", "geometry"), at="geometry")),
}
