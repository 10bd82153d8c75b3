"""Plan files in PNPgen's notation.

- ``.plan``: a linear plan, actions separated by ``;`` (``goto_printer|30; say_hello``; a
  ``|N`` suffix is the action's expected duration in seconds);
- ``.pddlout``: a PDDL planner's output, one ``(action obj ...)`` per line (``;`` comments
  and step numbers such as ``0:`` ignored), the action named ``action_obj_...``;
- a conditional plan (``.cplan``, or any ``.plan`` holding ``<``): PNPgen's
  ``plan = t1; ...; tn``, ``t = action | < cond ? plan : cond ? plan ... >``, e.g.
  ``a1; < q ? b1; b3 : (not q) ? b2 >; a3``.

:func:`read_plan_file` returns the plan as a list of :class:`Step` and :class:`Branches`.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from .errors import PlanningError

__all__ = ["Step", "Branches", "PlanItem", "parse_linear", "parse_conditional", "parse_pddlout",
           "read_plan_file", "actions_of"]

_ACTION = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")


@dataclass(frozen=True)
class Step:
    """One action of a plan, by its PNP name (``goto_printer``); ``duration`` in seconds or None."""

    action: str
    duration: float | None = None


@dataclass(frozen=True)
class Branches:
    """A sensing choice: ``(condition, plan)`` pairs, the plan taken when its condition holds."""

    options: tuple[tuple[str, tuple[PlanItem, ...]], ...] = field(default_factory=tuple)


PlanItem = Step | Branches


def _step(text: str, where: str) -> Step:
    name, _, duration = text.strip().partition("|")
    name = name.strip()
    if not _ACTION.match(name):
        raise PlanningError(f"{where}: {name!r} is not an action name (letters, digits, '_', '-')")
    try:
        return Step(name, float(duration) if duration.strip() else None)
    except ValueError:
        raise PlanningError(f"{where}: duration {duration.strip()!r} of {name} is not a number") from None


def parse_linear(text: str, where: str = "plan") -> list[PlanItem]:
    """The steps of a linear ``.plan`` text (``a; b|10; c``)."""
    items = [t for t in text.replace("\n", ";").split(";") if t.strip() and not t.strip().startswith("#")]
    if not items:
        raise PlanningError(f"{where}: the plan has no action")
    return [_step(t, where) for t in items]


def parse_pddlout(text: str, where: str = "plan") -> list[PlanItem]:
    """The steps of a planner's output: ``(stack a b)`` lines become ``stack_a_b``."""
    steps: list[PlanItem] = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.split(";", 1)[0].strip()
        if not line:
            continue
        match = re.search(r"\(([^()]*)\)", line)
        if match is None:
            raise PlanningError(f"{where}, line {number}: expected '(action object ...)', got {line!r}")
        steps.append(_step("_".join(match[1].split()), f"{where}, line {number}"))
    if not steps:
        raise PlanningError(f"{where}: the plan has no action")
    return steps


class _Parser:
    """Recursive descent over PNPgen's conditional plans; errors name the column."""

    def __init__(self, text: str, where: str) -> None:
        self.text, self.where, self.pos = text, where, 0

    def error(self, what: str) -> PlanningError:
        return PlanningError(f"{self.where}, column {self.pos + 1}: {what}")

    def skip(self) -> None:
        while self.pos < len(self.text) and self.text[self.pos].isspace():
            self.pos += 1

    def peek(self) -> str:
        self.skip()
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def plan(self, stops: str) -> tuple[PlanItem, ...]:
        items: list[PlanItem] = [self.item(stops)]
        while self.peek() == ";":
            self.pos += 1
            if self.peek() in ("", *stops):
                break  # a trailing ';'
            items.append(self.item(stops))
        return tuple(items)

    def item(self, stops: str) -> PlanItem:
        if self.peek() == "<":
            self.pos += 1
            return self.branches()
        start = self.pos
        while self.pos < len(self.text) and self.text[self.pos] not in ";<>:?" + stops:
            self.pos += 1
        if not self.text[start:self.pos].strip():
            raise self.error("expected an action or '<'")
        return _step(self.text[start:self.pos], f"{self.where}, column {start + 1}")

    def condition(self) -> str:
        start = self.pos
        depth = 0
        while self.pos < len(self.text):
            c = self.text[self.pos]
            depth += (c == "(") - (c == ")")
            if c == "?" and depth == 0:
                break
            if c in ":<>;":
                break
            self.pos += 1
        if self.pos >= len(self.text) or self.text[self.pos] != "?":
            self.pos = start
            raise self.error("a branch is 'condition ? plan'; this condition has no '?'")
        cond = " ".join(self.text[start:self.pos].split())
        self.pos += 1
        if not cond:
            raise self.error("empty condition")
        return cond

    def branches(self) -> Branches:
        options = []
        while True:
            self.skip()
            cond = self.condition()
            options.append((cond, self.plan(":>")))
            c = self.peek()
            if c not in (">", ":"):
                raise self.error("expected ':' or '>' after a branch")
            self.pos += 1
            if c == ">":
                return Branches(tuple(options))


def parse_conditional(text: str, where: str = "plan") -> list[PlanItem]:
    """The items of a conditional plan text (see the module docstring)."""
    text = " ".join(line.split("#", 1)[0] for line in text.splitlines())
    parser = _Parser(text, where)
    items = list(parser.plan(""))
    if parser.peek():
        raise parser.error(f"unexpected {parser.peek()!r}")
    return items


def read_plan_file(path: str | os.PathLike[str]) -> list[PlanItem]:
    """The plan of a PNPgen plan file, by its extension (see the module docstring)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise PlanningError(f"{p}: cannot read the plan file: {exc.strerror}") from None
    if p.suffix == ".pddlout":
        return parse_pddlout(text, str(p))
    if p.suffix == ".cplan" or "<" in text:
        return parse_conditional(text, str(p))
    if p.suffix == ".plan":
        return parse_linear(text, str(p))
    raise PlanningError(f"{p}: unknown plan file type {p.suffix!r} (.plan, .cplan or .pddlout)")


def actions_of(items: list[PlanItem] | tuple[PlanItem, ...]) -> list[str]:
    """Every action name of a plan, in order of appearance (branches included)."""
    out: list[str] = []
    for item in items:
        if isinstance(item, Step):
            out.append(item.action)
        else:
            for _, plan in item.options:
                out.extend(actions_of(plan))
    return out
