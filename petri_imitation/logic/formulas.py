"""Formula objects of the property language: state formulas, CTL and LTL path formulas.

Formulas are immutable, hashable dataclasses. One tree type covers the readable
syntax (:mod:`.parser`) and the MCC's XML property files (:mod:`.mcc_xml`):

- integer expressions: :class:`Tokens` (the sum of the token counts of some
  places, with an integer offset) and :class:`FactTokens` (the places whose
  meaning is a fact, resolved against the net when checked);
- atomic propositions: :class:`Const`, :class:`Compare`, :class:`Fireable`,
  :class:`Deadlock`, :class:`Goal`;
- boolean connectives: :class:`Not`, :class:`And`, :class:`Or`,
  :class:`Implies`, :class:`Iff`;
- path quantifiers :class:`All` (``A``) and :class:`Exists` (``E``) over path
  formulas built with :class:`Next`, :class:`Finally`, :class:`Globally`,
  :class:`Until`; CTL is the case where each quantifier sits directly on one
  temporal operator, LTL a quantifier over a longer path formula;
- :class:`UpperBound`, the MCC's ``place-bound`` query (an integer answer).

``str(formula)`` prints the readable syntax; :func:`.parser.parse` reads it back.

Examples
--------
>>> from petri_imitation.logic.formulas import All, Globally, Finally, Fireable
>>> print(All(Globally(Finally(Fireable(("t1",))))))
A G F fireable(t1)
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from typing import ClassVar

__all__ = [
    "Formula", "IntExpr", "Tokens", "FactTokens", "Const", "Compare", "Fireable", "Deadlock",
    "Goal", "Not", "And", "Or", "Implies", "Iff", "Next", "Finally", "Globally", "Until",
    "All", "Exists", "UpperBound", "TRUE", "FALSE", "COMPARISONS", "is_state_formula",
    "is_temporal", "subformulas", "format_fact", "MAX_DEPTH", "formula_depth",
]

#: Deepest formula tree the checker takes (operators nested in operators). The checker,
#: hashing and printing walk formulas recursively; past this depth a formula is refused
#: with an error naming where it is, never a RecursionError.
MAX_DEPTH = 60

#: The comparison operators of :class:`Compare`.
COMPARISONS = ("<", "<=", "=", "!=", ">=", ">")

_PLAIN_ID = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*\Z")
_KEYWORDS = frozenset(
    {"A", "E", "X", "F", "G", "U", "EX", "AX", "EF", "AF", "EG", "AG", "not", "and", "or",
     "true", "false", "deadlock", "goal", "fireable", "bound"}
)


def _name(node_id: str) -> str:
    """An id as the parser reads it: bare when plain, double-quoted otherwise."""
    if _PLAIN_ID.match(node_id) and node_id not in _KEYWORDS:
        return node_id
    return '"' + node_id.replace("\\", "\\\\").replace('"', '\\"') + '"'


def format_fact(predicate: str, args: tuple[str, ...]) -> str:
    """The canonical text of a fact: ``on(green, red)``, or ``holding`` without arguments."""
    return f"{predicate}({', '.join(args)})" if args else predicate


class Formula:
    """Base of every formula node."""

    __slots__ = ()

    def children(self) -> tuple[Formula, ...]:
        """The direct subformulas (integer expressions included)."""
        return ()

    def __str__(self) -> str:  # pragma: no cover - every node overrides
        raise NotImplementedError

    def _prec(self) -> int:
        """Binding strength for printing: higher binds tighter."""
        return 100


def _wrap(child: Formula, prec: int) -> str:
    text = str(child)
    return f"({text})" if child._prec() < prec else text


class IntExpr(Formula):
    """An integer-valued expression over a marking."""

    __slots__ = ()


@dataclass(frozen=True, slots=True)
class Tokens(IntExpr):
    """``p1 + p2 + ... + constant``: tokens in the places (a place may repeat), plus a constant."""

    places: tuple[str, ...] = ()
    constant: int = 0

    def __str__(self) -> str:
        parts = [_name(p) for p in self.places]
        if self.constant or not parts:
            parts.append(str(self.constant))
        return " + ".join(parts)

    def _prec(self) -> int:
        return 90 if len(self.places) + (1 if self.constant else 0) > 1 else 100


@dataclass(frozen=True, slots=True)
class FactTokens(IntExpr):
    """Tokens in the places whose meaning (``meta["state"]``) is the fact ``predicate(args)``."""

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        if self.args:
            return f"{_name(self.predicate)}({', '.join(_name(a) for a in self.args)})"
        return _name(self.predicate)


@dataclass(frozen=True, slots=True)
class Const(Formula):
    """``true`` or ``false``."""

    value: bool

    def __str__(self) -> str:
        return "true" if self.value else "false"


TRUE = Const(True)
FALSE = Const(False)


@dataclass(frozen=True, slots=True)
class Compare(Formula):
    """``left op right`` with ``op`` one of ``< <= = != >= >``, both sides integer expressions."""

    op: str
    left: IntExpr
    right: IntExpr

    def __post_init__(self) -> None:
        if self.op not in COMPARISONS:
            raise ValueError(f"unknown comparison {self.op!r}")

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)

    def __str__(self) -> str:
        return f"{str(self.left)} {self.op} {str(self.right)}"

    def _prec(self) -> int:
        return 80


@dataclass(frozen=True, slots=True)
class Fireable(Formula):
    """True when at least one of the transitions is enabled (MCC ``is-fireable``)."""

    transitions: tuple[str, ...]

    def __str__(self) -> str:
        return f"fireable({', '.join(_name(t) for t in self.transitions)})"


@dataclass(frozen=True, slots=True)
class Deadlock(Formula):
    """True in a marking that enables no transition."""

    def __str__(self) -> str:
        return "deadlock"


@dataclass(frozen=True, slots=True)
class Goal(Formula):
    """The task net's goal: ``meta["goal"]`` covered, or a dead marking when the net has no goal."""

    def __str__(self) -> str:
        return "goal"


# The connectives share three shapes; each subclass names its word and binding strength.
@dataclass(frozen=True, slots=True)
class _Prefix(Formula):
    """A unary connective written before its operand: ``word f``."""

    operand: Formula
    _word: ClassVar[str] = ""

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)

    def __str__(self) -> str:
        return f"{self._word} {_wrap(self.operand, 70)}"

    def _prec(self) -> int:
        return 70


@dataclass(frozen=True, slots=True)
class _Chain(Formula):
    """An associative connective of two or more operands: ``f1 word f2 word ...``."""

    operands: tuple[Formula, ...]
    _word: ClassVar[str] = ""
    _strength: ClassVar[int] = 0

    def children(self) -> tuple[Formula, ...]:
        return self.operands

    def __str__(self) -> str:
        return f" {self._word} ".join(_wrap(f, self._strength + 1) for f in self.operands)

    def _prec(self) -> int:
        return self._strength


@dataclass(frozen=True, slots=True)
class _Infix(Formula):
    """A binary connective: ``a word b``, grouping to the right unless ``_grouping`` says none."""

    left: Formula
    right: Formula
    _word: ClassVar[str] = ""
    _strength: ClassVar[int] = 0
    _grouping: ClassVar[str] = "right"

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)

    def __str__(self) -> str:
        right = self._strength + (0 if self._grouping == "right" else 1)
        return f"{_wrap(self.left, self._strength + 1)} {self._word} {_wrap(self.right, right)}"

    def _prec(self) -> int:
        return self._strength


@dataclass(frozen=True, slots=True)
class Not(_Prefix):
    """``not f``."""

    _word: ClassVar[str] = "not"


@dataclass(frozen=True, slots=True)
class And(_Chain):
    """``f1 and f2 and ...`` (at least two operands)."""

    _word: ClassVar[str] = "and"
    _strength: ClassVar[int] = 40


@dataclass(frozen=True, slots=True)
class Or(_Chain):
    """``f1 or f2 or ...`` (at least two operands)."""

    _word: ClassVar[str] = "or"
    _strength: ClassVar[int] = 30


@dataclass(frozen=True, slots=True)
class Implies(_Infix):
    """``a -> b``."""

    _word: ClassVar[str] = "->"
    _strength: ClassVar[int] = 20


@dataclass(frozen=True, slots=True)
class Iff(_Infix):
    """``a <-> b``."""

    _word: ClassVar[str] = "<->"
    _strength: ClassVar[int] = 10
    _grouping: ClassVar[str] = "none"


@dataclass(frozen=True, slots=True)
class Next(_Prefix):
    """``X f``: f holds in the next state of the path."""

    _word: ClassVar[str] = "X"


@dataclass(frozen=True, slots=True)
class Finally(_Prefix):
    """``F f``: f holds somewhere on the path."""

    _word: ClassVar[str] = "F"


@dataclass(frozen=True, slots=True)
class Globally(_Prefix):
    """``G f``: f holds everywhere on the path."""

    _word: ClassVar[str] = "G"


@dataclass(frozen=True, slots=True)
class Until(_Infix):
    """``a U b`` (strong until; MCC ``until`` with ``before`` a and ``reach`` b)."""

    _word: ClassVar[str] = "U"
    _strength: ClassVar[int] = 60


@dataclass(frozen=True, slots=True)
class _Quantifier(Formula):
    """A path quantifier over the path formula ``path``.

    ``ltl`` is True when written as a quantifier over a path formula (``A X f``, a bare
    path formula, an MCC LTL property): read as LTL even where it has a CTL shape; False
    for the CTL operators (``AX f``, ``AF f``, ``A[f U g]``). See docs/properties.md.
    """

    path: Formula
    ltl: bool = False
    _word: ClassVar[str] = ""

    def __post_init__(self) -> None:
        if self.ltl and not _ctl_shaped(self.path):  # only a CTL-shaped path reads two ways
            object.__setattr__(self, "ltl", False)

    def children(self) -> tuple[Formula, ...]:
        return (self.path,)

    def __str__(self) -> str:
        return _quantified(self._word, self.path, self.ltl)

    def _prec(self) -> int:
        return 70


@dataclass(frozen=True, slots=True)
class All(_Quantifier):
    """``A f``: the path formula f holds on every path (MCC ``all-paths``); ``ltl`` as in
    :class:`_Quantifier`."""

    _word: ClassVar[str] = "A"


@dataclass(frozen=True, slots=True)
class Exists(_Quantifier):
    """``E f``: the path formula f holds on some path (MCC ``exists-path``); ``ltl`` as in
    :class:`_Quantifier`."""

    _word: ClassVar[str] = "E"


def _ctl_shaped(path: Formula) -> bool:
    """One temporal operator over state formulas: a path a CTL operator could also mean."""
    if isinstance(path, Until):
        return is_state_formula(path.left) and is_state_formula(path.right)
    return isinstance(path, (Next, Finally, Globally)) and is_state_formula(path.operand)


def _quantified(q: str, path: Formula, ltl: bool = False) -> str:
    if ltl:
        return f"{q} ({path})" if isinstance(path, (Next, Finally, Globally, Until)) else f"{q} {_wrap(path, 70)}"
    if isinstance(path, (Next, Finally, Globally)) and is_state_formula(path.operand):
        return f"{q}{path._word} {_wrap(path.operand, 70)}"
    if isinstance(path, Until) and is_state_formula(path.left) and is_state_formula(path.right):
        return f"{q}[{path.left} U {path.right}]"
    return f"{q} {_wrap(path, 70)}"


@dataclass(frozen=True, slots=True)
class UpperBound(Formula):
    """The largest number of tokens the places hold together in a reachable marking (MCC ``place-bound``)."""

    places: tuple[str, ...]

    def __str__(self) -> str:
        return f"bound({', '.join(_name(p) for p in self.places)})"


_TEMPORAL = (Next, Finally, Globally, Until)


def is_temporal(formula: Formula) -> bool:
    """True for a path operator node (X, F, G, U)."""
    return isinstance(formula, _TEMPORAL)


def is_state_formula(formula: Formula) -> bool:
    """True when every temporal operator in ``formula`` is under a path quantifier.

    Such a formula has a truth value in each state; a quantifier-free formula
    with X/F/G/U is a path formula.
    """
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, _TEMPORAL):
            return False
        if isinstance(node, (All, Exists)):
            continue
        stack.extend(node.children())
    return True


def subformulas(formula: Formula) -> Iterator[Formula]:
    """Every node of ``formula``, the root first (depth-first, iterative)."""
    stack = [formula]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(node.children()))


def formula_depth(formula: Formula) -> int:
    """Nesting depth of ``formula`` (a leaf is 1), computed without recursion."""
    deepest = 0
    stack: list[tuple[Formula, int]] = [(formula, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in node.children())
    return deepest
