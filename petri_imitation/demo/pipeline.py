"""A pipeline of named stages with timings; each stage's artefacts become a section of the report.

A :class:`Stage` is a name, a title and a function ``run(context) -> StageResult``.
The :class:`StageResult` carries report blocks (pictures, tables, summaries,
links), lines for the short text summary the command line prints, and JSON-ready
data. :func:`run_pipeline` runs the stages in order, times each, calls an optional
``progress`` callback with :class:`ProgressEvent` objects, stops at the first
stage that raises (:class:`~.errors.StageFailed` names it) and writes the report.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, Literal

from ..files import json_text, write_text_atomic
from ..report import Block, Report, ReportFiles, SummaryItem, write_report
from .context import DemoContext
from .errors import DemoError, StageFailed

__all__ = ["DemoRun", "ProgressEvent", "ProgressCallback", "Stage", "StageResult", "StageTiming", "run_pipeline"]

EventKind = Literal["start", "advance", "done", "failed"]


@dataclass
class StageResult:
    """What one stage produced.

    ``blocks``: report blocks for its section (file paths relative to the output folder);
    ``summary``: short lines for the text summary; ``data``: JSON-ready facts for
    ``demo.json``; ``files``: files written, relative to the output folder; ``notes``:
    remarks shown at the end of the section (e.g. a fallback used).
    """

    blocks: list[Block] = field(default_factory=list)
    summary: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    files: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Stage:
    """One named step of the demo: ``run(context)`` returns a :class:`StageResult`."""

    name: str
    title: str
    run: Callable[[DemoContext], StageResult]
    description: str = ""


@dataclass(frozen=True)
class ProgressEvent:
    """A progress report: a stage starts, advances (``done`` of ``total`` steps), ends or fails."""

    kind: EventKind
    stage: str
    title: str
    index: int
    n_stages: int
    done: int = 0
    total: int | None = None
    seconds: float = 0.0
    message: str = ""


ProgressCallback = Callable[[ProgressEvent], None]


@dataclass(frozen=True)
class StageTiming:
    """Wall-clock seconds one stage took."""

    name: str
    title: str
    seconds: float


@dataclass
class DemoRun:
    """The finished run: per-stage results and timings, the report files, total seconds."""

    out: Path
    results: dict[str, StageResult]
    timings: list[StageTiming]
    report: ReportFiles | None
    seconds: float

    def summary_lines(self) -> list[str]:
        """Every stage's summary lines, in stage order."""
        return [line for result in self.results.values() for line in result.summary]


def _check_stages(stages: Sequence[Stage]) -> None:
    if not stages:
        raise DemoError("the pipeline has no stage")
    names = [s.name for s in stages]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise DemoError(f"stage names must be unique; repeated: {', '.join(twice)}")


def _section(report: Report, stage: Stage, result: StageResult, seconds: float) -> None:
    section = report.section(stage.title)
    if stage.description:
        section.paragraph(stage.description)
    for block in result.blocks:
        section.add(block)
    for note in result.notes:
        section.paragraph(f"Note: {note}")
    section.paragraph(f"Stage {stage.name!r} took {seconds:.2f} s.")


def _timings_section(report: Report, timings: list[StageTiming], total_s: float) -> None:
    items = [SummaryItem(f"{t.title} ({t.name})", f"{t.seconds:.2f} s") for t in timings]
    items.append(SummaryItem("total", f"{total_s:.2f} s"))
    report.section("Timings").summary(items, caption="Wall-clock time of each stage")


def _jsonable(value: Any) -> Any:
    """JSON for what ``json`` cannot write: mappings as dicts, arrays and sequences as lists, else text."""
    if isinstance(value, Mapping):
        return {str(k): v for k, v in value.items()}
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, tuple | set | frozenset):
        return list(value)
    return str(value)


def _write_json(path: Path, data: dict[str, Any]) -> None:
    write_text_atomic(path, json_text(data, indent=2, default=_jsonable) + "\n")


def _finish(report: Report, context: DemoContext, results: dict[str, StageResult],
            timings: list[StageTiming], total_s: float, failure: str | None) -> ReportFiles:
    _timings_section(report, timings, total_s)
    if failure is not None:
        report.section("Stopped").paragraph(failure)
    _write_json(context.out / "demo.json", {
        "parameters": context.parameters(),
        "stages": [{"name": t.name, "seconds": round(t.seconds, 4), "data": results[t.name].data,
                    "files": results[t.name].files} for t in timings],
        "failed": failure,
        "seconds": round(total_s, 4),
    })
    return write_report(report, context.out, footer=f"petri_imitation demo; total {total_s:.1f} s")


def _advance(emit: Callable[..., None], done: int, total: int | None = None, message: str = "") -> None:
    emit("advance", done=done, total=total, message=message)


def run_pipeline(
    stages: Sequence[Stage],
    context: DemoContext,
    *,
    report: Report | None = None,
    progress: ProgressCallback | None = None,
) -> DemoRun:
    """Run ``stages`` in order on ``context`` and write the report into ``context.out``.

    Writes ``report.html``, ``report.md`` and ``demo.json``. When a stage raises, the
    report of the stages before it is written with a note, and :class:`StageFailed`
    (naming the stage and the error) is raised.
    """
    _check_stages(stages)
    context.out.mkdir(parents=True, exist_ok=True)
    report = report if report is not None else Report("petri_imitation demo")
    results: dict[str, StageResult] = {}
    timings: list[StageTiming] = []
    started = time.perf_counter()
    n = len(stages)
    for index, stage in enumerate(stages, start=1):
        def emit(kind: EventKind, stage: Stage = stage, index: int = index, **fields: Any) -> None:
            if progress is not None:
                progress(ProgressEvent(kind, stage.name, stage.title, index, n, **fields))

        emit("start")
        context.attach_progress(partial(_advance, emit))
        t0 = time.perf_counter()
        try:
            result = stage.run(context)
            if not isinstance(result, StageResult):
                raise DemoError(f"returned a {type(result).__name__}, not a StageResult")
        except Exception as error:  # noqa: BLE001 - any failure stops the run, named by stage
            seconds = time.perf_counter() - t0
            emit("failed", seconds=seconds, message=str(error))
            failed = StageFailed(stage.name, index, n, error)
            files = _finish(report, context, results, timings, time.perf_counter() - started, str(failed))
            raise StageFailed(stage.name, index, n, error, files.html) from error
        finally:
            context.attach_progress(None)
        seconds = time.perf_counter() - t0
        results[stage.name] = result
        timings.append(StageTiming(stage.name, stage.title, seconds))
        _section(report, stage, result, seconds)
        emit("done", seconds=seconds)
    total = time.perf_counter() - started
    files = _finish(report, context, results, timings, total, None)
    return DemoRun(context.out, results, timings, files, total)
