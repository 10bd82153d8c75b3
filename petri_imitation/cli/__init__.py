"""The ``petri-imitation`` command line: a thin layer over the library.

Each subcommand lives in a module of this package that defines
``register(subparsers)``; :mod:`.main` finds them. No library module imports this package.
"""

import os as _os


def _one_blas_thread_by_default() -> None:
    """The command's BLAS (OpenBLAS, loaded with numpy and scipy) starts one thread, unless the user set
    ``OPENBLAS_NUM_THREADS``, ``GOTO_NUM_THREADS`` or ``OMP_NUM_THREADS``.

    OpenBLAS starts a thread a core when it loads, numpy's and scipy's copies each: on a many-core machine
    that is hundreds of threads and gigabytes of reserved address space, which a process-count limit or
    ``--max-memory`` (an address-space limit) refuses; the library then prints errors and the process
    crashes or hangs. The package's matrix products are small and run on one thread anyway
    (:func:`petri_imitation.learners.one_blas_thread`). Set here, before the command imports numpy (the
    package's ``__init__`` imports none).
    """
    if not any(name in _os.environ for name in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")):
        _os.environ["OPENBLAS_NUM_THREADS"] = "1"


_one_blas_thread_by_default()

