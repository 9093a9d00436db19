"""Free-vibration methods by name: a small registry used by ``torsion modes --method``."""

from __future__ import annotations

from ..errors import AnalysisError


def modes_by(method: str, system, count: int | None = None, *, damped: bool | None = None):
    """Natural modes by ``method`` ("eigen", "holzer" or "tmm").

    Parameters
    ----------
    method : str
        The method's name.
    system : System
        The assembled system.
    count : int, optional
        Number of lowest elastic modes.
    damped : bool, optional
        Compute complex modes for the damping ratios (default: as
        :func:`~torsion.analysis.modal.natural_modes`); ``False`` gives the modal
        approximation without the dense complex eigenproblem.

    Returns
    -------
    ModeResult
    """
    if method == "eigen":
        from .modal import natural_modes

        return natural_modes(system, count=count, damped=damped)
    if method == "holzer":
        from .holzer import holzer_modes

        return holzer_modes(system, count=count, damped=damped)
    if method == "tmm":
        from .tmm import tmm_modes

        return tmm_modes(system, count=count, damped=damped)
    raise AnalysisError(f"method {method!r} is not available yet")
