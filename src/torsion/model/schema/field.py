"""One key of a model-file table: :class:`Field`, :class:`SourceField` (with lists), and
:class:`Rule`, a rule between the keys of one table."""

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
        Allowed strings (of a quantity key: words it may hold instead of a value).
    per_throw : bool, optional
        A value or a list of one value per throw.
    listed : bool, optional
        A value or a list of values (which of them: the model's check).
    required : bool, optional
        For the docs of a special key the reader requires.
    type_doc : str, optional
        The docs' "type / unit" of a special key.
    default_doc : str, optional
        The docs' default of a special key.
    fields : tuple of Field, optional
        The keys of a nested table: ``kind = "table"`` (``key = {...}``) or
        ``"table[]"`` (``key = [{...}, ...]``).
    make : callable, optional
        What a nested table's keys make (a class, called with them; its instances give
        them back as attributes for saving); None: the keyword arguments themselves.
    rules : tuple of Rule, optional
        Rules between a nested table's keys.
    least, most : int, optional
        Fewest and most tables of a ``"table[]"`` (default: at least one).
    single : bool, optional
        A ``"table[]"`` may also be one table.
    same_as : str, optional
        The attribute an absent key takes (not written when equal to it).
    header : bool, optional
        A ``"table[]"`` written as ``[[table.key]]`` tables: each read at its header line.
    shared : bool, optional
        A key of such a table that the table holding them may give for all (the file
        holds it here or there).
    always : bool, optional
        Written even at the class default.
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
    listed: bool = False
    required: bool = False
    type_doc: str = ""
    default_doc: str = ""
    fields: tuple = ()
    make: object = None
    rules: tuple = ()
    least: int = 1
    most: int | None = None
    single: bool = False
    same_as: str | None = None
    header: bool = False
    shared: bool = False
    always: bool = False

    @property
    def name(self) -> str:
        """The model attribute."""
        return self.attr or ("from_" if self.key == "from" else self.key)


@dataclass(frozen=True)
class SourceField(Field):
    """A key of an excitation table (a :class:`Field` with lists).

    Parameters
    ----------
    key, kind, doc, attr, positive, minimum, maximum, choices, per_throw, listed, required,
    type_doc, default_doc, fields, make, rules, least, most, single, same_as, header,
    shared, always
        As for :class:`Field`; ``kind`` may also be ``"names"`` (station names; one
        string is a list of one), ``"numbers"`` / ``"integers"`` (a non-empty list of
        plain numbers), ``"KIND[]"`` (quantities, of a fixed ``length`` or as many as
        another key's list, ``length_of``), ``"(KIND, KIND)"`` (one value of each
        kind), ``"hz"`` (a frequency with its unit, kept in Hz) or ``"torques"``
        (torques, or fractions of the table's ``rated_torque``).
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


@dataclass(frozen=True)
class Rule:
    """A rule between the keys of one table, checked before its keys are read.

    Parameters
    ----------
    kind : str
        ``"one_of"``: at most one of ``keys``; ``"exactly_one"``: one of them, no more;
        ``"together"``: all of them or none; ``"requires"``: ``keys[0]`` needs every one
        of ``keys[1:]``; ``"excludes"``: ``keys[0]`` not with any of ``keys[1:]``.
    keys : tuple of str
        The keys.
    message : str, optional
        The error (``"one_of"``/``"together"``: added to the standard message).
    at : str, optional
        The key the error is placed at (default: the offending key).
    """

    kind: str
    keys: tuple
    message: str = ""
    at: str | None = None
