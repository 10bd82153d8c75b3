"""Asking a person for help: the interface a robot program implements, and three implementations.

When the robot meets an unknown error it sends a :class:`HelpRequest` to a
:class:`HelpProvider` and gets back a :class:`Correction` (the demonstrated motion, and the
scene after the correction when the helper tells it; by default the robot looks for itself)
or None (nobody helps: stop safely).

- :class:`CallbackHelp` wraps any function ``request -> Correction | None``;
- :class:`ScriptedHelp` is answered by a scripted demonstrator: a function that performs
  the correction in the world (``request -> motion``); the robot then perceives the scene;
- :class:`ConsoleHelp` prompts a person at a console: it writes the request to a text
  stream and waits for a line on another; the robot then perceives the scene.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, TextIO, runtime_checkable

from ..embodiment.protocols import Frame
from ..petrinet.marking import Marking
from ..states import Scene, describe_scene

__all__ = ["HelpRequest", "Correction", "HelpProvider", "CallbackHelp", "ScriptedHelp", "ConsoleHelp", "Person",
           "person_help"]


@dataclass(frozen=True)
class HelpRequest:
    """What the robot tells the person: the failed action, what it expected, what it sees.

    ``refused`` lists the reasons earlier corrections of this error were refused (empty on
    the first ask); ``wanted`` is the scene the robot expected (``expected`` decoded by the
    task net).
    """

    failed: str | None
    expected: Marking
    scene: Scene
    message: str
    refused: tuple[str, ...] = field(default=())
    wanted: Scene = field(default_factory=dict)

    def text(self) -> str:
        """The question, in words."""
        lines = [self.message, "I see: " + describe_scene(self.scene),
                 "Can you show me how to correct this? Put things right, then tell me."]
        lines += [f"(an earlier correction was refused: {r})" for r in self.refused]
        return "\n".join(lines)


@dataclass(frozen=True)
class Correction:
    """The person's answer: its motion model (e.g. a DMP or a trajectory), the scene after the
    correction when the helper tells it (None: the robot perceives it), and the robot's camera
    frames of the correction, when it watched (the robot then models the motion itself)."""

    scene: Scene | None = None
    motion: Any = None
    actor: str = "person"
    frames: tuple[Frame, ...] = ()


@runtime_checkable
class HelpProvider(Protocol):
    """Anything with ``ask(request) -> Correction | None``."""

    def ask(self, request: HelpRequest) -> Correction | None:
        """Answer one request; None when no help comes."""
        ...


class Person(Protocol):
    """A world's scripted person: ``correct(target)`` puts the blocks into ``target`` and returns what it did
    (raises ``LookupError`` when it cannot help)."""

    def correct(self, target: Scene) -> Any:
        ...


def person_help(world: Person) -> ScriptedHelp:
    """The world's scripted person as a help provider: it corrects towards the scene the robot expected."""
    return ScriptedHelp(lambda request: world.correct(request.wanted))


class CallbackHelp:
    """A help provider from a function ``request -> Correction | None``."""

    def __init__(self, callback: Callable[[HelpRequest], Correction | None]) -> None:
        self.callback = callback

    def ask(self, request: HelpRequest) -> Correction | None:
        return self.callback(request)


class ScriptedHelp:
    """Answered by a scripted demonstrator.

    ``demonstrate(request)`` performs the correction in the world and returns its motion
    (or raises ``LookupError`` when it knows no correction for this error: no help); the
    robot then perceives the scene. ``asked`` counts the requests answered.
    """

    def __init__(self, demonstrate: Callable[[HelpRequest], Any]) -> None:
        self.demonstrate = demonstrate
        self.asked = 0

    def ask(self, request: HelpRequest) -> Correction | None:
        try:
            motion = self.demonstrate(request)
        except LookupError:
            return None
        self.asked += 1
        frames: tuple[Frame, ...] = ()
        if isinstance(motion, dict) and "frames" in motion:  # the robot's camera watched the correction
            motion = dict(motion)
            frames = tuple(motion.pop("frames"))
        return Correction(None, motion, actor="scripted demonstrator", frames=frames)


class ConsoleHelp:
    """Prompts a person: writes the request to ``output``, reads a line from ``input``.

    An empty line or ``y`` means "corrected, look now"; ``n`` or end of input means no
    help. The robot then perceives the scene after the correction.
    """

    def __init__(self, input: TextIO | None = None, output: TextIO | None = None) -> None:
        self.input = input
        self.output = output

    def ask(self, request: HelpRequest) -> Correction | None:
        out = self.output if self.output is not None else sys.stdout
        inp = self.input if self.input is not None else sys.stdin
        out.write(request.text() + "\n[Enter when done, n for no] ")
        out.flush()
        answer = inp.readline()
        if not answer or answer.strip().lower() in ("n", "no"):
            return None
        return Correction(None, None, actor="person at the console")
