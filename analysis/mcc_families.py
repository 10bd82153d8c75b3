"""Three MCC model families built in code, for sizes the repository does not ship.

- ``dekker_net(n)``: Dekker-PT-N, ``n`` processes, each with places ``p0``, ``p1``,
  ``p3`` (idle, trying, critical) and a flag (``flag_0``/``flag_1``); transitions
  ``try``, ``withdraw_i_j`` (back off while ``j`` wants in), ``enter`` (every other flag
  down, read) and ``exit``. The contest's N = 10 file names one place ``p34`` instead of
  ``p3_4``; otherwise the structure is the same arc for arc (tests/analysis/test_mcc_families.py).
- ``token_ring_net(n)``: TokenRing-PT-N, Dijkstra's self-stabilising ring of ``n + 1``
  machines with values 0..n (places ``State_i_v``); machine 0 steps when its value equals
  its left neighbour's (``MainProcess_v``), machine ``i > 0`` copies its neighbour's value
  when they differ (``OtherProcess_i_x_y``). Each machine starts at its own index.
- ``shared_memory_net(n)``: SharedMemory-PT-N, ``n`` processors, each with its own memory,
  sharing one bus to reach the others' memories.

Run as a script to write a PNML file: ``python analysis/mcc_families.py token_ring 10 out.pnml``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from petri_imitation.petrinet import PetriNet


def _transition(net: PetriNet, tid: str, pre: list[str], post: list[str]) -> None:
    net.add_transition(tid)
    for p in pre:
        net.add_arc(p, tid)
    for p in post:
        net.add_arc(tid, p)


def dekker_net(n: int) -> PetriNet:
    """Dekker-PT-``n``: 5n places, n(n + 2) transitions, every process idle with its flag down."""
    net = PetriNet(f"Dekker-PT-{n:03d}")
    for i in range(n):
        net.add_place(f"flag_0_{i}", tokens=1)
        net.add_place(f"flag_1_{i}")
    for i in range(n):
        net.add_place(f"p0_{i}", tokens=1)
        net.add_place(f"p1_{i}")
        net.add_place(f"p3_{i}")
    for i in range(n):
        _transition(net, f"try_{i}", [f"flag_0_{i}", f"p0_{i}"], [f"flag_1_{i}", f"p1_{i}"])
        for j in range(n):
            if j != i:
                _transition(net, f"withdraw_{i}_{j}", [f"flag_1_{i}", f"flag_1_{j}", f"p1_{i}"],
                            [f"flag_0_{i}", f"flag_1_{j}", f"p0_{i}"])
        others = [f"flag_0_{j}" for j in range(n) if j != i]
        _transition(net, f"enter_{i}", [*others, f"p1_{i}"], [*others, f"p3_{i}"])
        _transition(net, f"exit_{i}", [f"flag_1_{i}", f"p3_{i}"], [f"flag_0_{i}", f"p0_{i}"])
    return net


def token_ring_net(n: int) -> PetriNet:
    """TokenRing-PT-``n``: (n + 1)**2 places, n(n + 1)n + n + 1 transitions."""
    net = PetriNet(f"TokenRing-PT-{n:03d}")
    size = n + 1
    for i in range(size):
        for v in range(size):
            net.add_place(f"State_{i}_{v}", tokens=int(v == i))
    for v in range(size):
        _transition(net, f"MainProcess_{v}", [f"State_0_{v}", f"State_{n}_{v}"],
                    [f"State_0_{(v + 1) % size}", f"State_{n}_{v}"])
    for i in range(1, size):
        for x in range(size):
            for y in range(size):
                if x != y:
                    _transition(net, f"OtherProcess_{i}_{x}_{y}", [f"State_{i}_{x}", f"State_{i - 1}_{y}"],
                                [f"State_{i}_{y}", f"State_{i - 1}_{y}"])
    return net


def shared_memory_net(n: int) -> PetriNet:
    """SharedMemory-PT-``n``: n**2 + 4n + 1 places, 2n**2 + 3n transitions, every processor active."""
    net = PetriNet(f"SharedMemory-PT-{n:06d}")
    net.add_place("Ext_Bus", tokens=1)
    for i in range(1, n + 1):
        for kind, tokens in (("Memory", 1), ("Active", 1), ("Queue", 0), ("OwnMemAcc", 0)):
            net.add_place(f"{kind}_{i}", tokens=tokens)
        for j in range(1, n + 1):
            if j != i:
                net.add_place(f"Ext_Mem_Acc_{i}_{j}")
    for i in range(1, n + 1):
        _transition(net, f"Begin_Own_Acc_{i}", [f"Active_{i}"], [f"OwnMemAcc_{i}"])
        _transition(net, f"End_Own_Acc_{i}_{i}", [f"OwnMemAcc_{i}", f"Memory_{i}"], [f"Memory_{i}", f"Active_{i}"])
        _transition(net, f"Req_Ext_Acc_{i}", [f"Active_{i}"], [f"Queue_{i}"])
        for j in range(1, n + 1):
            if j != i:
                _transition(net, f"Begin_Ext_Acc_{i}_{j}", ["Ext_Bus", f"Memory_{j}", f"Queue_{i}"],
                            [f"Ext_Mem_Acc_{i}_{j}"])
                _transition(net, f"End_Ext_Acc_{i}_{j}", [f"Ext_Mem_Acc_{i}_{j}"],
                            [f"Active_{i}", f"Memory_{j}", "Ext_Bus"])
    return net


FAMILIES: dict[str, Callable[[int], PetriNet]] = {
    "dekker": dekker_net, "token_ring": token_ring_net, "shared_memory": shared_memory_net,
}


if __name__ == "__main__":
    from petri_imitation.pnml import dump

    dump(FAMILIES[sys.argv[1]](int(sys.argv[2])), sys.argv[3])
