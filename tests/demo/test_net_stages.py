"""The net stages on their own (no learned net: the thesis example): pictures, PNML, reachability, checks."""

from __future__ import annotations

import json
import warnings

import pytest

from petri_imitation import pnml
from petri_imitation.demo import run_demo
from petri_imitation.demo.net_stages import NET_STAGES, witness_text
from petri_imitation.logic.checker import Witness
from petri_imitation.petrinet import thesis_example_net


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the stages catch the Graphviz fallback warning themselves
        return run_demo(out, task="two-blocks", seed=0, engine="builtin", stages=NET_STAGES)


def test_files_written_and_linked(demo_run):
    out = demo_run.out
    for name in ("report.html", "report.md", "demo.json", "net.pnml", "figures/net.svg",
                 "figures/reachability_tree.svg", "figures/reachability_graph.svg"):
        assert (out / name).is_file(), name
    page = (out / "report.html").read_text()
    for picture in ("figures/net.svg", "figures/reachability_tree.svg", "figures/reachability_graph.svg"):
        assert f'src="{picture}"' in page
    assert 'href="net.pnml"' in page
    assert (out / "report.md").read_text().count("![") == 3


def test_pnml_is_the_net(demo_run):
    assert pnml.load(demo_run.out / "net.pnml").structurally_equal(thesis_example_net())


def test_reachability_facts(demo_run):
    data = demo_run.results["reachability"].data
    assert (data["states"], data["edges"], data["tree_nodes"]) == (5, 5, 6)
    assert data["dead"] == ["(0, 0, 0, 0, 1)"] and data["repeated"] == ["(0, 0, 1, 1, 0)"]


def test_property_checks_with_witnesses(demo_run):
    data = demo_run.results["properties"].data
    facts = data["analysis"]
    assert (facts["bounded"], facts["safe"], facts["live"], facts["quasi_live"]) == (True, True, False, True)
    assert facts["deadlock_witness"] in (["t1", "t2", "t3"], ["t2", "t1", "t3"])
    checks = data["task_checks"]
    assert {name: c["verdict"] for name, c in checks.items()} == {
        "goal_always_reachable": True, "no_dead_but_goal": True,
        "one_token_per_block": None,  # the thesis example names no block: nothing to check, and it says so
        "all_places_markable": True,
    }
    assert "nothing to check: the net names no block" in checks["one_token_per_block"]["witness"]["note"]
    page = (demo_run.out / "report.html").read_text()
    assert "shortest firing sequence t1 t2 t3" in page
    assert page.count('class="badge fail"') == 0 and page.count('class="badge ok"') >= 7


def test_summary_prints_the_markings(demo_run):
    lines = demo_run.summary_lines()
    assert "  t3   mu3 = (0, 0, 0, 0, 1)   {p5: 1}" in lines
    assert any(line.startswith("Reachability: 5 markings, 5 edges") for line in lines)


def test_report_names_no_missing_file(demo_run):
    saved = json.loads((demo_run.out / "demo.json").read_text())
    written = [f for s in saved["stages"] for f in s["files"]]
    assert "net.pnml" in written and all((demo_run.out / f).is_file() for f in written)
    assert "figures/net.dot" in written  # the built-in layout leaves the DOT text beside the picture


def test_witness_text():
    w = Witness("path", transitions=["t1", "t2"], markings=[[1, 0], [0, 1], [0, 0]], note="dead")
    assert witness_text(w) == "firing t1 t2 reaching (0, 0); dead"
    assert witness_text(None).startswith("holds in every reachable marking")
    lasso = Witness("lasso", transitions=["a"], markings=[[1], [0]], cycle_transitions=["b", "c"])
    assert witness_text(lasso) == "firing a reaching (0,); then repeating b c"


def test_block_conservation_check_can_fail():
    from petri_imitation.demo.net_stages import _one_token_per_block
    from petri_imitation.task import learn_task
    from petri_imitation.task.plans import task_observations
    from petri_imitation.world.layout import LOCATION_X_MM, TASKS

    task = learn_task(task_observations(TASKS["two_blocks"], LOCATION_X_MM))
    assert _one_token_per_block(task.net, task).verdict is True
    broken = task.net.copy()
    broken.add_transition("copy_red")
    broken.add_arc("red_L_table", "copy_red")
    broken.add_arc("copy_red", "red_L_table", weight=2)  # a second red token out of nothing
    result = _one_token_per_block(broken, task)
    assert result.verdict is False and "copy_red" in result.witness.transitions
