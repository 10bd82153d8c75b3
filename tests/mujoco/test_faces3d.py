"""The faces step on the 3D camera's own frames (perturbed): a block turned 4 to 6 degrees about the vertical is read
to about a degree, and square blocks are not read turned. (Before the sub-pixel reading, turns of 5 degrees and
under read 0: the end face, 1 to 2 pixels wide, was not seen.)"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import pytest

from petri_imitation.embodiment.mujoco.world import MujocoWorld
from petri_imitation.vision.perceiver import CameraPerceiver

SQUARE = {"red": (-22.0, 20.2), "blue": (22.0, 20.2), "green": (0.0, 60.4)}  # the goal scene, mm


@pytest.fixture(scope="module")
def seeing(gl: str, nao_urdf: Path) -> Iterator[tuple[MujocoWorld, CameraPerceiver]]:
    """A perceiver fitted, and its faces step learned, on the robot's camera filming a person stack the three
    blocks; and a fresh world (perturbed camera) to show it turned blocks in."""
    from petri_imitation.embodiment.mujoco.film import Recorder
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.world.layout import TASKS, Placement

    definition = TASKS["three_blocks"]
    filmed = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=4, urdf=nao_urdf)
    with Recorder(filmed.sim, filmed.camera) as recorder:
        for placement in (Placement("red", "CL"), Placement("blue", "CR"), Placement("green", "C", ("blue", "red"))):
            filmed.person.place(placement)
        filmed.wait(2.0)
    filmed.close()
    frames = list(recorder.film.frames)
    perceiver = CameraPerceiver(random_state=0).fit(frames).learn_turn(frames)
    world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, urdf=nao_urdf)
    yield world, perceiver
    world.close()


def _turned(world: MujocoWorld, block: str | None, turn_deg: float) -> float:
    """The goal scene with ``block`` turned ``turn_deg`` about the vertical, settled; its turn at rest (degrees)."""
    sim = world.sim
    for name, (x, y) in SQUARE.items():
        sim.set_block(name, x, y)
        adr = int(sim.model.jnt_qposadr[sim.model.body_jntadr[sim.block_body[name]]])
        half = math.radians(turn_deg if name == block else 0.0) / 2
        sim.data.qpos[adr + 3: adr + 7] = [math.cos(half), 0.0, 0.0, math.sin(half)]
    sim.mj.mj_forward(sim.model, sim.data)
    sim.settle(1.0)
    if block is None:
        return 0.0
    rotation = sim.rotation(block)
    return math.degrees(math.atan2(rotation[1, 0], rotation[0, 0]))


def _looks(world: MujocoWorld, perceiver: CameraPerceiver, frames: int = 8) -> list[dict[str, tuple[float, bool]]]:
    """Per still frame: block -> (turn read, perceived misaligned)."""
    from petri_imitation.embodiment.mujoco.world import watch

    out = [{name: (float(view.turn_deg or 0.0), view.state is not None and not view.state.aligned)
            for name, view in percept.blocks.items()} for percept in watch(world, perceiver, frames) if percept.still]
    assert len(out) >= 4
    return out


def test_what_the_faces_step_learns_is_the_camera_it_looks_through(seeing: tuple[MujocoWorld, CameraPerceiver]) \
        -> None:
    world, perceiver = seeing
    model = perceiver.face_model_
    camera = world.sim.spec.camera
    assert model.x0_mm == pytest.approx(0.0, abs=5.0)  # the camera stands on x = 0
    assert model.distance_mm == pytest.approx(camera.distance_mm - 20.0, rel=0.05)  # to the blocks' front faces
    assert 0.3 < model.dark < 0.8


@pytest.mark.parametrize("turn", [-6.0, -4.0, 4.0, 6.0])
def test_green_turned_four_to_six_degrees_is_read_to_a_degree_in_every_frame(
        seeing: tuple[MujocoWorld, CameraPerceiver], turn: float) -> None:
    world, perceiver = seeing
    at_rest = _turned(world, "green", turn)
    for frame in _looks(world, perceiver):
        read, misaligned = frame["green"]
        assert read == pytest.approx(at_rest, abs=1.0)
        assert misaligned == (abs(turn) > perceiver.angle_tolerance_deg)  # the world's 5 degrees
        assert not frame["red"][1] and not frame["blue"][1]


@pytest.mark.parametrize(("block", "turn", "within"), [("red", 6.0, 1.0), ("blue", -6.0, 1.0),
                                                      ("red", -7.0, 4.5), ("blue", 7.0, 4.5)])
def test_red_and_blue_turned_six_or_seven_degrees_are_perceived_misaligned(
        seeing: tuple[MujocoWorld, CameraPerceiver], block: str, turn: float, within: float) -> None:
    """Turned 6 degrees with the end face at their outer ends, to a degree; their inner ends, 4 mm from the other
    block (a third colour in the mix, and at large turns the other block hides part of the face), read coarser: 7
    degrees there is perceived misaligned, 6 not in every frame (``analysis/study_turned_green.py --sweep``)."""
    world, perceiver = seeing
    at_rest = _turned(world, block, turn)
    for frame in _looks(world, perceiver):
        read, misaligned = frame[block]
        assert misaligned and read == pytest.approx(at_rest, abs=within)


def test_square_blocks_are_never_read_turned(seeing: tuple[MujocoWorld, CameraPerceiver]) -> None:
    world, perceiver = seeing
    _turned(world, None, 0.0)
    for frame in _looks(world, perceiver, frames=12):
        for name, (read, misaligned) in frame.items():
            assert not misaligned, name
            assert abs(read) < 2.5, name


def test_the_faces_step_unlearned_or_learned_from_frames_that_cannot_teach_it_is_refused_clearly(
        seeing: tuple[MujocoWorld, CameraPerceiver]) -> None:
    import copy

    from petri_imitation.vision.errors import VisionError

    world, perceiver = seeing
    unlearned = copy.deepcopy(perceiver)
    del unlearned.face_model_
    with pytest.raises(VisionError, match="learn_turn"):
        unlearned.perceive(world.sensor.frame())
    _turned(world, None, 0.0)  # only the goal scene: no block off the camera's axis, so no sliver to learn from
    frames = []
    for _ in range(12):
        world.wait(1.0 / world.camera.fps)
        frames.append(world.sensor.frame())
    with pytest.raises(VisionError, match="off the camera's axis"):
        copy.deepcopy(unlearned).learn_turn(frames)
