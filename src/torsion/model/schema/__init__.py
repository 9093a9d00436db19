"""The model file's keys, declared once next to the model they mean.

:data:`SCHEMA` (train, component and scenario tables) and :data:`DAMPING_SCHEMA`
(``[damping]``); the excitation and limit keys are declared beside their classes
(:data:`torsion.excitation.schema.SOURCE_SCHEMA`,
:data:`torsion.criteria.schema.LIMIT_SCHEMA`).  :mod:`torsion.io` only translates: it
reads, writes and documents a table from these declarations.
"""

from .body import (
    BODY_DIMENSIONS,
    BODY_FIELDS,
    BODY_KEYS,
    BODY_SHAPES,
    GEOMETRY,
    PIECE_FIELDS,
    STUB_FIELDS,
)
from .damping import DAMPING_SCHEMA
from .field import Field, Rule, SourceField
from .train import CHARACTERISTIC_FIELDS, GEOMETRY_KEYS, RULES, SCHEMA, SECTIONS

__all__ = ["BODY_DIMENSIONS", "BODY_FIELDS", "BODY_KEYS", "BODY_SHAPES",
           "CHARACTERISTIC_FIELDS", "DAMPING_SCHEMA", "GEOMETRY", "GEOMETRY_KEYS", "PIECE_FIELDS",
           "RULES", "SCHEMA", "SECTIONS", "STUB_FIELDS", "Field", "Rule", "SourceField"]
