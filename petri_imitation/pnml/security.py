"""Reading untrusted XML safely: size limit, no entities, no DTD, no network.

Every document the reader parses goes through :func:`parse_untrusted`. The lxml
parser is configured with ``resolve_entities=False, no_network=True,
load_dtd=False, dtd_validation=False, huge_tree=False`` (libxml2's default
limits on depth and text size stay on), and a document whose DOCTYPE declares
entities or names an external DTD is refused before any tree is built
(billion laughs, external entities such as ``file:///etc/passwd``, external
DTDs fetched over the network).
"""

from __future__ import annotations

import io
import os
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any, AnyStr, Protocol, cast

from lxml import etree

from .errors import PNMLError

__all__ = ["DEFAULT_MAX_BYTES", "read_source", "parse_untrusted", "safe_parser"]

#: Default limit on the size of a PNML input, bytes (256 MiB).
DEFAULT_MAX_BYTES = 256 * 1024 * 1024

_DOCTYPE = re.compile(rb"<!DOCTYPE", re.IGNORECASE)
_ENTITY = re.compile(rb"<!ENTITY", re.IGNORECASE)
_EXTERNAL_ID = re.compile(rb"<!DOCTYPE\s+[^\s\[>]+\s+(SYSTEM|PUBLIC)\b", re.IGNORECASE)


def safe_parser() -> etree.XMLParser:
    """The hardened lxml parser used for every input (a fresh one per call)."""
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_blank_text=False,
    )


def read_source(
    source: str | os.PathLike | IO[Any], max_bytes: int = DEFAULT_MAX_BYTES
) -> tuple[bytes, str | None]:
    """The bytes of a path or a binary/text file object, refused beyond ``max_bytes``.

    Returns ``(data, path)``; ``path`` is the file name when known (for messages).
    """
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        try:
            size = os.path.getsize(path)
        except OSError as exc:
            raise PNMLError(f"cannot read PNML file: {exc.strerror or exc}", path=path) from None
        if size > max_bytes:
            raise PNMLError(_too_big(max_bytes, size), path=path)
        try:
            with open(path, "rb") as handle:
                data = handle.read(size + 1)  # read(n) reserves n bytes first: not max_bytes
                if len(data) > size:  # grew while we looked: read on, a chunk at a time, up to the limit
                    data += _read_chunks(handle.read, max_bytes + 1 - len(data))
        except OSError as exc:
            raise PNMLError(f"cannot read PNML file: {exc.strerror or exc}", path=path) from None
        if len(data) > max_bytes:  # grew while we looked
            raise PNMLError(_too_big(max_bytes), path=path)
        return data, path
    name = getattr(source, "name", None)
    path = os.fspath(name) if isinstance(name, (str, os.PathLike)) else None
    read = getattr(source, "read", None)
    if read is None:
        raise PNMLError(f"expected a path or a file object, got {type(source).__name__}")
    chunks = _read_chunks(read, max_bytes + 1)
    stream_data = _text_to_bytes(chunks) if isinstance(chunks, str) else chunks
    if len(stream_data) > max_bytes:
        raise PNMLError(_too_big(max_bytes), path=path)
    return bytes(stream_data), path


def _read_chunks(read: Callable[[int], AnyStr], limit: int, chunk: int = 1 << 20) -> AnyStr:
    """Up to ``limit`` bytes (or characters) from ``read``, a megabyte at a time, so that a small
    stream does not reserve ``limit`` bytes at once."""
    parts: list[AnyStr] = []
    got = 0
    while got < limit:
        part = read(min(chunk, limit - got))
        if not part:
            break
        parts.append(part)
        got += len(part)
    if not parts:
        return read(0)  # b"" or "", as the stream gives
    return parts[0][:0].join(parts)


def _too_big(max_bytes: int, size: int | None = None) -> str:
    got = f" ({size} bytes)" if size is not None else ""
    return (
        f"input is larger than the PNML size limit of {max_bytes} bytes{got} "
        "(max_bytes in the Python API)"
    )


_XML_DECL = re.compile(r"^\ufeff?\s*<\?xml[^>]*\?>")


def _text_to_bytes(text: str) -> bytes:
    """UTF-8 bytes of an already decoded document (its encoding declaration dropped)."""
    return _XML_DECL.sub("", text, count=1).encode("utf-8")


def as_bytes(text_or_bytes: str | bytes | bytearray | memoryview, max_bytes: int) -> bytes:
    """Bytes of a document given as text or bytes, refused beyond ``max_bytes``."""
    if isinstance(text_or_bytes, str):
        data = _text_to_bytes(text_or_bytes)
    elif isinstance(text_or_bytes, (bytes, bytearray, memoryview)):
        data = bytes(text_or_bytes)
    else:
        raise PNMLError(f"expected str or bytes, got {type(text_or_bytes).__name__}")
    if len(data) > max_bytes:
        raise PNMLError(_too_big(max_bytes, len(data)))
    return data


def parse_untrusted(data: bytes, path: str | None = None) -> etree._ElementTree:
    """Parse ``data`` with the hardened parser; refuse entity declarations and external DTDs.

    Raises
    ------
    PNMLError
        For a DOCTYPE with entity declarations or an external DTD, and for XML
        that is not well-formed (with line and column).
    """
    # A cheap scan first, so that no entity declaration reaches libxml2 at all
    # (UTF-16/32 documents are scanned decoded; the check after parsing is a
    # second line of defence).
    _refuse_no_xml(data, path)
    scanned = _scannable(data)
    match = _DOCTYPE.search(scanned)
    if match is not None:
        _refuse_doctype(scanned, match.start(), path)
    try:
        tree = etree.parse(io.BytesIO(data), safe_parser())
    except etree.XMLSyntaxError as exc:
        line, column = (exc.position if exc.position else (exc.lineno, None))
        message = exc.msg or str(exc)
        message = re.sub(r",? line \d+, column \d+(?: \(.*\))?$", "", message)
        message = _plain_limits(message)
        raise PNMLError(
            f"XML is not well-formed: {message}", path=path, line=line, column=column
        ) from None
    docinfo = cast(_DocInfo, tree.docinfo)
    dtd = docinfo.internalDTD
    if dtd is not None and (list(dtd.iterentities()) or dtd.system_url or dtd.external_id):
        raise PNMLError(
            "refusing a DOCTYPE that declares entities or names an external DTD "
            "(PNML needs neither)",
            path=path,
        )
    if docinfo.system_url or docinfo.public_id:
        raise PNMLError("refusing a DOCTYPE that names an external DTD", path=path)
    return tree


def _refuse_no_xml(data: bytes, path: str | None) -> None:
    """A clear error for an empty file or one of NUL bytes only (libxml2 says "Document is empty")."""
    if not data.strip():
        raise PNMLError("the file is empty (0 bytes of XML)", path=path)
    if data.count(0) == len(data):
        raise PNMLError(f"the file holds no XML: all of its {len(data)} bytes are NUL (0x00)", path=path)
    if data[:1] == b"\x00" and not any(data.startswith(mark) for mark, _ in _WIDE_BOMS):
        raise PNMLError("the file does not start with XML: it begins with NUL bytes", path=path, line=1)


def _plain_limits(message: str) -> str:
    """libxml2's safety-limit messages, without the parser option they name (no flag of ours)."""
    if "XML_PARSE_HUGE" not in message and "huge" not in message.lower():
        return message
    message = re.sub(r",?\s*use XML_PARSE_HUGE option", "", message).strip()
    return (f"{message} (the document exceeds the XML parser's safety limits on nesting depth and "
            "text size; such input is refused)")


class _DTD(Protocol):
    """The parts of ``lxml.etree.DTD`` read here (lxml-stubs 0.5 does not declare them)."""

    system_url: str | None
    external_id: str | None

    def iterentities(self) -> Iterator[object]: ...


class _DocInfo(Protocol):
    """The parts of ``lxml.etree.DocInfo`` read here (lxml-stubs 0.5 lacks ``system_url``)."""

    internalDTD: _DTD | None
    system_url: str | None
    public_id: str | None


_WIDE_BOMS = (
    (b"\x00\x00\xfe\xff", "utf-32-be"), (b"\xff\xfe\x00\x00", "utf-32-le"),
    (b"\xfe\xff", "utf-16-be"), (b"\xff\xfe", "utf-16-le"),
    (b"\x00\x00\x00<", "utf-32-be"), (b"<\x00\x00\x00", "utf-32-le"),
    (b"\x00<", "utf-16-be"), (b"<\x00", "utf-16-le"),
)


def _scannable(data: bytes) -> bytes:
    """``data`` itself, or its UTF-8 re-encoding when it is in a UTF-16/32 encoding."""
    for mark, encoding in _WIDE_BOMS:
        if data.startswith(mark):
            return data.decode(encoding, errors="replace").encode("utf-8")
    return data


def _refuse_doctype(data: bytes, start: int, path: str | None) -> None:
    line = data.count(b"\n", 0, start) + 1
    if _ENTITY.search(data, start):
        raise PNMLError(
            "refusing a DOCTYPE with entity declarations (PNML needs none; "
            "entities enable billion-laughs and external-entity attacks)",
            path=path,
            line=line,
        )
    if _EXTERNAL_ID.match(data, start):
        raise PNMLError(
            "refusing a DOCTYPE that names an external DTD (PNML needs none)",
            path=path,
            line=line,
        )


def is_file_path(source: object) -> bool:
    """True for str and path-like objects (as opposed to file objects)."""
    return isinstance(source, (str, os.PathLike, Path))
