"""Beyond the thesis: PDDL block-stacking problems planned, learned and imitated."""

from __future__ import annotations

from pathlib import Path

import pytest

from petri_imitation.petrinet.errors import NotEnabledError
from petri_imitation.task import TaskError, train
from petri_imitation.task.blocksworld import initial_scene, placements, plan, read_problem
from petri_imitation.task.plans import plan_observation
from petri_imitation.world.layout import LOCATION_X_MM


def _problem(tmp_path: Path, text: str):
    path = tmp_path / "p.pddl"
    path.write_text(text)
    return read_problem(path)


UNSTACK = """(define (problem unstack) (:domain blocks) (:objects x y z)
(:init (ontable x) (on y x) (ontable z) (clear y) (clear z) (handempty))
(:goal (and (on x z) (on y x))))"""


def test_plan_with_the_goal_search_and_the_uncovering_rule(tmp_path: Path) -> None:
    problem = _problem(tmp_path, UNSTACK)
    assert problem.blocks == ("a", "b", "c") and problem.names == {"a": "x", "b": "y", "c": "z"}
    moves = plan(problem)
    assert [(m.block, m.target) for m in moves] == [("b", "table"), ("a", "c"), ("b", "a")]
    steps = placements(problem, moves)
    assert [(s.block, s.location, s.onto) for s in steps] == [("b", "CR", ()), ("a", "CL", ("c",)),
                                                              ("b", "CL", ("a",))]
    task = train([plan_observation(initial_scene(problem), steps, LOCATION_X_MM)])
    # a (under b at the start) may only move once b has been taken off: b's new state is a self-loop
    t_move_a = "t2"
    assert task.net.transition(t_move_a).meta["block"] == "a"
    assert "b_CR_table" in task.net.preset(t_move_a) and "b_CR_table" in task.net.postset(t_move_a)
    with pytest.raises(NotEnabledError):
        task.net.fire(task.net.initial_marking, t_move_a)
    assert len(task.reachable_markings()) == 4 and len(task.dead_markings()) == 1


def test_bad_problems_are_refused(tmp_path: Path) -> None:
    with pytest.raises(TaskError, match="does not say where"):
        _problem(tmp_path, "(define (problem p) (:objects a b) (:init (ontable a)) (:goal (and (on a b))))")
    with pytest.raises(TaskError, match="unbalanced"):
        _problem(tmp_path, "(define (problem p) (:objects a b)")
    five = "(define (problem p) (:objects a b c d e) (:init (ontable a) (ontable b) (ontable c) (ontable d) " \
           "(ontable e)) (:goal (and (on a b))))"
    with pytest.raises(TaskError, match="5 towers"):
        plan(_problem(tmp_path, five))


def test_a_shared_problem_is_learned_and_imitated_in_the_world(shared_dir: Path, tmp_path: Path) -> None:
    from petri_imitation.experiments._blocksworld_study import run_blocksworld_study

    path = shared_dir / "data" / "blocksworld" / "nao_stack3.pddl"
    data, files = run_blocksworld_study([path], seed=0, out=tmp_path, runs=1)
    assert (tmp_path / "blocksworld.md").exists() and all(f.exists() for f in files)
    row = data["problems"][0]
    assert row["blocks"] == 3 and row["plan_length"] == 2
    assert row["exact_success_rate"] == 1.0 and row["subset_success_rate"] == 1.0, data["failures"]


def _physically_possible(problem) -> tuple[int, int]:
    from collections import Counter

    steps = placements(problem, plan(problem))
    task = train([plan_observation(initial_scene(problem), steps, LOCATION_X_MM)])
    markings = task.reachable_markings()
    assert len(markings) >= len(steps) + 1
    for marking in markings:
        scene = task.scene(marking)
        spots = Counter(s.location for s in scene.values() if s.on_table)
        tops = Counter(s.support for s in scene.values() if not s.on_table)
        assert max(spots.values()) == 1 and max(tops.values(), default=1) == 1, marking.named()
    assert [task.is_goal(m) for m in task.dead_markings()] == [True]
    return len(markings), len(steps)


def test_every_reachable_marking_of_a_learned_plan_is_physically_possible(shared_dir: Path) -> None:
    from petri_imitation.task.blocksworld import generated_problem

    # without the uncovering rule's location part, these nets reach states with two towers on one spot
    assert _physically_possible(generated_problem(6)) == (8, 7)
    assert _physically_possible(read_problem(shared_dir / "data/blocksworld/ipc2000-typed/instance-4.pddl")) == (7, 6)
