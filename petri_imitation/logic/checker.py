"""The public property checker: ``check(net, formula)`` with witnesses and completeness.

A formula (a :class:`~.formulas.Formula` or a query string) is bound to the net,
then answered in the initial marking:

- a pure reachability formula (``EF f`` / ``AG f`` with f propositional) is
  decided on the fly: exploration stops at the first f-state (``not f`` for AG),
  whose shortest firing sequence is the witness or counterexample;
- an upper bound (``bound(p, ...)``) is the maximum over the reachable markings,
  with a marking that attains it;
- other state formulas are labelled over the full reachability graph: CTL by
  fixpoints (:mod:`.ctl`), ``A``/``E`` over longer path formulas by Büchi automata
  (:mod:`.ltl`); state subformulas inside an LTL formula are labelled first and
  become its atoms, so CTL* formulas such as ``EF A G F p`` work too.

A graph cut short by ``max_states`` or ``max_seconds`` gives ``verdict=None`` and
``complete=False``, except where an on-the-fly search found its state.
"""

from __future__ import annotations

import inspect
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis import ReachabilityGraph, reachability_graph
from ..analysis.engines import QueryEngine
from ..petrinet.net import PetriNet
from . import ctl
from .atoms import MarkingEvaluator, bind, is_propositional
from .errors import LogicError
from .formulas import (
    All,
    And,
    Compare,
    Const,
    Exists,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Tokens,
    Until,
    UpperBound,
    _ctl_shaped,
    is_state_formula,
)
from .ltl import Lasso, Product, nnf, reduce, translate
from .masks import MaskCache
from .parser import parse

if TYPE_CHECKING:
    from .symbolic import SymbolicLabels

__all__ = ["check", "check_all", "Checker", "CheckResult", "Witness"]


@dataclass
class Witness:
    """Evidence for an answer, replayable on the net.

    Attributes
    ----------
    kind : str
        ``"path"`` (a firing sequence from the initial marking), ``"lasso"`` (a
        prefix then a cycle repeated forever; an empty cycle with ``ends`` true is
        a finite maximal path, or a dead state repeated when stuttering),
        ``"marking"`` (one marking, e.g. attaining an upper bound), ``"state"``
        (the initial marking itself decides an atomic formula), ``"all"`` (the
        evidence of each operand of a conjunction or disjunction, in ``parts``).
    transitions : list of str
        The firing sequence (the prefix, for a lasso).
    markings : list of list of int
        The markings along it, the initial one first (``len(transitions) + 1``).
    cycle_transitions, cycle_markings : list
        For a lasso: the cycle, from the last prefix marking back to it.
    ends : bool
        A lasso that stops in a dead marking (no cycle fired).
    then : Witness or None
        Evidence for the subformula at the end of the path (e.g. why ``EF goal``
        fails in the marking an ``AG EF goal`` counterexample leads to).
    note : str
        What the evidence shows, in words.
    details : dict
        Extra JSON-ready fields (e.g. ``never_marked`` places of a task check).
    """

    kind: str
    transitions: list[str] = field(default_factory=list)
    markings: list[list[int]] = field(default_factory=list)
    cycle_transitions: list[str] = field(default_factory=list)
    cycle_markings: list[list[int]] = field(default_factory=list)
    ends: bool = False
    then: Witness | None = None
    parts: list[Witness | None] = field(default_factory=list)
    note: str = ""
    details: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (empty fields left out)."""
        out: dict[str, Any] = {"kind": self.kind}
        if self.kind in ("path", "lasso"):
            out["transitions"] = list(self.transitions)
            out["markings"] = [list(m) for m in self.markings]
        elif self.markings:
            out["marking"] = list(self.markings[-1])
        if self.kind == "lasso":
            out["cycle_transitions"] = list(self.cycle_transitions)
            out["cycle_markings"] = [list(m) for m in self.cycle_markings]
            out["ends"] = self.ends
        if self.then is not None:
            out["then"] = self.then.to_dict()
        if self.parts:
            out["parts"] = [p.to_dict() if p is not None else None for p in self.parts]
        if self.note:
            out["note"] = self.note
        if self.details:
            out.update(self.details)
        return out


@dataclass
class CheckResult:
    """The answer to one formula in the initial marking.

    Attributes
    ----------
    formula : Formula
        The formula as given (names unresolved).
    verdict : bool, int or None
        True/False; an int for an upper bound; None when the explored part of the
        state space does not decide it (``complete`` is then False).
    complete : bool
        The answer rests on the whole reachable state space, or on an on-the-fly
        search that found its state.
    witness : Witness or None
        Evidence (see :class:`Witness`); None for a universal answer that holds
        everywhere (``AG f`` true: the proof is the exhaustive search).
    method : str
        ``"on-the-fly"``, ``"ctl"``, ``"ltl"`` (automata involved), ``"bound"`` or ``"state"``.
    n_states : int
        States explored.
    seconds : float
        Wall-clock time of this check, exploration included, in seconds.
    stop_reason : str or None
        Why exploration stopped early, when it did.
    engine : str
        ``"explicit"`` or ``"symbolic"``: the engine that answered.
    engine_reason : str
        Why that engine answered (the choice of ``auto``, or why a query fell back to
        the explicit engine).
    """

    formula: Formula
    verdict: bool | int | None
    complete: bool
    witness: Witness | None = None
    method: str = ""
    n_states: int = 0
    seconds: float = 0.0
    stop_reason: str | None = None
    engine: str = "explicit"
    engine_reason: str = ""

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "formula": str(self.formula),
            "verdict": self.verdict,
            "complete": self.complete,
            "method": self.method,
            "n_states": self.n_states,
            "seconds": round(self.seconds, 6),
            "stop_reason": self.stop_reason,
            "witness": self.witness.to_dict() if self.witness else None,
            "engine": self.engine,
            "engine_reason": self.engine_reason,
        }


def _supports_stop_when() -> bool:
    try:
        return "stop_when" in inspect.signature(reachability_graph).parameters
    except (TypeError, ValueError):  # pragma: no cover
        return False


class Checker:
    """Checks many formulas on one net, exploring its reachability graph at most once.

    Parameters
    ----------
    net : PetriNet
    max_states : int or None
        State limit of the exploration (None: none).
    max_seconds : float or None
        Time limit of the exploration, in seconds.
    deadlock : {"mcc", "stutter", "maximal"}
        How a finite maximal path (ending in a dead marking) is read: ``"mcc"``,
        the contest's rule, ends it in CTL and repeats the dead marking forever in
        LTL; ``"stutter"`` repeats it in both, ``"maximal"`` ends it in both
        (see docs/properties.md).
    on_the_fly : bool
        Decide pure reachability formulas with an on-the-fly search while the full
        graph has not been built.
    graph : ReachabilityGraph, optional
        A graph already explored from the initial marking (with edges).
    engine : {"explicit", "symbolic", "auto"}
        Which engine answers (:func:`~petri_imitation.analysis.engines.query_engine`, chosen
        once, on the first query): ``symbolic`` answers CTL and upper bounds on safe nets
        with decision diagrams (:mod:`.symbolic`); another query, or a net it cannot take,
        falls back to the explicit engine, and each result says which answered and why.
    max_bytes : int or None
        Resident size (bytes) past which the symbolic engine stops (``"max_memory"``).
    """

    def __init__(
        self,
        net: PetriNet,
        *,
        max_states: int | None = 10_000_000,
        max_seconds: float | None = None,
        deadlock: str = "mcc",
        on_the_fly: bool = True,
        graph: ReachabilityGraph | None = None,
        engine: str = "explicit",
        max_bytes: int | None = None,
    ) -> None:
        if deadlock not in ctl.DEADLOCK_SEMANTICS:
            raise LogicError(f"deadlock must be one of {ctl.DEADLOCK_SEMANTICS}, got {deadlock!r}")
        self.net = net
        self.max_states = max_states
        self.max_seconds = max_seconds
        self.deadlock = deadlock
        self.on_the_fly = on_the_fly
        self._graph = graph
        self._view: ctl.GraphView | None = None
        self._eval: MarkingEvaluator | None = None
        self._sat = MaskCache(hot=32)  # labels by state formula, bit-packed
        self._parent: tuple[np.ndarray, np.ndarray] | None = None
        from ..analysis.engines import ENGINES

        if engine not in ENGINES:
            raise LogicError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
        self.engine = engine
        self.max_bytes = max_bytes
        self._choice: QueryEngine | None = None
        self._labels: SymbolicLabels | None = None

    # ------------------------------------------------------------------ graph
    @property
    def graph(self) -> ReachabilityGraph:
        """The reachability graph (explored on first use)."""
        if self._graph is None:
            self._graph = reachability_graph(
                self.net, max_states=self.max_states, max_seconds=self.max_seconds
            )
        return self._graph

    @property
    def view(self) -> ctl.GraphView:
        if self._view is None:
            self._view = ctl.GraphView(self.graph, self.deadlock)
        return self._view

    @property
    def evaluator(self) -> MarkingEvaluator:
        if self._eval is None:
            self._eval = MarkingEvaluator(self.net, self.graph)
        return self._eval

    @property
    def choice(self) -> QueryEngine:
        """The engine chosen for this net's queries (decided on first use; see ``engine``)."""
        if self._choice is None:
            from ..analysis.engines import query_engine

            if self.engine == "explicit" or self._graph is not None:
                self._choice = QueryEngine("explicit", "asked for (--engine explicit)" if self.engine == "explicit"
                                           else "the explicit graph was explored already")
            else:
                self._choice = query_engine(self.net, self.engine, max_states=self.max_states,
                                            max_seconds=self.max_seconds, max_bytes=self.max_bytes)
                if self._choice.graph is not None:
                    self._graph = self._choice.graph
                    self.on_the_fly = False
        return self._choice

    # ------------------------------------------------------------------ public
    def check(self, formula: Formula | str) -> CheckResult:
        """Answer ``formula`` in the initial marking (see :func:`check`)."""
        start = time.perf_counter()
        original = parse(formula) if isinstance(formula, str) else formula
        bound = bind(self.net, original)
        choice = self.choice
        if choice.engine == "symbolic":
            from .symbolic import unsupported

            why = unsupported(bound)
            if why is None:
                result = self._symbolic(original, bound, choice)
                result.seconds = time.perf_counter() - start
                return result
            fallback = f"{why}; the explicit engine answers"
        else:
            fallback = choice.reason
        result = self._explicit(original, bound)
        result.engine_reason = fallback
        result.seconds = time.perf_counter() - start
        return result

    def _explicit(self, original: Formula, bound: Formula) -> CheckResult:
        """``bound`` answered on the explicit engine (:meth:`check` times it)."""
        if isinstance(bound, UpperBound):
            result = self._upper_bound(original, bound)
        elif (
            self._graph is None and self.on_the_fly and _supports_stop_when()
            and _reachability_kind(bound) is not None
        ):
            result = self._on_the_fly(original, bound)
        else:
            if not is_state_formula(bound):
                bound = All(bound, ltl=True)
            result = self._on_graph(original, bound)
        return result

    def _symbolic(self, original: Formula, bound: Formula, choice: QueryEngine) -> CheckResult:
        """``bound`` (CTL or an upper bound) answered on the symbolic state space."""
        from ..analysis.symbolic.saturation import Stopped
        from ..analysis.symbolic.space import _Limits
        from .symbolic import SymbolicLabels

        space = choice.space
        assert space is not None
        states = space.n_states if space.complete else 0
        if not space.complete:
            return CheckResult(original, None, False, None, "symbolic", states, stop_reason=space.stop_reason,
                               engine="symbolic", engine_reason=choice.reason)
        if self._labels is None:
            self._labels = SymbolicLabels(space, self.deadlock)
        labels = self._labels
        labels.poll = _Limits(self.max_seconds, None).exceeded
        try:
            if isinstance(bound, UpperBound):
                best, attained = labels.upper_bound(tuple(bound.places))
                path = labels.path_to(attained)
                witness = None if path is None else self._path_witness(
                    path, f"attains {best} tokens in {', '.join(bound.places)}", kind="marking")
                return CheckResult(original, best, True, witness, "symbolic-bound", states,
                                   engine="symbolic", engine_reason=choice.reason)
            witness = None
            kind = _ef_ag(bound)
            if kind is None:
                verdict = labels.holds_at_start(labels.sat(bound))
            else:  # the start reaches every marking of the set: EF p holds iff one is a p-marking, AG p iff all are
                target = kind[1] if kind[0] == "EF" else Not(kind[1])
                found = labels.sat(target)
                verdict = (found != labels.bdd.false) == (kind[0] == "EF")
                path = labels.path_to(found) if found != labels.bdd.false else None
                if path is not None:  # a path to a p-marking (EF) or a not-p one (AG)
                    witness = self._path_witness(path, f"reaches a marking where {target} holds")
            return CheckResult(original, verdict, True, witness, "symbolic-ctl", states,
                               engine="symbolic", engine_reason=choice.reason)
        except Stopped as stopped:
            return CheckResult(original, None, False, None, "symbolic-ctl", states, stop_reason=stopped.reason,
                               engine="symbolic", engine_reason=choice.reason)

    # ------------------------------------------------------------------ methods
    def _on_the_fly(self, original: Formula, bound: Formula) -> CheckResult:
        shape = _reachability_kind(bound)
        if shape is None:  # pragma: no cover - the caller checked the shape
            raise LogicError(f"{bound} is not of the form EF p or AG p")
        kind, prop = shape
        target = prop if kind == "EF" else Not(prop)
        net = self.net
        if _unreachable_by_state_equation(net, target):  # decided without exploring (unbounded nets too)
            return CheckResult(original, kind == "AG", True, None, "state-equation", 0)

        def stop_when(block: np.ndarray) -> np.ndarray:
            return MarkingEvaluator(net, block)(target)

        g = reachability_graph(
            net, max_states=self.max_states, max_seconds=self.max_seconds,
            stop_when=stop_when, store_edges=False,
        )
        found = getattr(g, "found", None)
        if found is not None:
            path = g.path_to(int(found))
            witness = self._path_witness(path, f"reaches a marking where {target} holds")
            verdict = kind == "EF"
            return CheckResult(original, verdict, True, witness, "on-the-fly", g.n_states,
                               stop_reason="found")
        if not g.complete:
            return CheckResult(original, None, False, None, "on-the-fly", g.n_states,
                               stop_reason=g.stop_reason)
        return CheckResult(original, kind == "AG", True, None, "on-the-fly", g.n_states)

    def _upper_bound(self, original: Formula, bound: UpperBound) -> CheckResult:
        g = self.graph
        values = self.evaluator.tokens(Tokens(tuple(bound.places)))
        best = int(values.argmax())
        witness = self._path_witness(
            self._path_from_start(best), f"attains {int(values[best])} tokens in {', '.join(bound.places)}",
            kind="marking",
        )
        if not g.complete:
            return CheckResult(original, None, False, witness, "bound", g.n_states, stop_reason=g.stop_reason)
        return CheckResult(original, int(values[best]), True, witness, "bound", g.n_states)

    def _on_graph(self, original: Formula, bound: Formula) -> CheckResult:
        g = self.graph
        witness: Witness | None
        method = "ltl" if _needs_automata(bound) else ("state" if is_propositional(bound) else "ctl")
        kind = _reachability_kind(bound)
        if kind is not None:  # EF p / AG p at the start: one scan of p over the reachable states
            self.evaluator.prefetch(bound)  # every column the atoms read, in one pass
            found = self._reachability_on_graph(original, kind[0], kind[1])
            if found is not None:
                return found
        if not g.complete:  # an exhaustive answer is impossible
            return CheckResult(original, None, False, None, method, g.n_states, stop_reason=g.stop_reason)
        self.evaluator.prefetch(bound)
        if isinstance(bound, (All, Exists)) and not _is_ctl(bound):
            # LTL at the top: only the start state matters; build the product from it
            universal = isinstance(bound, All)
            for atom in _maximal_state_subformulas(bound.path):
                self.sat(atom)
            lasso = self._product(bound.path, negate=universal, start=0).lasso(0)
            verdict = (lasso is None) if universal else (lasso is not None)
            witness = None
            if lasso is not None:
                path = Not(bound.path) if universal else bound.path
                witness = self._from_lasso(lasso, f"a run satisfying {path}")
            return CheckResult(original, verdict, True, witness, method, g.n_states)
        sat = self.sat(bound)
        verdict = bool(sat[0])
        witness = self.explain(bound, 0, verdict)
        return CheckResult(original, verdict, True, witness, method, g.n_states)

    def _reachability_on_graph(self, original: Formula, kind: str, prop: Formula) -> CheckResult | None:
        """``EF prop`` or ``AG prop`` in the start state: a scan of the labels over the states explored.

        On a complete graph the answer; on an incomplete one only a state found decides it
        (``"on-the-fly"``), else None.
        """
        g = self.graph
        target = prop if kind == "EF" else Not(prop)
        hits = np.flatnonzero(self.sat(target))
        method, stop = ("ctl", None) if g.complete else ("on-the-fly", g.stop_reason)
        if not hits.size:
            return CheckResult(original, kind == "AG", True, None, method, g.n_states) if g.complete else None
        state = int(hits[0])  # states are numbered by BFS level: the first is nearest the start
        witness = self._path_witness(self._path_from_start(state), f"reaches a marking where {target} holds")
        return CheckResult(original, kind == "EF", True, witness, method, g.n_states, stop_reason=stop)

    # ------------------------------------------------------------------ labelling
    def sat(self, formula: Formula) -> np.ndarray:
        """Bool vector over the graph's states: where the bound state formula holds."""
        cached = self._sat.get(formula)
        if cached is not None:
            return cached
        # iterative post-order over state subformulas
        stack: list[tuple[Formula, bool]] = [(formula, False)]
        while stack:
            node, done = stack.pop()
            if node in self._sat:
                continue
            deps = _state_dependencies(node)
            if not done:
                stack.append((node, True))
                stack.extend((d, False) for d in deps if d not in self._sat)
                continue
            self._sat[node] = self._label(node)
        return self._sat[formula]

    def _label(self, f: Formula) -> np.ndarray:
        if is_propositional(f):
            return self.evaluator(f)
        s = self._sat
        if isinstance(f, Not):
            return ~s[f.operand]
        if isinstance(f, And):
            out = s[f.operands[0]]
            for g in f.operands[1:]:
                out = out & s[g]
            return out
        if isinstance(f, Or):
            out = s[f.operands[0]]
            for g in f.operands[1:]:
                out = out | s[g]
            return out
        if isinstance(f, Implies):
            return ~s[f.left] | s[f.right]
        if isinstance(f, Iff):
            return s[f.left] == s[f.right]
        if isinstance(f, (All, Exists)):
            return self._label_quantified(f)
        raise LogicError(f"cannot label {f}")

    def _label_quantified(self, f: All | Exists) -> np.ndarray:
        """A CTL operator by its fixpoint on the graph; any other path formula by the LTL product."""
        v, s, p = self.view, self._sat, f.path
        if _is_ctl(f):
            if isinstance(p, Until):
                a, b = s[p.left], s[p.right]
                return ctl.eu(v, a, b) if isinstance(f, Exists) else ctl.au(v, a, b)
            if isinstance(p, (Next, Finally, Globally)):
                table = {
                    (Exists, Next): ctl.ex, (All, Next): ctl.ax, (Exists, Finally): ctl.ef,
                    (All, Finally): ctl.af, (Exists, Globally): ctl.eg, (All, Globally): ctl.ag,
                }
                return table[(type(f), type(p))](v, s[p.operand])
        product = self._product(p, negate=isinstance(f, All))
        ex_states = product.exists_states()
        return ~ex_states if isinstance(f, All) else ex_states

    def _product(self, path: Formula, negate: bool, start: int | None = None) -> Product:
        atoms: dict[int, np.ndarray] = {}
        index: dict[Formula, int] = {}
        constants: dict[Formula, bool] = {}
        for atom in _maximal_state_subformulas(path):
            sat = self.sat(atom)
            if sat.all() or not sat.any():  # constant on the reachable states
                constants[atom] = bool(sat.all()) if sat.size else True
        raw = _to_raw(path, index, constants)
        for atom, i in index.items():
            atoms[i] = self.sat(atom)
        buchi = reduce(translate(nnf(raw, negate=negate, infinite=self.view.ltl_stutter)))
        starts = None if start is None else np.array([start], dtype=np.int64)
        return Product(self.view, buchi, atoms, starts=starts, early_stop=start is not None)

    # ------------------------------------------------------------------ witnesses
    def _path_from_start(self, state: int) -> list[str]:
        g = self.graph
        if getattr(g, "parent", None) is not None:
            return g.path_to(state)
        target = np.zeros(self.view.n, dtype=bool)  # pragma: no cover - graphs carry a BFS tree
        target[state] = True  # pragma: no cover
        return self._bfs_path(0, None, target) or []  # pragma: no cover

    def _markings_of(self, sequence: list[str], start: list[int] | None = None) -> list[list[int]]:
        ms = self.net.fire_sequence(start, sequence)
        return [list(m.tokens) for m in ms]

    def _path_witness(self, sequence: list[str], note: str, kind: str = "path",
                      start: list[int] | None = None) -> Witness:
        return Witness(kind, list(sequence), self._markings_of(sequence, start), note=note)

    def _bfs_path(self, start: int, allowed: np.ndarray | None, target: np.ndarray) -> list[str] | None:
        """Shortest firing sequence from ``start`` to a target state through allowed states."""
        v = self.view
        trans = self.graph.edge_transition
        ids = self.net.transition_ids
        n = v.n
        pred = np.full(n, -1, dtype=np.int64)
        pred_t = np.full(n, -1, dtype=np.int64)
        seen = np.zeros(n, dtype=bool)
        seen[start] = True
        frontier = np.array([start], dtype=np.int64)
        hit = None
        while frontier.size:
            at = frontier[target[frontier]]
            if at.size:
                hit = int(at[0])
                break
            if allowed is not None:
                frontier = frontier[allowed[frontier]]
            eids = ctl.row_positions(v.indptr, frontier)
            if eids.size == 0:
                break
            tg = v.edge_target[eids]
            fresh = ~seen[tg]
            tg, eids = tg[fresh], eids[fresh]
            tg, first = np.unique(tg, return_index=True)
            eids = eids[first]
            seen[tg] = True
            pred[tg] = v.edge_source[eids]
            pred_t[tg] = trans[eids]
            frontier = tg
        if hit is None:
            return None
        seq: list[str] = []
        while hit != start:
            seq.append(ids[int(pred_t[hit])])
            hit = int(pred[hit])
        return seq[::-1]

    def _marking(self, state: int) -> list[int]:
        return list(self.graph.marking(state).tokens)

    def explain(self, f: Formula, state: int, truth: bool, depth: int = 0) -> Witness | None:
        """Evidence that bound formula ``f`` has value ``truth`` in ``state`` (paths start there)."""
        if depth > 20:
            return None
        if is_propositional(f):
            return Witness("state", markings=[self._marking(state)],
                           note=f"{f} is {str(truth).lower()} in this marking")
        if isinstance(f, (Not, And, Or, Implies, Iff)):
            return self._explain_boolean(f, state, truth, depth)
        if not isinstance(f, (All, Exists)):
            return None
        existential = isinstance(f, Exists) == truth  # evidence is one path
        if not existential:
            return None  # a universal claim: the proof is the exhaustive labelling
        p = f.path
        # the path formula the evidence path must satisfy
        if not _is_ctl(f):
            return self._lasso_witness(p, state, negate=not truth)
        if isinstance(p, Until):
            return self._explain_until(p, state, truth, depth)
        if isinstance(p, (Next, Finally, Globally)):
            return self._explain_unary(p, state, truth, depth)
        return None  # pragma: no cover - _ctl_shaped admits only these

    def _explain_boolean(self, f: Not | And | Or | Implies | Iff, state: int, truth: bool,
                         depth: int) -> Witness | None:
        """Evidence for a connective: the decisive operand, or every operand."""
        here = self._marking(state)
        s = self.sat
        if isinstance(f, Not):
            return self.explain(f.operand, state, not truth, depth + 1)
        if isinstance(f, (And, Or)):
            decisive = (isinstance(f, And) and not truth) or (isinstance(f, Or) and truth)
            if decisive:
                for g in f.operands:
                    if bool(s(g)[state]) == truth:
                        return self.explain(g, state, truth, depth + 1)
            parts = [self.explain(g, state, truth, depth + 1) for g in f.operands]
            return Witness("all", parts=parts, markings=[here],
                           note=f"every operand is {str(truth).lower()}")
        if isinstance(f, Implies):
            return self.explain(Or((Not(f.left), f.right)), state, truth, depth + 1)
        return Witness("state", markings=[here], note=f"both sides {'agree' if truth else 'differ'}")

    def _explain_until(self, p: Until, state: int, truth: bool, depth: int) -> Witness | None:
        """A path for E[a U b] (truth) or against A[a U b] (not truth)."""
        s = self.sat
        a, b = s(p.left), s(p.right)
        if truth:  # E[a U b]
            seq = self._bfs_path(state, a, b)
            return self._end_witness(state, seq, p.right, True, depth, f"{p.left} holds until {p.right}")
        # A[a U b] false: reach (not a and not b) through not b, or EG not b
        nb = ~b
        seq = self._bfs_path(state, nb, ~a & nb)
        if seq is not None:
            return self._end_witness(state, seq, p.left, False, depth,
                                     f"{p.right} never holds before {p.left} fails")
        return self._eg_witness(state, nb, f"{p.right} never holds")

    def _explain_unary(self, p: Next | Finally | Globally, state: int, truth: bool, depth: int) -> Witness | None:
        """A path for E op f (truth) or for the negation of A op f (not truth)."""
        here = self._marking(state)
        arg = self.sat(p.operand)
        want_a = arg if truth else ~arg
        operand = p.operand
        op: type[Formula] = type(p)
        if not truth:  # a false A-claim: a path of the negation (not G f = F not f, ...)
            dual: dict[type[Formula], type[Formula]] = {Finally: Globally, Globally: Finally, Next: Next}
            op = dual[op]
        if op is Next:
            for t_id, nxt in self.graph.successors(state):
                if want_a[nxt]:
                    w = self._path_witness([t_id], f"one step to a marking where {operand} is "
                                           f"{str(truth).lower()}", start=here)
                    w.then = self.explain(operand, nxt, truth, depth + 1)
                    return w
            return Witness("lasso", [], [here], [], [], ends=True,
                           note="a dead marking: the path stays here" if self.view.ctl_stutter
                           else "a dead marking: the path ends here")
        if op is Finally:
            seq = self._bfs_path(state, None, want_a)
            return self._end_witness(state, seq, operand, truth, depth,
                                     f"reaches a marking where {operand} is {str(truth).lower()}")
        # Globally: a lasso (or finite path) staying in want_a
        return self._eg_witness(state, want_a, f"{operand} stays {str(truth).lower()} forever")

    def _end_witness(self, state: int, seq: list[str] | None, sub: Formula, truth: bool,
                     depth: int, note: str) -> Witness | None:
        if seq is None:  # pragma: no cover - labelling guarantees a path
            return None
        here = self._marking(state)
        w = self._path_witness(seq, note, start=here)
        end = self.graph.index_of(w.markings[-1])
        if end is not None:
            w.then = self.explain(sub, end, truth, depth + 1)
        return w

    def _eg_witness(self, state: int, inside: np.ndarray, note: str) -> Witness | None:
        region = ctl.eg(self.view, inside)
        if not region[state]:  # pragma: no cover
            return None
        # walk inside the EG region until a state repeats or a dead state is hit
        order: dict[int, int] = {state: 0}
        states = [state]
        trans: list[str] = []
        cur = state
        while True:
            if self.view.dead[cur]:
                return self._lasso_from(states, trans, len(states) - 1, note, ends=True)
            step = None
            for t_id, nxt in self.graph.successors(cur):
                if region[nxt]:
                    step = (t_id, nxt)
                    break
            if step is None:  # pragma: no cover
                return None
            trans.append(step[0])
            cur = step[1]
            if cur in order:
                return self._lasso_from(states, trans, order[cur], note)
            order[cur] = len(states)
            states.append(cur)

    def _lasso_from(self, states: list[int], trans: list[str], loop_at: int, note: str,
                    ends: bool = False) -> Witness:
        here = self._marking(states[0])
        prefix = trans[:loop_at]
        cycle = trans[loop_at:]
        ms = self._markings_of(prefix, here)
        cyc = self._markings_of(cycle, ms[-1])
        return Witness("lasso", prefix, ms, cycle, cyc, ends=ends, note=note)

    def _lasso_witness(self, path: Formula, state: int, negate: bool) -> Witness | None:
        product = self._product(path, negate=negate, start=state)
        lasso = product.lasso(state)
        if lasso is None:  # pragma: no cover
            return None
        return self._from_lasso(lasso, f"a run satisfying {Not(path) if negate else path}")

    def _from_lasso(self, lasso: Lasso, note: str) -> Witness:
        ids = self.net.transition_ids
        here = self._marking(lasso.prefix_states[0])
        prefix = [ids[t] for t in lasso.prefix_transitions if t >= 0]
        cycle = [ids[t] for t in lasso.cycle_transitions if t >= 0]
        ms = self._markings_of(prefix, here)
        cyc = self._markings_of(cycle, ms[-1])
        ends = lasso.ends
        if lasso.ends:
            note += "; the path ends in a dead marking"
        elif not cycle:
            note += "; the dead marking at the end repeats forever"
        return Witness("lasso", prefix, ms, cycle, cyc, ends=ends, note=note)


def _is_ctl(q: All | Exists) -> bool:
    """True when ``q`` is a CTL operator: one temporal operator over state formulas, not read as LTL."""
    return not q.ltl and _ctl_shaped(q.path)


def _needs_automata(f: Formula) -> bool:
    stack = [f]
    while stack:
        node = stack.pop()
        if isinstance(node, (All, Exists)) and not _is_ctl(node):
            return True
        stack.extend(node.children())
    return False


_NEGATED = {"<": ">=", "<=": ">", "=": "!=", "!=": "=", ">=": "<", ">": "<="}
_FLIPPED = {"<": ">", "<=": ">=", "=": "=", "!=": "!=", ">=": "<=", ">": "<"}


def _atom(net: PetriNet, f: Formula, negate: bool) -> tuple[int, str, int] | None:
    """``(place index, op, k)`` for a comparison of one place with a number, else None."""
    if not isinstance(f, Compare):
        return None
    left, right, op = f.left, f.right, f.op
    if isinstance(left, Tokens) and not left.places:
        left, right, op = right, left, _FLIPPED[op]
    if not (isinstance(left, Tokens) and isinstance(right, Tokens) and len(left.places) == 1
            and left.constant == 0 and not right.places):
        return None
    try:
        index = net.place_index(left.places[0])
    except Exception:  # noqa: BLE001 - not a place id: no goal from it
        return None
    return index, (_NEGATED[op] if negate else op), int(right.constant)


def _goal_alternatives(net: PetriNet, target: Formula) -> list[list[tuple[int, str, int]]] | None:
    """``target`` as a disjunction of conjunctions of place atoms, when it has that shape."""
    negate = isinstance(target, Not)
    inner = target.operand if isinstance(target, Not) else target
    parts = list(inner.operands) if isinstance(inner, And) else [inner]
    atoms = [_atom(net, f, negate) for f in parts]
    if any(a is None for a in atoms):
        return None
    found = [a for a in atoms if a is not None]
    return [[a] for a in found] if negate else [found]  # not (a and b) is (not a) or (not b)


def _unreachable_by_state_equation(net: PetriNet, target: Formula) -> bool:
    """True when no marking satisfying ``target`` is reachable, proved by the state equation
    (an exact certificate; P-invariants are its special case). False: nothing proved."""
    from ..analysis.goals import Goal
    from ..analysis.state_equation import StateEquationModel

    alternatives = _goal_alternatives(net, target)
    if not alternatives or net.n_transitions == 0:
        return False
    for atoms in alternatives:
        goal = Goal(atoms=tuple(atoms), place_ids=net.place_ids)
        if StateEquationModel(net, goal).solve(net.initial_marking.tokens, integer=False).feasible:
            return False
    return True


def _ef_ag(f: Formula) -> tuple[str, Formula] | None:
    """``("EF", p)`` or ``("AG", p)`` for a CTL ``EF p`` / ``AG p`` with p any state formula."""
    if isinstance(f, Exists) and not f.ltl and isinstance(f.path, Finally) and is_state_formula(f.path.operand):
        return "EF", f.path.operand
    if isinstance(f, All) and not f.ltl and isinstance(f.path, Globally) and is_state_formula(f.path.operand):
        return "AG", f.path.operand
    return None


def _reachability_kind(f: Formula) -> tuple[str, Formula] | None:
    """``("EF", p)`` or ``("AG", p)`` for a pure reachability formula with p propositional."""
    if isinstance(f, Exists) and isinstance(f.path, Finally) and is_propositional(f.path.operand):
        return "EF", f.path.operand
    if isinstance(f, All) and isinstance(f.path, Globally) and is_propositional(f.path.operand):
        return "AG", f.path.operand
    return None


def _state_dependencies(f: Formula) -> list[Formula]:
    """The state subformulas whose labels ``f``'s label is built from."""
    if is_propositional(f):
        return []
    if isinstance(f, Not):
        return [f.operand]
    if isinstance(f, (And, Or)):
        return list(f.operands)
    if isinstance(f, (Implies, Iff)):
        return [f.left, f.right]
    if isinstance(f, (All, Exists)):
        p = f.path
        if _is_ctl(f):
            return list(p.children())
        return _maximal_state_subformulas(p)
    return []


def _maximal_state_subformulas(path: Formula) -> list[Formula]:
    out: list[Formula] = []
    stack = [path]
    while stack:
        node = stack.pop()
        if is_state_formula(node):
            out.append(node)
        else:
            stack.extend(node.children())
    return out


#: A formula of the raw tuple language of :mod:`.ltl`: ("lit", i, True), ("not", r), ("U", r, r), ...
_Raw = tuple[Any, ...]


def _to_raw(path: Formula, index: dict[Formula, int], constants: dict[Formula, bool] | None = None) -> _Raw:
    """The path formula in the raw tuple language of :mod:`.ltl`, atoms numbered in ``index``.

    Atoms in ``constants`` (true or false in every reachable state) become ``T``/``F``.
    """
    constants = constants or {}
    results: dict[int, _Raw] = {}
    stack: list[tuple[Formula, bool]] = [(path, False)]
    while stack:
        node, done = stack.pop()
        if is_state_formula(node):
            if isinstance(node, Const) or node in constants:
                value = node.value if isinstance(node, Const) else constants[node]
                results[id(node)] = ("T",) if value else ("F",)
            else:
                i = index.setdefault(node, len(index))
                results[id(node)] = ("lit", i, True)
            continue
        if not done:
            stack.append((node, True))
            stack.extend((c, False) for c in node.children())
            continue
        results[id(node)] = _raw_node(node, [results[id(c)] for c in node.children()])
    return results[id(path)]


def _raw_node(node: Formula, k: list[_Raw]) -> _Raw:
    """One connective or temporal operator over its raw operands ``k``."""
    if isinstance(node, (And, Or)):
        op = "and" if isinstance(node, And) else "or"
        r = k[0]
        for x in k[1:]:
            r = (op, r, x)
        return r
    if isinstance(node, Implies):
        return ("or", ("not", k[0]), k[1])
    if isinstance(node, Iff):
        return ("or", ("and", k[0], k[1]), ("and", ("not", k[0]), ("not", k[1])))
    unaries: dict[type[Formula], tuple] = {Not: ("not",), Next: ("X",), Finally: ("U", ("T",)),
                                           Globally: ("R", ("F",))}
    unary = unaries.get(type(node))
    if unary is not None:
        return (*unary, k[0])
    if isinstance(node, Until):
        return ("U", k[0], k[1])
    raise LogicError(f"a path quantifier cannot range over {type(node).__name__}")


def check(
    net: PetriNet,
    formula: Formula | str,
    *,
    max_states: int | None = 10_000_000,
    max_seconds: float | None = None,
    deadlock: str = "mcc",
    graph: ReachabilityGraph | None = None,
    engine: str = "explicit",
) -> CheckResult:
    """Check a property of ``net`` in its initial marking.

    Parameters
    ----------
    net : PetriNet
    formula : Formula or str
        A formula object or a query in the readable syntax (:func:`~.parser.parse`),
        e.g. ``"AG EF (p7 + p8 + p9 >= 3)"`` or ``"A G F fireable(t1)"``.
    max_states : int or None
        State limit of the exploration.
    max_seconds : float or None
        Time limit of the exploration, in seconds.
    deadlock : {"mcc", "stutter", "maximal"}
        Reading of finite maximal paths (see :class:`Checker`); ``"mcc"`` is the contest's.
    graph : ReachabilityGraph, optional
        Reuse a graph explored from the initial marking.
    engine : {"explicit", "symbolic", "auto"}
        Which engine answers (see :class:`Checker`).

    Returns
    -------
    CheckResult
        ``verdict`` (None when the explored part does not decide), ``witness``,
        ``complete``.

    Raises
    ------
    FormulaSyntaxError
        A query that does not parse (with its column).
    UnknownNameError
        A formula naming a place, transition or fact the net lacks.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = check(thesis_example_net(), "EF p5 >= 1")
    >>> r.verdict, sorted(r.witness.transitions)
    (True, ['t1', 't2', 't3'])
    >>> check(thesis_example_net(), "AG EF p5 >= 1").verdict
    True
    """
    return Checker(net, max_states=max_states, max_seconds=max_seconds, deadlock=deadlock,
                   graph=graph, engine=engine).check(formula)


def check_all(
    net: PetriNet,
    formulas: list[Formula | str] | dict[str, Formula | str],
    *,
    max_states: int | None = 10_000_000,
    max_seconds: float | None = None,
    deadlock: str = "mcc",
    engine: str = "explicit",
) -> dict[str, CheckResult]:
    """Check several formulas on one exploration; keys are the dict's, or ``str(i)`` for a list."""
    items = formulas.items() if isinstance(formulas, dict) else ((str(i), f) for i, f in enumerate(formulas))
    checker = Checker(net, max_states=max_states, max_seconds=max_seconds, deadlock=deadlock,
                      on_the_fly=False, engine=engine)
    return {key: checker.check(f) for key, f in items}
