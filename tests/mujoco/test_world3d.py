"""The MuJoCo world: its scene keeps the URDF's joint limits, the NAO carries a block where it is told, the
camera's frames are perceived by the unchanged perceiver, and the world satisfies the embodiment protocols."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from petri_imitation.embodiment.mujoco.world import MujocoWorld
from petri_imitation.embodiment.protocols import Action, Body, Embodiment, Sensor
from petri_imitation.robot.urdf import load_chain
from petri_imitation.states import ObjectState
from petri_imitation.world.hand_motion import carry_trajectory
from petri_imitation.world.layout import TASKS, Placement


@pytest.fixture(scope="module")
def world(gl: str, nao_urdf: Path) -> MujocoWorld:
    from petri_imitation.embodiment.mujoco.world import mujoco_world

    definition = TASKS["three_blocks"]
    return mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=2, urdf=nao_urdf)


def test_the_scene_has_the_urdf_joint_limits(world: MujocoWorld, nao_urdf: Path) -> None:
    mj, model = world.sim.mj, world.sim.model
    for upper, lower in (("L", "l"), ("R", "r")):
        chain = load_chain(nao_urdf, "torso", f"{lower}_gripper", treat_as_fixed=[f"{upper}Hand"])
        for joint in chain.moving:
            jid = mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, joint.name)
            assert jid >= 0, joint.name
            assert model.jnt_range[jid].tolist() == pytest.approx([joint.lower, joint.upper], abs=1e-6)
            assert bool(model.jnt_limited[jid])
    assert model.nu == 10  # a position servo per arm joint


def test_the_arm_puts_its_fingertips_where_the_package_ik_says(world: MujocoWorld) -> None:
    """The MJCF arm (from the URDF) and the hand-written kinematics of the IK agree at the fingertips."""
    sim = world.sim
    for side, x in (("right", -60.0), ("left", 60.0)):
        drive = sim.arms[side]
        drive.aim(x, 90.0)
        sim.step(120)
        assert np.hypot(*(drive.fingertip_mm() - (x, 90.0))) < 1.0


def test_the_nao_carries_a_block_to_a_target_within_2_mm(world: MujocoWorld) -> None:
    sim = world.sim
    x, y, _ = sim.pose_mm("red")
    path = carry_trajectory((x, y), (-22.0, 20.0), dt_s=sim.dt_s, random_state=0).positions_mm
    outcome = world.body.carry(Action("red", ObjectState("red", "CL", "table"), path))
    assert outcome.ok, outcome.cause
    assert outcome.detail["arm"] == "right"  # facing the camera, the NAO's right arm works on its left
    x, y, angle = sim.pose_mm("red")
    assert abs(x + 22.0) < 2.0 and abs(y - 20.0) < 1.0 and abs(angle) < 0.02
    assert world.truth()["red"] == ObjectState("red", "CL", "table")


def test_a_grasp_where_no_block_is_fails(world: MujocoWorld) -> None:
    path = np.linspace((-160.0, 20.0), (-160.0, 60.0), 30)
    outcome = world.body.carry(Action("red", ObjectState("red", "L", "table"), path))
    assert not outcome.ok and "found no block" in (outcome.cause or "")


def test_the_world_satisfies_the_protocols(world: MujocoWorld) -> None:
    assert isinstance(world, Embodiment) and isinstance(world.body, Body) and isinstance(world.sensor, Sensor)
    before = world.time_s
    world.wait(0.5)
    assert world.time_s == pytest.approx(before + 0.5, abs=0.01)
    frame = world.sensor.frame()
    assert frame.kind == "camera" and frame.image is not None
    assert frame.image.shape == (240, 320, 3) and frame.image.dtype == np.uint8


def test_the_perceiver_calibrates_and_finds_the_blocks_on_3d_frames(gl: str, nao_urdf: Path) -> None:
    from petri_imitation.embodiment.mujoco.film import Recorder
    from petri_imitation.embodiment.mujoco.person import Person
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.experiments.scoring import in_world_terms
    from petri_imitation.vision.perceiver import CameraPerceiver

    definition = TASKS["two_blocks"]
    world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=4, urdf=nao_urdf)
    with Recorder(world.sim, world.camera) as recorder:
        Person(world.sim, random_state=4).place(Placement("red", "C"))
    film = recorder.film
    perceiver = CameraPerceiver(random_state=0).fit(film.frames)
    # the ruler is 25 mm nearer the camera (1.5 m away) than the blocks' plane: 1.475 mm a pixel there
    assert perceiver.calibration_.mm_per_px_x == pytest.approx(1.475, abs=0.01)
    assert sorted(perceiver.blocks_) == ["blue", "red"]
    percepts = [perceiver.perceive(f) for f in film.frames]
    still = [(p, t) for p, t in zip(percepts, film.truth, strict=True) if p.still]
    assert len(still) >= 5
    right = sum(in_world_terms(p.scene, perceiver.positions_mm) == t for p, t in still)
    assert right >= 0.9 * len(still)
    red = still[-1][0].centre_mm("red")
    x, y, _ = world.sim.pose_mm("red")
    assert np.hypot(red[0] - x, red[1] - y) < 3.0  # perceived within 3 mm of the truth


def test_a_release_off_centre_misaligns_the_block_and_the_person_corrects_it(gl: str, nao_urdf: Path) -> None:
    """The 2D world's unknown error by physics in 3D: let go 14 mm off-centre, green rests misaligned on red and
    blue; the person, filmed by the robot's camera, sets it right."""
    from petri_imitation.embodiment.mujoco.world import mujoco_world

    definition = TASKS["three_blocks"]
    scene = {**definition.goal_scene(), "green": ObjectState("green", "R", "table")}
    world = mujoco_world(scene, definition.initial_x_mm, seed=5, urdf=nao_urdf, offsets_mm={0: 14.0})
    x, y, _ = world.sim.pose_mm("green")
    goal = (float(np.mean([world.sim.pose_mm(b)[0] for b in ("red", "blue")])), 61.0)
    path = carry_trajectory((x, y), goal, dt_s=world.sim.dt_s, random_state=0, clearance_mm=50.0).positions_mm
    assert world.body.carry(Action("green", definition.goal_scene()["green"], path)).ok
    assert world.truth()["green"] == ObjectState("green", "CR", "blue+red", aligned=False)
    record = world.correct(definition.goal_scene())
    assert record["kind"] == "place" and record["blocks"] == ["green"] and len(record["frames"]) > 10
    assert world.truth() == definition.goal_scene()


def test_the_3d_person_sets_a_block_back_on_its_spot_when_the_coarse_names_call_both_the_same(gl: str) -> None:
    """The 2D person's spot rule, from the same home (:class:`~petri_imitation.embodiment.person_side.PersonSide`):
    red stands 30 mm from its start, still nearest L in the world's names; the correction towards 'red on the
    table at L' puts it back on its spot, filmed."""
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.embodiment.physical import PhysicalWorld

    definition = TASKS["two_blocks"]
    scene = definition.initial_scene()
    world = mujoco_world(scene, definition.initial_x_mm, seed=0, with_nao=False)
    try:
        home = world.home_x_mm["red"]
        world.person.place(Placement("red", "L"), offset_mm=30.0)
        world.sim.settle()
        assert world.truth()["red"] == scene["red"]  # the same state in the world's names
        assert abs(world.sim.pose_mm("red")[0] - home) > PhysicalWorld.SPOT_TOLERANCE_MM  # the 2D world's rule
        record = world.correct(scene)
        assert record["kind"] == "place" and record["blocks"] == ["red"] and len(record["frames"]) > 10
        assert abs(world.sim.pose_mm("red")[0] - home) <= 3.0  # back where it started
        assert world.truth() == scene
    finally:
        world.close()


def test_a_3d_recording_past_max_frames_raises_as_in_2d(gl: str) -> None:
    from petri_imitation.embodiment.mujoco.film import Recorder
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.world.errors import WorldError

    definition = TASKS["two_blocks"]
    world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, with_nao=False)
    try:
        with pytest.raises(WorldError, match="max_frames = 3"), Recorder(world.sim, world.camera, max_frames=3):
            world.wait(2.0)
    finally:
        world.close()
