"""Behavioural properties, their witnesses, incomplete graphs, and the analyze report/CLI."""

from __future__ import annotations

import json

import networkx as nx
import numpy as np
from hypothesis import given, settings

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis.properties import (
    analysis_report,
    dead_transitions,
    deadlocks,
    home_markings,
    is_live,
    is_reversible,
    liveness,
    place_bounds,
    stable_places,
)
from petri_imitation.cli.main import main
from petri_imitation.petrinet import PetriNet, thesis_example_net

from ..strategies import random_nets


def cycle(n: int = 3, extra_dead: bool = False) -> PetriNet:
    net = PetriNet("cycle")
    for i in range(n):
        net.add_place(f"p{i}", tokens=1 if i == 0 else 0)
        net.add_transition(f"t{i}")
    for i in range(n):
        net.add_arc(f"p{i}", f"t{i}")
        net.add_arc(f"t{i}", f"p{(i + 1) % n}")
    net.add_place("stable", tokens=2)
    if extra_dead:
        net.add_place("never")
        net.add_transition("dead")
        net.add_arc("never", "dead")
        net.add_arc("dead", "p0")
    return net


def test_live_reversible_cycle():
    net = cycle()
    g = reachability_graph(net)
    assert is_live(g) and is_reversible(g)
    assert home_markings(g).states.tolist() == [0, 1, 2]
    assert stable_places(g).places == {"stable": 2}
    assert not deadlocks(g).found and deadlocks(g).count == 0
    assert place_bounds(g).safe is False  # 'stable' holds 2


def test_dead_transition_breaks_liveness():
    net = cycle(extra_dead=True)
    r = dead_transitions(net)
    assert r.dead == ("dead",) and r.quasi_live is False
    for t, seq in r.witnesses.items():
        net.fire_sequence(None, seq)  # replays
        assert seq[-1] == t
    lv = liveness(net)
    assert not lv.live and lv.non_live == ("dead",)


def test_deadlock_witness_replays():
    net = thesis_example_net()
    r = deadlocks(net)
    final = net.fire_sequence(None, r.witness)[-1]
    assert net.enabled_transitions(final) == [] and final.tokens == r.marking


def nx_reference(g):
    """Liveness / reversibility / home states by networkx on the exported graph."""
    G = g.to_networkx()
    cond = nx.condensation(G)
    terminal = [c for c in cond if cond.out_degree(c) == 0]
    members = cond.graph["mapping"]
    ids = g.net.transition_ids
    live = True
    for c in terminal:
        nodes = {n for n, k in members.items() if k == c}
        labels = {d["transition"] for u, _, d in G.edges(nodes, data=True)}
        live &= labels == set(ids)
    home = sorted(n for n, k in members.items() if len(terminal) == 1 and k == terminal[0])
    return live, nx.is_strongly_connected(G), home


@settings(max_examples=40, deadline=None)
@given(random_nets(max_places=4, max_transitions=4))
def test_properties_against_networkx(net):
    g = reachability_graph(net, max_states=800)
    if not g.complete:
        assert liveness(g).live is None and home_markings(g).reversible is None
        return
    live, reversible, home = nx_reference(g)
    assert is_live(g) == live
    assert is_reversible(g) == reversible
    assert home_markings(g).states.tolist() == home
    lv = liveness(g)
    for t, seq in lv.witnesses.items():  # from the witness marking, t never fires again
        m = net.fire_sequence(None, seq)[-1]
        sub = reachability_graph(net, m)
        assert t not in {net.transition_ids[i] for i in np.unique(sub.edge_transition)}
    m = g.markings.astype(np.int64)
    b = place_bounds(g)
    assert b.max_tokens_in_place == m.max() and b.max_tokens_in_marking == m.sum(1).max()
    assert b.safe == (m.max() <= 1)
    assert sum(net.fire_sequence(None, b.marking_witness)[-1].tokens) == b.max_tokens_in_marking
    assert max(net.fire_sequence(None, b.place_witness)[-1].tokens, default=0) == b.max_tokens_in_place
    st = stable_places(g, witnesses=True)
    assert set(st.places) == {
        net.place_ids[p] for p in range(net.n_places) if m[:, p].min() == m[:, p].max()}
    for pid, (to_min, to_max) in st.witnesses.items():  # each path reaches the place's extreme count
        p = net.place_index(pid)
        assert net.fire_sequence(None, to_min)[-1].tokens[p] == m[:, p].min()
        assert net.fire_sequence(None, to_max)[-1].tokens[p] == m[:, p].max()


def test_incomplete_graph_gives_partial_verdicts():
    net = PetriNet()
    net.add_place("p")
    net.add_place("q", tokens=1)
    net.add_transition("gen")
    net.add_arc("q", "gen")
    net.add_arc("gen", "q")
    net.add_arc("gen", "p")
    g = reachability_graph(net, max_states=10)
    assert not g.complete
    assert deadlocks(g).found is None and liveness(g).live is None
    assert dead_transitions(g).quasi_live is True  # every transition was seen firing
    assert place_bounds(g).safe is False and stable_places(g).stable_marking is None


def unbounded_net() -> PetriNet:
    net = PetriNet("unbounded")
    net.add_place("run", tokens=1)
    net.add_place("pile")
    net.add_transition("gen")
    net.add_arc("run", "gen")
    net.add_arc("gen", "run")
    net.add_arc("gen", "pile")
    return net


def test_report_unbounded_is_fast_and_names_places():
    r = analysis_report(unbounded_net())
    assert r["bounded"] is False and r["unbounded_places"] == ["pile"]
    assert r["states"] == "inf" and r["complete"] is False and r["seconds"] < 5
    json.dumps(r)


def test_report_state_limit(tmp_path):
    r = analysis_report(cycle(), max_states=2)
    assert r["complete"] is False and r["states"] is None and r["states_found"] == 2


def test_cli_json_and_text(tmp_path, capsys):
    from petri_imitation.pnml import dump

    path = tmp_path / "thesis.pnml"
    dump(thesis_example_net(), path)
    assert main(["analyze", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("places", "transitions", "arcs", "states", "edges", "complete", "bounded", "safe",
                "max_tokens_in_place", "max_tokens_in_marking", "deadlock_reachable",
                "dead_markings", "quasi_live", "live", "reversible", "stable_marking",
                "p_semiflows", "t_semiflows", "unbounded_places", "seconds"):
        assert key in data
    assert data["states"] == 5 and data["deadlock_reachable"] is True and data["dead_markings"] == 1
    assert main(["analyze", str(path)]) == 0
    out = capsys.readouterr().out
    assert "reachable markings" in out and "deadlock" in out
    path2 = tmp_path / "unb.pnml"
    dump(unbounded_net(), path2)
    assert main(["analyze", str(path2), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["bounded"] is False and data["max_tokens_in_place"] == "inf"
    assert main(["analyze", str(tmp_path / "missing.pnml")]) == 1
