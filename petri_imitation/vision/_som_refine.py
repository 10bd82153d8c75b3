"""The batch map's convergence phase: dead units split a grid neighbour, kept only when that lowers the error.

At the end of batch training the neighbourhood is narrow and a batch step is nearly a step of
Lloyd's k-means; it then cannot leave a local minimum where one unit holds several clusters
of samples while a unit beside it on the grid wins no sample at all (it sits at the mean of
its neighbours' samples, between them). Each trial here takes such a dead unit and the live
grid neighbour (within ``radius``) with the largest distortion (sum of its samples' distances),
puts the dead unit on that neighbour's worst-quantised sample (the LBG splitting move,
restricted to grid neighbours so that the topology is kept), runs ``steps`` batch steps at the
final neighbourhood and keeps the result only when the quantisation error (QE) on the training
data falls and ``QE / QE_start + TE`` falls too (TE: the topographic error), so a move that buys
a small QE gain with many topographic errors is refused. A pair once tried is not tried again;
the phase ends after ``trials`` moves, or after ``trials // 2`` failed ones in a row. The QE
therefore never rises.

Reference: Y. Linde, A. Buzo, R. M. Gray, "An algorithm for vector quantizer design",
IEEE Trans. Communications 28 (1980) (splitting); T. Kohonen, "Essentials of the
self-organizing map", Neural Networks 37 (2013) (the batch map).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

_TINY = 1e-12


@dataclass
class Quantised:
    """Each sample's best unit and its squared distance, shape (N,) each; ``qe`` = mean distance.

    ``te``: the share of samples whose two best units are not grid neighbours (when asked for).
    """

    winners: NDArray[np.intp]
    d2: NDArray[np.float64]
    te: float = 0.0

    @property
    def qe(self) -> float:
        return float(np.mean(np.sqrt(self.d2)))


def quantise(
    data: NDArray[np.float64],
    sq_norms: NDArray[np.float64],
    weights: NDArray[np.float64],
    adjacent: NDArray[np.bool_] | None = None,
) -> Quantised:
    """Best-matching units of ``data`` (shape (N, D), squared row norms ``sq_norms``) among ``weights`` (U, D).

    One matrix product: argmin over units of ``|w|^2 - 2 x.w``; the distance adds ``|x|^2`` back.
    With ``adjacent`` (U, U: grid neighbours) the topographic error is measured too.
    """
    score = data @ (-2.0 * weights.T)
    score += np.einsum("ij,ij->i", weights, weights)[None, :]
    rows = np.arange(len(data))
    winners = np.argmin(score, axis=1)
    d2 = np.maximum(score[rows, winners] + sq_norms, 0.0)
    if adjacent is None:
        return Quantised(winners, d2)
    score[rows, winners] = np.inf
    second = np.argmin(score, axis=1)
    return Quantised(winners, d2, float(np.mean(~adjacent[winners, second])))


def batch_step(
    data: NDArray[np.float64], winners: NDArray[np.intp], spread: NDArray[np.float64], weights: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Kohonen's batch step: each unit to the ``spread``-weighted (U, U) mean of the samples; new (U, D) weights.

    Units that no sample reaches through the neighbourhood keep their weights.
    """
    units = weights.shape[0]
    counts = np.bincount(winners, minlength=units).astype(float)
    sums = np.zeros_like(weights)
    np.add.at(sums, winners, data)
    numerator = spread @ sums
    denominator = spread @ counts
    reached = denominator > _TINY
    out = weights.copy()
    out[reached] = numerator[reached] / denominator[reached, None]
    return out


@dataclass
class Refinement:
    """The convergence phase's inputs, over U units.

    ``grid_d2`` (U, U): squared grid distances; ``adjacent`` (U, U): grid neighbours as the
    topographic error counts them; ``spread`` (U, U): the final neighbourhood; ``radius``: how
    far on the grid (grid units) a donor may be; ``trials``: moves tried at most (and half as
    many failures in a row end the phase); ``steps``:
    batch steps per move (>= 1).
    """

    grid_d2: NDArray[np.float64]
    adjacent: NDArray[np.bool_]
    spread: NDArray[np.float64]
    radius: float
    trials: int
    steps: int


def refine(
    data: NDArray[np.float64], weights: NDArray[np.float64], setting: Refinement
) -> tuple[NDArray[np.float64], int]:
    """Split live units into dead grid neighbours while that lowers the QE; returns (weights, moves kept)."""
    sq_norms = np.einsum("ij,ij->i", data, data)
    near = (setting.grid_d2 > 0) & (setting.grid_d2 <= setting.radius**2 + 1e-9)
    tried = np.zeros_like(near)
    now = quantise(data, sq_norms, weights, setting.adjacent)
    scale = max(now.qe, _TINY)
    kept, failed = 0, 0
    for _ in range(setting.trials):
        pair = _next_pair(now, near & ~tried, len(weights))
        if pair is None or failed >= max(1, setting.trials // 2):
            break
        dead, donor = pair
        tried[dead, donor] = True
        trial = _split(data, sq_norms, weights, now, dead, donor, setting)
        if trial[1].qe < now.qe and trial[1].qe / scale + trial[1].te < now.qe / scale + now.te:
            weights, now = trial
            kept, failed = kept + 1, 0
        else:
            failed += 1
    return weights, kept


def _next_pair(now: Quantised, allowed: NDArray[np.bool_], units: int) -> tuple[int, int] | None:
    """(dead unit, live donor) with the donor of largest distortion among allowed grid pairs, or None."""
    counts = np.bincount(now.winners, minlength=units)
    distortion = np.bincount(now.winners, weights=np.sqrt(now.d2), minlength=units)
    live = (counts > 1) & (distortion > 0.0)
    candidates = allowed & (counts == 0)[:, None] & live[None, :]
    if not candidates.any():
        return None
    score = np.where(candidates, distortion[None, :], -1.0)
    dead, donor = np.unravel_index(int(np.argmax(score)), score.shape)
    return int(dead), int(donor)


def _split(
    data: NDArray[np.float64],
    sq_norms: NDArray[np.float64],
    weights: NDArray[np.float64],
    now: Quantised,
    dead: int,
    donor: int,
    setting: Refinement,
) -> tuple[NDArray[np.float64], Quantised]:
    """The dead unit on the donor's worst sample, then the batch steps; the new weights and their quantisation."""
    own = np.flatnonzero(now.winners == donor)
    worst = own[int(np.argmax(now.d2[own]))]
    trial = weights.copy()
    trial[dead] = data[worst]
    gap = np.sum((data - trial[dead]) ** 2, axis=1)
    winners = np.where(gap < now.d2, dead, now.winners)
    for _ in range(setting.steps):
        trial = batch_step(data, winners, setting.spread, trial)
        result = quantise(data, sq_norms, trial, setting.adjacent)
        winners = result.winners
    return trial, result
