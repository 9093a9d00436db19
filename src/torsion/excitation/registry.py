"""The registry of excitation source types, by their model-file ``type`` name.

Every source is a frozen dataclass with a class attribute ``type`` (its name in
``[[excitation]]``), a class attribute ``periodic`` (True for sources that are a sum
of orders of the running speed) and a method ``harmonics(system, speeds) ->
HarmonicLoad``.  Sources register themselves with :func:`register`; the file reader
and :func:`torsion.excitation.evaluate` look them up here.
"""

from __future__ import annotations

from ..errors import ModelError, did_you_mean

_REGISTRY: dict[str, type] = {}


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
    if name in _REGISTRY and _REGISTRY[name] is not cls:
        raise TypeError(f"excitation type {name!r} is registered twice")
    _REGISTRY[name] = cls
    return cls


def source_types() -> list[str]:
    """Names of every registered source type, sorted."""
    _load_builtin()
    return sorted(_REGISTRY)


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
    _load_builtin()
    try:
        return _REGISTRY[name]
    except KeyError:
        more = did_you_mean(name, _REGISTRY)
        raise ModelError(f"unknown excitation type {name!r}{more}; known types: "
                         + ", ".join(sorted(_REGISTRY))) from None


#: Modules of torsion.excitation that define (and so register) the built-in sources.
BUILTIN_MODULES = ("harmonic", "engine", "compressor", "propeller", "cardan", "electric")


def _load_builtin() -> None:
    import importlib

    for mod in BUILTIN_MODULES:
        importlib.import_module(f"{__package__}.{mod}")
