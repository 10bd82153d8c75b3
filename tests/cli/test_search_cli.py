"""``petri-imitation search`` on PNML files."""

from __future__ import annotations

import json

import pytest

from petri_imitation.cli.main import main
from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml import dump
from tests.nets import build_net


@pytest.fixture
def thesis_file(tmp_path):
    path = tmp_path / "thesis.pnml"
    dump(thesis_example_net(), path)
    return str(path)


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_search_json_all_shortest(thesis_file, capsys):
    data = _json(capsys, ["search", thesis_file, "--goal", "(0,0,0,0,1)", "--all-shortest", "--json"])
    assert data["reachable"] is True and data["length"] == 3
    assert sorted(data["sequences"]) == [["t1", "t2", "t3"], ["t2", "t1", "t3"]]
    assert data["sequence"] in data["sequences"]
    net = thesis_example_net()
    assert net.fire_sequence(None, data["sequence"])[-1] == (0, 0, 0, 0, 1)


def test_search_from_and_predicates(thesis_file, capsys):
    data = _json(capsys, ["search", thesis_file, "--goal", "p5>=1", "--from", "p1=1, p4=1", "--json"])
    assert data["sequence"] == ["t1", "t3"] and data["from"] == [1, 0, 0, 1, 0]
    assert "sequences" not in data
    data = _json(capsys, ["search", thesis_file, "--goal", "p5=1", "--from", "(0,1,1,0,0)", "--json"])
    assert data["sequence"] == ["t2", "t3"]
    data = _json(capsys, ["search", thesis_file, "--goal", "p5=1, p1=1", "--json"])
    assert data["reachable"] is False and data["proof"] == "state_equation" and data["sequence"] is None


def test_search_costs_and_text(tmp_path, capsys):
    net = PetriNet("routes")
    for p, k in (("s", 1), ("m", 0), ("done", 0)):
        net.add_place(p, k)
    for t in ("a", "b1", "b2"):
        net.add_transition(t)
    for s, d in (("s", "a"), ("a", "done"), ("s", "b1"), ("b1", "m"), ("m", "b2"), ("b2", "done")):
        net.add_arc(s, d)
    path = tmp_path / "routes.pnml"
    dump(net, path)
    data = _json(capsys, ["search", str(path), "--goal", "done=1", "--costs", "a=5", "--json"])
    assert data["sequence"] == ["b1", "b2"] and data["cost"] == 2.0
    assert main(["search", str(path), "--goal", "done=1"]) == 0
    out = capsys.readouterr().out
    assert "reachable: yes, length 1" in out and "sequence: a" in out
    assert main(["search", str(path), "--goal", "done=2"]) == 0
    assert "reachable: no (the state equation" in capsys.readouterr().out


def test_search_errors_are_one_line(thesis_file, capsys):
    assert main(["search", thesis_file, "--goal", "p5=1, p9>=2"]) == 1
    err = capsys.readouterr().err
    assert "unknown place 'p9'" in err and "column 7" in err and len(err.strip().splitlines()) == 1
    assert main(["search", thesis_file, "--goal", "p5=1", "--costs", "zz=1"]) == 1
    assert "unknown transition 'zz'" in capsys.readouterr().err
    assert main(["search", thesis_file, "--goal", "p5=1", "--from", "p1>=1"]) == 1
    assert "not allowed" in capsys.readouterr().err


def test_search_limit_reports_unknown(tmp_path, capsys):
    net = PetriNet("pump")
    net.add_place("p1", 1)
    net.add_place("p2")
    net.add_transition("t1")
    net.add_arc("p1", "t1")
    net.add_arc("t1", "p1")
    net.add_arc("t1", "p2")
    path = tmp_path / "pump.pnml"
    dump(net, path)
    data = _json(capsys, ["search", str(path), "--goal", "p2=500", "--max-states", "20", "--json"])
    assert data["reachable"] is None and data["stop_reason"] == "max_states" and data["complete"] is False


def _solver_noisy_net() -> PetriNet:
    """The issue's MILP-failure net: HiGHS prints a line to C-level stdout while solving it."""
    return build_net([("p0", 1), ("p1", 2)], ["t0", "t1", "t3", "t4"],
                     [("p0", "t0"), ("t0", "p0"), ("p0", "t1", 2), ("p1", "t1", 3), ("t1", "p1", 3), ("p1", "t3", 2),
                      ("t3", "p0"), ("p0", "t4"), ("p1", "t4", 2), ("t4", "p0", 3)])


def test_search_json_stays_json_when_the_solver_prints(tmp_path, capfd):
    """Whatever the LP/MILP solver writes to file descriptor 1 goes to stderr, not into the JSON."""
    path = tmp_path / "milp.pnml"
    dump(_solver_noisy_net(), path)
    assert main(["search", str(path), "--goal", "p0=0, p1>=2", "--json"]) == 0
    out = capfd.readouterr().out
    data = json.loads(out)
    assert data["reachable"] is False


def test_native_stdout_goes_to_stderr_inside_the_guard(capfd):
    import os

    from petri_imitation.analysis._quiet import native_stdout_to_stderr

    with native_stdout_to_stderr():
        os.write(1, b"from C\n")
    os.write(1, b"after\n")
    got = capfd.readouterr()
    assert got.out == "after\n" and "from C" in got.err
