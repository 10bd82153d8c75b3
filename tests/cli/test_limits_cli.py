"""Limits and hostile input on the command line: one message for every command, no traceback, no hang."""

from __future__ import annotations

import json

import pytest

from petri_imitation.cli.main import main
from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml import dump
from tests.nets import build_net


def _pump():
    return build_net([("p1", 1), ("p2", 0)], ["t1"], [("p1", "t1"), ("t1", "p1"), ("t1", "p2")])


@pytest.fixture
def files(tmp_path):
    out = {}
    for name, net in (("thesis", thesis_example_net()), ("pump", _pump())):
        out[name] = str(tmp_path / f"{name}.pnml")
        dump(net, out[name])
    return out


@pytest.mark.parametrize("command", [
    ["analyze", "{thesis}"], ["check", "{thesis}", "--formula", "AG p1 >= 0"],
    ["search", "{thesis}", "--goal", "p5=1"],
])
def test_negative_max_seconds_refused_alike(files, tmp_path, capsys, command):
    argv = [a.format(out=str(tmp_path / "g.svg"), **files) for a in command] + ["--max-seconds", "-1"]
    assert main(argv) != 0
    err = capsys.readouterr().err
    assert "--max-seconds must be 0 or more, got -1" in err and "Traceback" not in err


def test_check_invariant_on_unbounded_net_is_decided_at_once(files, capsys):
    assert main(["check", files["pump"], "--formula", "AG p1 = 1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["results"]["formula"] is True and data["complete"]["formula"] is True  # a P-invariant: p1 = 1


def test_reachability_refuses_big_graphs_after_max_nodes_states(files, tmp_path, capsys):
    out = str(tmp_path / "g.svg")
    assert main(["reachability", files["pump"], "-o", out, "--max-states", "1000000", "--max-nodes", "20"]) != 0
    err = capsys.readouterr().err
    assert "more than max_nodes=20 nodes" in err


def test_unbounded_analyze_lists_every_place_with_a_pump(tmp_path, capsys):
    net = PetriNet("u")
    for p, k in (("run", 1), ("grow", 0), ("idle", 0)):
        net.add_place(p, tokens=k)
    for t in ("pump", "drain"):
        net.add_transition(t)
    for s, d in (("run", "pump"), ("pump", "run"), ("pump", "grow"), ("grow", "drain"), ("drain", "idle")):
        net.add_arc(s, d)
    path = str(tmp_path / "u.pnml")
    dump(net, path)
    assert main(["analyze", path]) == 0
    text = capsys.readouterr().out
    assert "grow, idle" in text and "pump for idle: fire (nothing), then repeat pump drain" in text


def _exploding_net_file(tmp_path) -> str:
    """24 independent places of 2 tokens each: 3**24 markings, far more than any memory limit here."""
    net = build_net([p for i in range(24) for p in ((f"a{i}", 2), (f"b{i}", 0))], [f"t{i}" for i in range(24)],
                    [a for i in range(24) for a in ((f"a{i}", f"t{i}"), (f"t{i}", f"b{i}"))])
    path = str(tmp_path / "wide.pnml")
    dump(net, path)
    return path


def test_max_memory_stops_with_a_clean_error(tmp_path, capsys):
    path = _exploding_net_file(tmp_path)
    limit = _resident_mb() + 150  # the test process holds pytest's imports already
    # the explicit engine stores every marking (the symbolic engine counts the 3**24 at once)
    assert main(["analyze", path, "--max-memory", str(limit), "--max-states", "50000000", "--engine", "explicit"]) != 0
    err = capsys.readouterr().err
    assert f"the limit of {limit} MB (--max-memory) was reached" in err and "Traceback" not in err


def test_max_memory_limit_leaves_room_for_the_address_space_reserved_at_start():
    import mmap

    from petri_imitation.cli.common import _address_space_for

    reserved = mmap.mmap(-1, 256 << 20)  # address space reserved and never touched, as libraries do
    try:
        wanted = (_resident_mb() + 300) << 20
        limit = _address_space_for(wanted)
        size, resident = _address_space_and_resident()
    finally:
        reserved.close()
    # A limit on the address space equal to the resident figure asked for would stop the run
    # far below it: the limit leaves room for what is reserved and untouched.
    assert size - resident >= 256 << 20
    assert abs((limit - wanted) - (size - resident)) < 16 << 20


def _address_space_and_resident() -> tuple[int, int]:
    """This process's address space and resident set now, bytes (from /proc/self/statm)."""
    import os

    with open("/proc/self/statm") as statm:
        size, resident = (int(v) * os.sysconf("SC_PAGE_SIZE") for v in statm.read().split()[:2])
    return size, resident


def _resident_mb() -> int:
    return _address_space_and_resident()[1] >> 20


def test_max_memory_below_what_the_program_holds_is_refused(tmp_path, capsys):
    path = str(tmp_path / "one.pnml")
    net = PetriNet("one")
    net.add_place("p", tokens=1)
    dump(net, path)
    assert main(["analyze", path, "--max-memory", "64"]) != 0
    err = capsys.readouterr().err
    assert "is below the" in err and "the program holds already" in err and "Traceback" not in err


def test_a_blas_thread_pool_loaded_under_the_memory_limit_does_not_hang_the_analysis(tmp_path):
    """scipy's OpenBLAS reserves address space for a thread pool when it loads (one thread a core):
    loaded under ``--max-memory``'s limit, its threads failed to start and the import hung. A
    64-thread pool (as on a 64-core machine) in a fresh process stands for such a machine."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    path = tmp_path / "philosophers.pnml"
    net = PetriNet("philosophers-3")  # a cycle to check for liveness: the graph analysis imports scipy's csgraph
    for i in range(3):
        net.add_place(f"think{i}", tokens=1)
        net.add_place(f"fork{i}", tokens=1)
        net.add_place(f"eat{i}")
        net.add_transition(f"take{i}")
        net.add_transition(f"put{i}")
    for i in range(3):
        for source, target in ((f"think{i}", f"take{i}"), (f"fork{i}", f"take{i}"), (f"fork{(i + 1) % 3}", f"take{i}"),
                               (f"take{i}", f"eat{i}"), (f"eat{i}", f"put{i}"), (f"put{i}", f"think{i}"),
                               (f"put{i}", f"fork{i}"), (f"put{i}", f"fork{(i + 1) % 3}")):
            net.add_arc(source, target)
    dump(net, str(path))
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "64", "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    done = subprocess.run([sys.executable, "-m", "petri_imitation", "analyze", str(path), "--json", "--max-memory",
                           "150"], capture_output=True, text=True, env=env, timeout=60, check=False)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert json.loads(done.stdout)["live"] is not None
