"""The camera perceiver in the real 2D world: 3, 4 and 5 blocks, learned without labels, scored against the truth.

Each case learns from one filmed demonstration (seeded person and camera, full perturbations)
and is scored on another (other seeds). The truth (``world.truth``, block poses) is read here
only. Tolerances: centres within 2 mm of the truth (1.5 mm pixels); learned positions within
3 mm of where the person put blocks (the person's aim is off by up to 2.5 mm); object states
right for at least 95% of the blocks in the frames that are still both truly and as perceived
(the right location: the learned position nearest the block's true centre); no perceived still
frame in which a block truly moved more than 3 mm over the 3-frame window (the 2 mm tolerance
and a pixel); at least 90% of the
perceived still frames with every block truly at rest, and of the truly still windows seen still.
"""

from __future__ import annotations

import ast
import copy
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from petri_imitation.embodiment.protocols import Frame, Percept, Perception
from petri_imitation.states import ObjectState
from petri_imitation.vision.errors import VisionError
from petri_imitation.vision.perceiver import CameraPerceiver
from petri_imitation.world.camera import Camera
from petri_imitation.world.demonstrator import Demonstrator, task_world
from petri_imitation.world.episode import EpisodeRecorder
from petri_imitation.world.layout import LOCATION_X_MM, BlockSpec, Placement
from petri_imitation.world.physics import BlockWorld

from .scripted import SPECS, TASKS, Demonstration, demonstrate

VISION = Path(__file__).resolve().parents[2] / "petri_imitation" / "vision"
PERCEIVER_MODULES = ("calibrate.py", "discovery.py", "positions.py", "learned_states.py", "perceiver.py")


@dataclass
class Score:
    """How a perceiver read a demonstration (see :func:`score`)."""

    scored_frames: int
    block_frames: int
    states_right: int
    max_centre_error_mm: float
    still_precision: float
    still_recall: float
    moved_while_still: int
    hidden_right: float
    wrong: list[str]

    @property
    def state_share(self) -> float:
        return self.states_right / max(self.block_frames, 1)


def score(perceiver: CameraPerceiver, demo: Demonstration) -> tuple[Score, list[Percept]]:
    """Perceive every frame of ``demo``; score states and centres in the truly and perceived still frames."""
    perceiver.reset()
    percepts = [perceiver.perceive(frame) for frame in demo.frames()]
    truly = demo.truly_still()
    perceived = np.array([p.still for p in percepts])
    resting = np.array(demo.episode.still)
    window_still = np.array([k >= 2 and bool(truly[k - 2 : k + 1].all()) for k in range(len(truly))])
    right, total, errors, wrong = 0, 0, [0.0], []
    scored = [k for k in range(len(percepts)) if perceived[k] and truly[k]]
    for k in scored:
        for name, truth in demo.episode.truth[k].items():
            total += 1
            view = percepts[k].blocks.get(name)
            if view is None or view.state is None or view.centre_mm is None:
                wrong.append(f"{k}:{name} unread, truly {truth.state.place_id()}")
                continue
            errors.append(float(np.hypot(view.centre_mm[0] - truth.x_mm, view.centre_mm[1] - truth.y_mm)))
            state = view.state
            # the right position: the learned one nearest the true centre
            nearest = min(perceiver.positions_, key=lambda n: abs(perceiver.positions_[n] - truth.x_mm))
            ok = (state.block, state.location, state.support, state.aligned) == (
                truth.state.block,
                nearest,
                truth.state.support,
                truth.state.aligned,
            )
            right += ok
            if not ok:
                wrong.append(f"{k}:{state.place_id()} truly {truth.state.place_id()}")
    precision = float(resting[perceived].mean()) if perceived.any() else 0.0
    poses = demo.episode.poses
    moved = [
        k
        for k in range(2, len(percepts))
        if perceived[k]
        and max(
            np.hypot(poses[k][b].x_mm - poses[k - 2][b].x_mm, poses[k][b].y_mm - poses[k - 2][b].y_mm) for b in poses[k]
        )
        > 3.0
    ]
    recall = float(perceived[window_still].mean()) if window_still.any() else 0.0
    judged = [
        (name in percepts[k].hidden) == (covered >= 0.5)
        for k, frame in enumerate(demo.episode.frames)
        for name, covered in frame.occlusion.items()
        if not 0.35 < covered < 0.65
    ]
    hidden_right = float(np.mean(judged)) if judged else 1.0
    return Score(len(scored), total, right, max(errors), precision, recall, len(moved), hidden_right, wrong), percepts


@pytest.fixture(scope="module", params=[3, 4, 5], ids=lambda n: f"{n}blocks")
def learned(request: pytest.FixtureRequest) -> tuple[int, CameraPerceiver, Demonstration]:
    n = int(request.param)
    training = demonstrate(n, seed=10 + n)
    return n, CameraPerceiver(random_state=0).fit(training.frames()), training


def test_blocks_found_are_the_true_blocks(learned: tuple[int, CameraPerceiver, Demonstration]) -> None:
    n, perceiver, training = learned
    assert sorted(perceiver.blocks_) == sorted(training.task.blocks)
    assert len(perceiver.blocks_) == n
    assert isinstance(perceiver, Perception)


def test_positions_are_where_blocks_rested(learned: tuple[int, CameraPerceiver, Demonstration]) -> None:
    _, perceiver, training = learned
    placed = {LOCATION_X_MM[p.location] for stage in training.task.steps for p in stage}
    placed |= set(training.task.initial_x_mm.values())
    learned_x = sorted(perceiver.positions_.values())
    assert len(learned_x) == len(placed), perceiver.positions_
    np.testing.assert_allclose(learned_x, sorted(placed), atol=3.0)
    assert list(perceiver.positions_) == sorted(perceiver.positions_, key=perceiver.positions_.__getitem__)


def test_states_and_centres_on_a_new_demonstration(learned: tuple[int, CameraPerceiver, Demonstration]) -> None:
    n, perceiver, _ = learned
    result, _ = score(perceiver, demonstrate(n, seed=20 + n))
    assert result.scored_frames >= 15
    assert result.state_share >= 0.95, result.wrong[:10]
    assert result.max_centre_error_mm <= 2.0
    assert result.hidden_right >= 0.98  # against the camera's occlusion figure (the truth, read here only)
    assert result.moved_while_still == 0 and result.still_precision >= 0.9 and result.still_recall >= 0.9, result


@pytest.fixture(scope="module")
def three_blocks() -> tuple[CameraPerceiver, Demonstration]:
    training = demonstrate(3, seed=41)
    return CameraPerceiver(random_state=0).fit(training.frames()), training


def test_a_misaligned_block_never_seen_gets_a_unit_of_its_own(
    three_blocks: tuple[CameraPerceiver, Demonstration],
) -> None:
    perceiver = copy.deepcopy(three_blocks[0])
    before = perceiver.states_.n_new_units_
    result, percepts = score(perceiver, demonstrate(3, seed=42, misplace={"yellow": 11.0}))
    assert perceiver.states_.n_new_units_ > before
    assert result.state_share >= 0.95, result.wrong[:10]
    final = percepts[-1].blocks["yellow"].state
    assert final is not None and not final.aligned and final.support == "blue"


def test_a_frozen_camera_is_still_and_shows_no_change(three_blocks: tuple[CameraPerceiver, Demonstration]) -> None:
    perceiver, training = copy.deepcopy(three_blocks)
    first = training.frames()[0]
    percepts = [perceiver.perceive(Frame(k, k / 6.0, first.image)) for k in range(8)]
    assert all(p.still for p in percepts[2:])
    assert all(p.scene == percepts[-1].scene for p in percepts[2:])
    assert set(percepts[-1].scene) == set(training.task.blocks)


def test_a_blank_camera_shows_no_block(three_blocks: tuple[CameraPerceiver, Demonstration]) -> None:
    perceiver, training = copy.deepcopy(three_blocks)
    blank = np.zeros_like(training.images()[0])
    percepts = [perceiver.perceive(Frame(k, k / 6.0, blank)) for k in range(5)]
    assert all(not p.blocks for p in percepts)
    assert percepts[-1].still and set(percepts[-1].hidden) == set(perceiver.blocks_)


def test_perceiver_modules_never_import_the_truth_or_the_physics() -> None:
    forbidden = {"truth", "physics", "demonstrator", "episode"}
    for module in PERCEIVER_MODULES:
        tree = ast.parse((VISION / module).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.ImportFrom):
                names = [node.module or ""] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            for name in names:
                assert not set(name.split(".")) & forbidden, f"{module} imports {name}"
        source = (VISION / module).read_text(encoding="utf-8")
        for attribute in (".poses(", ".pose(", "true_scene", "true_states", ".occlusion", ".occluded", "is_stable"):
            assert attribute not in source, f"{module} reads {attribute}"


def test_a_block_the_hand_covers_is_hidden(three_blocks: tuple[CameraPerceiver, Demonstration]) -> None:
    perceiver = copy.deepcopy(three_blocks[0])
    world = task_world(TASKS[3], specs=SPECS)
    world.settle(0.5)
    camera = Camera(random_state=3)
    agree, judged = 0, 0
    for y in np.linspace(80.0, -40.0, 25):
        world.hand.move_to(-100.0, float(y))
        world.step()
        frame = camera.render(world)  # the camera's occlusion figure is the truth here, for scoring only
        covered = frame.occlusion["red"]
        if 0.35 < covered < 0.65:
            continue
        perceiver.reset()
        percept = perceiver.perceive(Frame(frame.index, frame.time_s, frame.image))
        judged += 1
        agree += ("red" in percept.hidden) == (covered >= 0.5)
        assert ("red" in percept.blocks) != ("red" in percept.hidden)
    assert judged >= 10 and agree == judged


def test_learning_from_a_blank_camera_or_perceiving_unlearned_fails_clearly() -> None:
    blank = [Frame(k, k / 6.0, np.zeros((240, 320, 3), np.uint8)) for k in range(4)]
    with pytest.raises(VisionError, match="no table front"):
        CameraPerceiver().fit(blank)
    with pytest.raises(VisionError, match="has not learned yet"):
        CameraPerceiver().perceive(blank[0])
    with pytest.raises(VisionError, match="symbolic"):
        CameraPerceiver().fit([Frame(0, 0.0)])
    empty = BlockWorld({})
    camera = Camera(random_state=1)
    with pytest.raises(VisionError, match="no coloured block"):
        CameraPerceiver().fit([camera.render(empty).image for _ in range(4)])


def test_the_robots_white_hand_carrying_a_block(three_blocks: tuple[CameraPerceiver, Demonstration]) -> None:
    perceiver = copy.deepcopy(three_blocks[0])
    world = task_world(TASKS[3], specs=SPECS)
    robot = world.add_hand("robot", -150.0, 200.0, kind="robot")
    with EpisodeRecorder(world, Camera(random_state=7)) as recorder:
        Demonstrator(world, hand=robot, random_state=7).place(Placement("red", "C"))
    episode = recorder.episode
    percepts = [perceiver.perceive(Frame(f.index, f.time_s, f.image)) for f in episode.frames]
    # in the air: held more than the 6 mm table tolerance above the table
    in_the_air = [k for k, truth in enumerate(episode.truth) if truth["red"].airborne and truth["red"].y_mm > 27.0]
    assert in_the_air
    assert all("red" in percepts[k].hidden or percepts[k].blocks["red"].state is None for k in in_the_air)
    assert not any(percepts[k].still for k in in_the_air)
    final = percepts[-1]
    assert final.still and set(final.blocks) == {"red", "blue", "yellow"}
    assert final.scene["red"] == ObjectState("red", "C", "table", True)
    assert abs(final.blocks["red"].centre_mm[0] - episode.truth[-1]["red"].x_mm) < 1.5  # type: ignore[index]


MORE = SPECS | {
    "cyan": BlockSpec("cyan", 40.0, 40.0, (30, 170, 190)),
    "orange": BlockSpec("orange", 40.0, 40.0, (230, 120, 20)),
    "magenta": BlockSpec("magenta", 40.0, 40.0, (200, 40, 160)),
}


@pytest.mark.parametrize(
    "blocks",
    [
        {"red": -100.0, "blue": 100.0},
        {"purple": -215.0, "yellow": -160.0, "red": -100.0, "cyan": -40.0, "blue": 40.0, "green": 120.0},
        {"orange": -215.0, "magenta": -160.0, "red": -100.0, "cyan": -40.0, "blue": 40.0, "green": 120.0},
    ],
    ids=["2", "6", "6-orange-beside-red"],
)
def test_two_to_six_blocks_are_found_with_their_places(blocks: dict[str, float]) -> None:
    world = BlockWorld(blocks, specs=MORE, hand_start_mm=(170.0, 230.0))
    world.settle(0.5)
    camera = Camera(random_state=4)
    perceiver = CameraPerceiver().fit([camera.render(world).image for _ in range(8)])
    assert sorted(perceiver.blocks_) == sorted(blocks)
    np.testing.assert_allclose(sorted(perceiver.positions_.values()), sorted(blocks.values()), atol=1.0)
    percept = perceiver.perceive(Frame(0, 0.0, camera.render(world).image))
    assert {b: s.location for b, s in percept.scene.items()} == {
        b: min(perceiver.positions_, key=lambda n: abs(perceiver.positions_[n] - x)) for b, x in blocks.items()
    }
