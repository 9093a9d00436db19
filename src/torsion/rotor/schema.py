"""The keys of the lateral rotor's ``[[disk]]``, ``[[beam]]`` and ``[[bearing]]`` tables,
declared once (:data:`ROTOR_SCHEMA`) next to the parts they make (:mod:`.parts`); the
default of a key is the part's own.

:mod:`torsion.io.rotor_file` reads and writes the tables from these declarations
(a beam through :meth:`.Beam.build`, a bearing through :meth:`.Bearing.build`);
:mod:`torsion.io.docs_tables` makes the key tables of ``docs/rotor.md``.
"""

from __future__ import annotations

from ..model.schema.field import SourceField as F

#: What each table is for (the model file's list of top-level tables).
ROTOR_TABLES = {
    "disk": "lateral rotor: disks and nodes (docs/rotor.md)",
    "beam": "lateral rotor: Timoshenko shaft segments (docs/rotor.md)",
    "bearing": "lateral rotor: bearings and housings (docs/rotor.md)",
}

#: The keys of each lateral table (in the order they are written).
ROTOR_SCHEMA: dict[str, tuple[F, ...]] = {
    "disk": (
        F("name", "string", "the station's name (beams and bearings name it)"),
        F("mass", "mass", "mass; 0: a plain node, e.g. a bearing position", minimum=0.0),
        F("polar_inertia", "inertia", "polar moment of inertia about the mass centre "
          "(gyroscopic terms; with it the disk is a torsional station)", minimum=0.0),
        F("transverse_inertia", "inertia", "diametral moment of inertia", minimum=0.0),
        F("unbalance", "(length, mass)", "static unbalance `[e, m]`: mass m with its "
          "centre e off the shaft, at the angle `unbalance_phase` of the rotor (unbalance "
          "response, coupled transients)", type_doc="list `[m, kg]`", default_doc="none"),
        F("skew", "angle[]", "dynamic unbalance `[gamma, angle]`: the principal axis "
          "tilted by gamma towards angle", length=2, default_doc="none"),
        F("unbalance_phase", "angle", "the angle by which the `unbalance`'s mass centre "
          "leads the rotor's angle-0 mark (as the skew's angle; two disks at 0 and "
          "`pi rad`: a couple unbalance; needs `unbalance`)", default_doc="`0` (at the mark)"),
    ),
    "beam": (
        F("from", "string", "the station at the start (beams run from -> to along +z "
          "and form one chain)", required=True),
        F("to", "string", "the station at the end", required=True),
        F("name", "string", "a name", default_doc="none (`FROM-TO` in messages)"),
        F("diameter", "length", "outer diameter", positive=True, required=True),
        F("length", "length", "length", positive=True, required=True),
        F("youngs_modulus", "pressure", "E (with `shear_modulus` and `density`, or "
          "`material`)", positive=True, alternative="material",
          default_doc="with `material`: 2 G (1 + 0.3)"),
        F("shear_modulus", "pressure", "G, instead of `material`", positive=True,
          alternative="material", default_doc="the `material`'s"),
        F("density", "density", "density, instead of `material`", positive=True,
          alternative="material", default_doc="the `material`'s"),
        F("material", "string", "a tabulated material (G and density; saved as its "
          "values)", default_doc="none"),
        F("elements", "integer", "Timoshenko finite elements", minimum=1, maximum=10000),
        F("inner_diameter", "length", "bore (0: solid), smaller than `diameter`",
          minimum=0.0),
        F("cubic_stiffness", "number", "progressive lateral stiffness k3, N/m^3: a force "
          "`k3 d^3` (along the relative deflection d of the end stations; coupled "
          "transients)", minimum=0.0, maximum=1e20),
    ),
    "bearing": (
        F("at", "string", "the [[disk]] (station) held", required=True),
        F("stiffness", "linear_stiffness", "stiffness of both axes (this or `kxx` and "
          "`kyy`)",
          minimum=0.0, alternative="kxx"),
        F("kxx", "linear_stiffness", "stiffness in x", minimum=0.0,
          alternative="stiffness", default_doc="`stiffness`"),
        F("kyy", "linear_stiffness", "stiffness in y", minimum=0.0,
          alternative="stiffness", default_doc="`stiffness`"),
        F("damping", "linear_damping", "viscous damping of both axes (or `cxx` and "
          "`cyy`)", minimum=0.0, default_doc="`0`"),
        F("cxx", "linear_damping", "damping in x", minimum=0.0, default_doc="`damping`"),
        F("cyy", "linear_damping", "damping in y", minimum=0.0, default_doc="`damping`"),
        F("mass", "mass", "housing (pedestal) mass; 0: the bearing acts on ground",
          attr="housing_mass", minimum=0.0),
        F("housing_stiffness", "linear_stiffness", "support stiffness of the housing to "
          "ground (> 0 with a `mass`)", minimum=0.0),
        F("housing_damping", "linear_damping", "support damping of the housing to ground",
          minimum=0.0),
        F("angular_damping", "damping[]", "`[b_x, b_y]`: angular damping about x and y "
          "(seed 004's b_psi, b_theta)", length=2, default_doc="`[0, 0]`"),
    ),
}
