"""Learning a correction (the thesis's t3fail and t4) and the verified insertion that accepts or refuses it."""

from __future__ import annotations

import io
import json

import pytest

from petri_imitation import PetriNet
from petri_imitation.analysis import reachability_graph
from petri_imitation.recovery import (
    ConsoleHelp,
    HelpRequest,
    RecoveryError,
    ScriptedHelp,
    extend_with_correction,
    recover_known,
    verify_extension,
)
from petri_imitation.states import ObjectState

GREEN_MIS = ObjectState("green", "C", "blue+red", aligned=False)


@pytest.fixture
def misaligned(task, markings):
    """The thesis's unknown error: green set down misaligned on red and blue, and its extension."""
    net, goal, spec = task
    error = {**spec.goal, "green": GREEN_MIS}
    ext = extend_with_correction(net, error, spec.goal, failed="t3", before=markings["m3"], motion=[[0.0, 1.0]])
    return net, goal, error, ext


def test_extension_adds_the_error_place_t3fail_and_t4(misaligned, markings):
    net, goal, _, ext = misaligned
    assert ext.new_places == ["green_C_blue+red_mis"]
    assert (ext.failure, ext.correction) == ("t3fail", "t4")
    new = ext.net
    assert set(new.preset("t3fail")) == set(net.preset("t3"))
    assert new.fire(new.fire(dict(markings["m3"].named()), "t3fail"), "t4") == new.marking(dict(goal.named()))
    assert new.transition("t4").meta["motion"] == [[0.0, 1.0]]
    assert reachability_graph(new).n_states == 6 and len(net.transition_ids) == 3  # the old net is unchanged


def test_thesis_extension_is_accepted_and_then_the_error_is_known(misaligned):
    net, goal, _, ext = misaligned
    report = verify_extension(net, ext.net, goal, ext.error)
    assert report.accepted, report.reasons
    assert set(report.checks) == {"bounded_safe", "language", "goal_reachable", "no_new_deadlocks", "semiflows"}
    again = recover_known(ext.net, ext.error, ext.net.marking(dict(goal.named())))
    assert again.known and again.plan == ["t4"]  # figure 6.7: the robot recovers alone
    json.dumps(report.to_dict())
    assert "| semiflows | yes |" in report.to_markdown()


def test_a_correction_shown_outside_a_run_is_placed_beside_t3(task, misaligned):
    net, _, error, ext = misaligned
    _, _, spec = task
    alone = extend_with_correction(net, error, spec.goal)
    assert (alone.failed, alone.failure) == ("t3", "t3fail")
    assert alone.net.structurally_equal(ext.net)


def test_an_unsafe_extension_is_refused_with_its_reason(misaligned):
    net, goal, _, ext = misaligned
    bad = ext.net.copy()
    bad.remove_arc("green_C_blue+red_mis", "t4")  # the correction no longer takes the misaligned block away
    report = verify_extension(net, bad, goal, ext.error)
    assert not report.accepted
    assert report.checks["bounded_safe"].held is False and "unbounded" in report.checks["bounded_safe"].detail
    assert report.checks["semiflows"].held is False and "t4" in report.checks["semiflows"].detail


def test_a_correction_into_a_dead_end_is_refused(task, misaligned):
    net, goal, error, _ = misaligned
    _, _, spec = task
    fallen = {**spec.goal, "green": ObjectState("green", "L", "table")}
    ext = extend_with_correction(net, error, fallen, failed="t3", before=net.fire_sequence(
        net.initial_marking, ["t1", "t2"])[-1])
    report = verify_extension(net, ext.net, goal, ext.error)
    assert not report.accepted
    assert report.checks["goal_reachable"].held is False
    assert report.checks["no_new_deadlocks"].held is False and "green_L_table" in report.checks[
        "no_new_deadlocks"].witness


def test_changed_nominal_behaviour_is_refused_with_a_witness(misaligned):
    net, goal, _, ext = misaligned
    bad = ext.net.copy()
    bad.add_place("gate")
    bad.add_arc("gate", "t2")  # t2 now needs a token that never comes
    report = verify_extension(net, bad, goal, ext.error)
    assert report.checks["language"].held is False
    assert report.checks["language"].witness[-1] == "t2"
    dropped = verify_extension(net, PetriNet("empty"), goal)
    assert not dropped.accepted and "drops" in dropped.checks["language"].detail


def test_bad_correction_input_is_named(task, markings):
    net, _, spec = task
    with pytest.raises(RecoveryError, match="changed nothing"):
        extend_with_correction(net, spec.goal, spec.goal, failed="t3", before=markings["m3"])
    with pytest.raises(RecoveryError, match="not enabled"):
        extend_with_correction(net, {**spec.goal, "green": GREEN_MIS}, spec.goal, failed="t3",
                               before=markings["m0"])


def test_help_providers(task):
    net, _, spec = task
    request = HelpRequest("t3", net.initial_marking, spec.start, "t3 failed")
    console = ConsoleHelp(input=io.StringIO("\n"), output=io.StringIO())
    answer = console.ask(request)
    assert answer is not None and answer.scene is None  # the robot looks for itself afterwards
    assert "Can you show me" in console.output.getvalue()
    assert ConsoleHelp(input=io.StringIO("n\n"), output=io.StringIO()).ask(request) is None

    def unknown(_request):
        raise LookupError("no correction known")

    assert ScriptedHelp(unknown).ask(request) is None
