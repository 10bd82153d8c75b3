"""Adding an execution rule to a PNP plan net, as PNPgen does.

For each running place ``X.exec`` of an action the rule names, a transition leaves it,
``X.interrupt [CONDITION]`` (or ``X.fail`` for ``action_failed``), into the recovery: each
recovery action ``R`` gets PNP's ``R.start`` / ``R.exec`` / ``R.end`` places and ``R.start`` /
``R.end`` transitions, linked by ``[]``. The ending then joins the plan again: a ``[]`` to
``init`` (``restart_plan``), to the action's ``X.start`` place (``restart_action``), to its
``X.end`` place (``skip_action``), or nothing, the last place named ``fail`` (``fail_plan``).

New nodes get ids ``r<k>p<n>`` / ``r<k>t<n>`` (``k`` the rule's number); their meta records
the rule (``meta["rule"]``) and, for the interrupt, ``meta["condition"]``.
"""

from __future__ import annotations

from ..logic.pnp import plan_parts
from ..petrinet.net import PetriNet
from .errors import RuleError
from .syntax import Rule

__all__ = ["apply_rule", "matching_actions"]


def matching_actions(net: PetriNet, action: str) -> list[tuple[str, dict[str, str]]]:
    """The plan's actions a rule's ``action`` names, with their places (``start``/``exec``/``end``).

    Every occurrence counts: places are grouped by their ``X.exec`` place, so an action that
    appears twice in the plan is interrupted in both.
    """
    parts = plan_parts(net)
    base = action.rstrip("*")
    found = []
    for pid, place in net.places.items():
        label = place.label
        if not label.endswith(".exec"):
            continue
        name = label[: -len(".exec")]
        if name == base or name.startswith(base + "_"):
            phases = {"exec": pid}
            starts = [p for t in net.preset(pid) for p in net.preset(t) if net.place(p).label == f"{name}.start"]
            ends = [p for t in net.postset(pid) for p in net.postset(t) if net.place(p).label == f"{name}.end"]
            phases.update({"start": starts[0]} if starts else {})
            phases.update({"end": ends[0]} if ends else {})
            found.append((name, phases))
    if not found:
        known = ", ".join(sorted(parts.actions)) or "none"
        raise RuleError(f"rule action {action!r} is not an action of plan {net.id!r} (actions: {known})")
    return found


class _Adder:
    def __init__(self, net: PetriNet, number: int) -> None:
        self.net, self.k, self.p, self.t = net, number, 0, 0

    def place(self, name: str) -> str:
        self.p += 1
        pid = f"r{self.k}p{self.p}"
        self.net.add_place(pid, name=name, meta={"rule": self.k})
        return pid

    def link(self, source: str, target: str, name: str = "[]", **meta: str) -> str:
        self.t += 1
        tid = f"r{self.k}t{self.t}"
        self.net.add_transition(tid, name=name, meta={"rule": self.k, **meta})
        self.net.add_arc(source, tid)
        self.net.add_arc(tid, target)
        return tid


def apply_rule(net: PetriNet, rule: Rule, number: int = 1) -> PetriNet:
    """A copy of the PNP plan ``net`` with ``rule`` added (see the module docstring)."""
    new = net.copy()
    parts = plan_parts(net)
    add = _Adder(new, number)
    for name, phases in matching_actions(net, rule.action):
        entry = add.place(f"{name}.recover" if rule.recovery else "fail" if rule.ending == "fail_plan"
                          else f"{name}.recover")
        if rule.condition == "action_failed":
            add.link(phases["exec"], entry, f"{name}.fail", kind="fail", condition=rule.condition)
        else:
            add.link(phases["exec"], entry, f"{name}.interrupt [{rule.condition}]", kind="interrupt",
                     condition=rule.condition)
        last = entry
        for r in rule.recovery:
            start, exec_, end = add.place(f"{r}.start"), add.place(f"{r}.exec"), add.place(f"{r}.end")
            add.link(last, start)
            add.link(start, exec_, f"{r}.start")
            add.link(exec_, end, f"{r}.end")
            last = end
        target = {"restart_plan": parts.init, "restart_action": phases.get("start"),
                  "skip_action": phases.get("end")}.get(rule.ending)
        if rule.ending == "fail_plan":
            if rule.recovery:
                add.link(last, add.place("fail"))
            continue
        if target is None:
            raise RuleError(f"{rule.where}: action {name} has no {rule.ending.split('_')[1]} place to return to")
        add.link(last, target)
    return new
