"""The keys of one rigid body (``[[inertia]] geometry``, ``[[crank]] throw_geometry``) and
of one shaft piece (``[[shaft]] sections``, ``[[crank]] front_stub``).

:data:`BODY_SHAPES` (:mod:`torsion.model.calculators`) gives the dimensions each shape
needs; :data:`BODY_FIELDS` and :data:`BODY_DIMENSIONS` declare the keys (the defaults
and the checks are :class:`~torsion.model.calculators.Body`'s own; a body without a
density takes its table's, :class:`~torsion.model.components.BodyInertia`).
:data:`PIECE_FIELDS` are a :class:`~torsion.model.sections.Piece`'s keys (the end
diameters default to the start's) and :data:`STUB_FIELDS` a crank stub's.
"""

from __future__ import annotations

from ..calculators import BODY_SHAPES  # noqa: F401  (re-exported)
from .field import Field, Rule


def _body(material=None, **kw):
    """A :class:`~torsion.model.calculators.Body` (``material``: a name giving its
    density)."""
    from ..calculators import Body
    from ..sections import material as named

    if material is not None:
        kw["density"] = named(material).density
    return Body(**kw)


def _stub(hub_length=None, **piece):
    """A crank's :class:`~torsion.model.crank.Stub` from its piece's keys."""
    from ..crank import Stub
    from ..sections import Piece

    return Stub(Piece(**piece), hub_length)


#: ``shape`` and ``mass``, ``offset`` and ``count``, ``density``.
BODY_FIELDS: tuple[Field, ...] = (
    Field("shape", "string", "the body's shape", choices=tuple(BODY_SHAPES), required=True),
    Field("mass", "mass", "instead of density x volume", positive=True),
    Field("offset", "length", "centroid distance from the axis (parallel-axis theorem)",
          minimum=0.0),
    Field("count", "integer", "identical bodies", minimum=1),
    Field("density", "density", "the body's density", positive=True),
)
#: A body's ``material``: a name that gives its density (read by its make).
BODY_MATERIAL = Field("material", "string", "a material name: its density")

#: The dimensions, each needed by some shapes (:data:`BODY_SHAPES`; with ``mass`` a
#: length or thickness may be 0).
BODY_DIMENSIONS: tuple[Field, ...] = tuple(
    Field(k, "length", doc, positive=k not in ("length", "thickness"), minimum=0.0)
    for k, doc in (
        ("diameter", "outer diameter"), ("inner_diameter", "bore of a ring"),
        ("length", "axial length"), ("width", "side normal to the shaft"),
        ("height", "the other side normal to the shaft"),
        ("thickness", "axial thickness")))

#: The keys of a body table, in the order they are written.
BODY_KEYS: tuple[Field, ...] = (*BODY_FIELDS[:2], *BODY_DIMENSIONS, *BODY_FIELDS[2:4],
                                BODY_MATERIAL, BODY_FIELDS[4])

#: ``[[inertia]] geometry = ...``: the station's bodies (the crank's ``throw_geometry``
#: holds the same).
GEOMETRY = Field("geometry", "table[]", "rigid bodies, summed", attr="bodies",
                 fields=BODY_KEYS, make=_body, single=True,
                 rules=(Rule("excludes", ("material", "density")),))

#: The keys of one shaft piece (a section, a crank stub); the ends default to the start.
PIECE_FIELDS: tuple[Field, ...] = (
    Field("length", "length", "axial length", positive=True, required=True),
    Field("diameter", "length", "outer diameter", positive=True, required=True),
    Field("inner_diameter", "length", "bore", minimum=0.0),
    Field("end_diameter", "length", "outer diameter at the far end", positive=True,
          same_as="diameter"),
    Field("end_inner_diameter", "length", "bore at the far end", minimum=0.0,
          same_as="inner_diameter"),
)
#: A crank's ``front_stub`` / ``rear_stub``: a piece and its hub.
STUB_FIELDS: tuple[Field, ...] = (
    *PIECE_FIELDS, Field("hub_length", "length", "engaged hub length", positive=True))
