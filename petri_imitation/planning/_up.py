"""The parts of unified-planning a plan uses, imported when a plan is made.

unified-planning's engine interface (and up-pyperplan's engines) import ConfigSpace at
module level only to name the type of ``get_configuration_space``, and ConfigSpace imports
``scipy.stats``: about 1 s of CPU before any planner runs. While those modules are imported
here, ``ConfigSpace`` is a stand-in whose ``ConfigurationSpace`` imports the real package
when first called; the stand-in leaves ``sys.modules`` at once, so any other ``import
ConfigSpace`` gets the real one. Where ConfigSpace is already imported, it is used as is.

The default planners (``pyperplan``, ``pyperplan-opt``) and the grounder are made from their
classes, set up as unified-planning's factory sets them up; other planners are asked of the
factory by name. (unified-planning still makes its factory, which imports every installed
engine, when its environment is first made: by the PDDL reader.)
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TypeVar

from .errors import PlanningError

__all__ = ["PYPERPLAN", "pddl_reader", "pyperplan_planner", "grounder", "shortcuts"]

#: The planners made from up-pyperplan's classes: name -> class in ``up_pyperplan.engine``.
PYPERPLAN = {"pyperplan": "EngineImpl", "pyperplan-opt": "OptEngineImpl"}

_INSTALL = "planning needs unified-planning and up-pyperplan: pip install 'petri-imitation[planning]'"
_CONFIGSPACE = "ConfigSpace"
T = TypeVar("T")


def _configuration_space(*args: Any, **kwargs: Any) -> Any:
    """A real ``ConfigSpace.ConfigurationSpace(*args, **kwargs)`` (imports ConfigSpace)."""
    if getattr(sys.modules.get(_CONFIGSPACE), "__deferred__", False):
        del sys.modules[_CONFIGSPACE]
    return importlib.import_module(_CONFIGSPACE).ConfigurationSpace(*args, **kwargs)


@contextmanager
def _configspace_deferred() -> Iterator[None]:
    """Within: ``from ConfigSpace import ConfigurationSpace`` gives :func:`_configuration_space`."""
    if _CONFIGSPACE in sys.modules:
        yield
        return
    stand_in = types.ModuleType(_CONFIGSPACE, "stands in for ConfigSpace while unified-planning imports")
    stand_in.__deferred__ = True  # type: ignore[attr-defined]
    stand_in.ConfigurationSpace = _configuration_space  # type: ignore[attr-defined]
    sys.modules[_CONFIGSPACE] = stand_in
    try:
        yield
    finally:
        if sys.modules.get(_CONFIGSPACE) is stand_in:
            del sys.modules[_CONFIGSPACE]


def _made(make: Callable[[], T]) -> T:
    """``make()`` with ConfigSpace deferred; should the stand-in not do (a version of
    unified-planning that imports more of ConfigSpace), again with the real package."""
    try:
        with _configspace_deferred():
            return make()
    except ImportError:
        pass
    try:
        return make()
    except ImportError:
        raise PlanningError(_INSTALL) from None


def pddl_reader() -> Any:
    """A new ``unified_planning.io.PDDLReader`` (the first makes unified-planning's environment)."""
    return _made(lambda: importlib.import_module("unified_planning.io").PDDLReader())


def pyperplan_planner(name: str) -> Any:
    """The one-shot planner ``name`` (a key of :data:`PYPERPLAN`), as the factory sets it up."""
    engine = _made(lambda: getattr(importlib.import_module("up_pyperplan.engine"), PYPERPLAN[name])())
    engine.error_on_failed_checks = False  # the factory's setting for an engine asked by name
    return engine


def grounder() -> Any:
    """unified-planning's own grounder (the factory's ``up_grounder``), grounding by default."""
    engine = _made(lambda: importlib.import_module("unified_planning.engines.compilers.grounder").Grounder())
    engine.default = importlib.import_module("unified_planning.engines").CompilationKind.GROUNDING
    engine.error_on_failed_checks = False
    return engine


def shortcuts() -> Any:
    """``unified_planning.shortcuts``, the factory's front, with the planners' banners off."""
    def make() -> Any:
        module = importlib.import_module("unified_planning.shortcuts")
        module.get_environment().credits_stream = None
        return module

    return _made(make)
