"""The NAO's wrist in 3D: a held block turns as the simulated wrist turns, the arm keeps the grasp angle where
its joints allow and not where it must reach far, an action's ``turn_deg`` turns the block, and the person
rights a tilted block while carrying it."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from petri_imitation.embodiment.mujoco.physics import MujocoSim
from petri_imitation.embodiment.mujoco.world import MujocoWorld
from petri_imitation.embodiment.protocols import Action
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


def test_the_wrist_keeps_the_grasp_angle_near_but_not_where_the_arm_reaches_far(world: MujocoWorld) -> None:
    sim = world.sim
    x, y, _ = sim.pose_mm("red")
    short = carry_trajectory((x, y), (-22.0, 21.0), dt_s=sim.dt_s, random_state=0).positions_mm
    near = world.body.carry(Action("red", ObjectState("red", "CL", "table"), short))
    assert near.ok and abs(float(near.detail["wrist_missed_deg"])) < 1.0  # type: ignore[arg-type]
    assert abs(math.degrees(sim.pose_mm("red")[2])) < 1.0
    # green, taken at x = 165 mm by the NAO's left hand, carried over to the centre
    x, y, _ = sim.pose_mm("green")
    far = carry_trajectory((x, y), (0.0, 101.0), dt_s=sim.dt_s, random_state=0).positions_mm
    angles, observe = _held_angles(sim, "green")
    sim.observers.append(observe)
    outcome = world.body.carry(Action("green", ObjectState("green", "C", "table"), far))
    assert outcome.ok, outcome.cause
    missed = float(outcome.detail["wrist_missed_deg"])  # type: ignore[arg-type]
    assert abs(missed) > 10.0
    assert abs(angles[-1]) > 10.0  # the block is held tilted as it is let go
    # the cause is the arm's kinematics within its joint ranges: from many starts, no pose at the centre gives
    # the hand its grasp angle, while one nearer the grasp does
    drive = sim.arms["left"]
    grasp_q, _ = drive.solve(165.0, 21.0, restarts=None)
    grasp_angle = drive.kinematics(grasp_q)[1]
    rng = np.random.default_rng(0)
    seeds = [grasp_q] + [drive.lower + rng.random(5) * (drive.upper - drive.lower) for _ in range(40)]
    centre = [drive.solve_pose(0.0, 101.0, grasp_angle, s, iterations=200) for s in seeds]
    assert min(abs(err) for _, pos, err in centre if pos < 1.0) > math.radians(10.0)
    nearer = drive.solve_pose(120.0, 41.0, grasp_angle, grasp_q, iterations=200)
    assert nearer[1] < 1.0 and abs(nearer[2]) < math.radians(1.0)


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
