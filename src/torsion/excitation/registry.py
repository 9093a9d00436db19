"""The registry of excitation source types, by their model-file ``type`` name.

Every source is a frozen dataclass with a class attribute ``type`` (its name in
``[[excitation]]``), a class attribute ``periodic`` (True for sources that are a sum
of orders of the running speed) and a method ``harmonics(system, speeds) ->
HarmonicLoad``.  Sources register themselves with :func:`register`; the model-file
translation (:mod:`torsion.io.excitation_file`) adds the reader and writer of each type
to the same entry with :func:`register_file_format`.  This is the one table of source
types: :func:`torsion.excitation.evaluate`, the file reader and writer all look them up
here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..errors import ModelError, did_you_mean


@dataclass
class SourceType:
    """One registered source type.

    Attributes
    ----------
    cls : type
        The source class.
    read : callable or None
        ``read(table, base_dir) -> source``: the ``[[excitation]]`` table as a source.
    write : callable or None
        ``write(source) -> dict``: the source's fields as its ``[[excitation]]`` table.
    """

    cls: type
    read: Any = None
    write: Any = None


_REGISTRY: dict[str, SourceType] = {}


def register(cls: type) -> type:
    """Class decorator: register an excitation source class under ``cls.type``.

    Parameters
    ----------
    cls : type
        A source class with a string class attribute ``type``.

    Returns
    -------
    type
        ``cls`` unchanged.
    """
    name = getattr(cls, "type", None)
    if not isinstance(name, str) or not name:
        raise TypeError(f"{cls.__name__} needs a class attribute 'type'")
    if name in _REGISTRY and _REGISTRY[name].cls is not cls:
        raise TypeError(f"excitation type {name!r} is registered twice")
    _REGISTRY.setdefault(name, SourceType(cls))
    return cls


def register_file_format(name: str, read, write) -> None:
    """Add the model-file reader and writer of a registered source type.

    Parameters
    ----------
    name : str
        The ``type`` name (its class registered with :func:`register`).
    read : callable
        ``read(table, base_dir) -> source``.
    write : callable
        ``write(source) -> dict`` (the table, values as quantity strings in SI).
    """
    entry = _REGISTRY.get(name)
    if entry is None:
        raise TypeError(f"excitation type {name!r} has no registered class")
    entry.read, entry.write = read, write


def source_types() -> list[str]:
    """Names of every registered source type, sorted.

    Returns
    -------
    list of str
    """
    _load_builtin()
    return sorted(_REGISTRY)


def source_entry(name: str) -> SourceType:
    """The registry entry of type ``name`` (class, file reader and writer).

    Parameters
    ----------
    name : str
        A ``type`` name, e.g. ``"harmonic"`` or ``"engine"``.

    Returns
    -------
    SourceType

    Raises
    ------
    ModelError
        For an unknown name, with the closest valid one suggested.
    """
    _load_builtin()
    try:
        return _REGISTRY[name]
    except KeyError:
        more = did_you_mean(name, _REGISTRY)
        raise ModelError(f"unknown excitation type {name!r}{more}; known types: "
                         + ", ".join(sorted(_REGISTRY))) from None


def source_class(name: str) -> type:
    """The source class registered as ``name``.

    Parameters
    ----------
    name : str
        A ``type`` name, e.g. ``"harmonic"`` or ``"engine"``.

    Returns
    -------
    type

    Raises
    ------
    ModelError
        For an unknown name, with the closest valid one suggested.
    """
    return source_entry(name).cls


#: Modules of torsion.excitation that define (and so register) the built-in sources.
BUILTIN_MODULES = ("harmonic", "engine", "compressor", "propeller", "cardan", "electric")


def _load_builtin() -> None:
    import importlib

    for mod in BUILTIN_MODULES:
        importlib.import_module(f"{__package__}.{mod}")
