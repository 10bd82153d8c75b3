"""PNP's own C++ PNML loader reads the ``--pnp`` nets as the package wrote them.

The loader is Petri Net Plans' ``XMLPnpPlanInstantiator::loadFromPNML``, driven by
``analysis/pnp_read.cpp`` and built as ``docs/planning.md`` says; the test finds it through
``PETRI_IMITATION_PNP_READER`` and skips without it. For every problem of
../shared/data/blocksworld, and for a conditional PNPgen plan, PNP must read the same places
(names, initial marking), transitions and arcs, find each action's ``.exec`` place and the
goal, and, playing the plan by its own firing rule, fire the sequence the package's engine
fires and end in the same marking, at PNP's goal.
"""

from __future__ import annotations

import os
import subprocess
from collections import Counter
from pathlib import Path

import pytest

from petri_imitation import pnml
from petri_imitation.cli.main import main
from petri_imitation.petrinet.net import PetriNet

from .conftest import problems

READER_ENV = "PETRI_IMITATION_PNP_READER"


@pytest.fixture(scope="module")
def reader() -> Path:
    path = os.environ.get(READER_ENV)
    if not path:
        pytest.skip(f"{READER_ENV} is not set: build PNP's reader as docs/planning.md says (analysis/pnp_read.cpp)")
    if not os.access(path, os.X_OK):
        pytest.skip(f"{READER_ENV}={path} is not an executable file")
    return Path(path)


def pnp_read(reader: Path, net_file: Path) -> dict[str, list[list[str]]]:
    """The lines PNP's loader printed, by kind (``place``, ``transition``, ``arc``, ``fired``, ...)."""
    done = subprocess.run([str(reader), str(net_file)], capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr
    out: dict[str, list[list[str]]] = {}
    for line in done.stdout.splitlines():
        kind, *fields = line.split("\t")
        out.setdefault(kind, []).append(fields)
    return out


def play(net: PetriNet) -> tuple[list[str], int, dict[str, int]]:
    """What pnp_read does, by the package's engine: fire while exactly one transition is enabled."""
    marking = net.initial_marking
    fired: list[str] = []
    enabled = net.enabled_transitions(marking)
    while len(enabled) == 1:
        marking = net.fire(marking, enabled[0])
        fired.append(enabled[0])
        enabled = net.enabled_transitions(marking)
    tokens = {p: n for p, n in zip(net.place_ids, marking.tokens, strict=True) if n}
    return fired, len(enabled), tokens


def assert_same_net(read: dict[str, list[list[str]]], net: PetriNet) -> None:
    places = {f[0]: (f[1], int(f[2])) for f in read["place"]}
    assert places == {p: (net.places[p].label, net.places[p].tokens) for p in net.place_ids}
    assert {f[0]: f[1] for f in read["transition"]} == {t: net.transitions[t].label for t in net.transition_ids}
    arcs = Counter((f[0], f[1], int(f[2])) for f in read["arc"])
    assert arcs == Counter((a.source, a.target, a.weight) for a in net.arcs)  # none dropped as malformed


def test_pnp_reads_every_planned_net_and_plays_it_to_its_goal(reader, blocks, tmp_path, capsys):
    for domain, problem in problems(blocks):
        out = tmp_path / f"{domain.parent.name}_{problem.stem}.pnml"
        assert main(["plan", str(domain), str(problem), "--out", str(out), "--pnp"]) == 0
        capsys.readouterr()
        net = pnml.load(out)
        read = pnp_read(reader, out)
        assert read["plan"] == [[out.name.split(".")[0]]]  # PNP names a plan after its file
        assert_same_net(read, net)
        functions = {f[1]: f[3] for f in read["place"]}
        actions = [p.label.removesuffix(".exec") for p in net.places.values() if p.label.endswith(".exec")]
        assert all(functions[f"{a}.exec"] == f"{a}.exec" for a in actions), problem  # none: already at the goal
        assert [f[1] for f in read["place"] if f[4] == "1"] == ["goal"]
        guards = {f[1]: f[2] for f in read["transition"]}
        assert all(guards[f"{a}.end"] == f"{a}.finished" for a in actions)  # PNP waits for the action's end
        fired, stop, tokens = play(net)
        assert [f[0] for f in read["fired"]] == fired and len(fired) == 1 + 3 * len(actions), problem
        assert read["stop"] == [[str(stop)]] == [["0"]]
        assert {f[0]: int(f[1]) for f in read["marked"]} == tokens
        assert read["goal"] == [["1"]], problem


def test_pnp_reads_a_conditional_plan_with_its_guards(reader, tmp_path, capsys):
    plan = tmp_path / "branches.cplan"
    plan.write_text("a1; < q ? b1 : (not q) ? b2 >; a3\n")
    out = tmp_path / "branches.pnml"
    assert main(["plan", str(plan), "--out", str(out)]) == 0
    capsys.readouterr()
    net = pnml.load(out)
    read = pnp_read(reader, out)
    assert_same_net(read, net)
    guards = {f[1]: f[2] for f in read["transition"]}
    assert guards["[q]"] == "q" and guards["[(not q)]"] == "(not q)"
    fired, stop, _ = play(net)  # a1 runs, then the branch is a choice PNP leaves to its conditions
    assert [f[0] for f in read["fired"]] == fired and stop == 2 and read["stop"] == [["2"]]


def test_pnp_refuses_a_file_that_is_not_pnml(reader, tmp_path):
    bad = tmp_path / "bad.pnml"
    bad.write_text("<petri/>\n")
    done = subprocess.run([str(reader), str(bad)], capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 1 and "not a pnml file" in done.stderr
