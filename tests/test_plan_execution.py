"""Plans executed like learned nets: a net from ``plan`` runs in the physical world through the one
executor, the camera and the NAO arms; a person interferes and a verified rule repairs the plan; a
learned net recovers from the same kind of interference through its net."""

from __future__ import annotations

from pathlib import Path

import pytest

from petri_imitation.experiments._plan_execution import (
    interference,
    prepare,
    restart_rules,
    robot_eyes,
    robot_plan,
    run_plan,
    verified_rules,
    world_plan,
)
from petri_imitation.experiments.session import physical_world, run_task
from petri_imitation.recovery import person_help
from petri_imitation.rules import parse_rule
from petri_imitation.task.blocksworld import block_specs
from petri_imitation.world.layout import TASKS
from tests.learned import learned


@pytest.fixture(scope="module")
def stack3(shared_dir: Path):
    pytest.importorskip("unified_planning", reason="the [planning] extra (unified-planning) is not installed")
    pytest.importorskip("up_pyperplan", reason="the [planning] extra (up-pyperplan) is not installed")
    path = shared_dir / "data" / "blocksworld" / "nao_stack3.pddl"
    if not path.is_file():
        pytest.skip("../shared/data/blocksworld/nao_stack3.pddl is absent")
    return prepare(path)


def test_a_plan_net_reaches_the_goal_through_the_camera_with_the_nao_arms(stack3):
    world = physical_world(stack3.start, stack3.home_x_mm, seed=1, executor="nao", jitter_mm=2.0,
                           specs=block_specs(stack3.problem))
    eyes = robot_eyes(world, seed=1)
    task = robot_plan(world_plan(stack3), eyes)
    # the plan's net, renamed into what the robot perceives: the same transitions and plan
    assert task.net.transition_ids == stack3.task.net.transition_ids and task.plan() == stack3.task.plan()
    assert set(task.blocks) == set(eyes.blocks_)  # the blocks the camera found are the plan's blocks
    result, _ = run_task(task, world, eyes)
    assert result.reached_goal and result.world_at_goal and result.fired == stack3.task.plan()
    assert {o["arm"] for o in result.outcomes} <= {"left", "right", "left -> right", "right -> left"}  # NAO arms
    assert all(frame.kind == "camera" for frame, _ in result.looks)
    # independent of the executor and the scoring: the world's blocks stand as the plan's goal says
    goal = world_plan(stack3).scene(world_plan(stack3).goal_marking)
    assert world.truth() == goal


def test_a_person_displacing_a_block_is_repaired_by_a_verified_rule(stack3):
    rules = restart_rules(world_plan(stack3), 0)
    assert rules[0].text() == "*if* unknown_state *during* stack_green_red *do* restart_action"
    verdict = verified_rules(stack3, rules).verdicts[0]
    assert verdict.accepted  # verified on the plan's PNP net before it may act
    without = run_plan(stack3, seed=1, interfere="displace", step=0)
    assert without["leaves"] == "cyan block on the table at R" and not without["goal_reached"]
    assert without["cause"].startswith("unknown error and nobody to ask")
    row = run_plan(stack3, seed=1, interfere="displace", step=0, rules=rules)
    assert row["goal_reached"] and row["reached_goal"] and row["taught"] == 1 and row["asked"] == 0
    kinds = [e["kind"] for e in row["events"]]
    assert kinds == ["interrupt", "extension_accepted", "rule_recovery", "goal"]
    recovery = row["events"][2]
    correction = recovery["correction"]
    assert recovery["plan"] == [correction, "t1", "t2"]  # the robot puts the block back, then does t1 again
    assert row["fired"] == ["t1", correction, "t1", "t2"]
    assert [o["block"] for o in row["outcomes"]] == ["cyan", "cyan", "cyan", "blue"]  # carried by the NAO arms
    assert all(o["ok"] for o in row["outcomes"])


def test_a_rule_that_breaks_the_plan_is_refused_with_its_witness(stack3):
    # going back to the plan's start from its last action: the plan's facts no longer fit its first step
    refused = parse_rule("*if* unexpected *during* stack_blue_green *do* restart_plan")
    verdict = verified_rules(stack3, [refused]).verdicts[0]
    assert not verdict.accepted and verdict.refused_by is not None and verdict.refused_by.name == "goal_reachable"
    assert verdict.witness_names()[-1] == "stack_blue_green.interrupt [unexpected]"


def test_a_learned_net_recovers_from_the_person_through_its_net():
    watched = learned("three_blocks")
    task, eyes = watched.task, watched.perception
    definition = TASKS["three_blocks"]
    block, undo = interference(task, 1, "undo")  # the person puts the block of step 1 back
    world = physical_world(definition.initial_scene(), definition.initial_x_mm, seed=4, arrange={1: undo},
                           positions_mm=task.positions_mm)
    result, _ = run_task(task, world, eyes)
    assert result.reached_goal and result.world_at_goal and result.asked == 0
    known = [e for e in result.events if e.kind == "known_error"]
    assert len(known) == 1 and known[0].transition == result.fired[1]  # recovered by a new plan of the net
    block, displaced = interference(task, 1, "displace")  # now to a spot the net has no state for
    world = physical_world(definition.initial_scene(), definition.initial_x_mm, seed=4, arrange={1: displaced},
                           positions_mm=task.positions_mm)
    result, _ = run_task(task, world, eyes, helper=person_help(world))
    assert result.reached_goal and result.world_at_goal and result.asked == 1 and result.taught == 1


def test_the_plan_run_command(stack3, shared_dir, tmp_path, capsys):
    import json

    from petri_imitation.cli.main import main

    data = str(shared_dir / "data" / "blocksworld")
    code = main(["experiment", "plan-run", "--data", data, "--problem", "nao_stack3", "--interfere", "displace",
                 "--seed", "1", "--out", str(tmp_path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["summary"]["runs"] == 1 and out["summary"]["reached"] == 1
    row = out["runs"][0]
    assert row["verdicts"][0]["accepted"] and row["rules"] == [row["verdicts"][0]["rule"]]
    assert [e["kind"] for e in row["events"]][:3] == ["interrupt", "extension_accepted", "rule_recovery"]
    assert (tmp_path / "plan_run.json").is_file() and (tmp_path / "plan_run.md").is_file()
    assert main(["experiment", "plan-run", "--data", data, "--problem", "nope", "--out", str(tmp_path / "x")]) != 0
    assert "no problem 'nope' under" in capsys.readouterr().err


def test_the_domain_of_a_problem_and_the_interference(stack3, shared_dir):
    from petri_imitation.experiments._plan_execution import domain_of
    from petri_imitation.experiments.base import ExperimentError

    root = shared_dir / "data" / "blocksworld"
    assert domain_of(root / "blocks-3op" / "pfile4.pddl") == root / "blocks-3op" / "domain.pddl"  # beside it
    assert domain_of(root / "nao_stack3.pddl") == root / "ipc2000-typed" / "domain.pddl"  # by (:domain BLOCKS)
    task = world_plan(stack3)
    block, undo = interference(task, 1, "undo")
    assert block == "blue" and undo == task.scene(task.net.fire(task.net.initial_marking, "t1"))
    block, moved = interference(task, 1, "displace")
    assert moved["blue"].location == "R" and task.place_of(moved["blue"]) is None  # a state the plan has no place for
    with pytest.raises(ExperimentError, match="plan step 2 does not exist: the plan has 2 steps"):
        interference(task, 2, "undo")
    with pytest.raises(ExperimentError, match="interference must be one of displace, undo"):
        interference(task, 0, "knock")


def test_rules_given_to_plan_run(stack3, shared_dir, tmp_path, capsys):
    import json

    from petri_imitation.cli.main import main

    data = str(shared_dir / "data" / "blocksworld")
    rules = tmp_path / "rules.er"
    rules.write_text("*if* unexpected *during* stack_blue_green *do* restart_plan  # refused: breaks the plan\n")
    code = main(["experiment", "plan-run", "--data", data, "--problem", "nao_stack3", "--rules", str(rules),
                 "--seed", "1", "--out", str(tmp_path / "a"), "--json"])
    row = json.loads(capsys.readouterr().out)["runs"][0]
    assert code == 0 and row["goal_reached"] and row["rules"] == []  # the refused rule does not act
    assert row["verdicts"][0]["refused_by"] == "goal_reachable" and row["verdicts"][0]["witness_names"]
    python = tmp_path / "rules.py"
    python.write_text("RULES = [lambda net: net]\n")
    assert main(["experiment", "plan-run", "--data", data, "--problem", "nao_stack3", "--rules", str(python),
                 "--out", str(tmp_path / "b")]) != 0
    assert "rules written as Python functions change the plan net but cannot act" in capsys.readouterr().err
