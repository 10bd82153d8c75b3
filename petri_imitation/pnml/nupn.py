"""The Model Checking Contest's nested units (``<toolspecific tool="nupn">``), read from a loaded net.

A NUPN (Garavel, 2015) partitions the places into units arranged in a tree: in a
reachable marking at most one place of a unit is marked, and places of two disjoint
units (neither inside the other) may be marked together. The contest adds it to many PT
files; the reader keeps the element verbatim (on the net or a page, ``meta["pnml"]``),
and :func:`read_nupn` parses it:

``<structure units="N" root="u0" safe="true">`` then one ``<unit id="u">`` each, with
``<places>p q ...</places>`` and ``<subunits>u1 u2 ...</subunits>`` (space-separated ids).

:func:`attach_nupn` (called by the reader) keeps the structure as plain data in
``meta["pnml"]["nupn"]`` (``root``, ``safe``, ``units``: ``{id: {"places": [...],
"subunits": [...]}}``), where the symbolic engine seeds its variable order with it
(``analysis.symbolic.order.unit_order``: unit by unit, depth first, then FORCE) without
importing this layer. The file's ``safe`` claim is kept, not trusted: the engine still
checks safeness.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..petrinet.net import PetriNet
from .errors import PNMLError

__all__ = ["Nupn", "NupnUnit", "read_nupn", "attach_nupn"]


@dataclass(frozen=True)
class NupnUnit:
    """One unit: its own places and its direct subunits (ids)."""

    places: tuple[str, ...]
    subunits: tuple[str, ...]


@dataclass(frozen=True)
class Nupn:
    """The unit tree of a net: ``units`` by id, the ``root`` id, and the file's ``safe`` claim."""

    root: str
    safe: bool
    units: dict[str, NupnUnit]


def _elements(net: PetriNet) -> list[str]:
    """The verbatim ``toolspecific`` texts kept on the net and its pages."""
    pnml = net.meta.get("pnml")
    if not isinstance(pnml, dict):
        return []
    texts = list(pnml.get("toolspecific") or [])
    for page in pnml.get("pages") or []:
        if isinstance(page, dict):
            texts.extend(page.get("toolspecific") or [])
    return [t for t in texts if isinstance(t, str) and 'tool="nupn"' in t]


def read_nupn(net: PetriNet) -> Nupn | None:
    """The net's NUPN structure, or None when the file had none.

    Raises
    ------
    PNMLError
        A structure naming a place the net lacks, a missing or repeated unit, or a
        unit tree with a cycle (the message names the unit).
    """
    texts = _elements(net)
    if not texts:
        return None
    from lxml import etree

    from .security import safe_parser

    root = etree.fromstring(texts[0].encode(), parser=safe_parser())
    structure = next((el for el in root if isinstance(el.tag, str) and _local(el.tag) == "structure"), None)
    if structure is None:
        raise PNMLError(f"net {net.id!r}: the nupn toolspecific has no <structure>")
    units: dict[str, NupnUnit] = {}
    for el in structure:
        if not isinstance(el.tag, str) or _local(el.tag) != "unit":
            continue
        uid = el.get("id")
        if not uid or uid in units:
            raise PNMLError(f"net {net.id!r}: nupn unit {uid!r} is {'repeated' if uid else 'without an id'}")
        units[uid] = NupnUnit(_ids(el, "places"), _ids(el, "subunits"))
    top = structure.get("root")
    _check(net, top, units)
    assert top is not None
    return Nupn(top, structure.get("safe") == "true", units)


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _ids(unit: Any, name: str) -> tuple[str, ...]:
    child = next((c for c in unit if isinstance(c.tag, str) and _local(c.tag) == name), None)
    return tuple((child.text or "").split()) if child is not None else ()


def _check(net: PetriNet, root: str | None, units: dict[str, NupnUnit]) -> None:
    """Every place known, every subunit defined, a tree (each unit reached once from the root)."""
    if root not in units:
        raise PNMLError(f"net {net.id!r}: the nupn root unit {root!r} is not defined")
    for uid, unit in units.items():
        for name in unit.places:
            if not net.is_place(name):
                raise PNMLError(f"net {net.id!r}: nupn unit {uid!r} names place {name!r}, which the net lacks")
        for sub in unit.subunits:
            if sub not in units:
                raise PNMLError(f"net {net.id!r}: nupn unit {uid!r} names subunit {sub!r}, which is not defined")
    reached: set[str] = set()
    stack = [root]
    while stack:
        uid = stack.pop()
        if uid in reached:
            raise PNMLError(f"net {net.id!r}: nupn unit {uid!r} is reached twice: the units do not form a tree")
        reached.add(uid)
        stack.extend(units[uid].subunits)


def attach_nupn(net: PetriNet, path: str | None = None) -> None:
    """Parse the net's NUPN, if any, into ``net.meta["pnml"]["nupn"]`` (plain data); PNMLError naming ``path``."""
    try:
        nupn = read_nupn(net)
    except PNMLError as error:
        raise PNMLError(error.reason, path=path) from None
    if nupn is None:
        return
    pnml = net.meta.setdefault("pnml", {})
    pnml["nupn"] = {"root": nupn.root, "safe": nupn.safe,
                    "units": {uid: {"places": list(u.places), "subunits": list(u.subunits)}
                              for uid, u in nupn.units.items()}}
