"""The built-in layered layout: layers follow the arcs, nodes never overlap, same input same picture."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import HealthCheck, given, settings

from petri_imitation.analysis import reachability_graph, reachability_tree
from petri_imitation.drawing.layout import (
    Circle,
    Curve,
    Polygon,
    Rect,
    Text,
    _break_cycles,
    _crossings,
    _layers,
    _pava,
    layout_figure,
)
from petri_imitation.drawing.model import graph_figure, net_figure, tree_figure
from petri_imitation.drawing.svg import scene_to_svg
from petri_imitation.petrinet import PetriNet, thesis_example_net
from tests.strategies import random_nets

from .helpers import svg_texts, task_net

PLACE_R = 18.0


def shapes(scene):
    """Big circles (places) and black rects (transitions) and state boxes, as bounding boxes."""
    boxes = []
    for it in scene.items:
        if isinstance(it, Circle) and it.r == PLACE_R:
            boxes.append((it.cx - it.r, it.cy - it.r, it.cx + it.r, it.cy + it.r))
        elif isinstance(it, Rect):
            boxes.append((it.x, it.y, it.x + it.w, it.y + it.h))
    return boxes


def overlaps(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def centre_of_text(scene, label):
    for it in scene.items:
        if isinstance(it, Text) and it.text == label:
            return it.x, it.y
    raise AssertionError(f"no text {label!r}")


def test_thesis_net_layers_follow_the_arcs():
    net = thesis_example_net()
    scene = layout_figure(net_figure(net))
    x = {label: centre_of_text(scene, label)[0] for label in (*net.place_ids, *net.transition_ids)}
    for arc in net.arcs:
        assert x[arc.source] < x[arc.target], arc


def test_places_circles_with_token_dots_transitions_bars():
    net = PetriNet("tokens")
    for k in range(6):
        net.add_place(f"p{k}", tokens=k)
    net.add_transition("t")
    for k in range(6):
        net.add_arc(f"p{k}", "t")
    scene = layout_figure(net_figure(net))
    places = [it for it in scene.items if isinstance(it, Circle) and it.r == PLACE_R]
    dots = [it for it in scene.items if isinstance(it, Circle) and it.r < 5 and it.fill == "black"]
    assert len(places) == 6
    inside = {id(p): [d for d in dots if math.hypot(d.cx - p.cx, d.cy - p.cy) + d.r <= p.r] for p in places}
    counts = sorted(len(v) for v in inside.values())
    assert counts == [0, 0, 1, 2, 3, 4]  # p0 empty, p5 shows a number instead of dots
    assert any(isinstance(it, Text) and it.text == "5" for it in scene.items)
    (bar,) = [it for it in scene.items if isinstance(it, Rect)]
    assert bar.fill == "black" and bar.h > 3 * bar.w


def test_graph_and_tree_top_down():
    tree = reachability_tree(thesis_example_net())
    scene = layout_figure(tree_figure(tree))
    rects = [it for it in scene.items if isinstance(it, Rect)]
    assert len(rects) == len(tree.nodes) + 1  # the terminal node has a double border
    graph = reachability_graph(thesis_example_net())
    scene = layout_figure(graph_figure(graph))
    y = {str(graph.marking(i)): centre_of_text(scene, str(graph.marking(i)))[1] for i in range(graph.n_states)}
    for i in range(graph.n_states):
        for _, j in graph.successors(i):
            assert y[str(graph.marking(i))] < y[str(graph.marking(j))]
    arrows = [it for it in scene.items if isinstance(it, Polygon)]
    assert len(arrows) == graph.n_edges + 1  # + the start arrow


def test_self_loops_and_two_way_arcs_are_drawn_apart():
    net = task_net()  # b <-> t1 and d <-> t1
    scene = layout_figure(net_figure(net))
    curves = [it for it in scene.items if isinstance(it, Curve)]
    assert len(curves) == len(net.arcs)
    starts = [tuple(round(v, 3) for v in c.start) for c in curves]
    assert len(set(starts)) == len(starts)
    # a reachability graph with a self-loop state (a transition that changes nothing)
    loop = PetriNet("loop")
    loop.add_place("p", tokens=1)
    loop.add_transition("t")
    loop.add_arc("p", "t")
    loop.add_arc("t", "p")
    graph = reachability_graph(loop)
    scene = layout_figure(graph_figure(graph))
    assert sum(isinstance(it, Curve) for it in scene.items) == 2  # start arrow + loop
    assert "t" in [it.text for it in scene.items if isinstance(it, Text)]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(max_places=6, max_transitions=6))
def test_random_nets_no_overlap_inside_scene_deterministic(net):
    figure = net_figure(net)
    scene = layout_figure(figure)
    boxes = shapes(scene)
    assert len(boxes) == len(net)
    for a, b in itertools.combinations(boxes, 2):
        assert not overlaps(a, b)
    for x0, y0, x1, y1 in boxes:
        assert x0 >= 0 and x1 <= scene.width and y0 >= 0 and y1 <= scene.height
    assert scene_to_svg(scene) == scene_to_svg(layout_figure(net_figure(net.copy())))
    texts = svg_texts(scene_to_svg(scene))
    for node_id in (*net.place_ids, *net.transition_ids):
        assert node_id in texts


def test_crossing_count():
    down = [[3], [2], [], [], ]
    # layer 0: 0, 1 ; layer 1: 2, 3 ; edges 0->3 and 1->2 cross once
    assert _crossings([0, 1], down, {0: 0, 1: 1, 2: 0, 3: 1}) == 1
    assert _crossings([0, 1], down, {0: 0, 1: 1, 2: 1, 3: 0}) == 0


def test_barycentre_ordering_removes_avoidable_crossings():
    net = PetriNet("cross")
    for p in ("a", "b", "c", "d"):
        net.add_place(p)
    for t in ("t1", "t2"):
        net.add_transition(t)
    net.add_arc("a", "t2")
    net.add_arc("b", "t1")
    net.add_arc("t2", "c")
    net.add_arc("t1", "d")
    scene = layout_figure(net_figure(net))
    y = {k: centre_of_text(scene, k)[1] for k in ("a", "b", "t1", "t2")}
    assert (y["a"] < y["b"]) == (y["t2"] < y["t1"])


@pytest.mark.parametrize("targets", [[3.0, 1.0], [1.0, 2.0, 0.0, 5.0], [5.0, 4.0, 3.0, 2.0, 1.0]])
def test_pava_is_the_monotone_least_squares_fit(targets):
    fit = _pava(targets, [1.0] * len(targets))
    assert all(a <= b + 1e-12 for a, b in itertools.pairwise(fit))
    assert sum(fit) == pytest.approx(sum(targets))  # the fit keeps the mean of each pooled block
    best = sum((f - t) ** 2 for f, t in zip(fit, targets, strict=True))
    grid = [v / 4 for v in range(-4, 25)]  # brute force over a grid of monotone vectors
    for cand in itertools.combinations_with_replacement(grid, len(targets)):
        if len(targets) <= 2 or cand[0] in (0.0, 1.0, 2.0, 3.0):
            assert sum((c - t) ** 2 for c, t in zip(cand, targets, strict=True)) >= best - 1e-9


def test_cycles_are_broken_inside_components_only_and_state_graphs_stay_shallow():
    from tests.nets import parallel_buffers

    # a DAG whose last node points back at a shallow one: no cycle, nothing reversed
    assert _break_cycles(5, [(0, 1), (1, 2), (2, 3), (0, 4), (3, 4)]) == set()
    # a ring: exactly one edge reversed, the one closing it
    assert _break_cycles(4, [(0, 1), (1, 2), (2, 3), (3, 0)]) == {(3, 0)}
    # the reachability graph of 6 independent switches (a 6-cube, strongly connected): the layers are the
    # breadth-first depths, 7 of them, not a depth-first chain through all 64 states
    g = reachability_graph(parallel_buffers(6))
    edges = sorted(set(zip(g.edge_source.tolist(), g.edge_target.tolist(), strict=True)))
    back = _break_cycles(g.n_states, edges)
    layer = _layers(g.n_states, {(v, u) if (u, v) in back else (u, v) for u, v in edges})
    assert max(layer) - min(layer) + 1 == 7
