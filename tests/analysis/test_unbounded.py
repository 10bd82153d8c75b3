"""Every unbounded place, one replayable pump each, and L1 / deadlocks on unbounded nets."""

from __future__ import annotations

from collections import deque

from hypothesis import HealthCheck, given, settings

from petri_imitation.analysis import analysis_report
from petri_imitation.analysis.coverability import OMEGA, coverability_graph, unbounded_witnesses
from tests.nets import build_net
from tests.strategies import random_nets


def _net(places, arcs, transitions):
    return build_net(places, transitions, arcs)


def pump_drain():
    """The issue's net: ``pump`` fills ``grow``, ``drain`` moves one token of it to two of ``idle``."""
    return _net([("run", 1), ("grow", 0), ("idle", 0)],
                [("run", "pump"), ("pump", "run"), ("pump", "grow"), ("grow", "drain"), ("drain", "idle", 2)],
                ["pump", "drain"])


def chain():
    """A chain of unbounded places a -> b -> c -> d, each fed by the one before."""
    places = [("run", 1), ("a", 0), ("b", 0), ("c", 0), ("d", 0)]
    arcs = [("run", "pump"), ("pump", "run"), ("pump", "a")]
    for x, y, t in (("a", "b", "ab"), ("b", "c", "bc"), ("c", "d", "cd")):
        arcs += [(x, t), (t, y)]
    return _net(places, arcs, ["pump", "ab", "bc", "cd"])


def after_acceleration():
    """``big`` is marked only by a transition taking 3 tokens of ``a``: ω there needs ω in ``a`` first."""
    return _net([("run", 1), ("a", 0), ("big", 0)],
                [("run", "pump"), ("pump", "run"), ("pump", "a"), ("a", "t3", 3), ("t3", "big")],
                ["pump", "t3"])


def behind_self_loop():
    """``x`` pumped through a self-loop on ``gate``, ``y`` filled from ``x`` only while ``key`` is held."""
    return _net([("gate", 1), ("key", 1), ("x", 0), ("y", 0)],
                [("gate", "t"), ("t", "gate"), ("t", "x"), ("key", "u"), ("u", "key"), ("x", "u"), ("u", "y")],
                ["t", "u"])


def two_branches():
    """A choice at the start: a bounded two-state cycle, or a pump; ``stop`` deadlocks; ``never`` is dead."""
    return _net([("start", 1), ("c1", 0), ("c2", 0), ("loop", 0), ("acc", 0), ("none", 0)],
                [("start", "left"), ("left", "c1"), ("c1", "flip"), ("flip", "c2"), ("c2", "flop"), ("flop", "c1"),
                 ("start", "right"), ("right", "loop"), ("loop", "pump"), ("pump", "loop"), ("pump", "acc"),
                 ("loop", "stop"), ("none", "never")],
                ["left", "flip", "flop", "right", "pump", "stop", "never"])


def _assert_pump(net, place, w, times=3):
    """Fire prefix, then the pump ``times`` times: the place grows each time, nothing drops."""
    m = net.fire_sequence(None, w.prefix)[-1].tokens
    i = net.place_ids.index(place)
    for _ in range(times):
        after = net.fire_sequence(m, w.pump)[-1].tokens
        assert all(b >= a for a, b in zip(m, after, strict=True))
        assert after[i] > m[i]
        m = after


def _brute_growing(net, depth):
    """Places grown by a pump ``M1 -> M2`` (``M1 <= M2``) found on firing sequences up to ``depth``."""
    found: set[str] = set()
    queue = deque([(tuple(net.initial_marking.tokens), ())])
    firing = net.firing_table()
    while queue:
        m, path = queue.popleft()
        if len(path) >= depth:
            continue
        for inputs, changes in firing:
            if any(m[i] < w for i, w in inputs):
                continue
            new = list(m)
            for i, d in changes:
                new[i] += d
            new_t = tuple(new)
            for a in (*path, m):
                if all(x <= y for x, y in zip(a, new_t, strict=True)):
                    found.update(net.place_ids[i] for i in range(len(a)) if a[i] < new_t[i])
            queue.append((new_t, (*path, m)))
    return found


def test_issue_example_lists_idle_too():
    r = analysis_report(pump_drain())
    assert r["bounded"] is False and r["unbounded_places"] == ["grow", "idle"]
    assert set(r["unbounded_witnesses"]) == {"grow", "idle"}
    net = pump_drain()
    for p in ("grow", "idle"):
        w = unbounded_witnesses(net)[p]
        _assert_pump(net, p, w)
    assert r["quasi_live"] is True and r["dead_transitions"] == []
    # pump is never disabled (run starts marked, nothing empties it): deadlock-free by the structure
    assert r["deadlock_reachable"] is False and r["deadlock_method"] == "structural" and "deadlock_reason" in r


def test_chain_acceleration_and_self_loops():
    for make, expected in ((chain, ["a", "b", "c", "d"]), (after_acceleration, ["a", "big"]),
                           (behind_self_loop, ["x", "y"])):
        net = make()
        g = coverability_graph(net)
        assert g.complete and list(g.unbounded_places) == expected, make.__name__
        w = unbounded_witnesses(net, graph=g)
        assert list(w) == expected
        for p in expected:
            _assert_pump(net, p, w[p])
        assert _brute_growing(net, 6) == set(expected)


def test_bounded_branch_and_dead_transition_on_unbounded_net():
    net = two_branches()
    r = analysis_report(net)
    assert r["unbounded_places"] == ["acc"]
    assert r["dead_transitions"] == ["never"] and r["quasi_live"] is False
    assert r["live"] is False
    assert r["deadlock_reachable"] is True
    end = net.fire_sequence(None, r["deadlock_witness"])[-1]
    assert net.enabled_transitions(end) == []
    g = coverability_graph(net)
    bounds = g.place_bounds
    assert bounds["c1"] == 1 and bounds["loop"] == 1 and bounds["acc"] is OMEGA


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(max_places=3, max_transitions=3, max_weight=2, max_tokens=2))
def test_random_nets_against_truncated_brute_force(net):
    g = coverability_graph(net, max_states=5_000)
    if not g.complete:
        return
    omega = set(g.unbounded_places)
    brute = _brute_growing(net, 5)
    assert brute <= omega  # a pump found by brute force is an unbounded place
    w = unbounded_witnesses(net, graph=g, max_nodes=5_000)
    for p, wit in w.items():
        _assert_pump(net, p, wit, times=2)  # every ω place listed with a pump is truly unbounded
    fired = set(g.fireable_transitions)
    assert all(t in fired for t in _brute_fired(net, 4))
    assert set(w) == omega


def _brute_fired(net, depth):
    """Transitions fired on some firing sequence of at most ``depth`` steps."""
    fired: set[str] = set()
    level = {net.initial_marking}
    for _ in range(depth):
        nxt = set()
        for m in level:
            for t in net.enabled_transitions(m):
                fired.add(t)
                nxt.add(net.fire(m, t))
        level = nxt
    return fired
