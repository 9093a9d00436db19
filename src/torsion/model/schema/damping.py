"""The keys of the system-level ``[damping]`` table, declared once (:data:`DAMPING_SCHEMA`,
one table per ``type``), and its key tables in ``docs/model-format-damping.md``
(made by :mod:`torsion.io.docs_tables`).

:mod:`torsion.io.damping_keys` reads the tables from these keys (a key of the other
``[damping]`` type is an error), with the damping keys of ``[[shaft]]`` and
``[[inertia]]``; :mod:`torsion.io.model_writer` writes them back.
"""

from __future__ import annotations

from ..damping import PropellerDamping, cylinder_damping
from .field import Rule, SourceField

F = SourceField
_TYPE = F("type", "special", "`\"rayleigh\"` or `\"modal\"`", type_doc="string",
          required=True)

#: The keys of ``[damping]`` by type (``"damping.rayleigh"``, ``"damping.modal"``).
DAMPING_SCHEMA: dict[str, tuple[SourceField, ...]] = {
    "damping.rayleigh": (
        _TYPE,
        F("alpha", "rate", "mass-proportional factor: `C = alpha M + beta K`", minimum=0.0,
          default_doc="`0`"),
        F("beta", "time", "stiffness-proportional factor", minimum=0.0,
          default_doc="`0`"),
        F("ratios", "dimensionless[]", "instead of `alpha`, `beta`: damping ratios "
          "`[z1, z2]` ...", length=2, type_doc="list of 2 numbers", default_doc="none"),
        F("frequencies", "frequency[]", "... at the frequencies `[f1, f2]` (the factors "
          "that give them; a negative factor is refused)", length=2,
          type_doc="list of 2 frequencies", default_doc="none"),
    ),
    "damping.modal": (
        _TYPE,
        F("ratio", "number", "damping ratio of every elastic undamped mode not in "
          "`ratios`", minimum=0.0, default_doc="none"),
        F("ratios", "numbers", "ratios of the lowest modes in rising frequency; without "
          "`ratio` the list must cover every elastic mode", default_doc="none"),
    ),
}

def _other(kind: str, keys: tuple) -> Rule:
    mine = ", ".join(sorted(f.key for f in DAMPING_SCHEMA[f"damping.{kind}"]))
    return Rule("excludes", ("type", *keys), f"belongs to a [damping] of another type, not "
                f"type={kind!r} (keys here: {mine})")


#: The rules of ``[damping]`` by type (a key of the other type is refused).
DAMPING_RULES: dict[str, tuple[Rule, ...]] = {
    "damping.rayleigh": (
        _other("rayleigh", ("ratio",)),
        *(Rule("excludes", (k, "alpha", "beta"), "give 'alpha'/'beta' or 'ratios'/"
               "'frequencies', not both", at=k) for k in ("ratios", "frequencies")),
        Rule("together", ("ratios", "frequencies"))),
    "damping.modal": (_other("modal", ("alpha", "beta", "frequencies")),),
}

#: The relative damping keys of a ``[[shaft]]`` (all optional; at most one law; the
#: ``table_*`` lists as long as ``table_frequency``).
SHAFT_DAMPING: tuple[SourceField, ...] = (
    F("damping", "damping", "viscous coefficient", minimum=0.0),
    F("relative_damping", "number", "psi", minimum=0.0),
    F("dynamic_magnifier", "number", "M", positive=True),
    F("loss_factor", "number", "eta", minimum=0.0),
    F("damping_frequency", "frequency", '`"excitation"` or a frequency', positive=True,
      choices=("excitation",)),
    F("table_frequency", "frequency[]", "frequencies of the table"),
    F("table_stiffness", "stiffness[]", "stiffness", length_of="table_frequency"),
    F("table_damping", "damping[]", "coefficient", length_of="table_frequency"),
    *(F(f"table_{k}", "dimensionless[]", k, length_of="table_frequency")
      for k in ("relative_damping", "dynamic_magnifier", "loss_factor")),
    F("maxwell_stiffness", "stiffness", "Maxwell spring", positive=True),
    F("maxwell_damping", "damping", "Maxwell dashpot", positive=True),
)

_TABLE_LAWS = tuple(f.key for f in SHAFT_DAMPING[7:11])
#: The rules between the damping keys of a ``[[shaft]]``.
SHAFT_DAMPING_RULES: tuple[Rule, ...] = (
    Rule("one_of", ("damping", "relative_damping", "dynamic_magnifier", "loss_factor",
                    *_TABLE_LAWS)),
    *(Rule("requires", (k, "table_frequency"), "is needed with the other table_* keys "
           "(the frequencies of the table)", at="table_frequency")
      for k in ("table_stiffness", *_TABLE_LAWS)),
    Rule("together", ("maxwell_stiffness", "maxwell_damping"),
         " (a spring in series with a dashpot)"),
    Rule("excludes", ("maxwell_stiffness", "table_frequency"),
         "give a frequency table or a Maxwell element, not both", at="maxwell_stiffness"),
)

#: ``cylinder_damping = {...}`` of an ``[[inertia]]`` (every key required;
#: :func:`torsion.model.damping.cylinder_damping`).
CYLINDER_DAMPING: tuple[SourceField, ...] = (
    F("coefficient", "damping_per_volume", "empirical `a`", minimum=0.0, required=True),
    F("bore", "length", "bore", positive=True, required=True),
    F("stroke", "length", "stroke", positive=True, required=True),
)

#: ``propeller_damping = {...}`` of an ``[[inertia]]``
#: (:class:`torsion.model.damping.PropellerDamping`).
PROPELLER_DAMPING: tuple[SourceField, ...] = (
    F("torque", "torque", "rated load torque", positive=True),
    F("speed", "speed", "rated station speed", positive=True),
    F("exponent", "number", "exponent"),
)

#: The damping keys of an ``[[inertia]]`` (at most one of them).
INERTIA_DAMPING: tuple[SourceField, ...] = (
    F("damping", "damping", "absolute damping", minimum=0.0),
    F("cylinder_damping", "table", "`coefficient * bore * stroke^2` (seed 001 Eq. 4)",
      attr="damping", fields=CYLINDER_DAMPING, make=cylinder_damping),
    F("propeller_damping", "table", "speed-dependent damping of a propeller law",
      attr="damping_law", fields=PROPELLER_DAMPING, make=PropellerDamping),
)
