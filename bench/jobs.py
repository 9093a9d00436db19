"""The benchmark jobs: the same model and question, answered three ways.

Every job has three implementations:

* ``torsion``     -- the public torsion API, as a user would call it;
* ``opentorsion`` -- the peer, openTorsion 0.3.2, through its public API;
* ``kernel``      -- the bare numerical kernel on the same matrices (the LAPACK or
  banded call that the answer cannot avoid), used as the floor;
* ``fast``        -- (modes only, for information) the fastest LAPACK route, which
  loses relative accuracy in the lowest modes of long chains; its differences are
  reported but do not fail the run.

An implementation is a ``setup(n) -> state`` and a ``run(state) -> answer`` (a dict of
numpy arrays, in SI units, compared between implementations).  ``setup`` is not timed;
``run`` is.  This module imports neither torsion nor openTorsion at load time, so the
peer side can run in an interpreter (a separate virtual environment) that has only
numpy, scipy and opentorsion.

The model is a free-free chain of ``n`` disks joined by ``n - 1`` massless shafts, the
shape of a long shaft train (stations = disks).  Parameters are random but fixed by
the size (``numpy.random.default_rng(n)``): inertias 0.5..1.5 kg*m^2, stiffnesses
0.5e6..1.5e6 N*m/rad, and 5 N*m*s/rad of absolute damping at every disk (shafts carry
no damping, so openTorsion's elastic shaft torque ``S q`` and torsion's element torque
are the same quantity).
"""

from __future__ import annotations

import numpy as np

# ---------------------------------------------------------------- the common model
DISK_DAMPING = 5.0  # N*m*s/rad, absolute, at every disk
N_FREQ = 1000  # frequencies of the steady-state response job
FREQ_HZ = (0.5, 600.0)  # its range, Hz (the highest natural frequency is ~550 Hz)
N_SPEEDS = 50  # speeds of the vibratory-torque sweep
ORDERS = np.arange(1.0, 21.0)  # orders 1..20 of the sweep (50 x 20 = 1,000 solves)
SPEED_RANGE = (10.0, 300.0)  # rad/s
N_CYL = 6  # excited stations of the sweep (cylinders of an engine at one end)
LOW = 10  # "lowest 10 modes"


def chain(n: int):
    """Inertias (kg*m^2), stiffnesses (N*m/rad) and disk damping of the n-station chain."""
    rng = np.random.default_rng(n)
    J = rng.uniform(0.5, 1.5, n)
    k = rng.uniform(0.5e6, 1.5e6, n - 1)
    c = np.full(n, DISK_DAMPING)
    return J, k, c


def response_omegas() -> np.ndarray:
    """The 1,000 excitation frequencies of the response job, rad/s."""
    return 2 * np.pi * np.linspace(*FREQ_HZ, N_FREQ)


def sweep(n: int):
    """Speeds (rad/s), orders, and the complex order torques (n_orders, n_cyl) in N*m.

    Order ``k`` has amplitude ``100 / k`` N*m at each of the first six stations, with
    the phase ``-k * 2 pi s / 6`` of cylinder ``s`` (an evenly firing six-cylinder).
    """
    speeds = np.linspace(*SPEED_RANGE, N_SPEEDS)
    n_cyl = min(N_CYL, n)
    s = np.arange(n_cyl)
    amp = 100.0 / ORDERS
    phase = -ORDERS[:, None] * 2 * np.pi * s[None, :] / N_CYL
    return speeds, ORDERS, amp[:, None] * np.exp(1j * phase)


def n_low(n: int) -> int:
    """Number of modes of the "lowest 10" job (an n-station chain has n - 1)."""
    return min(LOW, n - 1)


# ---------------------------------------------------------------- torsion side
def _torsion_train(n: int):
    from torsion import Inertia, Shaft, Train

    J, k, c = chain(n)
    inertias = [Inertia(f"D{i}", float(J[i]), damping=float(c[i])) for i in range(n)]
    shafts = [Shaft(f"S{i}", f"D{i}", f"D{i + 1}", float(k[i])) for i in range(n - 1)]
    return Train(f"chain-{n}", inertias, shafts)


def _torsion_system(n: int):
    from torsion import assemble

    return assemble(_torsion_train(n))


def torsion_available(job: str) -> str | None:
    """None if torsion can do ``job``, else the reason it cannot."""
    if job in ("response", "vibratory_torque"):
        try:
            from torsion.analysis import forced  # noqa: F401
        except ImportError:
            return "torsion.analysis.forced is not on this branch yet"
        name = "frequency_response" if job == "response" else "harmonic_response"
        if not hasattr(forced, name):
            return f"torsion.analysis.forced.{name} is not on this branch yet"
    if job == "time_stepping":
        return "torsion has no time stepper (the transient issue is not built)"
    return None


def _t_modes(count):
    def setup(n):
        return {"system": _torsion_system(n), "count": count(n)}

    def run(st):
        from torsion import natural_modes

        r = natural_modes(st["system"], st["count"], damped=False)
        m = min(LOW, len(r.omega))
        return {"omega": r.omega, "shapes_low": r.shapes[:, :m]}

    return setup, run


def _t_damped_setup(n):
    return {"system": _torsion_system(n)}


def _t_damped_run(st):
    from torsion import damped_modes

    d = damped_modes(st["system"])
    return {"poles": d.poles}


def _t_build_setup(n):
    return {"n": n, "arrays": chain(n)}


def _t_build_run(st):
    from torsion import Train, assemble

    n = st["n"]
    J, k, c = st["arrays"]
    train = Train.from_arrays(f"chain-{n}", [f"D{i}" for i in range(n)], J, k, damping=c)
    s = assemble(train)
    return _bands(s.M, s.K, s.C)


def _t_build_file_setup(n):
    import tempfile
    from pathlib import Path

    from torsion import Model, dumps

    path = Path(tempfile.mkdtemp(prefix="torsion-bench-")) / f"chain-{n}.toml"
    path.write_text(dumps(Model(_torsion_train(n))))
    return {"path": path}


def _t_build_file_run(st):
    from torsion import assemble, load_model

    s = assemble(load_model(st["path"]).train)
    return _bands(s.M, s.K, s.C)


def _t_load_run(st):
    import torsion

    t = torsion.load_model(st["path"]).train
    return {"J": np.array([p.inertia for p in t.inertias]),
            "c": np.array([p.damping for p in t.inertias]),
            "k": np.array([s.stiffness for s in t.shafts])}


def _k_load_run(st):
    import tomllib

    d = tomllib.loads(st["path"].read_text())
    return {"J": np.array([x["inertia"] for x in d["inertia"]], dtype=float),
            "c": np.array([x.get("damping", 0.0) for x in d["inertia"]], dtype=float),
            "k": np.array([x["stiffness"] for x in d["shaft"]], dtype=float)}


def _ot_load_run(st):
    a = _ot_assembly(st["n"])
    return {"J": np.asarray(a.M).diagonal().copy(), "c": np.asarray(a.C).diagonal().copy(),
            "k": -np.asarray(a.K).diagonal(1)}


def _bands(M, K, C) -> dict:
    """Diagonal and first super-diagonal of the (tridiagonal) matrices, dense or sparse."""
    def diag(A, k=0):
        return np.asarray(A.diagonal(k), dtype=float)

    return {"M": diag(M), "K0": diag(K), "K1": diag(K, 1), "C": diag(C)}


def _t_response_setup(n):
    return {"system": _torsion_system(n), "omegas": response_omegas()}


def _t_response_run(st):
    from torsion.analysis.forced import frequency_response

    r = frequency_response(st["system"], st["omegas"], "D0", amplitude=1.0)
    return {"angle": np.asarray(r.angle)[:, 0, :]}


def _t_sweep_setup(n):
    from torsion.excitation.base import HarmonicLoad

    system = _torsion_system(n)
    speeds, orders, tq = sweep(n)
    torque = np.zeros((len(speeds), len(orders), n), dtype=complex)
    torque[:, :, :tq.shape[1]] = tq[None, :, :]
    load = HarmonicLoad(speeds=speeds, orders=orders, torque=torque,
                        stations=system.stations)
    return {"system": system, "load": load}


def _t_sweep_run(st):
    from torsion.analysis.forced import harmonic_response

    r = harmonic_response(st["system"], st["load"])
    return {"torque": np.asarray(r.torque)}


# ---------------------------------------------------------------- openTorsion side
def _ot_assembly(n: int):
    import opentorsion as ot

    J, k, c = chain(n)
    disks = [ot.Disk(i, I=float(J[i]), c=float(c[i])) for i in range(n)]
    shafts = [ot.Shaft(i, i + 1, k=float(k[i]), I=0.0, c=0.0) for i in range(n - 1)]
    return ot.Assembly(shafts, disk_elements=disks)


def opentorsion_available(job: str) -> str | None:
    """None if openTorsion can be imported here and does ``job``, else why not."""
    if job in ("build_file",):
        return "not compared: openTorsion reads its own TORS JSON, not torsion's files"
    try:
        import opentorsion  # noqa: F401
    except ImportError:
        return "openTorsion is not installed (pip install '.[bench]')"
    if job == "time_stepping":
        return "not timed while torsion has no time stepper"
    return None


def _ot_modes_setup(n):
    return {"asm": _ot_assembly(n)}


def _ot_modes_run(st):
    lam, vec = st["asm"].undamped_modal_analysis()  # scipy.linalg.eig(K, M): all modes
    lam = np.real(lam)
    order = np.argsort(np.abs(lam))
    lam, vec = lam[order][1:], np.real(vec[:, order][:, 1:])  # drop the rigid-body mode
    m = min(LOW, len(lam))
    return {"omega": np.sqrt(np.abs(lam)), "shapes_low": vec[:, :m]}


def _ot_damped_setup(n):
    return {"asm": _ot_assembly(n)}


def _ot_damped_run(st):
    # modal_analysis: numpy.linalg.eig of the 2n first-order matrix (with M^-1 K,
    # M^-1 C); it returns |s|, Im s and -Re s / |s| of all 2n eigenvalues, by |s|
    wn, wd, zeta = st["asm"].modal_analysis()
    wn, wd, zeta = np.asarray(wn), np.asarray(wd), np.asarray(zeta)
    s = -zeta * wn + 1j * wd
    osc = s.imag > 1e-9 * np.max(wn)
    s = s[osc]
    return {"poles": s[np.argsort(np.abs(s))]}


def _ot_build_run(st):
    a = _ot_assembly(st["n"])
    return _bands(a.M, a.K, a.C)


def _ot_response_setup(n):
    asm = _ot_assembly(n)
    omegas = response_omegas()
    U = np.zeros((n, len(omegas)), dtype=complex)
    U[0, :] = 1.0
    return {"asm": asm, "omegas": omegas, "U": U}


def _ot_response_run(st):
    q, _ = st["asm"].ss_response(st["U"], st["omegas"])
    return {"angle": q.T}


def _ot_sweep_setup(n):
    return {"asm": _ot_assembly(n), "sweep": sweep(n), "n": n}


def _ot_sweep_run(st):
    import opentorsion as ot

    asm, n = st["asm"], st["n"]
    speeds, orders, tq = st["sweep"]
    out = np.empty((len(speeds), len(orders), n - 1), dtype=complex)
    for i, w in enumerate(speeds):
        exc = ot.PeriodicExcitation(n, orders * w)
        for s in range(tq.shape[1]):
            exc.add_sines(s, orders * w, np.abs(tq[:, s]), np.angle(tq[:, s]))
        T_vib, _ = asm.vibratory_torque(exc)
        out[i] = T_vib.T
    return {"torque": out}


# ---------------------------------------------------------------- bare kernels
def _k_scaled(n):
    """The scaled tridiagonal ``A = M^-1/2 K M^-1/2`` of the chain (diag, off-diag)."""
    J, k, _ = chain(n)
    K0 = np.zeros(n)
    K0[:-1] += k
    K0[1:] += k
    d = 1.0 / np.sqrt(J)
    return K0 * d * d, -k * d[:-1] * d[1:], d


def _k_golub_kahan(n):
    """Off-diagonal of the Golub-Kahan matrix of the chain's mass-scaled factor.

    ``K = G^T G`` with ``G`` (shafts x disks) bidiagonal, ``G[e, e] = sqrt(k_e / J_e)``
    and ``G[e, e+1] = -sqrt(k_e / J_e+1)`` after mass scaling; ``[[0, G^T], [G, 0]]``
    ordered disk, shaft, disk, ... is tridiagonal with zero diagonal and eigenvalues
    ``+-omega``.  Its bisection to full relative accuracy is the kernel whose answer
    keeps every digit of the lowest modes of a long free-free chain.
    """
    J, k, _ = chain(n)
    e = np.empty(2 * (n - 1))
    e[0::2] = np.sqrt(k / J[:-1])
    e[1::2] = -np.sqrt(k / J[1:])
    return e, 1.0 / np.sqrt(J)


_TINY = 2.0 * np.finfo(float).tiny  # LAPACK abstol for the highest relative accuracy


def _k_modes(count):
    """Floor: LAPACK stebz + stein (bisection to full relative accuracy, inverse iteration)
    on the Golub-Kahan matrix of the chain -- the answer torsion gives."""
    def setup(n):
        e, d = _k_golub_kahan(n)
        return {"e": e, "d": d, "count": count(n), "n": n}

    def run(st):
        import scipy.linalg as sla

        e, d, count, n = st["e"], st["d"], st["count"], st["n"]
        size = e.size + 1
        lo = size - (n - 1)  # smallest positive eigenvalue (one rigid-body zero)
        lam, vec = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                        select_range=(lo, lo + count - 1), tol=_TINY)
        m = min(LOW, count)
        return {"omega": lam, "shapes_low": d[:, None] * vec[0::2, :m]}

    return setup, run


def _k_hybrid_modes(count):
    """Floor for all modes: the kernel torsion's fast path runs -- MRRR (``stemr``) on the
    formed matrix for every pair, then bisection to full relative accuracy on the
    Golub-Kahan matrix for the modes with lambda < 1e-3 of the Gershgorin bound (where
    MRRR's absolute accuracy would cost relative digits)."""
    def setup(n):
        a, b, d = _k_scaled(n)
        e, _ = _k_golub_kahan(n)
        return {"a": a, "b": b, "d": d, "e": e, "count": count(n), "n": n}

    def run(st):
        import scipy.linalg as sla

        a, b, d, e, count, n = st["a"], st["b"], st["d"], st["e"], st["count"], st["n"]
        lam, w = sla.eigh_tridiagonal(a, b)
        lam, w = np.maximum(lam[1:count + 1], 0.0), w[:, 1:count + 1]
        bound = np.max(np.abs(a)) + 2.0 * np.max(np.abs(b))
        low = int(np.searchsorted(lam, 1e-3 * bound))
        omega = np.sqrt(lam)
        if low:
            size = e.size + 1
            lo = size - (n - 1)
            lb, vb = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                          select_range=(lo, lo + low - 1), tol=_TINY)
            omega = np.concatenate([lb, omega[low:]])
            w = np.concatenate([vb[0::2], w[:, low:]], axis=1)
        m = min(LOW, count)
        return {"omega": omega, "shapes_low": d[:, None] * w[:, :m]}

    return setup, run


def _k_fast_modes(count):
    """For comparison: the fastest LAPACK route, on the formed matrix A (absolute
    accuracy: MRRR ``stemr`` for all pairs, bisection ``stebz`` at the default
    tolerance for a few)."""
    def setup(n):
        a, b, d = _k_scaled(n)
        return {"a": a, "b": b, "d": d, "want": count(n) + 1}

    def run(st):
        import scipy.linalg as sla

        a, b, d, want = st["a"], st["b"], st["d"], st["want"]
        if want >= len(a):
            lam, w = sla.eigh_tridiagonal(a, b)
        else:
            lam, w = sla.eigh_tridiagonal(a, b, select="i", select_range=(0, want - 1))
        m = min(LOW + 1, len(lam))
        return {"omega": np.sqrt(np.maximum(lam[1:], 0.0)),
                "shapes_low": d[:, None] * w[:, 1:m]}

    return setup, run


def _k_build_run(st):
    import scipy.sparse as sp

    J, k, c = st["arrays"]
    K0 = np.zeros(len(J))
    K0[:-1] += k
    K0[1:] += k
    K = sp.diags([-k, K0, -k], [-1, 0, 1], format="csr")
    M = sp.diags(J, format="csr")
    C = sp.diags(c, format="csr")
    return _bands(M, K, C)


def _k_dyn_setup(n):
    J, k, c = chain(n)
    K0 = np.zeros(n)
    K0[:-1] += k
    K0[1:] += k
    return {"J": J, "k": k, "c": c, "K0": K0, "n": n}


def _gtsv_loop(st, omegas, F):
    """One LAPACK zgtsv (tridiagonal solve) per frequency: the banded floor."""
    from scipy.linalg.lapack import zgtsv

    J, k, c, K0 = st["J"], st["k"], st["c"], st["K0"]
    off = (-k).astype(complex)
    X = np.empty((len(omegas), len(J)), dtype=complex)
    for i, w in enumerate(omegas):
        diag = K0 - w * w * J + 1j * w * c
        X[i] = zgtsv(off, diag, off, F[i])[3]
    return X


def _k_response_setup(n):
    st = _k_dyn_setup(n)
    st["omegas"] = response_omegas()
    F = np.zeros((len(st["omegas"]), n), dtype=complex)
    F[:, 0] = 1.0
    st["F"] = F
    return st


def _k_response_run(st):
    return {"angle": _gtsv_loop(st, st["omegas"], st["F"])}


def _k_sweep_setup(n):
    st = _k_dyn_setup(n)
    speeds, orders, tq = sweep(n)
    st["omegas"] = (speeds[:, None] * orders[None, :]).ravel()
    F = np.zeros((len(st["omegas"]), n), dtype=complex)
    F[:, :tq.shape[1]] = np.tile(tq, (len(speeds), 1))
    st["F"] = F
    st["shape"] = (len(speeds), len(orders))
    return st


def _k_sweep_run(st):
    X = _gtsv_loop(st, st["omegas"], st["F"])
    T = st["k"] * (X[:, :-1] - X[:, 1:])
    return {"torque": T.reshape(*st["shape"], -1)}


# ---------------------------------------------------------------- the registry
def _all(n):
    return n - 1


#: job -> description, sizes (full run), quick sizes, and impl -> (setup, run)
JOBS: dict[str, dict] = {
    "modes_all": {
        "title": "Natural frequencies and modes, all modes (undamped)",
        "sizes": (10, 100, 1000), "quick": (10, 100),
        "kernel_name": "LAPACK stemr (MRRR) on the formed tridiagonal for all pairs, then "
                       "stebz + stein to full relative accuracy on the Golub-Kahan matrix "
                       "for the modes below 1e-3 of the spectral bound",
        "fast_name": "LAPACK stemr (MRRR) on the formed n x n tridiagonal, all pairs",
        "impl": {"torsion": _t_modes(lambda n: None), "opentorsion": (_ot_modes_setup,
                 _ot_modes_run), "kernel": _k_hybrid_modes(_all),
                 "fast": _k_fast_modes(_all)},
    },
    "modes_low10": {
        "title": "Natural frequencies and modes, lowest 10 (undamped)",
        "sizes": (10, 100, 1000, 100_000), "quick": (10, 100),
        "kernel_name": "LAPACK stebz + stein to full relative accuracy on the chain's "
                       "Golub-Kahan matrix, lowest 10 pairs",
        "fast_name": "LAPACK stebz (default tolerance) + stein on the formed tridiagonal",
        "impl": {"torsion": _t_modes(n_low), "opentorsion": (_ot_modes_setup, _ot_modes_run),
                 "kernel": _k_modes(n_low), "fast": _k_fast_modes(n_low)},
    },
    "damped_modes": {
        "title": "Damped complex modes, all of them (disk damping: non-proportional)",
        "sizes": (10, 100, 1000), "quick": (10, 100),
        "kernel_name": "none: no single LAPACK routine gives the complex modes of a banded "
                       "quadratic pencil (dense QZ is what openTorsion runs)",
        "impl": {"torsion": (_t_damped_setup, _t_damped_run),
                 "opentorsion": (_ot_damped_setup, _ot_damped_run)},
    },
    "response": {
        "title": "Steady-state response to one harmonic torque, 1,000 frequencies",
        "sizes": (10, 100, 1000), "quick": (10, 100),
        "kernel_name": "LAPACK zgtsv (tridiagonal solve) once per frequency",
        "impl": {"torsion": (_t_response_setup, _t_response_run),
                 "opentorsion": (_ot_response_setup, _ot_response_run),
                 "kernel": (_k_response_setup, _k_response_run)},
    },
    "vibratory_torque": {
        "title": "Vibratory shaft torque, 20 orders x 50 speeds (6 excited stations)",
        "sizes": (10, 100, 1000), "quick": (10, 100),
        "kernel_name": "LAPACK zgtsv once per (speed, order), then k * twist",
        "impl": {"torsion": (_t_sweep_setup, _t_sweep_run),
                 "opentorsion": (_ot_sweep_setup, _ot_sweep_run),
                 "kernel": (_k_sweep_setup, _k_sweep_run)},
    },
    "build": {
        "title": "Model build: API (parts from arrays) to assembled M, C, K",
        "sizes": (10, 100, 1000, 100_000), "quick": (10, 100),
        "kernel_name": "scipy.sparse.diags from the arrays (no model objects)",
        "impl": {"torsion": (_t_build_setup, _t_build_run),
                 "opentorsion": (_t_build_setup, _ot_build_run),
                 "kernel": (_t_build_setup, _k_build_run)},
    },
    "build_file": {
        "title": "Model build: TOML model file to assembled M, C, K (torsion only)",
        "sizes": (10, 100, 1000, 100_000), "quick": (10, 100),
        "kernel_name": "scipy.sparse.diags from the arrays (no file, no model objects)",
        "impl": {"torsion": (_t_build_file_setup, _t_build_file_run),
                 "kernel": (_t_build_setup, _k_build_run)},
    },
    "load": {
        "title": "Model loading: TOML file parsed and validated into a Train (no assembly)",
        "sizes": (10, 100, 1000, 100_000), "quick": (10, 100),
        "kernel_name": "tomllib.loads of the same file, values picked out (no checks, no "
                       "model objects)",
        "peer_name": "openTorsion's model build from the arrays (Disk, Shaft, Assembly): it "
                     "reads no TOML",
        "impl": {"torsion": (_t_build_file_setup, _t_load_run),
                 "opentorsion": (_t_build_setup, _ot_load_run),
                 "kernel": (_t_build_file_setup, _k_load_run)},
    },
    "time_stepping": {
        "title": "Time stepping, 1 s of a harmonic torque",
        "sizes": (), "quick": (),
        "kernel_name": "-",
        "impl": {},
    },
}

#: openTorsion holds dense n x n matrices (and inverts one per frequency): it is run
#: up to this size only.
PEER_MAX = 1000

#: Stated tolerances of the answer checks (see run.py: compare()).
TOLERANCES = {
    "omega": 1e-8,       # relative, per frequency
    "poles": 1e-8,       # relative, per complex pole (Im s > 0, rising |s|)
    "shapes_low": 1e-8,  # 1 - MAC, per mode (lowest 10)
    "M": 1e-12, "K0": 1e-12, "K1": 1e-12, "C": 1e-12,  # relative, per entry
    "J": 0.0, "c": 0.0, "k": 0.0,  # loading: the file's numbers exactly
    "angle": 1e-7,       # normwise relative, per frequency
    "torque": 1e-7,      # normwise relative, per (speed, order)
}
