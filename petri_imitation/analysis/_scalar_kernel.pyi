"""Stub of the compiled frontier expansion (``_scalar_kernel.c``; optional, see ``_explore_scalar``)."""

class Expander:
    """One field width's successor rules (little-endian 64-bit words) and the visited set."""

    def __init__(self, nbytes: int, n_t: int, guard: bytes, delta: bytes, add: bytes, upper: bytes,
                 capped: bytes, keep: bytes, rt_ptr: bytes, rt: bytes, /) -> None: ...
    def rebuild(self, codes: list[int], /) -> None:
        """The visited set becomes ``{codes[i]: i}``."""
    def expand(self, frontier: list[int], frontier_en: list[int], b0: int, b1: int, lo: int, base: int, nxt: int,
               codes: list[int], prov_parent: list[int], prov_pt: list[int], nen: list[int], degrees: list[int],
               tg: list[int], tt: list[int], store_edges: bool, /) -> int:
        """As ``_explore_scalar._expand_block``: the next provisional id, or -1 on a field overflow."""

def ints(values: list[int], /) -> bytearray:
    """The ints of ``values`` as native int64."""

def join_codes(codes: list[int], nbytes: int, /) -> bytes:
    """``b"".join(c.to_bytes(nbytes, "little") for c in codes)``."""
