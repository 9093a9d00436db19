"""The analyses look station and element names up once per call, not once per station.

A name search per station (``tuple.index``) made the forced response quadratic in the
number of stations (issue 10, item 8).  These tests count the searches instead of timing
(timings are in bench/scaling.py): they fail on a per-station lookup whatever the
machine's speed.
"""

from __future__ import annotations

import numpy as np
import pytest

import torsion
from torsion.analysis.forced import harmonic_response
from torsion.assembly.system import System
from torsion.excitation.base import HarmonicLoad

N = 300


def _chain(n=N, tree=False):
    inertias = [torsion.Inertia(f"D{i}", 1.0 + 0.01 * i, damping=0.5) for i in range(n)]
    parent = [max(0, i - 5) if tree and i % 10 == 0 else i - 1 for i in range(1, n)]
    shafts = [torsion.Shaft(f"S{i}", f"D{parent[i - 1]}", f"D{i}", 1e6 + i,
                            damping=3.0, diameter=0.1) for i in range(1, n)]
    return torsion.assemble(torsion.Train("chain", inertias, shafts))


def _load(system):
    n = len(system.stations)
    rng = np.random.default_rng(0)
    tq = rng.normal(size=(3, 2, n)) + 1j * rng.normal(size=(3, 2, n))
    mean = np.zeros((3, n))
    mean[:, 0], mean[:, -1] = 10.0, -10.0
    return HarmonicLoad(np.array([10.0, 50.0, 90.0]), np.array([1.0, 2.0]), tq,
                        tuple(reversed(system.stations)), mean=mean)


@pytest.mark.parametrize("tree", [False, True])
def test_response_searches_no_name_per_station(monkeypatch, tree):
    calls = {"index": 0}

    def counting(real):
        def counted(self, name):
            calls["index"] += 1
            return real(self, name)
        return counted

    for meth in ("station_index", "station_index_scan"):  # the one-name searches
        monkeypatch.setattr(System, meth, counting(getattr(System, meth)))
    system = _chain(tree=tree)
    r = harmonic_response(system, _load(system), stations_out=system.stations[::-1])
    # a few single names (the reference station, gear ends) at most, never one search
    # per station of the load or of the output
    assert calls["index"] <= 3
    assert r.stations == system.stations[::-1]
    # and the answer is the one of the per-station path: the load's stations mapped
    # one by one (independent of the maps under test)
    load = _load(system)
    F = np.zeros((3, 2, N), complex)
    for j, s in enumerate(load.stations):
        F[:, :, list(system.stations).index(s)] += load.torque[:, :, j]
    w = 10.0 * 1.0
    K, M, C = system.K.toarray(), system.M.toarray(), system.C.toarray()
    x = np.linalg.solve(K - w * w * M + 1j * w * C, F[0, 0])
    np.testing.assert_allclose(r.angle[0, 0, ::-1], x, rtol=1e-9, atol=1e-12 * abs(x).max())


def test_station_and_element_maps():
    system = _chain(50, tree=True)
    assert system.station_map == {n: i for i, n in enumerate(system.stations)}
    assert system.element_map == {e.name: i for i, e in enumerate(system.elements)}
    arr = system.element_arrays
    st = system.station_map
    assert arr["from"].tolist() == [st[e.from_] for e in system.elements]
    assert arr["to"].tolist() == [st[e.to] for e in system.elements]
    assert arr["stiffness"].tolist() == [e.stiffness for e in system.elements]
    # the shafts are the first elements, in model order (the stress factors rely on it)
    names = [s.name for s in system.train.shafts]
    assert list(system.element_names[:len(names)]) == names
    assert system.station_index("D7") == 7 and system.element_index("S7") == 6
    with pytest.raises(torsion.errors.ModelError):
        system.station_index("nowhere")
    assert system.station_indices(["D3", "D1"]).tolist() == [3, 1]  # by scan
    many = [f"D{i}" for i in range(49, -1, -1)]
    assert system.station_indices(many).tolist() == list(range(49, -1, -1))  # by map
    with pytest.raises(torsion.errors.ModelError, match="nowhere"):
        system.station_indices(["D1", "nowhere"])


def test_ground_ends_are_minus_one():
    tr = torsion.Train("g", [torsion.Inertia("A", 1.0), torsion.Inertia("B", 2.0)],
                       [torsion.Shaft("s", "A", "B", 10.0),
                        torsion.Shaft("fix", "B", "ground", 5.0)])
    arr = torsion.assemble(tr).element_arrays
    assert arr["from"].tolist() == [0, 1] and arr["to"].tolist() == [1, -1]
