"""The schema of the model file's component and scenario tables.

Split from :mod:`.train` (which merges them into ``SCHEMA``): the
nonlinear components (``[[dmf]]``, ``[[clutch]]``, ``[[broadband_damper]]``) and the
transient scenarios (``[[scenario]]`` with its sub-tables; read by
:mod:`torsion.io.scenario_file`, docs/model-format-scenario.md).
"""

from __future__ import annotations

from .field import Field, SourceField


def _stage(**kw):
    from ..dmf import Stage

    return Stage(**kw)


def _drive(**kw):
    from ..scenario import Drive

    return Drive(**kw)


_DRIVE = (
    Field("at", "string", "the driven station", required=True),
    SourceField("time", "time[]", "knot times, strictly increasing, the first >= 0",
                required=True, type_doc="list of s"),
    SourceField("speed", "speed[]", "the station's own speed at the knots (held before "
                "the first and after the last)", required=True,
                type_doc="list of rad/s (with units)"),
)


def _load(**kw):
    from ...excitation.load import Load

    return Load(**kw)


def _events(**kw):
    from ..scenario import ScenarioEvent

    return ScenarioEvent.each(**kw)


_LOAD = (
    Field("name", "string", "a label"),
    Field("at", "string", "the loaded station", required=True),
    Field("law", "string", "`constant`, `quadratic` (`torque * (speed_now / "
          "speed)^2`) or `table`", choices=("constant", "quadratic", "table"),
          required=True),
    Field("torque", "special", "absorbed torque (>= 0): the value, the value at "
          "`speed`, or the table's values", required=True,
          type_doc="N\\*m, or a list (table)"),
    Field("speed", "special", "where `torque` holds (quadratic, > 0) or the table's "
          "speeds (strictly increasing)", type_doc="rad/s, or a list (table)",
          default_doc="none"),
)
_EVENT = (
    Field("kind", "string", "`misfire`, `short_circuit`, `trip`, `clutch` or "
          "`load_step`", choices=("misfire", "short_circuit", "trip", "clutch",
                                  "load_step"), required=True),
    Field("time", "time", "when it happens, within the duration", minimum=0.0,
          required=True),
    Field("at", "string", "misfire: a station of the engine (when there are "
          "several); short_circuit: the source's station; trip: where (empty: "
          "everywhere); load_step: the station, required"),
    Field("element", "string", "clutch: the clutch's shaft, required"),
    Field("duration", "time", "clutch: engagement ramp 0 to 1 (0: a step)",
          minimum=0.0),
    Field("torque", "torque", "load_step: added resisting torque (negative sheds "
          "load), required"),
    Field("name", "string", "a label"),
    Field("cylinder", "integer", "misfire: the cylinder number(s), 1-based, required",
          type_doc="integer or list of integers", default_doc="none"),
)


def _ring(**kw):
    from ..clutch import DamperRing

    return DamperRing(**kw)


#: The fields of the scenario tables.
SCENARIO_SCHEMA: dict[str, tuple[Field, ...]] = {
    # the transient scenarios (docs/model-format-scenario.md, io/scenario_file.py)
    "scenario": (
        Field("name", "string", "the scenario's name (`torsion simulate MODEL --scenario "
              "NAME`), unique in the model"),
        Field("duration", "time", "simulated time", positive=True),
        SourceField("sample_rate", "hz", "output rate: results on the grid 0, "
              "1/rate ... duration", required=True,
              type_doc="a frequency with its unit (`\"10 kHz\"`), > 0"),
        Field("initial_speed", "speed", "speed of the reference station at t = 0; the "
              "other stations by their speed ratios (with a `drive` and no initial "
              "speed: the drive's first speed)"),
        Field("initial", "special", "`{ STATION = { angle = ..., speed = ... } }`: twist "
              "from the rigid rotation and absolute speed of single stations "
              "(`[scenario.initial]` below)", type_doc="table", default_doc="none"),
        Field("drive", "table", "`{ at, time = [...], speed = [...] }`: the station "
              "`at` follows the piecewise-linear speed profile (`[scenario.drive]` "
              "below)", type_doc="table", default_doc="none", fields=_DRIVE, make=_drive),
        Field("load", "table[]", "`[[scenario.load]]`: resisting loads (below)",
              type_doc="array of tables", default_doc="none", attr="loads", fields=_LOAD,
              make=_load, header=True, least=0),
        Field("event", "table[]", "`[[scenario.event]]`: events (below)",
              type_doc="array of tables", default_doc="none", attr="events",
              fields=_EVENT, make=_events, header=True, least=0),
        SourceField("damping_frequency", "hz", "reference frequency at which "
              "frequency-dependent element damping (dynamic magnifier, loss factor, psi "
              "without a fixed frequency; dynamic tables) becomes an equivalent viscous "
              "coefficient in the time domain (`docs/theory-transient.md`)",
              type_doc="a frequency with its unit (`\"375 Hz\"`), > 0",
              default_doc="each element's own mode"),
    ),
    "scenario.initial": (
        Field("angle", "angle", "twist from the rigid rotation", type_doc="rad",
              default_doc="`0`"),
        Field("speed", "speed", "absolute speed of the station (its own shaft)",
              type_doc="rad/s (with its unit)", default_doc="the rigid one"),
    ),
    "scenario.drive": _DRIVE,
    "scenario.load": _LOAD,
    "scenario.event": _EVENT,
}

#: The fields of the nonlinear component tables.
COMPONENT_SCHEMA: dict[str, tuple[Field, ...]] = {
    "dmf": (
        Field("name", "string", "stations `NAME.primary`, `NAME.secondary`, spring "
              "`NAME[springs]`"),
        Field("primary_inertia", "inertia", "primary mass (crank side)", positive=True),
        Field("secondary_inertia", "inertia", "secondary mass (clutch side)",
              positive=True),
        Field("stages", "table[]", "arc-spring stages `[{stiffness, angle}, ...]`: each "
              "stage's stiffness and the twist at which it ends (increasing)",
              type_doc="list of tables (N\\*m/rad, rad)", make=_stage, fields=(
                  Field("stiffness", "stiffness", "the stage's stiffness", positive=True,
                        required=True),
                  Field("angle", "angle", "the twist where it ends", positive=True,
                        required=True))),
        Field("stop_angle", "angle", "twist at which the springs block (the last stage "
              "runs on to it)", positive=True, default_doc="the last stage's `angle`"),
        Field("stop_stiffness", "stiffness", "stiffness beyond the stop", positive=True,
              default_doc="none (no stop)"),
        Field("friction_torque", "torque", "Coulomb (hysteresis) torque of the springs",
              minimum=0.0),
        Field("damping", "damping", "viscous damping in parallel", minimum=0.0),
        Field("at", "string", "the crank-side station the primary is bolted to (its "
              "inertia is added there; no `NAME.primary` station)"),
        Field("source", "string", "your note"),
    ),
    "clutch": (
        Field("name", "string", "the clutch shaft's name (named by scenario events of kind "
              "`clutch`)"),
        Field("from", "string", "the station on the engine side"),
        Field("to", "string", "the station on the gearbox side"),
        Field("capacity", "torque", "slip torque when fully engaged", positive=True),
        Field("stiffness", "stiffness", "torsional stiffness of the clutch disc's damper "
              "springs, in series with the facings: spring `NAME[damper]` from the disc "
              "station `NAME.disc` to `to`", positive=True, default_doc="none"),
        Field("disc_inertia", "inertia", "inertia of the disc (facings side of the "
              "damper); required with `stiffness`", positive=True, default_doc="none"),
        Field("damping", "damping", "damping of the disc damper (with `stiffness`), else "
              "a viscous drag in parallel with the friction", minimum=0.0),
        Field("source", "string", "your note"),
    ),
    "broadband_damper": (
        Field("name", "string", "hub station `NAME`, rings `NAME.ring1` ..., shafts "
              "`NAME[ring1]` ..."),
        Field("hub_inertia", "inertia", "hub inertia (> 0 without `attach`)",
              minimum=0.0),
        Field("rings", "table[]", "one to three rings `{inertia, on, stiffness, "
              "cubic_stiffness, damping, cubic_damping, mass, transverse_inertia}`: `on` "
              "= 0 (the hub, default) or an earlier ring's number; `M = k dphi + k3 dphi^3 "
              "+ d dphi' + d3 dphi'^3`; `mass`, `transverse_inertia` (default 0) move with "
              "the hub in coupled transients (docs/rotor.md)",
              type_doc="list of tables", make=_ring, most=3, fields=(
                  Field("inertia", "inertia", "the ring's inertia", positive=True,
                        required=True),
                  Field("on", "integer", "0 (the hub) or an earlier ring", minimum=0),
                  *(Field(k, kind, k, minimum=0.0) for k, kind in (
                      ("stiffness", "stiffness"), ("cubic_stiffness", "number"),
                      ("damping", "damping"), ("cubic_damping", "number"),
                      ("mass", "mass"), ("transverse_inertia", "inertia"))))),
        Field("attach", "string", "a station the hub is fixed to (its inertia is added "
              "there)"),
        Field("source", "string", "your note"),
    ),
    "pendulum_absorber": (
        Field("name", "string", "pendulum station `NAME.pendulum`, its centrifugal spring "
              "`NAME[pendulum]` from `attach`"),
        Field("attach", "string", "the hub station the pendulums hang from (its "
              "inertia excludes them)"),
        Field("mass", "mass", "mass of one pendulum", positive=True),
        Field("radius", "length", "R: radius of the pivot (the centre of the pendulum's "
              "path) from the shaft axis", positive=True),
        Field("length", "length", "r: distance of the mass centre from the pivot; this "
              "or `order`", positive=True, default_doc="none"),
        Field("order", "number", "the tuning order `n = sqrt(R / r)` (so `r = R / "
              "n^2`); this or `length`", positive=True, default_doc="none"),
        Field("damping", "damping", "viscous damping of the absorber relative to the hub "
              "(all pendulums)", minimum=0.0),
        Field("count", "integer", "number of identical pendulums (their masses add)",
              minimum=1),
        Field("own_inertia", "inertia", "rotary inertia of one bifilar pendulum about its "
              "mass centre (it turns with the hub: added to `attach`)", minimum=0.0),
        Field("pendulum_inertia", "inertia", "rotary inertia of one rigid-arm pendulum "
              "about its mass centre (it turns with the swing: `n = sqrt(m R r / (m r^2 + "
              "I))`)", minimum=0.0),
        Field("source", "string", "your note"),
    ),
}
