"""Compiled (numba) column passes over large mode-shape arrays for
:func:`torsion.analysis.modal_result.mode_result` and the modal damping approximation of
:func:`torsion.analysis.modal.natural_modes`.

For all modes of a long chain the shapes are ``n x n`` numbers (10^8 at 10,000 stations),
and each numpy expression over them (``abs``, the scaling, ``shapes**2``, ``B @ shapes``,
``C @ q``) is a pass through memory with an ``n x n`` temporary.  Here each mode (a
contiguous column of a Fortran-ordered array) is done in one loop: its largest entry, its
scaling in place and its modal inertia; the element twists ``B @ shapes``; the quadratic
forms ``diag(X^T A X)``.  The arithmetic is that of the numpy expressions (the same
divisions; the sums in another order, so they agree to rounding).

:func:`use_kernel` says whether to take these paths: numba importable, not switched off by
``TORSION_NO_NUMBA=1``, and an array large enough (``_MIN_SIZE`` numbers, 2^24: all modes
of more than 4,096 stations) for the passes to repay numba's import -- smaller models keep
the numpy expressions and never import numba.
"""

from __future__ import annotations

import numpy as np

from .._numba import switched_off

# numbers in the shapes from which the compiled passes are used: importing numba and
# loading the cached kernels costs ~0.5-1 s of CPU once per process, what the passes save
# on ~10^7 numbers (all modes of ~4,000 stations); below, the numpy expressions
_MIN_SIZE = 1 << 24


def use_kernel(a: np.ndarray) -> bool:
    """Whether the compiled passes apply to ``a``.

    Parameters
    ----------
    a : numpy.ndarray
        Shapes (stations or coordinates x modes).

    Returns
    -------
    bool
        True if ``a`` is 2-D, Fortran-ordered float64 with at least ``_MIN_SIZE``
        numbers, and numba imports (not switched off by ``TORSION_NO_NUMBA=1``).
    """
    if a.ndim != 2 or a.size < _MIN_SIZE or a.dtype != np.float64 \
            or not a.flags.f_contiguous:
        return False
    if switched_off():
        return False
    return _kernels() is not None


_CACHE: dict = {}


def _kernels():
    """The compiled functions (built on first use), or ``None`` without numba."""
    if "k" in _CACHE:
        return _CACHE["k"]
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a dependency
        _CACHE["k"] = None
        return None
    jit = numba.njit(cache=True, nogil=True)
    _CACHE["k"] = (jit(_scale_columns), jit(_ell_columns), jit(_quad_columns))
    return _CACHE["k"]


# ----------------------------------------------------------------- pure-Python bodies
def _scale_columns(theta, ref, J, mass, big):   # pragma: no cover - compiled
    """Each column of ``theta`` divided in place by its entry at ``ref`` (or, where that
    is within 1 % of a node, by its largest-magnitude entry, the first one on ties);
    ``big``: each column's largest magnitude (0: the column is left as it is);
    ``mass``: ``sum J theta^2`` of the scaled column."""
    n, k = theta.shape
    for j in range(k):
        b = 0.0
        at = 0
        for i in range(n):
            a = abs(theta[i, j])
            if a > b:
                b = a
                at = i
        big[j] = b
        if b == 0.0:
            mass[j] = 0.0
            continue
        s = theta[ref, j]
        if not abs(s) > 0.01 * b:
            s = theta[at, j]
        m = 0.0
        for i in range(n):
            v = theta[i, j] / s
            theta[i, j] = v
            m += J[i] * v * v
        mass[j] = m


def _ell_columns(idx, val, X, out):   # pragma: no cover - compiled
    """``out = A @ X`` for ``A`` in ELL form (``idx``, ``val``: (rows, width), each row's
    entries in their CSR order, padded with zeros) and Fortran-ordered ``X``, ``out``."""
    m, w = idx.shape
    k = X.shape[1]
    for j in range(k):
        for r in range(m):
            s = 0.0
            for p in range(w):
                s += val[r, p] * X[idx[r, p], j]
            out[r, j] = s


def _quad_columns(idx, val, X, out):   # pragma: no cover - compiled
    """``out[j] = X[:, j] @ A @ X[:, j]`` for a square ``A`` in ELL form (as
    :func:`_ell_columns`) and Fortran-ordered ``X``."""
    m, w = idx.shape
    k = X.shape[1]
    for j in range(k):
        t = 0.0
        for r in range(m):
            s = 0.0
            for p in range(w):
                s += val[r, p] * X[idx[r, p], j]
            t += X[r, j] * s
        out[j] = t


def _ell(A):
    """``A`` (sparse) in ELL form: ``(idx, val)`` of shape (rows, most entries in a row),
    each row's stored entries in their CSR order, then padding (index 0,
    value 0: adds an exact zero to the row's sum)."""
    A = A.tocsr()
    m = A.shape[0]
    counts = np.diff(A.indptr)
    w = max(int(counts.max(initial=0)), 1)
    idx = np.zeros((m, w), dtype=np.int64)
    val = np.zeros((m, w))
    rows = np.repeat(np.arange(m), counts)
    pos = np.arange(A.indptr[-1]) - np.repeat(A.indptr[:-1], counts)
    idx[rows, pos] = A.indices
    val[rows, pos] = A.data
    return idx, val


# ----------------------------------------------------------------- wrappers
def scale_columns(theta: np.ndarray, ref: int, J: np.ndarray):
    """Scale the columns of ``theta`` in place (see :func:`_scale_columns`).

    Parameters
    ----------
    theta : numpy.ndarray, shape (n_stations, n_modes)
        Station shapes, Fortran-ordered float64; overwritten with the scaled shapes.
    ref : int
        Index of the reference station.
    J : numpy.ndarray, shape (n_stations,)
        Station inertias, kg*m^2.

    Returns
    -------
    big, mass : numpy.ndarray, shape (n_modes,)
        Each column's largest magnitude before scaling (0: left unscaled) and its modal
        inertia ``sum J theta^2`` after.
    """
    k = theta.shape[1]
    big, mass = np.empty(k), np.empty(k)
    _kernels()[0](theta, int(ref), np.ascontiguousarray(J, float), mass, big)
    return big, mass


def csr_columns(A, X: np.ndarray) -> np.ndarray:
    """``A @ X`` without a copy of ``X``.

    Parameters
    ----------
    A : scipy.sparse matrix, shape (m, n)
        Any sparse format.
    X : numpy.ndarray, shape (n, k)
        Fortran-ordered float64.

    Returns
    -------
    numpy.ndarray, shape (m, k)
        Fortran-ordered; each entry summed in the order of ``A``'s CSR entries.
    """
    idx, val = _ell(A)
    out = np.empty((idx.shape[0], X.shape[1]), order="F")
    _kernels()[1](idx, val, X, out)
    return out


def quad_columns(A, X: np.ndarray) -> np.ndarray:
    """``diag(X^T A X)`` without forming ``A @ X``.

    Parameters
    ----------
    A : scipy.sparse matrix, shape (n, n)
        Any sparse format.
    X : numpy.ndarray, shape (n, k)
        Fortran-ordered float64.

    Returns
    -------
    numpy.ndarray, shape (k,)
        ``X[:, j] @ A @ X[:, j]`` of every column.
    """
    idx, val = _ell(A)
    out = np.empty(X.shape[1])
    _kernels()[2](idx, val, X, out)
    return out
