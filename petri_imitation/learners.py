"""What the package's learners share: one :class:`NotFittedError`, scikit-learn's own kind, and a memory guard.

The learners (``motion``: AffinityPropagation, KMedoids, WardClustering, DMP, HMMSimilarity;
``vision``: SelfOrganizingMap) are scikit-learn estimators; using one before ``fit``
raises this error in every layer. It is a :class:`~petri_imitation.PetriNetError` and a
``sklearn.exceptions.NotFittedError`` (so also a ``ValueError`` and an ``AttributeError``),
so code written for either catches it. This module imports scikit-learn: only the learners
import it, not the net engine.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from typing import Any

from sklearn.exceptions import NotFittedError as _SklearnNotFittedError

from .petrinet.errors import PetriNetError

__all__ = ["NotFittedError", "MemoryLimitError", "check_memory", "default_memory_bytes", "one_blas_thread"]


class NotFittedError(PetriNetError, _SklearnNotFittedError):
    """A learner was used before ``fit``; the message names the learner and what to call."""


class MemoryLimitError(PetriNetError, MemoryError):
    """A learner's estimated memory is past its limit; the message gives the figure and a way out."""


def default_memory_bytes() -> int:
    """Three quarters of the machine's RAM, in bytes (8 GiB when it cannot be read), as ``--max-memory``."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") * 0.75)
    except (ValueError, OSError, AttributeError):
        return 8 << 30


def check_memory(needed_bytes: float, what: str, way_out: str, max_memory_mb: float | None = None) -> None:
    """Refuse ``what`` when it needs more than ``max_memory_mb`` MiB (None: :func:`default_memory_bytes`).

    Raises MemoryLimitError: ``"{what} needs about 18.6 GiB, more than the 17.2 GiB allowed (...); {way_out}"``.
    """
    limit = default_memory_bytes() if max_memory_mb is None else float(max_memory_mb) * 2**20
    if needed_bytes > limit:
        source = "3/4 of the RAM" if max_memory_mb is None else f"max_memory_mb={max_memory_mb:g}"
        raise MemoryLimitError(f"{what} needs about {_size(needed_bytes)}, more than the {_size(limit)} allowed "
                               f"({source}); {way_out}")


def _size(n_bytes: float) -> str:
    return f"{n_bytes / 2**30:.1f} GiB" if n_bytes >= 2**30 else f"{n_bytes / 2**20:.0f} MiB"


@cache
def _blas() -> Any:
    """The loaded BLAS libraries (numpy's among them), looked up once: a fresh look-up costs about 3 ms."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """Within the block, BLAS runs on one thread.

    The learners' matrix products are small (a DMP's (T x B) basis by (B x D) weights, the
    SOM's (N x D) by (D x U)): on one thread they take a fraction of the CPU time that waking
    a BLAS thread pool for each costs, the more so on a shared machine.
    """
    controller = _blas()
    with controller.limit(limits=1, user_api="blas"):
        yield
