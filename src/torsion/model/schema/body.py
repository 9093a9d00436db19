"""The keys of one rigid body of ``[[inertia]] geometry`` and ``[[crank]] throw_geometry``.

:data:`BODY_SHAPES` gives the dimensions each shape needs; :data:`BODY_FIELDS` and
:data:`BODY_DIMENSIONS` declare the keys (the defaults are
:class:`~torsion.model.calculators.Body`'s own).  The density (``material`` /
``density``) is read by :func:`torsion.io.geometry_keys.read_body`.
"""

from __future__ import annotations

from .field import Field

#: The dimensions each body shape needs.
BODY_SHAPES: dict[str, tuple[str, ...]] = {
    "disc": ("diameter", "length"), "cylinder": ("diameter", "length"),
    "ring": ("diameter", "inner_diameter", "length"),
    "block": ("width", "height", "thickness"), "web": ("width", "height", "thickness"),
    "point": ()}

#: ``shape`` and ``mass`` (read first), then ``offset`` and ``count``.
BODY_FIELDS: tuple[Field, ...] = (
    Field("shape", "string", "the body's shape", choices=tuple(BODY_SHAPES), required=True),
    Field("mass", "mass", "instead of density x volume", positive=True),
    Field("offset", "length", "centroid distance from the axis (parallel-axis theorem)",
          minimum=0.0),
    Field("count", "integer", "identical bodies", minimum=1),
)

#: The dimensions, each needed by some shapes (:data:`BODY_SHAPES`).
BODY_DIMENSIONS: tuple[Field, ...] = tuple(
    Field(k, "length", doc, positive=True, required=True) for k, doc in (
        ("diameter", "outer diameter"), ("inner_diameter", "bore of a ring"),
        ("length", "axial length"), ("width", "side normal to the shaft"),
        ("height", "the other side normal to the shaft"),
        ("thickness", "axial thickness")))
