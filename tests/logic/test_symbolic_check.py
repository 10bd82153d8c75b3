"""``check`` on the symbolic engine: the same verdicts as the explicit engine, witnesses that replay,
the engine named with its reason, LTL falling back to the explicit engine."""

from __future__ import annotations

import json
import random

import numpy as np
import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis.symbolic import symbolic_state_space
from petri_imitation.cli.main import main
from petri_imitation.logic import Checker, read_mcc_properties
from petri_imitation.logic.atoms import bind
from petri_imitation.logic.formulas import (
    All,
    And,
    Compare,
    Const,
    Deadlock,
    Exists,
    Finally,
    Fireable,
    Formula,
    Globally,
    Next,
    Not,
    Or,
    Tokens,
    Until,
)
from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml import dump, load

from .helpers import replay_result

CATEGORIES = (
    "ReachabilityCardinality", "ReachabilityFireability", "CTLCardinality", "CTLFireability",
    "LTLCardinality", "LTLFireability", "UpperBounds",
)

#: Safe nets of ../shared/models/mcc small enough for the test budget (every net, safe or bounded:
#: ``python analysis/check_mcc_properties.py --engine symbolic``).
SAFE_NETS = ("Philosophers-PT-000005", "Eratosthenes-PT-010", "ResAllocation-PT-R003C002")


@pytest.mark.shared
@pytest.mark.parametrize("name", SAFE_NETS)
def test_mcc_verdicts_on_the_symbolic_engine(shared_dir, name):
    """Every oracle verdict, the CTL and bound ones answered symbolically, the LTL ones explicitly."""
    folder = shared_dir / "models" / "mcc" / name
    net = load(folder / "model.pnml")
    oracle = json.loads((folder / "properties.json").read_text())["verdicts"]
    checker = Checker(net, engine="symbolic", on_the_fly=False)
    wrong, engines = [], {"symbolic": 0, "explicit": 0}
    for category in CATEGORIES:
        for prop in read_mcc_properties(folder / f"{category}.xml"):
            result = checker.check(prop.formula)
            engines[result.engine] += 1
            want = oracle[category][prop.id]
            if result.verdict != want or type(result.verdict) is not type(want):
                wrong.append((prop.id, want, result.verdict))
            if category.startswith("LTL"):
                assert result.engine == "explicit" and "not a CTL formula" in result.engine_reason
            else:
                assert result.engine == "symbolic", result.engine_reason
            replay_result(net, result)
    assert wrong == []
    assert engines == {"symbolic": 80, "explicit": 32}


def _random_safe_net(rng: random.Random) -> PetriNet | None:
    """A random ordinary net with a 0/1 start; None unless its state space is safe."""
    n_p, n_t = rng.randint(3, 7), rng.randint(2, 7)
    net = PetriNet("random")
    for p in range(n_p):
        net.add_place(f"p{p}", tokens=int(rng.random() < 0.4))
    for t in range(n_t):
        net.add_transition(f"t{t}")
        inputs = rng.sample(range(n_p), rng.randint(0, min(2, n_p)))
        for p in inputs:
            net.add_arc(f"p{p}", f"t{t}")
        for p in rng.sample(range(n_p), rng.randint(0, min(2, n_p))):
            net.add_arc(f"t{t}", f"p{p}")
    g = reachability_graph(net, max_states=5_000)
    if not g.complete or int(g.markings.max(initial=0)) > 1:
        return None
    return net


def _random_formula(rng: random.Random, net: PetriNet, depth: int) -> Formula:
    """A random CTL state formula over the net's places and transitions."""
    if depth == 0 or rng.random() < 0.25:
        kind = rng.randrange(4)
        if kind == 0:
            places = tuple(rng.choice(net.place_ids) for _ in range(rng.randint(1, 3)))
            other = tuple(rng.choice(net.place_ids) for _ in range(rng.randint(0, 1)))
            return Compare(rng.choice(("<", "<=", "=", "!=", ">=", ">")), Tokens(places),
                           Tokens(other, rng.randint(0, 2)))
        if kind == 1:
            return Fireable(tuple(rng.sample(net.transition_ids, rng.randint(1, 2))))
        return Deadlock() if kind == 2 else Const(rng.random() < 0.5)
    sub = lambda: _random_formula(rng, net, depth - 1)  # noqa: E731
    kind = rng.randrange(7)
    if kind == 0:
        return Not(sub())
    if kind == 1:
        return And((sub(), sub())) if rng.random() < 0.5 else Or((sub(), sub()))
    quantifier = rng.choice((All, Exists))
    if kind == 2:
        return quantifier(Until(sub(), sub()))
    return quantifier(rng.choice((Next, Finally, Globally))(sub()))


@pytest.mark.parametrize("seed", range(30))
def test_random_ctl_labels_equal_the_explicit_ones(seed):
    """Every state formula labels the same reachable markings on both engines (every marking, not the start only)."""
    rng = random.Random(seed)
    net = None
    while net is None:
        net = _random_safe_net(rng)
    deadlock = ("mcc", "stutter", "maximal")[seed % 3]
    explicit = Checker(net, on_the_fly=False, deadlock=deadlock)
    from petri_imitation.logic.symbolic import SymbolicLabels

    space = symbolic_state_space(net)
    labels = SymbolicLabels(space, deadlock)
    g = explicit.graph
    markings = [tuple(int(v) for v in row) for row in g.markings]
    enc = space.encoding
    for _ in range(12):
        f = bind(net, _random_formula(rng, net, 3))
        want = explicit.sat(f)
        diagram = labels.sat(f)
        got = np.array([labels.holds_at_start(diagram) if i == 0 else
                        _member(space, diagram, m) for i, m in enumerate(markings)])
        assert (got == want).all(), (str(f), deadlock)
        assert space.count(diagram) == int(want.sum())  # and no unreachable marking in the set
        assert enc is labels.encoding


def _member(space, diagram, marking) -> bool:
    from petri_imitation.analysis.symbolic import _walk

    return _walk.contains(space.bdd, diagram, space.encoding.values_of(marking), space.encoding.var_index)


def test_reachability_witnesses_replay_and_upper_bounds_match():
    net = thesis_example_net()
    sym = Checker(net, engine="symbolic")
    exp = Checker(net)
    for query in ("EF p5 >= 1", "AG p1 + p2 >= 1", "AG p5 = 0", "EF deadlock", "bound(p5)", "bound(p1, p2, p5)",
                  "EG p1 + p2 + p3 >= 1", "A[p1 >= 0 U p5 = 1]", "AG EF p1 = 1"):
        a, b = sym.check(query), exp.check(query)
        assert a.engine == "symbolic" and b.engine == "explicit"
        assert a.verdict == b.verdict and type(a.verdict) is type(b.verdict), query
        replay_result(net, a)
        if query.startswith("EF") and a.verdict or query.startswith("AG") and a.verdict is False:
            assert a.witness is not None and a.witness.kind == "path"
    end = sym.check("EF p5 >= 1").witness.markings[-1]
    assert end[net.place_index("p5")] >= 1
    end = sym.check("AG p5 = 0").witness.markings[-1]  # the counterexample ends where p5 = 0 fails
    assert end[net.place_index("p5")] != 0
    best = sym.check("bound(p1, p2, p5)")
    assert sum(best.witness.markings[-1][net.place_index(p)] for p in ("p1", "p2", "p5")) == best.verdict


def test_ltl_falls_back_and_unbounded_nets_go_explicit(tmp_path, capsys):
    net = thesis_example_net()
    result = Checker(net, engine="symbolic").check("A G F p1 >= 1")  # LTL
    assert result.engine == "explicit" and "LTL" in result.engine_reason
    two = PetriNet("two")  # two tokens in a, bounded: binary-encoded, answered symbolically
    two.add_place("a", tokens=2)
    two.add_place("b")
    two.add_transition("t")
    two.add_arc("a", "t")
    two.add_arc("t", "b")
    path = tmp_path / "two.pnml"
    dump(two, path)
    assert main(["check", str(path), "--formula", "EF b = 2", "--engine", "symbolic", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["engine"] == "symbolic" and data["results"]["formula"] is True
    assert data["witnesses"]["formula"]["transitions"] == ["t", "t"]
    two.add_arc("t", "a")  # t now pumps b without bound: no bound proven, the explicit engine answers
    dump(two, path)
    assert main(["check", str(path), "--formula", "EF b = 2", "--engine", "symbolic", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["engine"] == "explicit" and "not every place bound is proven" in data["engine_reason"]
    assert data["results"]["formula"] is True


def test_cli_names_the_engine_and_why(tmp_path, capsys):
    path = tmp_path / "thesis.pnml"
    dump(thesis_example_net(), path)
    assert main(["check", str(path), "--formula", "EF p5 >= 1", "--engine", "symbolic", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["engine"] == "symbolic" and data["engine_reason"] == "asked for (--engine symbolic)"
    assert data["engines"] == {"formula": "symbolic"} and data["results"]["formula"] is True
    assert data["witnesses"]["formula"]["kind"] == "path"
    assert main(["check", str(path), "--formula", "EF p5 >= 1", "--json"]) == 0  # auto: a small net
    data = json.loads(capsys.readouterr().out)
    assert data["engine"] == "explicit" and data["engine_reason"].startswith("auto: the explicit trial")
