"""What a report holds: a title, sections, and in each section a list of blocks.

A block is a :class:`Paragraph`, :class:`Table`, :class:`Image`, :class:`CodeBlock`,
:class:`Link` or :class:`Summary`. The model knows nothing of HTML or markdown; the
writers (:mod:`.html`, :mod:`.markdown`) turn it into text. Paths of images and
linked files are relative to the report's folder, so the folder can be moved or
zipped whole and still opens from ``file://``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import PurePosixPath
from typing import Any, Literal

from ..files import json_text
from .errors import ReportError

__all__ = [
    "Block", "Cell", "CodeBlock", "Image", "IMAGE_SUFFIXES", "Link", "Paragraph", "Report",
    "Section", "Status", "Summary", "SummaryItem", "Table", "check_relative_path", "format_cell",
]

#: Picture formats a browser shows in ``<img>``.
IMAGE_SUFFIXES = (".png", ".svg", ".gif", ".jpg", ".jpeg", ".webp")

Cell = str | int | float | bool | None
Status = Literal["ok", "fail", "unknown"]
_STATUSES = ("ok", "fail", "unknown")
_URL = re.compile(r"^(https?|mailto):", re.IGNORECASE)


def check_relative_path(path: str, what: str) -> str:
    """``path`` as a forward-slash path inside the report folder, or a :class:`ReportError`.

    Refuses absolute paths, ``..`` parts, URLs and empty paths, so that a report never
    points outside its own folder.
    """
    if not isinstance(path, str) or not path.strip():
        raise ReportError(f"{what}: path must be a non-empty string, got {path!r}")
    text = path.replace("\\", "/")
    pure = PurePosixPath(text)
    if pure.is_absolute() or re.match(r"^[A-Za-z]:", text) or "://" in text:
        raise ReportError(f"{what}: path {path!r} must be relative to the report folder")
    if ".." in pure.parts:
        raise ReportError(f"{what}: path {path!r} must not leave the report folder ('..')")
    return str(pure)


def format_cell(value: Cell) -> str:
    """The text of one table cell: floats to 4 significant digits, None as an en dash."""
    if value is None:
        return "\u2013"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of plain text (escaped on output; no markup is interpreted)."""

    text: str


@dataclass(frozen=True)
class Table:
    """A table: ``header`` names the columns, each row holds one cell per column.

    Cells are str, int, float, bool or None (see :func:`format_cell`).
    """

    header: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    caption: str = ""

    def __post_init__(self) -> None:
        width = len(self.header)
        if width == 0:
            raise ReportError("table: the header names no column")
        for i, row in enumerate(self.rows):
            if len(row) != width:
                name = f"table {self.caption!r}" if self.caption else "table"
                raise ReportError(f"{name}: row {i} has {len(row)} cells, the header {width}")
            for j, cell in enumerate(row):
                if cell is not None and not isinstance(cell, str | int | float | bool):
                    raise ReportError(
                        f"table: row {i}, column {self.header[j]!r} holds a {type(cell).__name__}; "
                        "cells are str, int, float, bool or None"
                    )

    @classmethod
    def of(cls, header: Sequence[str], rows: Iterable[Sequence[Cell]], caption: str = "") -> Table:
        """A table from any sequences (lists are turned into tuples)."""
        return cls(tuple(str(h) for h in header), tuple(tuple(r) for r in rows), caption)


@dataclass(frozen=True)
class Image:
    """A picture file in the report folder (``path`` relative to it) with a caption."""

    path: str
    caption: str = ""
    alt: str = ""

    def __post_init__(self) -> None:
        clean = check_relative_path(self.path, "image")
        if PurePosixPath(clean).suffix.lower() not in IMAGE_SUFFIXES:
            raise ReportError(
                f"image {self.path!r}: not a picture a browser shows; use one of {', '.join(IMAGE_SUFFIXES)}"
            )
        object.__setattr__(self, "path", clean)


@dataclass(frozen=True)
class CodeBlock:
    """Preformatted text: code, DOT, JSON; ``language`` names it for the markdown fence."""

    text: str
    language: str = ""
    caption: str = ""

    @classmethod
    def json(cls, data: Any, caption: str = "") -> CodeBlock:
        """``data`` as indented JSON (keys in their given order)."""
        try:
            text = json_text(data, indent=2, default=_not_json)
        except TypeError as error:
            raise ReportError(f"JSON block {caption!r}: {error}") from None
        return cls(text, "json", caption)


def _not_json(value: object) -> Any:
    raise TypeError(f"a {type(value).__name__} is not JSON data")


@dataclass(frozen=True)
class Link:
    """A link to a file in the report folder (e.g. the PNML net) or to a web address."""

    target: str
    text: str = ""
    note: str = ""

    def __post_init__(self) -> None:
        if not (isinstance(self.target, str) and _URL.match(self.target)):
            object.__setattr__(self, "target", check_relative_path(self.target, "link"))

    @property
    def is_file(self) -> bool:
        """The link points to a file in the report folder (not a web address)."""
        return not _URL.match(self.target)


@dataclass(frozen=True)
class SummaryItem:
    """One line of a summary: a key, its value, an optional detail and status.

    ``status`` is ``"ok"``, ``"fail"``, ``"unknown"`` or None (no status shown); the
    detail is shown beneath the value (e.g. the witness of a property check).
    """

    key: str
    value: Cell
    detail: str = ""
    status: Status | None = None

    def __post_init__(self) -> None:
        if self.status is not None and self.status not in _STATUSES:
            raise ReportError(f"summary item {self.key!r}: status {self.status!r} is not one of {_STATUSES}")


@dataclass(frozen=True)
class Summary:
    """Key-value lines (property checks with witnesses, timings per stage, ...)."""

    items: tuple[SummaryItem, ...]
    caption: str = ""

    @classmethod
    def of(cls, pairs: Iterable[SummaryItem | tuple[str, Cell]], caption: str = "") -> Summary:
        """A summary from items or ``(key, value)`` pairs."""
        items = tuple(p if isinstance(p, SummaryItem) else SummaryItem(str(p[0]), p[1]) for p in pairs)
        return cls(items, caption)


Block = Paragraph | Table | Image | CodeBlock | Link | Summary
_BLOCKS = (Paragraph, Table, Image, CodeBlock, Link, Summary)


@dataclass
class Section:
    """A titled part of a report: blocks shown in the order added.

    The ``add_*`` methods append a block and return the section, so calls chain.
    """

    title: str
    blocks: list[Block] = field(default_factory=list)

    def add(self, block: Block) -> Section:
        """Append any block."""
        if not isinstance(block, _BLOCKS):
            raise ReportError(f"section {self.title!r}: cannot hold a {type(block).__name__}")
        self.blocks.append(block)
        return self

    def paragraph(self, text: str) -> Section:
        return self.add(Paragraph(text))

    def table(self, header: Sequence[str], rows: Iterable[Sequence[Cell]], caption: str = "") -> Section:
        return self.add(Table.of(header, rows, caption))

    def image(self, path: str, caption: str = "", alt: str = "") -> Section:
        return self.add(Image(path, caption, alt))

    def code(self, text: str, language: str = "", caption: str = "") -> Section:
        return self.add(CodeBlock(text, language, caption))

    def json(self, data: Any, caption: str = "") -> Section:
        return self.add(CodeBlock.json(data, caption))

    def link(self, target: str, text: str = "", note: str = "") -> Section:
        return self.add(Link(target, text, note))

    def summary(self, pairs: Iterable[SummaryItem | tuple[str, Cell]], caption: str = "") -> Section:
        return self.add(Summary.of(pairs, caption))


@dataclass
class Report:
    """A report: a title, an optional subtitle line, and sections in order.

    Examples
    --------
    >>> report = Report("Demo")
    >>> _ = report.section("Net").paragraph("The thesis example.").table(["place", "tokens"], [["p1", 1]])
    >>> [s.title for s in report.sections], len(report.sections[0].blocks)
    (['Net'], 2)
    """

    title: str
    subtitle: str = ""
    sections: list[Section] = field(default_factory=list)

    def section(self, title: str) -> Section:
        """Append a new section and return it."""
        section = Section(title)
        self.sections.append(section)
        return section

    def images(self) -> list[Image]:
        """Every image of the report, in order."""
        return [b for s in self.sections for b in s.blocks if isinstance(b, Image)]

    def file_links(self) -> list[Link]:
        """Every link to a file in the report folder, in order."""
        return [b for s in self.sections for b in s.blocks if isinstance(b, Link) and b.is_file]
