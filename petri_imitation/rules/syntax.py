"""Execution rules in PNP's syntax, and rules written in Python.

A rule file (``.er``) holds one rule a line, ``#`` starting a comment::

    *if* CONDITION *during* ACTION *do* RECOVERY

``RECOVERY`` is a linear plan whose last item is the rule's *ending*:
``a1; a2; restart_action``, or the ending alone. The four endings are PNP's:

- ``fail_plan``: after the recovery the plan stops in a place named ``fail``;
- ``restart_plan``: it starts again from ``init``;
- ``restart_action``: the interrupted action starts again;
- ``skip_action``: the plan goes on after the interrupted action, as if it had ended.

``ACTION`` names an action of the plan (``stack_green_red``) or every action whose name
starts with it and ``_`` (``stack``), as PNPgen does. The condition ``action_failed`` makes
the rule a failure handler (transition ``X.fail``) rather than an interrupt
(``X.interrupt [CONDITION]``).

A Python rule file (``.py``) defines ``RULES``, a list of :class:`Rule` objects or of
callables ``f(net) -> PetriNet`` that return the plan with their own change; either is
verified like a rule of a ``.er`` file.
"""

from __future__ import annotations

import os
import re
import runpy
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..petrinet.net import PetriNet
from .errors import RuleError

__all__ = ["Rule", "RuleLike", "ENDINGS", "parse_rule", "parse_rules", "read_rules"]

ENDINGS = ("fail_plan", "restart_plan", "restart_action", "skip_action")
_RULE = re.compile(r"^\*if\*\s*(?P<cond>.+?)\s*\*during\*\s*(?P<action>\S+)\s*\*do\*\s*(?P<recovery>.+?)\s*$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*\*?$")


@dataclass(frozen=True)
class Rule:
    """``if condition during action do recovery; ending`` (``recovery`` the actions before the ending)."""

    condition: str
    action: str
    ending: str
    recovery: tuple[str, ...] = ()
    where: str = "rule"

    def __post_init__(self) -> None:
        if self.ending not in ENDINGS:
            raise RuleError(f"{self.where}: the recovery must end with one of {', '.join(ENDINGS)}, "
                            f"not {self.ending!r}")
        for name in (self.action, *self.recovery):
            if not _NAME.match(name):
                raise RuleError(f"{self.where}: {name!r} is not an action name")
        if not self.condition.strip():
            raise RuleError(f"{self.where}: the rule has no condition")

    def text(self) -> str:
        """The rule in PNP's syntax."""
        return f"*if* {self.condition} *during* {self.action} *do* {'; '.join((*self.recovery, self.ending))}"


PythonRule = Callable[[PetriNet], PetriNet]
RuleLike = Rule | PythonRule


def parse_rule(line: str, where: str = "rule") -> Rule:
    """One rule of PNP's syntax (see the module docstring)."""
    match = _RULE.match(line.strip())
    if match is None:
        raise RuleError(f"{where}: expected '*if* CONDITION *during* ACTION *do* RECOVERY', got {line.strip()!r}")
    steps = [s.strip() for s in match["recovery"].split(";") if s.strip()]
    if not steps:
        raise RuleError(f"{where}: the rule has no recovery")
    return Rule(" ".join(match["cond"].split()), match["action"], steps[-1], tuple(s.rstrip("*") for s in steps[:-1]),
                where)


def parse_rules(text: str, source: str = "rules") -> list[Rule]:
    """Every rule of a ``.er`` text; comments (``#``) and blank lines skipped."""
    rules = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0]
        if line.strip():
            rules.append(parse_rule(line, f"{source}, line {number}"))
    return rules


def read_rules(path: str | os.PathLike[str]) -> list[RuleLike]:
    """The rules of a ``.er`` file, or the ``RULES`` list of a ``.py`` file."""
    p = Path(path)
    if p.suffix == ".py":
        try:
            found = runpy.run_path(str(p)).get("RULES")
        except Exception as exc:  # the user's code may raise anything
            raise RuleError(f"{p}: running the rule file failed: {type(exc).__name__}: {exc}") from None
        if not isinstance(found, (list, tuple)) or not all(isinstance(r, Rule) or callable(r) for r in found):
            raise RuleError(f"{p}: RULES must be a list of Rule objects or callables net -> net")
        return list(found)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise RuleError(f"{p}: cannot read the rule file: {exc.strerror}") from None
    return list(parse_rules(text, str(p)))
