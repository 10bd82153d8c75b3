"""LTL by the automata approach: formula -> generalised Büchi automaton -> product -> lasso.

``A phi`` holds in a state when no path from it satisfies ``not phi``. The
negation is put in negation normal form (with Release), translated to a
generalised Büchi automaton by the tableau of Gerth, Peled, Vardi and Wolper
(1995), and run in product with the reachability graph. The product is kept as a
sparse matrix; its strongly connected components (scipy) show the *fair* ones -
non-trivial and meeting every acceptance set. A path into a fair component is an
accepting lasso: a counterexample to ``A phi``, a witness of ``E not phi``.

Finite paths: with ``deadlock="mcc"`` or ``"stutter"`` (the MCC's rule for LTL)
a dead state repeats forever, so every maximal path is infinite; with
``"maximal"`` a run may end in a dead state, and ``X f`` there is false (strong
next). Atoms are state formulas, evaluated beforehand into bool vectors.

Everything is iterative; there is no recursion on formulas or graphs.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components

from .ctl import GraphView, _one_each, row_positions
from .errors import LogicError

__all__ = ["Buchi", "translate", "reduce", "Product", "nnf", "Lasso"]

# NNF nodes are tuples: ("T",) ("F",) ("lit", atom, positive) ("and", a, b) ("or", a, b)
# ("X", a) ("WX", a) ("U", a, b) ("R", a, b).
TRUE_N = ("T",)
FALSE_N = ("F",)


def _and(a: tuple, b: tuple) -> tuple:
    if a == FALSE_N or b == FALSE_N:
        return FALSE_N
    if a == TRUE_N:
        return b
    if b == TRUE_N:
        return a
    return ("and", a, b)


def _or(a: tuple, b: tuple) -> tuple:
    if a == TRUE_N or b == TRUE_N:
        return TRUE_N
    if a == FALSE_N:
        return b
    if b == FALSE_N:
        return a
    return ("or", a, b)


def _is_f(e: tuple) -> bool:
    """``e`` is ``F a`` (``true U a``)."""
    return e[0] == "U" and e[1] == TRUE_N


def _is_g(e: tuple) -> bool:
    """``e`` is ``G a`` (``false R a``)."""
    return e[0] == "R" and e[1] == FALSE_N


def _prefix_independent(e: tuple) -> bool:
    """``G F a`` or ``F G a``: true of a path iff true of each of its suffixes."""
    return (_is_g(e) and _is_f(e[2])) or (_is_f(e) and _is_g(e[2]))


def _next(kind: str, a: tuple, infinite: bool) -> tuple:
    if infinite and _prefix_independent(a):  # X G F a = G F a on infinite paths
        return a
    return (kind, a)


def _binary(kind: str, a: tuple, b: tuple, infinite: bool = True) -> tuple:
    """``a U b`` / ``a R b`` with the simplifications that keep automata small."""
    if b in (TRUE_N, FALSE_N):  # a U true = true, a U false = false; same for R
        return b
    # U and R are duals: "U" with (true, F, U) plays the part of "R" with (false, G, R)
    unit, absorbing, is_same = (TRUE_N, FALSE_N, _is_f) if kind == "U" else (FALSE_N, TRUE_N, _is_g)
    if infinite and b[0] == "X" and a == unit:
        # F X c = X F c and G X c = X G c on infinite paths: X moves out, F/G meet inside
        return _next("X", _binary(kind, a, b[1], infinite), infinite)
    if a in (absorbing, b) or is_same(b):  # false U b = b; a U F b = F b (and F F b = F b); dually for R
        return b
    if a == unit and _prefix_independent(b):  # F G F b = G F b, G F G b = F G b
        return b
    if a == unit and b[0] == kind:  # F (x U y) = F y, G (x R y) = G y
        return _binary(kind, unit, b[2], infinite)
    return (kind, a, b)


def nnf(expr: tuple, negate: bool = False, infinite: bool = True) -> tuple:
    """Negation normal form of a formula in the raw tuple language.

    The raw language has ``("lit", i, True)``, ``("T",)``, ``("F",)``, ``("not", a)``,
    ``("and", a, b)``, ``("or", a, b)``, ``("X", a)``, ``("WX", a)`` (weak next),
    ``("U", a, b)``, ``("R", a, b)``. ``X`` and ``WX`` are duals; without finite
    paths they coincide. Simplifies constants, ``a U F b = F b``, ``a R G b = G b``,
    ``F (a U b) = F b``, ``G (a R b) = G b``, ``F G F = G F``, ``G F G = F G``; when every
    path is ``infinite`` also ``F X a = X F a``, ``G X a = X G a`` and ``X`` of ``G F``/``F G``
    disappears. Iterative.
    """
    # explicit stack of (expr, negate, slot) with a results list
    out: list = [None]
    stack: list = [(expr, negate, out, 0)]
    while stack:
        item = stack.pop()
        if item[0] == "__build__":
            _, kind, holder, slot, parts = item
            holder[slot] = _built(kind, [p[0] for p in parts], infinite)
            continue
        e, neg, holder, slot = item
        kind = e[0]
        if kind == "T":
            holder[slot] = FALSE_N if neg else TRUE_N
        elif kind == "F":
            holder[slot] = TRUE_N if neg else FALSE_N
        elif kind == "lit":
            holder[slot] = ("lit", e[1], e[2] != neg)
        elif kind == "not":
            stack.append((e[1], not neg, holder, slot))
        elif kind in ("and", "or"):
            k = kind if not neg else ("or" if kind == "and" else "and")
            parts = [[None], [None]]
            stack.append(("__build__", k, holder, slot, parts))
            stack.append((e[1], neg, parts[0], 0))
            stack.append((e[2], neg, parts[1], 0))
        elif kind in ("X", "WX"):
            k = kind if not neg else ("WX" if kind == "X" else "X")
            parts = [[None]]
            stack.append(("__build__", k, holder, slot, parts))
            stack.append((e[1], neg, parts[0], 0))
        elif kind in ("U", "R"):
            k = kind if not neg else ("R" if kind == "U" else "U")
            parts = [[None], [None]]
            stack.append(("__build__", k, holder, slot, parts))
            stack.append((e[1], neg, parts[0], 0))
            stack.append((e[2], neg, parts[1], 0))
        else:
            raise LogicError(f"unknown LTL node {kind!r}")
    return out[0]


def _built(kind: str, vals: list[tuple], infinite: bool) -> tuple:
    """The NNF node ``kind`` over its finished operands, simplified."""
    if kind == "and":
        return _and(vals[0], vals[1])
    if kind == "or":
        return _or(vals[0], vals[1])
    if kind in ("X", "WX"):
        return _next(kind, vals[0], infinite)
    return _binary(kind, vals[0], vals[1], infinite)


@dataclass
class Buchi:
    """A generalised Büchi automaton with labels on states.

    ``labels[q]`` lists ``(atom, positive)`` literals the current position must
    satisfy in state q; ``succ[q]`` the successor states; ``initial`` the states a
    run may start in; ``acceptance`` the sets a run must visit infinitely often
    (none: every infinite run accepts). ``may_end[q]``: q has no strong-next
    obligation, so a finite path may end in q (finite-path semantics only).
    """

    labels: list[list[tuple]]
    succ: list[list[int]]
    initial: list[int]
    acceptance: list[set[int]]
    may_end: list[bool] = field(default_factory=list)

    @property
    def n(self) -> int:
        return len(self.labels)


def translate(formula: tuple, max_nodes: int = 5000) -> Buchi:
    """GPVW tableau of an NNF formula (iterative).

    ``X`` and ``WX`` both put their operand into the next obligations; the
    difference matters only where a path may end: a state whose strong-next
    obligations are empty may end the path (``may_end``).
    """
    INIT = -1
    nodes_in: list[set[int]] = []
    nodes_old: list[frozenset] = []
    nodes_next: list[frozenset] = []
    nodes_strong: list[bool] = []
    index: dict[tuple, int] = {}
    # work item: (incoming, new(list), old(set), next(set), strong(bool))
    stack: list = [({INIT}, [formula], set(), set(), False)]
    while stack:
        incoming, new, old, nxt, strong = stack.pop()
        if not new:
            key = (frozenset(old), frozenset(nxt), strong)
            j = index.get(key)
            if j is not None:
                nodes_in[j] |= incoming
                continue
            j = len(nodes_in)
            if j >= max_nodes:
                raise LogicError(f"the LTL formula's automaton exceeds {max_nodes} states")
            index[key] = j
            nodes_in.append(set(incoming))
            nodes_old.append(key[0])
            nodes_next.append(key[1])
            nodes_strong.append(strong)
            stack.append(({j}, list(key[1]), set(), set(), False))
            continue
        eta = new.pop()
        if eta in old:
            stack.append((incoming, new, old, nxt, strong))
            continue
        stack.extend((incoming, new + add, old | {eta}, nxt | add_next, now_strong)
                     for add, add_next, now_strong in _expansions(eta, old, strong))
    return _automaton(nodes_in, nodes_old, nodes_strong, INIT)


def _expansions(eta: tuple, old: set, strong: bool) -> list[tuple[list[tuple], set[tuple], bool]]:
    """The tableau branches of the obligation ``eta``: (new now, new next, strong next) each.

    None of them for a contradiction (false, or a literal whose negation is held already).
    """
    kind = eta[0]
    if kind == "F" or (kind == "lit" and ("lit", eta[1], not eta[2]) in old):
        return []
    if kind in ("T", "lit"):
        return [([], set(), strong)]
    if kind == "and":
        return [([eta[1], eta[2]], set(), strong)]
    if kind in ("X", "WX"):  # only a strong X keeps a path from ending here
        return [([], {eta[1]}, strong or kind == "X")]
    if kind == "or":
        return [([eta[1]], set(), strong), ([eta[2]], set(), strong)]
    if kind == "U":  # a U b = b or (a and X(a U b))
        return [([eta[1]], {eta}, True), ([eta[2]], set(), strong)]
    if kind == "R":  # a R b = b and (a or WX(a R b))
        return [([eta[2]], {eta}, strong), ([eta[1], eta[2]], set(), strong)]
    raise LogicError(f"unknown NNF node {kind!r}")


def _automaton(nodes_in: list[set[int]], nodes_old: list[frozenset], nodes_strong: list[bool], init: int) -> Buchi:
    """The generalised Büchi automaton of the finished tableau nodes (one acceptance set per until)."""
    n = len(nodes_in)
    succ: list[list[int]] = [[] for _ in range(n)]
    initial = []
    for j in range(n):
        for i in nodes_in[j]:
            if i == init:
                initial.append(j)
            else:
                succ[i].append(j)
    untils = sorted({e for old in nodes_old for e in old if e[0] == "U"}, key=repr)
    acceptance = [
        {j for j in range(n) if u[2] in nodes_old[j] or u not in nodes_old[j]} for u in untils
    ]
    labels = [[(e[1], e[2]) for e in old if e[0] == "lit"] for old in nodes_old]
    may_end = [not nodes_strong[j] for j in range(n)]
    return Buchi(labels, succ, sorted(initial), acceptance, may_end)


@dataclass
class Lasso:
    """A path of the reachability graph as states and edges.

    ``prefix_states`` leads from the start to ``cycle_states[0]`` (included as the
    last prefix state); ``cycle_states`` returns to its first state. Transitions
    are indices into ``net.transition_ids``; ``-1`` marks a stutter step of a
    dead state, and an empty cycle with ``ends=True`` a finite path ending in a
    dead state ("maximal" semantics).
    """

    prefix_states: list[int]
    prefix_transitions: list[int]
    cycle_states: list[int]
    cycle_transitions: list[int]
    ends: bool = False


def reduce(buchi: Buchi) -> Buchi:
    """A smaller automaton with the same language.

    Drops states from which no accepting run continues (no path to a fair cycle
    of the automaton, nor to a state where a finite path may end), then merges
    bisimilar states (same label, acceptance sets and end condition, successors
    in the same classes) by partition refinement.
    """
    n = buchi.n
    if n == 0:
        return buchi
    alive = _alive_states(buchi)
    keep = [i for i in range(n) if alive[i]]
    if not keep:
        return Buchi([], [], [], [set() for _ in buchi.acceptance], [])
    return _merged_bisimilar(buchi, alive, keep)


def _alive_states(buchi: Buchi) -> np.ndarray:
    """Bool mask of the states from which an accepting run can continue (fair cycle or end)."""
    n = buchi.n
    rows = [i for i in range(n) for _ in buchi.succ[i]]
    cols = [j for i in range(n) for j in buchi.succ[i]]
    m = csr_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(n, n))
    n_comp, comp = connected_components(m, directed=True, connection="strong")
    nontrivial = np.bincount(comp, minlength=n_comp) > 1
    for i, j in zip(rows, cols, strict=True):
        if i == j:
            nontrivial[comp[i]] = True
    fair = nontrivial.copy()
    for acc in buchi.acceptance:
        hit = np.zeros(n_comp, dtype=bool)
        hit[comp[sorted(acc)]] = True
        fair &= hit
    good = fair[comp] | np.array(buchi.may_end, dtype=bool)
    # backward closure: states that reach a good state
    rev = m.T.tocsr()
    alive = good.copy()
    frontier: list[int] = np.flatnonzero(good).tolist()
    while frontier:
        nxt: list[int] = []
        for j in frontier:
            for pred in rev.indices[rev.indptr[j]: rev.indptr[j + 1]].tolist():
                if not alive[pred]:
                    alive[pred] = True
                    nxt.append(pred)
        frontier = nxt
    return alive


def _merged_bisimilar(buchi: Buchi, alive: np.ndarray, keep: list[int]) -> Buchi:
    """The automaton on the ``keep`` states with bisimilar states merged (partition refinement)."""
    n = buchi.n
    acc_sig = [tuple(i in acc for acc in buchi.acceptance) for i in range(n)]
    key0 = {i: (frozenset(buchi.labels[i]), acc_sig[i], buchi.may_end[i]) for i in keep}
    classes = _number(key0)
    while True:
        key = {i: (classes[i], frozenset(classes[j] for j in buchi.succ[i] if alive[j])) for i in keep}
        refined = _number(key)
        if len(set(refined.values())) == len(set(classes.values())):
            break
        classes = refined
    k = len(set(classes.values()))
    labels: list[list[tuple]] = [[] for _ in range(k)]
    succ: list[set[int]] = [set() for _ in range(k)]
    may_end = [False] * k
    acceptance: list[set[int]] = [set() for _ in buchi.acceptance]
    for i in keep:
        c = classes[i]
        labels[c] = list(buchi.labels[i])
        may_end[c] = buchi.may_end[i]
        succ[c].update(classes[j] for j in buchi.succ[i] if alive[j])
        for a, inside in enumerate(acc_sig[i]):
            if inside:
                acceptance[a].add(c)
    initial = sorted({classes[i] for i in buchi.initial if alive[i]})
    return Buchi(labels, [sorted(x) for x in succ], initial, acceptance, may_end)


def _number(keys: dict) -> dict[int, int]:
    ids: dict = {}
    return {i: ids.setdefault(k, len(ids)) for i, k in keys.items()}


class Product:
    """The reachable part of the product of a graph and a Büchi automaton.

    Built forward, a breadth-first level at a time, from the product nodes
    ``(s, q0)`` of the start states ``s`` (q0 initial, its label true in s).
    Nodes get compact ids; ``node_state``/``node_q`` map them back.

    Parameters
    ----------
    view : GraphView
    buchi : Buchi
    atoms : dict
        ``{atom: bool vector over states}`` for every atom in the labels.
    starts : ndarray of int, optional
        Graph states to start from; all states when None (for state sets).
    max_nodes : int
        Limit on product nodes (LogicError beyond).
    early_stop : bool
        Stop building as soon as the part built holds an accepting lasso (checked
        each time the node count doubles); ``partial`` then tells so. Only
        :meth:`lasso` is meaningful on such a product, not :meth:`exists_states`.
    """

    # One long constructor on purpose: the product's forward BFS, one level per pass over
    # shared numpy arrays, as in the state-space explorer (split up, the arrays are copied).
    def __init__(self, view: GraphView, buchi: Buchi, atoms: dict,  # noqa: C901
                 starts: np.ndarray | None = None, max_nodes: int = 50_000_000,
                 early_stop: bool = False) -> None:
        self.view = view
        self.buchi = buchi
        n, nq = view.n, buchi.n
        self.nq = nq
        finite = not view.ltl_stutter
        label_sat = np.ones((max(nq, 1), n), dtype=bool)
        for q, lits in enumerate(buchi.labels):
            for atom, positive in lits:
                arr = atoms[atom]
                label_sat[q] &= arr if positive else ~arr
        self.label_sat = label_sat
        if starts is None:
            starts = np.arange(n, dtype=np.int64)
        starts = np.asarray(starts, dtype=np.int64)
        # forward construction over global ids s * nq + q, compacted at the end
        seen = np.zeros(n * nq if nq else 0, dtype=bool)
        init_nodes = []
        for q in buchi.initial:
            ok = starts[label_sat[q][starts]]
            init_nodes.append(ok * nq + q)
        frontier = np.unique(np.concatenate(init_nodes)) if init_nodes else np.empty(0, np.int64)
        if frontier.size:
            seen[frontier] = True
        self.init_global = frontier.copy()
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        # product node ids fit in 32 bits in all but huge products: halves the memory
        idtype = np.int32 if n * nq + 1 < 2**31 else np.int64
        count = int(frontier.size)
        next_check = 4096
        self.partial = False
        # the forward search tree: parent[node] - 1 = the node it was first reached from
        # (zeros are allocated lazily: only the pages of nodes reached are touched)
        parent = np.zeros(seen.size, dtype=idtype)
        self._parent = parent
        # with early_stop only lassos are wanted: edges between different SCCs of the
        # graph lie on no cycle, so they are not stored (the tree gives the prefix)
        scc = view.scc() if early_stop else None
        self.stores_all_edges = scc is None
        # dedupe of new nodes in linear time (np.empty: only the pages of nodes met are touched)
        stamp = np.empty(seen.size, dtype=np.int64)
        while frontier.size:
            fq = frontier % nq
            # a stable sort of small integers is a radix sort in numpy: linear
            order = np.argsort(fq.astype(np.int16) if nq < 2**15 else fq, kind="stable")
            fq_sorted = fq[order]
            fs_sorted = frontier[order] // nq
            bounds = np.flatnonzero(np.diff(fq_sorted)) + 1
            new_parts: list[np.ndarray] = []
            for group in np.split(np.arange(fq_sorted.size), bounds):
                if group.size == 0:
                    continue
                q = int(fq_sorted[group[0]])
                if not buchi.succ[q]:
                    continue
                states = fs_sorted[group]
                eids = row_positions(view.indptr, states)
                src = view.edge_source[eids].astype(np.int64)
                tgt = view.edge_target[eids].astype(np.int64)
                if view.ltl_stutter:
                    d = states[view.dead[states]]
                    if d.size:
                        src = np.concatenate([src, d])
                        tgt = np.concatenate([tgt, d])
                if src.size == 0:
                    continue
                for q2 in buchi.succ[q]:
                    ok = label_sat[q2][tgt]
                    if not ok.any():
                        continue
                    a = src[ok] * nq + q
                    b = tgt[ok] * nq + q2
                    if scc is None:
                        rows.append(a.astype(idtype, copy=False))
                        cols.append(b.astype(idtype, copy=False))
                    else:  # a cycle of the product stays inside one SCC of the graph
                        inner = scc[src[ok]] == scc[tgt[ok]]
                        if inner.any():
                            rows.append(a[inner].astype(idtype, copy=False))
                            cols.append(b[inner].astype(idtype, copy=False))
                    new = ~seen[b]
                    if new.any():
                        met, via = b[new], a[new]
                        first = _one_each(met, stamp)
                        fresh = met[first]
                        seen[fresh] = True
                        parent[fresh] = via[first] + 1
                        new_parts.append(fresh)
                        count += int(fresh.size)
            if count > max_nodes:
                raise LogicError(f"the LTL product exceeds {max_nodes} nodes")
            frontier = np.concatenate(new_parts) if new_parts else np.empty(0, np.int64)
            if early_stop and frontier.size and count >= next_check:
                # every edge built so far is real: an accepting lasso in the partial
                # product is a genuine one, so stop exploring as soon as one exists
                self._analyse(seen, rows, cols, finite)
                if self.accepting.any():
                    self.partial = True
                    return
                next_check = 2 * count
        self._analyse(seen, rows, cols, finite)

    def _analyse(self, seen: np.ndarray, rows: list, cols: list, finite: bool) -> None:
        """Compact the nodes built so far and find the fair components."""
        view, buchi, nq = self.view, self.buchi, self.nq
        nodes = np.flatnonzero(seen)
        self.nodes_global = nodes
        size = nodes.size + 1  # the last node is a virtual source
        self.size = size
        self.node_state = nodes // nq if nq else nodes
        self.node_q = nodes % nq if nq else nodes
        idtype = np.int32 if seen.size + 1 < 2**31 else np.int64
        remap = np.zeros(seen.size, dtype=idtype)  # read at built nodes only; lazily allocated
        remap[nodes] = np.arange(nodes.size, dtype=idtype)
        if rows:
            r = remap[np.concatenate(rows)]
            c = remap[np.concatenate(cols)]
        else:
            r = np.empty(0, dtype=np.int64)
            c = np.empty(0, dtype=np.int64)
        self.edges = csr_matrix((np.ones(r.size, dtype=np.int8), (r, c)), shape=(size, size))
        self.init_nodes: np.ndarray = remap[self.init_global]
        # fair nodes: in a non-trivial SCC meeting every acceptance set
        n_comp, comp = connected_components(self.edges, directed=True, connection="strong")
        self.comp = comp
        nontrivial = np.bincount(comp, minlength=n_comp) > 1
        nontrivial[comp[r[r == c]]] = True
        fair_comp = nontrivial
        self.in_acc = []
        for acc in buchi.acceptance:
            in_acc = np.zeros(size, dtype=bool)
            in_acc[:-1] = np.isin(self.node_q, np.fromiter(acc, dtype=np.int64, count=len(acc)))
            self.in_acc.append(in_acc)
            hit = np.zeros(n_comp, dtype=bool)
            hit[comp[in_acc]] = True
            fair_comp = fair_comp & hit
        fair = fair_comp[comp]
        fair[size - 1] = False
        ends = np.zeros(size, dtype=bool)
        if finite:
            may_end = np.array(buchi.may_end, dtype=bool)
            ends[:-1] = view.dead[self.node_state] & may_end[self.node_q]
        self.fair_cycle = fair
        self.ends = ends
        self.accepting = fair | ends

    def exists_states(self) -> np.ndarray:
        """Bool over graph states: some path from the state is accepted (``E`` of the formula)."""
        if not self.stores_all_edges:  # pragma: no cover - guarded by the checker
            raise LogicError("exists_states needs a product built without early_stop")
        out = np.zeros(self.view.n, dtype=bool)
        if not self.accepting.any():
            return out
        rev = self.edges.T.tocsr()
        t = np.flatnonzero(self.accepting)
        extra = csr_matrix(
            (np.ones(t.size, dtype=np.int8), (np.full(t.size, self.size - 1), t)),
            shape=(self.size, self.size),
        )
        order = breadth_first_order(rev + extra, self.size - 1, directed=True,
                                    return_predecessors=False)
        good = np.zeros(self.size, dtype=bool)
        good[order] = True
        good[self.size - 1] = False
        inits = self.init_nodes
        out[self.node_state[inits[good[inits]]]] = True
        return out

    def lasso(self, start: int = 0) -> Lasso | None:
        """An accepted path from graph state ``start``, or None."""
        inits = self.init_nodes[self.node_state[self.init_nodes] == start]
        if inits.size == 0:
            return None
        hits = np.flatnonzero(self.accepting[:-1])
        if hits.size == 0:
            return None
        # every node built was reached from the start: follow the search tree back,
        # from the accepting node nearest to it (nodes are numbered by global id, so
        # take the one whose tree path is shortest among a few candidates)
        best: list[int] | None = None
        for cand in hits[:64].tolist():
            path = self._tree_path(int(cand))
            if path is not None and (best is None or len(path) < len(best)):
                best = path
        if best is None:  # pragma: no cover - every built node has a tree path
            return None
        prefix = best
        entry = prefix[-1]
        pstates = [int(self.node_state[p]) for p in prefix]
        if not self.fair_cycle[entry]:  # a finite path ending in a dead state
            return Lasso(pstates, self._transitions(pstates), [pstates[-1]], [], ends=True)
        cycle = self._fair_cycle(entry)
        cstates = [int(self.node_state[p]) for p in cycle]
        return Lasso(pstates, self._transitions(pstates), cstates, self._transitions(cstates))

    def _tree_path(self, node: int) -> list[int] | None:
        """Compact node ids from an initial node to ``node`` along the search tree."""
        glob = self.nodes_global
        inits = set(self.init_global.tolist())
        path = [int(glob[node])]
        while path[-1] not in inits:
            p = int(self._parent[path[-1]]) - 1
            if p < 0:
                return None
            path.append(p)
        path.reverse()
        return [int(x) for x in np.searchsorted(glob, path)]

    def _fair_cycle(self, entry: int) -> list[int]:
        """Product nodes of a cycle through ``entry`` visiting every acceptance set (entry first and last)."""
        members = np.flatnonzero(self.comp == self.comp[entry])
        local = {int(m): i for i, m in enumerate(members)}
        sub = self.edges[members][:, members].tocsr()
        path = [entry]
        cur = local[entry]
        for in_acc_all in self.in_acc:
            in_acc = in_acc_all[members]
            if in_acc[cur]:
                continue
            order, pred = breadth_first_order(sub, cur, directed=True, return_predecessors=True)
            target = int(order[in_acc[order]][0])
            steps = _path_back(pred, target, cur)[1:]
            path.extend(int(members[x]) for x in steps)
            cur = target
        start_local = local[entry]
        best: list[int] | None = None
        row = sub.indices[sub.indptr[cur]: sub.indptr[cur + 1]].tolist()
        if start_local in row:
            best = [start_local]
        else:
            for nxt in row:
                order, pred = breadth_first_order(sub, nxt, directed=True, return_predecessors=True)
                if pred[start_local] >= 0 or nxt == start_local:
                    best = _path_back(pred, start_local, nxt)
                    break
        if best is None:  # pragma: no cover - a non-trivial SCC always closes
            raise LogicError("internal error: fair component without a cycle")
        path.extend(int(members[x]) for x in best)
        return path

    def _transitions(self, states: list[int]) -> list[int]:
        """The transition of an edge between each pair of consecutive graph states (-1: stutter)."""
        g = self.view
        out = []
        trans = g.graph.edge_transition
        for a, b in itertools.pairwise(states):
            lo, hi = int(g.indptr[a]), int(g.indptr[a + 1])
            hit = np.flatnonzero(g.edge_target[lo:hi] == b)
            if hit.size:
                out.append(int(trans[lo + hit[0]]))
            elif a == b and g.dead[a]:
                out.append(-1)
            else:  # pragma: no cover
                raise LogicError(f"internal error: no edge {a} -> {b}")
        return out


def _path_back(pred: np.ndarray, node: int, root: int) -> list[int]:
    """Nodes from ``root`` to ``node`` (both included), following BFS predecessors."""
    path = [node]
    while path[-1] != root:
        p = int(pred[path[-1]])
        if p < 0:
            break
        path.append(p)
    path.reverse()
    return path
