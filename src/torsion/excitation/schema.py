"""The keys of the ``[operating]``, ``[[excitation]]`` and ``[[load]]`` tables, declared
once (:data:`SOURCE_SCHEMA`) next to the source classes; :mod:`torsion.io.schema` reads and
writes them and :mod:`torsion.io.docs_tables` makes the key tables of
``docs/model-format-excitation.md`` from them.
"""

from __future__ import annotations

from ..model.schema.field import Rule, SourceField
from .compressor import Throw
from .load import LAWS

F = SourceField


_NAME = F("name", "string", "a label, shown in results")
_RATED_TORQUE = F("rated_torque", "special", "makes plain numbers in the torque lists "
                  "fractions of it", type_doc="N\\*m, > 0", default_doc="none")

#: The fields of ``[operating]`` and of each ``[[excitation]]`` type (``"excitation.TYPE"``,
#: and the sub-tables ``excitation.synthetic``, ``excitation.throw``).
SOURCE_SCHEMA: dict[str, tuple[SourceField, ...]] = {
    "operating": (
        F("sweep", "speed[]", "`[low, high]` speeds analysed (Campbell, forced response)",
          length=2),
        F("range", "speed[]", "`[low, high]` continuous operating range; equal ends for "
          "one speed", length=2, default_doc="none (no margins)"),
        F("margin", "number", "required separation margin, percent", minimum=0.0),
        F("points", "integer", "number of speeds in the sweep grid", minimum=2,
          maximum=100_000),
        F("orders", "numbers", "orders to show/check, e.g. `[0.5, 1, 1.5]`", positive=True,
          maximum=1000.0, length=1000, type_doc="list of numbers, > 0, <= 1000",
          default_doc="those the sources make"),
    ),
    "excitation.harmonic": (
        F("at", "string", "inertia name"),
        F("order", "number", "order of the speed of `at`'s own shaft", positive=True),
        F("amplitude", "torque", "0-peak torque", minimum=0.0),
        F("phase", "angle", "cosine phase: `amplitude cos(order theta + phase)`"),
        _NAME,
        F("speed_exponent", "number", "amplitude x `(Omega_at / reference_speed)^"
          "speed_exponent`"),
        F("reference_speed", "speed", "the speed of the amplitude given (with "
          "`speed_exponent`)", positive=True, default_doc="none"),
    ),
    "excitation.propeller": (
        F("at", "string", "inertia of the propeller"),
        F("blades", "integer", "number of blades z", minimum=1),
        F("fractions", "numbers", "amplitudes of orders z, 2z, ... as fractions of the "
          "mean torque", missing="amplitude of orders z, 2z ... as fractions of the mean "
          "torque"),
        F("rated_torque", "torque", "mean torque at `rated_speed`", positive=True,
          type_doc="N\\*m, > 0; this or `rated_power`", alternative="rated_power"),
        F("rated_power", "power", "instead of `rated_torque`: the power at "
          "`rated_speed`", positive=True, type_doc="W, > 0", default_doc="none"),
        F("rated_speed", "speed", "speed of the rating", positive=True),
        F("exponent", "number", "propeller law `Q ~ n^exponent`"),
        F("phases", "angle[]", "phase of each order", length_of="fractions",
          type_doc="list of rad, one per fraction", default_doc="all 0"),
        _NAME,
    ),
    "excitation.ripple": (
        F("at", "string", "inertia of the machine"),
        F("orders", "numbers", "orders of the ripple", positive=True),
        _RATED_TORQUE,
        F("amplitudes", "torques", "0-peak torque of each order (torques, or plain "
          "fractions of `rated_torque`)", type_doc="list of N\\*m or fractions, one per "
          "order"),
        F("phases", "angle[]", "phase of each order", length_of="orders",
          type_doc="list of rad, one per order", default_doc="all 0"),
        _NAME,
    ),
    "excitation.vfd": (
        F("at", "string", "inertia of the motor"),
        F("pole_pairs", "integer", "pole pairs of the motor", minimum=1),
        _RATED_TORQUE,
        F("amplitudes", "torques", "torque of harmonic k = 1, 2, ... at `pulse_number k "
          "f_e` (torques, or fractions of `rated_torque`)",
          type_doc="list of N\\*m or fractions"),
        F("pulse_number", "integer", "converter pulse number"),
        F("slip", "number", "motor slip", minimum=0.0),
        F("line_frequency", "hz", "supply frequency: draws the LCI interharmonic line",
          type_doc="Hz (with the unit), > 0", default_doc="none"),
        _NAME,
    ),
    "excitation.cardan": (
        F("at", "string", "driven-side inertia"),
        F("angle", "angle", "joint angle (0-90 deg)"),
        F("torque", "torque", "transmitted torque"),
        F("driven_inertia", "inertia", "inertia driven through the joint", minimum=0.0,
          default_doc="the inertia of `at`"),
        F("phase", "angle", "angle of the driving yoke at zero"),
        F("max_order", "number", "highest order kept", positive=True),
        _NAME,
    ),
    "excitation.motor_startup": (
        F("at", "string", "inertia of the motor"),
        F("line_frequency", "hz", "supply frequency", type_doc="Hz (with the unit), > 0"),
        F("pole_pairs", "integer", "pole pairs", minimum=1),
        F("slip", "numbers", "slip points, 1 = standstill",
          missing="slip points, 1 = standstill"),
        _RATED_TORQUE,
        F("average", "torques", "average torque at those slips (torques, or fractions "
          "of `rated_torque`)", type_doc="list of N\\*m or fractions, one per slip"),
        F("pulsating", "torques", "pulsating torque at those slips",
          type_doc="list of N\\*m or fractions, one per slip"),
        _NAME,
    ),
    "excitation.short_circuit": (
        F("at", "string", "inertia of the generator"),
        F("kind", "string", "`\"three-phase\"` or `\"line-to-line\"`"),
        F("line_frequency", "hz", "supply frequency", type_doc="Hz (with the unit), > 0"),
        F("base_torque", "torque", "base torque", positive=True,
          type_doc="N\\*m, > 0; this or `rated_apparent_power` with `pole_pairs`",
          alternative="rated_apparent_power"),
        F("rated_apparent_power", "power", "instead of `base_torque`: S (base torque = "
          "S / synchronous speed)", positive=True, type_doc="VA (W), > 0",
          default_doc="none"),
        F("pole_pairs", "integer", "with `rated_apparent_power`", minimum=1,
          type_doc="integer, >= 1", default_doc="none"),
        F("voltage", "number", "terminal voltage before the fault, pu", positive=True),
        F("start", "time", "time of the fault", minimum=0.0),
        F("x_subtransient", "number", "subtransient reactance x''_d, pu", positive=True),
        F("armature_time_constant", "time", "armature time constant T_a", positive=True),
        _NAME,
    ),
}


#: The rules between the keys of a table (checked before its keys are read).
SOURCE_RULES: dict[str, tuple[Rule, ...]] = {
    "excitation.propeller": (
        Rule("exactly_one", ("rated_torque", "rated_power"), "give 'rated_torque' or "
             "'rated_power' (with 'rated_speed')", at="rated_torque"),),
    "excitation.short_circuit": (
        Rule("together", ("rated_apparent_power", "pole_pairs"),
             " (base torque = S / synchronous speed)"),
        Rule("exactly_one", ("base_torque", "rated_apparent_power"), "give 'base_torque', "
             "or 'rated_apparent_power' and 'pole_pairs' (base torque = S / synchronous "
             "speed)", at="base_torque")),
    "excitation.engine": (
        Rule("exactly_one", ("firing_order", "firing_angles"), "give 'firing_order' "
             "(cylinder numbers) or 'firing_angles', one of them", at="firing_order"),
        Rule("excludes", ("firing_angles", "crank_angles", "bank"), "'crank_angles'/'bank' "
             "go with 'firing_order'; 'firing_angles' already fixes every cylinder",
             at="firing_angles"),
        Rule("together", ("bank", "bank_angle"), " (a V engine)"),
        Rule("exactly_one", ("card", "card_angle", "synthetic", "tangential_effort"),
             "give exactly one pressure input: 'card' (CSV), 'card_angle' + "
             "'card_pressure', [excitation.synthetic] or [excitation.tangential_effort]",
             at="card")),
    "excitation.synthetic": (
        Rule("together", ("rated_power", "rated_speed"), " (the engine's rating, to "
             "derive the IMEP)"),
        Rule("requires", ("mechanical_efficiency", "rated_power"), "goes with the rating "
             "('rated_power' and 'rated_speed')", at="mechanical_efficiency"),
        Rule("exactly_one", ("peak_pressure", "imep", "rated_power"), "give exactly one of "
             "'peak_pressure', 'imep' and the rating ('rated_power' with 'rated_speed')")),
}
#: The constructor a table calls when it holds a key that derives a field (a rating).
SOURCE_MAKERS: dict[str, dict[str, str]] = {
    "excitation.engine": {"firing_order": "from_firing_order"},
    "excitation.synthetic": {"rated_power": "from_rating"},
    "excitation.propeller": {"rated_power": "from_power"},
    "excitation.short_circuit": {"rated_apparent_power": "from_rating"},
}


_CARD_DOC = ("a CSV of crank angle (after firing TDC) and absolute pressure, one cycle, "
             "path relative to the model file; header and `#` lines skipped")


def _card_keys(prefix: str, what: str) -> tuple[SourceField, ...]:
    return (F(prefix, "special", what, attr=prefix if prefix != "card" else "pressure",
              type_doc="string (file name)", default_doc="none"),
            F(f"{prefix}_angle", "special", f"instead of `{prefix}`: the angles in the file",
              attr=prefix if prefix != "card" else "pressure", type_doc="list of angles",
              default_doc="none"),
            F(f"{prefix}_pressure", "special", f"with `{prefix}_angle`: the pressures",
              attr=prefix if prefix != "card" else "pressure",
              type_doc="list of pressures", default_doc="none"),
            F(f"{prefix}_units", "special", f"units of the two CSV columns of `{prefix}`",
              attr=prefix if prefix != "card" else "pressure",
              type_doc="two strings", default_doc='`["deg", "bar"]`'))


_THROW = (
    F("at", "string", "inertia of the throw"),
    F("crank_angle", "angle", "crank angle of this throw's head-end TDC",
      default_doc="`0`"),
    F("bore", "length", "cylinder bore", positive=True),
    F("stroke", "length", "piston stroke", positive=True),
    F("rod", "length", "connecting rod", positive=True),
    F("piston_rod", "length", "piston-rod diameter (crank-end area)", minimum=0.0),
    F("action", "string", "`\"double\"`, `\"head\"` or `\"crank\"` (single-acting)"),
    F("clearance_head", "number", "clearance, fraction of the end's swept volume "
      "(pockets = load steps)", positive=True),
    F("clearance_crank", "number", "the same at the crank end", positive=True),
    F("unloaded", "names", "ends held at suction: `[\"head\"]` (unloader, failed "
      "valve)", default_doc="none"),
    F("reciprocating_mass", "mass", "piston, rod, crosshead", minimum=0.0),
    F("suction_pressure", "pressure", "suction pressure (here or in the "
      "`[[excitation]]` table)", positive=True, default_doc="the table's", shared=True,
      always=True),
    F("discharge_pressure", "pressure", "discharge pressure (here or in the table)",
      positive=True, default_doc="the table's", shared=True, always=True),
    F("exponent", "number", "polytropic exponent (here or in the table)",
      default_doc="the table's", shared=True, always=True),
    *_card_keys("head_card", "a measured P-theta card of the head end (CSV, 360 deg "
                "from head-end TDC)"),
    *_card_keys("crank_card", "the same for the crank end"),
)


SOURCE_SCHEMA.update({
    "excitation.engine": (
        F("at", "names", "inertia of cylinder 1, 2, ... (repeat a name for two cylinders "
          "on one throw)"),
        F("cycle", "integer", "2 (two-stroke) or 4 (four-stroke)"),
        F("bore", "length", "cylinder bore", positive=True),
        F("stroke", "length", "piston stroke; crank radius = stroke/2", positive=True),
        F("rod", "length", "connecting rod, centre to centre", positive=True),
        _NAME,
        F("pin_offset", "length", "piston-pin (desaxé) offset"),
        F("reciprocating_mass", "mass", "per cylinder (piston, pin, rings, small end, "
          "crosshead)", minimum=0.0),
        F("crankcase_pressure", "pressure", "pressure under the pistons (0 for gauge "
          "cards)", minimum=0.0, default_doc="1 atm"),
        F("compression_ratio", "number", "for the motored (misfire) card when the "
          "pressure is a card", positive=True, default_doc="that of the pressure model"),
        F("max_order", "number", "highest order kept", positive=True),
        F("pressure_scale", "numbers", "per-cylinder factor on the gas torque (imbalance "
          "scenario)", default_doc="all 1"),
        F("misfire", "integers", "cylinder numbers that do not fire (motored)",
          default_doc="none"),
        F("timing_offset", "angle[]", "per-cylinder shift of the combustion start (later "
          "= positive; ignition mismatch); synthetic model only", length_of="at",
          type_doc="list of rad, one per cylinder", default_doc="none"),
        F("firing_order", "integers", "cylinder numbers in firing sequence, e.g. "
          "`[1, 5, 3, 6, 2, 4]`", type_doc="list of integers; this or `firing_angles`"),
        F("firing_angles", "angle[]", "firing TDC angle of each cylinder, e.g. "
          "`[\"0 deg\", \"480 deg\", ...]`", attr="firing", length_of="at",
          alternative="firing_order",
          type_doc="list of rad, one per cylinder; this or `firing_order`"),
        F("crank_angles", "angle[]", "with `firing_order`: TDC lag of each throw behind "
          "throw 1", length_of="at", type_doc="list of rad, one per cylinder",
          default_doc="even firing"),
        F("bank", "names", "V engine: `\"A\"`/`\"B\"` per cylinder (needs "
          "`crank_angles`)", type_doc="list of strings", default_doc="inline"),
        F("bank_angle", "angle", "V engine: the V angle", type_doc="rad",
          default_doc="none"),
        *_card_keys("card", "the pressure as " + _CARD_DOC),
        F("synthetic", "special", "the pressure from the synthetic cycle "
          "(`[excitation.synthetic]`, below)", attr="pressure", type_doc="table",
          default_doc="none"),
        F("tangential_effort", "special", "the gas torque from tangential-effort "
          "coefficients (`[excitation.tangential_effort]`, below)", attr="pressure",
          type_doc="table", default_doc="none"),
    ),
    "excitation.synthetic": (
        F("compression_ratio", "number", "geometric compression ratio", positive=True),
        F("imep", "pressure", "indicated mean effective pressure (one of `imep`, "
          "`peak_pressure` and the rating)", positive=True, default_doc="none"),
        F("peak_pressure", "pressure", "peak cylinder pressure", positive=True,
          default_doc="none"),
        F("rated_power", "power", "with `rated_speed`: the IMEP that delivers this "
          "brake power", positive=True, type_doc="W, > 0", default_doc="none"),
        F("rated_speed", "speed", "the engine speed of `rated_power`", positive=True,
          type_doc="rad/s, > 0", default_doc="none"),
        F("mechanical_efficiency", "number", "with the rating: IMEP = BMEP / "
          "efficiency", positive=True, type_doc="number, > 0", default_doc="`0.9`"),
        F("inlet_pressure", "pressure", "inlet (charge) pressure", positive=True,
          default_doc="1 atm"),
        F("exhaust_pressure", "pressure", "exhaust back pressure", positive=True,
          default_doc="`inlet_pressure`"),
        F("compression_exponent", "number", "polytropic exponent of compression"),
        F("expansion_exponent", "number", "polytropic exponent of expansion"),
        F("combustion_start", "angle", "start of combustion (before TDC negative)",
          default_doc="-10 deg"),
        F("combustion_duration", "angle", "combustion duration", default_doc="60 deg"),
        F("wiebe_a", "number", "Wiebe efficiency parameter a", positive=True),
        F("wiebe_m", "number", "Wiebe shape parameter m", minimum=0.0),
    ),
    "excitation.compressor": (
        F("suction_pressure", "special", "default of the throws", type_doc="Pa, > 0",
          default_doc="none"),
        F("discharge_pressure", "special", "default of the throws", type_doc="Pa, > 0",
          default_doc="none"),
        F("exponent", "special", "default of the throws", type_doc="number",
          default_doc="none"),
        F("crankcase_pressure", "pressure", "pressure under the pistons", minimum=0.0,
          default_doc="1 atm"),
        F("max_order", "number", "highest order kept", positive=True),
        _NAME,
        F("throw", "table[]", "the throws, each an `[[excitation.throw]]` (below)",
          attr="throws", type_doc="array of tables", fields=_THROW, make=Throw, header=True),
    ),
    "excitation.throw": _THROW,
})

#: The keys of ``[excitation.tangential_effort]`` (``coefficients``, whose unit depends on
#: ``relative`` and ``imep_points``, read by the engine reader): the arguments of
#: :meth:`~torsion.excitation.engine.TangentialEffort.from_table`, so not in
#: :data:`SOURCE_SCHEMA` (the docs describe the sub-table in prose).
TANGENTIAL_EFFORT_SCHEMA: tuple[SourceField, ...] = (
    F("orders", "numbers", "orders of the coefficients", positive=True, required=True),
    F("imep", "pressure", "the IMEP of the coefficients", positive=True),
    F("imep_points", "pressure[]", "IMEP points of the coefficient lists"),
    F("relative", "bool", "coefficients as fractions of the mean tangential pressure"),
    F("phases", "angle[]", "phase of each order", length_of="orders"),
    F("coefficients", "pressure[]", "tangential pressure (or fraction) per order"),
)


SOURCE_SCHEMA["load"] = (
    F("at", "string", "the inertia the load acts on", type_doc="string"),
    F("law", "string", "`\"constant\"`, `\"quadratic\"`, `\"table\"` or `\"balance\"`",
      choices=LAWS),
    F("torque", "torque", "absorbed torque, >= 0 (a list for `\"table\"`)", minimum=0.0,
      listed=True, type_doc="N\\*m, or a list", default_doc="required, not for `\"balance\"`"),
    F("speed", "speed", "the speed at which `torque` holds (`\"quadratic\"`), the "
      "table's speeds (`\"table\"`, a list)", positive=True, listed=True,
      type_doc="rad/s, or a list", default_doc="required for those two"),
    F("name", "string", "label"),
)
