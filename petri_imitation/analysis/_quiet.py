"""Keep the LP/MILP solver's own prints off standard output.

HiGHS (scipy's solver) writes some diagnostics straight to the C-level standard output,
for example ``HighsMipSolverData::transformNewIntegerFeasibleSolution tmpSolver.run();``
from inside ``scipy.optimize.milp``, whatever its options say. A command printing JSON
would then print something that is not JSON. :func:`native_stdout_to_stderr` points file
descriptor 1 at standard error for the duration of a solver call, so such lines stay
visible to a person at a terminal but out of the data.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def native_stdout_to_stderr() -> Iterator[None]:
    """Within the block, writes to file descriptor 1 go to file descriptor 2 (a no-op where that fails)."""
    try:
        sys.stdout.flush()
        saved = os.dup(1)
    except (OSError, ValueError, AttributeError):  # no usable descriptor 1 (e.g. closed): nothing to guard
        yield
        return
    try:
        os.dup2(2, 1)
    except OSError:
        os.close(saved)
        yield
        return
    try:
        yield
    finally:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
