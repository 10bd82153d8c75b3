"""The loop in the physical world, through the camera: errors seen, taught, recovered; perception's limits.

The perception is learned by watching two demonstrations (no misaligned state in them); it keeps
learning from each still frame it reads, so the green block released 14 mm off-centre on red and
blue is read as a new, misaligned state, not snapped to the goal state.
"""

from __future__ import annotations

import copy

import pytest

from petri_imitation import experiments
from petri_imitation.experiments._recovery_faults import FaultSpec, physical_world_for
from petri_imitation.experiments.session import run_task
from petri_imitation.recovery import person_help
from tests.learned import learned


def _misaligned(task, seen, seed=0):
    """The plain-hand physical world with green released 14 mm off-centre at t3."""
    run = task.net.fire_sequence(task.net.initial_marking, ["t1", "t2", "t3"])
    return physical_world_for(FaultSpec("misalign_medium", 2, "misalign"), task, run, seed=seed, executor="hand",
                              offset_mm=14.0)


def test_the_misaligned_green_block_is_seen_taught_once_then_corrected_alone():
    seen = learned()
    world = _misaligned(seen.task, seen)
    first, _ = run_task(seen.task, world, seen.perception, helper=person_help(world))
    assert first.asked == 1 and first.taught == 1 and first.world_at_goal, first.reason
    unknown = [e for e in first.events if e.kind == "unknown_error"]
    assert unknown and any("green" in p and p.endswith("_mis") for p in unknown[0].detail["unknown"])
    assert {"t3fail", "t4"} <= set(first.net.transition_ids)
    watched = [e for e in first.events if e.kind == "correction_watched"]
    assert watched and watched[0].detail["block"] == "green"  # the robot filmed the person's fix
    t4 = first.net.transition("t4").meta
    assert t4["motion"]["kind"] == "dmp" and t4["block"] == "green"  # ... and modelled it as a DMP
    again = _misaligned(first.task, seen, seed=1)
    second, _ = run_task(first.task, again, seen.perception, helper=person_help(again))
    assert second.asked == 0 and second.fired == ["t1", "t2", "t3", "t4"] and second.world_at_goal
    replay = [o for o in second.outcomes if o["transition"] == "t4"]
    assert replay and replay[0]["ok"] and replay[0]["arm"] == "hand"  # carried along the DMP, not a scripted tap


def test_without_online_learning_the_new_situation_is_unreadable_not_snapped_to_the_goal():
    seen = learned()
    blind = copy.deepcopy(seen.perception)
    blind.learn_online = False  # the map of the demonstrations alone, no new unit for the new situation
    result, _ = run_task(seen.task, _misaligned(seen.task, seen), blind)
    unknown = [e for e in result.events if e.kind == "unknown_error"]
    assert not result.reached_goal and not result.world_at_goal and unknown  # noticed, not snapped to the goal
    assert unknown[0].detail["unseen"] == ["green"] and unknown[0].detail["unknown"] == []  # no unit reads it


def test_a_person_undoing_a_step_is_recovered_by_search():
    seen = learned()
    task = seen.task
    run = task.net.fire_sequence(task.net.initial_marking, ["t1", "t2", "t3"])
    spec = FaultSpec("interference", 2, "interference", tuple(p for p, n in run[0].named().items() if n))
    world = physical_world_for(spec, task, run, seed=0, executor="hand")  # during t3 a person puts all back
    result, _ = run_task(task, world, seen.perception, helper=person_help(world))
    kinds = [e.detail.get("recovery") for e in result.events if e.kind == "known_error"]
    assert result.world_at_goal and kinds == ["backward"] and result.asked == 0
    assert result.fired == ["t1", "t2", "t3", "t1", "t2", "t3"]


def test_a_blank_frame_after_an_action_is_waited_out():
    seen = learned()
    task = seen.task
    run = task.net.fire_sequence(task.net.initial_marking, ["t1", "t2", "t3"])
    world = physical_world_for(FaultSpec("noise", 0, "noise"), task, run, seed=0, executor="hand")
    result, _ = run_task(task, world, seen.perception, helper=person_help(world))
    assert result.world_at_goal and result.asked == 0 and result.fired == ["t1", "t2", "t3"]


@pytest.mark.parametrize("fault", ["frozen", "blank"])
def test_a_broken_camera_stops_learning_with_a_clear_message(fault):
    from petri_imitation.experiments.session import learn_by_watching
    from petri_imitation.task import TaskError
    from petri_imitation.vision import VisionError
    from petri_imitation.world.layout import TASKS

    with pytest.raises((TaskError, VisionError), match="frozen|blank"):
        learn_by_watching(TASKS["two_blocks"], demos=1, seed=0, camera_fault=fault)


def test_the_symbolic_world_is_named_as_the_fast_mode(tmp_path):
    result = experiments.run("recovery-unknown", out=tmp_path, world="symbolic")
    assert result.data["perception"] == "symbolic" and result.data["learned_once_then_alone"]
    assert "fast mode" in result.data["world"]


def test_green_knocked_onto_its_end_is_set_right_by_the_learned_turn_of_the_nao_wrist():
    """Released 40 mm off, green slips off red and stands on its end: the person turns it flat as they
    carry it back; the robot watches, learns the path and the turn, and next time does both itself."""
    seen = learned()
    task = seen.task
    run = task.net.fire_sequence(task.net.initial_marking, ["t1", "t2", "t3"])

    def knocked(current, seed):
        return physical_world_for(FaultSpec("misalign_large", 2, "misalign_large:t3"), current, run, seed=seed,
                                  executor="nao")

    world = knocked(task, 0)
    first, _ = run_task(task, world, copy.deepcopy(seen.perception), helper=person_help(world))
    assert first.taught == 1 and first.world_at_goal, first.reason
    motion = first.net.transition("t4").meta["motion"]
    assert motion["kind"] == "dmp" and abs(motion["end_tilt_deg"]) < 5.0  # watched: it ends lying flat
    again = knocked(first.task, 1)
    second, _ = run_task(first.task, again, copy.deepcopy(seen.perception), helper=person_help(again))
    assert second.asked == 0 and second.fired == ["t1", "t2", "t3", "t4"] and second.world_at_goal, second.reason
    replay = [o for o in second.outcomes if o["transition"] == "t4"]
    assert replay[0]["ok"] and abs(abs(replay[0]["wrist_turn_deg"]) - 90.0) < 10.0  # the NAO's wrist turned it
