"""Peer check of the lateral Campbell diagram against ROSS (issue 14).

ROSS (``ross-rotordynamics``) is not a dependency of torsion: the test is skipped when
it is not installed (``bench/rotor_ross.py`` says how to run it in a venv of its own).
The same rotor (ROSS's ``rotor_example()``, rebuilt in torsion's parts by the bench
script) gives the same whirl frequencies at five speeds from 0 to 1000 rad/s: the issue
asks for 1 %; both codes build the same Timoshenko matrices (Nelson 1980), so the
agreement is at rounding level (1.2e-10 measured) and 1e-6 is asserted.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench" / "rotor_ross.py"


@pytest.mark.skipif(not BENCH.exists(), reason="no bench/ in this checkout")
def test_lateral_campbell_matches_ross():
    pytest.importorskip("ross")
    spec = importlib.util.spec_from_file_location("rotor_ross", BENCH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    res = mod.campbell_check(np.linspace(0.0, 1000.0, 5), criticals=False, verbose=False)
    assert res["worst_frequency"] < 1e-6
    assert res["whirl_disagreements"] == 0
