"""The state equation ``m = m0 + C^T x`` as a necessary condition for reachability.

If a firing sequence ``sigma`` leads from ``m0`` to ``m``, its Parikh vector ``x``
(how often each transition fires) is a non-negative integer solution of
``m = m0 + C^T x`` (C is the engine's T x P incidence matrix). So *no* solution
proves that ``m`` (or every marking of a goal) is unreachable, for bounded and
unbounded nets alike. A solution proves nothing by itself: ``x`` need not be
fireable in any order (self-loops and empty siphons are invisible to ``C``).

Integer solutions come from ``scipy.optimize.milp`` (HiGHS branch and bound), the
real relaxation from ``scipy.optimize.linprog``. Integer answers are verified
exactly before they are returned (``verified``). The solvers work in floating point,
so their "infeasible" is never taken as a proof: it is accepted only with a Farkas
certificate checked in exact rational arithmetic (``u >= 0`` on the inequalities, free
on the equalities, ``A^T u >= 0`` and ``b . u < 0``: then even the real relaxation has
no solution). An infeasibility the certificate does not confirm (an integrality gap,
a rounding error on huge weights, a solver failure) proves nothing: the answer is then
``feasible=True`` with ``status="unproved"`` and callers explore instead.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..petrinet.net import MarkingLike, PetriNet
from ._quiet import native_stdout_to_stderr
from .errors import AnalysisError
from .goals import Goal, GoalLike, as_goal

#: Goal atoms ``(place index, count)`` of one kind (``m(p) <= k``, ``>= k`` or ``= k``).
_Atoms = list[tuple[int, int]]

__all__ = ["StateEquationResult", "state_equation", "StateEquationModel", "farkas_certificate"]

#: More ``!=`` atoms than this are not split into disjunctions (2**k systems); they are dropped
#: from the relaxation, which stays sound (fewer constraints) but weaker.
MAX_DISJUNCTIONS = 8


@dataclass(frozen=True)
class StateEquationResult:
    """Answer of :func:`state_equation`.

    Attributes
    ----------
    feasible : bool
        A non-negative (integer, unless ``integer=False``) solution exists. False is a
        proof that the goal is unreachable from the start marking.
    x : dict or None
        ``{transition_id: count}`` of a solution minimising ``sum(costs * x)`` (only
        positive counts); floats for the real relaxation.
    marking : tuple or None
        ``m0 + C^T x`` for that solution.
    objective : float or None
        ``sum(costs * x)``: a lower bound on the cost (default: length) of any firing
        sequence reaching the goal.
    integer : bool
    verified : bool
        The integer solution was checked exactly (always True for integer answers
        that are returned; False for the real relaxation).
    status : str
        ``"optimal"``, ``"infeasible"`` (certified exactly), ``"time_limit"`` or
        ``"unproved"`` (the solver found no solution but no exact certificate confirms it,
        or it failed); with the last two ``feasible`` is True because nothing was proved.
    """

    feasible: bool
    x: dict | None
    marking: tuple | None
    objective: float | None
    integer: bool
    verified: bool
    status: str

    def __bool__(self) -> bool:
        return self.feasible


class StateEquationModel:
    """The state-equation constraints of one net and goal, reusable from many start markings.

    Variables are the firing counts ``x`` (n_transitions). For start marking ``m0``:
    ``m0 + C^T x >= 0``, ``<= K`` for places with a capacity, and each goal atom on
    ``m0 + C^T x``. ``!=`` atoms are split into ``<`` / ``>`` alternatives (at most
    :data:`MAX_DISJUNCTIONS` of them; beyond, dropped).
    """

    def __init__(self, net: PetriNet, goal: GoalLike, costs: np.ndarray | None = None) -> None:
        self.net = net
        self.goal: Goal = as_goal(net, goal)
        if not self.goal.linear:
            raise AnalysisError("the state equation needs a linear goal, not a callable predicate")
        self.ct_int = net.incidence_matrix.T.astype(object)  # P x T, Python ints (exact)
        self.ct = net.incidence_matrix.T.astype(float)  # P x T
        n_t = net.n_transitions
        self.costs = np.ones(n_t) if costs is None else np.asarray(costs, dtype=float)
        caps = net.capacities
        self.capped = [i for i, k in enumerate(caps) if k is not None]
        self.cap_values = np.array([caps[i] for i in self.capped], dtype=object)
        eq: list[tuple[int, int]] = []
        ub: list[tuple[int, int]] = []  # m(p) <= k
        lb: list[tuple[int, int]] = []  # m(p) >= k
        ne: list[tuple[int, int]] = []
        for i, op, k in self.goal.atoms:
            if op == "=":
                eq.append((i, k))
            elif op == "<=":
                ub.append((i, k))
            elif op == "<":
                ub.append((i, k - 1))
            elif op == ">=":
                lb.append((i, k))
            elif op == ">":
                lb.append((i, k + 1))
            else:
                ne.append((i, k))
        self.eq, self.ub, self.lb = eq, ub, lb
        self.ne = ne if len(ne) <= MAX_DISJUNCTIONS else []

    def _branches(self) -> Iterator[tuple[_Atoms, _Atoms]]:
        """The (upper, lower) bound lists of each alternative of the ``!=`` atoms."""
        for choice in itertools.product((0, 1), repeat=len(self.ne)):
            ub, lb = list(self.ub), list(self.lb)
            for (i, k), c in zip(self.ne, choice, strict=True):
                (ub.append((i, k - 1)) if c == 0 else lb.append((i, k + 1)))
            yield ub, lb

    def _system(
        self, m0: np.ndarray, ub: _Atoms, lb: _Atoms,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, np.ndarray | None]:
        """``(A_ub, b_ub, A_eq, b_eq)`` on ``x`` for start ``m0`` and one branch's bounds, exact
        (object arrays of Python ints; ``m0`` an object array too)."""
        ct = self.ct_int
        a_ub = [-ct]
        b_ub = [m0]  # -C^T x <= m0
        if self.capped:
            a_ub.append(ct[self.capped])
            b_ub.append(self.cap_values - m0[self.capped])
        for i, k in ub:
            a_ub.append(ct[i:i + 1])
            b_ub.append(np.array([k - m0[i]], dtype=object))
        for i, k in lb:
            a_ub.append(-ct[i:i + 1])
            b_ub.append(np.array([m0[i] - k], dtype=object))
        a_eq = ct[[i for i, _ in self.eq]] if self.eq else None
        b_eq = np.array([k - m0[i] for i, k in self.eq], dtype=object) if self.eq else None
        return np.vstack(a_ub), np.concatenate(b_ub), a_eq, b_eq

    def _holds_at(self, start: tuple[int, ...], ub: _Atoms, lb: _Atoms) -> bool:
        """Without transitions: whether ``start`` itself satisfies the goal on this branch."""
        ok = self.goal.matches(start) if not self.ne else True
        return (ok and all(start[i] <= k for i, k in ub) and all(start[i] >= k for i, k in lb)
                and all(start[i] == k for i, k in self.eq))

    @native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
    def _branch_optimum(
        self, m0: np.ndarray, ub: _Atoms, lb: _Atoms, integer: bool, time_limit: float | None,
    ) -> tuple[str, float | None, np.ndarray | None]:
        """``(status, objective, x)`` of one branch: "optimal", "infeasible" (certified),
        "unproved" or "time_limit"."""
        from scipy.optimize import Bounds, LinearConstraint

        from .lp import linprog, milp

        n_t = self.net.n_transitions
        exact = self._system(m0, ub, lb)
        a_ub, b_ub = exact[0].astype(float), exact[1].astype(float)
        a_eq = None if exact[2] is None else exact[2].astype(float)
        b_eq = None if exact[3] is None else exact[3].astype(float)
        if not integer:
            lp = linprog(self.costs, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq,
                         bounds=[(0, None)] * n_t, method="highs")
            if lp.status == 3:
                raise AnalysisError("state equation LP unbounded (negative costs?)")
            if lp.status != 0 or lp.x is None or lp.fun is None:
                return ("infeasible" if farkas_certificate(*exact) else "unproved"), None, None
            return "optimal", float(lp.fun), lp.x
        cons = [LinearConstraint(a_ub, -np.inf, b_ub)]
        if a_eq is not None and b_eq is not None:
            cons.append(LinearConstraint(a_eq, b_eq, b_eq))
        res = milp(self.costs, constraints=cons, integrality=np.ones(n_t, dtype=np.int64),
                   bounds=Bounds(0, np.inf), options=None if time_limit is None else {"time_limit": time_limit})
        if res.x is not None and res.fun is not None:
            return "optimal", float(res.fun), res.x
        if res.status == 1:  # time or node limit before any solution: nothing proved
            return "time_limit", None, None
        # infeasible, or the solver failed: a proof only with an exact certificate
        return ("infeasible" if farkas_certificate(*exact) else "unproved"), None, None

    def solve(self, start: tuple[int, ...], *, integer: bool = True,
              time_limit: float | None = None) -> StateEquationResult:
        """Solve from the start marking ``start`` (token tuple)."""
        m0 = np.array([int(v) for v in start], dtype=object)
        best: tuple[float, np.ndarray] | None = None
        status = "infeasible"
        for ub, lb in self._branches():
            if self.net.n_transitions == 0:
                if self._holds_at(start, ub, lb):
                    return StateEquationResult(True, {}, tuple(start), 0.0, integer, integer, "optimal")
                continue
            branch_status, fun, x = self._branch_optimum(m0, ub, lb, integer, time_limit)
            if branch_status in ("time_limit", "unproved") and status != "time_limit":
                status = branch_status
            if fun is not None and x is not None and (best is None or fun < best[0] - 1e-9):
                best = (fun, x)
        if best is None:
            return StateEquationResult(status != "infeasible", None, None, None, integer, False, status)
        return self._result(start, m0, best[0], best[1], integer)

    def _result(self, start: tuple[int, ...], m0: np.ndarray, fun: float, x: np.ndarray,
                integer: bool) -> StateEquationResult:
        """The feasible result of the optimum ``x`` (an integer one is replayed on the net to verify it)."""
        ids = self.net.transition_ids
        n_t = self.net.n_transitions
        if integer:
            xi = [int(round(v)) for v in x]
            c = self.net.incidence_matrix
            m = tuple(int(start[p]) + sum(int(c[t, p]) * xi[t] for t in range(n_t) if xi[t])
                      for p in range(len(start)))
            caps = self.net.capacities
            verified = (all(v >= 0 for v in m) and self.goal.matches(m)
                        and all(k is None or v <= k for v, k in zip(m, caps, strict=True)))
            counts = {ids[t]: v for t, v in enumerate(xi) if v}
            return StateEquationResult(True, counts, m, fun, True, verified, "optimal")
        real = {ids[t]: float(v) for t, v in enumerate(x) if v > 1e-9}
        m_real = tuple(float(v) for v in m0.astype(float) + self.ct @ x)
        return StateEquationResult(True, real, m_real, fun, False, False, "optimal")

    def lower_bound(self, start: tuple[int, ...]) -> float | None:
        """The LP relaxation's optimum from ``start`` (None: certified infeasible, the goal is
        unreachable; 0.0 when the solver gave no optimum and no certificate)."""
        r = self.solve(start, integer=False)
        if not r.feasible:
            return None
        return 0.0 if r.objective is None else r.objective


def _rationals(values: np.ndarray, denominators: tuple[int, ...] = (1, 12, 840, 10**6, 10**12)) -> Iterator[list]:
    """Candidate exact rational vectors near ``values`` (floats), coarse denominators first."""
    for d in denominators:
        yield [Fraction(float(v)).limit_denominator(d) for v in values]


def _scaled(fr: list) -> list[int]:
    """Integers proportional to the rationals ``fr`` (times the lcm of their denominators)."""
    lcm = 1
    for f in fr:
        lcm = lcm * f.denominator // math.gcd(lcm, f.denominator)
    return [int(f * lcm) for f in fr]


@native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
def farkas_certificate(
    a_ub: np.ndarray, b_ub: np.ndarray, a_eq: np.ndarray | None = None, b_eq: np.ndarray | None = None,
) -> list[int] | None:
    """An exact proof that ``{x >= 0 : A_ub x <= b_ub, A_eq x = b_eq}`` is empty, or None.

    The arrays hold Python ints (object dtype). A dual ray is found by a floating-point LP
    (minimise ``b . u`` over ``A^T u >= 0``, ``0 <= u_ub <= 1``, ``-1 <= u_eq <= 1``), turned
    into rationals and then *checked exactly*: ``u_ub >= 0``, ``A_ub^T u_ub + A_eq^T u_eq >= 0``
    and ``b_ub . u_ub + b_eq . u_eq < 0``. Returns ``u`` scaled to integers (inequality
    multipliers first), None when no checked certificate was found (nothing is proved).

    Examples
    --------
    >>> a = np.array([[1], [-1]], dtype=object); b = np.array([1, -2], dtype=object)  # x <= 1, x >= 2
    >>> farkas_certificate(a, b)
    [1, 1]
    >>> farkas_certificate(a, np.array([2, -1], dtype=object)) is None  # 1 <= x <= 2 is not empty
    True
    """
    from .lp import linprog

    a = a_ub if a_eq is None else np.vstack([a_ub, a_eq])
    b = b_ub if b_eq is None else np.concatenate([b_ub, b_eq])
    n_ub = a_ub.shape[0]
    if a.shape[0] == 0:
        return None
    bounds = [(0, 1)] * n_ub + [(-1, 1)] * (a.shape[0] - n_ub)
    try:
        res = linprog(b.astype(float), A_ub=-a.T.astype(float), b_ub=np.zeros(a.shape[1]),
                      bounds=bounds, method="highs")
    except (ValueError, OverflowError):
        return None
    if res.status != 0 or res.x is None or res.fun is None or res.fun >= 0:
        return None
    for fr in _rationals(res.x):
        u = _scaled(fr)
        if any(v < 0 for v in u[:n_ub]):
            continue
        nz = [i for i, v in enumerate(u) if v]
        if not nz:
            continue
        combo = a[nz].T.dot(np.array([u[i] for i in nz], dtype=object))
        if all(v >= 0 for v in combo) and sum(int(b[i]) * u[i] for i in nz) < 0:
            return u
    return None


def state_equation(
    net: PetriNet,
    target: GoalLike,
    start: MarkingLike | None = None,
    *,
    integer: bool = True,
    costs: dict[str, float] | None = None,
    time_limit: float | None = None,
) -> StateEquationResult:
    """Solve ``target = start + C^T x`` over non-negative (integer) firing counts ``x``.

    Parameters
    ----------
    net : PetriNet
    target : goal-like
        An exact marking, a goal text ``"p3=1, p4>=2"``, a mapping or a :class:`Goal`
        (not a callable).
    start : marking-like, optional
        Default mu0.
    integer : bool
        Integer firing counts (MILP); False for the real relaxation (LP).
    costs : dict, optional
        ``{transition_id: cost}`` minimised (default 1 each, i.e. the length).
    time_limit : float, optional
        Seconds for the MILP; when hit, ``status="time_limit"`` and nothing is proved.

    Returns
    -------
    StateEquationResult
        ``feasible=False`` proves the target unreachable.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> net = thesis_example_net()
    >>> r = state_equation(net, (0, 0, 0, 0, 1))
    >>> r.feasible, r.x
    (True, {'t1': 1, 't2': 1, 't3': 1})
    >>> state_equation(net, "p5=2").feasible
    False
    """
    cvec = None
    if costs is not None:
        for t in costs:
            net.transition(t)
        cvec = np.array([float(costs.get(t, 1.0)) for t in net.transition_ids])
    model = StateEquationModel(net, target, cvec)
    return model.solve(net.marking(start).tokens, integer=integer, time_limit=time_limit)
