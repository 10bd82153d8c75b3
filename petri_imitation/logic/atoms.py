"""Names and atomic propositions: binding a formula to a net, evaluating it on blocks of markings.

Binding (:func:`bind`) checks every place and transition a formula names and
resolves the task-net vocabulary: a fact such as ``on(green, red)`` becomes the
places whose ``meta["state"]`` is that fact, and ``goal`` becomes the net's goal.
Evaluation (:class:`MarkingEvaluator`) computes a propositional (temporal-free)
formula on a block of markings at once, shape (k, n_places) -> (k,) bool.

Fact format (``meta["state"]`` of a place): a string ``"on(green, red)"`` (spaces
ignored; ``"holding"`` is a fact without arguments), a tuple or list
``("on", "green", "red")``, or a dict ``{"predicate": "on", "args": ["green", "red"]}``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from ..petrinet.net import PetriNet
from .errors import LogicError, UnknownNameError
from .formulas import (
    All,
    And,
    Compare,
    Const,
    Deadlock,
    Exists,
    FactTokens,
    Finally,
    Fireable,
    Formula,
    Globally,
    Goal,
    Iff,
    Implies,
    IntExpr,
    Next,
    Not,
    Or,
    Tokens,
    Until,
    UpperBound,
    format_fact,
)
from .masks import MaskCache

if TYPE_CHECKING:  # the analysis layer is imported by the checker, not by the atoms
    from ..analysis import ReachabilityGraph

__all__ = ["normalize_fact", "place_facts", "bind", "MarkingEvaluator", "PlaceColumns", "goal_formula", "net_goal",
           "task_goal"]

_FACT = re.compile(r"\s*([^\s(),]+)\s*(?:\((.*)\))?\s*\Z", re.DOTALL)


def normalize_fact(value: Any) -> tuple[str, tuple[str, ...]] | None:
    """A fact as ``(predicate, args)``, or None when ``value`` is not a fact.

    Examples
    --------
    >>> normalize_fact("on( green,red )")
    ('on', ('green', 'red'))
    >>> normalize_fact(("on", "green", "red")) == normalize_fact({"predicate": "on", "args": ["green", "red"]})
    True
    >>> normalize_fact("holding")
    ('holding', ())
    """
    if isinstance(value, str):
        match = _FACT.match(value)
        if not match:
            return None
        pred, inner = match.group(1), match.group(2)
        if inner is None:
            return pred, ()
        args = tuple(a.strip() for a in inner.split(",")) if inner.strip() else ()
        if any(not a or "(" in a or ")" in a for a in args):
            return None
        return pred, args
    if isinstance(value, (tuple, list)) and value and all(isinstance(v, (str, int)) for v in value):
        return str(value[0]).strip(), tuple(str(v).strip() for v in value[1:])
    if isinstance(value, Mapping) and "predicate" in value:
        args = value.get("args", ())
        if isinstance(args, (str, int)):
            args = (args,)
        return str(value["predicate"]).strip(), tuple(str(a).strip() for a in args)
    return None


def place_facts(net: PetriNet) -> dict[tuple[str, tuple[str, ...]], list[str]]:
    """``{fact: [place ids]}`` over the places whose ``meta["state"]`` is a fact."""
    out: dict[tuple[str, tuple[str, ...]], list[str]] = {}
    for place in net.places.values():
        if "state" in place.meta:
            fact = normalize_fact(place.meta["state"])
            if fact is not None:
                out.setdefault(fact, []).append(place.id)
    return out


def task_goal(net: PetriNet) -> dict[str, int] | None:
    """The goal of a learned task net as an exact marking ``{place id: tokens}``, every place listed.

    ``meta["task"]["goal"]`` (written by ``save_task_net``) lists the goal places, one
    token each; every other place holds none. None when the net carries no task.
    Raises LogicError when the stored goal is not a non-empty list of the net's place ids.
    """
    task = net.meta.get("task")
    if not isinstance(task, Mapping) or "goal" not in task:
        return None
    places = task["goal"]
    if not isinstance(places, (list, tuple)) or not places:
        raise LogicError(f"net {net.id!r}: meta['task']['goal'] must be a non-empty list of place ids, "
                         f"got {places!r}")
    goal = dict.fromkeys(net.place_ids, 0)
    for pid in places:
        if not isinstance(pid, str) or not net.is_place(pid):
            raise UnknownNameError(str(pid), "place", "in meta['task']['goal']")
        goal[pid] += 1
    return goal


def net_goal(net: PetriNet) -> Mapping[Any, Any] | None:
    """The goal a net names: ``meta["goal"]`` (e.g. set by ``--goal``), else its task's goal, else None."""
    goal = net.meta.get("goal")
    return task_goal(net) if goal is None else goal


def goal_formula(net: PetriNet) -> Formula:
    """The net's goal as a formula.

    ``meta["goal"]``, a ``{place id or fact: tokens}`` dict, holds in a marking
    where every listed place (or the places of every listed fact, together) holds
    exactly its count; places not listed are free. Without it, a learned task's
    goal (:func:`task_goal`: exactly the goal marking). Without either, the
    goal is a dead marking (``deadlock``): the task is done when nothing can fire.
    """
    goal = net_goal(net)
    if goal is None:
        return Deadlock()
    if not isinstance(goal, Mapping) or not goal:
        raise LogicError(f"meta['goal'] must be a non-empty {{place: tokens}} dict, got {goal!r}")
    facts = None
    parts: list[Formula] = []
    for key, count in goal.items():
        if isinstance(key, str) and net.is_place(key):
            places: tuple[str, ...] = (key,)
        else:
            facts = place_facts(net) if facts is None else facts
            fact = normalize_fact(key)
            if fact is None or fact not in facts:
                raise UnknownNameError(str(key), "place or fact", "in meta['goal']")
            places = tuple(facts[fact])
        parts.append(Compare("=", Tokens(places), Tokens((), int(count))))
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def bind(net: PetriNet, formula: Formula) -> Formula:
    """``formula`` with every name checked against ``net`` and facts and ``goal`` resolved.

    Raises
    ------
    UnknownNameError
        Naming the first unknown place, transition or fact.
    """
    facts: dict | None = None
    memo: dict[int, Formula] = {}

    def lookup_fact(pred: str, args: tuple[str, ...]) -> tuple[str, ...] | None:
        nonlocal facts
        if facts is None:
            facts = place_facts(net)
        places = facts.get((pred, args))
        return tuple(places) if places else None

    # post-order over the tree, iterative
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, done = stack.pop()
        if id(node) in memo:
            continue
        if not done:
            stack.append((node, True))
            stack.extend((c, False) for c in node.children())
            continue
        memo[id(node)] = _bind_node(net, node, memo, lookup_fact)
    return memo[id(formula)]


#: Places of a fact ``(predicate, args)``, None when no place has it.
_FactLookup = Callable[[str, tuple[str, ...]], tuple[str, ...] | None]


def _bind_node(net: PetriNet, node: Formula, memo: dict[int, Formula], lookup_fact: _FactLookup) -> Formula:
    """``node`` with its children bound already (in ``memo``), its own names checked or resolved."""
    if isinstance(node, (Tokens, FactTokens)):
        return _bind_tokens(net, node, lookup_fact)
    if isinstance(node, (Fireable, UpperBound)):
        _check_names(net, node)
        return node
    if isinstance(node, Goal):
        return goal_formula(net)
    if isinstance(node, (Const, Deadlock)):
        return node
    return _rebuilt(node, tuple(memo[id(c)] for c in node.children()))


def _bind_tokens(net: PetriNet, node: Tokens | FactTokens, lookup_fact: _FactLookup) -> Tokens:
    """A token sum over places: fact names and facts resolved to the places holding them."""
    if isinstance(node, FactTokens):
        resolved = lookup_fact(node.predicate, node.args)
        if resolved is None:
            text = format_fact(node.predicate, node.args)
            raise UnknownNameError(text, "fact", "no place has this meta['state']")
        return Tokens(resolved)
    places: list[str] = []
    for name in node.places:
        if net.is_place(name):
            places.append(name)
            continue
        found = lookup_fact(name, ())
        if found is None:
            kind = "place" if not place_facts(net) else "place or fact"
            raise UnknownNameError(name, kind, f"the net has no place {name!r}")
        places.extend(found)
    return Tokens(tuple(places), node.constant)


def _check_names(net: PetriNet, node: Fireable | UpperBound) -> None:
    """Every transition of ``is-fireable`` / place of ``bound`` exists in the net."""
    if isinstance(node, Fireable):
        for t in node.transitions:
            if not net.is_transition(t):
                raise UnknownNameError(t, "transition")
        return
    for p in node.places:
        if not net.is_place(p):
            raise UnknownNameError(p, "place")


def _rebuilt(node: Formula, kids: tuple[Formula, ...]) -> Formula:
    """A connective or comparison ``node`` over the bound children ``kids``."""
    if isinstance(node, Compare):
        left, right = kids
        if not (isinstance(left, IntExpr) and isinstance(right, IntExpr)):  # pragma: no cover - binding keeps sums
            raise LogicError("a comparison binds to two token sums")
        return Compare(node.op, left, right)
    if isinstance(node, (And, Or)):
        return type(node)(kids)
    if isinstance(node, (Implies, Iff, Until)):
        return type(node)(kids[0], kids[1])
    if isinstance(node, (All, Exists)):
        return type(node)(kids[0], node.ltl)
    if isinstance(node, (Not, Next, Finally, Globally)):
        return type(node)(kids[0])
    raise LogicError(f"cannot bind formula node {type(node).__name__}")


_OPS = {
    "<": np.less, "<=": np.less_equal, "=": np.equal, "!=": np.not_equal,
    ">=": np.greater_equal, ">": np.greater,
}


class PlaceColumns:
    """Per-place columns of the markings, extracted on demand and cached.

    A wide matrix (e.g. 3.4 M states x 244 places) is read a column at a time
    badly (every row is touched for each column), so the columns a formula needs
    are extracted together, in one pass over blocks of rows. A reachability graph
    that keeps its markings packed (``markings_packed``) is read through its own
    accessors (``place_column``, ``marking_blocks``), never decoded as a whole.

    Columns of 0/1 counts (every place of a safe net) are stored bit-packed, one bit
    a state, and unpacked when read; the columns read last stay unpacked.

    Parameters
    ----------
    source : ndarray, shape (k, n_places), integer; or a ReachabilityGraph
    max_bytes : int
        Budget of the stored columns; the columns used longest ago are dropped past it.
    hot_bytes : int
        Budget of the unpacked copies of 0/1 columns kept for the next reads.
    """

    #: Rows per block of the extraction pass (a block of a wide net stays in cache).
    BLOCK = 1 << 15
    #: A packed graph gives up to this many columns one by one, more in one decoding pass.
    FEW = 8

    def __init__(self, source: np.ndarray | ReachabilityGraph, max_bytes: int = 512 << 20,
                 hot_bytes: int = 128 << 20) -> None:
        self._matrix = source if isinstance(source, np.ndarray) else None
        self._graph = None if isinstance(source, np.ndarray) else source
        self.k = int(source.shape[0]) if isinstance(source, np.ndarray) else int(source.n_states)
        self.max_bytes = max_bytes
        self.hot_bytes = hot_bytes
        self._cache: dict[int, np.ndarray] = {}  # stored columns, bit-packed where 0/1
        self._bits: set[int] = set()  # the places whose stored column is bit-packed
        self._hot: dict[int, np.ndarray] = {}  # unpacked 0/1 columns, most recently read last

    @property
    def nbytes(self) -> int:
        """Bytes held by the stored columns and the unpacked copies."""
        return sum(c.nbytes for c in self._cache.values()) + sum(c.nbytes for c in self._hot.values())

    def _dense(self) -> np.ndarray | None:
        """The marking matrix, unless the graph holds its markings packed (then None)."""
        if self._matrix is None and self._graph is not None and not getattr(self._graph, "markings_packed", False):
            self._matrix = self._graph.markings
        return self._matrix

    def fetch(self, places: Iterable[int]) -> None:
        """Extract the missing columns of ``places`` in one pass (they are then cached)."""
        missing = sorted({int(p) for p in places} - self._cache.keys())
        if not missing:
            return
        m = self._dense()
        block: np.ndarray | list[np.ndarray]
        if m is not None:
            block = self._from_matrix(m, missing)
        elif len(missing) <= self.FEW:
            graph: Any = self._graph
            block = [_narrowed(graph.place_column(p)) for p in missing]
        else:
            block = self._from_blocks(missing)
        for row, p in zip(block, missing, strict=True):
            self._store(p, row)
        self._trim()

    def _store(self, p: int, col: np.ndarray) -> None:
        if col.size and col.dtype.itemsize == 1 and int(col.min()) >= 0 and int(col.max()) <= 1:
            self._cache[p] = np.packbits(col.view(np.uint8))
            self._bits.add(p)
        else:
            self._cache[p] = np.ascontiguousarray(col)
            self._bits.discard(p)

    def _from_matrix(self, m: np.ndarray, missing: list[int]) -> np.ndarray:
        if self.k <= self.BLOCK or len(missing) == 1:
            return np.ascontiguousarray(m[:, missing].T)
        out = np.empty((len(missing), self.k), dtype=m.dtype)
        for lo in range(0, self.k, self.BLOCK):
            out[:, lo:lo + self.BLOCK] = m[lo:lo + self.BLOCK][:, missing].T
        return out

    def _from_blocks(self, missing: list[int]) -> np.ndarray:
        """Columns of a packed graph: each block of markings decoded once, the columns taken from it."""
        graph: Any = self._graph
        out: np.ndarray | None = None
        for lo, rows in graph.marking_blocks(self.BLOCK):
            if out is None:
                out = np.empty((len(missing), self.k), dtype=rows.dtype)
            out[:, lo:lo + rows.shape[0]] = rows[:, missing].T
        return out if out is not None else np.empty((len(missing), 0), dtype=np.int8)

    def column(self, p: int) -> np.ndarray:
        """The tokens of place index ``p`` in every marking, shape (k,), a signed integer dtype."""
        hot = self._hot.pop(p, None)
        stored = self._cache.pop(p, None)
        if stored is None:
            self.fetch([p])
            stored = self._cache.pop(p)
        self._cache[p] = stored  # most recently used last
        if p not in self._bits:
            return stored
        if hot is None:
            hot = np.unpackbits(stored, count=self.k).view(np.int8)
        self._hot[p] = hot
        size = sum(c.nbytes for c in self._hot.values())
        while size > self.hot_bytes and len(self._hot) > 1:
            size -= self._hot.pop(next(iter(self._hot))).nbytes
        return hot

    def _trim(self) -> None:
        size = sum(c.nbytes for c in self._cache.values())
        while size > self.max_bytes and len(self._cache) > 1:
            oldest = next(iter(self._cache))
            size -= self._cache.pop(oldest).nbytes
            self._hot.pop(oldest, None)
            self._bits.discard(oldest)


def _narrowed(values: np.ndarray) -> np.ndarray:
    """``values`` in the smallest of int8/int16/int32/int64 that holds them."""
    if values.size == 0:
        return values.astype(np.int8)
    low, high = int(values.min()), int(values.max())
    for dtype in (np.int8, np.int16, np.int32):
        info = np.iinfo(dtype)
        if info.min <= low and high <= info.max:
            return values.astype(dtype)
    return values.astype(np.int64)


class MarkingEvaluator:
    """Evaluates bound propositional formulas on a block of markings, with caches.

    Atoms are computed on whole place columns (:class:`PlaceColumns`); the
    enabling column of a transition is computed once, from its preset only.

    Parameters
    ----------
    net : PetriNet
    markings : ndarray, shape (k, n_places), integer; or a ReachabilityGraph of ``net``
        (read column by column, see :class:`PlaceColumns`)
    """

    def __init__(self, net: PetriNet, markings: np.ndarray | ReachabilityGraph) -> None:
        self.net = net
        self.columns = PlaceColumns(markings)
        self.k = self.columns.k
        self._enabled = MaskCache()  # by transition index
        self._cache = MaskCache()  # by formula
        self._dead: np.ndarray | None = None
        self._presets: list[np.ndarray] | None = None

    def _preset(self, t: int) -> np.ndarray:
        """Place indices of transition ``t``'s inputs and of its capacity-bounded outputs."""
        if self._presets is None:
            inputs = np.asarray(self.net.input_matrix)
            caps = self.net.finite_capacities
            change = np.asarray(self.net.incidence_matrix)
            presets = []
            for row in range(self.net.n_transitions):
                used = set(np.flatnonzero(inputs[row]).tolist())
                if caps is not None:
                    used |= {i for i in np.flatnonzero(change[row] > 0).tolist() if caps[i] is not None}
                presets.append(np.array(sorted(used), dtype=np.int64))
            self._presets = presets
        return self._presets[t]

    def enabled(self, t: int) -> np.ndarray:
        """Bool mask, shape (k,): transition index ``t`` enabled (inputs and strict capacities)."""
        mask = self._enabled.get(t)
        if mask is None:
            self.columns.fetch(self._preset(t).tolist())
            inputs = self.net.input_matrix[t]
            mask = np.ones(self.k, dtype=bool)
            for i in np.flatnonzero(inputs).tolist():
                mask &= self.columns.column(i) >= inputs[i]
            caps = self.net.finite_capacities
            if caps is not None:
                change = self.net.incidence_matrix[t]
                for i in np.flatnonzero(change > 0).tolist():
                    if caps[i] is not None:
                        mask &= self.columns.column(i) + change[i] <= caps[i]
            self._enabled[t] = mask
        return mask

    def dead(self) -> np.ndarray:
        """Bool mask, shape (k,): no transition enabled."""
        if self._dead is None:
            self.columns.fetch(p for t in range(self.net.n_transitions) for p in self._preset(t).tolist())
            live = np.zeros(self.k, dtype=bool)
            for t in range(self.net.n_transitions):
                live |= self.enabled(t)
            self._dead = ~live
        return self._dead

    def tokens(self, expr: IntExpr) -> np.ndarray:
        """Integer vector, shape (k,): the expression's value in each marking (int32 or int64)."""
        if not isinstance(expr, Tokens):
            raise LogicError(f"{expr} names a fact: bind the formula to the net first (bind)")
        cols = self._columns([self.net.place_index(p) for p in expr.places])
        return _sum(cols, self.k, expr.constant, widen=True)

    def _columns(self, idx: list[int]) -> list[np.ndarray]:
        self.columns.fetch(idx)
        return [self.columns.column(i) for i in idx]

    def _compare(self, f: Compare) -> np.ndarray:
        """``left op right`` with the constants moved right: a column sum against a number when possible."""
        left, right = f.left, f.right
        if not (isinstance(left, Tokens) and isinstance(right, Tokens)):
            raise LogicError(f"{f} names a fact: bind the formula to the net first (bind)")
        bound = right.constant - left.constant
        lhs = self._columns([self.net.place_index(p) for p in left.places])
        rhs = self._columns([self.net.place_index(p) for p in right.places])
        op = _OPS[f.op]
        if not lhs and not rhs:
            return np.full(self.k, bool(op(0, bound)), dtype=bool)
        if not rhs:
            return op(_sum(lhs, self.k), bound)
        if not lhs:
            return op(-bound, _sum(rhs, self.k))
        dtype = _wide_dtype(lhs + rhs, bound)
        return op(_sum(lhs, self.k).astype(dtype) - _sum(rhs, self.k).astype(dtype), bound)

    def places_of(self, formula: Formula) -> set[int]:
        """Place indices whose columns ``formula``'s atoms read."""
        out: set[int] = set()
        stack = [formula]
        while stack:
            node = stack.pop()
            if isinstance(node, Tokens):
                out.update(self.net.place_index(p) for p in node.places)
            elif isinstance(node, Fireable):
                for name in node.transitions:
                    out.update(self._preset(self.net.transition_index(name)).tolist())
            elif isinstance(node, Deadlock):
                for index in range(self.net.n_transitions):
                    out.update(self._preset(index).tolist())
            stack.extend(node.children())
        return out

    def prefetch(self, formula: Formula) -> None:
        """Extract in one pass every column ``formula``'s atoms need."""
        self.columns.fetch(self.places_of(formula))

    def __call__(self, formula: Formula) -> np.ndarray:
        """Bool mask, shape (k,), of a bound propositional formula."""
        cached = self._cache.get(formula)
        if cached is not None:
            return cached
        if self.k > PlaceColumns.BLOCK:
            self.prefetch(formula)
        result = self._eval(formula)
        self._cache[formula] = result
        return result

    def _eval(self, f: Formula) -> np.ndarray:
        if isinstance(f, Const):
            return np.full(self.k, f.value, dtype=bool)
        if isinstance(f, Compare):
            return self._compare(f)
        if isinstance(f, Fireable):
            mask = np.zeros(self.k, dtype=bool)
            for t in dict.fromkeys(f.transitions):
                mask = mask | self.enabled(self.net.transition_index(t))
            return mask
        if isinstance(f, Deadlock):
            return self.dead()
        return self._eval_connective(f)

    def _eval_connective(self, f: Formula) -> np.ndarray:
        if isinstance(f, Not):
            return ~self(f.operand)
        if isinstance(f, And):
            out = self(f.operands[0])
            for g in f.operands[1:]:
                out = out & self(g)
            return out
        if isinstance(f, Or):
            out = self(f.operands[0])
            for g in f.operands[1:]:
                out = out | self(g)
            return out
        if isinstance(f, Implies):
            return ~self(f.left) | self(f.right)
        if isinstance(f, Iff):
            return self(f.left) == self(f.right)
        raise LogicError(f"{f} is not a propositional formula")


def _wide_dtype(cols: list[np.ndarray], constant: int) -> type[np.signedinteger]:
    """int32 when the sum of ``cols`` plus ``constant`` cannot overflow it (by their dtypes), else int64."""
    top = sum(int(np.iinfo(c.dtype).max) for c in cols)
    return np.int32 if top + abs(constant) < 2**31 else np.int64


def _sum(cols: list[np.ndarray], k: int, constant: int = 0, widen: bool = False) -> np.ndarray:
    """Sum of the columns plus ``constant``, shape (k,); one column alone is returned as is unless ``widen``."""
    if not cols:
        return np.full(k, constant, dtype=np.int64)
    if len(cols) == 1 and not constant and not widen:
        return cols[0]
    values = cols[0].astype(_wide_dtype(cols, constant))
    for c in cols[1:]:
        values += c
    if constant:
        values += constant
    return values


def is_propositional(formula: Formula) -> bool:
    """True when ``formula`` has no path quantifier or temporal operator."""
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, (All, Exists, Next, Finally, Globally, Until, UpperBound)):
            return False
        stack.extend(node.children())
    return True
