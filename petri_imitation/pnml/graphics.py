"""PNML graphics as plain dicts, checked against the rules of ``pnmlcoremodel.rng``.

Three kinds, as in the grammar:

``"node"`` (places, transitions, reference nodes, pages)
    ``{"position": (x, y), "dimension": (w, h), "fill": {...}, "line": {...}}``
``"edge"`` (arcs)
    ``{"positions": [(x, y), ...], "line": {...}}`` (the bend points, in order)
``"annotation"`` (name, initialMarking, inscription labels)
    ``{"offset": (x, y), "fill": {...}, "line": {...}, "font": {...}}``

Coordinates are floats; ``fill``, ``line`` and ``font`` map attribute names to
their string values (``{"color": "#ff0000", "width": "2"}``). Every key is
optional except those the grammar requires (a node's ``position``, an
annotation's ``offset``).
"""

from __future__ import annotations

import math
import re
from decimal import Decimal
from typing import Any

from lxml import etree

__all__ = ["parse_graphics", "build_graphics", "GraphicsError"]

_DECIMAL = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)$")
_POS_DECIMAL = re.compile(r"^\+?0*(\d*?)(?:\.(\d*?)0*)?$")

_ENUMS = {
    ("fill", "gradient-rotation"): {"vertical", "horizontal", "diagonal"},
    ("line", "shape"): {"line", "curve"},
    ("line", "style"): {"solid", "dash", "dot"},
    ("font", "decoration"): {"underline", "overline", "line-through"},
    ("font", "align"): {"left", "center", "right"},
}
_ATTRS = {
    "fill": {"color", "gradient-color", "gradient-rotation", "image"},
    "line": {"shape", "color", "width", "style"},
    "font": {"family", "style", "weight", "size", "decoration", "align", "rotation"},
}
_ALLOWED = {
    "node": {"position", "dimension", "fill", "line"},
    "edge": {"position", "line"},
    "annotation": {"offset", "fill", "line", "font"},
}


class GraphicsError(ValueError):
    """A graphics element or dict the grammar does not allow."""


def _is_positive_decimal(text: str) -> bool:
    """``positiveDecimal.content``: decimal > 0, at most 4 digits, at most 1 after the point."""
    text = text.strip()
    if not _DECIMAL.match(text) or text.startswith("-"):
        return False
    match = _POS_DECIMAL.match(text)
    if match is None:
        return False
    integer, fraction = match.group(1) or "", match.group(2) or ""
    if len(fraction) > 1 or len(integer) + len(fraction) > 4:
        return False
    return Decimal(text) > 0


def _check_attr(element: str, name: str, value: str) -> None:
    if name not in _ATTRS[element]:
        raise GraphicsError(f"<{element}> has no attribute {name!r}")
    allowed = _ENUMS.get((element, name))
    if allowed is not None and value not in allowed:
        raise GraphicsError(f"<{element} {name}={value!r}> is not one of {sorted(allowed)}")
    if (element, name) == ("line", "width") and not _is_positive_decimal(value):
        raise GraphicsError(f"<line width={value!r}> is not a positive decimal (max 999.9, 1 decimal)")
    if (element, name) == ("font", "rotation") and not _DECIMAL.match(value.strip()):
        raise GraphicsError(f"<font rotation={value!r}> is not a decimal")


def _pair(el: etree._Element, positive: bool) -> tuple[float, float]:
    keys = el.keys()
    if len(keys) != 2 or "x" not in keys or "y" not in keys:
        raise GraphicsError(f"<{etree.QName(el).localname}> needs exactly the attributes x and y")
    x, y = el.get("x", ""), el.get("y", "")  # present: the attribute set is exactly {x, y}
    for key, text in (("x", x), ("y", y)):
        ok = _is_positive_decimal(text) if positive else bool(_DECIMAL.match(text.strip()))
        if not ok:
            kind = "positive decimal (max 999.9, 1 decimal)" if positive else "decimal"
            raise GraphicsError(f"<{etree.QName(el).localname} {key}={text!r}> is not a {kind}")
    if len(el):
        raise GraphicsError(f"<{etree.QName(el).localname}> has child elements")
    return float(x), float(y)


def _lone_position(only: etree._Element) -> dict[str, Any] | None:
    """``{"position": (x, y)}`` when ``only``, the one child of a node's graphics, is a position; else None."""
    if not (isinstance(only.tag, str) and only.tag.rpartition("}")[2] == "position"):
        return None
    if only.tail and not only.tail.isspace():
        raise GraphicsError("<graphics> holds text")
    return {"position": _pair(only, positive=False)}


def parse_graphics(el: etree._Element, kind: str) -> dict[str, Any]:
    """The dict of a ``<graphics>`` element of ``kind`` "node", "edge" or "annotation".

    Raises :class:`GraphicsError` when the element breaks the grammar (the
    reader then keeps it verbatim instead).
    """
    if el.attrib:
        raise GraphicsError("<graphics> takes no attributes")
    if (el.text or "").strip():
        raise GraphicsError("<graphics> holds text")
    if kind == "node" and len(el) == 1:  # the common <graphics><position x=".." y=".."/></graphics>
        lone = _lone_position(el[0])
        if lone is not None:
            return lone
    out, positions = _graphics_children(el, kind)
    if kind == "edge" and positions:
        out["positions"] = positions
    _require_anchor(kind, out, "<position>", "<offset>")
    return out


def _graphics_children(el: etree._Element, kind: str) -> tuple[dict[str, Any], list[tuple[float, float]]]:
    """The children of ``<graphics>``: by name, and an edge's positions in order."""
    out: dict[str, Any] = {}
    positions: list[tuple[float, float]] = []
    for child in el:
        if not isinstance(child.tag, str):
            continue  # comments and processing instructions
        tail = child.tail
        if tail and not tail.isspace():
            raise GraphicsError("<graphics> holds text")
        name = child.tag.rpartition("}")[2]
        if name not in _ALLOWED[kind]:
            raise GraphicsError(f"<{name}> is not allowed in the graphics of a {kind}")
        if name == "position" and kind == "edge":
            positions.append(_pair(child, positive=False))
            continue
        if name in out:
            raise GraphicsError(f"<graphics> has two <{name}> elements")
        out[name] = _graphics_value(child, name)
    return out, positions


def _require_anchor(kind: str, graphics: dict[str, Any], position: str, offset: str) -> None:
    """A node's graphics need a position, a label's an offset (named ``position`` / ``offset`` in the error)."""
    if kind == "node" and "position" not in graphics:
        raise GraphicsError(f"the graphics of a node need a {position}")
    if kind == "annotation" and "offset" not in graphics:
        raise GraphicsError(f"the graphics of a label need an {offset}")


def _graphics_value(child: etree._Element, name: str) -> tuple[float, float] | dict[str, str]:
    """The value of one child ``<name>`` of ``<graphics>``: a pair, or its attributes (checked)."""
    if name in ("position", "offset"):
        return _pair(child, positive=False)
    if name == "dimension":
        return _pair(child, positive=True)
    if len(child) or (child.text or "").strip():
        raise GraphicsError(f"<{name}> has content")
    attrs = {str(k): str(v) for k, v in child.attrib.items()}  # parsed attributes are str
    for k, v in attrs.items():
        _check_attr(name, k, v)
    return attrs


def format_number(value: Any) -> str:
    """A number as an ``xs:decimal`` (no exponent): 10.0 -> "10", 1e-07 -> "0.0000001"."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise GraphicsError(f"coordinate {value!r} is not a number")
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        raise GraphicsError(f"coordinate {value!r} is not finite")
    if value.is_integer() and abs(value) < 1e16:
        return str(int(value))
    text = repr(value)
    if "e" in text or "E" in text:
        text = format(Decimal(text), "f")
    return text


def _pair_el(parent: etree._Element, tag: str, value: Any, positive: bool) -> etree._Element:
    try:
        x, y = value
    except (TypeError, ValueError):
        raise GraphicsError(f"{tag} must be a pair (x, y), got {value!r}") from None
    el = etree.SubElement(parent, tag)
    for key, v in (("x", x), ("y", y)):
        text = format_number(v)
        if positive and not _is_positive_decimal(text):
            raise GraphicsError(f"{tag} {key}={text} is not a positive decimal (max 999.9, 1 decimal)")
        el.set(key, text)
    return el


def build_graphics(parent: etree._Element, graphics: dict[str, Any], kind: str, ns: str) -> etree._Element:
    """Append a ``<graphics>`` element for ``graphics`` (a dict as above) to ``parent``.

    Children are written in a fixed order; attributes sorted. Raises
    :class:`GraphicsError` when the dict cannot be written validly.
    """
    if not isinstance(graphics, dict):
        raise GraphicsError(f"graphics must be a dict, got {type(graphics).__name__}")
    allowed = {"node": ["position", "dimension", "fill", "line"],
               "edge": ["positions", "line"],
               "annotation": ["offset", "fill", "line", "font"]}[kind]
    unknown = set(graphics) - set(allowed)
    if unknown:
        raise GraphicsError(f"graphics of a {kind} cannot hold {sorted(unknown)}")
    _require_anchor(kind, graphics, "'position'", "'offset'")
    el = etree.SubElement(parent, f"{{{ns}}}graphics")
    for key in allowed:
        if key not in graphics:
            continue
        value = graphics[key]
        if key == "positions":
            for point in value:
                _pair_el(el, f"{{{ns}}}position", point, positive=False)
        elif key in ("position", "offset", "dimension"):
            _pair_el(el, f"{{{ns}}}{key}", value, positive=key == "dimension")
        else:
            _attrs_el(el, f"{{{ns}}}{key}", key, value)
    return el


def _attrs_el(parent: etree._Element, tag: str, key: str, value: Any) -> etree._Element:
    """Append ``<key>`` with the attributes of the dict ``value`` (sorted, each checked)."""
    if not isinstance(value, dict):
        raise GraphicsError(f"{key} must be a dict of attributes, got {value!r}")
    child = etree.SubElement(parent, tag)
    for name in sorted(value):
        text = value[name]
        if not isinstance(text, str):
            raise GraphicsError(f"{key} attribute {name!r} must be a string, got {text!r}")
        _check_attr(key, name, text)
        child.set(name, text)
    return child
