"""Large PNML files load with work linear in their size, and completely."""

from __future__ import annotations

import sys
from types import FrameType

from petri_imitation.pnml import loads

HEAD = ('<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">'
        '<net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="pg">')
TAIL = "</page></net></pnml>"


def chain_text(n_arcs: int) -> str:
    """n_arcs / 2 places and transitions in a cycle, each node named and placed, each arc inscribed."""
    n = n_arcs // 2
    node = '<{0} id="{1}"><name><text>{1}</text></name><graphics><position x="1" y="2"/></graphics></{0}>'
    parts = [HEAD]
    parts += [node.format("place", f"p{i}") for i in range(n)]
    parts += [node.format("transition", f"t{i}") for i in range(n)]
    arc = '<arc id="{0}" source="{1}" target="{2}"><inscription><text>1</text></inscription></arc>'
    for i in range(n):
        parts.append(arc.format(f"a{i}", f"p{i}", f"t{i}"))
        parts.append(arc.format(f"b{i}", f"t{i}", f"p{(i + 1) % n}"))
    parts.append(TAIL)
    return "".join(parts)


def python_lines_to_load(text: str) -> int:
    """Python lines executed while loading ``text`` (a count of work that no machine load disturbs)."""
    executed = 0

    def tracer(frame: FrameType, event: str, arg: object) -> object:
        nonlocal executed
        if event == "line":
            executed += 1
        return tracer

    sys.settrace(tracer)
    try:
        net = loads(text)
    finally:
        sys.settrace(None)
    assert len(net.arcs) == text.count("<arc ")
    return executed


def test_loading_work_grows_linearly():
    small, large = chain_text(1_000), chain_text(8_000)  # 8 times the arcs
    ratio = python_lines_to_load(large) / python_lines_to_load(small)
    # linear work gives 8.0 (measured 7.99); a scan of the arcs per added arc (the old
    # duplicate-id check) gives 51
    assert ratio < 10, ratio


def test_a_large_file_loads_completely():
    net = loads(chain_text(10_000))
    assert (net.n_places, net.n_transitions, len(net.arcs)) == (5_000, 5_000, 10_000)
    assert net.place("p4999").meta["pnml"]["graphics"] == {"position": (1.0, 2.0)}
    assert net.arc("t4999", "p0").id == "b4999" and net.place("p5").name == "p5"
