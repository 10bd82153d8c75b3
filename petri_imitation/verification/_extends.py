"""Does every P-semiflow of a net extend to one of its extension? Decided without listing them.

The P-semiflows of the old net form the cone ``K = {y >= 0 : C_old y = 0}`` (C is T x P). A
semiflow ``y`` of the old net extends when some ``z >= 0`` on the new places makes ``(y, z)`` a
P-semiflow of the new net: ``C_new[:, old] y + C_new[:, added] z = 0``. The ``y`` that extend
form a cone too, the projection ``E`` of the new net's semiflow cone onto the old places, and
the question is whether ``K`` lies in ``E``.

Blocks-world plans have too many minimal semiflows to list (tens of thousands), but an
extension adds few places. So ``z`` is eliminated instead (Gauss on the equations that hold
it, Fourier-Motzkin on the inequalities that remain): ``E`` becomes ``y >= 0`` and a list of
linear equations and inequalities on ``y``. Each one that the old net's equations do not
already imply is checked on ``K`` by a linear program (``min a.y`` over ``K`` with the sum of
``y`` at 1); a negative minimum gives a semiflow of the old net that does not extend, the
witness. Exact: it decides the check whatever the number of semiflows, and only says
"undecided" when the elimination would keep more than ``max_rows`` rows or an LP fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..petrinet.net import PetriNet

__all__ = ["Extends", "semiflows_extend"]

#: An LP value below minus this is a violation; above it, the check holds.
_TOLERANCE = 1e-7


@dataclass(frozen=True)
class Extends:
    """The verdict: ``held`` True / False / None, a ``detail``, and for False a ``witness``
    semiflow of the old net (place -> weight) that no semiflow of the new net extends."""

    held: bool | None
    detail: str
    witness: dict[str, int] | None = None


class _TooMany(Exception):
    pass


def _normalise(row: np.ndarray) -> np.ndarray:
    g = math.gcd(*(int(v) for v in row))
    return row // g if g > 1 else row


def _nonzero(row: np.ndarray) -> int:
    return sum(1 for v in row if v)


def _eliminate(eqs: list[np.ndarray], ges: list[np.ndarray], column: int, max_rows: int,
               ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The system without variable ``column``: rows ``r`` meaning ``r.x = 0`` (``eqs``) or ``r.x >= 0`` (``ges``)."""
    pivot = min((r for r in eqs if r[column]), key=_nonzero, default=None)
    if pivot is not None:  # the variable is fixed by an equation: substitute it everywhere
        a = int(pivot[column])
        sign = 1 if a > 0 else -1

        def sub(r: np.ndarray) -> np.ndarray:
            return _normalise(abs(a) * r - sign * int(r[column]) * pivot) if r[column] else r

        return [sub(r) for r in eqs if r is not pivot], [sub(r) for r in ges]
    pos = [r for r in ges if r[column] > 0]
    neg = [r for r in ges if r[column] < 0]
    rest = [r for r in ges if not r[column]]
    if neg and len(rest) + len(pos) * len(neg) > max_rows:
        raise _TooMany
    combined = [_normalise(int(-n[column]) * p + int(p[column]) * n) for p in pos for n in neg]
    return eqs, rest + combined


def _unique(rows: list[np.ndarray]) -> list[np.ndarray]:
    seen: dict[tuple[int, ...], np.ndarray] = {}
    for r in rows:
        if _nonzero(r):
            seen.setdefault(tuple(int(v) for v in r), r)
    return list(seen.values())


def _projection(old: PetriNet, new: PetriNet, max_rows: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """``E`` as equations and inequalities on the old places (see the module docstring)."""
    old_cols = [new.place_index(p) for p in old.place_ids]
    added = [i for i, p in enumerate(new.place_ids) if p not in old.places]
    c = np.asarray(new.incidence_matrix, dtype=object)  # T x P; Python ints: no overflow
    order = old_cols + added
    eqs = [np.array([int(v) for v in row[order]], dtype=object) for row in c]
    n_old = len(old_cols)
    ges = []
    for j in range(len(added)):
        unit = np.zeros(len(order), dtype=object)
        unit[n_old + j] = 1
        ges.append(unit)
    for j in range(len(added)):
        eqs, ges = _eliminate(eqs, ges, n_old + j, max_rows)
        eqs, ges = _unique(eqs), _unique(ges)
        if len(eqs) + len(ges) > max_rows:
            raise _TooMany
    return [r[:n_old] for r in eqs], [r[:n_old] for r in ges]


def _implied(rows: list[np.ndarray], c_old: np.ndarray) -> np.ndarray:
    """Per row: it is a combination of the old net's transition rows (so 0 on every old semiflow)."""
    if not rows:
        return np.zeros(0, dtype=bool)
    a = np.array(rows, dtype=float)
    if not c_old.size:
        return np.asarray(~a.any(axis=1), dtype=bool)
    x, *_ = np.linalg.lstsq(c_old.T.astype(float), a.T, rcond=None)
    return np.asarray(np.all(np.abs(c_old.T.astype(float) @ x - a.T) < 1e-9 * (1 + np.abs(a.T)), axis=0), dtype=bool)


def _lowest(a: np.ndarray, c_old: np.ndarray) -> tuple[float, np.ndarray] | None:
    """min ``a.y`` over the old semiflows with the sum of ``y`` at 1 (None: the cone is only 0)."""
    from ..analysis.lp import linprog

    n = c_old.shape[1]
    a_eq = np.vstack([c_old.astype(float), np.ones((1, n))]) if c_old.size else np.ones((1, n))
    b_eq = np.zeros(a_eq.shape[0])
    b_eq[-1] = 1.0
    res = linprog(a.astype(float), A_eq=a_eq, b_eq=b_eq, bounds=(0, None), method="highs")
    if res.status == 2:  # infeasible: no semiflow at all
        return None
    if res.status != 0 or res.fun is None:
        raise RuntimeError(res.message)
    return float(res.fun), np.asarray(res.x)


def _integer(y: np.ndarray, old: PetriNet, c_old: np.ndarray) -> dict[str, int] | None:
    """The LP's semiflow as integers, checked exactly (None when rounding loses it)."""
    for denom in (12, 840, 100_000, 10_000_000):
        fr = [Fraction(max(float(v), 0.0)).limit_denominator(denom) for v in y]
        lcm = math.lcm(*(f.denominator for f in fr))
        ints = [int(f * lcm) for f in fr]
        g = math.gcd(*ints)
        if not g:
            continue
        ints = [v // g for v in ints]
        if not any(np.asarray(c_old, dtype=object) @ np.array(ints, dtype=object)):
            return {p: v for p, v in zip(old.place_ids, ints, strict=True) if v}
    return None


def semiflows_extend(old: PetriNet, new: PetriNet, *, max_rows: int = 20_000) -> Extends:
    """Whether every P-semiflow of ``old`` is the restriction of one of ``new`` (see the module docstring).

    ``new`` must have every place of ``old``. The values at the initial markings are not
    compared here: with the new places empty at the start they agree by themselves.
    """
    try:
        eqs, ges = _projection(old, new, max_rows)
    except _TooMany:
        return Extends(None, f"eliminating the {len(new.place_ids) - len(old.place_ids)} new places' weights "
                       f"would keep more than {max_rows:,} constraints")
    c_old = np.asarray(old.incidence_matrix, dtype=np.int64)
    todo = [(r, s) for r, done in zip(eqs, _implied(eqs, c_old), strict=True) if not done for s in (1, -1)]
    todo += [(r, 1) for r in ges if any(v < 0 for v in r)]  # a row without a negative weight holds on y >= 0
    for row, sign in todo:
        try:
            found = _lowest(sign * row, c_old)
        except RuntimeError as exc:
            return Extends(None, f"a linear program on the old net's semiflows failed: {exc}")
        if found is None:
            return Extends(True, "the old net has no P-semiflow")
        value, y = found
        if value < -_TOLERANCE:
            flow = _integer(y, old, c_old)
            if flow is None:
                return Extends(None, "a linear program found a P-semiflow of the old net that does not extend, "
                               "but no exact integer one near it")
            return Extends(False, "a P-semiflow of the old net that no P-semiflow of the new net extends", flow)
    added = len(new.place_ids) - len(old.place_ids)
    return Extends(True, f"every P-semiflow of the old net extends to the new net (the weights of its {added} "
                   f"new places eliminated; {len(todo)} linear programs on the old net's semiflows)")
