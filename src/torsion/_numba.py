"""The one switch of the compiled (numba) kernels.

``TORSION_NO_NUMBA`` set to anything but ``""`` or ``"0"`` switches every compiled
kernel off: the numpy paths run instead (the tests compare the two).
"""

from __future__ import annotations

import os


def switched_off() -> bool:
    """True if ``TORSION_NO_NUMBA`` asks for the numpy paths.

    Returns
    -------
    bool
    """
    return os.environ.get("TORSION_NO_NUMBA", "") not in ("", "0")
