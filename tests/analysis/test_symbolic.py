"""The symbolic engine (decision diagrams) against the contest's oracles and the explicit engine."""

from __future__ import annotations

import json
import random

import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis.properties import is_live, is_reversible
from petri_imitation.analysis.symbolic import symbolic_state_space
from petri_imitation.analysis.symbolic._walk import exact_count, level_values, max_true
from petri_imitation.analysis.symbolic.order import _flatten, force_order, hyperedges, total_span
from petri_imitation.analysis.symbolic.report import symbolic_figures
from petri_imitation.analysis.symbolic.space import new_manager
from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml import load

from ..conftest import shared_path
from ..nets import token_ring

_root = shared_path()
SYMBOLIC = sorted(p.name for p in (_root / "models" / "symbolic").iterdir()) if _root else []
MCC = sorted(p.name for p in (_root / "models" / "mcc").iterdir()) if _root else []
#: MCC nets the symbolic engine takes in well under a second or two (0/1 start, quick saturation).
SLOW = {"LamportFastMutEx-PT-4", "Peterson-PT-3"}
KEYS = ("states", "edges", "max_tokens_in_place", "max_tokens_in_marking", "deadlock_reachable",
        "live", "safe", "quasi_live", "stable_marking")


def _explicit_markings(net: PetriNet) -> set[tuple[int, ...]]:
    g = reachability_graph(net, max_states=100_000)
    assert g.complete
    return {tuple(int(v) for v in row) for row in g.markings}


def test_exact_count_past_doubles():
    bdd = new_manager()
    names = [f"v{i}" for i in range(100)]
    bdd.declare(*names)
    everything_but_one = ~bdd.cube(dict.fromkeys(names, True))
    assert exact_count(bdd, everything_but_one, 100) == 2**100 - 1
    assert float(2**100 - 1) == float(2**100)  # a double would not tell them apart
    assert max_true(bdd, everything_but_one, 100) == 99
    x = bdd.add_expr("v0 & ~v1")
    values = level_values(bdd, x, 100)
    assert values[0] == {True} and values[1] == {False} and values[2] == {False, True}


def test_thesis_example_matches_explicit():
    net = thesis_example_net()
    space = symbolic_state_space(net)
    assert space.complete and space.n_states == 5
    assert set(space.markings()) == _explicit_markings(net)


def test_force_order_is_a_permutation_no_worse_than_the_file():
    net = load(_root / "models" / "mcc" / "Philosophers-PT-000010" / "model.pnml") if _root else thesis_example_net()
    order = force_order(net)
    assert sorted(order) == list(range(net.n_places))
    edges = hyperedges(net)
    owner, members = _flatten(edges)
    import numpy as np

    sizes = np.bincount(owner, minlength=len(edges)).astype(float)
    weights = 1.0 / np.maximum(sizes, 1.0) ** 2

    def span(o):
        pos = np.empty(net.n_places, dtype=np.int64)
        pos[np.array(o)] = np.arange(net.n_places)
        return total_span(pos, owner, members, len(edges), weights)

    assert span(order) <= span(list(range(net.n_places)))


def _random_net(rng: random.Random) -> PetriNet:
    """A small random ordinary net, safe or not, with a 0/1 start."""
    n_p, n_t = rng.randint(2, 7), rng.randint(1, 7)
    net = PetriNet("random")
    for p in range(n_p):
        net.add_place(f"p{p}", tokens=int(rng.random() < 0.4))
    for t in range(n_t):
        net.add_transition(f"t{t}")
        for p in rng.sample(range(n_p), rng.randint(0, min(3, n_p))):
            net.add_arc(f"p{p}", f"t{t}")
        for p in rng.sample(range(n_p), rng.randint(0, min(3, n_p))):
            net.add_arc(f"t{t}", f"p{p}")
    return net


@pytest.mark.parametrize("seed", range(60))
def test_random_nets_same_marking_sets(seed):
    """Safe nets: the same set of markings as the explicit engine; unsafe ones: refused with a true witness."""
    net = _random_net(random.Random(seed))
    g = reachability_graph(net, max_states=20_000)
    space = symbolic_state_space(net, max_seconds=30)
    safe = g.complete and int(g.markings.max(initial=0)) <= 1
    if safe:
        assert space.complete, space.stop_reason
        assert set(space.markings()) == {tuple(int(v) for v in row) for row in g.markings}
        assert space.n_states == g.n_states
        figures = symbolic_figures(space)
        assert figures["deadlock_reachable"] == bool(g.dead_states().size)
        assert figures["edges"] == g.n_edges
        assert figures["live"] == is_live(g)
        assert figures["reversible"] == is_reversible(g)
        if figures["deadlock_witness"] is not None:
            end = net.fire_sequence(None, figures["deadlock_witness"])[-1]
            assert not net.enabled_transitions(end)
        for t, path in figures["transition_witnesses"].items():
            assert path is not None and path[-1] == t
            net.fire_sequence(None, path)  # raises when a step is not enabled
    else:
        assert space.stop_reason == "not_safe"
        assert space.unsafe is not None
        end = net.fire_sequence(None, space.unsafe.path)[-1]
        assert end[space.unsafe.place] >= 2


@pytest.mark.shared
@pytest.mark.parametrize("model", SYMBOLIC or ["none"])
def test_symbolic_oracles(model, shared_dir):
    """The contest's exact state counts (10^7 to 10^47), deadlock and safeness verdicts."""
    folder = shared_dir / "models" / "symbolic" / model
    expected = json.loads((folder / "expected.json").read_text())
    net = load(folder / "model.pnml")
    space = symbolic_state_space(net, max_seconds=60)
    assert space.complete, space.stop_reason
    assert space.n_states == int(expected["states"])
    enabled = [space.encoding.enabled(e) for e in space.encoding.events]
    dead = space.reachable
    for e in enabled:
        dead = dead & ~e
    assert (dead != space.bdd.false) == expected["deadlock_reachable"]
    assert expected["safe"] is True
    assert max_true(space.bdd, space.reachable, net.n_places) == expected["max_tokens_in_marking"]


@pytest.mark.shared
@pytest.mark.parametrize("model", [m for m in MCC if m not in SLOW] or ["none"])
def test_mcc_nets_both_engines(model, shared_dir):
    """Every MCC net with a 0/1 start: the symbolic figures are the oracle's, or the net is refused as unsafe."""
    folder = shared_dir / "models" / "mcc" / model
    net = load(folder / "model.pnml")
    if max(net.initial_marking.tokens) > 1:
        pytest.skip("not a 0/1 start: the explicit engine's (tests/analysis/test_mcc_statespace.py)")
    expected = json.loads((folder / "expected.json").read_text())
    space = symbolic_state_space(net, max_seconds=60)
    if not expected["safe"]:
        assert space.stop_reason == "not_safe"
        return
    assert space.complete, space.stop_reason
    figures = symbolic_figures(space)
    got = {k: figures[k] for k in KEYS if figures[k] is not None}
    assert got == {k: expected[k] for k in got}
    assert "states" in got and "deadlock_reachable" in got and "quasi_live" in got


def test_a_limit_stops_the_encoding_build_and_explore_builds_it_later():
    """The build of the encoding is cut by the time limit (seconds on 20,000 transitions); explore resumes it."""
    from petri_imitation.analysis.symbolic.space import SymbolicExplorer

    explorer = SymbolicExplorer(token_ring(600), max_seconds=0.0)
    assert explorer.build_stop == "max_seconds"
    with pytest.raises(ValueError, match="not built"):
        explorer.encoding  # noqa: B018
    stopped = explorer.explore(0.0)
    assert (stopped.complete, stopped.stop_reason) == (False, "max_seconds")
    space = explorer.explore()
    assert space.complete and space.n_states == 600


def test_report_stopped_in_the_encoding_build_is_incomplete():
    from petri_imitation.analysis.properties import analysis_report

    r = analysis_report(token_ring(600), engine="symbolic", max_seconds=0.0)
    assert (r["complete"], r["stop_reason"], r["states"], r["engine"]) == (False, "max_seconds", None, "symbolic")


def test_cycle_transitions_over_approximate_the_transitions_on_cycles():
    from petri_imitation.analysis.symbolic.cycles import cycle_transitions

    assert cycle_transitions(token_ring(5)) == frozenset(range(5))
    line = PetriNet("line")  # a -> b -> c, and a loop on d
    for p, k in (("a", 1), ("b", 0), ("c", 0), ("d", 1), ("e", 0)):
        line.add_place(p, tokens=k)
    for t, (src, dst) in {"ab": ("a", "b"), "bc": ("b", "c"), "de": ("d", "e"), "ed": ("e", "d")}.items():
        line.add_transition(t)
        line.add_arc(src, t)
        line.add_arc(t, dst)
    assert cycle_transitions(line) == frozenset({2, 3})


PHASES = ("count", "enabled", "dead markings", "witnesses", "stable places", "bounds", "liveness", "edges")
#: The figures each phase adds, in the order of the phases.
PHASE_FIGURES = {
    "count": ("states", "states_found", "bdd_nodes"), "enabled": (),
    "dead markings": ("deadlock_reachable", "dead_markings"), "witnesses": ("deadlock_witness",),
    "stable places": ("stable_marking", "stable_places"),
    "bounds": ("safe", "max_tokens_in_place", "max_tokens_in_marking", "place_bounds"),
    "liveness": ("live", "reversible"), "edges": ("edges", "edges_found"),
}


@pytest.mark.parametrize("reason", ["max_seconds", "max_memory"])
@pytest.mark.parametrize("phase", PHASES)
def test_a_limit_in_a_diagram_phase_stops_the_report_there(phase, reason):
    """A limit that trips in a named phase: the explicit engine's incomplete result, the figures of the phases
    before kept, those of that phase and later ones None, and the stage clock names the phase."""
    from petri_imitation.analysis.properties import _StageClock

    net = thesis_example_net()
    space = symbolic_state_space(net)
    whole = symbolic_figures(space)
    assert whole["complete"] and whole["deadlock_reachable"] and whole["deadlock_witness"]
    space = symbolic_state_space(net)  # a fresh one: its count is not cached
    import time

    clock = _StageClock(time.perf_counter(), float("inf"))
    got = symbolic_figures(space, clock=clock, inject=lambda now: reason if now == phase else None)
    assert (got["complete"], got["stop_reason"], got["stopped_in"]) == (False, reason, phase)
    assert clock.figures()["stopped_in"] == phase
    at = PHASES.index(phase)
    for earlier in PHASES[:at]:
        for key in PHASE_FIGURES[earlier]:
            assert got[key] == whole[key], key
    for later in PHASES[at:]:
        for key in PHASE_FIGURES[later]:
            assert got[key] is None, key


def test_the_chain_report_stops_within_a_short_limit_in_a_named_phase(monkeypatch):
    """The report through ``analysis_report``: a limit tripping in the bounds phase (by an injected poll) gives the
    incomplete result with the state count already known."""
    from petri_imitation.analysis.properties import analysis_report
    from petri_imitation.analysis.symbolic import report

    real = report.symbolic_figures

    def stopped_in_bounds(space, **kwargs):
        return real(space, **kwargs, inject=lambda phase: "max_seconds" if phase == "bounds" else None)

    monkeypatch.setattr(report, "symbolic_figures", stopped_in_bounds)
    r = analysis_report(token_ring(300), engine="symbolic", max_seconds=1000.0)
    assert r["engine"] == "symbolic"
    assert (r["complete"], r["stop_reason"], r["stopped_in"]) == (False, "max_seconds", "bounds")
    assert r["states"] == 300 and r["deadlock_reachable"] is False
    assert r["place_bounds"] is None and r["live"] is None and r["edges"] is None
