"""Seeded block-world scenes for the perception experiment, settled by physics and filmed.

Kinds of scene (drawn with the weights of :data:`KINDS`): ``table`` (blocks side by side at
named positions), ``stack`` (one block on another, on centre or clearly off it), ``bridge``
(green across red and blue at the centre, on centre or off it) and ``fall`` (a block let go
so far off-centre that it tips off). The physics, not this script, decides where blocks end;
the truth is read from the settled world (for scoring only: the robot gets the frames).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..embodiment.protocols import Frame

if TYPE_CHECKING:
    from ..world.physics import BlockWorld

KINDS: dict[str, float] = {"table": 0.3, "stack": 0.3, "bridge": 0.25, "fall": 0.15}
_TABLE_X = (-165.0, -100.0, -22.0, 0.0, 22.0, 100.0, 165.0)
_OCCLUDE_SHARE = 0.2
_FPS = 6.0


@dataclass
class Record:
    """One test frame: the camera's image, the truth, the camera's perturbations and flags.

    ``scene``: the scene or episode it belongs to (frames of one follow each other); ``stable``:
    the world at rest and no block held, by the simulator (for scoring only); ``image``: RGB
    uint8, shape (H, W, 3).
    """

    scene: int
    kind: str
    index: int
    image: NDArray[np.uint8] = field(repr=False)
    time_s: float
    truth: dict[str, Any]
    perturbations: dict[str, float]
    occluded: bool
    stable: bool
    perceived: dict[str, str] = field(default_factory=dict)
    """What the robot read of each block (descriptions), once scored."""
    judged_still: bool = False
    """Whether the robot judged the scene still at this frame (it reads and acts only then), once scored."""

    def frame(self) -> Frame:
        """The frame as the robot gets it: its index, time and image, nothing else."""
        return Frame(self.index, self.time_s, image=self.image)


def _free_x(rng: np.random.Generator, widths: dict[str, float], blocks: list[str]) -> dict[str, float] | None:
    for _ in range(50):
        xs = {b: float(rng.choice(_TABLE_X) + rng.uniform(-2.5, 2.5)) for b in blocks}
        pairs = [(a, b) for i, a in enumerate(blocks) for b in blocks[i + 1 :]]
        if all(abs(xs[a] - xs[b]) >= (widths[a] + widths[b]) / 2 + 3.0 for a, b in pairs):
            return xs
    return None


def _offset(rng: np.random.Generator, off_centre: bool, low: float, high: float) -> float:
    """A placement's offset: within +-3 mm on centre; else ``low``..``high`` mm either way, clear of 10-12 mm.

    11 mm from a named position is where the nearest-position rule flips between two names
    (e.g. C and CR); a block left there has a location that one pixel (1.5 mm) decides.
    """
    if not off_centre:
        return float(rng.uniform(-3.0, 3.0))
    for _ in range(100):
        size = rng.uniform(low, high)
        if not 9.5 < size < 12.5:
            break
    return float(rng.choice([-1.0, 1.0]) * size)


def _build(kind: str, rng: np.random.Generator) -> Any:
    from ..world.layout import BLOCKS
    from ..world.physics import BlockWorld

    widths = {n: s.width_mm for n, s in BLOCKS.items()}
    heights = {n: s.height_mm for n, s in BLOCKS.items()}
    if kind == "bridge":
        world = BlockWorld({"red": -22.0 + rng.uniform(-1.5, 1.5), "blue": 22.0 + rng.uniform(-1.5, 1.5)})
        world.add_block("green", _offset(rng, rng.random() < 0.5, 7.5, 18.0), 40.0 + heights["green"] / 2 + 0.5)
        return world
    names = ["red", "blue"] + (["green"] if rng.random() < 0.5 else [])
    if kind == "table":
        xs = _free_x(rng, widths, names)
        return BlockWorld(xs) if xs is not None else None
    base, top = (str(b) for b in rng.choice(names, size=2, replace=False))
    rest = [n for n in names if n != top]
    xs = _free_x(rng, widths, rest)
    if xs is None:
        return None
    world = BlockWorld(xs)
    limit = min(widths[base], widths[top]) / 2
    low, high = (7.5, limit - 4.0) if kind == "stack" else (limit + 4.0, limit + 12.0)
    shift = _offset(rng, kind == "fall" or rng.random() < 0.5, low, high)
    world.add_block(top, xs[base] + shift, heights[base] + heights[top] / 2 + 0.5)
    return world


def _place_hand(world: BlockWorld, rng: np.random.Generator) -> None:
    """The hand over a block (a fifth of the scenes) or somewhere above the table, where it stays."""
    if rng.random() < _OCCLUDE_SHARE:
        target = world.blocks[str(rng.choice(sorted(world.blocks)))].pose()
        x, y = target.x_mm + rng.uniform(-8, 8), target.y_mm + rng.uniform(-5, 10)
    else:
        x, y = rng.uniform(-220.0, 220.0), rng.uniform(130.0, 280.0)
    world.hand.move_to(float(x), float(y))
    world.step()


def record(
    n_frames: int,
    *,
    seed: int,
    perturb: float,
    frames_per_scene: int,
    perturbations: Any = None,
    on_image: Any = None,
) -> list[Record]:
    """At least ``n_frames`` frames of settled scenes, ``frames_per_scene`` each, at the camera's 6 fps.

    In each scene the hand comes to one place (over a block a fifth of the time) and stays, so
    that the scene's later frames are still for a robot that looks for stillness.
    ``perturbations``: the camera's :class:`~petri_imitation.world.camera.Perturbations` (default
    the full mix); ``on_image``: called with each rendered image (e.g. to time perception).
    """
    from ..world.camera import Camera
    from ..world.truth import true_scene

    rng = np.random.default_rng([seed, 11])
    kinds, weights = list(KINDS), np.array(list(KINDS.values()))
    records: list[Record] = []
    scene = 0
    while len(records) < n_frames:
        kind = str(rng.choice(kinds, p=weights / weights.sum()))
        world = _build(kind, rng)
        scene += 1
        if world is None:
            continue
        stable = world.settle(max_seconds=4.0)
        camera = Camera(perturb=perturb, random_state=int(rng.integers(2**31)), perturbations=perturbations)
        _place_hand(world, rng)
        steps = max(1, int(round(1.0 / (_FPS * world.dt_s))))
        for index in range(frames_per_scene):
            world.step(steps)
            frame = camera.render(world, index)
            if on_image is not None:
                on_image(frame.image)
            records.append(Record(scene, kind, index, frame.image, float(world.time_s), dict(true_scene(world)),
                                  dict(frame.perturbations), bool(frame.occluded),
                                  bool(stable and world.is_stable())))
    return records


def _demonstrate(world: BlockWorld, rng: np.random.Generator, name: str) -> None:
    """The demonstrator does task ``name`` in a seeded order; sometimes misplaces a block on another, then taps it."""
    from ..world.demonstrator import Demonstrator
    from ..world.layout import task

    demonstrator = Demonstrator(world, random_state=int(rng.integers(2**31)))
    orders = task(name).orders()
    sequence = orders[int(rng.integers(len(orders)))]
    onto = [k for k, placement in enumerate(sequence) if placement.onto]
    wrong = int(rng.choice(onto)) if onto and rng.random() < 0.6 else -1
    demonstrator.run(demonstrator.pause_script())
    for step, placement in enumerate(sequence):
        offset = _offset(rng, True, 7.5, 9.5) if step == wrong else 0.0
        demonstrator.place(placement, offset_mm=offset)
        if step == wrong and rng.random() < 0.7:
            demonstrator.tap(placement.block)
    demonstrator.run(demonstrator.pause_script())


def record_demonstrations(n_frames: int, *, seed: int, perturb: float) -> list[Record]:
    """Frames of demonstrator episodes (the 2- and 3-block tasks), at least ``n_frames`` stationary ones.

    A frame is stationary when the world is at rest and no block is held or in the air.
    """
    from ..world.camera import Camera
    from ..world.demonstrator import task_world
    from ..world.episode import EpisodeRecorder
    from ..world.errors import WorldError

    rng = np.random.default_rng([seed, 23])
    records: list[Record] = []
    episode_index = 0
    while sum(r.stable for r in records) < n_frames:
        episode_index += 1
        name = "two_blocks" if rng.random() < 0.4 else "three_blocks"
        world = task_world(name)
        camera = Camera(perturb=perturb, random_state=int(rng.integers(2**31)))
        try:
            with EpisodeRecorder(world, camera) as recorder:
                _demonstrate(world, rng, name)
        except WorldError:
            continue  # the demonstrator found no way to do it (physics left blocks in the way)
        episode = recorder.episode
        for i, frame in enumerate(episode.frames):
            resting = episode.still[i] and not any(t.held or t.airborne for t in episode.truth[i].values())
            records.append(Record(-episode_index, f"demo:{name}", i, frame.image, float(frame.time_s),
                                  {b: t.state for b, t in episode.truth[i].items()}, dict(frame.perturbations),
                                  bool(frame.occluded), bool(resting)))
    return records
