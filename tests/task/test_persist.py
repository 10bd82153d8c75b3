"""Task nets written as PNML keep their meanings, goal and motion models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from petri_imitation import pnml
from petri_imitation.task import TaskError, TaskNet, load_task_net, rollout, save_task_net, train

from .helpers import demos


def test_round_trip_keeps_meanings_goal_and_motions(tmp_path: Path) -> None:
    task = train(demos("three_blocks"))
    path = tmp_path / "three.pnml"
    save_task_net(task, path)
    loaded = load_task_net(path)
    assert loaded.net.structurally_equal(task.net)
    assert loaded.goal == task.goal and loaded.initial_scenes == task.initial_scenes
    for pid in task.net.place_ids:
        assert loaded.meaning(pid) == task.meaning(pid) and loaded.state_of(pid) == task.state_of(pid)
        assert loaded.net.place(pid).name == task.net.place(pid).name
    for tid, transition in task.net.transitions.items():
        for key in ("action", "block", "motion", "instances"):
            assert loaded.net.transition(tid).meta[key] == transition.meta[key]
    # the saved net alone executes: plan to the goal and roll out each action's motion
    assert loaded.plan() == ["t1", "t2", "t3"]
    motion = loaded.net.transition("t3").meta["motion"]
    path_mm = rollout(motion, (150.0, 20.0), (0.0, 60.0))
    assert np.allclose(path_mm[0], (150.0, 20.0)) and np.allclose(path_mm[-1], (0.0, 60.0))
    assert path_mm[:, 1].max() > 60.0  # the lift over the table is kept


def test_external_tools_see_a_plain_pt_net(tmp_path: Path) -> None:
    task = train(demos("two_blocks"))
    path = tmp_path / "two.pnml"
    save_task_net(task, path)
    text = path.read_text()
    assert "<toolspecific" in text and "ptnet" in text
    plain = pnml.load(path)
    assert plain.n_places == 4 and plain.n_transitions == 2


def test_a_net_without_a_task_is_refused(tmp_path: Path) -> None:
    task = train(demos("two_blocks"))
    path = tmp_path / "plain.pnml"
    pnml.dump(task.net, path)
    with pytest.raises(TaskError, match="carries no task"):
        load_task_net(path)
    with pytest.raises(pnml.PNMLError, match="cannot read"):
        load_task_net(tmp_path / "missing.pnml")
    with pytest.raises(TaskError, match="goal place"):
        TaskNet(task.net, ("nowhere",))
