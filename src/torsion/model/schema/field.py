"""One key of a model-file table: :class:`Field`, and :class:`SourceField` (with lists)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Field:
    """One key of a model-file table.

    Parameters
    ----------
    key : str
        The key as written in the file.
    kind : str
        A unit kind of :data:`torsion.units.KINDS` (its dimension is checked: ``"8 N*m"``
        as a stiffness is refused), or ``"string"``, ``"integer"``, ``"number"``,
        ``"bool"``, ``"special"`` (read by the table's own code).
    doc : str
        What it means (the docs' "meaning" column).
    attr : str, optional
        The model attribute (default: ``key``; ``from`` is ``from_``).
    positive : bool, optional
        Require > 0.
    minimum : float, optional
        Smallest value (SI).
    maximum : float, optional
        Largest value of a plain number (default :data:`~.tables.MAX_NUMBER`).
    choices : tuple of str, optional
        Allowed strings.
    per_throw : bool, optional
        A value or a list of one value per throw.
    required : bool, optional
        For the docs of a special key the reader requires.
    type_doc : str, optional
        The docs' "type / unit" of a special key.
    default_doc : str, optional
        The docs' default of a special key.
    """

    key: str
    kind: str
    doc: str
    attr: str | None = None
    positive: bool = False
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple = ()
    per_throw: bool = False
    required: bool = False
    type_doc: str = ""
    default_doc: str = ""

    @property
    def name(self) -> str:
        """The model attribute."""
        return self.attr or ("from_" if self.key == "from" else self.key)


@dataclass(frozen=True)
class SourceField(Field):
    """A key of an excitation table (a :class:`Field` with lists).

    Parameters
    ----------
    key, kind, doc, attr, positive, minimum, maximum, choices, per_throw, required,
    type_doc, default_doc
        As for :class:`Field` (``kind`` may also be one of the list
        kinds of this module).
    length : int, optional
        A list of exactly this many values (of ``"numbers"``: at most this many).
    length_of : str, optional
        A list of as many values as the (already read) list of this key.
    missing : str, optional
        Added to the "is missing" message of a required list.
    alternative : str, optional
        The key that may stand instead of this required one (docs: not "required").
    """

    length: int | None = None
    length_of: str | None = None
    missing: str = ""
    alternative: str = ""
