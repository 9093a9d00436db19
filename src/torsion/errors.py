"""Exception classes of torsion.

Every error a user can cause by bad input is a :class:`TorsionError`.  The command
line turns it into a single line on stderr and exit code 2.  Each class also
subclasses the built-in exception that fits, so ``except ValueError`` still works.
"""

from __future__ import annotations


class TorsionError(Exception):
    """Base class of all errors raised for bad input or an impossible request."""


class ModelError(TorsionError, ValueError):
    """The model is malformed: a bad value, a missing part, a bad connection."""


class ModelFileError(ModelError):
    """A model file cannot be read: TOML syntax, unknown keys, wrong types."""


class UnitError(ModelError):
    """A quantity has the wrong dimension or cannot be parsed."""


class TopologyError(ModelError):
    """The train is not a tree: a closed loop, or parts not connected to the rest."""


class AnalysisError(TorsionError, RuntimeError):
    """An analysis cannot be carried out on this model (e.g. no elastic mode)."""


def did_you_mean(word, choices, cutoff: float = 0.6) -> str:
    """The did-you-mean tail of a message: ``" (did you mean 'x'?)"`` or ``""``.

    Parameters
    ----------
    word : object
        What was given (compared as a string).
    choices : iterable of str
        The valid values.
    cutoff : float, optional
        Similarity a suggestion needs (:func:`difflib.get_close_matches`).

    Returns
    -------
    str
        The closest valid value in the message's wording, or an empty string.

    Examples
    --------
    >>> did_you_mean("enigne", ["engine", "harmonic"])
    " (did you mean 'engine'?)"
    """
    import difflib

    hint = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1,
                                     cutoff=cutoff)
    return f" (did you mean {hint[0]!r}?)" if hint else ""


def located(table: str):
    """Decorate a component's ``__post_init__``: its errors name the component and key.

    A :class:`~torsion.errors.ModelError` raised inside gets the text
    ``"<table> 'NAME', key 'KEY': what"``; ``bare`` (the what) and ``key`` stay on it so
    a file reader can put its own location (file:line, table) in front instead.

    Parameters
    ----------
    table : str
        The component's model-file table (``"crank"`` ...).

    Returns
    -------
    callable
    """
    import functools

    def wrap(fn):
        @functools.wraps(fn)
        def post_init(self):
            try:
                fn(self)
            except ModelError as exc:
                if getattr(exc, "bare", None) is not None:
                    raise
                key = getattr(exc, "key", None)
                where = f"{table} {getattr(self, 'name', '?')!r}" + (
                    f", key {key!r}" if key else "")
                new = ModelError(f"{where}: {exc}")
                new.key, new.bare = key, str(exc)
                raise new from None

        return post_init

    return wrap
