"""The built-in layered layout, used when Graphviz is not installed.

A Sugiyama-style layout in four steps, each a short function:

1. cycles are broken by reversing, inside each strongly connected component,
   the edges that go back in a breadth-first order from the sources;
2. nodes are put in layers by longest path from the sources (sources are then
   pulled down next to their first successor), long edges get dummy nodes;
3. the order inside each layer is improved by barycentre sweeps, keeping the
   order with the fewest crossings;
4. positions along a layer are the least-squares fit to the neighbours'
   positions under the minimum separations (solved exactly by pool-adjacent-
   violators), and the edges become smooth curves through their dummy nodes.

The result is a :class:`Scene` of plain primitives (circles, rectangles,
cubic paths, polygons, texts) in points, which :mod:`.svg` and :mod:`.raster`
write out. Everything is deterministic: ties are broken by the figure's order.

References
----------
K. Sugiyama, S. Tagawa, M. Toda, "Methods for visual understanding of
hierarchical system structures", IEEE Trans. SMC 11(2), 1981.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections import deque
from dataclasses import dataclass, field

from .model import Figure, FigureNode

__all__ = ["Scene", "Circle", "Rect", "Curve", "Polygon", "Text", "layout_figure", "text_width"]

Point = tuple[float, float]

FONT_SIZE = 11.0      # node labels, points
STATE_FONT = 12.0     # markings in states
NOTE_FONT = 9.0       # "dead", "repeated", ... inside states
EDGE_FONT = 10.0
LINE = 13.0           # line height of labels under nodes
PLACE_R = 18.0
BAR_LONG, BAR_SHORT = 32.0, 8.0
ARROW_LEN, ARROW_HALF = 8.0, 3.2


# ---------------------------------------------------------------- primitives
@dataclass
class Circle:
    cx: float
    cy: float
    r: float
    fill: str = "white"
    stroke: str | None = "black"
    width: float = 1.4
    dashed: bool = False


@dataclass
class Rect:
    x: float
    y: float
    w: float
    h: float
    rx: float = 0.0
    fill: str = "white"
    stroke: str | None = "black"
    width: float = 1.2
    dashed: bool = False


@dataclass
class Curve:
    """A path: ``start`` then cubic segments ``(control1, control2, end)``."""

    start: Point
    segments: list[tuple[Point, Point, Point]]
    width: float = 1.1
    dotted: bool = False
    color: str = "black"


@dataclass
class Polygon:
    points: list[Point]
    fill: str = "black"


@dataclass
class Text:
    """One line of text; ``y`` is the baseline, ``anchor`` is start, middle or end."""

    x: float
    y: float
    text: str
    size: float = FONT_SIZE
    anchor: str = "middle"
    bold: bool = False
    halo: bool = False


@dataclass
class Scene:
    """Primitives in drawing order, in points, inside ``(0, 0, width, height)``."""

    width: float
    height: float
    items: list = field(default_factory=list)
    title: str = ""


# ---------------------------------------------------------------- text metrics
_NARROW = set(" ,.:;'|!il()[]{}")
_WIDE = set("mwMW@%")


def text_width(text: str, size: float) -> float:
    """Estimated width of ``text`` in points for a sans-serif font of ``size`` points."""
    units = 0.0
    for ch in text:
        if ch in _NARROW:
            units += 0.34
        elif ch in _WIDE:
            units += 0.9
        elif ch.isupper():
            units += 0.7
        else:
            units += 0.6
    return units * size


# ---------------------------------------------------------------- node geometry
@dataclass
class _Geom:
    w: float                 # shape width
    h: float                 # shape height
    left: float              # extents around the shape centre, labels included
    right: float
    top: float
    bottom: float


def _geometry(node: FigureNode, direction: str, loop: bool) -> _Geom:
    if node.kind == "place":
        w = h = 2 * PLACE_R
    elif node.kind == "transition":
        w, h = (BAR_SHORT, BAR_LONG) if direction == "LR" else (BAR_LONG, BAR_SHORT)
    elif node.kind == "start":
        w = h = 7.0
    else:
        widths = [text_width(node.text, STATE_FONT)] + [text_width(s, NOTE_FONT) for s in node.below]
        w = max(widths) + 22.0
        h = 26.0 + 11.0 * len(node.below)
        if node.double:
            w, h = w + 8.0, h + 8.0
    half_w = w / 2
    bottom = h / 2
    if node.kind in ("place", "transition") and node.below:
        half_w = max(half_w, max(text_width(s, FONT_SIZE) for s in node.below) / 2 + 2)
        bottom = h / 2 + 4 + LINE * len(node.below)
    right = half_w + (44.0 if loop else 0.0)
    return _Geom(w, h, half_w, right, h / 2, bottom)


# ---------------------------------------------------------------- 1. cycles
def _break_cycles(n: int, edges: list[tuple[int, int]]) -> set[tuple[int, int]]:
    """The edges to reverse: inside each strongly connected component, those that go back in a
    breadth-first order from the sources.

    Nodes are ranked by (breadth-first depth, figure order), the search started at the nodes
    without a predecessor, then at any node not yet reached, in figure order. An edge between
    two components is never reversed (the components form a DAG); an edge inside one is
    reversed when it goes to a node of no higher rank. Breadth-first depth keeps the layers few
    on state graphs, where a depth-first search makes a chain of every state
    (Philosophers-PT-000005's reachability graph: 7 layers and 136 dummy nodes, against 195
    layers and 43,750 dummy nodes)."""
    if not edges:
        return set()
    import numpy as np
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    succ: list[list[int]] = [[] for _ in range(n)]
    indeg = [0] * n
    for u, v in edges:
        succ[u].append(v)
        indeg[v] += 1
    ends = np.asarray(edges, dtype=np.int64)
    adjacency = coo_matrix((np.ones(len(edges), dtype=np.int8), (ends[:, 0], ends[:, 1])), shape=(n, n)).tocsr()
    component = connected_components(adjacency, directed=True, connection="strong")[1].tolist()
    depth = [-1] * n
    for root in [v for v in range(n) if indeg[v] == 0] + list(range(n)):
        if depth[root] >= 0:
            continue
        depth[root] = 0
        queue = deque([root])
        while queue:
            u = queue.popleft()
            for v in succ[u]:
                if depth[v] < 0:
                    depth[v] = depth[u] + 1
                    queue.append(v)
    return {(u, v) for u, v in edges if component[u] == component[v] and (depth[v], v) <= (depth[u], u)}


# ---------------------------------------------------------------- 2. layers
def _layers(n: int, dag: set[tuple[int, int]]) -> list[int]:
    """Longest-path layering from the sources, sources then pulled next to their successors."""
    succ: list[list[int]] = [[] for _ in range(n)]
    pred: list[list[int]] = [[] for _ in range(n)]
    for u, v in sorted(dag):
        succ[u].append(v)
        pred[v].append(u)
    indeg = [len(p) for p in pred]
    heap = [v for v in range(n) if indeg[v] == 0]
    heapq.heapify(heap)
    layer = [0] * n
    while heap:
        u = heapq.heappop(heap)
        for v in succ[u]:
            layer[v] = max(layer[v], layer[u] + 1)
            indeg[v] -= 1
            if indeg[v] == 0:
                heapq.heappush(heap, v)
    for v in range(n):
        if not pred[v] and succ[v]:
            layer[v] = min(layer[s] for s in succ[v]) - 1
    return layer


# ---------------------------------------------------------------- 3. order
def _crossings(upper: list[int], down: list[list[int]], pos: dict[int, int]) -> int:
    pairs = sorted((pos[u], pos[v]) for u in upper for v in down[u])
    tree = [0] * (max((pv for _, pv in pairs), default=0) + 2)
    count = 0
    for seen, (_, pv) in enumerate(pairs):  # inversions of pv, by a Fenwick tree
        i = pv + 1
        below = 0
        while i > 0:
            below += tree[i]
            i -= i & -i
        count += seen - below
        i = pv + 1
        while i < len(tree):
            tree[i] += 1
            i += i & -i
    return count


def _order(levels: list[list[int]], up: list[list[int]], down: list[list[int]], sweeps: int = 12) -> list[list[int]]:
    def positions(levels_: list[list[int]]) -> dict[int, int]:
        return {v: i for level in levels_ for i, v in enumerate(level)}

    def total(levels_: list[list[int]]) -> int:
        pos = positions(levels_)
        return sum(_crossings(levels_[i], down, pos) for i in range(len(levels_) - 1))

    def sweep(levels_: list[list[int]], downward: bool) -> list[list[int]]:
        levels_ = [list(level) for level in levels_]
        pos = positions(levels_)
        rng = range(1, len(levels_)) if downward else range(len(levels_) - 2, -1, -1)
        neigh = up if downward else down

        def key(v: int) -> float:  # barycentre of the neighbours on the layer swept from
            ns = neigh[v]
            return sum(pos[u] for u in ns) / len(ns) if ns else pos[v]

        for i in rng:
            levels_[i].sort(key=key)
            for j, v in enumerate(levels_[i]):
                pos[v] = j
        return levels_

    current = sweep(levels, True)
    best, best_count = current, total(current)
    for k in range(sweeps):
        if best_count == 0:
            break
        current = sweep(current, downward=(k % 2 == 1))
        count = total(current)
        if count < best_count:
            best, best_count = current, count
    return best


# ---------------------------------------------------------------- 4. positions
def _pava(targets: list[float], weights: list[float]) -> list[float]:
    """Non-decreasing least-squares fit (pool adjacent violators)."""
    blocks: list[list[float]] = []  # [mean, weight, count]
    for t, w in zip(targets, weights, strict=True):
        blocks.append([t, w, 1])
        while len(blocks) > 1 and blocks[-2][0] > blocks[-1][0]:
            m2, w2, c2 = blocks.pop()
            m1, w1, c1 = blocks.pop()
            blocks.append([(m1 * w1 + m2 * w2) / (w1 + w2), w1 + w2, c1 + c2])
    out: list[float] = []
    for mean, _, count in blocks:
        out.extend([mean] * int(count))
    return out


def _place_layer(level: list[int], desired: list[float], before: list[float], after: list[float],
                 gap: float, weight: list[float]) -> list[float]:
    offsets = [0.0]
    for a, b in itertools.pairwise(level):
        offsets.append(offsets[-1] + after[a] + gap + before[b])
    fitted = _pava([d - o for d, o in zip(desired, offsets, strict=True)], [weight[v] for v in level])
    return [f + o for f, o in zip(fitted, offsets, strict=True)]


def _coordinates(levels: list[list[int]], up: list[list[int]], down: list[list[int]],
                 before: list[float], after: list[float], gap: float, is_dummy: list[bool]) -> list[float]:
    n = len(before)
    coord = [0.0] * n
    weight = [2.0 if d else 1.0 for d in is_dummy]
    for level in levels:
        x = 0.0
        for j, v in enumerate(level):
            if j:
                x += after[level[j - 1]] + gap + before[v]
            coord[v] = x
        shift = (coord[level[0]] + coord[level[-1]]) / 2 if level else 0.0
        for v in level:
            coord[v] -= shift
    passes = ["down", "up"] * 4 + ["both", "both"]
    for mode in passes:
        order = range(len(levels)) if mode != "up" else range(len(levels) - 1, -1, -1)
        for i in order:
            level = levels[i]
            desired = []
            for v in level:
                ns = up[v] if mode == "down" else down[v] if mode == "up" else up[v] + down[v]
                desired.append(sum(coord[u] for u in ns) / len(ns) if ns else coord[v])
            for v, c in zip(level, _place_layer(level, desired, before, after, gap, weight), strict=True):
                coord[v] = c
    return coord


# ---------------------------------------------------------------- geometry helpers
def _boundary(center: Point, geom: _Geom, kind: str, toward: Point, pad: float = 1.5) -> Point:
    cx, cy = center
    dx, dy = toward[0] - cx, toward[1] - cy
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return center
    ux, uy = dx / d, dy / d
    if kind in ("place", "start"):
        t = geom.w / 2 + pad
    else:
        a, b = geom.w / 2 + pad, geom.h / 2 + pad
        t = min(a / abs(ux) if abs(ux) > 1e-9 else math.inf, b / abs(uy) if abs(uy) > 1e-9 else math.inf)
    return cx + ux * t, cy + uy * t


def _smooth(points: list[Point]) -> list[tuple[Point, Point, Point]]:
    """Catmull-Rom through ``points`` as cubic segments (straight when two points)."""
    segs = []
    for i in range(len(points) - 1):
        p0 = points[i - 1] if i > 0 else points[i]
        p1, p2 = points[i], points[i + 1]
        p3 = points[i + 2] if i + 2 < len(points) else p2
        c1 = (p1[0] + (p2[0] - p0[0]) / 6, p1[1] + (p2[1] - p0[1]) / 6)
        c2 = (p2[0] - (p3[0] - p1[0]) / 6, p2[1] - (p3[1] - p1[1]) / 6)
        segs.append((c1, c2, p2))
    return segs


def _arrowhead(tip: Point, frm: Point) -> tuple[Polygon, Point]:
    dx, dy = tip[0] - frm[0], tip[1] - frm[1]
    d = math.hypot(dx, dy) or 1.0
    ux, uy = dx / d, dy / d
    base = (tip[0] - ux * ARROW_LEN, tip[1] - uy * ARROW_LEN)
    left = (base[0] - uy * ARROW_HALF, base[1] + ux * ARROW_HALF)
    right = (base[0] + uy * ARROW_HALF, base[1] - ux * ARROW_HALF)
    return Polygon([tip, left, right]), base


def _midpoint(points: list[Point]) -> tuple[Point, Point]:
    """Point halfway along a polyline, and the unit direction there."""
    lengths = [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(points)]
    half = sum(lengths) / 2
    for (a, b), length in zip(itertools.pairwise(points), lengths, strict=True):
        if half <= length and length > 0:
            t = half / length
            direction = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
            return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t), direction
        half -= length
    return points[0], (1.0, 0.0)


# ---------------------------------------------------------------- the layout
def layout_figure(figure: Figure) -> Scene:
    """Lay out ``figure`` and return the scene to draw.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> from petri_imitation.drawing.model import net_figure
    >>> scene = layout_figure(net_figure(thesis_example_net()))
    >>> sum(isinstance(i, Circle) for i in scene.items) >= 5
    True
    """
    nodes = figure.nodes
    n = len(nodes)
    lr = figure.direction == "LR"
    drawn = _merged_edges(figure)
    loops = {u for u, v, _, c, _, _ in drawn if u == v}
    geoms = [_geometry(node, figure.direction, i in loops) for i, node in enumerate(nodes)]

    structural = [(u, v) for u, v, _, c, _, _ in drawn if c and u != v]
    back = _break_cycles(n, structural)
    dag = {(v, u) if (u, v) in back else (u, v) for u, v in structural}
    layer = _layers(n, dag)
    low = min(layer) if layer else 0
    graph = _VirtualGraph(n, [x - low for x in layer], structural, back)
    total = len(graph.layer_of)
    levels: list[list[int]] = [[] for _ in range(max(graph.layer_of, default=0) + 1)]
    for v in range(total):
        levels[graph.layer_of[v]].append(v)
    levels = _order(levels, graph.up, graph.down)

    # extents: along the layer (order axis) and across it (layer axis)
    dummy_half = 5.0
    pad = total - n
    if lr:
        before = [g.top for g in geoms] + [dummy_half] * pad
        after = [g.bottom for g in geoms] + [dummy_half] * pad
        thick_b = [g.left for g in geoms] + [0.0] * pad
        thick_a = [g.right for g in geoms] + [0.0] * pad
        gap, ranksep = 22.0, 46.0
    else:
        before = [g.left for g in geoms] + [dummy_half] * pad
        after = [g.right for g in geoms] + [dummy_half] * pad
        thick_b = [g.top for g in geoms] + [0.0] * pad
        thick_a = [g.bottom for g in geoms] + [0.0] * pad
        gap, ranksep = 28.0, 44.0
    order_c = _coordinates(levels, graph.up, graph.down, before, after, gap, graph.is_dummy)
    layer_pos = _layer_positions(levels, thick_a, thick_b, ranksep)
    centre: list[Point] = [
        (layer_pos[graph.layer_of[v]], order_c[v]) if lr else (order_c[v], layer_pos[graph.layer_of[v]])
        for v in range(total)
    ]

    items: list = []
    # edges under nodes
    pairs = {(u, v) for u, v, d, c, _, _ in drawn if not d and u != v}
    for u, v, dotted, constraint, arrow, label in drawn:
        if u == v:
            items += _loop(centre[u], geoms[u], label)
            continue
        pts = [centre[x] for x in graph.chains.get((u, v), [u, v])] if constraint else [centre[u], centre[v]]
        if (v, u) in pairs and not dotted:
            pts = _bend(pts, 11.0)
        start = _boundary(pts[0], geoms[u], nodes[u].kind, pts[1])
        tip = _boundary(pts[-1], geoms[v], nodes[v].kind, pts[-2])
        items += _edge_items([start, *pts[1:-1], tip], dotted, arrow, label, lr)
    for i, node in enumerate(nodes):
        items += _draw_node(node, centre[i], geoms[i])

    return _frame(items, figure)


#: One edge as drawn: (source, target, dotted, constraint, arrow, label), parallel edges merged.
_DrawnEdge = tuple[int, int, bool, bool, bool, str]


def _merged_edges(figure: Figure) -> list[_DrawnEdge]:
    """The edges drawn: parallel edges merged into one with their labels joined."""
    index = {node.key: i for i, node in enumerate(figure.nodes)}
    merged: dict[tuple[int, int, bool, bool, bool], list[str]] = {}
    for e in figure.edges:
        key = (index[e.source], index[e.target], e.dotted, e.constraint, e.arrow)
        merged.setdefault(key, [])
        if e.label:
            merged[key].append(e.label)
    return [(u, v, dotted, constraint, arrow, ", ".join(labels))
            for (u, v, dotted, constraint, arrow), labels in merged.items()]


class _VirtualGraph:
    """The layered graph with a dummy node on every layer a long edge crosses.

    ``layer_of``, ``is_dummy``, ``up`` and ``down`` cover the real nodes ``[0, n)`` then
    the dummies; ``chains[(u, v)]`` is the path of a structural edge through its dummies.
    """

    def __init__(self, n: int, layer: list[int], structural: list[tuple[int, int]],
                 back: set[tuple[int, int]]) -> None:
        self.layer_of = list(layer)
        self.is_dummy = [False] * n
        self.up: list[list[int]] = [[] for _ in range(n)]
        self.down: list[list[int]] = [[] for _ in range(n)]
        self.chains: dict[tuple[int, int], list[int]] = {}
        for u, v in structural:
            a, b = (v, u) if (u, v) in back else (u, v)
            chain = [a, *[self._dummy(lv) for lv in range(self.layer_of[a] + 1, self.layer_of[b])], b]
            for x, y in itertools.pairwise(chain):
                self.down[x].append(y)
                self.up[y].append(x)
            self.chains[(u, v)] = chain if (u, v) not in back else chain[::-1]

    def _dummy(self, level: int) -> int:
        d = len(self.layer_of)
        self.layer_of.append(level)
        self.is_dummy.append(True)
        self.up.append([])
        self.down.append([])
        return d


def _layer_positions(levels: list[list[int]], thick_a: list[float], thick_b: list[float],
                     ranksep: float) -> list[float]:
    """Coordinate of each layer across the layers: ``ranksep`` between the thickest nodes."""
    layer_pos = []
    acc = 0.0
    for i, level in enumerate(levels):
        if i:
            acc += max((thick_a[v] for v in levels[i - 1]), default=0.0) + ranksep + max(
                (thick_b[v] for v in level), default=0.0)
        layer_pos.append(acc)
    return layer_pos


def _edge_items(line: list[Point], dotted: bool, arrow: bool, label: str, lr: bool) -> list:
    """The curve of one edge along ``line`` (boundary to boundary), its arrowhead and its label."""
    tip = line[-1]
    if arrow:
        head, line_end = _arrowhead(tip, line[-2])
    else:
        head, line_end = None, tip
    segs = _smooth([*line[:-1], line_end])
    items: list = [Curve(line[0], segs, dotted=dotted, width=1.0 if dotted else 1.1)]
    if head is not None:
        items.append(head)
    if label:
        (mx, my), (dx, dy) = _midpoint(line)
        if lr:
            nx_, ny_ = (dy, -dx) if dx >= 0 else (-dy, dx)   # above the arc
            items.append(Text(mx + nx_ * 8, my + ny_ * 8 + 3, label, EDGE_FONT, "middle", halo=True))
        else:
            items.append(Text(mx + 5, my + 3.5, label, EDGE_FONT, "start", halo=True))
    return items


def _bend(pts: list[Point], amount: float) -> list[Point]:
    """Shift the inside of a path to the right of travel (two-way edges part this way)."""
    (x0, y0), (x1, y1) = pts[0], pts[-1]
    d = math.hypot(x1 - x0, y1 - y0) or 1.0
    nx_, ny_ = -(y1 - y0) / d, (x1 - x0) / d
    if len(pts) == 2:
        return [pts[0], ((x0 + x1) / 2 + nx_ * amount, (y0 + y1) / 2 + ny_ * amount), pts[1]]
    return [pts[0], *[(x + nx_ * amount, y + ny_ * amount) for x, y in pts[1:-1]], pts[-1]]


def _loop(c: Point, g: _Geom, label: str) -> list:
    x = c[0] + g.w / 2
    top, bottom = (x, c[1] - g.h / 4), (x + 1.5, c[1] + g.h / 4)
    c1, c2 = (x + 34, c[1] - g.h / 2 - 8), (x + 34, c[1] + g.h / 2 + 8)
    head, base = _arrowhead(bottom, (bottom[0] + 8, bottom[1] + 3))
    items: list = [Curve(top, [(c1, c2, base)]), head]
    if label:
        items.append(Text(x + 28, c[1] + 3.5, label, EDGE_FONT, "start", halo=True))
    return items


def _tokens(cx: float, cy: float, tokens: int) -> list:
    r, s = 3.6, 5.2
    table: dict[int, list[tuple[float, float]]] = {
        1: [(0, 0)],
        2: [(-s, 0), (s, 0)],
        3: [(0, -s), (-s, s * 0.8), (s, s * 0.8)],
        4: [(-s, -s), (s, -s), (-s, s), (s, s)],
    }
    return [Circle(cx + dx, cy + dy, r, fill="black", stroke=None) for dx, dy in table[tokens]]


def _draw_node(node: FigureNode, c: Point, g: _Geom) -> list:
    cx, cy = c
    items: list = []
    fill = node.fill or "white"
    if node.kind == "place":
        items.append(Circle(cx, cy, PLACE_R, fill=fill, dashed=node.dashed, width=2.2 if node.bold else 1.4))
        if 1 <= node.tokens <= 4:
            items += _tokens(cx, cy, node.tokens)
        elif node.tokens > 4:
            items.append(Text(cx, cy + 5, str(node.tokens), 14.0))
    elif node.kind == "transition":
        items.append(Rect(cx - g.w / 2, cy - g.h / 2, g.w, g.h, fill="black", stroke="black", width=1.0))
    elif node.kind == "start":
        items.append(Circle(cx, cy, 3.5, fill="black", stroke=None))
    else:
        w, h = g.w, g.h
        width = 2.2 if node.bold else 1.1
        if node.double:
            items.append(Rect(cx - w / 2, cy - h / 2, w, h, rx=9.0, fill="white", width=1.0, dashed=node.dashed))
            w, h = w - 8, h - 8
        items.append(Rect(cx - w / 2, cy - h / 2, w, h, rx=6.0, fill=fill, width=width, dashed=node.dashed))
        top = cy - 11.0 * len(node.below) / 2
        items.append(Text(cx, top + 4.5, node.text, STATE_FONT))
        for j, note in enumerate(node.below):
            items.append(Text(cx, top + 4.5 + 11.0 * (j + 1), note, NOTE_FONT))
        return items
    if node.below:
        y = cy + g.h / 2 + 4 + 10
        for j, line in enumerate(node.below):
            items.append(Text(cx, y + LINE * j, line, FONT_SIZE))
    return items


def _bounds(items: list) -> tuple[float, float, float, float]:
    xs: list[float] = []
    ys: list[float] = []
    for it in items:
        if isinstance(it, Circle):
            xs += [it.cx - it.r, it.cx + it.r]
            ys += [it.cy - it.r, it.cy + it.r]
        elif isinstance(it, Rect):
            xs += [it.x, it.x + it.w]
            ys += [it.y, it.y + it.h]
        elif isinstance(it, Curve):
            for p in [it.start, *[q for seg in it.segments for q in seg]]:
                xs.append(p[0])
                ys.append(p[1])
        elif isinstance(it, Polygon):
            xs += [p[0] for p in it.points]
            ys += [p[1] for p in it.points]
        elif isinstance(it, Text):
            w = text_width(it.text, it.size)
            x0 = it.x - w / 2 if it.anchor == "middle" else it.x if it.anchor == "start" else it.x - w
            xs += [x0, x0 + w]
            ys += [it.y - it.size, it.y + it.size * 0.25]
    if not xs:
        return 0.0, 0.0, 0.0, 0.0
    return min(xs), min(ys), max(xs), max(ys)


def _frame(items: list, figure: Figure) -> Scene:
    """Add the caption under the drawing and move everything inside a margin."""
    x0, y0, x1, y1 = _bounds(items)
    lines = [figure.name, *figure.caption]
    y = y1 + 22
    for j, line in enumerate(lines):
        items.append(Text((x0 + x1) / 2, y + 15 * j, line, 12.0, bold=(j == 0)))
    x0, y0, x1, y1 = _bounds(items)
    margin = 12.0
    dx, dy = margin - x0, margin - y0

    def mv(p: Point) -> Point:
        return p[0] + dx, p[1] + dy

    for it in items:
        if isinstance(it, Circle):
            it.cx, it.cy = it.cx + dx, it.cy + dy
        elif isinstance(it, Rect):
            it.x, it.y = it.x + dx, it.y + dy
        elif isinstance(it, Curve):
            it.start = mv(it.start)
            it.segments = [(mv(a), mv(b), mv(c)) for a, b, c in it.segments]
        elif isinstance(it, Polygon):
            it.points = [mv(p) for p in it.points]
        elif isinstance(it, Text):
            it.x, it.y = it.x + dx, it.y + dy
    return Scene(x1 - x0 + 2 * margin, y1 - y0 + 2 * margin, items, figure.name)
