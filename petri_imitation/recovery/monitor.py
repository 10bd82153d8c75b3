"""Execution monitoring: a perceived scene read against the marking the net expects (thesis figure 6.2).

After each action the perceived object states are read by the task net's codec
(:meth:`petri_imitation.task.TaskNet.read`): one token in the place of each block's state. A
block whose state has no place in the net is an *unknown state*; a block of the task not
perceived is *missing*. When the observed marking differs from the marking the fired
transition should have produced, the transition has failed; the report names the places
that differ.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..petrinet.marking import Marking
from ..states import ObjectState, Scene
from ..task.tasknet import SceneReading, TaskNet

__all__ = ["MonitorReport", "compare"]


@dataclass(frozen=True)
class MonitorReport:
    """The outcome of one action as the monitor sees it.

    ``ok`` is True when the observed marking equals the expected one and every block's state
    is known. ``missing`` are places the net expected marked that are not; ``unexpected``
    places marked that the net did not expect; ``unknown`` perceived states without a place;
    ``unseen`` the task's blocks not perceived.
    """

    transition: str | None
    expected: Marking
    reading: SceneReading
    missing: tuple[str, ...] = field(default=())
    unexpected: tuple[str, ...] = field(default=())

    @property
    def observed(self) -> Marking:
        return self.reading.marking

    @property
    def unknown(self) -> tuple[ObjectState, ...]:
        return self.reading.unplaced

    @property
    def unseen(self) -> tuple[str, ...]:
        return self.reading.missing

    @property
    def ok(self) -> bool:
        return not (self.missing or self.unexpected or self.unknown or self.unseen)

    def describe(self) -> str:
        """One line: which transition failed and which places differ."""
        if self.ok:
            return f"{self.transition or 'step'}: as expected"
        parts = []
        if self.missing:
            parts.append("expected but absent: " + ", ".join(self.missing))
        if self.unexpected:
            parts.append("present but not expected: " + ", ".join(self.unexpected))
        if self.unknown:
            parts.append("unknown states: " + "; ".join(s.describe() for s in self.unknown))
        if self.unseen:
            parts.append("not seen: " + ", ".join(self.unseen))
        return f"transition {self.transition or '?'} failed: " + "; ".join(parts)

    def to_dict(self) -> dict[str, Any]:
        return {
            "transition": self.transition, "ok": self.ok, "missing": list(self.missing),
            "unexpected": list(self.unexpected), "unknown": [s.place_id() for s in self.unknown],
            "unseen": list(self.unseen),
        }


def compare(task: TaskNet, expected: Marking, scene: Scene, transition: str | None = None) -> MonitorReport:
    """Compare the perceived ``scene`` with the ``expected`` marking of ``task`` after ``transition`` fired."""
    reading = task.read(scene)
    net = task.net
    exp = net.marking(expected)
    pairs = list(zip(net.place_ids, exp.tokens, reading.marking.tokens, strict=True))
    missing = tuple(p for p, e, o in pairs if e > o)
    unexpected = tuple(p for p, e, o in pairs if o > e)
    return MonitorReport(transition, exp, reading, missing, unexpected)
