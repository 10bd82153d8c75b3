"""The MCC's Philosophers-PT-N net built in code (the contest ships N up to 10,000; this repository none past 100).

``philosophers_net(n)`` has the contest model's places (Think, Fork, Catch1, Catch2, Eat
per philosopher), transitions (FF1a, FF1b, FF2a, FF2b, End) and arcs; philosopher ``i``
shares fork ``i - 1`` (``n`` for the first) with the left neighbour. Its reachable set has
3**n - ... markings; the oracle counts of N = 5, 10, 100 are reproduced by the tests of
the symbolic engine through the shipped files. Run as a script to write a PNML file:
``python analysis/philosophers.py 1000 out.pnml``.
"""

from __future__ import annotations

import sys

from petri_imitation.petrinet import PetriNet


def philosophers_net(n: int) -> PetriNet:
    """Philosophers-PT-``n``: 5n places, 5n transitions, 16n arcs, every philosopher thinking."""
    net = PetriNet(f"Philosophers-PT-{n:06d}")
    for i in range(1, n + 1):
        net.add_place(f"Think_{i}", tokens=1)
        net.add_place(f"Fork_{i}", tokens=1)
        for kind in ("Catch1", "Catch2", "Eat"):
            net.add_place(f"{kind}_{i}")
    for i in range(1, n + 1):
        left = f"Fork_{n if i == 1 else i - 1}"
        own = f"Fork_{i}"
        arcs = {
            f"FF1a_{i}": ([left, f"Think_{i}"], [f"Catch1_{i}"]),
            f"FF1b_{i}": ([own, f"Think_{i}"], [f"Catch2_{i}"]),
            f"FF2a_{i}": ([own, f"Catch1_{i}"], [f"Eat_{i}"]),
            f"FF2b_{i}": ([left, f"Catch2_{i}"], [f"Eat_{i}"]),
            f"End_{i}": ([f"Eat_{i}"], [own, f"Think_{i}", left]),
        }
        for t, (pre, post) in arcs.items():
            net.add_transition(t)
            for p in pre:
                net.add_arc(p, t)
            for p in post:
                net.add_arc(t, p)
    return net


if __name__ == "__main__":
    from petri_imitation.pnml import dump

    dump(philosophers_net(int(sys.argv[1])), sys.argv[2])
