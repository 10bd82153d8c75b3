"""Large PNML files load in time linear in their size, and completely."""

from __future__ import annotations

import time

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


def cpu_seconds_to_load(text: str) -> float:
    best = float("inf")
    for _ in range(2):
        start = time.process_time()
        net = loads(text)
        best = min(best, time.process_time() - start)
    assert len(net.arcs) == text.count("<arc ")
    return best


def test_loading_time_grows_linearly():
    small, large = chain_text(2_000), chain_text(16_000)  # 8 times the arcs
    ratio = cpu_seconds_to_load(large) / cpu_seconds_to_load(small)
    # linear work gives about 8; a scan per element (quadratic) gave 64 and more. CPU time, best of two.
    assert ratio < 24, ratio


def test_a_large_file_loads_completely():
    net = loads(chain_text(10_000))
    assert (net.n_places, net.n_transitions, len(net.arcs)) == (5_000, 5_000, 10_000)
    assert net.place("p4999").meta["pnml"]["graphics"] == {"position": (1.0, 2.0)}
    assert net.arc("t4999", "p0").id == "b4999" and net.place("p5").name == "p5"
