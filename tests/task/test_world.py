"""Observation from watched demonstrations and imitation in the block world, through the camera (a few runs
only; the success rates are measured by ``petri-imitation experiment task-2block|task-3block``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from petri_imitation.experiments.scoring import in_world_terms
from petri_imitation.experiments.session import physical_world, run_task
from petri_imitation.states import ObjectState
from petri_imitation.task import TaskError, load_task_net, rollout, trace_of, train
from petri_imitation.task.observe import Recording, observe
from petri_imitation.world.layout import TASKS
from tests.learned import learned

ROOT = Path(__file__).resolve().parents[2]


def test_watched_demonstrations_in_both_orders_give_the_concurrent_net() -> None:
    td = TASKS["three_blocks"]
    seen = learned("three_blocks", 2, 0)
    observations = seen.watched.observations
    for observation, order in zip(observations, td.orders(), strict=True):
        assert [m.block for m in observation.motions] == [p.block for p in order]
        assert in_world_terms(observation.final, seen.task.positions_mm) == td.goal_scene()  # named its own way
    task = train(observations)
    assert task.net.n_places == 6 and task.net.n_transitions == 3
    assert [trace_of(task, o) for o in observations] == [["t1", "t2", "t3"], ["t2", "t1", "t3"]]
    assert len(task.reachable_markings()) == 5


def test_the_watched_scenes_are_the_true_ones_and_the_tracks_close_to_the_true_centres() -> None:
    seen = learned("three_blocks", 2, 0)
    for episode, recording in zip(seen.episodes, seen.watched.recordings, strict=True):
        true_scenes = {tuple(sorted(s.items())) for s in episode.scenes}
        where = seen.task.positions_mm
        assert {tuple(sorted(in_world_terms(s, where).items())) for s in recording.scenes} <= true_scenes
        final_true = episode.block_track_mm("red")[-1]
        assert np.linalg.norm(recording.positions_mm("red")[-1] - final_true) < 5.0


def _recording(moves: dict[str, np.ndarray]) -> Recording:
    """Frames at 6 fps: all still, then the given blocks displaced along their paths, then still."""
    scenes_before = {"red": ObjectState("red", "L"), "blue": ObjectState("blue", "R")}
    scenes_after = dict(scenes_before, red=ObjectState("red", "C"))
    rec = Recording(("blue", "red"))
    n = 18
    for k in range(n):
        rec.times_s.append(k / 6)
        frame = {}
        for block, path in moves.items():
            x, y = path[min(max(k - 4, 0), len(path) - 1)]
            frame[block] = (float(x), float(y))
        rec.positions.append(frame)
        rec.scenes.append(scenes_before if k < 10 else scenes_after)
    return rec


def test_small_apparent_motions_of_other_blocks_are_occlusion() -> None:
    red = np.column_stack([np.linspace(-100, 0, 6), 20 + 40 * np.sin(np.linspace(0, np.pi, 6))])
    blue = np.column_stack([100 + np.array([0, 3, 6, 3, 0, 4.0]), np.full(6, 20.0)])
    observation = observe(_recording({"red": red, "blue": blue}))
    assert [m.block for m in observation.motions] == ["red"]
    assert observation.final["blue"] == ObjectState("blue", "R")
    both = np.column_stack([np.linspace(100, 40, 6), np.full(6, 20.0)])
    with pytest.raises(TaskError, match="moved at once"):
        observe(_recording({"red": red, "blue": both}))


def test_a_recording_needs_frames_that_show_every_block() -> None:
    from petri_imitation.embodiment import Percept

    with pytest.raises(TaskError, match="never saw every block"):
        Recording.from_percepts([Percept({}, still=True)] * 5, name="blank")


def test_exact_and_subset_imitation_in_the_world() -> None:
    seen = learned("two_blocks", 3, 0)
    task = load_task_net(ROOT / "pnml_models" / "two_blocks.pnml")  # the saved net and the robot's perception
    td = TASKS["two_blocks"]
    run, _ = run_task(task, physical_world(td.initial_scene(), td.initial_x_mm, seed=1, executor="hand"),
                      seen.perception)
    assert run.world_at_goal and run.reached_goal and run.fired == ["t1", "t2"]
    after_t1 = task.net.fire(task.net.initial_marking, "t1")
    middle = task.scene(after_t1)
    world = physical_world(middle, td.initial_x_mm, seed=2, executor="hand", positions_mm=task.positions_mm)
    run, _ = run_task(task, world, seen.perception)
    assert run.world_at_goal and run.fired == ["t2"] and run.start == dict(after_t1.named())


def test_an_unknown_start_state_stops_imitation_with_its_cause() -> None:
    seen = learned("two_blocks", 3, 0)
    task = seen.task
    scene = {"red": ObjectState("red", "L"), "blue": ObjectState("blue", "CR")}
    run, _ = run_task(task, physical_world(scene, {}, seed=3, executor="hand"), seen.perception)
    assert not run.reached_goal and run.fired == [] and not run.world_at_goal
    assert "nobody to ask" in run.reason and "unknown states: blue block on the table at" in run.reason


@pytest.mark.parametrize("task_name", ["two_blocks", "three_blocks"])
def test_shipped_nets_are_reproduced_by_the_code(task_name: str) -> None:
    from petri_imitation.experiments._imitation_study import SHIPPED

    file, demos, seed = SHIPPED[task_name]
    shipped = load_task_net(ROOT / "pnml_models" / file)
    made = learned(task_name, demos, seed).task  # what shipped_task_net learns, cached for the other tests
    assert made.net.structurally_equal(shipped.net) and made.goal == shipped.goal
    assert made.positions_mm == shipped.positions_mm
    for tid, transition in made.net.transitions.items():
        saved = shipped.net.transition(tid).meta
        assert {k: transition.meta[k] for k in ("action", "block", "instances")} == \
            {k: saved[k] for k in ("action", "block", "instances")}
        # the motion models replay alike (to 0.5 mm), whatever float noise the fit has on another machine
        for start, goal in (((-100.0, 20.0), (0.0, 20.0)), ((165.0, 20.0), (0.0, 60.0))):
            np.testing.assert_allclose(rollout(transition.meta["motion"], start, goal, samples=50),
                                       rollout(saved["motion"], start, goal, samples=50), atol=0.5)
    for pid in made.net.place_ids:
        assert made.meaning(pid) == shipped.meaning(pid)
        assert made.net.place(pid).name == shipped.net.place(pid).name


def test_the_nao_arms_imitate_the_three_block_task_through_the_camera() -> None:
    seen = learned("three_blocks", 2, 0)
    td = TASKS["three_blocks"]
    world = physical_world(td.initial_scene(), td.initial_x_mm, seed=7, executor="nao")
    run, _ = run_task(seen.task, world, seen.perception)
    assert run.world_at_goal and run.reached_goal, run.reason
    assert run.fired in (["t1", "t2", "t3"], ["t2", "t1", "t3"])
    assert sorted(e["block"] for e in world.executions) == ["blue", "green", "red"]
    sides = {e["block"]: e["side"] for e in world.executions}
    assert sides["red"] == "left" and sides["blue"] == "right"  # each arm reaches both ends of its block's move


def test_the_person_sets_a_block_back_on_its_spot_when_the_coarse_names_call_both_the_same() -> None:
    """Red stands 30 mm from L, still nearest L in the world's names: the person's correction towards
    'red on the table at L' moves it back (a robot that learned positions sees a new spot there)."""
    from petri_imitation.world.layout import Placement

    td = TASKS["two_blocks"]
    scene = td.initial_scene()
    world = physical_world(scene, td.initial_x_mm, seed=0, executor="hand")
    world.person.place(Placement("red", "L"), offset_mm=30.0)
    world.world.settle()
    assert world.truth()["red"] == scene["red"]  # the same state in the world's names
    record = world.correct(scene)
    assert record["kind"] == "place" and record["blocks"] == ["red"]
    assert abs(world.world.block("red").pose().x_mm - (-100.0)) <= world.SPOT_TOLERANCE_MM
