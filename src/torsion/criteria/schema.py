"""The keys of the ``[[limit]]`` tables, declared once (:data:`LIMIT_SCHEMA`) next to the
criteria; the default of a key is the criterion class's own, the checks between values
are the class's (``__post_init__``).

:mod:`torsion.io.limits_file` reads the keys through :func:`torsion.io.schema.read_source`
(after the :data:`LIMIT_RULES` between them), checks the names of :data:`LIMIT_PARTS`
against the train and writes the keys through :func:`torsion.io.schema.write_fields`; the
keys marked ``special`` (``type``, ``ck``: a number or a design feature, twist's ``from``
and ``to``) it reads itself.  :mod:`torsion.io.docs_tables` makes the key tables of
``docs/model-format-limits.md``.
"""

from __future__ import annotations

from ..model.schema.field import Rule, SourceField
from .angle import PARTS
from .endurance import SURFACE_FINISH

F = SourceField

_ELEMENT = F("element", "string", "a [[shaft]] with `diameter`")
_BASIS = F("basis", "string", "`\"order\"`: each order's amplitude; `\"combined\"`: the "
           "synthesised amplitude", choices=("order", "combined"))

#: The keys of each ``[[limit]]`` type (``"limit.TYPE"``), and those every type accepts
#: (``"limit"``).
LIMIT_SCHEMA: dict[str, tuple[SourceField, ...]] = {
    "limit": (
        F("type", "special", "criterion (below)", type_doc="string", required=True),
        F("range", "speed[]", "`[low, high]` speeds of the reference shaft where the "
          "limit applies", length=2, type_doc="list of 2 speeds, low < high",
          default_doc="see `speeds`"),
        F("speeds", "string", "without `range`: `\"operating\"` judges the `[operating] "
          "range` (the whole sweep when the model has no range); `\"sweep\"`: every speed "
          "analysed", choices=("operating", "sweep"), default_doc="`\"operating\"` "
          "(`\"sweep\"` for `iacs_m68`)"),
    ),
    "limit.angle": (
        F("at", "string", "station ([[inertia]] name)"),
        F("rolling_stations", "names", "with `part = \"vibratory\"`: the stations whose "
          "common motion is the rolling part, e.g. the crankshaft's (pulley, throws, "
          "flywheel primary) for an engine behind a dual-mass flywheel or a soft coupling",
          default_doc="the train's rigid-body mode"),
        F("max", "angle", "largest amplitude (0-peak)", positive=True),
        _BASIS,
        F("part", "string", "`\"absolute\"`: the station's whole angle, rigid-body swing "
          "included; `\"vibratory\"`: without the rolling (rigid-body) part of a free train",
          choices=PARTS),
    ),
    "limit.twist": (
        F("between", "names", "`[\"A\", \"B\"]`, two stations (or give `from` and `to`)",
          type_doc="list of 2 strings", alternative="from"),
        F("from", "special", "instead of `between`: the first station", type_doc="string",
          default_doc="none"),
        F("to", "special", "with `from`: the second station", type_doc="string",
          default_doc="none"),
        F("max", "angle", "largest twist amplitude (0-peak)", positive=True),
        _BASIS,
    ),
    "limit.stress": (
        _ELEMENT,
        F("per_order", "pressure", "largest single-order amplitude (this and/or "
          "`combined`)", positive=True, default_doc="none"),
        F("combined", "pressure", "largest synthesised amplitude", positive=True,
          default_doc="none"),
        F("nominal", "bool", "`true`: divide by the shaft's `scf` (nominal stress)"),
        F("label", "string", "rule name shown in the verdict table"),
    ),
    "limit.dema": (
        _ELEMENT,
        F("nominal", "bool", "`true`: divide by the shaft's `scf` (nominal stress)"),
    ),
    "limit.uts_goodman": (
        _ELEMENT,
        F("uts", "pressure", "ultimate tensile strength", positive=True),
        F("finish", "string", "`\"ground\"`, `\"machined\"`, `\"cold-drawn\"`, "
          "`\"hot-rolled\"`, `\"forged\"` (surface factor k_a)",
          choices=tuple(SURFACE_FINISH)),
        F("surface_factor", "number", "k_a given directly (<= 1; overrides `finish`)",
          positive=True, maximum=1.0, default_doc="from `finish`"),
        F("size_factor", "number", "k_b given directly (<= 1)", positive=True,
          maximum=1.0, default_doc="from the shaft's diameter"),
        F("reliability", "number", "probability of survival for k_e, 0.5 <= R < 1"),
        F("misc_factor", "number", "k_d (<= 1)", positive=True, maximum=1.0),
        F("safety_factor", "number", "divides the allowable", positive=True),
        F("mean_stress", "pressure", "mean shear stress",
          default_doc="response's mean torque / Zp at each speed"),
    ),
    "limit.iacs_m68": (
        F("element", "string", "a [[shaft]]"),
        F("ck", "special", "C_K: a number (0, 1], or a design feature: `integral_flange`, "
          "`shrink_fit`, `keyway_tapered`, `keyway_cylindrical`, `radial_hole`, "
          "`longitudinal_slot`, `thrust_collar`, `thrust_roller_bearing`, "
          "`propeller_flange_keyless`, `propeller_keyed`, `propeller_stern_tube`",
          type_doc="number or string", required=True),
        F("sigma_b", "pressure", "specified minimum tensile strength (400-1100 N/mm^2 "
          "accepted: the shaft-forging range of the rules)", positive=True),
        F("rated_speed", "speed", "rated (maximum continuous) speed of the **reference "
          "shaft**; lambda = speed / rated speed", positive=True),
        F("diameter", "length", "shaft diameter for C_D and the nominal stress",
          positive=True, default_doc="the [[shaft]]'s `diameter`"),
    ),
    "limit.coupling": (
        F("element", "string", "the coupling's [[shaft]]"),
        F("tkw", "torque", "permissible vibratory torque amplitude T_KW (at least one of "
          "`tkw`, `pkw`, `tkmax`)", positive=True, default_doc="none"),
        F("pkw", "power", "permissible damping power P_KW", positive=True,
          default_doc="none"),
        F("tkmax", "torque", "maximum torque T_Kmax (checked against mean + vibratory)",
          positive=True, default_doc="none"),
        F("frequency_factor", "bool", "`true`: also check each order as `S_f |T_k| <= "
          "T_KW / S_t`, `S_f = sqrt(f / 10 Hz)` above 10 Hz (DIN 740-2)"),
        F("temperature_factor", "number", "S_t >= 1, dividing T_KW", minimum=1.0),
    ),
    "limit.gear": (
        F("gear", "string", "[[gear]] name"),
        F("rated_torque", "torque", "rated torque on the `from` side", positive=True),
        F("fraction", "number", "allowed dynamic fraction of rated (0 < f <= 1; 0.30-0.40 "
          "typical)", positive=True, maximum=1.0),
        F("transmitted_torque", "torque", "mean mesh torque on the `from` side",
          positive=True, default_doc="the response's mean mesh torque"),
    ),
    "limit.heat": (
        F("element", "string", "a [[shaft]], a flexible [[gear]] mesh, or the element a "
          "[[damper]] makes (`\"<damper name>[fluid]\"`); this or `at`",
          default_doc="none"),
        F("at", "string", "a station, for the power of its absolute `damping`",
          default_doc="none"),
        F("max", "power", "largest mean dissipated power, summed over orders",
          positive=True),
    ),
}

_TWO = 'give the two stations: between = ["A", "B"] (or \'from\' and \'to\')'

#: The rules between the keys of a ``[[limit]]`` type, checked before its keys are read.
LIMIT_RULES: dict[str, tuple[Rule, ...]] = {
    "twist": (
        Rule("excludes", ("between", "from", "to"),
             "give either 'between' or 'from' and 'to', not both", at="between"),
        Rule("together", ("from", "to"), " (give the two stations: 'from' and 'to', or "
             "between = [\"A\", \"B\"])"),
        Rule("exactly_one", ("between", "from"), _TWO, at="between"),
    ),
}

#: The parts of the train the keys of each ``[[limit]]`` type name (checked when a model
#: file is read): ``"station"``, ``"shaft"``, ``"section"`` (a shaft with a diameter: the
#: limit's own ``diameter`` or its [[shaft]]'s), ``"gear"``, or ``"element"`` (a shaft or
#: a flexible gear mesh).
LIMIT_PARTS: dict[str, dict[str, str]] = {
    "angle": {"at": "station", "rolling_stations": "station"},
    "twist": {"between": "station", "from": "station", "to": "station"},
    "stress": {"element": "section"}, "dema": {"element": "section"},
    "uts_goodman": {"element": "section"}, "iacs_m68": {"element": "section"},
    "coupling": {"element": "shaft"}, "gear": {"gear": "gear"},
    "heat": {"element": "element", "at": "station"},
}
