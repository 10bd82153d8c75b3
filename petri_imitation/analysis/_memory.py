"""Give freed heap memory back to the operating system (glibc's ``malloc_trim``).

numpy frees a large array at once, but glibc raises its mmap threshold after each such
free (up to 32 MB), so later arrays of a few MB come from the heap, and freed heap
blocks stay resident. Between BFS levels and before the final arrays are built, the
explorer trims the heap so that the process's resident size follows the live arrays.
Elsewhere than glibc this does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Callable

_trim: Callable[[int], int] | None = None
_looked = False


def release_freed_memory() -> None:
    """Return freed heap pages to the system (no-op where ``malloc_trim`` is missing)."""
    global _trim, _looked
    if not _looked:
        _looked = True
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
            _trim = libc.malloc_trim
        except (OSError, AttributeError):  # not glibc
            _trim = None
    if _trim is not None:
        _trim(0)
