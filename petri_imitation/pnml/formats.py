"""One entry point for every net file format the package reads and writes.

=========  ==========================================  ======  ======
format     what                                        read    write
=========  ==========================================  ======  ======
``pnml``   ISO/IEC 15909-2 PNML (and the old dialects)   yes     yes
``pipe``   PIPE's PNML dialect                          yes     yes
``tina``   TINA's ``.net`` text                         yes     yes
``lola``   LoLA's net text                              yes     yes
=========  ==========================================  ======  ======

PIPE files are PNML, so ``pnml`` reading covers them (the report names the dialect).
"""

from __future__ import annotations

import os
from pathlib import Path

from ..files import write_bytes_atomic
from ..petrinet.net import PetriNet
from .errors import PNMLError
from .lola import dumps_lola, load_lola
from .pipe import dumps_pipe
from .reader import load_with_report
from .report import ReadReport
from .tina import dumps_tina, load_tina
from .writer import dumps

__all__ = ["FORMATS", "guess_format", "read_net", "dumps_net", "write_net", "SUFFIXES", "meta_lost_by"]

FORMATS = ("pnml", "pipe", "tina", "lola")
#: The file suffix each format is written with.
SUFFIXES = {"pnml": ".pnml", "pipe": ".xml", "tina": ".net", "lola": ".lola"}


def guess_format(path: str | os.PathLike[str]) -> str:
    """The format of a file to read, from its suffix, else from its first bytes."""
    suffix = Path(path).suffix.lower()
    if suffix in (".pnml", ".xml"):
        return "pnml"
    if suffix == ".net":
        return "tina"
    if suffix in (".lola", ".ll"):
        return "lola"
    try:
        with open(path, "rb") as handle:
            head = handle.read(4096).lstrip()
    except OSError as exc:
        raise PNMLError(f"cannot read net file: {exc.strerror or exc}", path=os.fspath(path)) from None
    if head.startswith(b"<"):
        return "pnml"
    if head.startswith(b"PLACE") or b"\nPLACE" in head[:200]:
        return "lola"
    return "tina"


def read_net(path: str | os.PathLike[str], *, fmt: str | None = None, net_id: str | None = None,
             strict: bool = False) -> tuple[PetriNet, ReadReport]:
    """``(net, report)`` of a net file in any readable format (``fmt`` None: guessed)."""
    fmt = fmt or guess_format(path)
    if fmt in ("pnml", "pipe"):
        return load_with_report(path, net_id=net_id, strict=strict)
    if strict:
        raise PNMLError(f"not ISO/IEC 15909-2 PNML (strict reading): a {fmt} file", path=os.fspath(path))
    if fmt == "tina":
        return load_tina(path)
    if fmt == "lola":
        return load_lola(path)
    raise PNMLError(f"unknown net format {fmt!r}; known: {', '.join(FORMATS)}")


def dumps_net(net: PetriNet, fmt: str) -> bytes:
    """The bytes of ``net`` written in ``fmt`` (one of :data:`FORMATS`)."""
    if fmt == "pnml":
        return dumps(net)
    if fmt == "pipe":
        return dumps_pipe(net)
    if fmt == "tina":
        return dumps_tina(net).encode("utf-8")
    if fmt == "lola":
        return dumps_lola(net).encode("utf-8")
    raise PNMLError(f"unknown net format {fmt!r}; known: {', '.join(FORMATS)}")


#: Meta keys each format keeps besides ISO PNML's own (ours keeps all meta in its toolspecific element).
_KEPT = {"pipe": {"pnml", "pipe", "pipe_class"}, "tina": {"pnml"}, "lola": {"pnml"}}


def meta_lost_by(net: PetriNet, fmt: str) -> list[str]:
    """What writing ``net`` in ``fmt`` leaves out: one phrase per kind of meta (``"meta['task'] of the net"``,
    ``"'state' of 4 places"``), empty when nothing is lost (always for ``pnml``)."""
    if fmt not in _KEPT:
        return []
    kept = _KEPT[fmt]
    lost = [f"meta[{k!r}] of the net" for k in net.meta if k not in kept and k != "pnml_report"]
    for kind, items in (("place", net.places.values()), ("transition", net.transitions.values())):
        counts: dict[str, int] = {}
        for item in items:
            for key in item.meta:
                if key not in kept:
                    counts[key] = counts.get(key, 0) + 1
        lost += [f"{key!r} of {n} {kind}{'s' if n > 1 else ''}" for key, n in counts.items()]
    return lost


def write_net(net: PetriNet, fmt: str, path: str | os.PathLike[str]) -> Path:
    """Write ``net`` in ``fmt`` to ``path`` atomically."""
    return write_bytes_atomic(path, dumps_net(net, fmt))
