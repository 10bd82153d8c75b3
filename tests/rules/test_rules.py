"""Execution rules: PNP's syntax, its four endings, verdicts of the shared verification, witnesses."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from petri_imitation import pnml
from petri_imitation.analysis import reachability_graph, shortest_firing_sequence
from petri_imitation.cli.main import main
from petri_imitation.logic.pnp import pnp_checks
from petri_imitation.petrinet import PetriNet
from petri_imitation.planning.pnpgen import parse_linear
from petri_imitation.planning.pnpnet import pnp_net
from petri_imitation.rules import ENDINGS, Rule, RuleError, add_rules, apply_rule, parse_rule, parse_rules, plan_goal


@pytest.fixture()
def printer() -> PetriNet:
    """PNPgen's DIAG_printer plan: control only, no world."""
    return pnp_net(parse_linear("goto_printer|30; say_hello; goto_home|15"), "printer")


def _stack3(shared_dir: Path) -> PetriNet:
    pytest.importorskip("unified_planning", reason="the [planning] extra is not installed")
    pytest.importorskip("up_pyperplan", reason="the [planning] extra is not installed")
    from petri_imitation.planning.build import plan_from_pddl

    root = shared_dir / "data" / "blocksworld"
    if not root.is_dir():
        pytest.skip("../shared/data/blocksworld is absent")
    return plan_from_pddl(root / "ipc2000-typed" / "domain.pddl", root / "nao_stack3.pddl", form="pnp").net


def _replay(net: PetriNet, sequence: list[str]):
    marking = net.initial_marking
    for t in sequence:
        marking = net.fire(marking, t)
    return marking


def test_rule_syntax():
    rule = parse_rule("*if* (and personhere (not closetotarget)) *during* goto *do* say_MoveAway; waitfor; "
                      "restart_action")
    assert rule == Rule("(and personhere (not closetotarget))", "goto", "restart_action", ("say_MoveAway", "waitfor"),
                        "rule")
    assert parse_rule(rule.text()) == rule
    rules = parse_rules("# comment\n*if* x *during* a *do* skip_action\n\n*if* (not p) *during* say *do* look*; "
                        "restart_action\n", "t.er")
    assert [r.where for r in rules] == ["t.er, line 2", "t.er, line 4"] and rules[1].recovery == ("look",)
    with pytest.raises(RuleError, match=r"t.er, line 1: the recovery must end with one of fail_plan"):
        parse_rules("*if* x *during* a *do* goto_home\n", "t.er")
    with pytest.raises(RuleError, match=r"line 1: expected '\*if\* CONDITION"):
        parse_rules("if x during a do skip_action\n")


@pytest.mark.parametrize("ending", ENDINGS)
def test_each_ending_on_a_control_plan(printer, ending):
    rule = Rule("personhere", "goto", ending, ("say_MoveAway",))
    result = add_rules(printer, [rule])
    verdict = result.verdicts[0]
    new = verdict.net
    # both goto actions are interrupted, as PNPgen does for every occurrence
    interrupts = [t.label for t in new.transitions.values() if ".interrupt" in t.label]
    assert interrupts == ["goto_printer.interrupt [personhere]", "goto_home.interrupt [personhere]"]
    # the verdict on reachability of the goal agrees with the CTL checker's AG EF goal
    assert pnp_checks(new)["goal_always_reachable"].verdict is verdict.report.checks["goal_reachable"].held
    assert verdict.report.checks["language"].held and verdict.report.checks["bounded_safe"].held
    if ending == "fail_plan":
        check = verdict.refused_by
        assert not verdict.accepted and check is not None and check.name == "goal_reachable"
        names = verdict.witness_names()
        # the first marking from which the goal is lost: right after the interrupt
        assert names == ["[]", "goto_printer.start", "goto_printer.interrupt [personhere]"]
        stuck = _replay(new, check.sequence or [])
        assert shortest_firing_sequence(new, plan_goal(printer).named(), stuck).reachable is False
        after = reachability_graph(new, stuck)
        ends = [after.marking(int(i)).named() for i in after.dead_states()]
        assert [[new.place(p).label for p in end] for end in ends] == [["fail"]]  # the plan stops in 'fail'
        assert result.net is printer  # refused: the plan is unchanged
    else:
        assert verdict.accepted and result.net is new
        assert pnp_checks(new)["deadlock_before_goal"].verdict is False


def test_endings_where_they_return(printer):
    goal = plan_goal(printer)
    assert printer.place(next(p for p, n in goal.named().items() if n)).label == "goal"
    targets = {}
    for ending in ("restart_plan", "restart_action", "skip_action"):
        new = apply_rule(printer, Rule("c", "say_hello", ending))
        back = [t for t in new.transition_ids if t.startswith("r1t")][-1]
        targets[ending] = new.place(next(iter(new.postset(back)))).label
    assert targets == {"restart_plan": "init", "restart_action": "say_hello.start", "skip_action": "say_hello.end"}
    failed = apply_rule(printer, Rule("action_failed", "say_hello", "fail_plan"))
    assert [t.label for t in failed.transitions.values() if t.id.startswith("r1")] == ["say_hello.fail"]
    with pytest.raises(RuleError, match="rule action 'dance' is not an action of plan 'printer'"):
        apply_rule(printer, Rule("c", "dance", "skip_action"))


def test_rules_that_break_the_plan_logic_are_refused_with_witnesses(shared_dir):
    """On a plan whose world facts are places, skipping or restarting the plan is caught."""
    net = _stack3(shared_dir)
    verdicts = {}
    for ending in ENDINGS:
        verdict = add_rules(net, [Rule("person_near", "stack", ending, ("say_sorry",))]).verdicts[0]
        verdicts[ending] = verdict
        assert pnp_checks(verdict.net)["goal_always_reachable"].verdict is verdict.report.checks[
            "goal_reachable"].held
    assert verdicts["restart_action"].accepted
    for ending in ("fail_plan", "restart_plan", "skip_action"):
        v = verdicts[ending]
        assert not v.accepted and v.refused_by is not None and v.refused_by.name == "goal_reachable"
        end = _replay(v.net, v.refused_by.sequence or [])
        assert shortest_firing_sequence(v.net, plan_goal(net).named(), end).reachable is False
    # skipping the stacking leaves green in the hand: the next pick-up can never end
    names = verdicts["skip_action"].witness_names()
    assert names[-1] == "stack_green_red.interrupt [person_near]"


@pytest.mark.parametrize("problem", ["instance-2", "instance-4"])
def test_restart_rules_are_verified_on_plans_with_too_many_semiflows_to_list(shared_dir, problem):
    """The big PNP plans (66 and 80 places, world facts included) have more minimal P-semiflows than
    their enumeration keeps; the semiflow check decides without them, so the rules are not refused."""
    pytest.importorskip("unified_planning", reason="the [planning] extra is not installed")
    pytest.importorskip("up_pyperplan", reason="the [planning] extra is not installed")
    from petri_imitation.analysis import p_semiflows
    from petri_imitation.planning.build import plan_from_pddl

    root = shared_dir / "data" / "blocksworld" / "ipc2000-typed"
    if not root.is_dir():
        pytest.skip("../shared/data/blocksworld/ipc2000-typed is absent")
    net = plan_from_pddl(root / "domain.pddl", root / f"{problem}.pddl", form="pnp").net
    assert not p_semiflows(net, max_seconds=5).complete
    rules = [Rule("unknown_state", action, "restart_action") for action in ("pick-up", "put-down", "stack", "unstack")]
    result = add_rules(net, rules)
    for verdict in result.verdicts:
        assert verdict.accepted, verdict.report.reasons
        assert verdict.report.checks["semiflows"].detail.startswith("every P-semiflow of the old net extends")
    # skipping an action breaks the plan's facts: refused by the goal check, the semiflow check decided too
    skipped = add_rules(net, [Rule("unknown_state", "stack", "skip_action")]).verdicts[0]
    assert skipped.refused_by is not None and skipped.refused_by.name == "goal_reachable"
    assert skipped.report.checks["semiflows"].held is False


def test_python_rules(tmp_path, printer, capsys):
    rules = tmp_path / "rules.py"
    rules.write_text(
        "from petri_imitation.rules import Rule\n"
        "def drop_goodbye(net):\n"
        "    new = net.copy()\n"
        "    last = [t for t, x in net.transitions.items() if x.label == 'goto_home.end'][0]\n"
        "    new.remove_transition(last)\n"
        "    return new\n"
        "RULES = [Rule('personhere', 'goto', 'restart_action', ('say_MoveAway',)), drop_goodbye]\n")
    plan = tmp_path / "printer.pnml"
    from petri_imitation.pnml.jarp import dump_jarp

    dump_jarp(printer, plan)
    out = tmp_path / "printer_rules.pnml"
    code = main(["rules", str(plan), str(rules), "--out", str(out), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 1 and not out.exists()
    assert [r["accepted"] for r in data["rules"]] == [True, False]
    # a Python rule that drops the last action's end: every check fails on the structure
    assert data["rules"][1]["refused_by"] == "bounded_safe" and "drops" in data["rules"][1]["detail"]
    end = next(t for t, x in printer.transitions.items() if x.label == "goto_home.end")
    assert data["rules"][1]["report"]["checks"]["language"]["detail"] == f"the new net drops {end}"


def test_rules_command(tmp_path, printer, capsys):
    from petri_imitation.pnml.jarp import dump_jarp

    plan, out = tmp_path / "printer.pnml", tmp_path / "printer_rules.pnml"
    dump_jarp(printer, plan)
    er = tmp_path / "printer.er"
    er.write_text("*if* (and personhere closetotarget) *during* goto *do* skip_action\n"
                  "*if* (not personhere) *during* say *do* lookForPerson; restart_action\n")
    assert main(["rules", str(plan), str(er), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "rule 1 accepted" in captured.out and "rule 2 accepted" in captured.out
    again, report = pnml.load_with_report(out)
    assert report.dialect == "JARP PNML" and len(again.transition_ids) == len(printer.transition_ids) + 2 + 2 + 5
    assert pnp_checks(again)["goal_always_reachable"].verdict is True
    er.write_text("*if* lowbattery *during* goto *do* goto_rechargeStation; fail_plan\n")
    assert main(["rules", str(plan), str(er), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "rule 1 REFUSED" in err and "goal_reachable:" in err
    assert "witness (initial marking): [] -> goto_printer.start -> goto_printer.interrupt [lowbattery]" in err
