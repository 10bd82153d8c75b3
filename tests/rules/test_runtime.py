"""Execution rules at run time: conditions on the perceived marking, the action a rule names, its endings
in the executor (a symbolic world: fast), and a failed action's recovery."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from petri_imitation.embodiment.protocols import Action, Outcome
from petri_imitation.embodiment.symbolic import SymbolicPerception, SymbolicWorld
from petri_imitation.recovery import RecoveringExecutor
from petri_imitation.rules import RuleError, parse_rule
from petri_imitation.rules.runtime import Moment, RuleInterrupts, condition_words
from petri_imitation.states import ObjectState
from petri_imitation.task.plans import definition_task_net
from petri_imitation.world.layout import TASKS

PLACES = frozenset({"red_L_table", "red_CL_table", "blue_R_table"})


def _moment(**kw: object) -> Moment:
    base = dict(transition="t1", actions=("t1", "pick-up_red", "stack_red_blue"), observed=frozenset({"red_L_table"}),
                expected=frozenset({"red_CL_table"}), places=PLACES)
    return Moment(**{**base, **kw})  # type: ignore[arg-type]


def _fires(condition: str, action: str = "stack", **kw: object) -> bool:
    rules = RuleInterrupts([parse_rule(f"*if* {condition} *during* {action} *do* restart_action")])
    return rules.during(_moment(**kw)) is not None


def test_conditions_infix_and_pnp_prefix():
    assert _fires("unexpected") and not _fires("unexpected", observed=frozenset({"red_CL_table"}))
    assert _fires("red_L_table") and not _fires("red_CL_table")
    assert _fires("(and unexpected (not red_CL_table))") and not _fires("(and unexpected red_CL_table)")
    assert _fires("red_CL_table or red_L_table") and not _fires("not (red_CL_table or red_L_table)")
    assert _fires("unknown_state", unknown=("red_R_table",)) and not _fires("unknown_state")
    assert _fires("red_R_table", unknown=("red_R_table",))  # a perceived state without a place of the net
    assert _fires("action_failed", failed=True) and not _fires("action_failed")
    assert _fires("unseen and unexpected", unseen=("red",), observed=frozenset({"red_CL_table"}))
    assert condition_words("(and a (not b))") == ["a", "b"]


def test_the_action_a_rule_names():
    assert _fires("unexpected", "stack_red_blue") and _fires("unexpected", "pick-up") and _fires("unexpected", "t1")
    assert _fires("unexpected", "any") and not _fires("unexpected", "stack_blue_red") and not _fires("unexpected", "t")


def test_bad_conditions_are_named():
    with pytest.raises(RuleError, match="r.er, line 1: the condition ends too early"):
        RuleInterrupts([parse_rule("*if* (and a *during* x *do* skip_action", "r.er, line 1")])
    with pytest.raises(RuleError, match=r"\(not \.\.\.\) takes one operand"):
        RuleInterrupts([parse_rule("*if* (not a b) *during* x *do* skip_action")])
    rules = RuleInterrupts([parse_rule("*if* person_here *during* x *do* skip_action", "r.er, line 3")])
    with pytest.raises(RuleError, match="r.er, line 3: condition word 'person_here' is neither one of"):
        rules.check(PLACES)
    with pytest.raises(RuleError, match="a rule at run time must be a Rule"):
        RuleInterrupts([lambda net: net])  # type: ignore[list-item]


# ---------------------------------------------------------------- the endings in the executor


def _three() -> tuple[object, dict[str, ObjectState]]:
    definition = TASKS["three_blocks"]
    return definition_task_net(definition), definition.initial_scene()


def _knock_to_far_left(before: dict, after: dict, transition: str) -> dict:
    """A person puts the block the action just moved on the table at L (a state the net has no place for)."""
    moved = next(b for b in after if after[b] != before[b])
    return {**after, moved: ObjectState(moved, "L", "table")}


@pytest.mark.parametrize("ending", ["restart_action", "skip_action", "restart_plan", "fail_plan"])
def test_each_ending_repairs_or_stops(ending):
    task, start = _three()
    plan = task.plan()
    first = task.net.fire(task.net.initial_marking, plan[0])
    world = SymbolicWorld(start, faults={1: _knock_to_far_left})  # during the plan's second action
    rules = RuleInterrupts([parse_rule(f"*if* unknown_state *during* {plan[1]} *do* {ending}")])
    result = RecoveringExecutor(task, interrupts=[rules]).run(world, SymbolicPerception())
    kinds = [e.kind for e in result.events]
    assert "interrupt" in kinds and rules.fired[0].ending == ending
    if ending == "fail_plan":
        assert not result.reached_goal and result.reason.endswith("ended the plan: fail_plan")
        assert world.truth() != task.scene(task.goal_marking)
        return
    assert result.reached_goal and world.truth() == task.scene(task.goal_marking)  # the true scene: the goal
    assert result.taught == 1 and "extension_accepted" in kinds
    ext, report = result.extensions[0]
    assert report.accepted and ext.failed == plan[1]
    assert result.task.net.transition(ext.correction).meta["rule"] == rules.fired[0].rule
    after_fault = result.fired.index(plan[1]) + 1
    assert result.fired[after_fault] == ext.correction  # the robot's own correction comes first
    target = {"restart_action": first, "skip_action": task.net.fire(first, plan[1]),
              "restart_plan": task.net.initial_marking}[ending]
    assert task.scene(target) == result.task.scene(ext.target)
    assert result.fired[after_fault + 1:] == task.plan(target)


def _undo(before: dict, after: dict, transition: str) -> dict:
    return dict(before)  # a person puts the block back: a marking the net knows


def test_a_rule_on_a_known_marking_plans_through_its_ending():
    task, start = _three()
    plan = task.plan()
    rules = RuleInterrupts([parse_rule(f"*if* unexpected *during* {plan[1]} *do* restart_action")])
    world = SymbolicWorld(start, faults={1: _undo})
    result = RecoveringExecutor(task, interrupts=[rules]).run(world, SymbolicPerception())
    assert result.reached_goal and result.taught == 0 and world.truth() == task.scene(task.goal_marking)
    recovery = next(e for e in result.events if e.kind == "rule_recovery")
    assert recovery.detail["plan"] == plan[1:] and result.fired == [plan[0], plan[1], *plan[1:]]
    # the net's actions only build the tower: its start cannot be reached again, so restart_plan stops safely
    rules = RuleInterrupts([parse_rule(f"*if* unexpected *during* {plan[1]} *do* restart_plan")])
    result = RecoveringExecutor(task, interrupts=[rules]).run(SymbolicWorld(start, faults={1: _undo}),
                                                              SymbolicPerception())
    assert not result.reached_goal and "no plan from the perceived marking through the restart_plan" in result.reason


@dataclass
class Fumbling:
    """A symbolic world whose body fails its first ``misses`` actions and leaves the world as it was."""

    world: SymbolicWorld
    misses: int = 1
    kind: str = "symbolic"

    @property
    def sensor(self):
        return self.world.sensor

    @property
    def time_s(self) -> float:
        return self.world.time_s

    @property
    def body(self):
        return self

    def carry(self, action: Action) -> Outcome:
        if self.misses > 0:
            self.misses -= 1
            return Outcome(False, "the grasp missed")
        return self.world.body.carry(action)

    def wait(self, seconds: float) -> None:
        self.world.wait(seconds)

    def truth(self):
        return self.world.truth()


def test_a_failed_action_is_its_failing_outcome_and_recovery_takes_over():
    task, start = _three()
    stopped = RecoveringExecutor(task).run(Fumbling(SymbolicWorld(start)), SymbolicPerception())
    assert not stopped.reached_goal and stopped.reason.endswith("could not be carried out: the grasp missed")
    world = Fumbling(SymbolicWorld(start), misses=2)
    result = RecoveringExecutor(task, failed_actions="recover").run(world, SymbolicPerception())
    assert result.reached_goal and world.truth() == task.scene(task.goal_marking)
    plan = task.plan()
    assert result.fired == [plan[0], plan[0], *plan] and result.count("action_failed") == 2
    assert result.count("known_error") == 2  # the world stayed in the marking before: a plan from there
    rules = RuleInterrupts([parse_rule("*if* action_failed *during* any *do* fail_plan")])
    failed = RecoveringExecutor(task, interrupts=[rules]).run(Fumbling(SymbolicWorld(start)), SymbolicPerception())
    assert failed.reason == "rule 1 (*if* action_failed *during* any *do* fail_plan) ended the plan: fail_plan"
    with pytest.raises(Exception, match="failed_actions must be one of stop, recover"):
        RecoveringExecutor(task, failed_actions="retry").run(SymbolicWorld(start), SymbolicPerception())
