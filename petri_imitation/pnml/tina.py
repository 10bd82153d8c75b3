"""TINA's ``.net`` textual format (LAAS-CNRS Tina toolbox, ``formats(n)``): write and read.

The grammar (from the toolbox's manual page)::

    .net    ::= (<trdesc> | <pldesc> | <lbdesc> | <prdesc> | <netdesc>)*
    netdesc ::= 'net' <net>
    trdesc  ::= 'tr' <transition> {":" <label>} {<interval>} {<tinput> -> <toutput>}
    pldesc  ::= 'pl' <place> {":" <label>} {"(" <marking> ")"} {<pinput> -> <poutput>}
    tinput  ::= <place>{<arc>}          toutput ::= <place>{<normal_arc>}
    arc     ::= '*'w (normal) | '?'w (test) | '?-'w (inhibitor) | '!'w | '!-'w (stopwatch)
    weight, marking ::= INT{'K'|'M'}
    names   ::= ANAME (letters, digits, primes, underscores) | '{' QNAME '}' ('{', '}', '\\' escaped by '\\')

Lines starting with ``#`` are comments. Only normal arcs are Place/Transition
arcs: test, inhibitor and stopwatch arcs are refused by name; time intervals
and priorities (``pr``) are set aside in the report. TINA has no place
capacities, so a net with capacities is refused by the writer.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ..files import write_text_atomic
from ..petrinet.net import PetriNet
from .errors import PNMLError
from .report import ReadReport

__all__ = ["dumps_tina", "dump_tina", "loads_tina", "load_tina", "tina_name", "TINA_DIALECT"]

TINA_DIALECT = "TINA .net"

_KEYWORDS = ("tr", "pl", "net", "lb", "pr", "nt")
_ANAME = re.compile(r"^[A-Za-z0-9_']+$")
_TOKEN = re.compile(r"""
    (?P<space>[ \t\r]+)
  | (?P<newline>\n)
  | (?P<comment>\#[^\n]*)
  | (?P<qname>\{(?:\\.|[^\\{}])*\})
  | (?P<arrow>->)
  | (?P<interval>[\[\]]\s*\d+\s*,\s*(?:\d+\s*[\[\]]|w\s*\[))
  | (?P<arc>\*|\?-|\?|!-|!)
  | (?P<marking>\(\s*\d+[KM]?\s*\))
  | (?P<colon>:)
  | (?P<order>[<>])
  | (?P<word>[A-Za-z0-9_']+)
""", re.VERBOSE)


def tina_name(name: str) -> str:
    """``name`` as TINA writes it: bare when an ANAME, else in braces with ``{ } \\`` escaped."""
    if _ANAME.match(name) and name not in _KEYWORDS:
        return name
    return "{" + re.sub(r"([{}\\])", r"\\\1", name) + "}"


def dumps_tina(net: PetriNet) -> str:
    """The ``.net`` text of ``net``: one ``pl`` line per place, one ``tr`` line per transition."""
    if any(c is not None for c in net.capacities):
        capped = [p for p, c in zip(net.place_ids, net.capacities, strict=True) if c is not None]
        raise PNMLError(f"TINA .net has no place capacities; places {', '.join(capped[:5])} have one")
    lines = [f"net {tina_name(net.id)}"]
    for p in net.place_ids:
        tokens = net.place(p).tokens
        lines.append(f"pl {tina_name(p)}" + (f" ({tokens})" if tokens else ""))
    for t in net.transition_ids:
        ins = " ".join(_arc(p, w) for p, w in net.preset(t).items())
        outs = " ".join(_arc(p, w) for p, w in net.postset(t).items())
        lines.append(f"tr {tina_name(t)} {ins} -> {outs}".replace("  ", " ").rstrip())
    return "\n".join(lines) + "\n"


def _arc(place: str, weight: int) -> str:
    return tina_name(place) + (f"*{weight}" if weight != 1 else "")


def dump_tina(net: PetriNet, path: str | os.PathLike[str]) -> Path:
    """Write :func:`dumps_tina` of ``net`` to ``path`` atomically."""
    return write_text_atomic(path, dumps_tina(net))


def _tokens(text: str, path: str | None) -> list[tuple[str, str, int]]:
    """(kind, text, line) of every token; comments and spaces dropped."""
    out = []
    line, pos = 1, 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            raise PNMLError(f"TINA .net: unexpected {text[pos:pos + 20]!r}", path=path, line=line)
        kind = match.lastgroup or ""
        if kind == "newline":
            line += 1
        elif kind not in ("space", "comment"):
            out.append((kind, match.group(), line))
        pos = match.end()
    return out


def _name(token: tuple[str, str, int]) -> str:
    kind, text, _ = token
    if kind == "qname":
        return re.sub(r"\\(.)", r"\1", text[1:-1])
    return text


def _count(text: str) -> int:
    text = text.strip("() \t")
    factor = {"K": 1_000, "M": 1_000_000}.get(text[-1:], 1)
    return int(text.rstrip("KM")) * factor


class _TinaReader:
    """State of one .net text being read: declarations superposed into one net."""

    def __init__(self, text: str, path: str | None) -> None:
        self.path = path
        self.tokens = _tokens(text, path)
        self.pos = 0
        self.report = ReadReport(path, TINA_DIALECT)
        self.name: str | None = None
        self.places: dict[str, int] = {}
        self.transitions: dict[str, None] = {}
        self.arcs: dict[tuple[str, str], int] = {}

    def error(self, reason: str, line: int | None = None) -> PNMLError:
        if line is None and self.pos < len(self.tokens):
            line = self.tokens[self.pos][2]
        return PNMLError(f"TINA .net: {reason}", path=self.path, line=line)

    def peek(self) -> tuple[str, str, int] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take_name(self, what: str) -> str:
        token = self.peek()
        if token is None or token[0] not in ("word", "qname"):
            raise self.error(f"expected the name of {what}")
        self.pos += 1
        return _name(token)

    def is_keyword_start(self) -> bool:
        token = self.peek()
        return token is not None and token[0] == "word" and token[1] in _KEYWORDS

    def read(self) -> PetriNet:
        if not self.tokens:  # an empty file (or comments only) is no net, not an empty one
            raise PNMLError("TINA .net: the file holds no declaration (it is empty or only comments)", path=self.path)
        while self.peek() is not None:
            token = self.peek()
            assert token is not None
            if token[0] != "word" or token[1] not in _KEYWORDS:
                raise self.error(f"expected a declaration (tr, pl, net, lb, pr, nt), got {token[1]!r}")
            self.pos += 1
            getattr(self, f"decl_{token[1]}")(token[2])
        return self.build()

    def decl_net(self, line: int) -> None:
        self.name = self.take_name("the net")

    def decl_tr(self, line: int) -> None:
        t = self.take_name("a transition")
        self.transitions.setdefault(t, None)
        self.label()
        token = self.peek()
        if token is not None and token[0] == "interval":
            self.pos += 1
            self.report.add("timing set aside", f"line {line}: transition {t!r}: interval {token[1]} set aside")
        for place, weight in self.arc_list(f"transition {t!r}", inputs=True):
            self.add_arc(place, t, weight, line)
        for place, weight in self.arc_list(f"transition {t!r}", inputs=False):
            self.add_arc(t, place, weight, line)

    def decl_pl(self, line: int) -> None:
        p = self.take_name("a place")
        self.places.setdefault(p, 0)
        self.label()
        token = self.peek()
        if token is not None and token[0] == "marking":
            self.pos += 1
            self.places[p] = _count(token[1])
        for t, weight in self.arc_list(f"place {p!r}", inputs=True):
            self.transitions.setdefault(t, None)
            self.add_arc(t, p, weight, line)
        for t, weight in self.arc_list(f"place {p!r}", inputs=False):
            self.transitions.setdefault(t, None)
            self.add_arc(p, t, weight, line)

    def decl_lb(self, line: int) -> None:
        self.take_name("a node")
        self.take_name("a label")
        self.report.add("{n} labels set aside", f"line {line}: lb label set aside")

    def decl_pr(self, line: int) -> None:
        while self.peek() is not None and not self.is_keyword_start():
            self.pos += 1
        self.report.add("priorities set aside", f"line {line}: priority declaration set aside")

    def decl_nt(self, line: int) -> None:
        while self.peek() is not None and not self.is_keyword_start():
            self.pos += 1
        self.report.add("{n} notes set aside", f"line {line}: note set aside")

    def label(self) -> None:
        token = self.peek()
        if token is not None and token[0] == "colon":
            self.pos += 1
            self.take_name("a label")

    def arc_list(self, what: str, *, inputs: bool) -> list[tuple[str, int]]:
        """``name{arc}`` items up to ``->`` (inputs) or to the next declaration (outputs)."""
        out: list[tuple[str, int]] = []
        while True:
            token = self.peek()
            if token is None or self.is_keyword_start():
                if inputs and out:
                    raise self.error(f"{what}: arcs without '->'")
                return out
            if token[0] == "arrow":
                if not inputs:
                    raise self.error(f"{what}: a second '->'")
                self.pos += 1
                return out
            name = self.take_name(f"an arc's node in {what}")
            out.append((name, self.arc_weight(what, name)))

    def arc_weight(self, what: str, name: str) -> int:
        token = self.peek()
        if token is None or token[0] != "arc":
            return 1
        self.pos += 1
        weight_token = self.peek()
        if weight_token is None or weight_token[0] != "word" or not re.match(r"^\d+[KM]?$", weight_token[1]):
            raise self.error(f"{what}: arc {name!r}{token[1]} lacks a weight")
        self.pos += 1
        if token[1] != "*":
            kind = {"?": "test", "?-": "inhibitor", "!": "stopwatch", "!-": "stopwatch-inhibitor"}[token[1]]
            article = "an" if kind[0] in "aeiou" else "a"
            raise self.error(f"{what}: the arc {name}{token[1]}{weight_token[1]} is {article} {kind} arc; only normal "
                             "arcs are Place/Transition arcs")
        return _count(weight_token[1])

    def add_arc(self, source: str, target: str, weight: int, line: int) -> None:
        if weight < 1:
            raise self.error(f"arc {source} -> {target} has weight {weight}; it must be at least 1", line)
        self.arcs[(source, target)] = self.arcs.get((source, target), 0) + weight

    def build(self) -> PetriNet:
        for (source, target) in self.arcs:
            place = target if source in self.transitions else source
            self.places.setdefault(place, 0)
        clash = set(self.places) & set(self.transitions)
        if clash:
            raise self.error(f"{sorted(clash)[0]!r} is declared both as a place and as a transition", None)
        net = PetriNet(self.name, id=self.name or "net")
        for p, tokens in self.places.items():
            net.add_place(p, tokens)
        for t in self.transitions:
            net.add_transition(t)
        for (source, target), weight in self.arcs.items():
            net.add_arc(source, target, weight)
        return net


def loads_tina(text: str, *, path: str | None = None) -> tuple[PetriNet, ReadReport]:
    """``(net, report)`` of a TINA ``.net`` text; a :class:`PNMLError` names the line of a problem."""
    return _read(text, path)


def _read(text: str, path: str | None) -> tuple[PetriNet, ReadReport]:
    reader = _TinaReader(text, path)
    return reader.read(), reader.report


def load_tina(path: str | os.PathLike[str]) -> tuple[PetriNet, ReadReport]:
    """``(net, report)`` of a TINA ``.net`` file."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise PNMLError(f"cannot read TINA .net file: {exc}", path=os.fspath(path)) from None
    return _read(text, os.fspath(path))
