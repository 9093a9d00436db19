"""bench/excitation_campbell.py runs (no timing asserted; the benchmark measures it)."""

import importlib.util
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench" / "excitation_campbell.py"


@pytest.mark.skipif(not BENCH.exists(), reason="no bench/ in this checkout")
def test_excitation_benchmark_runs():
    spec = importlib.util.spec_from_file_location("excitation_campbell", BENCH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    r = mod.run(repeat=1)
    assert r["speeds"] == 601 and r["orders"] == 48 and r["stations"] == 11
    assert r["crossings"] > 10  # the example's sweep starts at idle (600 rpm)
