"""Execution rules at run time: interrupts the executor checks while it carries a plan out.

A rule ``*if* CONDITION *during* ACTION *do* RECOVERY; ENDING`` (:mod:`.syntax`) acts in the
executor (:class:`petri_imitation.recovery.RecoveringExecutor`, ``interrupts=``) as an
interrupt. After each action the executor shows every interrupt the :class:`Moment`: the
transition it fired, what the robot perceives now (the marked places of the perceived
marking, unknown states, blocks not seen), what the net expected, and whether the body
reported the action failed. :meth:`RuleInterrupts.during` answers with the first rule whose
action and condition match (a :class:`Firing`), or None. The executor then takes the ending
(it owns the net, the recovery subnet and its verification): ``fail_plan`` stops safely;
``restart_action``, ``skip_action`` and ``restart_plan`` bring the blocks back to the marking
before the action, the marking the action should have made, or the plan's initial marking.

Conditions are words joined by ``and``, ``or``, ``not`` and parentheses, infix (``a and not b``)
or in PNP's prefix form (``(and a (not b))``); a word is

- ``action_failed``: the body reported the action failed (a missed grasp, an aborted goal);
- ``unexpected``: the perceived marking is not the one the net expected (a person interfered);
- ``unknown_state``: a block is perceived in a state the net has no place for;
- ``unseen``: a block of the task is not seen;
- a place id of the net (``blue_L1_table``): that place is marked in the perceived marking.

``ACTION`` names a transition by id (``t2``), by a PNP name of the plan steps it stands for
(``stack_b_a``, the transition's ``meta["pnp"]``), or every one whose name starts with it and
``_`` (``stack``); ``any`` names every action.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from .errors import RuleError
from .syntax import Rule

__all__ = ["BUILT_IN", "Firing", "Interrupt", "Moment", "RuleInterrupts", "condition_words"]

BUILT_IN = ("action_failed", "unexpected", "unknown_state", "unseen")
_TOKEN = re.compile(r"\(|\)|[^\s()]+")


@dataclass(frozen=True)
class Moment:
    """What the executor knows right after an action: see the module docstring.

    ``actions``: the names the fired transition answers to (its id, its PNP names);
    ``observed`` / ``expected``: marked places of the perceived / expected marking;
    ``places``: every place id of the net; ``unknown``: place ids of perceived states the net
    has no place for; ``unseen``: blocks not seen; ``failed`` and ``cause``: the body's outcome.
    """

    transition: str
    actions: tuple[str, ...]
    observed: frozenset[str]
    expected: frozenset[str]
    places: frozenset[str] = field(default_factory=frozenset)
    unknown: tuple[str, ...] = ()
    unseen: tuple[str, ...] = ()
    failed: bool = False
    cause: str | None = None

    def holds(self, word: str) -> bool:
        """Whether one condition word holds (see the module docstring); RuleError for an unknown word."""
        if word == "action_failed":
            return self.failed
        if word == "unexpected":
            return self.observed != self.expected or bool(self.unknown or self.unseen)
        if word == "unknown_state":
            return bool(self.unknown)
        if word == "unseen":
            return bool(self.unseen)
        if word in self.places or word in self.unknown:
            return word in self.observed or word in self.unknown
        raise RuleError(f"condition word {word!r} is neither one of {', '.join(BUILT_IN)} nor a place of the net")


@dataclass(frozen=True)
class Firing:
    """A rule that fired: its ``number`` (1-based, in the rule list), its text, ``ending``, ``recovery`` actions."""

    number: int
    rule: str
    ending: str
    recovery: tuple[str, ...] = ()
    condition: str = ""


class Interrupt(Protocol):
    """What the executor asks after each action: ``during(moment)`` -> the rule that fires, or None."""

    def during(self, moment: Moment) -> Firing | None:
        ...


def _parse(condition: str, where: str) -> list[str]:
    tokens = _TOKEN.findall(condition)
    if not tokens:
        raise RuleError(f"{where}: the condition is empty")
    return tokens


class _Eval:
    """Recursive descent over ``or`` / ``and`` / ``not`` / parentheses."""

    def __init__(self, tokens: list[str], where: str, word: Callable[[str], bool]) -> None:
        self.tokens, self.k, self.where, self.word = tokens, 0, where, word

    def peek(self) -> str | None:
        return self.tokens[self.k] if self.k < len(self.tokens) else None

    def take(self) -> str:
        token = self.peek()
        if token is None:
            raise RuleError(f"{self.where}: the condition ends too early")
        self.k += 1
        return token

    def expr(self) -> bool:
        value = self.term()
        while self.peek() == "or":
            self.take()
            value = self.term() or value
        return value

    def term(self) -> bool:
        value = self.factor()
        while self.peek() == "and":
            self.take()
            value = self.factor() and value
        return value

    def factor(self) -> bool:
        token = self.take()
        if token == "not":
            return not self.factor()
        if token == "(" and self.peek() in ("and", "or", "not"):  # PNP's prefix form: (and a (not b))
            op, args = self.take(), []
            while self.peek() != ")":
                args.append(self.factor())
            self.take()
            if op == "not" and len(args) != 1 or not args:
                raise RuleError(f"{self.where}: ({op} ...) takes {'one' if op == 'not' else 'at least one'} operand")
            return not args[0] if op == "not" else (all(args) if op == "and" else any(args))
        if token == "(":
            value = self.expr()
            if self.take() != ")":
                raise RuleError(f"{self.where}: a '(' in the condition is not closed")
            return value
        if token in ("and", "or", ")"):
            raise RuleError(f"{self.where}: unexpected {token!r} in the condition")
        return bool(self.word(token))

    def done(self) -> bool:
        value = self.expr()
        if self.peek() is not None:
            raise RuleError(f"{self.where}: unexpected {self.peek()!r} in the condition")
        return value


def condition_words(condition: str) -> list[str]:
    """The words of a condition (without ``and``, ``or``, ``not`` and parentheses)."""
    return [t for t in _parse(condition, "condition") if t not in ("and", "or", "not", "(", ")")]


def _matches(action: str, names: Sequence[str]) -> bool:
    base = action.rstrip("*")
    return base == "any" or any(n == base or n.startswith(base + "_") for n in names)


class RuleInterrupts:
    """The :class:`Interrupt` of a list of rules (see the module docstring); the first that matches fires."""

    def __init__(self, rules: Sequence[Rule]) -> None:
        self._tokens: list[list[str]] = []
        for rule in rules:
            if not isinstance(rule, Rule):
                raise RuleError(f"a rule at run time must be a Rule (PNP syntax), not {type(rule).__name__}: "
                                "rules written as Python functions change the plan net but cannot be interrupts")
            self._tokens.append(_parse(rule.condition, rule.where))
            _Eval(self._tokens[-1], rule.where, lambda word: True).done()  # well formed
        self.rules = list(rules)
        self.fired: list[Firing] = []

    def check(self, places: Collection[str]) -> None:
        """Raise RuleError naming the rule and the word when a condition word is no built-in nor a place."""
        for rule in self.rules:
            for word in condition_words(rule.condition):
                if word not in BUILT_IN and word not in places:
                    raise RuleError(f"{rule.where}: condition word {word!r} is neither one of "
                                    f"{', '.join(BUILT_IN)} nor a place of the net")

    def during(self, moment: Moment) -> Firing | None:
        for number, (rule, tokens) in enumerate(zip(self.rules, self._tokens, strict=True), 1):
            if not _matches(rule.action, moment.actions):
                continue
            if _Eval(tokens, rule.where, moment.holds).done():
                firing = Firing(number, rule.text(), rule.ending, rule.recovery, rule.condition)
                self.fired.append(firing)
                return firing
        return None
