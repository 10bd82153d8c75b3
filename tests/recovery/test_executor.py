"""The executor with recovery in the symbolic world: known errors, the learned correction, safe stops."""

from __future__ import annotations

from petri_imitation.embodiment.symbolic import SymbolicPerception, SymbolicWorld, occluded
from petri_imitation.experiments.scoring import score_run
from petri_imitation.recovery import RecoveringExecutor, person_help
from petri_imitation.states import ObjectState

GREEN_MIS = ObjectState("green", "C", "blue+red", aligned=False)


def misalign(before, after, transition):
    return {**after, "green": GREEN_MIS}


def run(task, start, **world):
    w = SymbolicWorld(dict(start), **world)
    return score_run(RecoveringExecutor(task, helper=person_help(w)).run(w, SymbolicPerception()), w), w


def test_the_unknown_error_is_learned_once_then_recovered_alone(three):
    first, w = run(three.task, three.start, faults={2: misalign})
    assert first.reached_goal and first.asked == 1 and first.taught == 1
    assert w.truth() == three.goal and first.world_at_goal and first.world == "symbolic"
    grown = first.task
    assert {"t3fail", "t4"} <= set(grown.net.transition_ids)
    assert {"green_C_blue+red_mis", "blue_?_table"} <= set(grown.net.place_ids)  # green hid blue from the camera
    second, w2 = run(grown, three.start, faults={2: misalign})
    assert second.reached_goal and second.asked == 0 and second.fired == ["t1", "t2", "t3", "t4"]
    assert w2.truth() == three.goal and second.task is grown


def test_a_person_doing_part_of_the_task_is_skipped(three):
    def helps(before, after, transition):
        return {**after, "blue": ObjectState("blue", "CR", "table")}

    result, _ = run(three.task, three.start, faults={0: helps})
    kinds = [e.detail.get("recovery") for e in result.events if e.kind == "known_error"]
    assert result.reached_goal and kinds == ["forward"] and result.fired == ["t1", "t3"]


def test_noise_is_looked_at_again_not_learned(three):
    result, _ = run(three.task, three.start, noise={1: lambda s: {**s, "red": ObjectState("red", "C", "table")}})
    assert result.reached_goal and result.asked == 0 and result.count("perception_noise") == 1


def test_a_wrong_correction_is_refused_and_the_person_asked_again(three):
    result, _ = run(three.task, three.start, faults={2: misalign}, person_blunders=1)
    refused = [e for e in result.events if e.kind == "extension_refused"]
    assert result.reached_goal and result.asked == 2 and len(refused) == 1
    assert any("goal_reachable" in r for r in refused[0].detail["reasons"])
    assert all(report.accepted == (i == 1) for i, (_, report) in enumerate(result.extensions))


def test_no_help_stops_safely(three):
    result, w = run(three.task, three.start, faults={2: misalign}, helps=False)
    assert not result.reached_goal and "stopped safely" in result.reason
    assert result.task is three.task and w.actions == 3


def test_imitation_is_the_executor_with_nobody_to_ask(three):
    w = SymbolicWorld(dict(three.start), faults={2: misalign})
    result = RecoveringExecutor(three.task).run(w, SymbolicPerception())
    assert not result.reached_goal and "nobody to ask" in result.reason and result.fired == ["t1", "t2", "t3"]
    clean = RecoveringExecutor(three.task).run(SymbolicWorld(dict(three.start)), SymbolicPerception())
    assert clean.reached_goal and clean.fired == ["t1", "t2", "t3"] and clean.deviations == 0


def test_a_noisy_first_look_is_looked_at_again(three):
    result, _ = run(three.task, three.start, noise={0: lambda s: {**s, "red": ObjectState("red", "?", "table")}})
    assert result.reached_goal and result.asked == 0 and result.fired == ["t1", "t2", "t3"]


def test_a_correction_shown_outside_any_run_is_used_the_next_time(three):
    from petri_imitation.recovery import learn_correction

    error = occluded({**three.goal, "green": GREEN_MIS})  # as the camera sees it: blue hidden
    grown, ext, report = learn_correction(three.task, error, three.goal)
    assert report.accepted and ext.failed == "t3" and grown.net is ext.net
    result, world = run(grown, three.start, faults={2: misalign})
    assert result.reached_goal and result.asked == 0 and result.fired[-1] == "t4"


def test_a_learned_correction_that_would_strand_a_new_error_is_refused(three):
    from petri_imitation.recovery import learn_correction

    # taught without the occlusion: t4 takes green_mis alone back to the goal
    grown, _, first = learn_correction(three.task, {**three.goal, "green": GREEN_MIS}, three.goal)
    assert first.accepted
    result, _ = run(grown, three.start, faults={2: misalign})
    # the run's error also hides blue; t4 would fire there too and leave blue_? stranded
    assert not result.reached_goal and result.asked == 3 and result.taught == 0
    assert all("no_new_deadlocks" in " ".join(r.reasons) for _, r in result.extensions)
