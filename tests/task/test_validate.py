"""A learned task PNML is checked when loaded: a broken goal or motion fails at once, naming file and element."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from petri_imitation import pnml
from petri_imitation.task import TaskError, load_task_net, save_task_net, train
from petri_imitation.task.motions import dmp_exemplar

from .helpers import demos


@pytest.fixture(scope="module")
def saved(tmp_path_factory) -> Path:
    task = train(demos("three_blocks"))
    # one transition carries a DMP exemplar, so both motion kinds are exercised
    points = task.net.transition("t1").meta["motion"]["points_mm"]
    task.net.transition("t1").meta["motion"] = dmp_exemplar(points, 0.05, n_basis=5)
    path = tmp_path_factory.mktemp("task") / "three.pnml"
    save_task_net(task, path)
    return path


SENTINEL = 987654.125  # written by our writer, then replaced in the text by what it refuses to write (NaN, inf)


def _edited(saved: Path, tmp_path: Path, edit: Any, text: str | None = None) -> Path:
    net = pnml.load(saved)
    edit(net)
    out = tmp_path / "edited.pnml"
    pnml.dump(net, out)
    if text is not None:
        out.write_text(out.read_text().replace(str(SENTINEL), text, 1))
    return out


def test_the_saved_net_loads(saved: Path) -> None:
    task = load_task_net(saved)
    assert task.plan() == ["t1", "t2", "t3"]


def _set_weight(value: float):
    def edit(net):
        net.transition("t1").meta["motion"]["dmp"]["weights"][0][2] = value
    return edit


def _set_point(value: float):
    def edit(net):
        net.transition("t2").meta["motion"]["points_mm"][3][1] = value
    return edit


def _set_goal(value: Any):
    def edit(net):
        net.meta["task"]["goal"] = value
    return edit


def _drop(transition: str, key: str):
    def edit(net):
        del net.transition(transition).meta[key]
    return edit


def _set_dmp(key: str, value: float):
    def edit(net):
        net.transition("t1").meta["motion"]["dmp"][key] = value
    return edit


@pytest.mark.parametrize(("edit", "text", "message"), [
    (_set_weight(SENTINEL), "NaN", r"transition 't1': motion\.dmp\.weights\[0\]\[2\] = nan is not a finite number"),
    (_set_weight(1e308), None, r"transition 't1': motion cannot be replayed"),
    (_set_point(SENTINEL), "Infinity", r"transition 't2': motion\.points_mm\[3\]\[1\] = inf is not a finite"),
    (_set_point(1e308), None, r"transition 't2': motion cannot be replayed"),
    (lambda net: net.transition("t3").meta.__setitem__("motion", 5), None,
     r"transition 't3': its motion model is not a mapping"),
    (_drop("t2", "block"), None, r"transition 't2' names no block"),
    (_set_dmp("duration", 1e300), None, r"transition 't1': motion cannot be replayed: duration 1e\+300 s"),
    (_set_dmp("dt", 1e-12), None, r"transition 't1': motion cannot be replayed: a roll-out would take"),
    (_set_goal(5), None, r"the task's goal must be a non-empty list of place ids, got 5"),
    (_set_goal([]), None, r"the task's goal must be a non-empty list of place ids, got \[\]"),
    (_set_goal(["nowhere"]), None, r"goal place\(s\) \['nowhere'\] are not places"),
    (_set_goal(["red_L_table", "red_CL_table", "blue_CR_table"]), None, r"the goal puts a block in two states"),
])
def test_a_broken_task_net_fails_on_load_naming_file_and_element(saved, tmp_path, edit, text, message) -> None:
    path = _edited(saved, tmp_path, edit, text)
    with pytest.raises(TaskError, match=r"edited\.pnml: .*" + message):
        load_task_net(path)
