"""The declared body, piece, stub and characteristic keys (torsion.model.schema.body)
match the model classes they are read into."""

import dataclasses

import pytest

from torsion.model.calculators import Body
from torsion.model.crank import Stub
from torsion.model.schema import (
    BODY_DIMENSIONS,
    BODY_FIELDS,
    BODY_SHAPES,
    CHARACTERISTIC_FIELDS,
    PIECE_FIELDS,
    STUB_FIELDS,
)
from torsion.model.sections import Piece


def _attrs(cls):
    return {f.name for f in dataclasses.fields(cls)}


def test_body_keys_are_body_fields():
    assert {f.name for f in (*BODY_FIELDS, *BODY_DIMENSIONS)} <= _attrs(Body)
    dims = {f.key for f in BODY_DIMENSIONS}
    assert all(set(need) <= dims for need in BODY_SHAPES.values())


@pytest.mark.parametrize("shape", sorted(BODY_SHAPES))
def test_each_declared_shape_is_a_body_shape(shape):
    body = Body(shape, mass=2.0, **{k: 0.5 if k != "inner_diameter" else 0.1
                                     for k in BODY_SHAPES[shape]})
    assert body.inertia().value >= 0.0


def test_piece_stub_and_characteristic_keys():
    assert {f.name for f in PIECE_FIELDS} == _attrs(Piece)
    assert {f.name for f in STUB_FIELDS} - _attrs(Piece) <= _attrs(Stub)
    assert [f.key for f in CHARACTERISTIC_FIELDS] == ["twist", "torque"]
