"""Faults for recovery experiments: a seeded mix, and what each does to a run in the world of true states.

Kinds (``FAULT_KINDS``), each striking one action of the nominal run ``t1 t2 t3``:

- ``interference`` (known): a person rearranges the blocks during the action into another
  valid marking of the task (one the robot did not expect);
- ``help`` (known): a person also does the next step of the task;
- ``slide`` (unknown): a block put on the table slides on to the centre position ``C``;
- ``misalign_small``: the stacked block lands slightly off-centre, within the perception's
  tolerance: nothing to recover;
- ``misalign_medium`` (unknown): it lands misaligned and stays (the thesis's error; the tilted
  block hides the one to its right from the camera);
- ``misalign_large``: symbolic world: it falls off its supports back to the table at ``R``, its
  start (known); physical world: it slips off red and stands on its end beside blue (unknown: the
  person turns it flat as they put it back, and the robot learns the path and the turn);
- ``fall``: the moved block falls off the table: physically unrecoverable, the robot stops safely;
- ``noise``: symbolic world: one look after the action is wrong (a block seen at ``?``), the next
  look is right; physical world: the camera's first frame after the action is blank (a glitch);
- ``none``: no fault.

A fault's *variant* names what a person would have to teach (``slide:t1``); the same
variant needs teaching once.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..embodiment.physical import PhysicalWorld
from ..embodiment.symbolic import Fault, SymbolicWorld
from ..petrinet.marking import Marking
from ..recovery.errors import RecoveryError
from ..states import LOCATIONS, ObjectState, parse_place_id
from ..task.tasknet import TaskNet

__all__ = ["FAULT_KINDS", "TEACHABLE", "FaultSpec", "parse_mix", "draw_faults", "world_for", "physical_world_for",
           "PHYSICAL_OFFSETS_MM"]

FAULT_KINDS = ("none", "interference", "help", "slide", "misalign_small", "misalign_medium", "misalign_large",
               "fall", "noise")
TEACHABLE = ("slide", "misalign_medium", "misalign_large")
"""Kinds whose first occurrence may need a person (in the symbolic world ``misalign_large`` is known)."""
PHYSICAL_OFFSETS_MM = {"slide": 20.0, "misalign_small": 3.0, "misalign_medium": 14.0, "misalign_large": 40.0,
                       "fall": 400.0}
"""In the physical world, how far along x (mm) a fault shifts the release point of its action.

Measured outcomes (plain hand, seed 0): red released 20 mm right of CL ends at C (a slide to an
unknown state); green 3 mm off-centre on blue+red is within the 6 mm tolerance; 14 mm off it
stays misaligned; 40 mm off it slips off red and stands on its end beside blue (NAO arms); 400 mm off the
table it falls to the floor (out of sight: unrecoverable). (At 50 mm green tips onto its side
beside blue, which the scripted person cannot turn back: not used.) ``slide`` shifts red on
towards the centre."""
DEFAULT_MIX = "interference=2,help=1,slide=1,misalign_small=1,misalign_medium=2,misalign_large=1,fall=0.5,noise=1"


@dataclass(frozen=True)
class FaultSpec:
    """One episode's fault: ``kind``, the nominal ``step`` it strikes (0-based), its ``variant``.

    ``target``: for ``interference``, the place ids of the marking the person leaves;
    ``blunders``: wrong corrections the person makes before the right one.
    """

    kind: str
    step: int
    variant: str
    target: tuple[str, ...] = ()
    blunders: int = 0


def parse_mix(text: str) -> dict[str, float]:
    """``"interference=2,slide=1"`` as weights; ``misalign=w`` shares ``w`` among the three sizes."""
    mix: dict[str, float] = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        name, _, value = item.partition("=")
        try:
            weight = float(value) if value else 1.0
        except ValueError:
            raise RecoveryError(f"fault mix item {item!r}: weight {value!r} is not a number") from None
        names = [f"misalign_{s}" for s in ("small", "medium", "large")] if name == "misalign" else [name]
        for n in names:
            if n not in FAULT_KINDS:
                raise RecoveryError(f"fault mix item {item!r}: unknown kind {name!r}; known: "
                                    + ", ".join(FAULT_KINDS + ("misalign",)))
            if not 0 <= weight < float("inf"):  # also refuses nan
                raise RecoveryError(f"fault mix item {item!r}: weight must be a finite number >= 0")
            mix[n] = mix.get(n, 0.0) + weight / len(names)
    if sum(mix.values()) <= 0:
        raise RecoveryError(f"fault mix {text!r} has no positive weight")
    return mix


def _draw_one(kind: str, rng: np.random.Generator, run: list[Marking], plan: list[str], valid: list[Marking],
              blunder_rate: float, slide_steps: Sequence[int] | None) -> FaultSpec:
    if kind == "interference":
        return _interference(rng, run, valid, plan)
    last = len(plan) - 1
    if kind == "help":
        return FaultSpec(kind, int(rng.integers(0, last)), kind)
    if kind == "slide":
        steps = list(slide_steps) if slide_steps is not None else list(range(last))
        step = steps[int(rng.integers(0, len(steps)))]
        return FaultSpec(kind, step, f"slide:{plan[step]}", blunders=int(rng.random() < blunder_rate))
    if kind.startswith("misalign"):
        return FaultSpec(kind, last, f"{kind}:{plan[last]}", blunders=int(rng.random() < blunder_rate))
    if kind in ("fall", "noise"):
        return FaultSpec(kind, int(rng.integers(0, len(plan))), kind)
    return FaultSpec("none", 0, "none")


def draw_faults(run: list[Marking], plan: list[str], valid: list[Marking], n: int, seed: int,
                mix: Mapping[str, float], blunder_rate: float = 0.0,
                slide_steps: Sequence[int] | None = None) -> list[FaultSpec]:
    """``n`` faults drawn with ``numpy.random.default_rng(seed)`` from ``mix``.

    ``run``: the nominal markings (start to goal), ``plan`` its transitions, ``valid`` every
    reachable marking of the task (the person's interference picks one the robot did not expect);
    ``slide_steps``: the steps a slide may strike (default every table placement; in the
    physical world only ``t1``: blue sliding on towards red is stopped by red).
    """
    rng = np.random.default_rng(seed)
    kinds = sorted(mix)
    p = np.array([mix[k] for k in kinds], dtype=float)
    p /= p.sum()
    out = []
    for _ in range(n):
        kind = kinds[int(rng.choice(len(kinds), p=p))]
        out.append(_draw_one(kind, rng, run, plan, valid, blunder_rate, slide_steps))
    return out


def _interference(rng: np.random.Generator, run: list[Marking], valid: list[Marking], plan: list[str]) -> FaultSpec:
    step = int(rng.integers(0, len(plan)))
    others = [m for m in valid if m != run[step + 1]]
    target = others[int(rng.integers(0, len(others)))]
    ids = tuple(p for p, n in zip(target.place_ids or (), target.tokens, strict=True) if n)
    return FaultSpec("interference", step, "interference", ids)


def _outcome(spec: FaultSpec) -> Fault | None:
    """The effect of a fault on the action it strikes, as a function of (before, after, transition)."""
    def interfere(before: dict, after: dict, t: str) -> dict:
        return {s.block: s for s in (parse_place_id(p) for p in spec.target)}

    def moved(before: dict, after: dict) -> list[str]:
        return sorted(b for b in after if after[b] != before.get(b))

    def slide(before: dict, after: dict, t: str) -> dict:
        out = dict(after)
        for b in moved(before, after):
            out[b] = ObjectState(b, "C", after[b].support)
        return out

    def misalign(before: dict, after: dict, t: str) -> dict:
        out = dict(after)
        for b in moved(before, after):
            out[b] = ObjectState(b, after[b].location, after[b].support, aligned=False)
        return out

    def fall_back(before: dict, after: dict, t: str) -> dict:
        return dict(before)

    def fall_off(before: dict, after: dict, t: str) -> dict:
        return {b: s for b, s in after.items() if b not in moved(before, after)}

    table: dict[str, Fault | None] = {
        "interference": interfere, "slide": slide, "misalign_medium": misalign, "misalign_large": fall_back,
        "fall": fall_off, "misalign_small": None, "noise": None, "none": None, "help": None,
    }
    return table[spec.kind]


def physical_world_for(spec: FaultSpec, task: TaskNet, run: list[Marking], *, seed: int = 0,
                       executor: str = "hand", offset_mm: float | None = None) -> PhysicalWorld:
    """The physical block world of ``task`` at its start with ``spec``'s fault: a shifted release
    (``offset_mm`` overrides the kind's :data:`PHYSICAL_OFFSETS_MM`), a person's rearrangement, a
    camera glitch."""
    from ..world.layout import TASKS
    from .session import physical_world

    options: dict[str, Any] = {}
    if spec.kind in PHYSICAL_OFFSETS_MM:
        shift = PHYSICAL_OFFSETS_MM[spec.kind] if offset_mm is None else offset_mm
        if spec.kind == "slide" and _moved_location(task, run, spec.step) > 2:
            shift = -shift
        options["offsets_mm"] = {spec.step: shift}
    elif spec.kind == "interference":
        options["arrange"] = {spec.step: {s.block: s for s in (parse_place_id(p) for p in spec.target)}}
    elif spec.kind == "help":
        options["arrange"] = {spec.step: task.scene(run[spec.step + 2])}
    elif spec.kind == "noise":
        options["glitch_after"] = {spec.step}
    name = task.net.name or ""
    home = TASKS[name].initial_x_mm if name in TASKS else {}
    return physical_world(task.scene(task.net.initial_marking), home, seed=seed, executor=executor,
                          positions_mm=task.positions_mm,
                          person_blunders=spec.blunders, **options)


def _moved_location(task: TaskNet, run: list[Marking], step: int) -> int:
    """Index in LOCATIONS of where the action of ``step`` puts its block (2 = C)."""
    after = task.scene(run[step + 1])
    before = task.scene(run[step])
    moved = [s for b, s in after.items() if before.get(b) != s]
    return LOCATIONS.index(moved[0].location) if moved and moved[0].location in LOCATIONS else 2


def _corrupt(step: int) -> Callable[[dict[str, ObjectState]], dict[str, ObjectState]]:
    def corrupt(scene: dict[str, ObjectState]) -> dict[str, ObjectState]:
        block = sorted(scene)[step % len(scene)]
        s = scene[block]
        return {**scene, block: ObjectState(block, "?", s.support, s.aligned)}

    return corrupt


def world_for(spec: FaultSpec, task: TaskNet, run: list[Marking]) -> SymbolicWorld:
    """The symbolic world of ``task`` at its start with ``spec``'s fault scheduled (action ``spec.step``,
    or frame ``spec.step + 1``)."""
    faults: dict[int, Fault] = {}
    noise = {}
    outcome = _outcome(spec)
    if spec.kind == "help":
        nxt = task.scene(run[spec.step + 2])
        faults[spec.step] = lambda before, after, t: dict(nxt)
    elif outcome is not None:
        faults[spec.step] = outcome
    if spec.kind == "noise":
        noise[spec.step + 1] = _corrupt(spec.step)
    return SymbolicWorld(task.scene(task.net.initial_marking), faults, noise, person_blunders=spec.blunders)
