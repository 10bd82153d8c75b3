"""Writing the JARP PNML that Petri Net Plans (PNP) tools read.

PNP's editor (Jarp) and its C++ plan loader read a namespace-free ``<pnml>`` whose
``<net type="PTNet">`` holds ``<place>``, ``<transition>`` and ``<arc>`` elements directly
(no ``<page>``), every label in ``<value>``: a place's ``<name>`` and ``<initialMarking>``,
a transition's ``<name>``, an arc's ``<inscription>``. Node ids are the net's ids; the
names are the net's names (PNP reads ``init``, ``goal``, ``ACTION.exec`` and the
conditions in transition names from them). Positions lay the nodes out on a grid, 60 px
apart, for the editor; the package's reader reads the file back to the same net
(:func:`petri_imitation.pnml.load`, dialect ``"JARP PNML"``).
"""

from __future__ import annotations

import os

from lxml import etree

from ..files import write_bytes_atomic
from ..petrinet.net import PetriNet

__all__ = ["dumps_jarp", "dump_jarp"]

_STEP = 60  # px between nodes of the layout grid
_COLUMNS = 12


def _value(parent: etree._Element, tag: str, text: str) -> None:
    label = etree.SubElement(parent, tag)
    etree.SubElement(label, "value").text = text


def _position(el: etree._Element, k: int) -> None:
    graphics = etree.SubElement(el, "graphics")
    row, col = divmod(k, _COLUMNS)
    etree.SubElement(graphics, "position", x=str(40 + _STEP * col), y=str(40 + 2 * _STEP * row + _STEP * (k % 2)))


def dumps_jarp(net: PetriNet) -> bytes:
    """The JARP PNML document of ``net`` (deterministic bytes, UTF-8, with an XML declaration)."""
    root = etree.Element("pnml")
    el = etree.SubElement(root, "net", id=net.id, type="PTNet")
    order = {node: k for k, node in enumerate([*net.place_ids, *net.transition_ids])}
    for pid, place in net.places.items():
        node = etree.SubElement(el, "place", id=pid)
        _position(node, order[pid])
        _value(node, "name", place.label)
        _value(node, "initialMarking", str(place.tokens))
    for tid, transition in net.transitions.items():
        node = etree.SubElement(el, "transition", id=tid)
        _position(node, order[tid])
        _value(node, "name", transition.label)
    for k, arc in enumerate(net.arcs):
        node = etree.SubElement(el, "arc", id=f"a{k}", source=arc.source, target=arc.target)
        _value(node, "inscription", str(arc.weight))
    etree.indent(root, space="  ")
    return bytes(etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True))


def dump_jarp(net: PetriNet, path: str | os.PathLike[str]) -> None:
    """Write ``net`` as JARP PNML to ``path`` (atomically)."""
    write_bytes_atomic(path, dumps_jarp(net))
