"""What the damping keys of one shaft say (:class:`ShaftDamping`): a constant
coefficient, a ratio law and a frequency table or Maxwell element, from the keys by
:meth:`ShaftDamping.from_keys` (the laws themselves are in :mod:`torsion.model.damping`)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import AnalysisError, ModelError
from .damping import LAW_KINDS, DampingLaw, DynamicTable, MaxwellElement, _bad

#: The frequency-table damping keys of a ``[[shaft]]`` and the law each gives.
TABLE_LAWS = {f"table_{k}": k for k in LAW_KINDS}


@dataclass(frozen=True)
class ShaftDamping:
    """What the damping keys of one shaft (or coupling) say.

    Attributes
    ----------
    coefficient : float
        Constant viscous coefficient for the assembled damping matrix, N*m*s/rad (a
        ratio law with a fixed reference frequency is resolved into it).
    law : DampingLaw or None
        The ratio law as given (kept for saving and for frequency-dependent use).
    table : DynamicTable, MaxwellElement or None
        Frequency-dependent stiffness/damping.
    """

    coefficient: float = 0.0
    law: DampingLaw | None = None
    table: DynamicTable | MaxwellElement | None = None

    @property
    def is_zero(self) -> bool:
        """True if the element has no damping of any kind."""
        law_zero = self.law is None or self.law.eta == 0
        tab_zero = self.table is None or getattr(self.table, "damping_kind", 1) is None
        return self.coefficient == 0 and law_zero and tab_zero

    def shared(self) -> dict:
        """The damping of a shaft of elements (:class:`~torsion.model.geometry.GeometricShaft`),
        which shares it in proportion to their stiffness: ``{"damping": c}`` or
        ``{"damping_law": law}``; a frequency table or Maxwell element is refused.

        Returns
        -------
        dict
            Keyword arguments of the shaft.
        """
        if self.table is not None:
            raise _bad("frequency-dependent damping (a law at the excitation frequency, a "
                       "table or a Maxwell element) is only read for a [[shaft]] with an "
                       "explicit 'stiffness'; here give 'damping' or the law with a "
                       "'damping_frequency'", "table_frequency" if isinstance(
                           self.table, DynamicTable) else "maxwell_stiffness")
        return {"damping": self.coefficient} if self.law is None else {"damping_law": self.law}

    @classmethod
    def from_keys(cls, stiffness: float, name: str = "shaft", **keys) -> ShaftDamping:
        """The damping of a shaft from its model-file keys (SI values).

        Parameters
        ----------
        stiffness : float
            Its nominal stiffness, N*m/rad (for a law at a fixed frequency).
        name : str, optional
            The shaft's name, for messages.
        **keys
            ``damping`` (N*m*s/rad) or one ratio law (``relative_damping``,
            ``dynamic_magnifier``, ``loss_factor``) with ``damping_frequency`` (rad/s;
            absent or ``"excitation"``: the excitation frequency); a table ``table_frequency`` with
            ``table_stiffness`` and/or one ``table_*`` damping (:data:`TABLE_LAWS`); or
            a Maxwell element ``maxwell_stiffness`` with ``maxwell_damping``.

        Returns
        -------
        ShaftDamping
        """
        law = next((k for k in LAW_KINDS if keys.get(k) is not None), None)
        table = None
        if keys.get("table_frequency") is not None:
            tab = next((k for k in TABLE_LAWS if keys.get(k) is not None), None)
            try:
                table = DynamicTable(keys["table_frequency"], keys.get("table_stiffness"),
                                     TABLE_LAWS.get(tab), keys.get(tab))
            except ModelError as exc:
                raise _bad(str(exc), "table_frequency") from None
        elif keys.get("maxwell_stiffness") is not None:
            table = MaxwellElement(keys["maxwell_stiffness"], keys["maxwell_damping"])
        freq = keys.get("damping_frequency")
        freq = None if freq == "excitation" else freq
        if freq is not None and law in (None, "damping"):
            raise _bad("is only used with 'relative_damping', 'dynamic_magnifier' or "
                       "'loss_factor' (a damping coefficient needs no frequency)",
                       "damping_frequency")
        if law in (None, "damping"):
            return cls(keys.get("damping") or 0.0, None, table)
        try:
            ratio = DampingLaw(law, keys[law], freq)
        except ModelError as exc:
            raise _bad(str(exc), law) from None
        if freq is None:
            return cls(0.0, ratio, table)
        k_ref = stiffness
        if isinstance(table, DynamicTable) and table.stiffness is not None:
            try:
                k_ref = float(table.dynamic([freq], stiffness, name)[0][0])
            except AnalysisError as exc:
                raise _bad(str(exc), "damping_frequency") from None
        return cls(ratio.coefficient(k_ref), ratio, table)
