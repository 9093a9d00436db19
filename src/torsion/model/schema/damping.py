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
        F("ratios", "special", "instead of `alpha`, `beta`: damping ratios `[z1, z2]` ...",
          type_doc="list of 2 numbers", default_doc="none"),
        F("frequencies", "special", "... at the frequencies `[f1, f2]` (the factors that "
          "give them; a negative factor is refused)", type_doc="list of 2 frequencies",
          default_doc="none"),
    ),
    "damping.modal": (
        _TYPE,
        F("ratio", "number", "damping ratio of every elastic undamped mode not in "
          "`ratios`", minimum=0.0, default_doc="none"),
        F("ratios", "numbers", "ratios of the lowest modes in rising frequency; without "
          "`ratio` the list must cover every elastic mode", default_doc="none"),
    ),
}
