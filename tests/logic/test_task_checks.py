"""``check --task-checks`` on learned task nets: the stored goal and blocks (``meta["task"]``) are what is checked."""

from __future__ import annotations

import json

import pytest

from petri_imitation import pnml
from petri_imitation.cli.main import main
from petri_imitation.logic import LogicError
from petri_imitation.logic.task_checks import blocks_of, task_checks
from petri_imitation.petrinet import thesis_example_net
from petri_imitation.task import save_task_net, train

from ..task.helpers import demos


@pytest.fixture(scope="module")
def learned_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("task") / "three.pnml"
    save_task_net(train(demos("three_blocks")), path)
    return path


def _checks(capsys, path) -> dict:
    main(["check", str(path), "--task-checks", "--json"])
    return json.loads(capsys.readouterr().out)


def test_the_learned_net_passes_on_its_stored_goal_and_blocks(learned_file, capsys):
    net = pnml.load(learned_file)
    assert set(blocks_of(net)) == {"blue", "green", "red"}
    assert blocks_of(net)["red"] == ("red_L_table", "red_CL_table")
    out = _checks(capsys, learned_file)
    assert out["results"] == {"goal_always_reachable": True, "no_dead_but_goal": True,
                              "one_token_per_block": True, "all_places_markable": True}


def test_a_goal_edited_to_the_marking_after_t1_fails_naming_the_marking(learned_file, tmp_path, capsys):
    net = pnml.load(learned_file)
    after_t1 = dict(net.fire(net.initial_marking, "t1").named())
    net.meta["task"]["goal"] = sorted(after_t1)
    edited = tmp_path / "edited.pnml"
    pnml.dump(net, edited)
    out = _checks(capsys, edited)
    assert out["results"]["goal_always_reachable"] is False
    assert out["results"]["no_dead_but_goal"] is False
    dead = out["witnesses"]["no_dead_but_goal"]
    assert dead["marking"] == {"red_CL_table": 1, "blue_CR_table": 1, "green_C_blue+red": 1}
    assert "this dead marking is not the goal: {'red_CL_table': 1" in dead["note"]
    lost = out["witnesses"]["goal_always_reachable"]
    assert lost["marking"] != after_t1 and "can no longer be reached" in lost["note"]


def test_red_holding_two_tokens_breaks_one_token_per_block_naming_red(learned_file, tmp_path, capsys):
    net = pnml.load(learned_file)
    net.set_tokens("red_L_table", 2)
    broken = tmp_path / "two_red.pnml"
    pnml.dump(net, broken)
    out = _checks(capsys, broken)
    assert out["results"]["one_token_per_block"] is False
    assert out["witnesses"]["one_token_per_block"]["blocks"] == ["red"]


def test_nothing_to_check_says_so_instead_of_passing():
    results = task_checks(thesis_example_net())  # no goal, no block
    for name in ("goal_always_reachable", "no_dead_but_goal", "one_token_per_block"):
        assert results[name].verdict is None, name
        assert results[name].witness is not None and results[name].witness.note.startswith("nothing to check")
    assert results["all_places_markable"].verdict is True


@pytest.mark.parametrize(("goal", "message"), [
    ([], "must be a non-empty list"), (5, "must be a non-empty list"), (["nowhere"], "unknown place 'nowhere'"),
])
def test_a_bad_stored_goal_is_refused(learned_file, goal, message):
    net = pnml.load(learned_file)
    net.meta["task"]["goal"] = goal
    with pytest.raises(LogicError, match=message):
        task_checks(net)
