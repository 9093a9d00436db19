"""Model files round-trip: load -> dumps -> loads gives an equal Model.

Equality is exact (dataclass equality of every part, floats compared bit for bit):
tomli-w writes floats with ``repr``, which reads back to the same double.
"""

import numpy as np
import pytest
from modal_reference import random_train

import torsion
from torsion.io.model_file import bundled_examples


@pytest.mark.parametrize("name", bundled_examples())
def test_bundled_examples_round_trip(name):
    model = torsion.load_model(f"example:{name}")
    if model.rotor is not None:  # the writer has no [[disk]]/[[beam]]/[[bearing]] yet
        with pytest.raises(torsion.ModelError, match="not supported yet"):
            torsion.dumps(model)
        return
    again = torsion.loads(torsion.dumps(model))
    assert again == model
    assert again.train.description == model.train.description
    # and a second trip is a fixed point of the text
    assert torsion.dumps(again) == torsion.dumps(model)


@pytest.mark.parametrize("seed", range(10))
def test_random_tree_round_trip(seed, tmp_path):
    rng = np.random.default_rng(seed)
    train = random_train(rng, 12, massless=0.2)
    model = torsion.Model(train=train)
    path = tmp_path / "m.toml"
    torsion.save_model(model, path)
    again = torsion.load_model(path)
    assert again == model
    assert again.source == str(path)


def test_round_trip_keeps_optional_keys():
    train = torsion.Train(
        "opt", [torsion.Inertia("A", 1.0, damping=0.5, source="catalogue"),
                torsion.Inertia("B", 0.0), torsion.Inertia("C", 2.0)],
        [torsion.Shaft("a", "A", "B", 1e5, damping=3.0, diameter=0.05,
                       inner_diameter=0.01, scf=1.4, source="drawing 12"),
         torsion.Shaft("g", torsion.GROUND, "C", 2e5)],
        [torsion.Gear("m", "B", "C", 2.5, mesh_stiffness=3e7, mesh_damping=4.0)],
        reference="C", description="all the optional keys")
    model = torsion.Model(train=train)
    assert torsion.loads(torsion.dumps(model)) == model
