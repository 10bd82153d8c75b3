"""LoLA's Place/Transition net format (LoLA 2, ``.lola``): write and read.

The grammar (from LoLA's parser)::

    net        ::= 'PLACE' placelists 'MARKING' [marking {',' marking}] ';' transition*
    placelists ::= ([capacity] name {',' name} ';')+
    capacity   ::= 'SAFE' [NUMBER] ':'
    marking    ::= name ':' NUMBER
    transition ::= 'TRANSITION' name [fairness] 'CONSUME' [arc {',' arc}] ';' 'PRODUCE' [arc {',' arc}] ';'
    arc        ::= name ':' NUMBER
    fairness   ::= 'WEAK' 'FAIR' | 'STRONG' 'FAIR'
    name       ::= [^,;:()\\t \\n\\r{}]+ (not a keyword)

Comments are ``{ ... }`` and ``/* ... */``. A marking or an arc without ``: NUMBER``
counts 1 (``MARKING p;``, ``CONSUME p;``), as in LoLA. LoLA has no escape for names, so a
name outside the identifier alphabet is refused by the writer.

Capacities. LoLA's ``SAFE k:`` is an *assumption* about the net (the places are
k-bounded), not a firing rule, so the writer does not use it: a place ``p`` with capacity
K gets a complement place (``p__free``, holding ``K - m(p)``) that every transition
raising ``p`` by d consumes d tokens from, and every transition lowering it by d feeds,
so that LoLA explores exactly our markings (the engine's rule ``m(p) - I + O <= K``).
A comment ``{ capacity p K complement p__free }`` lets this reader fold the complement
back into a capacity (checking it is the complement); a ``SAFE k:`` written by others
is read as capacity k, which equals LoLA's meaning whenever the assumption holds.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ..files import write_text_atomic
from ..petrinet.errors import PetriNetError
from ..petrinet.net import PetriNet
from .errors import PNMLError
from .report import ReadReport

__all__ = ["dumps_lola", "dump_lola", "loads_lola", "load_lola", "LOLA_DIALECT", "LOLA_KEYWORDS"]

LOLA_DIALECT = "LoLA net"
LOLA_KEYWORDS = frozenset({"PLACE", "MARKING", "TRANSITION", "CONSUME", "PRODUCE", "SAFE", "WEAK", "STRONG",
                           "FAIR", "GUARD", "FORMULA", "AND", "OR", "NOT", "TRUE", "FALSE"})
_NAME = re.compile(r"^[^,;:()\t \n\r{}]+$")
_CAPACITY = re.compile(r"\{\s*capacity\s+(?P<place>[^\s,;:(){}]+)\s+(?P<cap>\d+)\s+complement\s+"
                       r"(?P<free>[^\s,;:(){}]+)\s*\}")
_TOKEN = re.compile(r"(?P<space>\s+)|(?P<comment>\{[^}]*\}|/\*.*?\*/)|(?P<punct>[,;:])|(?P<name>[^,;:()\t \n\r{}]+)",
                    re.DOTALL)


def _check(name: str, what: str) -> str:
    if not _NAME.match(name) or name in LOLA_KEYWORDS or "/*" in name:
        raise PNMLError(f"{what} {name!r} cannot be written as a LoLA name (no spaces, ',;:(){{}}' or keywords)")
    return name


def _complements(net: PetriNet) -> dict[str, tuple[str, int]]:
    """``{capped place: (its complement place's name, capacity)}``; names unique among the net's."""
    taken = set(net.place_ids) | set(net.transition_ids)
    out: dict[str, tuple[str, int]] = {}
    for p, cap in zip(net.place_ids, net.capacities, strict=True):
        if cap is None:
            continue
        if net.place(p).tokens > cap:
            raise PNMLError(f"place {p!r} holds {net.place(p).tokens} tokens, above its capacity {cap}")
        name = f"{p}__free"
        while name in taken:
            name += "_"
        taken.add(name)
        out[p] = (_check(name, "place"), cap)
    return out


def _arcs(net: PetriNet, t: str, complements: dict[str, tuple[str, int]]) -> tuple[dict[str, int], dict[str, int]]:
    """``(consume, produce)`` of transition ``t``, the complement places' arcs included."""
    pre, post = dict(net.preset(t)), dict(net.postset(t))
    consume, produce = dict(pre), dict(post)
    for p, (free, _cap) in complements.items():
        change = post.get(p, 0) - pre.get(p, 0)
        if change > 0:
            consume[free] = change
        elif change < 0:
            produce[free] = -change
    return consume, produce


def dumps_lola(net: PetriNet) -> str:
    """The LoLA text of ``net``: places, markings, one block per transition; capacities as complement places."""
    complements = _complements(net)
    lines = ["{ " + _comment(net.id) + " }"]
    lines += [f"{{ capacity {p} {cap} complement {free} }}" for p, (free, cap) in complements.items()]
    names = [_check(p, "place") for p in net.place_ids] + [free for free, _cap in complements.values()]
    lines += ["PLACE", f"  {', '.join(names)};"]
    marked = [f"{p}: {net.place(p).tokens}" for p in net.place_ids if net.place(p).tokens]
    marked += [f"{free}: {cap - net.place(p).tokens}" for p, (free, cap) in complements.items()
               if cap - net.place(p).tokens]
    lines.append("MARKING")
    lines.append("  " + ", ".join(marked) + ";")
    for t in net.transition_ids:
        consume, produce = _arcs(net, t, complements)
        lines.append(f"TRANSITION {_check(t, 'transition')}")
        lines.append("  CONSUME " + ", ".join(f"{p}: {w}" for p, w in consume.items()) + ";")
        lines.append("  PRODUCE " + ", ".join(f"{p}: {w}" for p, w in produce.items()) + ";")
    return "\n".join(lines) + "\n"


def _comment(text: str) -> str:
    return text.replace("{", "(").replace("}", ")")


def dump_lola(net: PetriNet, path: str | os.PathLike[str]) -> Path:
    """Write :func:`dumps_lola` of ``net`` to ``path`` atomically."""
    return write_text_atomic(path, dumps_lola(net))


class _LolaReader:
    def __init__(self, text: str, path: str | None) -> None:
        self.path = path
        self.tokens: list[tuple[str, int]] = []
        self.capacities: dict[str, tuple[int, str, int]] = {}  # complement -> (capacity, capped place, line)
        line = 1
        pos = 0
        while pos < len(text):
            match = _TOKEN.match(text, pos)
            if match is None:
                raise PNMLError(f"LoLA net: unexpected {text[pos:pos + 20]!r}", path=path, line=line)
            if match.lastgroup in ("punct", "name"):
                self.tokens.append((match.group(), line))
            elif match.lastgroup == "comment":
                directive = _CAPACITY.fullmatch(match.group())
                if directive is not None:
                    self.capacities[directive["free"]] = (int(directive["cap"]), directive["place"], line)
            line += match.group().count("\n")
            pos = match.end()
        self.pos = 0

    def error(self, reason: str) -> PNMLError:
        line = self.tokens[min(self.pos, len(self.tokens) - 1)][1] if self.tokens else None
        return PNMLError(f"LoLA net: {reason}", path=self.path, line=line)

    def peek(self) -> str | None:
        return self.tokens[self.pos][0] if self.pos < len(self.tokens) else None

    def take(self, expected: str | None = None) -> str:
        token = self.peek()
        if token is None or (expected is not None and token != expected):
            raise self.error(f"expected {expected or 'more input'}, got {token!r}")
        self.pos += 1
        return token

    def name(self, what: str) -> str:
        token = self.take()
        if token in LOLA_KEYWORDS or token in ",;:":
            raise self.error(f"expected the name of {what}, got {token!r}")
        return token

    def number(self) -> int:
        token = self.take()
        if not token.isdigit():
            raise self.error(f"expected a number, got {token!r}")
        return int(token)

    def read(self) -> PetriNet:
        net = PetriNet("net")
        self.take("PLACE")
        while self.peek() != "MARKING":
            self.place_list(net)
        self.take("MARKING")
        for p, n in self.pairs("a marked place"):
            if not net.is_place(p):
                raise self.error(f"MARKING names {p!r}, which is not a place")
            net.set_tokens(p, n)
        while self.peek() is not None:
            self.transition(net)
        return self.fold_complements(net) if self.capacities else net

    def fold_complements(self, net: PetriNet) -> PetriNet:
        """The net with each complement place (``{ capacity p K complement q }``) turned back into p's capacity."""
        folded: dict[str, int] = {}
        for free, (cap, place, line) in self.capacities.items():
            problem = self.complement_problem(net, free, cap, place)
            if problem:
                raise PNMLError(f"LoLA net: {{ capacity {place} {cap} complement {free} }}: {problem}",
                                path=self.path, line=line)
            folded[place] = cap
        out = PetriNet(net.name, id=net.id)
        for p in net.place_ids:
            if p not in self.capacities:
                out.add_place(p, tokens=net.place(p).tokens, capacity=folded.get(p, net.place(p).capacity))
        for t in net.transition_ids:
            out.add_transition(t)
            for p, w in net.preset(t).items():
                if p not in self.capacities:
                    out.add_arc(p, t, w)
            for p, w in net.postset(t).items():
                if p not in self.capacities:
                    out.add_arc(t, p, w)
        return out

    @staticmethod
    def complement_problem(net: PetriNet, free: str, cap: int, place: str) -> str:
        """Why ``free`` is not the complement of ``place`` for capacity ``cap`` ('' when it is)."""
        if not (net.is_place(free) and net.is_place(place)):
            return "names a place the net lacks"
        if net.place(free).tokens + net.place(place).tokens != cap:
            return "the two places' initial tokens do not add up to the capacity"
        for t in net.transition_ids:
            change = net.postset(t).get(place, 0) - net.preset(t).get(place, 0)
            want = (max(change, 0), max(-change, 0))
            if (net.preset(t).get(free, 0), net.postset(t).get(free, 0)) != want:
                return f"transition {t!r} does not keep the two places' sum"
        return ""

    def place_list(self, net: PetriNet) -> None:
        capacity = None
        if self.peek() == "SAFE":
            self.take()
            capacity = 1 if self.peek() == ":" else self.number()
            self.take(":")
        while True:
            net.add_place(self.name("a place"), capacity=capacity)
            if self.take() == ";":
                return
            if self.tokens[self.pos - 1][0] != ",":
                raise self.error("expected ',' or ';' in the place list")

    def pairs(self, what: str) -> list[tuple[str, int]]:
        out: list[tuple[str, int]] = []
        if self.peek() == ";":
            self.take()
            return out
        while True:
            name = self.name(what)
            if self.peek() == ":":
                self.take(":")
                out.append((name, self.number()))
            else:  # LoLA's default multiplicity
                out.append((name, 1))
            sep = self.take()
            if sep == ";":
                return out
            if sep != ",":
                raise self.error(f"expected ',' or ';', got {sep!r}")

    def transition(self, net: PetriNet) -> None:
        self.take("TRANSITION")
        t = self.name("a transition")
        net.add_transition(t)
        if self.peek() in ("WEAK", "STRONG"):
            self.take()
            self.take("FAIR")
        self.take("CONSUME")
        for p, w in self.pairs("a place"):
            self.arc(net, p, t, w)
        self.take("PRODUCE")
        for p, w in self.pairs("a place"):
            self.arc(net, t, p, w)

    def arc(self, net: PetriNet, source: str, target: str, weight: int) -> None:
        if weight == 0:
            return
        if net.has_arc(source, target):
            weight += net.weight(source, target)
            net.remove_arc(source, target)
        net.add_arc(source, target, weight)


def loads_lola(text: str, *, path: str | None = None, net_id: str | None = None) -> tuple[PetriNet, ReadReport]:
    """``(net, report)`` of a LoLA net text; ``net_id`` names the net (LoLA files carry no name)."""
    reader = _LolaReader(text, path)
    try:
        net = reader.read()
    except PNMLError:
        raise
    except PetriNetError as exc:  # engine errors (unknown place, duplicate name): named with the line
        raise reader.error(str(exc)) from None
    if net_id:
        net.id = net.name = net_id
    return net, ReadReport(path, LOLA_DIALECT)


def load_lola(path: str | os.PathLike[str]) -> tuple[PetriNet, ReadReport]:
    """``(net, report)`` of a LoLA net file (the net named after the file)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise PNMLError(f"cannot read LoLA net file: {exc}", path=os.fspath(path)) from None
    return loads_lola(text, path=os.fspath(path), net_id=Path(path).stem)
