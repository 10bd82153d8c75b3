"""The transitions that can fire on a cycle of the reachability graph, over-approximated by one LP or a few.

The firing counts of a cycle form a T-semiflow: ``C x = 0`` with ``x >= 0``, ``x != 0``
(``C`` the incidence matrix). So a transition in the support of no T-semiflow fires on
no cycle, and a net without T-semiflows has an acyclic reachability graph (every path
ends). The support of all T-semiflows is found by LPs over ``0 <= x <= 1``, each
maximising the transitions not yet covered; past :data:`MAX_LPS` of them, or when the
solver fails, every transition is kept (a superset is always sound for the callers).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...petrinet.net import PetriNet

__all__ = ["cycle_transitions", "MAX_LPS"]

#: LPs solved at most; past them every transition not yet covered is kept.
MAX_LPS = 16

#: An LP optimum at least this large covers a transition (an integral semiflow scaled to 0..1 gives >= 1).
_COVERS = 1e-6


def cycle_transitions(net: PetriNet) -> frozenset[int]:
    """Indices of the transitions in the support of some T-semiflow (a superset of those on cycles)."""
    from scipy.sparse import coo_matrix

    from ..lp import linprog

    n = net.n_transitions
    rows: list[int] = []
    cols: list[int] = []
    values: list[int] = []
    for t, (_, changes) in enumerate(net.firing_table()):
        for p, d in changes:
            if d:
                rows.append(p)
                cols.append(t)
                values.append(d)
    c: Any = coo_matrix((np.asarray(values, dtype=float), (np.asarray(rows, dtype=np.int64),
                                                          np.asarray(cols, dtype=np.int64))),
                        shape=(net.n_places, n)).tocsr()
    covered = np.zeros(n, dtype=bool)
    for _ in range(MAX_LPS):
        objective = np.where(covered, 0.0, -1.0)
        if not objective.any():
            break
        result = linprog(objective, A_eq=c, b_eq=np.zeros(net.n_places), bounds=(0, 1), method="highs")
        if result.status != 0 or result.fun is None or result.x is None:
            return frozenset(range(n))
        if -float(result.fun) < _COVERS:
            return frozenset(np.flatnonzero(covered).tolist())
        covered |= np.asarray(result.x) > _COVERS
    else:
        return frozenset(range(n))
    return frozenset(np.flatnonzero(covered).tolist())
