"""Read Place/Transition nets from PNML (ISO/IEC 15909-2, grammar version 2009).

The reader is liberal in what it accepts (the PIPE, JARP / Petri Net Plans,
pm4py and SNAKES dialects, see :mod:`.dialects`), keeps what it cannot map
verbatim, says so in one :class:`~.report.ReadReport` per file (returned by
:func:`load_with_report`, and :func:`report_of` a net read), and never drops a
node or arc. What it cannot read at all raises :class:`PNMLError` naming the
file, line and element.
"""

from __future__ import annotations

import contextlib
import copy
import gc
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import IO, Any

from lxml import etree

from ..petrinet.errors import PetriNetError
from ..petrinet.net import PetriNet
from . import dialects
from .errors import PNMLError
from .graphics import GraphicsError, parse_graphics
from .report import ReadReport
from .security import DEFAULT_MAX_BYTES, as_bytes, parse_untrusted, read_source
from .toolspecific import TOOL, VERSION, decode_meta, unescape_id

__all__ = [
    "load", "loads", "load_all", "loads_all", "load_with_report", "loads_with_report", "report_of",
    "PNML_NS", "PTNET_TYPE",
]

#: The PNML namespace of grammar version 2009.
PNML_NS = "http://www.pnml.org/version-2009/grammar/pnml"
#: The type URI of Place/Transition nets.
PTNET_TYPE = "http://www.pnml.org/version-2009/grammar/ptnet"

# Last path segment (lower case, ".pntd" dropped) of type URIs read as P/T nets with a warning:
# PNML 2004 ("ptNetb"), the core model pm4py writes, and spelling variants of old tools.
_PT_ALIASES = {"ptnet", "ptnetb", "pt-net", "ptnets", "pnmlcoremodel", "p/t", "placetransition"}
# Whole type attributes (lower case) of old editors read as P/T nets: PIPE's "P/T net", JARP's "PTNet".
_PT_TYPES = {"p/t net", "pt net", "ptnet", "p/t", "place/transition net"}
_XINCLUDE_NS = "http://www.w3.org/2001/XInclude"
# Labels an element may carry at most once.
_SINGLE_LABELS = {"name", "initialMarking", "inscription", "capacity"}
# Tool data kept in meta["pipe"], by element.
_TOOL_DATA = {"transition": dialects.PIPE_TRANSITION_DATA, "arc": (*dialects.PIPE_ARC_DATA, "type", "arctype")}

_NODE_TAGS = ("place", "transition", "referencePlace", "referenceTransition")
_REAL = ("place", "transition")
_INT = re.compile(r"^[+-]?[0-9]+$")


#: The page the writer makes for a net that records none; reading it back records nothing.
_DEFAULT_PAGE = {"id": "page", "parent": None}


@dataclass(slots=True)
class _Item:
    """One node, reference node or arc as read, before the net is built."""

    kind: str
    el: etree._Element
    xml_id: str
    page: str | None
    id: str = ""  # engine id (the original id when the writer escaped it)
    name: str | None = None
    pnml: dict[str, Any] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)
    tokens: int = 0
    weight: int = 1
    capacity: int | None = None
    classes: dict[str, int] | None = None  # PIPE token classes: marking or weight per class
    source: str | None = None  # arcs: the source and target attributes (after class splitting)
    target: str | None = None


class _Reader:
    """State of one document being read."""

    def __init__(self, root: etree._Element, path: str | None) -> None:
        self.path = path
        self.report = ReadReport(path)
        qname = etree.QName(root)
        if qname.localname != "pnml":
            raise self.error(f"the root element is <{qname.localname}>, not <pnml>", root)
        self.ns = qname.namespace or ""
        self.prefix = f"{{{self.ns}}}" if self.ns else ""
        if self.ns != PNML_NS:
            which = f"the namespace {self.ns!r}" if self.ns else "no namespace"
            kind = "another namespace" if self.ns else "no namespace"
            self.report.add(kind, f"document uses {which}, not {PNML_NS!r}; read anyway")
        self.root = root
        self.text_tag = f"{self.prefix}text"
        self.names: dict[object, str | None] = {}  # tag -> local name (None for comments), see local()
        self.seen_ids: dict[str, etree._Element] = {}  # xml id -> the element that declared it
        self.resolved: dict[str, tuple[str, str]] = {}  # reference xml id -> (engine id, kind) of its real node
        self.report.dialect = self.dialect()
        # a file of ours records every escaped id itself; only another tool's file (pm4py's, which
        # drops our toolspecific element) has _xHHHH_ escapes to undo (see unescape)
        self.ours_present = any(el.get("tool") == TOOL for el in root.iter(f"{self.prefix}toolspecific"))

    def dialect(self) -> str:
        """The document's dialect, from its namespace, net types and PIPE token classes."""
        prefix = self.prefix
        nets = [c for c in self.root if isinstance(c.tag, str) and c.tag == f"{prefix}net"]
        tokens = any(c.tag == f"{prefix}token" for n in nets for c in n if isinstance(c.tag, str))
        return dialects.detect_dialect(self.ns, [n.get("type") for n in nets], tokens, PNML_NS, PTNET_TYPE)

    # ------------------------------------------------------------ helpers
    def error(self, reason: str, el: etree._Element | None = None, element_id: str | None = None) -> PNMLError:
        line = _line(el) if el is not None else None
        if element_id is None and el is not None:
            element_id = el.get("id")
        return PNMLError(reason, path=self.path, line=line, element_id=element_id)

    def local(self, el: etree._Element) -> str | None:
        """Local name of an element of the document's namespace; "{foreign}" for others, None for comments."""
        tag = el.tag
        try:
            return self.names[tag]
        except KeyError:
            name = self.names[tag] = self.local_name(tag)
            return name

    def local_name(self, tag: object) -> str | None:
        if not isinstance(tag, str):
            return None
        if self.ns:
            prefix = self.prefix
            return tag[len(prefix):] if tag.startswith(prefix) else "{foreign}"
        return "{foreign}" if tag.startswith("{") else tag

    def children(self, el: etree._Element) -> list[tuple[str, etree._Element]]:
        """``(local name, child)`` of each child element (comments and processing instructions left out)."""
        names = self.names
        out = []
        for child in el:
            tag = child.tag
            name = names[tag] if tag in names else self.local(child)
            if name is not None:
                out.append((name, child))
        return out

    def verbatim(self, el: etree._Element) -> str:
        """The element as an XML string, the document's namespace removed (see docs/pnml.md)."""
        dup = copy.deepcopy(el)
        dup.tail = None
        if self.ns:
            prefix = self.prefix
            for e in dup.iter():
                if isinstance(e.tag, str) and e.tag.startswith(prefix):
                    e.tag = e.tag[len(prefix):]
        etree.cleanup_namespaces(dup)
        return etree.tostring(dup, encoding="unicode", with_tail=False)

    def register_id(self, el: etree._Element, what: str) -> str:
        xml_id = el.get("id")
        if xml_id is None or not xml_id.strip():
            raise self.error(f"<{what}> without an id", el)
        seen = self.seen_ids
        if xml_id in seen:
            first = _line(seen[xml_id])
            at = f" (first at line {first})" if first else ""
            raise self.error(f"duplicate id {xml_id!r}{at}", el)
        seen[xml_id] = el
        return xml_id

    # ------------------------------------------------------------ document
    def nets(self) -> list[PetriNet]:
        net_els = []
        for name, child in self.children(self.root):
            if name == "net":
                net_els.append(child)
            else:
                self.report.add("{n} elements outside a net ignored",
                                f"ignored <{name}> under <pnml> (line {child.sourceline})")
        if not net_els:
            raise self.error("the document holds no <net>", self.root)
        return [self.read_net(el) for el in net_els]

    def check_type(self, el: etree._Element, net_id: str) -> None:
        uri = el.get("type")
        if uri is None:
            self.report.add("no net type", f"net {net_id!r} has no type attribute; read as a P/T net")
            return
        if uri.strip() == PTNET_TYPE:
            return
        if uri.strip().lower() in _PT_TYPES:
            self.report.add(f"net type {uri.strip()!r}", f"net {net_id!r} has type {uri!r}; read as a P/T net")
            return
        last = re.split(r"[/#]", uri.strip().rstrip("/"))[-1].lower()
        if last.endswith(".pntd"):
            last = last[: -len(".pntd")]
        if last in _PT_ALIASES:
            self.report.add(f"net type {last!r}", f"net {net_id!r} has type {uri!r}; read as a P/T net ({PTNET_TYPE})")
            return
        raise self.error(
            f"net {net_id!r}: type {uri!r} is not a Place/Transition net (expected {PTNET_TYPE})", el
        )

    # ------------------------------------------------------------ net
    def net_xml_id(self, net_el: etree._Element) -> str:
        """The net's id; a ``<net>`` without one (PIPE 5 saves nets so) is named from the file."""
        if (net_el.get("id") or "").strip():
            return self.register_id(net_el, "net")
        stem = os.path.splitext(os.path.basename(self.path))[0] if self.path else ""
        name = stem.strip() or "net"
        taken = {n.get("id") for n in self.root if n is not net_el}
        xml_id, k = name, 1
        while xml_id in taken or xml_id in self.seen_ids:
            k += 1
            xml_id = f"{name}_{k}"
        self.report.add("net without an id",
                        f"<net> (line {net_el.sourceline}) has no id (as PIPE saves it); "
                        f"named {xml_id!r} after the file")
        return xml_id

    def read_net(self, net_el: etree._Element) -> PetriNet:
        xml_id = self.net_xml_id(net_el)
        self.check_type(net_el, xml_id)
        report = self.report
        ctx = _NetContext(report=report)
        net_pnml: dict[str, Any] = {}
        ours: dict[str, Any] = {}
        name = None
        what = f"net {xml_id!r}"
        for tag, child in self.children(net_el):
            if tag == "name":
                name, info = self.label(child, what, report)
                if info:
                    net_pnml.setdefault("labels", {})["name"] = info
            elif tag == "page":
                self.read_page(child, None, ctx)
            elif tag == "toolspecific":
                self.toolspecific(child, net_pnml, ours, what)
            elif tag in _NODE_TAGS or tag == "arc":
                ctx.items.append(self.read_item(tag, child, None, report))
                ctx.direct += 1
            elif tag == "token":
                self.token_class(child, ctx, what)
            elif tag == "finalmarkings":
                ctx.final = self.final_markings(child, what)
            else:
                self.unknown(child, net_pnml, what, report)
        if ctx.direct:
            report.add("no <page>",
                       f"net {xml_id!r}: {ctx.direct} nodes/arcs lie directly under <net> (no <page>); "
                       "read as if on the first page")
        net_id = ours.get("id", xml_id)
        net = PetriNet(name, id=net_id)
        ctx.noid = ours.get("noid", set())
        self.split_classes(ctx, what)
        self.build(net, ctx)
        self.net_meta(net, ctx, net_pnml, ours.get("meta", {}))
        return net

    # ------------------------------------------------------------ dialect pieces
    def token_class(self, el: etree._Element, ctx: _NetContext, what: str) -> None:
        """A PIPE ``<token id="Default" enabled="true" red=... />`` declaration."""
        class_id = el.get("id")
        if not class_id:
            raise self.error(f"{what}: <token> without an id", el)
        ctx.classes.setdefault(class_id, {str(k): str(v) for k, v in el.attrib.items()})

    def final_markings(self, el: etree._Element, what: str) -> list[tuple[str, int, etree._Element]]:
        """pm4py's ``<finalmarkings><marking><place idref=...><text>n</text>``: the first marking."""
        markings = [c for n, c in self.children(el) if n == "marking"]
        if not markings:
            raise self.error(f"{what}: <finalmarkings> holds no <marking>", el)
        if len(markings) > 1:
            raise self.error(f"{what}: <finalmarkings> holds {len(markings)} markings; one goal is read", el)
        out = []
        for name, place in self.children(markings[0]):
            ref = place.get("idref")
            if name != "place" or not ref:
                raise self.error(f"{what}: <finalmarkings> expects <place idref=...>, got <{name}>", place)
            text = [c for n, c in self.children(place) if n in ("text", "value")]
            count = self.integer(text[0].text or "" if text else "", 0, f"{what}: final marking of {ref!r}", place)
            out.append((ref, count, place))
        self.report.add("final marking read as the goal", f"{what}: <finalmarkings> read as meta['final_marking']")
        return out

    def split_classes(self, ctx: _NetContext, what: str) -> None:
        """PIPE token classes: one place per place and class, one arc per arc and class."""
        used = dict.fromkeys(ctx.classes)
        for item in ctx.items:
            used.update(dict.fromkeys(item.classes or {}))
        if len(used) <= 1:
            self.single_class(ctx)
            return
        names = list(used)
        self.place_xml_ids = {i.xml_id for i in ctx.items if i.kind == "place"}
        self.report.add(f"{len(names)} token classes split into places",
                        f"{what}: token classes {', '.join(names)}: one place per place and class, "
                        "named 'P[class]'")
        items: list[_Item] = []
        split: dict[str, list[str]] = {}
        for item in ctx.items:
            if item.kind == "place":
                if item.capacity is not None:
                    raise self.error(f"place {item.xml_id!r}: a capacity shared by {len(names)} token classes "
                                     "is not a P/T capacity", item.el)
                split[item.xml_id] = names
                items.extend(self.class_place(item, c) for c in names)
            elif item.kind == "arc":
                items.extend(self.class_arcs(item, names))
            else:
                items.append(item)
        ctx.items = items
        ctx.split = split

    @staticmethod
    def class_place(item: _Item, token_class: str) -> _Item:
        place = copy.copy(item)
        place.xml_id = dialects.class_place_id(item.xml_id, token_class)
        place.id = dialects.class_place_id(item.id, token_class)
        place.name = dialects.class_place_id(item.name or item.id, token_class)
        place.tokens = (item.classes or {}).get(token_class, 0 if item.classes else item.tokens)
        info = {"place": item.id, "class": token_class}
        if item.name is not None:
            info["name"] = item.name
        place.meta = {**item.meta, "pipe_class": info}
        place.pnml = dict(item.pnml)
        return place

    def class_arcs(self, item: _Item, names: list[str]) -> list[_Item]:
        weights = item.classes if item.classes is not None else {names[0]: item.weight}
        arcs = []
        for token_class in names:
            weight = weights.get(token_class, 0)
            if weight == 0:
                continue
            arc = copy.copy(item)
            arc.xml_id = dialects.class_place_id(item.xml_id, token_class)
            arc.id = dialects.class_place_id(item.id, token_class)
            arc.weight = weight
            arc.meta = {**item.meta, "pipe_class": {"arc": item.id, "class": token_class}}
            arc.pnml = dict(item.pnml)
            if (item.source or "") in self.place_xml_ids:
                arc.source = dialects.class_place_id(item.source or "", token_class)
            else:
                arc.target = dialects.class_place_id(item.target or "", token_class)
            arcs.append(arc)
        if not arcs:
            raise self.error(f"arc {item.xml_id!r}: inscription is zero for every token class", item.el)
        return arcs

    def single_class(self, ctx: _NetContext) -> None:
        """One token class (or none): its counts are the markings and weights."""
        for item in ctx.items:
            if item.classes is None:
                continue
            value = next(iter(item.classes.values()))
            if item.kind == "place":
                item.tokens = value
            else:
                if value < 1:
                    raise self.error(f"arc {item.xml_id!r}: inscription is zero ({value}); it must be at least 1",
                                     item.el)
                item.weight = value

    def net_meta(self, net: PetriNet, ctx: _NetContext, net_pnml: dict[str, Any], meta: dict[str, Any]) -> None:
        """Store the net-level PNML record, our meta and the reading report in ``net.meta``."""
        if ctx.pages and ctx.pages != [_DEFAULT_PAGE]:
            net_pnml["pages"] = ctx.pages  # the writer's lone default page is implied
        if ctx.references:
            net_pnml["references"] = ctx.references
        net.meta.update(meta)
        if ctx.classes:
            net.meta.setdefault("pipe", {})["tokens"] = list(ctx.classes.values())
        if ctx.final is not None:
            net.meta["final_marking"] = self.final_ids(net, ctx)
        if net_pnml:
            net.meta["pnml"] = net_pnml

    def final_ids(self, net: PetriNet, ctx: _NetContext) -> dict[str, int]:
        """The final marking by engine place ids (references resolved)."""
        nodes = {i.xml_id: i for i in ctx.items if i.kind != "arc"}
        out: dict[str, int] = {}
        for ref, count, el in ctx.final or []:
            if ref not in nodes:
                raise self.error(f"<finalmarkings>: place {ref!r} does not exist", el)
            real, _ = self.resolve(nodes, ref, "place", nodes[ref], "<finalmarkings>: place")
            out[real] = out.get(real, 0) + count
        return out

    def read_page(self, el: etree._Element, parent: str | None, ctx: _NetContext) -> None:
        xml_id = self.register_id(el, "page")
        record: dict[str, Any] = {"id": xml_id, "parent": parent}
        ctx.pages.append(record)
        ours: dict[str, Any] = {}
        sub_pages = []
        for tag, child in self.children(el):
            if tag == "page":
                sub_pages.append(child)
            elif tag in _NODE_TAGS or tag == "arc":
                ctx.items.append(self.read_item(tag, child, xml_id, ctx.report))
            elif tag == "name":
                self.page_name(child, record, xml_id, ctx.report)
            elif tag == "graphics":
                self.graphics(child, "node", record, f"page {xml_id!r}", ctx.report)
            elif tag == "toolspecific":
                self.toolspecific(child, record, ours, f"page {xml_id!r}")
            else:
                self.unknown(child, record, f"page {xml_id!r}", ctx.report)
        if "id" in ours:
            ctx.page_ids[xml_id] = ours["id"]
            record["id"] = ours["id"]
        if ours.get("meta"):
            record["meta"] = ours["meta"]
        for child in sub_pages:
            self.read_page(child, record["id"], ctx)

    def page_name(self, child: etree._Element, record: dict[str, Any], xml_id: str, report: ReadReport) -> None:
        """The ``<name>`` label of a page, into its record."""
        text, info = self.label(child, f"page {xml_id!r}", report)
        if text is not None:
            record["name"] = text
        if info:
            record.setdefault("labels", {})["name"] = info

    # ------------------------------------------------------------ nodes and arcs
    def read_item(self, tag: str, el: etree._Element, page: str | None, report: ReadReport) -> _Item:
        xml_id = self.register_id(el, tag)
        what = f"{tag} {xml_id!r}"
        if tag == "arc":
            item = _Item(tag, el, xml_id, page, source=el.get("source"), target=el.get("target"))
            self.check_arc_kind(el, what)
        else:
            item = _Item(tag, el, xml_id, page)
        ours: dict[str, Any] = {}
        seen: dict[str, etree._Element] = {}
        names = self.names
        for child in el:  # self.children(el), inlined: this loop runs for every element of a file
            child_tag = child.tag
            name = names[child_tag] if child_tag in names else self.local(child)
            if name is None:
                continue
            if name in _SINGLE_LABELS:
                self.once(name, child, seen, what)
            if not self.item_child(tag, name, child, item, ours, what):
                self.unknown(child, item.pnml, what, report)
        item.id = xml_id
        if ours:
            self.apply_ours(item, ours)
        if "_x" in xml_id and not self.ours_present:
            self.unescape(item, what)
        if tag in ("referencePlace", "referenceTransition"):
            ref = el.get("ref")
            if ref is None:
                raise self.error(f"{what} has no ref attribute", el)
            item.pnml["ref"] = ref
        return item

    def unescape(self, item: _Item, what: str) -> None:
        """An id with XML-name escapes (``green_C_blue_x002B_red``, as pm4py writes ours back) gets its own text."""
        original = unescape_id(item.xml_id)
        if original != item.xml_id and original not in self.seen_ids:
            item.id = original
            self.report.add("XML-name escapes in ids undone",
                            f"{what}: id read as {original!r} (the file's id escapes it)", iso=True)

    @staticmethod
    def apply_ours(item: _Item, ours: dict[str, Any]) -> None:
        """What our own toolspecific (and ProM's invisible mark) said about an item: id, meta, capacity."""
        item.id = ours.get("id", item.xml_id)
        if "meta" in ours:
            item.meta = {**ours["meta"], **item.meta}
        if ours.get("invisible"):
            item.meta["invisible"] = True
        if "capacity" in ours:
            item.capacity = ours["capacity"]
        for label, elements in ours.get("label_unknown", {}).items():
            labels = item.pnml.setdefault("labels", {})
            labels.setdefault(label, {}).setdefault("unknown", []).extend(elements)

    def item_child(self, tag: str, name: str, child: etree._Element, item: _Item, ours: dict[str, Any],
                   what: str) -> bool:
        """Read one child of a node or arc; False when it is unknown."""
        report = self.report
        if name == "name":
            self.item_name(child, item, what, report)
        elif name == "graphics":
            self.graphics(child, "edge" if tag == "arc" else "node", item.pnml, what, report)
        elif name == "toolspecific":
            self.toolspecific(child, item.pnml, ours, what)
        elif name == "initialMarking" and tag == "place":
            item.tokens = self.marking(child, what, item, report)
        elif name == "inscription" and tag == "arc":
            item.weight = self.inscription(child, item, what, report)
        elif name == "capacity" and tag == "place":
            item.capacity = self.capacity_label(child, what)
            ours.pop("capacity", None)
        elif name in _TOOL_DATA.get(tag, ()):
            self.tool_data(child, name, item, what)
        elif tag == "arc" and name == "arcpath":
            self.arcpath(child, item, what)
        else:
            return False
        return True

    def once(self, name: str, child: etree._Element, seen: dict[str, etree._Element], what: str) -> None:
        """Refuse a second label of a kind PNML allows once (name, initialMarking, inscription)."""
        if name in seen:
            first = _line(seen[name])
            raise self.error(f"{what} has a second <{name}>" + (f" (the first at line {first})" if first else "")
                             + f"; an element holds at most one <{name}>", child, element_id=_owner_id(child))
        seen[name] = child

    def check_arc_kind(self, el: etree._Element, what: str) -> None:
        """Refuse inhibitor, reset and other arcs that are not P/T arcs, by name."""
        kind = dialects.arc_kind(el, self.prefix)
        if kind is None or kind in ("normal", "regular", "standard", "ordinary"):
            return
        raise self.error(f"{what} is {'an' if kind[:1] in 'aeiou' else 'a'} {kind} arc; only normal arcs are "
                         "Place/Transition arcs (inhibitor, reset and test arcs are refused)", el)

    def capacity_label(self, child: etree._Element, what: str) -> int | None:
        """A ``<capacity>`` label (PIPE and others): 0 means no limit."""
        text, _ = self.label(child, what, self.report)
        if text is None:
            return None
        value = self.integer(text, 0, f"{what}: capacity", child)
        if value == 0:
            self.report.add("{n} capacities 0 read as no limit", f"{what}: <capacity> 0 read as no limit")
            return None
        self.report.add("{n} capacity labels", f"{what}: <capacity> {value} read as the place's capacity")
        return value

    def tool_data(self, child: etree._Element, name: str, item: _Item, what: str) -> None:
        """PIPE's GSPN and editor data (rate, timed, priority, ...): kept in ``meta["pipe"]``."""
        value = child.get("value")
        if value is None:
            value, _ = self.label(child, what, self.report)
        item.meta.setdefault("pipe", {})[name] = value
        timing = name in ("rate", "timed", "infiniteServer", "priority")
        if timing and not _default_timing(name, value):
            self.report.add("timing set aside", f"{what}: {name} {value!r} kept in meta['pipe'], not analysed")

    def arcpath(self, child: etree._Element, item: _Item, what: str) -> None:
        """PIPE's ``<arcpath id x y curvePoint>`` points, kept in ``meta["pipe"]["arcpath"]``."""
        point = [child.get("id") or "", child.get("x") or "0", child.get("y") or "0",
                 child.get("curvePoint") or "false"]
        item.meta.setdefault("pipe", {}).setdefault("arcpath", []).append(point)

    def item_name(self, child: etree._Element, item: _Item, what: str, report: ReadReport) -> None:
        """The ``<name>`` label of a node (its name) or of an arc (kept in the PNML record)."""
        text, info = self.label(child, what, report)
        if item.kind != "arc":
            item.name = text
        elif text is not None:
            item.pnml["name"] = text
        if info:
            item.pnml.setdefault("labels", {})["name"] = info

    def inscription(self, child: etree._Element, item: _Item, what: str, report: ReadReport) -> int:
        """The weight of an arc's ``<inscription>`` (1 without a text)."""
        text, info = self.label(child, what, report)
        if info:
            item.pnml.setdefault("labels", {})["inscription"] = info
        if text is None:
            report.add("{n} labels without <text>", f"{what}: <inscription> without <text>; weight 1")
            return 1
        if dialects.is_class_counts(text):
            item.classes = self.class_counts(text, f"{what}: inscription", child)
            return 1
        return self.integer(text, 1, f"{what}: inscription", child)

    def class_counts(self, text: str, what: str, el: etree._Element) -> dict[str, int]:
        """PIPE's ``Class,N,...`` counts, each checked."""
        out: dict[str, int] = {}
        for token_class, count in dialects.parse_class_counts(text):
            if token_class in out:
                raise self.error(f"{what}: token class {token_class!r} is given twice", el, element_id=_owner_id(el))
            out[token_class] = self.integer(count, 0, f"{what} of class {token_class!r}", el)
        self.report.add("{n} PIPE class counts", f"{what}: {text.strip()!r} read as counts per token class")
        return out

    def marking(self, el: etree._Element, what: str, item: _Item, report: ReadReport) -> int:
        text, info = self.label(el, what, report, extra=("multiset",))
        if info:
            item.pnml.setdefault("labels", {})["initialMarking"] = info
        if text is not None:
            if dialects.is_class_counts(text):
                item.classes = self.class_counts(text, f"{what}: initialMarking", el)
                return 0
            return self.integer(text, 0, f"{what}: initialMarking", el)
        multiset = [c for n, c in self.children(el) if n == "multiset"]
        if multiset:
            report.add("{n} SNAKES multiset markings", f"{what}: SNAKES multiset marking read as black tokens")
            return self.snakes_multiset(multiset[0], what)
        report.add("{n} labels without <text>", f"{what}: <initialMarking> without <text>; 0 tokens")
        return 0

    def snakes_multiset(self, el: etree._Element, what: str) -> int:
        total = 0
        for name, item in self.children(el):
            value = [c for n, c in self.children(item) if n == "value"]
            mult = [c for n, c in self.children(item) if n == "multiplicity"]
            tokens = [n for n, _ in self.children(value[0])] if value else []
            if name != "item" or tokens != ["token"] or len(mult) != 1:
                raise self.error(
                    f"{what}: initialMarking holds coloured tokens; only black tokens are P/T", item
                )
            total += self.integer(mult[0].text or "", 0, f"{what}: multiplicity", mult[0])
        return total

    def integer(self, text: str, minimum: int, what: str, el: etree._Element) -> int:
        if text.isdigit() and text.isascii():  # the common case: plain digits, no sign, no spaces
            value = int(text)
            if value >= minimum:
                return value
        stripped = text.strip()
        if not _INT.match(stripped):
            raise self.error(f"{what} is not an integer: {stripped!r}", el, element_id=_owner_id(el))
        value = int(stripped)
        if value < minimum:
            kind = "negative" if value < 0 else "zero"
            raise self.error(f"{what} is {kind} ({value}); it must be at least {minimum}", el,
                             element_id=_owner_id(el))
        return value

    # ------------------------------------------------------------ labels, graphics, toolspecific
    def label(
        self, el: etree._Element, what: str, report: ReadReport, extra: tuple[str, ...] = ()
    ) -> tuple[str | None, dict[str, Any]]:
        """``(text, info)`` of a label: ``info`` holds graphics, toolspecific, unknown children."""
        if len(el) == 1:  # the common <label><text>...</text></label>, read without the loop below
            only = el[0]
            if only.tag == self.text_tag:
                plain = only.text or ""
                return (None if plain == "" and self.local(el) == "name" else plain), {}
        text: str | None = None
        info: dict[str, Any] = {}
        label = self.local(el)
        for name, child in self.children(el):
            if name == "text" and text is None:
                text = child.text or ""
            elif name == "value" and text is None:
                text = child.text or ""
                report.add("{n} labels in <value>", f"{what}: <{label}> in <value> instead of <text>")
            elif name == "graphics":
                self.graphics(child, "annotation", info, f"{what}: <{label}>", report)
            elif name == "toolspecific":
                info.setdefault("toolspecific", []).append(self.verbatim(child))
            elif name in extra:
                continue
            else:
                self.unknown(child, info, f"{what}: <{label}>", report)
        if label == "name" and text is not None and text == "":
            text = None
        return text, info

    def graphics(self, el: etree._Element, kind: str, target: dict[str, Any], what: str, report: ReadReport) -> None:
        if len(el) == 0 and not el.attrib and not (el.text or "").strip():
            report.add("{n} empty <graphics> dropped", f"{what}: empty <graphics/> dropped")
            return
        try:
            target["graphics"] = parse_graphics(el, kind)
        except GraphicsError as exc:
            report.add("{n} graphics kept verbatim", f"{what}: graphics not valid PNML ({exc}); kept verbatim")
            target.setdefault("unknown", []).append(self.verbatim(el))

    def unknown(self, el: etree._Element, target: dict[str, Any], what: str, report: ReadReport) -> None:
        tag = etree.QName(el).localname if self.local(el) != "{foreign}" else el.tag
        report.add("{n} unknown elements kept verbatim", f"{what}: unknown element <{tag}> kept verbatim")
        target.setdefault("unknown", []).append(self.verbatim(el))

    def toolspecific(self, el: etree._Element, target: dict[str, Any], ours: dict[str, Any], what: str) -> None:
        if el.get("tool") != TOOL:
            self.other_toolspecific(el, target, ours, what)
            return
        if el.get("version") != VERSION:
            self.report.add(f"{TOOL} toolspecific of another version",
                            f"{what}: toolspecific of {TOOL} version {el.get('version')!r} read as version {VERSION}",
                            iso=True)
        for name, child in self.children(el):
            if name == "id":
                ours["id"] = self.tool_id(child, what)
            elif name == "noid":
                ours["noid"] = set((child.text or "").split())
            elif name == "capacity":
                ours["capacity"] = self.integer(child.text or "", 0, f"{what}: capacity", child)
            elif name == "meta":
                ours["meta"] = self.tool_meta(child, what)
            elif name == "unknown":
                elements = self.tool_unknown(child, what)
                label = child.get("label")
                if label:
                    ours.setdefault("label_unknown", {}).setdefault(label, []).extend(elements)
                else:
                    target.setdefault("unknown", []).extend(elements)
            else:
                raise self.error(f"{what}: unknown <{name}> in the {TOOL} toolspecific", child)

    def other_toolspecific(self, el: etree._Element, target: dict[str, Any], ours: dict[str, Any], what: str) -> None:
        """Another tool's toolspecific, verbatim; ProM's invisible-transition mark noted."""
        target.setdefault("toolspecific", []).append(self.verbatim(el))
        if el.get("activity") == "$invisible$":
            ours["invisible"] = True
            self.report.add("{n} invisible transitions kept", f"{what}: invisible (ProM toolspecific)", iso=True)

    def tool_id(self, child: etree._Element, what: str) -> str:
        """The engine id kept in our toolspecific ``<id>`` (non-empty)."""
        if not child.text:
            raise self.error(f"{what}: empty <id> in the {TOOL} toolspecific", child)
        return child.text

    def tool_meta(self, child: etree._Element, what: str) -> dict[str, Any]:
        """The JSON object of our toolspecific ``<meta>``."""
        try:
            return decode_meta(child.text or "")
        except ValueError as exc:
            raise self.error(
                f"{what}: <meta> of the {TOOL} toolspecific is not a JSON object: {exc}", child
            ) from None

    def tool_unknown(self, child: etree._Element, what: str) -> list[str]:
        """The elements kept verbatim in our toolspecific ``<unknown>``, each reported."""
        elements = []
        for c in child:
            if isinstance(c.tag, str):
                elements.append(self.verbatim(c))
                self.report.add("{n} unknown elements kept verbatim",
                                f"{what}: unknown element <{etree.QName(c).localname}> kept verbatim", iso=True)
        return elements

    # ------------------------------------------------------------ building the net
    def build(self, net: PetriNet, ctx: _NetContext) -> None:
        first_page = ctx.pages[0]["id"] if ctx.pages else None
        nodes = self.index_nodes(ctx)
        self.add_nodes(net, ctx, first_page)
        self.add_references(ctx, nodes)
        self.add_arcs(net, ctx, self.merge_arcs(net, ctx, nodes), first_page)

    def index_nodes(self, ctx: _NetContext) -> dict[str, _Item]:
        """Places, transitions and references by xml id (pages renamed to their engine ids)."""
        nodes: dict[str, _Item] = {}  # xml id -> item, for places, transitions, references
        engine_ids: dict[str, _Item] = {}
        for item in ctx.items:
            if item.page is not None:
                item.page = ctx.page_ids.get(item.page, item.page)
            if item.kind != "arc":
                nodes[item.xml_id] = item
                if item.id in engine_ids and item.id != item.xml_id:
                    raise self.error(f"duplicate id {item.id!r} (restored from the {TOOL} toolspecific)", item.el)
                engine_ids[item.id] = item
        return nodes

    def add_nodes(self, net: PetriNet, ctx: _NetContext, first_page: str | None) -> None:
        """Add every place and transition to ``net``."""
        for item in ctx.items:
            if item.kind not in ("place", "transition"):
                continue
            meta = item.meta  # the item is done with: its meta is copied into the net
            pnml = self.node_pnml(item, first_page)
            if pnml:
                meta["pnml"] = pnml
            try:
                if item.kind == "place":
                    net.add_place(item.id, item.tokens, name=item.name, capacity=item.capacity, meta=meta)
                else:
                    if item.capacity is not None:
                        raise self.error(f"transition {item.xml_id!r} has a capacity", item.el)
                    net.add_transition(item.id, name=item.name, meta=meta)
            except PetriNetError as exc:
                if isinstance(exc, PNMLError):
                    raise
                raise self.error(f"{item.kind} {item.xml_id!r}: {exc}", item.el) from None

    def resolve(self, nodes: dict[str, _Item], xml_id: str, want: str, origin: _Item,
                what: str) -> tuple[str, str | None]:
        """(engine id of the real node, engine id of the reference node or None).

        Chains of references are walked once: every reference met is remembered
        with its real node, so resolving all of a chain's n references is O(n).
        """
        first = self.node(nodes, xml_id, origin, what)
        if first.kind in ("place", "transition"):
            self.check_want_kind(first.kind, want, xml_id, origin, what)
            return first.id, None
        want = want or ("place" if first.kind == "referencePlace" else "transition")
        real, kind = self.walk(nodes, xml_id, want, origin, what)
        self.check_want_kind(kind, want, real, origin, what)
        return real, first.id

    def walk(self, nodes: dict[str, _Item], start: str, want: str, origin: _Item, what: str) -> tuple[str, str]:
        """(engine id, kind) of the node a chain of references starting at ``start`` ends at."""
        ref_kind = "referencePlace" if want == "place" else "referenceTransition"
        path: list[str] = []
        on_path: dict[str, int] = {}
        if origin.kind != "arc":
            path.append(origin.xml_id)
            on_path[origin.xml_id] = 0
        current = start
        while True:
            if current in self.resolved:
                real, kind = self.resolved[current]
                break
            target = self.node(nodes, current, origin, what)
            if target.kind in ("place", "transition"):
                real, kind = target.id, target.kind
                break
            if target.kind != ref_kind:
                raise self.error(f"{what} {current!r} is a {target.kind}, not a reference {want}", origin.el)
            if current in on_path:
                cycle = " -> ".join([*path[on_path[current]:], current])
                raise self.error(f"reference cycle {cycle}", origin.el)
            on_path[current] = len(path)
            path.append(current)
            current = target.pnml["ref"]
        for ref in path:
            if ref in nodes and nodes[ref].kind == ref_kind:
                self.resolved[ref] = (real, kind)
        return real, kind

    def node(self, nodes: dict[str, _Item], xml_id: str, origin: _Item, what: str) -> _Item:
        """The node or reference of ``xml_id``; an error naming ``origin`` when there is none."""
        target = nodes.get(xml_id)
        if target is None:
            if xml_id in self.seen_ids:
                raise self.error(f"{what} {xml_id!r} is not a place or transition", origin.el)
            raise self.error(f"{what} {xml_id!r} does not exist", origin.el)
        return target

    def check_want_kind(self, kind: str, want: str, name: str, origin: _Item, what: str) -> None:
        if want and kind != want:
            raise self.error(
                f"{what} {name!r} is a {kind}, but a "
                f"{'referencePlace' if want == 'place' else 'referenceTransition'} "
                f"must refer to a {want}", origin.el)

    def add_references(self, ctx: _NetContext, nodes: dict[str, _Item]) -> None:
        """Record every reference node (resolved to its real node) in ``ctx.references``."""
        for item in ctx.items:
            if item.kind not in ("referencePlace", "referenceTransition"):
                continue
            want = "place" if item.kind == "referencePlace" else "transition"
            real, _ = self.resolve(nodes, item.pnml["ref"], want, item, f"{item.kind} {item.xml_id!r}: ref")
            record: dict[str, Any] = {
                "id": item.id, "kind": want,
                "ref": nodes[item.pnml["ref"]].id, "node": real,
            }
            if item.page is not None:
                record["page"] = item.page
            if item.name is not None:
                record["name"] = item.name
            for key in ("graphics", "toolspecific", "labels", "unknown"):
                if key in item.pnml:
                    record[key] = item.pnml[key]
            ctx.references.append(record)

    def merge_arcs(self, net: PetriNet, ctx: _NetContext,
                   nodes: dict[str, _Item]) -> dict[tuple[str, str], tuple[_Item, list[_Item], int]]:
        """Arcs by (source, target) engine ids: (first arc, the others, summed weight)."""
        merged: dict[tuple[str, str], tuple[_Item, list[_Item], int]] = {}
        for item in ctx.items:
            if item.kind != "arc":
                continue
            ends = self.arc_ends(net, nodes, item)
            if ends in merged:
                first, others, total = merged[ends]
                others.append(item)
                merged[ends] = (first, others, total + item.weight)
            else:
                merged[ends] = (item, [], item.weight)
        return merged

    def arc_ends(self, net: PetriNet, nodes: dict[str, _Item], item: _Item) -> tuple[str, str]:
        """``(source, target)`` engine ids of an arc, through reference nodes (recorded in its PNML record)."""
        src_attr, tgt_attr = item.source, item.target
        first = nodes.get(src_attr) if src_attr is not None else None
        second = nodes.get(tgt_attr) if tgt_attr is not None else None
        if (first is not None and second is not None and first.kind in _REAL and second.kind in _REAL
                and first.kind != second.kind):  # the common case: a place and a transition, no references
            return first.id, second.id
        what = f"arc {item.xml_id!r}"
        if src_attr is None or tgt_attr is None:
            raise self.error(f"{what} lacks a {'source' if src_attr is None else 'target'} attribute", item.el)
        src, src_ref = self.resolve(nodes, src_attr, "", item, f"{what}: source")
        tgt, tgt_ref = self.resolve(nodes, tgt_attr, "", item, f"{what}: target")
        if net.is_place(src) == net.is_place(tgt):
            kind = "places" if net.is_place(src) else "transitions"
            raise self.error(
                f"{what} joins two {kind} ({src!r} -> {tgt!r}); arcs join a place and a transition",
                item.el)
        if src_ref is not None:
            item.pnml["source_ref"] = src_ref
        if tgt_ref is not None:
            item.pnml["target_ref"] = tgt_ref
        return src, tgt

    def add_arcs(self, net: PetriNet, ctx: _NetContext,
                 merged: dict[tuple[str, str], tuple[_Item, list[_Item], int]], first_page: str | None) -> None:
        """Add one arc per (source, target), reporting arcs summed into one."""
        for (src, tgt), (item, others, total) in merged.items():
            if others:
                ids = ", ".join(repr(o.xml_id) for o in [item, *others])
                ctx.report.add("{n} parallel arcs summed",
                               f"arcs {ids} all join {src!r} -> {tgt!r}; kept as arc {item.xml_id!r} "
                               f"with the summed weight {total}", iso=True)
            meta = item.meta  # the item is done with: its meta is copied into the net
            pnml = self.node_pnml(item, first_page)
            if pnml:
                meta["pnml"] = pnml
            try:
                net.add_arc(src, tgt, total, id=None if item.xml_id in ctx.noid else item.id, meta=meta)
            except PetriNetError as exc:
                raise self.error(f"arc {item.xml_id!r}: {exc}", item.el) from None

    @staticmethod
    def node_pnml(item: _Item, first_page: str | None) -> dict[str, Any]:
        """The PNML record kept in a node's or arc's meta: ``item.pnml`` without ``ref``, with a page not the first."""
        pnml = item.pnml
        if "ref" in pnml:
            pnml = {k: v for k, v in pnml.items() if k != "ref"}
        if item.page is not None and item.page != first_page:
            pnml = {**pnml, "page": item.page}
        return pnml


def _default_timing(name: str, value: str | None) -> bool:
    """True for PIPE's defaults, which mean an untimed, unprioritised transition."""
    text = (value or "").strip().lower()
    if name == "rate":
        try:
            return float(text) == 1.0
        except ValueError:
            return False
    if name == "priority":
        return text in ("1", "0", "")
    return text in ("false", "")


def _owner_id(el: etree._Element | None) -> str | None:
    """The id of the nearest ancestor-or-self that has one."""
    while el is not None:
        if el.get("id") is not None:
            return el.get("id")
        el = el.getparent()
    return None


def _line(el: etree._Element) -> int | None:
    """The source line of ``el``, None when unknown (lxml-stubs type it loosely)."""
    line = el.sourceline
    return line if isinstance(line, int) else None


@dataclass
class _NetContext:
    report: ReadReport
    items: list[_Item] = field(default_factory=list)
    pages: list[dict[str, Any]] = field(default_factory=list)
    page_ids: dict[str, str] = field(default_factory=dict)
    references: list[dict[str, Any]] = field(default_factory=list)
    direct: int = 0
    noid: set[str] = field(default_factory=set)
    classes: dict[str, dict[str, str]] = field(default_factory=dict)  # PIPE <token> declarations
    final: list[tuple[str, int, etree._Element]] | None = None  # pm4py <finalmarkings>
    split: dict[str, list[str]] = field(default_factory=dict)


# ---------------------------------------------------------------- public API
@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector while a document is read.

    Reading builds many objects that live on (nodes, arcs, their meta); the collector's
    passes over them cost a third of the time of a 40,000-arc file and find nothing to free.
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _read(data: bytes, path: str | None, strict: bool = False) -> tuple[list[PetriNet], ReadReport]:
    with _collector_paused():
        tree = parse_untrusted(data, path)
        _refuse_xinclude(tree.getroot(), path)
        reader = _Reader(tree.getroot(), path)
        nets = reader.nets()
        report = reader.report
        del reader, tree  # freed now: the collector, once back, need not walk the tree's proxies
    if strict and not report.is_iso:
        problems = report.non_iso()
        listing = "; ".join(problems[:3]) + (f"; and {len(problems) - 3} more" if len(problems) > 3 else "")
        raise PNMLError(f"not ISO/IEC 15909-2 PNML (strict reading): {report.summary()}"
                        + (f" ({listing})" if listing else ""), path=path)
    from .nupn import attach_nupn

    for net in nets:
        vars(net)["pnml_report"] = report
        attach_nupn(net, path)  # the contest's unit tree, as plain data for the symbolic engine's order
    return nets, report


def _refuse_xinclude(root: etree._Element, path: str | None) -> None:
    """XInclude is never followed; a document that uses it is refused, not silently cut."""
    for el in root.iter(f"{{{_XINCLUDE_NS}}}*"):
        raise PNMLError(f"<{etree.QName(el).localname}> of XInclude ({el.get('href')!r}): included "
                        "documents are not followed; paste the included part into the file",
                        path=path, line=_line(el))


def report_of(net: PetriNet) -> ReadReport | None:
    """The reading report of a net read from PNML (None for a net built in code).

    It is an attribute outside the net's data, so it takes no part in equality
    and is not copied by ``net.copy()``.
    """
    report = vars(net).get("pnml_report")
    return report if isinstance(report, ReadReport) else None


def _choose(nets: list[PetriNet], net_id: str | None, path: str | None) -> PetriNet:
    if net_id is None:
        if len(nets) == 1:
            return nets[0]
        listing = ", ".join(f"{n.id!r}" + (f" ({n.name!r})" if n.name and n.name != n.id else "") for n in nets)
        raise PNMLError(
            f"the document holds {len(nets)} nets: {listing}; choose one with --net ID on the command line "
            "(net_id=ID in Python), or read them all with load_all", path=path)
    for net in nets:
        if net.id == net_id:
            return net
    for net in nets:
        if net.name == net_id:
            return net
    listing = ", ".join(repr(n.id) for n in nets)
    raise PNMLError(f"no net with id or name {net_id!r}; the document holds {listing}", path=path)


def loads_all(text_or_bytes: str | bytes, *, max_bytes: int = DEFAULT_MAX_BYTES,
              strict: bool = False) -> list[PetriNet]:
    """Every net of a PNML document given as text or bytes, in document order.

    Parameters
    ----------
    text_or_bytes : str or bytes
        The document. A ``str`` is taken as already decoded (its XML encoding
        declaration is ignored).
    max_bytes : int
        Refuse larger inputs (default 256 MiB).
    strict : bool
        Refuse anything that is not ISO/IEC 15909-2 PNML (old dialects, labels in
        ``<value>``, unknown elements, ...).

    Raises
    ------
    PNMLError
        Naming line and element, for anything that is not a valid P/T net.
    """
    return _read(as_bytes(text_or_bytes, max_bytes), None, strict)[0]


def loads(text_or_bytes: str | bytes, *, net_id: str | None = None, max_bytes: int = DEFAULT_MAX_BYTES,
          strict: bool = False) -> PetriNet:
    """The net of a PNML document given as text or bytes.

    ``net_id`` chooses one net (by id, then by name) of a document holding
    several; without it a document with several nets is an error that lists them.
    The reading report is :func:`report_of` the net (or use :func:`loads_with_report`).

    Examples
    --------
    >>> net = loads('''<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">
    ...   <net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="pg">
    ...     <place id="p"><initialMarking><text>2</text></initialMarking></place>
    ...     <transition id="t"/>
    ...     <arc id="a" source="p" target="t"><inscription><text>2</text></inscription></arc>
    ...   </page></net></pnml>''')
    >>> net.initial_marking.tokens, net.weight("p", "t")
    ((2,), 2)
    """
    return loads_with_report(text_or_bytes, net_id=net_id, max_bytes=max_bytes, strict=strict)[0]


def loads_with_report(text_or_bytes: str | bytes, *, net_id: str | None = None,
                      max_bytes: int = DEFAULT_MAX_BYTES, strict: bool = False) -> tuple[PetriNet, ReadReport]:
    """``(net, report)`` of a PNML document given as text or bytes; see :func:`loads`."""
    nets, report = _read(as_bytes(text_or_bytes, max_bytes), None, strict)
    return _choose(nets, net_id, None), report


def load_all(path_or_file: str | os.PathLike | IO[Any], *, max_bytes: int = DEFAULT_MAX_BYTES,
             strict: bool = False) -> list[PetriNet]:
    """Every net of a PNML file (a path or a file object), in document order."""
    data, path = read_source(path_or_file, max_bytes)
    return _read(data, path, strict)[0]


def load(
    path_or_file: str | os.PathLike | IO[Any], *, net_id: str | None = None, max_bytes: int = DEFAULT_MAX_BYTES,
    strict: bool = False,
) -> PetriNet:
    """The net of a PNML file (a path or a file object); see :func:`loads` for ``net_id``.

    Raises
    ------
    PNMLError
        With ``.path``, ``.line`` and ``.element_id`` set where known.
    """
    return load_with_report(path_or_file, net_id=net_id, max_bytes=max_bytes, strict=strict)[0]


def load_with_report(
    path_or_file: str | os.PathLike | IO[Any], *, net_id: str | None = None, max_bytes: int = DEFAULT_MAX_BYTES,
    strict: bool = False,
) -> tuple[PetriNet, ReadReport]:
    """``(net, report)``: the net of a PNML file and what the reader did with the file.

    ``report.summary()`` is one line naming the dialect and what was translated,
    ``report.details`` one line per element; see :class:`~.report.ReadReport`.
    """
    data, path = read_source(path_or_file, max_bytes)
    nets, report = _read(data, path, strict)
    return _choose(nets, net_id, path), report
