"""What the forced response keeps between calls: the per-thread work arrays
(``forced._scratch_take`` / ``_scratch_keep``) and the structure kept with a system
(``assembly.element_data.derived``).  Every result must equal, bit for bit, the one of a
fresh system in a fresh state: the kept arrays are scratch only, and the structure is
remade whenever the objects it came from are not the same."""

from __future__ import annotations

import pickle
import threading
from dataclasses import replace

import numpy as np
import scipy.sparse as sp

import torsion
from torsion import Inertia, Shaft, Train
from torsion.analysis import forced
from torsion.analysis.forced import harmonic_response
from torsion.excitation.base import HarmonicLoad

OUT = ("angle", "torque", "heat", "station_heat", "mean_torque", "input_power")


def _system(n, seed=0):
    rng = np.random.default_rng(seed)
    ins = [Inertia(f"D{i}", float(rng.uniform(0.5, 1.5)), damping=0.5) for i in range(n)]
    sh = [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", float(rng.uniform(5e5, 1.5e6)),
                damping=float(rng.uniform(2, 20)), diameter=0.1) for i in range(n - 1)]
    return torsion.assemble(Train(f"c{n}", ins, sh))


def _load(system, n_speeds=10):
    speeds = np.linspace(20.0, 300.0, n_speeds)
    orders = np.array([1.0, 2.0, 3.0])
    st = (system.stations[0], system.stations[-1])
    tq = np.ones((n_speeds, 3, 2), complex) * np.array([1.0, -0.5j])
    mean = np.zeros((n_speeds, 2))
    mean[:, 0], mean[:, 1] = 100.0, -100.0
    return HarmonicLoad(speeds, orders, tq, st, mean=mean)


def _fresh(system, load):
    """The response with nothing kept: no work arrays, the structure made anew."""
    forced._SCRATCH.pool = None
    s = replace(system, _element_data={k: v for k, v in system._element_data.items()
                                       if k != "derived"})
    r = harmonic_response(s, load)
    forced._SCRATCH.pool = None
    return r


def _equal(a, b):
    for k in OUT:
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)


def test_work_arrays_kept_between_calls_of_other_sizes():
    big, small = _system(900), _system(30, 1)
    lb, ls = _load(big), _load(small, 4)
    ref_b, ref_s = _fresh(big, lb), _fresh(small, ls)
    for _ in range(2):
        _equal(harmonic_response(replace(big), lb), ref_b)
        _equal(harmonic_response(replace(small), ls), ref_s)
    assert forced._SCRATCH.pool   # kept: small blocks


def test_threads_each_their_own_work_arrays():
    system = _system(700)
    load = _load(system)
    ref = _fresh(system, load)
    got, errors = [], []

    def run():
        try:
            for _ in range(5):
                got.append(harmonic_response(replace(system), load))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=run) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(got) == 15
    for r in got:
        _equal(r, ref)


def test_structure_kept_with_the_system_and_remade_for_a_changed_copy():
    system = _system(200)
    load = _load(system)
    ref = _fresh(system, load)
    harmonic_response(system, load)
    kept = system._element_data["derived"]
    assert {"forced_ends", "forced_band", "mean_tree"} <= set(kept)
    band = kept["forced_band"][2]
    _equal(harmonic_response(replace(system), load), ref)   # a copy shares it
    assert kept["forced_band"][2] is band
    # a copy with other element ends (the last shaft turned round) makes its own, and
    # its answer is that of a fresh system of its own
    arrays = dict(system.element_arrays)
    arrays["from"], arrays["to"] = arrays["from"].copy(), arrays["to"].copy()
    arrays["from"][-1], arrays["to"][-1] = arrays["to"][-1], arrays["from"][-1]
    B = system.B.tolil()
    B[B.shape[0] - 1, :] = -B[B.shape[0] - 1, :].toarray()
    turned = replace(system, B=sp.csr_matrix(B),
                     _element_data={**system._element_data, "arrays": arrays})
    r = harmonic_response(turned, load)
    _equal(r, _fresh(turned, load))
    # the copy shares the store of kept structure (a shallow copy of the element data):
    # the original, analysed again, finds the entry made for the copy and remakes its own
    assert kept["forced_band"][2] is not band
    _equal(harmonic_response(replace(system), load), ref)
    # the element twist of the turned shaft changes sign, its torque too
    np.testing.assert_allclose(r.torque[..., -1], -ref.torque[..., -1], rtol=1e-12)


def test_a_system_with_its_structure_pickles():
    system = _system(60)
    load = _load(system)
    ref = harmonic_response(system, load)
    again = pickle.loads(pickle.dumps(system))
    _equal(harmonic_response(again, load), ref)
