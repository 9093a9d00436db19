"""The keys of one rigid body (``[[inertia]] geometry``, ``[[crank]] throw_geometry``) and
of one shaft piece (``[[shaft]] sections``, ``[[crank]] front_stub``).

:data:`BODY_SHAPES` gives the dimensions each shape needs; :data:`BODY_FIELDS` and
:data:`BODY_DIMENSIONS` declare the keys (the defaults are
:class:`~torsion.model.calculators.Body`'s own).  The density (``material`` /
``density``) is read by :func:`torsion.io.geometry_keys.read_body`.  :data:`PIECE_FIELDS`
are a :class:`~torsion.model.sections.Piece`'s keys (the end diameters default to the
start's) and :data:`STUB_FIELDS` a crank stub's.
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

#: The keys of one shaft piece (a section, a crank stub); the ends default to the start.
PIECE_FIELDS: tuple[Field, ...] = (
    Field("length", "length", "axial length", positive=True, required=True),
    Field("diameter", "length", "outer diameter", positive=True, required=True),
    Field("inner_diameter", "length", "bore", minimum=0.0),
    Field("end_diameter", "length", "outer diameter at the far end", positive=True),
    Field("end_inner_diameter", "length", "bore at the far end", minimum=0.0),
)
#: A crank's ``front_stub`` / ``rear_stub``: a piece and its hub.
STUB_FIELDS: tuple[Field, ...] = (
    *PIECE_FIELDS, Field("hub_length", "length", "engaged hub length", positive=True))
