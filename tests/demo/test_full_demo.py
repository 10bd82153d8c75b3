"""The whole demo on the 3-block task: every stage runs and leaves its artefacts in the report."""

from __future__ import annotations

import json

import pytest

from petri_imitation import pnml
from petri_imitation.demo import default_stages, run_demo
from petri_imitation.demo.motion_stages import motion_layer_present
from petri_imitation.report.browser import check_in_browser, find_chromium
from petri_imitation.task import load_task_net


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    return run_demo(tmp_path_factory.mktemp("full"), task="three-blocks", seed=0, engine="builtin", world="physics")


def test_every_stage_ran(full_run):
    names = [t.name for t in full_run.timings]
    assert names == [s.name for s in default_stages("three-blocks")]
    assert names[:3] == ["engine", "watch", "perceive"] and names[-3:] == ["imitate", "recover", "teach"]
    assert ("recognise" in names) == motion_layer_present()


def test_the_robot_learns_from_what_the_camera_shows(full_run):
    data = full_run.results["perceive"].data
    assert data["source"] == "camera" and data["still_frames"] >= 20  # judged still from the frames alone
    assert data["accuracy"] >= 0.9, data  # scored afterwards against the world's true states
    assert (full_run.out / "figures" / "perceived_demonstration_1.png").is_file()


def test_the_thesis_markings_come_first(full_run):
    lines = full_run.summary_lines()
    assert lines[1:5] == [
        "  -    mu0 = (1, 1, 0, 0, 0)   {p1: 1, p2: 1}", "  t1   mu1 = (0, 1, 1, 0, 0)   {p2: 1, p3: 1}",
        "  t2   mu2 = (0, 0, 1, 1, 0)   {p3: 1, p4: 1}", "  t3   mu3 = (0, 0, 0, 0, 1)   {p5: 1}",
    ]


def test_learned_net_is_the_three_block_net(full_run):
    from petri_imitation.experiments.scoring import in_world_terms
    from petri_imitation.states import parse_place_id

    data = full_run.results["learn"].data
    in_world = [in_world_terms({"b": parse_place_id(pid)}, data["positions_mm"])["b"] for pid in data["places"]]
    assert sorted(s.place_id() for s in in_world) == sorted([  # the robot names positions its own way
        "red_L_table", "blue_R_table", "green_R_table", "red_CL_table", "blue_CR_table", "green_C_blue+red"])
    assert data["plan"] in (["t1", "t2", "t3"], ["t2", "t1", "t3"])
    reach = full_run.results["reachability"].data
    assert (reach["states"], reach["edges"]) == (5, 5)  # the five markings of thesis table 6.1
    task = load_task_net(full_run.out / "net.pnml")  # the PNML carries the task: goal and meanings
    assert task.plan() == data["plan"]
    assert pnml.load(full_run.out / "net.pnml").n_transitions == 3


def test_verification_checks_hold_with_the_block_conservation_checked(full_run):
    checks = full_run.results["properties"].data["task_checks"]
    assert all(c["verdict"] is True for c in checks.values())
    red = [p for p in full_run.results["learn"].data["places"] if p.startswith("red_")]
    assert " + ".join(red) + " = 1" in checks["one_token_per_block"]["formula"]


def test_imitation_recovery_and_teaching(full_run):
    imitation = full_run.results["imitate"].data
    assert imitation["goal_reached"] and imitation["fired"] == full_run.results["learn"].data["plan"]
    recover = full_run.results["recover"].data
    assert recover["world"] == "physics" and full_run.results["teach"].data["world"] == "physics"
    assert recover["world_at_goal"] and recover["asked"] == 0 and len(recover["fired"]) == 4  # first action redone
    teach = full_run.results["teach"].data
    assert teach["first"]["asked"] == 1 and teach["first"]["taught"] == 1
    assert teach["second"]["asked"] == 0 and teach["second"]["world_at_goal"]
    assert teach["verification"]["accepted"]
    extended = load_task_net(full_run.out / teach["extended_pnml"])  # written beside the first net
    assert {"t3fail", "t4"} <= set(extended.net.transition_ids) and extended.goal == load_task_net(
        full_run.out / "net.pnml").goal


def test_a_frozen_or_blank_camera_stops_the_demo_where_it_needs_to_see(tmp_path):
    from petri_imitation.demo import StageFailed

    for camera in ("frozen", "blank"):
        with pytest.raises(StageFailed, match="'perceive' failed.*(frozen|blank)"):
            run_demo(tmp_path / camera, task="two-blocks", seed=0, engine="builtin", video=False, camera=camera)


def test_report_pictures_and_files(full_run):
    out = full_run.out
    page = (out / "report.html").read_text()
    for name in ("figures/thesis_net.svg", "figures/demonstration_keyframes.png", "figures/demonstration.gif",
                 "figures/perceived_demonstration_1.png", "figures/demonstration_1.png", "figures/trajectories.png",
                 "figures/net.svg", "figures/reachability_tree.svg", "figures/reachability_graph.svg",
                 "figures/imitation_perceived.png", "figures/imitation_keyframes.png", "figures/imitation.gif",
                 "figures/net_extended.svg", "figures/reachability_tree_extended.svg",
                 "figures/reachability_tree_from_error.svg", "figures/recovery_keyframes.png",
                 "figures/recovery.gif", "figures/recovered_alone_keyframes.png", "figures/recovered_alone.gif"):
        assert (out / name).is_file(), name
        assert f'src="{name}"' in page, name
    assert 'href="net.pnml"' in page and "Timings" in page
    saved = json.loads((out / "demo.json").read_text())
    assert saved["failed"] is None and [s["name"] for s in saved["stages"]] == [t.name for t in full_run.timings]


@pytest.mark.skipif(find_chromium() is None,
                    reason="no Chromium on PATH: apt-get install chromium to run the browser test")
def test_report_renders_in_chromium(full_run):
    seen = check_in_browser(full_run.report.html)
    assert len(seen.images) >= 19
    assert seen.broken == [], seen.images
    assert seen.errors == []
