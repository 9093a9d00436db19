"""The examples in the docstrings of every torsion module run and pass.

Every module of the package is collected (``pkgutil.walk_packages``), so a module that
gains a docstring example is tested without being listed here.  Each example is its
own check: its printed result is compared by doctest with what the docstring shows.
"""

import doctest
import importlib
import pkgutil

import pytest

import torsion

MODULES = sorted(m.name for m in pkgutil.walk_packages(torsion.__path__, "torsion.")
                 if m.name != "torsion.__main__")  # importing it runs the command


def _with_examples(name: str) -> bool:
    module = importlib.import_module(name)
    return bool(doctest.DocTestFinder().find(module)) and any(
        t.examples for t in doctest.DocTestFinder().find(module))


def test_modules_with_examples_are_found():
    """The collection is not empty: it finds the modules known to hold examples."""
    found = {m for m in MODULES if _with_examples(m)}
    assert {"torsion.units", "torsion.analysis.modal", "torsion.model.geometry"} <= found


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0, f"{result.failed} docstring example(s) failed in {name}"
