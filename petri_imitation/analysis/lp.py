"""The package's linear programs: scipy's HiGHS (:func:`scipy.optimize.linprog`, :func:`scipy.optimize.milp`)
on one thread.

HiGHS starts a pool of threads, half the machine's cores, at its first solve in a process. On a
many-core machine under a process-count limit, or under ``--max-memory`` (an address-space limit),
the threads cannot start and the process aborts ("terminate called without an active exception");
the analyses' LPs are small and gain nothing from them. Every LP of the package goes through this
module, which asks HiGHS for one thread (its ``threads`` option, which scipy passes on verbatim) and
keeps scipy's note about that option to itself. HiGHS takes its pool's size from the first solve in
a process, so all of them must ask the same.
"""

from __future__ import annotations

import warnings
from typing import Any

__all__ = ["linprog", "milp"]

#: HiGHS's options added to every solve.
_ONE_THREAD = {"threads": 1}


def _one_thread(options: dict[str, Any] | None) -> dict[str, Any]:
    return {**(options or {}), **_ONE_THREAD}


def linprog(c: Any, **kwargs: Any) -> Any:
    """:func:`scipy.optimize.linprog` with ``method="highs"`` on one thread; the same arguments and result."""
    from scipy.optimize import linprog as scipy_linprog

    kwargs.setdefault("method", "highs")
    kwargs["options"] = _one_thread(kwargs.get("options"))
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Unrecognized options detected")
        return scipy_linprog(c, **kwargs)


def milp(c: Any, **kwargs: Any) -> Any:
    """:func:`scipy.optimize.milp` on one thread; the same arguments and result."""
    from scipy.optimize import milp as scipy_milp

    kwargs["options"] = _one_thread(kwargs.get("options"))
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Unrecognized options detected")
        return scipy_milp(c, **kwargs)
