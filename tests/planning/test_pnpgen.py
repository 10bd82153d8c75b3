"""PNPgen plan files (linear, planner output, conditional) as PNP nets."""

from __future__ import annotations

import json

import pytest

from petri_imitation import pnml
from petri_imitation.analysis import reachability_graph
from petri_imitation.cli.main import main
from petri_imitation.logic.pnp import plan_parts, pnp_checks
from petri_imitation.planning import PlanningError
from petri_imitation.planning.pnpgen import Branches, Step, parse_conditional, parse_linear, parse_pddlout
from petri_imitation.planning.pnpnet import pnp_net


def test_linear_plan_with_durations():
    items = parse_linear("goto_printer|30; say_hello; goto_home|15")
    assert items == [Step("goto_printer", 30.0), Step("say_hello"), Step("goto_home", 15.0)]
    net = pnp_net(items, "printer")
    parts = plan_parts(net)
    assert sorted(parts.actions) == ["goto_home", "goto_printer", "say_hello"]
    assert set(parts.actions["say_hello"]) == {"start", "exec", "end"}
    # a chain: init, then 3 places per action, then goal, one token walking along it
    assert reachability_graph(net).n_states == 1 + 3 * 3 + 1
    checks = pnp_checks(net)
    assert checks["goal_on_every_path"].verdict is True and checks["concurrent_actions"].verdict is False


def test_pddl_output_lines():
    items = parse_pddlout("; plan\n0: (pick-up a)\n1: (stack a b) [1]\n")
    assert items == [Step("pick-up_a"), Step("stack_a_b")]
    with pytest.raises(PlanningError, match="line 2: expected"):
        parse_pddlout("(a)\nnot an action\n")


def test_conditional_plan_branches_and_joins():
    items = parse_conditional("a1; a2; < q ? b1; b3 : (not q) ? b2; b4 >; a3")
    assert items[2] == Branches((("q", (Step("b1"), Step("b3"))), ("(not q)", (Step("b2"), Step("b4")))))
    net = pnp_net(items)
    labels = sorted(t.label for t in net.transitions.values() if t.label.startswith("[") and t.label != "[]")
    assert labels == ["[(not q)]", "[q]"]
    graph = reachability_graph(net)
    # init, a1 and a2 (3 each), the two branches (6 each), a3 (3), goal: one token in one place
    assert graph.n_states == 1 + 6 + 12 + 3 + 1 and graph.complete
    assert pnp_checks(net)["goal_on_every_path"].verdict is True
    nested = parse_conditional("a1; < c1 ? a2; < q ? a : (not q) ? b >; c : c2 ? a6 >; a15")
    assert len(nested) == 3 and isinstance(nested[1], Branches)
    assert pnp_checks(pnp_net(nested))["goal_always_reachable"].verdict is True


@pytest.mark.parametrize("text, column", [("a1; < q ? b1 : (not q) b2 >", 16), ("a1; ; a2", 5), ("a1; <q ? b1", 12)])
def test_conditional_plan_errors_name_the_column(text, column):
    with pytest.raises(PlanningError, match=f"column {column}"):
        parse_conditional(text)


def test_plan_command_on_a_plan_file(tmp_path, capsys):
    plan = tmp_path / "printer.plan"
    plan.write_text("goto_printer|30; say_hello; goto_home|15\n")
    out = tmp_path / "printer.pnml"
    assert main(["plan", str(plan), "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["form"] == "pnp" and data["plan"] == ["goto_printer", "say_hello", "goto_home"]
    again, report = pnml.load_with_report(out)
    assert report.dialect == "JARP PNML" and again.structurally_equal(pnp_net(parse_linear(plan.read_text())))
    bad = tmp_path / "x.txt"
    bad.write_text("a; b")
    assert main(["plan", str(bad), "--out", str(out)]) == 1
    assert "unknown plan file type '.txt'" in capsys.readouterr().err
