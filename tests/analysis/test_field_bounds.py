"""The explorer's field bounds: few certified LPs, proved bounds, the widths of the per-place LP bounds."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.optimize
from hypothesis import HealthCheck, given, settings

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis._packing import field_bounds, field_width, known_bounds, tight_bounds
from petri_imitation.analysis.invariants import certified_dual, certified_lp_bound
from petri_imitation.analysis.properties import place_bounds
from petri_imitation.petrinet import PetriNet
from tests.conftest import ROOT
from tests.nets import build_net
from tests.strategies import random_nets


def _start(net: PetriNet) -> np.ndarray:
    return np.asarray(net.initial_marking.tokens, dtype=np.int64)


def _widths(bounds: list[int | None]) -> list[int | None]:
    return [None if b is None else field_width(b) for b in bounds]


def _conservative_net(rng: np.random.Generator, capacities: bool) -> PetriNet:
    """A random net whose transitions put back as many tokens as they take (bounded by the total)."""
    n_p, n_t = int(rng.integers(2, 8)), int(rng.integers(1, 7))
    net = PetriNet("conservative")
    for i in range(n_p):
        tokens = int(rng.integers(0, 3))
        cap = int(rng.integers(max(tokens, 1), 4)) if capacities and rng.random() < 0.4 else None
        net.add_place(f"p{i}", tokens=tokens, capacity=cap)
    for j in range(n_t):
        t = f"t{j}"
        net.add_transition(t)
        inputs = rng.choice(n_p, size=int(rng.integers(1, 3)), replace=False)
        weights = rng.integers(1, 3, size=inputs.size)
        for p, w in zip(inputs.tolist(), weights.tolist(), strict=True):
            net.add_arc(f"p{p}", t, weight=w)
        total = int(weights.sum())
        outputs = rng.choice(n_p, size=min(total, int(rng.integers(1, 3))), replace=False).tolist()
        share = [1] * len(outputs)
        for _ in range(total - len(outputs)):
            share[int(rng.integers(len(outputs)))] += 1
        for p, w in zip(outputs, share, strict=True):
            net.add_arc(t, f"p{p}", weight=w)
    return net


def _check_against_exploration(net: PetriNet, max_states: int) -> None:
    """Every place's bound holds on the markings explored; its width is that of the per-place LP bound."""
    start = _start(net)
    fast = field_bounds(net, start)
    assert _widths(fast) == _widths(tight_bounds(net, start))
    seen = place_bounds(reachability_graph(net, max_states=max_states)).bounds
    for pid, b in zip(net.place_ids, fast, strict=True):
        assert b is None or seen[pid] <= b, (pid, seen[pid], b)


@pytest.mark.parametrize("capacities", [False, True])
def test_bounds_hold_and_widths_match_on_bounded_random_nets(capacities: bool) -> None:
    rng = np.random.default_rng(13 + capacities)
    for _ in range(40):
        net = _conservative_net(rng, capacities)
        _check_against_exploration(net, max_states=20_000)
        assert all(b is not None for b in field_bounds(net, _start(net)))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(max_places=5, max_transitions=4, capacities=True))
def test_bounds_hold_and_widths_match_on_any_random_net(net: PetriNet) -> None:
    _check_against_exploration(net, max_states=500)  # unbounded nets: the markings seen so far


def _count_lps(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    calls = [0]
    real = scipy.optimize.linprog

    def counting(*args: object, **kwargs: object) -> object:
        calls[0] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(scipy.optimize, "linprog", counting)
    return calls


def _ring(n: int, leak: bool) -> PetriNet:
    """One token around a ring of ``n`` places; ``leak`` adds a transition that takes it out of p0."""
    places = [(f"p{i}", int(i == 0)) for i in range(n)]
    arcs = [a for i in range(n) for a in ((f"p{i}", f"t{i}"), (f"t{i}", f"p{(i + 1) % n}"))]
    transitions = [f"t{i}" for i in range(n)]
    if leak:
        transitions.append("leak")
        arcs.append(("p0", "leak"))
    return build_net(places, transitions, arcs)


def test_one_semiflow_bounds_a_whole_ring_without_lp(monkeypatch: pytest.MonkeyPatch) -> None:
    net = _ring(30, leak=False)  # the sum of all places is its P-semiflow
    calls = _count_lps(monkeypatch)
    assert field_bounds(net, _start(net)) == [1] * 30
    assert calls[0] == 0
    assert tight_bounds(net, _start(net)) == [1] * 30
    assert calls[0] == 30  # the per-place LP: one a place


def test_one_lp_certificate_bounds_a_whole_leaking_ring(monkeypatch: pytest.MonkeyPatch) -> None:
    net = _ring(30, leak=True)  # no P-semiflow; the sum of all places is the only sub-invariant
    calls = _count_lps(monkeypatch)
    assert field_bounds(net, _start(net)) == [1] * 30
    assert calls[0] == 1


def test_a_bound_wider_than_one_bit_is_settled_by_a_point_of_the_lp(monkeypatch: pytest.MonkeyPatch) -> None:
    # a gains no tokens (bound 3); b's bound 6 comes from the semiflow 2a + b, its width (3 bits)
    # is settled by the walk's point m = (0, 6) of the LP: no LP is solved
    net = build_net([("a", 3), ("b", 0)], ["t"], [("a", "t"), ("t", "b", 2)])
    calls = _count_lps(monkeypatch)
    assert field_bounds(net, _start(net)) == [3, 6]
    assert calls[0] == 0


def test_no_scipy_import_when_no_lp_is_needed() -> None:
    import subprocess
    import sys

    code = ("import sys, numpy as np; from tests.nets import build_net; "
            "from petri_imitation.analysis._packing import field_bounds; "
            "net = build_net([('a', 1), ('b', 0), ('c', 0)], ['t', 'u', 'v'], "
            "[('a', 't'), ('t', 'b'), ('b', 'u'), ('u', 'c'), ('c', 'v'), ('v', 'a')]); "
            "b = field_bounds(net, np.asarray(net.initial_marking.tokens)); "
            "print(b == [1, 1, 1], 'scipy' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                          cwd=str(ROOT))
    assert done.stdout.split() == ["True", "False"]


def test_batched_lps_and_an_unbounded_block_among_them(monkeypatch: pytest.MonkeyPatch) -> None:
    # leaking rings of three places: no semiflow, no two-place sub-invariant, one LP a ring;
    # "u" (fed by a source) has no bound and makes the batch it is in fall back to single LPs
    places: list[tuple[str, int]] = []
    transitions: list[str] = []
    arcs: list[tuple[str, str]] = []
    for r in range(4):
        if r == 2:
            places.append(("u", 0))
            transitions.append("src")
            arcs.append(("src", "u"))
        names = [f"r{r}p{i}" for i in range(3)]
        places += [(p, int(i == 0)) for i, p in enumerate(names)]
        for i, p in enumerate(names):
            transitions.append(f"r{r}t{i}")
            arcs += [(p, f"r{r}t{i}"), (f"r{r}t{i}", names[(i + 1) % 3])]
        transitions.append(f"r{r}leak")
        arcs.append((names[0], f"r{r}leak"))
    net = build_net(places, transitions, arcs)
    blocks: list[int] = []
    real = scipy.optimize.linprog

    def recording(c: np.ndarray, **kwargs: object) -> object:
        blocks.append(len(c) // net.n_transitions)
        return real(c, **kwargs)

    monkeypatch.setattr(scipy.optimize, "linprog", recording)
    bounds = field_bounds(net, _start(net))
    assert bounds == [1] * 6 + [None] + [1] * 6
    assert max(blocks) > 1  # a batch was solved as one LP
    assert _widths(bounds) == _widths(tight_bounds(net, _start(net)))


def test_unbounded_place_is_none_and_the_others_are_bounded() -> None:
    net = build_net([("idle", 1), ("busy", 0), ("out", 0)], ["start", "finish"],
                    [("idle", "start"), ("start", "busy"), ("busy", "finish"), ("finish", "idle"),
                     ("finish", "out")])
    assert field_bounds(net, _start(net)) == [1, 1, None]
    assert known_bounds(net, _start(net)) == [1, 1, None]


def test_capacity_rows_bound_the_places_they_feed() -> None:
    # "fill" puts a token in "p" and one in "q" (capacity 2); "move" takes p to r: m(p) + m(r) <= 2
    # only because q is capped (the certificate p + r - q has a negative entry on q)
    net = build_net([("p", 0), ("q", 0, 2), ("r", 0)], ["fill", "move"],
                    [("fill", "p"), ("fill", "q"), ("p", "move"), ("move", "r")])
    bounds = field_bounds(net, _start(net))
    assert bounds == [2, 2, 2]
    assert place_bounds(reachability_graph(net)).bounds == {"p": 2, "q": 2, "r": 2}
    assert _widths(bounds) == _widths(tight_bounds(net, _start(net)))


def test_a_capacity_alone_bounds_a_place_the_lp_cannot() -> None:
    net = build_net([("p", 0, 5), ("q", 0)], ["src", "drain"], [("src", "p"), ("p", "drain"), ("drain", "q")])
    assert field_bounds(net, _start(net)) == [5, None]


def test_a_start_over_a_capacity_takes_the_per_place_path() -> None:
    net = build_net([("p", 1, 1), ("q", 0)], ["t"], [("p", "t"), ("t", "q")])
    start = np.array([3, 0], dtype=np.int64)  # not a marking of the net: the explorer never passes one
    assert field_bounds(net, start) == tight_bounds(net, start)


def test_nets_without_transitions_or_places_and_huge_weights() -> None:
    lone = build_net([("a", 2), ("b", 0, 4)], [], [])
    assert field_bounds(lone, _start(lone)) == [2, 0]
    empty = PetriNet("empty")
    assert field_bounds(empty, _start(empty)) == []
    big = 2**50  # HiGHS refuses the coefficient: no LP bound, as on the per-place path
    net = build_net([("p1", 1), ("p2", 0)], ["t1"], [("p1", "t1"), ("t1", "p2", big)])
    assert tight_bounds(net, _start(net)) == [None, None]
    # p1 gains no tokens (its start value); the exact semiflow 2**50 p1 + p2 bounds p2
    assert field_bounds(net, _start(net)) == [1, big]


def test_certified_dual_agrees_with_certified_lp_bound() -> None:
    """The returned dual is feasible in exact arithmetic and its bound reaches the float optimum
    (``certified_lp_bound`` is ``certified_dual``'s first item, so agreement is checked once)."""
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(50):
        a = rng.integers(-3, 4, size=(5, 4))
        b = rng.integers(0, 6, size=5).tolist()
        obj = rng.integers(-2, 3, size=4)
        res = scipy.optimize.linprog(-obj, A_ub=a, b_ub=b, bounds=(0, None), method="highs")
        if res.status != 0:
            continue
        y = -np.asarray(res.ineqlin.marginals)
        target = int(np.floor(-res.fun + 1e-6))
        got = certified_dual(a, b, obj, y, target=target)
        assert certified_lp_bound(a, b, obj, y, target=target) == (None if got is None else got[0])
        if got is not None:
            bound, scaled, lcm = got
            assert bound == target
            assert (scaled >= 0).all() and (a.T @ scaled >= lcm * obj).all()
            assert bound == int(np.dot(b, scaled)) // lcm
            checked += 1
    assert checked >= 10  # the solver's duals of these small LPs do check


def test_widths_match_the_per_place_lp_on_the_mcc_nets(shared_dir) -> None:
    from petri_imitation.pnml import load

    models = sorted((shared_dir / "models" / "mcc").glob("*/model.pnml"))
    assert models
    for path in models:
        net = load(path)
        fast = field_bounds(net, _start(net))
        assert _widths(fast) == _widths(tight_bounds(net, _start(net))), path.parent.name
