"""This package's ``<toolspecific tool="petri_imitation" version="0.1">`` element.

It carries what P/T PNML has no label for, so that one file is enough to execute
a learned task net. Other tools ignore it, and the file still validates against
``ptnet.pntd`` (a toolspecific element may hold any XML). Its children, each
optional, on a net, page, place, transition or arc:

``<id>ORIGINAL</id>``
    The element's own id when it is not a valid ``xs:ID`` (NCName) and the
    writer had to escape it; the reader restores the original.
``<noid>arc1 arc2</noid>``
    On the net: the arcs the engine held without an id, whose ids the writer
    made up; the reader drops them again.
``<capacity>K</capacity>``
    On a place: its capacity (P/T PNML has no capacity label).
``<meta>{JSON object}</meta>``
    Every entry of the element's ``meta`` dict except ``"pnml"`` (and, on the
    net, ``"pnml_report"``): ``state`` of a place, ``action`` and ``motion`` of a
    transition, and anything else JSON can hold. Keys sorted, compact.
``<unknown>...</unknown>`` / ``<unknown label="name">...</unknown>``
    Elements the reader met but could not map (labels of other net types,
    non-grammar graphics), verbatim, so that they survive a round trip.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

__all__ = [
    "TOOL",
    "VERSION",
    "check_json",
    "encode_meta",
    "decode_meta",
    "is_ncname",
    "escape_id",
    "unescape_id",
]

#: The ``tool`` attribute of this package's toolspecific element.
TOOL = "petri_imitation"
#: The ``version`` attribute written (the format version, not the package version).
VERSION = "0.1"

_NCNAME = re.compile(r"^[A-Za-z_][A-Za-z0-9._-]*$")
_NAME_CHAR = re.compile(r"[A-Za-z0-9._-]")


def is_ncname(text: str) -> bool:
    """True when ``text`` is a (plain ASCII) NCName, i.e. a valid ``xs:ID``.

    Examples
    --------
    >>> is_ncname("p1"), is_ncname("1p"), is_ncname("p 1"), is_ncname("a:b")
    (True, False, False, False)
    """
    return bool(_NCNAME.match(text))


def escape_id(text: str) -> str:
    """A deterministic NCName for ``text``: each character outside ``[A-Za-z0-9._-]``
    becomes ``_xHHHH_`` (its code point), and a leading digit, dot or hyphen gets ``_``.

    Examples
    --------
    >>> escape_id("p 1"), escape_id("140521"), escape_id("a:b")
    ('p_x0020_1', '_140521', 'a_x003A_b')
    """
    out = "".join(c if _NAME_CHAR.match(c) else f"_x{ord(c):04X}_" for c in text)
    if not out or not (out[0].isascii() and (out[0].isalpha() or out[0] == "_")):
        out = "_" + out
    return out


_ESCAPE = re.compile(r"_x([0-9A-Fa-f]{4})_")


def unescape_id(text: str) -> str:
    """Undo :func:`escape_id`'s (and pm4py's, .NET's ``XmlConvert``) ``_xHHHH_`` escapes of
    characters outside ``[A-Za-z0-9._-]``; other text, the leading ``_`` included, is kept.

    Examples
    --------
    >>> unescape_id("green_C_blue_x002B_red"), unescape_id("p_x0020_1"), unescape_id("a_x0041_b")
    ('green_C_blue+red', 'p 1', 'a_x0041_b')
    """
    def decode(match: re.Match[str]) -> str:
        char = chr(int(match.group(1), 16))
        return match.group(0) if _NAME_CHAR.match(char) else char

    return _ESCAPE.sub(decode, text) if "_x" in text else text


def check_json(value: Any, where: str) -> None:
    """Raise ``TypeError`` naming the first part of ``value`` JSON cannot hold exactly.

    Allowed: None, bool, int, finite float, str, lists and tuples (read back as
    lists) and dicts with string keys.
    """
    if value is None or isinstance(value, (bool, str, int)):
        if isinstance(value, int) and not isinstance(value, bool) and type(value) is not int:
            raise TypeError(f"{where} is a {type(value).__name__}, not a plain int")
        return
    if isinstance(value, float):
        if not math.isfinite(value):
            raise TypeError(f"{where} is {value!r}, which JSON cannot hold")
        return
    if isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            check_json(item, f"{where}[{i}]")
        return
    if isinstance(value, dict):
        for key, item in value.items():
            if not isinstance(key, str):
                raise TypeError(f"{where} has the non-string key {key!r}")
            check_json(item, f"{where}[{key!r}]")
        return
    hint = " (convert arrays with .tolist())" if hasattr(value, "tolist") else ""
    raise TypeError(f"{where} is a {type(value).__name__}, which is not JSON-serialisable{hint}")


def encode_meta(meta: dict[str, Any]) -> str:
    """The JSON text of a meta dict (sorted keys, compact, UTF-8 kept)."""
    return json.dumps(meta, sort_keys=True, ensure_ascii=False, separators=(",", ":"), allow_nan=False)


def decode_meta(text: str) -> dict[str, Any]:
    """The meta dict of a ``<meta>`` element; ``ValueError`` when it is not a JSON object."""
    value = json.loads(text)
    if not isinstance(value, dict):
        raise ValueError("the <meta> element does not hold a JSON object")
    return value
