"""The NAO's wrist in 3D: a held block turns as the simulated wrist turns, the arm keeps the grasp angle where
its joints allow and not where it must reach far, an action's ``turn_deg`` turns the block, and the person
rights a tilted block while carrying it."""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from petri_imitation.embodiment.mujoco.physics import MujocoSim
from petri_imitation.embodiment.mujoco.world import MujocoWorld
from petri_imitation.embodiment.protocols import Action, BlockView
from petri_imitation.states import ObjectState
from petri_imitation.world.hand_motion import carry_trajectory


@pytest.fixture()
def world(gl: str, nao_urdf: Path) -> MujocoWorld:
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.world.layout import TASKS

    definition = TASKS["three_blocks"]
    return mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, perturb=0.0, urdf=nao_urdf)


def _held_angles(sim: MujocoSim, block: str) -> tuple[list[float], Callable[[MujocoSim], None]]:
    """An observer recording the block's in-plane angle (degrees) on every step a hand holds it."""
    angles: list[float] = []

    def observe(s: MujocoSim) -> None:
        if s.holder(block) is not None:
            angles.append(math.degrees(s.pose_mm(block)[2]))

    return angles, observe


def test_an_action_turn_turns_the_held_block_with_the_wrist(world: MujocoWorld) -> None:
    sim = world.sim
    x, y, _ = sim.pose_mm("red")
    path = carry_trajectory((x, y), (-22.0, 21.0), dt_s=sim.dt_s, random_state=0).positions_mm
    angles, observe = _held_angles(sim, "red")
    sim.observers.append(observe)
    outcome = world.body.carry(Action("red", ObjectState("red", "CL", "table"), path, turn_deg=12.0))
    assert outcome.ok, outcome.cause
    assert outcome.detail["wrist_turn_deg"] == pytest.approx(12.0, abs=1.0)  # the wrist really turned
    assert max(angles) == pytest.approx(12.0, abs=2.0)  # and the block with it
    assert world.truth()["red"].location == "CL"


def _carry_green(world: MujocoWorld) -> tuple[float, list[float], float]:
    """Green, taken at x = 165 mm by the NAO's left hand, carried to the centre: (the wrist's turn in degrees, the
    block's angles while held, its angle at rest after)."""
    sim = world.sim
    x, y, _ = sim.pose_mm("green")
    path = carry_trajectory((x, y), (0.0, 101.0), dt_s=sim.dt_s, random_state=0).positions_mm
    angles, observe = _held_angles(sim, "green")
    sim.observers.append(observe)
    outcome = world.body.carry(Action("green", ObjectState("green", "C", "table"), path))
    sim.observers.remove(observe)
    assert outcome.ok and outcome.detail["arm"] == "left", outcome.cause
    return float(outcome.detail["wrist_turn_deg"]), angles, math.degrees(sim.pose_mm("green")[2])  # type: ignore[arg-type]


def test_a_held_wrist_keeps_the_block_level_where_its_joints_allow(world: MujocoWorld, nao_urdf: Path) -> None:
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.world.layout import TASKS

    turned, angles, _ = _carry_green(world)
    assert abs(turned) < 1.0 and abs(angles[-1]) < 2.0  # level where it is let go
    assert max(abs(a) for a in angles) > 10.0  # but tilted on the way, high and far from the shoulder
    # the cause is the arm's kinematics within its joint ranges: from many starts, no pose there keeps the turn
    drive = world.sim.arms["left"]
    grasp_q, _ = drive.solve(166.0, 20.0, restarts=None)
    drive.grasped = drive.pose_rotation(grasp_q)
    rng = np.random.default_rng(0)
    starts = [grasp_q] + [drive.lower + rng.random(5) * (drive.upper - drive.lower) for _ in range(20)]
    high = [drive.solve_pose(111.0, 109.0, 0.0, q, iterations=300) for q in starts]
    assert min(abs(err) for _, pos, err in high if pos < 1.0) > math.radians(10.0)
    centre = drive.solve_pose(0.0, 101.0, 0.0, grasp_q, iterations=300)
    assert centre[1] < 1.0 and abs(centre[2]) < math.radians(1.0)
    drive.grasped = None
    # the same carry with the fingertips aimed alone: the arm's own pose turns the hand, and the block with it
    definition = TASKS["three_blocks"]
    free = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, perturb=0.0, urdf=nao_urdf,
                        wrist="free")
    turned, angles, _ = _carry_green(free)
    assert abs(turned) > 20.0 and abs(angles[-1]) > 20.0
    free.close()


def test_the_person_turns_a_tilted_block_right_while_carrying_it(world: MujocoWorld) -> None:
    sim, person = world.sim, world.person
    for turn in (False, True):
        sim.set_block("green", 165.0, 100.0, math.radians(20.0))
        person.hand.move_to(165.0, 100.0)
        person.hand.turn_to(0.0)
        assert person.hand.grasp("green")
        stroke = carry_trajectory((165.0, 100.0), (165.0, 140.0), dt_s=sim.dt_s, random_state=0)
        person.follow(stroke, person.righting_turn_rad("green") if turn else 0.0)
        angle = math.degrees(sim.pose_mm("green")[2])
        assert abs(angle) < 2.0 if turn else abs(angle - 20.0) < 2.0
        person.hand.release()


def _green_columns(image: np.ndarray) -> int:
    """How many pixel columns of a clean frame show green."""
    rgb = image.astype(int)
    green = (rgb[..., 1] > rgb[..., 0] + 40) & (rgb[..., 1] > rgb[..., 2] + 40)
    return int(green.any(axis=0).sum())


@pytest.mark.parametrize("wrist", ["free", "hold"])
def test_a_rigid_grip_sets_green_down_turned_about_the_vertical(gl: str, nao_urdf: Path, wrist: str) -> None:
    """With the hand's whole rotation passed to the block (``grip="full"``), the NAO's left hand, taking green at
    x = 165 mm to the centre of red and blue, lets it go turned about the vertical: with the wrist free by the arm's
    pose (about 50 degrees), with it held because the joint ranges leave no pose there with the hand level both ways.
    Green lands flat on red and blue but turned, misaligned by the world's rules. To the level camera a green turned
    50 degrees looks as wide as an aligned one (within a few pixels); one turned 10-25 degrees looks wider."""
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.world.layout import TASKS

    definition = TASKS["three_blocks"]
    world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, perturb=0.0, urdf=nao_urdf,
                         wrist=wrist, grip="full")
    sim = world.sim
    sim.set_block("red", -22.0, 20.2)
    sim.set_block("blue", 22.0, 20.2)
    sim.settle(1.0)
    x, y, _ = sim.pose_mm("green")
    path = carry_trajectory((x, y), (0.0, 61.0), dt_s=sim.dt_s, random_state=0).positions_mm
    outcome = world.body.carry(Action("green", ObjectState("green", "C", "blue+red"), path))
    assert outcome.ok and outcome.detail["arm"] == "left", outcome.cause
    record = world.executions[-1]
    assert abs(record["released_yaw_deg"]) > 8.0  # the hand came down turned about the vertical
    assert abs(record["placed_yaw_deg"]) > 10.0 and abs(record["placed_angle_deg"]) < 2.0  # green lies flat, turned
    assert world.truth()["green"] == ObjectState("green", "C", "blue+red", aligned=False)
    if wrist == "hold":  # the cause is the arm's kinematics: from many starts, no pose there keeps both turns
        drive = sim.arms["left"]
        grasp_q, _ = drive.solve(166.0, 20.0, restarts=None)
        drive.grasped = drive.pose_rotation(grasp_q)
        rng = np.random.default_rng(0)
        misses = []
        for q in [grasp_q] + [drive.lower + rng.random(5) * (drive.upper - drive.lower) for _ in range(11)]:
            q, position_mm, angle_error = drive.solve_pose(0.0, 61.0, 0.0, q, iterations=300, yaw_rad=0.0)
            drive.kinematics(q)
            if position_mm < 1.0:
                misses.append(math.hypot(angle_error, drive.yaw_terms()[0]))
        drive.grasped = None
        assert misses and min(misses) > math.radians(10.0)
    turned = _green_columns(world.camera.render_clean())
    sim.set_block("green", 0.0, 60.2)  # the same green lying aligned
    sim.settle(1.0)
    aligned = _green_columns(world.camera.render_clean())
    if abs(record["placed_yaw_deg"]) > 40.0:
        assert abs(turned - aligned) <= 4  # 1.5 mm a pixel: the camera can hardly tell
    else:
        assert turned >= aligned + 4  # wider
    world.close()


def test_the_robot_sees_the_green_its_wrist_set_down_turned_only_through_the_faces_step(gl: str,
                                                                                      nao_urdf: Path) -> None:
    """The thesis's error as it arises here (rigid grip, held wrist): green rests turned about the vertical on red
    and blue, misaligned by the world's rules. The robot's camera perceiver, fitted on a filmed person's stacking,
    reads it on red and blue, aligned; with the 3D-specific step (``learn_turn`` on the same film) it reads it
    misaligned and turned by about as much, and the person then sets it square."""
    from petri_imitation.embodiment.mujoco.film import Recorder
    from petri_imitation.embodiment.mujoco.world import mujoco_world, watch
    from petri_imitation.vision.perceiver import CameraPerceiver
    from petri_imitation.world.layout import TASKS, Placement

    definition = TASKS["three_blocks"]
    world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=4, urdf=nao_urdf, wrist="hold",
                         grip="full")
    sim = world.sim
    with Recorder(sim, world.camera) as recorder:  # the robot watches a person stack the three blocks
        for placement in (Placement("red", "CL"), Placement("blue", "CR"), Placement("green", "C", ("blue", "red"))):
            world.person.place(placement)
        world.wait(2.0)
    perceiver = CameraPerceiver(random_state=0).fit(recorder.film.frames)
    sim.set_block("green", 165.0, 20.2)  # green back beside blue; the NAO's left hand puts it on red and blue
    sim.settle(1.0)
    x, y, _ = sim.pose_mm("green")
    goal = (float(np.mean([sim.pose_mm(b)[0] for b in ("red", "blue")])), 61.0)
    path = carry_trajectory((x, y), goal, dt_s=sim.dt_s, random_state=4).positions_mm
    assert world.body.carry(Action("green", ObjectState("green", "C", "blue+red"), path)).ok
    turned = world.executions[-1]["placed_yaw_deg"]
    assert abs(turned) > 10.0
    assert world.truth()["green"] == ObjectState("green", "C", "blue+red", aligned=False)

    def look(seeing: CameraPerceiver) -> BlockView:
        percept = watch(world, seeing, 9)[-1]
        assert percept.still
        return percept.blocks["green"]

    plain = look(copy.deepcopy(perceiver))
    assert plain.state is not None and plain.state.support == "blue+red" and plain.state.aligned  # not seen
    faces = look(copy.deepcopy(perceiver).learn_turn(recorder.film.frames))
    assert faces.state is not None and faces.state.support == "blue+red" and not faces.state.aligned
    assert faces.turn_deg == pytest.approx(turned, abs=4.0)
    world.correct(definition.goal_scene())  # the person sets it square
    assert world.truth() == definition.goal_scene()
    world.close()


def _rigid_world(nao_urdf: Path, red_x_mm: float, blue_x_mm: float) -> MujocoWorld:
    """The 3-block scene with the rigid grip and the held wrist, red and blue set on the table at these x (mm)."""
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.world.layout import TASKS

    definition = TASKS["three_blocks"]
    world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, perturb=0.0, urdf=nao_urdf,
                         wrist="hold", grip="full")
    world.sim.set_block("red", red_x_mm, 20.2)
    world.sim.set_block("blue", blue_x_mm, 20.2)
    return world


def test_the_nao_turns_a_turned_block_back_square(gl: str, nao_urdf: Path) -> None:
    """Green set down turned by the NAO's own carry (rigid grip, held wrist), then carried again with the turn back
    asked (``Action.turn_vertical_deg``, the robot's correction of the turn it perceived): the arm closes its hand
    in a posture that leaves the wrist room and turns green once it is clear; where the joint ranges let it turn
    only part of the way, a second such carry (the monitor's, while green is still seen turned) sets it square."""
    from petri_imitation.world.layout import TASKS

    definition = TASKS["three_blocks"]
    world = _rigid_world(nao_urdf, -22.0, 22.0)
    sim = world.sim
    sim.settle(1.0)
    x, y, _ = sim.pose_mm("green")
    path = carry_trajectory((x, y), (0.0, 61.0), dt_s=sim.dt_s, random_state=0).positions_mm
    assert world.body.carry(Action("green", ObjectState("green", "C", "blue+red"), path)).ok
    turned = world.executions[-1]["placed_yaw_deg"]
    assert turned < -10.0 and world.truth()["green"].aligned is False
    for _ in range(2):  # as the robot's monitor does: carried again while it is still seen turned
        x, y, _ = sim.pose_mm("green")
        goal = (float(np.mean([sim.pose_mm(b)[0] for b in ("red", "blue")])), 61.0)
        path = carry_trajectory((x, y), goal, dt_s=sim.dt_s, random_state=3, clearance_mm=30.0).positions_mm
        outcome = world.body.carry(Action("green", definition.goal_scene()["green"], path, turn_vertical_deg=-turned))
        assert outcome.ok, outcome.cause
        assert outcome.detail["wrist_turn_vertical_deg"] > 0.3 * -turned  # the wrist turned it back
        turned = world.executions[-1]["placed_yaw_deg"]
        if abs(turned) < 5.0:
            break
    assert abs(turned) < 5.0
    assert world.truth() == definition.goal_scene()
    world.close()


def test_a_squaring_carry_turns_its_block_clear_of_its_supports_and_carries_on_while_its_wrist_fell_short(
        gl: str, nao_urdf: Path) -> None:
    """Green turned -23 degrees on red and blue (the teach stage's seed 3), squared by a carry whose planned path
    rises only 8 mm: the body lifts it clear before turning it (a tipped green turned low drags red round, under
    what the camera sees), and, where the wrist's joint angles say the turn fell short, carries it on in place."""
    from petri_imitation.embodiment.mujoco.world import SQUARING_SHORT_DEG
    from petri_imitation.world.layout import TASKS

    definition = TASKS["three_blocks"]
    world = _rigid_world(nao_urdf, -23.7, 19.3)
    sim = world.sim
    sim.set_block("green", -0.6, 60.4)
    adr = int(sim.model.jnt_qposadr[sim.model.body_jntadr[sim.block_body["green"]]])
    sim.data.qpos[adr + 3: adr + 7] = [math.cos(math.radians(-11.6)), 0.0, 0.0, math.sin(math.radians(-11.6))]
    sim.mj.mj_forward(sim.model, sim.data)
    sim.settle(1.0)

    def yaw(block: str) -> float:
        rotation = sim.rotation(block)
        return math.degrees(math.atan2(rotation[1, 0], rotation[0, 0]))

    turned, supports_top = yaw("green"), max(sim.top_mm("red"), sim.top_mm("blue"))
    held: list[tuple[float, float]] = []  # in the first carry: green's turn, its lowest corner above its supports

    def observe(s: MujocoSim) -> None:
        if s.holder("green") is not None and not world.executions:
            held.append((yaw("green"), float(s.corners_mm("green")[:, 1].min()) - supports_top))

    x, y, _ = sim.pose_mm("green")
    s = np.linspace(0.0, 1.0, 150)
    path = np.column_stack([np.full_like(s, x), y + 8.0 * np.sin(np.pi * s) ** 2])
    sim.observers.append(observe)
    outcome = world.body.carry(Action("green", definition.goal_scene()["green"], path, turn_vertical_deg=-turned))
    sim.observers.remove(observe)
    assert outcome.ok, outcome.cause
    first = world.executions[0]
    progress = [((y - turned) / first["wrist_turn_vertical_deg"], low) for y, low in held]
    turning = [low for share, low in progress if 0.1 < share < 0.7]
    assert turning and min(turning) > 5.0  # turned clear of red and blue (a low turn: its corner below their tops)
    assert abs(yaw("red")) < 3.0 and abs(yaw("blue")) < 3.0  # neither dragged round
    short = first["wrist_turn_vertical_asked_deg"] - first["wrist_turn_vertical_deg"]
    if abs(short) > SQUARING_SHORT_DEG:  # carried on in place by what the robot's own wrist left undone
        assert len(world.executions) >= 2
        assert world.executions[1]["wrist_turn_vertical_asked_deg"] == pytest.approx(short, abs=0.02)
    else:
        assert len(world.executions) == 1
    world.close()

