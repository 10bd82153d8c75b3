"""From files to a written plan net: what ``petri-imitation plan`` does, as functions.

:func:`plan_from_pddl` reads a domain and a problem, solves it, grounds it and builds the
net of the chosen ``form``:

- ``"task"``: the task net of object states (block-stacking domains, :mod:`.tasknet`);
- ``"facts"``: the plan's actions over ground-fact places (:func:`~.factnet.plan_net`);
- ``"domain"``: every ground action (:func:`~.factnet.domain_net`), whose shortest firing
  sequence to the goal is an optimal plan;
- ``"pnp"``: PNP's own form with the plan's facts as its world (:mod:`.pnpnet`);
- ``"auto"``: ``"task"`` for a block-stacking domain, else ``"facts"``.

:func:`plan_from_file` reads a PNPgen plan file into a PNP net. :func:`write_planned` writes
the result: a task net with :func:`petri_imitation.task.persist.save_task_net`, a PNP net as
JARP PNML, the others as ISO PNML.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Any

from .. import pnml
from ..petrinet.net import PetriNet
from ..pnml.jarp import dump_jarp
from ..task.persist import save_task_net
from ..task.tasknet import TaskNet
from .errors import PlanningError
from .factnet import domain_net, plan_net
from .grounding import ground
from .pddl import DEFAULT_PLANNER, Plan, read_pddl, solve
from .pnpgen import PlanItem, Step, actions_of, read_plan_file
from .pnpnet import pnp_net
from .tasknet import is_block_stacking, plan_task_net

__all__ = ["Planned", "plan_from_pddl", "plan_from_file", "write_planned", "FORMS"]

FORMS = ("auto", "task", "facts", "domain", "pnp")


@dataclass
class Planned:
    """A plan net and how it was made: ``form``, the ``plan`` (None for a plan file), the
    ``task`` net of the ``"task"`` form, the ``steps`` of a PNP plan, seconds per stage."""

    net: PetriNet
    form: str
    plan: Plan | None = None
    task: TaskNet | None = None
    steps: list[str] = field(default_factory=list)
    times: dict[str, float] = field(default_factory=dict)

    def summary(self) -> dict[str, Any]:
        """The ``--json`` payload: the plan, its length, the net's size and the times."""
        plan = self.plan.labels() if self.plan is not None else self.steps
        out: dict[str, Any] = {
            "plan": plan, "length": len(plan), "form": self.form,
            "planner": self.plan.planner if self.plan is not None else None,
            "optimal": self.plan.optimal if self.plan is not None else None,
            "net": {"id": self.net.id, "places": len(self.net.place_ids),
                    "transitions": len(self.net.transition_ids), "arcs": len(self.net.arcs)},
            "times": {k: round(v, 4) for k, v in self.times.items()},
        }
        if self.task is not None:
            out["moves"] = sum(
                int(t.meta.get("instances", 1)) for t in self.net.transitions.values())
        return out


def plan_from_pddl(domain: str | os.PathLike[str], problem: str | os.PathLike[str], *,
                   planner: str = DEFAULT_PLANNER, form: str = "auto",
                   max_seconds: float | None = None) -> Planned:
    """Solve a PDDL problem and build its net (see the module docstring)."""
    if form not in FORMS:
        raise PlanningError(f"unknown net form {form!r}; one of {', '.join(FORMS)}")
    times: dict[str, float] = {}
    t = time.perf_counter()
    up_problem = read_pddl(domain, problem)
    times["read"] = time.perf_counter() - t
    plan = solve(up_problem, planner, max_seconds=max_seconds)
    times["solve"] = plan.seconds
    t = time.perf_counter()
    grounded = ground(up_problem)
    times["ground"] = time.perf_counter() - t
    t = time.perf_counter()
    if form == "auto":
        form = "task" if is_block_stacking(grounded) else "facts"
    task = None
    if form == "task":
        task = plan_task_net(grounded, plan.actions, problem)
        net = task.net
    elif form == "domain":
        net = domain_net(grounded)
        net.meta["plan"] = plan.labels()
    elif form == "facts":
        net = plan_net(grounded, plan.actions)
    else:
        world = plan_net(grounded, plan.actions)
        steps: list[PlanItem] = [Step(a.pnp_name()) for a in plan.actions]
        net = pnp_net(steps, f"{grounded.name}_pnp", world=world,
                      effects={a.pnp_name(): a.pnp_name() for a in plan.actions})
    times["net"] = time.perf_counter() - t
    return Planned(net, form, plan, task, times=times)


def plan_from_file(path: str | os.PathLike[str]) -> Planned:
    """The PNP net of a PNPgen plan file (``.plan``, ``.cplan``, ``.pddlout``)."""
    t = time.perf_counter()
    items = read_plan_file(path)
    name = os.path.basename(os.fspath(path)).split(".")[0] or "plan"
    net = pnp_net(items, name)
    return Planned(net, "pnp", steps=actions_of(items), times={"net": time.perf_counter() - t})


def write_planned(planned: Planned, out: str | os.PathLike[str]) -> None:
    """Write the net (atomically): task nets through ``save_task_net``, PNP nets as JARP PNML."""
    t = time.perf_counter()
    if planned.task is not None:
        save_task_net(planned.task, out)
    elif planned.form == "pnp":
        dump_jarp(planned.net, out)
    else:
        pnml.dump(planned.net, out)
    planned.times["write"] = time.perf_counter() - t
