"""The keys of the system-level ``[damping]`` table, declared once (:data:`DAMPING_SCHEMA`,
one table per ``type``), and its key tables in ``docs/model-format-damping.md``
(made by :mod:`torsion.io.docs_tables`).

:mod:`torsion.io.damping_keys` reads the table against these keys (a key of the other
type is an error) and writes a modal table through
:func:`~torsion.io.schema.write_source`.
"""

from __future__ import annotations

from .field import SourceField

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

#: The relative damping keys of a ``[[shaft]]`` (all optional; at most one law; the
#: ``table_*`` lists as long as ``table_frequency``).
SHAFT_DAMPING: tuple[SourceField, ...] = (
    F("damping", "damping", "viscous coefficient", minimum=0.0),
    F("relative_damping", "number", "psi", minimum=0.0),
    F("dynamic_magnifier", "number", "M", positive=True),
    F("loss_factor", "number", "eta", minimum=0.0),
    F("damping_frequency", "special", '`"excitation"` or a frequency'),
    F("table_frequency", "frequency[]", "frequencies of the table"),
    F("table_stiffness", "stiffness[]", "stiffness", length_of="table_frequency"),
    F("table_damping", "damping[]", "coefficient", length_of="table_frequency"),
    *(F(f"table_{k}", "dimensionless[]", k, length_of="table_frequency")
      for k in ("relative_damping", "dynamic_magnifier", "loss_factor")),
    F("maxwell_stiffness", "stiffness", "Maxwell spring", attr="stiffness", positive=True),
    F("maxwell_damping", "damping", "Maxwell dashpot", attr="damping", positive=True),
)

#: ``cylinder_damping = {...}`` of an ``[[inertia]]`` (every key required).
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
