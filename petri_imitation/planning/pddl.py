"""PDDL problems solved with unified-planning (the ``[planning]`` extra).

- :func:`read_pddl` parses a domain and a problem file into a unified-planning problem;
- :func:`solve` runs a one-shot planner on it (``pyperplan-opt`` by default: pyperplan's
  A* with the admissible LM-cut heuristic, so the plan is optimal; ``pyperplan`` is its
  faster satisficing search; ``fast-downward`` / ``fast-downward-opt`` when the
  ``up-fast-downward`` wheel is installed) and returns a :class:`Plan` of
  :class:`GroundAction`.

unified-planning is imported only when called (through :mod:`._up`, which makes the
pyperplan planners from their classes and defers ConfigSpace): the rest of the package
works without the extra.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import _up
from .errors import PlanningError

__all__ = ["GroundAction", "Plan", "read_pddl", "solve", "available_planners", "DEFAULT_PLANNER"]

DEFAULT_PLANNER = "pyperplan-opt"


@dataclass(frozen=True)
class GroundAction:
    """One ground action: the PDDL action's name and its objects, e.g. ``stack(a, b)``."""

    name: str
    args: tuple[str, ...] = ()

    def label(self) -> str:
        """``stack(a, b)``; ``noop`` without arguments."""
        return f"{self.name}({', '.join(self.args)})" if self.args else self.name

    def pddl(self) -> str:
        """``(stack a b)``, as planners print it."""
        return "(" + " ".join((self.name, *self.args)) + ")"

    def pnp_name(self) -> str:
        """PNP's action name: the name and objects joined by ``_`` (``stack_a_b``)."""
        return "_".join((self.name, *self.args))


@dataclass(frozen=True)
class Plan:
    """A sequential plan: its actions, the planner, whether it is proved optimal, the seconds taken."""

    actions: tuple[GroundAction, ...]
    planner: str
    optimal: bool
    seconds: float

    def __len__(self) -> int:
        return len(self.actions)

    def labels(self) -> list[str]:
        return [a.label() for a in self.actions]


def read_pddl(domain: str | os.PathLike[str], problem: str | os.PathLike[str]) -> Any:
    """The unified-planning problem of a PDDL domain and problem file.

    Raises PlanningError naming the file for a missing file or a parse error.
    """
    for path in (domain, problem):
        if not Path(path).is_file():
            raise PlanningError(f"{path}: no such PDDL file")
    reader = _up.pddl_reader()
    try:
        return reader.parse_problem(str(domain), str(problem))
    except Exception as exc:  # the reader raises pyparsing and UP errors of many kinds
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise PlanningError(f"{problem} (domain {domain}): cannot read the PDDL: {first}") from None


def available_planners() -> list[str]:
    """The one-shot planners unified-planning finds installed (e.g. ``pyperplan``, ``pyperplan-opt``)."""
    factory = _up.shortcuts().get_environment().factory
    names = []
    for name in factory.engines:
        if name.startswith(("pyperplan", "fast-downward", "enhsp", "tamer", "lpg")) and "[" not in name:
            names.append(name)
    return names


def _planner(name: str) -> Any:
    """The one-shot engine ``name``: pyperplan's from its class, any other through the factory."""
    if name in _up.PYPERPLAN:
        try:
            return _up.pyperplan_planner(name)
        except PlanningError:
            pass  # up-pyperplan is absent: say so below, with what is installed
    names = available_planners()
    if name not in names:
        raise PlanningError(f"planner {name!r} is not installed; installed: {', '.join(names) or 'none'}")
    return _up.shortcuts().OneshotPlanner(name=name)


def solve(problem: Any, planner: str = DEFAULT_PLANNER, *, max_seconds: float | None = None) -> Plan:
    """A plan for a unified-planning ``problem`` by the one-shot ``planner``.

    Raises PlanningError for an unknown planner, an unsolvable problem or a timeout.
    """
    made = _planner(planner)
    from unified_planning.engines import PlanGenerationResultStatus as Status

    start = time.perf_counter()
    with made as engine:
        result = engine.solve(problem, timeout=max_seconds) if max_seconds is not None else engine.solve(problem)
    seconds = time.perf_counter() - start
    if result.status == Status.TIMEOUT:
        raise PlanningError(f"planner {planner} stopped at its {max_seconds} s limit without a plan")
    if result.plan is None:
        raise PlanningError(f"planner {planner} found no plan: {result.status.name.lower()}")
    actions = tuple(GroundAction(a.action.name, tuple(str(p) for p in a.actual_parameters))
                    for a in result.plan.actions)
    optimal = result.status == Status.SOLVED_OPTIMALLY or planner.endswith("-opt")
    return Plan(actions, planner, optimal, seconds)
