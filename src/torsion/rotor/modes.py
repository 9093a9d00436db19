"""Lateral modes of a rotor at a speed, with forward and backward whirl (issue 14).

The eigenvalues of the first-order form of ``M q'' + (C + Omega G) q' + K q = 0``
(state ``[q, q']``) by dense QZ.  Each pair of complex eigenvalues gives one mode; its
frequency is the imaginary part over 2 pi (the damped natural frequency).  The whirl is
the sense of the orbit of the geometric centre: with ``x = Re(X e^{i w t})`` and
``y = Re(Y e^{i w t})`` a node whirls forward (with the spin, +z) when
``Im(conj(X) Y) < 0``, i.e. when its forward circular part ``(X + iY)/2`` is larger
than its backward part ``(conj X + i conj Y)/2``.  A mode is ``forward`` or
``backward`` by the sum of ``|f|^2 - |b|^2`` over every node (the disk alone would not
do: a disk at a node of the mode, such as a mid-span disk in a conical mode, does not
move), ``planar`` when that sum is below 1e-6 of ``|f|^2 + |b|^2``
(a straight-line orbit, e.g. at zero speed on anisotropic bearings).  A double
frequency (within 1e-5: an isotropic rotor at zero speed, with rounding) has an
eigenspace that holds any mix of the two whirls: it is resolved into its backward and
its forward circular mode (the smallest singular vectors of the forward and the
backward parts), listed in that order.  Very stiff bearings on a nearly massless shaft
(stiffness ratios above ~1e9) cost digits in the lowest frequencies (QZ rounding).

Roots with a damping ratio of ``1/sqrt(2)`` or more are left out by default
(``heavily_damped=True`` keeps them): such a root has no resonance peak (a single mode's
receptance ``1/sqrt((1 - r^2)^2 + (2 zeta r)^2)`` falls monotonically with ``r`` once
``zeta >= 1/sqrt(2)``), so it is no natural frequency an engineer separates from, and
no critical speed.  Damped bearing housings and the rings of a broadband damper give
several of them, often with a damped frequency (the imaginary part) of a fraction of a
hertz, which would otherwise be the "lowest modes" of the table and of the Campbell
diagram.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from .assembly import LateralSystem, assemble
from .parts import LateralRotor

#: Damping ratio from which a root has no resonance peak (left out of modes and Campbell).
RESONANT_ZETA = 1 / math.sqrt(2)


def _eig(sys: LateralSystem, speed: float, heavily_damped: bool = False):
    """Eigenvalues with a positive imaginary part (and their ``q`` parts), by damped
    frequency; without ``heavily_damped``, only those with ``zeta < 1/sqrt(2)``."""
    n = sys.M.shape[0]
    Z, eye = np.zeros((n, n)), np.eye(n)
    A = np.block([[Z, eye], [-sys.K, -(sys.C + speed * sys.G)]])
    B = np.block([[eye, Z], [Z, sys.M]])
    lam, vec = scipy.linalg.eig(A, B)
    keep = np.isfinite(lam) & (lam.imag > 1e-9 * np.abs(lam))
    if not heavily_damped:
        keep &= -lam.real < RESONANT_ZETA * np.abs(lam)
    lam, vec = lam[keep], vec[:n, keep]
    order = np.argsort(lam.imag)
    return lam[order], vec[:, order]


def _parts(vec: np.ndarray, nodes):
    X, Y = vec[4 * nodes], vec[4 * nodes + 1]
    return X + 1j * Y, X - 1j * Y  # forward part, conj of the backward part (x 2)


def _circular_pairs(lam, vec, nodes):
    """Resolve each double frequency into its backward and forward circular modes."""
    vec = vec.copy()
    i = 0
    while i + 1 < lam.size:
        if abs(lam[i + 1].imag - lam[i].imag) <= 1e-5 * abs(lam[i].imag):
            V = vec[:, i:i + 2]
            F, B = _parts(V, nodes)
            cb = np.linalg.svd(F)[2][-1].conj()  # least forward part: backward mode
            cf = np.linalg.svd(B)[2][-1].conj()  # least backward part: forward mode
            vec[:, i], vec[:, i + 1] = V @ cb, V @ cf
            i += 2
        else:
            i += 1
    return vec


def _whirl(vec: np.ndarray, nodes) -> list:
    F, B = _parts(vec, nodes)
    f2, b2 = np.sum(np.abs(F) ** 2, axis=0), np.sum(np.abs(B) ** 2, axis=0)
    s = f2 - b2
    return ["planar" if abs(x) < 1e-6 * t else "forward" if x > 0 else "backward"
            for x, t in zip(s, f2 + b2, strict=True)]


def lateral_modes(rotor: LateralRotor, speed: float = 0.0, count: int | None = None,
                  heavily_damped: bool = False):
    """Lateral natural frequencies and whirl of a rotor at a speed.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    speed : float, optional
        Spin speed Omega, rad/s (about +z).
    count : int, optional
        Number of lowest modes (default all).
    heavily_damped : bool, optional
        Also list the roots with a damping ratio of ``1/sqrt(2)`` or more, which have
        no resonance peak (left out by default; see the module's text).

    Returns
    -------
    list of dict
        ``{"frequency_hz", "whirl", "damping_ratio"}`` per mode, lowest first; ``whirl``
        is ``"forward"``, ``"backward"`` or ``"planar"``.
    """
    sys = assemble(rotor)
    lam, vec = _eig(sys, speed, heavily_damped)
    if count is not None:
        lam, vec = lam[:count], vec[:, :count]
    nodes = np.arange(len(sys.node_z))
    sense = _whirl(_circular_pairs(lam, vec, nodes), nodes)
    out = []
    for lm, s in zip(lam, sense, strict=True):
        out.append({"frequency_hz": float(lm.imag / (2 * math.pi)),
                    "whirl": s,
                    "damping_ratio": float(-lm.real / abs(lm))})
    return out


def lateral_campbell(rotor: LateralRotor, speeds, count: int = 6) -> dict:
    """Whirl frequencies of the lowest lateral modes against spin speed.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    speeds : array_like
        Spin speeds, rad/s.
    count : int, optional
        Number of lowest modes at each speed.

    Returns
    -------
    dict
        ``speed_rad_s`` (n,), ``frequency_hz`` (n, count) and ``whirl`` (n lists of
        count labels); missing modes (fewer than count) are NaN and ``""``.
    """
    speeds = np.asarray(speeds, dtype=float)
    f = np.full((speeds.size, count), np.nan)
    whirl = []
    for i, s in enumerate(speeds):
        modes = lateral_modes(rotor, float(s), count)
        f[i, :len(modes)] = [m["frequency_hz"] for m in modes]
        whirl.append([m["whirl"] for m in modes] + [""] * (count - len(modes)))
    return {"speed_rad_s": speeds, "frequency_hz": f, "whirl": whirl}
