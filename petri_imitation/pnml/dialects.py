"""The pre-ISO PNML dialects that editors and robot frameworks still write.

- **PIPE** (the Platform Independent Petri net Editor): ``type="P/T net"``,
  labels in ``<value>``, token counts as ``Default,1`` (several token classes as
  ``Default,0,Writers,2``, declared by ``<token>`` elements of the net),
  ``<capacity><value>0</value>`` meaning no limit, GSPN data on transitions
  (``<rate>``, ``<timed>``, ``<infiniteServer>``, ``<priority>``,
  ``<orientation>``), arcs with ``<arcpath>`` points and ``<type value="normal"/>``.
- **JARP**, as Petri Net Plans (PNP) write their robot plans: no namespace,
  ``type="PTNet"``, every label in ``<value>``.
- **pm4py**: ``type=".../pnmlcoremodel"``, a ``<finalmarkings>`` element (the
  process model's goal), invisible transitions marked by a ProM toolspecific
  with ``activity="$invisible$"``.
- **SNAKES**: no type attribute, nodes directly under ``<net>``.

This module holds the dialect-specific pieces the reader calls: naming the
dialect, parsing PIPE's class-count values, refusing non-P/T arcs.
"""

from __future__ import annotations

import re

from lxml import etree

__all__ = [
    "PIPE", "JARP", "PM4PY", "SNAKES", "OTHER", "PIPE_TRANSITION_DATA", "PIPE_ARC_DATA",
    "detect_dialect", "parse_class_counts", "class_place_id", "arc_kind",
]

PIPE = "PIPE PNML"
JARP = "JARP PNML"
PM4PY = "pm4py PNML"
SNAKES = "SNAKES PNML"
OTHER = "PNML (non-standard)"

#: PIPE's per-transition labels of GSPN data: kept in ``meta["pipe"]``, not analysed.
PIPE_TRANSITION_DATA = ("orientation", "rate", "timed", "infiniteServer", "priority")
#: PIPE's per-arc labels kept in ``meta["pipe"]`` (``arcpath`` points are read separately).
PIPE_ARC_DATA = ("tagged",)

_CLASS_COUNTS = re.compile(r"^\s*[^,]+,\s*[+-]?\d+\s*(,\s*[^,]+,\s*[+-]?\d+\s*)*$")


def detect_dialect(namespace: str, net_types: list[str | None], has_token_classes: bool,
                   iso_ns: str, iso_type: str) -> str:
    """The dialect's name from the document's namespace and its nets' type attributes."""
    from .report import ISO_DIALECT

    if namespace == iso_ns and all(t is not None and t.strip() == iso_type for t in net_types):
        return ISO_DIALECT
    lowered = [(t or "").strip().lower() for t in net_types]
    if has_token_classes or any(t == "p/t net" for t in lowered):
        return PIPE
    if any(t == "ptnet" for t in lowered):
        return JARP
    if any(t.endswith("pnmlcoremodel") for t in lowered):
        return PM4PY
    if not namespace and any(t == "" for t in lowered):
        return SNAKES
    return OTHER


def is_class_counts(text: str) -> bool:
    """True for PIPE's ``Class,N[,Class,N...]`` form (a plain integer is not: answered without the regex)."""
    return not text.isdigit() and bool(_CLASS_COUNTS.match(text))


def parse_class_counts(text: str) -> list[tuple[str, str]]:
    """``[(class, count text)]`` of ``"Default,0,Writers,2"``; counts still unchecked.

    >>> parse_class_counts("Default,0, Writers,2")
    [('Default', '0'), ('Writers', '2')]
    """
    parts = [p.strip() for p in text.split(",")]
    return [(parts[i], parts[i + 1]) for i in range(0, len(parts) - 1, 2)]


def class_place_id(place_id: str, token_class: str) -> str:
    """The P/T place for one PIPE place and one token class: ``P0[Writers]``."""
    return f"{place_id}[{token_class}]"


def arc_kind(el: etree._Element, local: str) -> str | None:
    """The kind an arc declares (``"inhibitor"``, ``"reset"``, ...), None when none.

    Looks at a ``type`` attribute, PIPE's ``<type value="..."/>`` and a
    ``<type><text>...</text></type>`` label (``local`` is the namespace prefix of
    the document, ``""`` or ``"{ns}"``).
    """
    kind = el.get("type")
    if kind is not None:
        return kind.strip().lower()
    if len(el) == 0:
        return None
    wanted = (f"{local}type", f"{local}arctype")
    for child in el:
        if child.tag not in wanted:
            continue
        value = child.get("value")
        if value is None:
            text = child.find(f"{local}text")
            if text is None:
                text = child.find(f"{local}value")
            value = text.text if text is not None else None
        if value is not None:
            return value.strip().lower()
    return None
