"""The schema of the train tables: declared once, consistent with the model classes,
and the docs' key tables generated from it are current."""

import dataclasses
import inspect
from pathlib import Path

import pytest

import torsion
from torsion.io.docs_tables import PAGES, docs_table, render_docs
from torsion.io.model_file import TABLE_KEYS
from torsion.model.components import COMPONENTS
from torsion.model.geometry import GeometricShaft
from torsion.model.parts import Gear, Inertia, Shaft
from torsion.model.schema import SCHEMA

ROOT = Path(__file__).resolve().parents[2]
CLASSES = {**COMPONENTS, "shaft_geometry": GeometricShaft, "inertia": Inertia,
           "shaft": Shaft, "gear": Gear}


@pytest.mark.parametrize("page", PAGES)
def test_docs_tables_are_current(page):
    """Regenerate with ``python -m torsion.io.docs_tables``."""
    text = (ROOT / page).read_text(encoding="utf-8")
    assert render_docs(text) == text


@pytest.mark.parametrize("table", sorted(SCHEMA))
def test_docs_hold_every_schema_table(table):
    text = "\n".join((ROOT / page).read_text(encoding="utf-8") for page in PAGES)
    assert docs_table(table) in text


@pytest.mark.parametrize("table", sorted(CLASSES))
def test_schema_covers_the_class_fields(table):
    """Every field of the model class is read from (and written to) some key, and every
    plain key names a field of the class: nothing is declared twice or left out."""
    cls = CLASSES[table]
    names = {f.name for f in dataclasses.fields(cls)}
    attrs = {f.name for f in SCHEMA[table]}
    # read by their own keys: geometry lists and the damping keys
    # (docs/model-format-damping.md)
    assert names - attrs <= {"sections", "throw_geometry", "damping_law", "tolerance",
                             "bodies", "dynamic_table"}, names - attrs
    plain = {f.name for f in SCHEMA[table] if f.kind != "special"}
    for name in plain - names:   # a plain key of no field: an input of a from_* of the class
        assert any(name in inspect.signature(getattr(cls, m)).parameters
                   for m in dir(cls) if m.startswith("from_")), name
    keys = [f.key for f in SCHEMA[table]]
    assert len(keys) == len(set(keys))


@pytest.mark.parametrize("table", sorted(COMPONENTS) + ["model", "gear"])
def test_table_keys_come_from_the_schema(table):
    assert TABLE_KEYS[table] == {f.key for f in SCHEMA[table]}


@pytest.mark.parametrize("table", ["inertia", "shaft"])
def test_core_table_keys_hold_the_schema(table):
    assert {f.key for f in SCHEMA[table]} <= TABLE_KEYS[table]


def test_unknown_component_key_is_named_first_with_did_you_mean():
    text = ('[[inertia]]\nname = "A"\ninertia = 1\n[[rotor]]\nname = "R"\ninertia = 1\n'
            'masses = 2\ncore_lenght = 1\nshaft_diameter = 0.1\n')
    with pytest.raises(torsion.ModelFileError, match=r"m.toml:4: \[\[rotor\]\] #1 'R', key "
                       r"'core_lenght': unknown key \(did you mean 'core_length'\?\)"):
        torsion.loads(text, source="m.toml")
