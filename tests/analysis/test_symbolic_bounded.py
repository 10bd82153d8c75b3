"""The binary encoding of bounded nets: the explicit engine's marking sets and figures, place bound by place bound."""

from __future__ import annotations

import json
import random

import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis.engines import proven_bounds
from petri_imitation.analysis.properties import analysis_report
from petri_imitation.analysis.symbolic import symbolic_state_space
from petri_imitation.analysis.symbolic.bounded import bits_for
from petri_imitation.analysis.symbolic.report import symbolic_figures
from petri_imitation.logic import Checker
from petri_imitation.petrinet import PetriNet
from petri_imitation.pnml import load

FIGURES = ("states", "edges", "deadlock_reachable", "dead_markings", "quasi_live", "dead_transitions", "safe",
           "max_tokens_in_place", "max_tokens_in_marking", "place_bounds", "stable_places", "live", "reversible")


def _random_bounded_net(rng: random.Random) -> PetriNet:
    """A random net with weights, starts past one token and capacities on some places."""
    n_p, n_t = rng.randint(2, 5), rng.randint(1, 5)
    net = PetriNet("bounded")
    for p in range(n_p):
        cap = rng.choice((None, None, 2, 3, 5))
        net.add_place(f"p{p}", tokens=min(rng.randint(0, 3), cap or 3), capacity=cap)
    for t in range(n_t):
        net.add_transition(f"t{t}")
        for p in rng.sample(range(n_p), rng.randint(1, min(2, n_p))):
            net.add_arc(f"p{p}", f"t{t}", weight=rng.randint(1, 2))
        for p in rng.sample(range(n_p), rng.randint(0, min(2, n_p))):
            net.add_arc(f"t{t}", f"p{p}", weight=rng.randint(1, 2))
    return net


def test_bits_for_bounds():
    assert [bits_for(b) for b in (0, 1, 2, 3, 4, 7, 8, 255, 256)] == [1, 1, 2, 2, 3, 3, 4, 8, 9]


@pytest.mark.parametrize("seed", range(40))
def test_random_bounded_nets_same_markings_and_figures(seed):
    net = _random_bounded_net(random.Random(seed))
    bounds = proven_bounds(net)
    g = reachability_graph(net, max_states=20_000)
    if bounds is None or not g.complete:
        pytest.skip("no bound proven for every place: the explicit engine's")
    space = symbolic_state_space(net, bounds=bounds)
    assert space.complete
    assert set(space.markings()) == {tuple(int(v) for v in row) for row in g.markings}
    symbolic = symbolic_figures(space)
    explicit = analysis_report(net, engine="explicit")
    assert {k: symbolic[k] for k in FIGURES if symbolic[k] is not None} == \
        {k: explicit[k] for k in FIGURES if symbolic[k] is not None}
    if symbolic["deadlock_witness"] is not None:
        end = net.fire_sequence(None, symbolic["deadlock_witness"])[-1]
        assert not net.enabled_transitions(end)


@pytest.mark.parametrize("seed", range(12))
def test_random_bounded_nets_same_verdicts_on_both_checkers(seed):
    net = _random_bounded_net(random.Random(100 + seed))
    if proven_bounds(net) is None or not reachability_graph(net, max_states=20_000).complete:
        pytest.skip("no bound proven for every place")
    symbolic, explicit = Checker(net, engine="symbolic"), Checker(net)
    p, q = net.place_ids[0], net.place_ids[-1]
    for query in (f"EF {p} >= 2", f"AG {p} + {q} <= 3", f"EF {p} = {q} + 1", "EF deadlock", f"bound({p}, {q})",
                  f"AG EF {q} >= 1", f"E[{p} >= 1 U {q} >= 2]", f"EG {p} + {q} > 0", "AF deadlock"):
        a, b = symbolic.check(query), explicit.check(query)
        assert a.engine == "symbolic", a.engine_reason
        assert a.verdict == b.verdict, query
        if a.witness is not None:
            net.fire_sequence(None, a.witness.transitions)  # raises when a step is not enabled


@pytest.mark.shared
@pytest.mark.parametrize("model", ["FMS-PT-00002", "HouseConstruction-PT-00002", "CircularTrains-PT-012"])
def test_mcc_bounded_nets_give_the_oracle_figures(shared_dir, model):
    folder = shared_dir / "models" / "mcc" / model
    expected = json.loads((folder / "expected.json").read_text())
    report = analysis_report(load(folder / "model.pnml"), engine="symbolic")
    assert report["engine"] == "symbolic", report["engine_reason"]
    for key in ("states", "edges", "deadlock_reachable", "safe", "max_tokens_in_place", "max_tokens_in_marking",
                "quasi_live", "stable_marking", "live"):
        if key in expected:
            assert report[key] == expected[key], key


def test_deadlock_freedom_from_a_transition_never_disabled():
    """An unbounded net whose pump is always enabled: deadlock-free by the structure (LoLA agrees)."""
    from petri_imitation.analysis.always_enabled import always_enabled

    net = PetriNet("pump")
    for p, k in (("run", 1), ("grow", 0), ("idle", 0)):
        net.add_place(p, tokens=k)
    for t in ("pump", "drain"):
        net.add_transition(t)
    for s, d in (("run", "pump"), ("pump", "run"), ("pump", "grow"), ("grow", "drain"), ("drain", "idle")):
        net.add_arc(s, d)
    assert always_enabled(net) == ["pump"]
    report = analysis_report(net)
    assert report["bounded"] is False
    assert report["deadlock_reachable"] is False and report["deadlock_method"] == "structural"
    assert "'pump' is enabled in every reachable marking" in report["deadlock_reason"]
    net.add_transition("stop")  # a transition that empties run: the rule no longer applies
    net.add_arc("run", "stop")
    assert always_enabled(net) == []
    assert analysis_report(net)["deadlock_reachable"] is True  # firing stop leads to a dead marking


@pytest.mark.parametrize("seed", range(20))
def test_one_composition_images_equal_the_value_by_value_ones(seed):
    """The image and preimage of each transition by one vector composition (``x -/+ d``) are those of the
    cofactor of every value before and after firing, on the reachable set and on arbitrary sets."""
    net = _random_bounded_net(random.Random(300 + seed))
    bounds = proven_bounds(net)
    if bounds is None or max(bounds) <= 1:
        pytest.skip("no binary encoding")
    space = symbolic_state_space(net, bounds=bounds)
    bdd, enc = space.bdd, space.encoding
    rng = random.Random(seed)
    sets = [space.reachable, bdd.true]
    for _ in range(3):  # a random set of assignments over every variable
        f = bdd.false
        for _ in range(5):
            f = f | enc.cube({v: rng.random() < 0.5 for v in enc.var_names if rng.random() < 0.7})
        sets.append(f)
    for event in enc.events:
        if event.after is None:
            continue
        assert event.forward is not None and event.backward is not None
        for f in sets:
            assert event.image(bdd, f, False) == event._through(bdd, f, forward=True)
            assert event.preimage(bdd, f) == event._through(bdd, f, forward=False)
