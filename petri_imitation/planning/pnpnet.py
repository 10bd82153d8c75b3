"""Plans in Petri Net Plans' own form (PNP).

Every action ``X`` of the plan has three places, ``X.start``, ``X.exec`` (the action is
running) and ``X.end``, and two transitions: ``X.start`` (``X.start`` to ``X.exec``: start
the action) and ``X.end`` (``X.exec`` to ``X.end``: it has finished), the function names
PNP's executor calls (``start``, ``end``; its ``interrupt`` and ``fail`` come with rules). Places named
``init`` (one token) and ``goal`` bound the plan. Consecutive actions are linked by a
transition named ``[]`` (PNP's always-true guard); a sensing choice by one transition per
branch named ``[condition]``; branches join at the next action (or at ``goal``). These are
the names :func:`petri_imitation.logic.pnp.plan_parts` and PNP's executor read.

With a *world* (a fact net of the plan's actions, :func:`~.factnet.plan_net`), the world's
places are added and each action's arcs are put on its ``X.end`` transition: the action takes effect
when it ends, and cannot end when its preconditions do not hold. A rule that breaks the
plan's logic (skipping an action whose effect a later one needs) then shows as a dead
marking. Ids are ``p1``, ``p2``, ... and ``t1``, ``t2``, ... for the plan's nodes, the
world's own ids for its places.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..petrinet.net import PetriNet
from .errors import PlanningError
from .pnpgen import PlanItem, Step

__all__ = ["pnp_net", "pnp_goal"]


class _Builder:
    def __init__(self, name: str, world: PetriNet | None, effects: Mapping[str, str]) -> None:
        self.net = PetriNet(name)
        self.world, self.effects = world, effects
        self.places = self.transitions = 0
        if world is not None:
            for pid, place in world.places.items():
                self.net.add_place(pid, place.tokens, name=place.name, meta=place.meta)

    def place(self, name: str, tokens: int = 0) -> str:
        self.places += 1
        pid = f"p{self.places}"
        self.net.add_place(pid, tokens, name=name)
        return pid

    def transition(self, name: str, inputs: Sequence[str], outputs: Sequence[str], **meta: str) -> str:
        self.transitions += 1
        tid = f"t{self.transitions}"
        self.net.add_transition(tid, name=name, meta=meta)
        for p in inputs:
            self.net.add_arc(p, tid)
        for p in outputs:
            self.net.add_arc(tid, p)
        return tid

    def action(self, step: Step, pending: list[tuple[str, str]]) -> list[tuple[str, str]]:
        x = step.action
        start, exec_, end = self.place(f"{x}.start"), self.place(f"{x}.exec"), self.place(f"{x}.end")
        for source, guard in pending:
            self.transition(guard, [source], [start])
        meta = {"action": x} if step.duration is None else {"action": x, "duration": str(step.duration)}
        self.transition(f"{x}.start", [start], [exec_], phase="start", **meta)
        finish = self.transition(f"{x}.end", [exec_], [end], phase="end", **meta)
        if self.world is not None:
            world_t = self.effects.get(x)
            if world_t is None:
                raise PlanningError(f"action {x} has no effect in the world net {self.world.id!r}")
            for p, w in self.world.preset(world_t).items():
                self.net.add_arc(p, finish, w)
            for p, w in self.world.postset(world_t).items():
                self.net.add_arc(finish, p, w)
        return [(end, "[]")]

    def items(self, items: Sequence[PlanItem], pending: list[tuple[str, str]]) -> list[tuple[str, str]]:
        for item in items:
            if isinstance(item, Step):
                pending = self.action(item, pending)
                continue
            joined: list[tuple[str, str]] = []
            for cond, plan in item.options:
                guarded = [(p, f"[{cond}]" if g == "[]" else f"[({g[1:-1]}) and ({cond})]") for p, g in pending]
                joined.extend(self.items(plan, guarded))
            pending = joined
        return pending


def pnp_net(items: Sequence[PlanItem], name: str = "plan", *, world: PetriNet | None = None,
            effects: Mapping[str, str] | None = None) -> PetriNet:
    """The PNP net of a plan (see the module docstring).

    ``world`` and ``effects`` (PNP action name -> transition id of ``world``) add the plan's
    facts; without them the net is the plan's control alone. An empty plan (the start is a
    goal) links ``init`` to ``goal`` by one ``[]``.
    """
    b = _Builder(name, world, effects or {})
    init = b.place("init", 1)
    pending = b.items(items, [(init, "[]")])
    goal = b.place("goal")
    for source, guard in pending:
        b.transition(guard, [source], [goal])
    if world is not None and "goal" in world.meta:
        b.net.meta["world_goal"] = dict(world.meta["goal"])
    b.net.meta["pnp"] = {"init": init, "goal": goal}
    return b.net


def pnp_goal(net: PetriNet) -> str:
    """The id of the place named ``goal``; PlanningError when there is none or several."""
    found = [p for p, place in net.places.items() if place.label == "goal"]
    if len(found) != 1:
        raise PlanningError(f"net {net.id!r} has {len(found)} places named 'goal'; a PNP plan has one")
    return found[0]
