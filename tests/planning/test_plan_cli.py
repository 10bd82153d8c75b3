"""``petri-imitation plan`` on every block-stacking problem of ../shared: grammar-valid nets whose
shortest firing sequence has the optimal plan's length; the 6-block domain net's 7,057 markings."""

from __future__ import annotations

import json
import math

import pytest

from petri_imitation import pnml
from petri_imitation.analysis import reachability_graph, shortest_firing_sequence
from petri_imitation.cli.main import main
from petri_imitation.logic.pnp import pnp_checks
from petri_imitation.task.persist import load_task_net

from ..pnml.helpers import assert_valid, grammar
from .conftest import problems


def plan(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    code = main(["plan", *argv, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def test_every_problem_gives_a_valid_net_of_the_optimal_length(blocks, shared_dir, tmp_path, capsys):
    rng = grammar(shared_dir)
    pairs = problems(blocks)
    assert len(pairs) == 9
    for domain, problem in pairs:
        task_out, domain_out = tmp_path / f"{problem.stem}.pnml", tmp_path / f"{problem.stem}_domain.pnml"
        task = plan(capsys, str(domain), str(problem), "--out", str(task_out))
        whole = plan(capsys, str(domain), str(problem), "--out", str(domain_out), "--domain-net")
        assert task["optimal"] and task["planner"] == "pyperplan-opt" and task["form"] == "task"
        for path in (task_out, domain_out):
            assert_valid(rng, path.read_bytes())
        # the domain net: its shortest firing sequence is an optimal plan, of the planner's length
        net = pnml.load(domain_out)
        best = shortest_firing_sequence(net, net.meta["goal"])
        assert best.reachable and best.length == task["length"] == whole["length"], problem
        # the task net: one transition firing per move; a 4-operator plan makes a move of two actions
        per_move = 2 if "ipc2000" in str(domain) or problem.name == "nao_stack3.pddl" else 1
        loaded = load_task_net(task_out)
        assert len(loaded.plan() or []) == task["length"] // per_move == task["moves"], problem
        assert task["length"] % per_move == 0


def _blocks_world_states(n: int) -> int:
    """Markings of the 4-operator blocks world with ``n`` blocks, counted independently: the
    arrangements of ``n`` blocks into towers (sets of lists, sum over k towers of
    n!/k! * C(n-1, k-1)), hand empty, plus a held block over the arrangements of the others."""
    def towers(m: int) -> int:
        return 1 if m == 0 else sum(math.factorial(m) // math.factorial(k) * math.comb(m - 1, k - 1)
                                    for k in range(1, m + 1))
    return towers(n) + n * towers(n - 1)


def test_six_block_domain_net_has_7057_markings_and_a_12_step_optimum(six_blocks, tmp_path, capsys):
    domain, problem = six_blocks
    out = tmp_path / "six_domain.pnml"
    data = plan(capsys, str(domain), str(problem), "--out", str(out), "--domain-net")
    assert data["net"]["places"] == 110 and data["net"]["transitions"] == 84
    net = pnml.load(out)
    graph = reachability_graph(net)
    assert graph.complete and graph.n_states == 7057 == _blocks_world_states(6)
    best = shortest_firing_sequence(net, net.meta["goal"])
    assert best.length == data["length"] == 12
    assert set(best.sequence or []) <= set(net.transition_ids)


def test_pnp_form_reads_back_to_the_same_net_and_passes_pnp_checks(blocks, tmp_path, capsys):
    domain, problem = blocks / "ipc2000-typed" / "domain.pddl", blocks / "nao_stack3.pddl"
    out = tmp_path / "stack3_pnp.pnml"
    data = plan(capsys, str(domain), str(problem), "--out", str(out), "--pnp")
    assert data["form"] == "pnp" and data["plan"] == ["pick-up(green)", "stack(green, red)", "pick-up(blue)",
                                                      "stack(blue, green)"]
    from petri_imitation.planning.build import plan_from_pddl

    built = plan_from_pddl(domain, problem, form="pnp").net
    again, report = pnml.load_with_report(out)
    assert report.dialect == "JARP PNML"
    assert again.structurally_equal(built)
    assert [p.label for p in again.places.values()] == [p.label for p in built.places.values()]
    assert [t.label for t in again.transitions.values()] == [t.label for t in built.transitions.values()]
    checks = pnp_checks(again)
    assert checks["goal_on_every_path"].verdict is True and checks["safe"].verdict is True
    assert checks["deadlock_before_goal"].verdict is False
    labels = {p.label for p in again.places.values()}
    assert {"init", "goal", "stack_green_red.start", "stack_green_red.exec", "stack_green_red.end"} <= labels


def test_task_net_answers_task_checks(blocks, tmp_path, capsys):
    out = tmp_path / "stack3.pnml"
    plan(capsys, str(blocks / "ipc2000-typed" / "domain.pddl"), str(blocks / "nao_stack3.pddl"), "--out", str(out))
    code = main(["check", str(out), "--task-checks", "--json"])
    result = json.loads(capsys.readouterr().out)
    assert code == 0 and result["results"]["goal_always_reachable"] is True
    assert result["results"]["no_dead_but_goal"] is True
    task = load_task_net(out)
    assert task.blocks == ("a", "b", "c") and task.net.meta["objects"] == {"a": "blue", "b": "green", "c": "red"}
    rows = task.structure_rows()
    assert [r["action"] for r in rows] == ["pick-up(green) stack(green, red)", "pick-up(blue) stack(blue, green)"]
    assert rows[0]["self_loops"] == ["c_CR_table"]  # green goes onto red, which stays where it is


def test_facts_form_and_errors(blocks, tmp_path, capsys):
    out = tmp_path / "facts.pnml"
    data = plan(capsys, str(blocks / "blocks-3op" / "domain.pddl"), str(blocks / "blocks-3op" / "pfile4.pddl"),
                "--out", str(out), "--facts")
    net = pnml.load(out)
    assert data["form"] == "facts" and net.place("on_b1_b4").meta["state"] == "on(b1, b4)"
    assert shortest_firing_sequence(net, net.meta["goal"]).length == data["length"] == 6
    code = main(["plan", str(blocks / "blocks-3op" / "domain.pddl"), str(tmp_path / "none.pddl"), "--out", str(out)])
    assert code == 1 and "none.pddl: no such PDDL file" in capsys.readouterr().err
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (problem p) (:domain blocksworld) (:objects a) (:init (clear a)")
    code = main(["plan", str(blocks / "blocks-3op" / "domain.pddl"), str(bad), "--out", str(out)])
    assert code == 1 and "bad.pddl (domain" in capsys.readouterr().err
    code = main(["plan", str(blocks / "blocks-3op" / "domain.pddl"), str(blocks / "blocks-3op" / "pfile4.pddl"),
                 "--out", str(out), "--planner", "nosuch"])
    assert code == 1 and "planner 'nosuch' is not installed" in capsys.readouterr().err


def test_satisficing_pyperplan_and_fast_downward_when_installed(blocks, tmp_path, capsys):
    domain, problem = blocks / "ipc2000-typed" / "domain.pddl", blocks / "ipc2000-typed" / "instance-4.pddl"
    data = plan(capsys, str(domain), str(problem), "--out", str(tmp_path / "x.pnml"), "--planner", "pyperplan",
                "--facts")
    assert data["planner"] == "pyperplan" and data["length"] >= 12 and not data["optimal"]
    # its plan puts all five blocks down at once: more than the world's four table spots
    code = main(["plan", str(domain), str(problem), "--out", str(tmp_path / "x.pnml"), "--planner", "pyperplan"])
    assert code == 1 and "table spots L, CL, CR, R; --facts writes" in capsys.readouterr().err
    from petri_imitation.planning.pddl import available_planners

    if "fast-downward-opt" not in available_planners():
        pytest.skip("up-fast-downward is not installed (optional)")
    fd = plan(capsys, str(domain), str(problem), "--out", str(tmp_path / "y.pnml"), "--planner", "fast-downward-opt")
    assert fd["length"] == 12


def test_plan_loads_only_its_own_command():
    """``plan`` registers its own subcommand alone: it does not import the camera, the world or the
    experiments that other commands need (about 3 s of CPU before the planner starts)."""
    import subprocess
    import sys

    code = ("import sys\n"
            "from petri_imitation.cli.main import main\n"
            "try:\n    main(['plan', '--help'])\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in ('petri_imitation.vision', 'petri_imitation.world', 'petri_imitation.demo',\n"
            "      'petri_imitation.experiments', 'sklearn') if m in sys.modules))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "--pnp" in done.stdout and done.stdout.strip().splitlines()[-1] == "[]"
    unknown = subprocess.run([sys.executable, "-m", "petri_imitation.cli.main", "nosuch"], capture_output=True,
                             text=True)
    assert unknown.returncode == 2 and "choose from 'analyze', 'check'" in unknown.stderr
