"""Study: green set down turned about the vertical by the NAO's wrist (3D world, rigid grip), and what the robot sees.

Usage::

    python analysis/study_turned_green.py [--seeds 0 1 2] [--figure docs/images/world3d_turned_green.png] [--json OUT]
    python analysis/study_turned_green.py --reach
    python analysis/study_turned_green.py --sweep [--turns 2 3 4 5 6 7 8 10 12 15 20 30] [--json OUT]

For the free and the held wrist with ``grip="full"`` (a block follows the hand's whole rotation) and each seed: red
and blue are set at CL and CR, and the NAO's left hand carries green from x = 165 mm to the centre of red and blue
(a seeded human-like stroke). Reported: green's turn about the vertical when let go (the hand's) and at rest, its
tilt in the camera's plane at rest, its true state (scoring code), and what a camera perceiver, fitted on a filmed
person's 3-block demonstration, perceives of it in the robot's camera frames (state, centre, size as seen), without
and with the 3D-specific faces step (``read_turn``, :mod:`petri_imitation.vision.faces`: the turn it reads). The
figure shows each end scene from the robot's level camera and from a view above the table (not the robot's).

``--sweep`` measures what turns the faces step can see: in the goal scene (red and blue on the table at x = -22
and 22 mm, green on them), one block at a time is set turned about the vertical by each of ``--turns`` (degrees,
both ways) and left to rest, and a perceiver fitted on a filmed person's demonstration, with the faces step and what
it learned from those frames of square blocks (``learn_turn``: the end faces' light and the camera's viewpoint,
printed), reads it in the robot's camera (perturbations at 0.5, seeded) over 1.5 s (9 frames). Reported per block
and turn: the turns read in the still frames, the worst error, the share of frames that perceived the block
misaligned; then, per block, how closely turns of 5 degrees and under are read; the smallest turn from which every
block, both ways, was perceived misaligned in every frame; and, over 3 x 9 frames of the square scene, how many
frames perceived a block misaligned (the false-positive rate) and the largest turn read there.

``--reach`` asks the arm's kinematics instead (no physics): how near each NAO arm, having closed on a block at the
centre of red and blue (0, 61) mm, can come to turning it about the vertical by -30 to +30 degrees while keeping it
level in the camera's plane and there (the held wrist's damped least squares, 300 iterations from 21 starts):
whether a correction that turns a turned green back is within the joint ranges.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from petri_imitation.embodiment.mujoco.film import Recorder  # noqa: E402
from petri_imitation.embodiment.mujoco.world import MujocoWorld, mujoco_world, watch  # noqa: E402
from petri_imitation.embodiment.protocols import Action, Frame  # noqa: E402
from petri_imitation.states import ObjectState  # noqa: E402
from petri_imitation.vision.perceiver import CameraPerceiver  # noqa: E402
from petri_imitation.world.hand_motion import carry_trajectory  # noqa: E402
from petri_imitation.world.layout import TASKS, Placement  # noqa: E402

DEFINITION = TASKS["three_blocks"]


def filmed_demonstration(seed: int = 4) -> list[Frame]:
    """The robot's camera filming a person doing the 3-block task: its frames."""
    world = mujoco_world(DEFINITION.initial_scene(), DEFINITION.initial_x_mm, seed=seed)
    with Recorder(world.sim, world.camera) as recorder:
        for placement in (Placement("red", "CL"), Placement("blue", "CR"), Placement("green", "C", ("blue", "red"))):
            world.person.place(placement)
        world.wait(2.0)
    world.close()
    return list(recorder.film.frames)


def set_turned(world: MujocoWorld, block: str, x_mm: float, y_mm: float, turn_deg: float) -> None:
    """Put ``block`` at (x, y) mm square in the plane, turned ``turn_deg`` about the vertical (the world's sign)."""
    sim = world.sim
    sim.set_block(block, x_mm, y_mm)
    adr = int(sim.model.jnt_qposadr[sim.model.body_jntadr[sim.block_body[block]]])
    half = math.radians(turn_deg) / 2
    sim.data.qpos[adr + 3: adr + 7] = [math.cos(half), 0.0, 0.0, math.sin(half)]
    sim.mj.mj_forward(sim.model, sim.data)


def frame_readings(world: MujocoWorld, perceiver: CameraPerceiver, frames: int = 9) -> list[dict[str, Any]]:
    """Per still frame of the resting scene over ``frames`` camera frames: for each block seen, the turn read and
    whether it was perceived misaligned."""
    return [{name: {"turn_deg": view.turn_deg, "misaligned": view.state is not None and not view.state.aligned}
             for name, view in percept.blocks.items()} for percept in watch(world, perceiver, frames) if percept.still]


def sweep(turns_deg: list[float], seed: int = 0, frames: int = 9) -> dict[str, Any]:
    """See ``--sweep`` in the module docstring: a row per block and turn, and the square scene's frames."""
    demonstration = filmed_demonstration()
    perceiver = CameraPerceiver(random_state=0).fit(demonstration).learn_turn(demonstration)
    print(f"learned: {perceiver.face_model_}")
    world = mujoco_world(DEFINITION.initial_scene(), DEFINITION.initial_x_mm, seed=seed)
    square = {"red": (-22.0, 20.2), "blue": (22.0, 20.2), "green": (0.0, 60.4)}

    def stage(block: str | None, turn: float) -> None:
        for name, (x, y) in square.items():
            set_turned(world, name, x, y, turn if name == block else 0.0)
        world.sim.settle(1.0)

    square_frames = []
    for _ in range(3):  # the square scene, 3 x 9 frames (each frame perturbed its own way)
        stage(None, 0.0)
        square_frames += frame_readings(world, perceiver, frames)
    false = sum(any(v["misaligned"] for v in f.values()) for f in square_frames)
    worst = max(abs(v["turn_deg"] or 0.0) for f in square_frames for v in f.values())
    print(f"square blocks: {len(square_frames)} still frames, a block perceived misaligned in {false} "
          f"(false-positive rate {false / max(1, len(square_frames)):.3f}); largest turn read {worst:.1f} deg")
    rows = []
    for turn in sorted({t * sign for t in turns_deg for sign in (1.0, -1.0)} - {0.0}):
        for block in ("red", "blue", "green"):
            stage(block, turn)
            rotation = world.sim.rotation(block)
            at_rest = math.degrees(math.atan2(rotation[1, 0], rotation[0, 0]))
            seen = [f[block] for f in frame_readings(world, perceiver, frames) if block in f]
            read = [v["turn_deg"] for v in seen if v["turn_deg"] is not None]
            share = sum(v["misaligned"] for v in seen) / max(1, len(seen))
            rows.append({"block": block, "turn_deg": turn, "at_rest_deg": round(at_rest, 2), "frames": len(seen),
                         "read_deg": read, "perceived_misaligned_share": round(share, 3),
                         "truly_misaligned": world.truth()[block].aligned is False})
            error = max((abs(r - at_rest) for r in read), default=float("nan"))
            print(f"{block:5s} turned {turn:+5.1f} deg (at rest {at_rest:+6.2f}): read {min(read, default=None)} to "
                  f"{max(read, default=None)} over {len(seen)} frames (worst error {error:.1f}), perceived "
                  f"misaligned in {share:.0%}, truly misaligned {rows[-1]['truly_misaligned']}")
    world.close()
    seen_from = [t for t in sorted({abs(r["turn_deg"]) for r in rows})
                 if all(r["perceived_misaligned_share"] == 1.0 for r in rows if abs(r["turn_deg"]) >= t)]
    small = [r for r in rows if abs(r["turn_deg"]) <= 5.0 and r["read_deg"]]
    for name in ("red", "blue", "green"):
        errors = [abs(v - r["at_rest_deg"]) for r in small if r["block"] == name for v in r["read_deg"]]
        print(f"{name}: turns of 5 deg and under read within {max(errors, default=float('nan')):.1f} deg "
              f"(median {float(np.median(errors)) if errors else float('nan'):.1f}) in every frame")
    print(f"every block, both ways, perceived misaligned in every frame from {seen_from[0] if seen_from else None} "
          f"deg on; square blocks perceived misaligned in {false} of {len(square_frames)} frames")
    return {"model": asdict(perceiver.face_model_), "square_frames": square_frames, "rows": rows}


def carry_green(wrist: str, seed: int) -> MujocoWorld:
    """A world in which the NAO has just put green onto red and blue (see the module docstring)."""
    world = mujoco_world(DEFINITION.initial_scene(), DEFINITION.initial_x_mm, seed=seed, wrist=wrist, grip="full")
    sim = world.sim
    sim.set_block("red", -22.0, 20.2)
    sim.set_block("blue", 22.0, 20.2)
    sim.settle(1.0)
    x, y, _ = sim.pose_mm("green")
    path = carry_trajectory((x, y), (0.0, 61.0), dt_s=sim.dt_s, random_state=seed).positions_mm
    outcome = world.body.carry(Action("green", ObjectState("green", "C", "blue+red"), path))
    if not outcome.ok:
        raise RuntimeError(outcome.cause)
    return world


def perceived(world: MujocoWorld, perceiver: CameraPerceiver, block: str = "green") -> dict[str, Any]:
    """What the perceiver reads of ``block`` in the robot's camera frames over 1.5 s of the resting scene."""
    percept = watch(world, perceiver, 9)[-1]
    view = percept.blocks.get(block)
    if view is None:
        return {"seen": False}
    return {"seen": True, "still": percept.still, "state": asdict(view.state) if view.state else None,
            "centre_mm": [round(float(v), 1) for v in view.centre_mm or ()],
            "size_mm": [round(float(v), 1) for v in view.size_mm or ()], "tilt_deg": view.tilt_deg,
            "turn_deg": view.turn_deg,
            "scene": {b: asdict(s) for b, s in percept.scene.items()}}


def above(world: MujocoWorld) -> np.ndarray:
    """The scene from above the table, in front of the NAO (for the figure; not the robot's view)."""
    sim = world.sim
    renderer = sim.mj.Renderer(sim.model, 240, 320)
    camera = sim.mj.MjvCamera()
    camera.lookat[:] = [0.0, 0.0, 0.05]
    camera.distance, camera.azimuth, camera.elevation = 0.42, 90.0, -55.0
    renderer.update_scene(sim.data, camera=camera)
    image = np.asarray(renderer.render(), dtype=np.uint8).copy()
    renderer.close()
    return image


def turn_back_reach(turns_deg: tuple[float, ...] = (-30.0, -17.0, -10.0, 10.0, 17.0, 30.0)) -> list[dict[str, Any]]:
    """See ``--reach`` in the module docstring: per arm and turn, the best (in-plane error, turn reached), degrees."""
    world = mujoco_world(DEFINITION.initial_scene(), DEFINITION.initial_x_mm, seed=0, perturb=0.0, grip="full")
    rows = []
    for side, drive in world.sim.arms.items():
        grasp_q, _ = drive.solve(0.0, 61.0, restarts=None)
        drive.grasped = drive.pose_rotation(grasp_q)
        rng = np.random.default_rng(0)
        starts = [grasp_q] + [drive.lower + rng.random(5) * (drive.upper - drive.lower) for _ in range(20)]
        for turn in turns_deg:
            best: tuple[float, float, float] | None = None
            for q in starts:
                q, position_mm, angle_error = drive.solve_pose(0.0, 61.0, 0.0, q, iterations=300,
                                                               yaw_rad=math.radians(turn))
                drive.kinematics(q)
                reached = drive.yaw_terms()[0]
                miss = math.hypot(angle_error, reached - math.radians(turn))
                if position_mm < 1.0 and (best is None or miss < best[0]):
                    best = (miss, math.degrees(angle_error), math.degrees(reached))
            rows.append({"arm": side, "turn_deg": turn,
                         "in_plane_error_deg": None if best is None else round(best[1], 1),
                         "turn_reached_deg": None if best is None else round(best[2], 1)})
            print(f"{side} arm, closed at the centre, asked to turn {turn:+.0f} deg about the vertical: reaches "
                  f"{rows[-1]['turn_reached_deg']} deg, {rows[-1]['in_plane_error_deg']} deg off level in the plane")
        drive.grasped = None
    world.close()
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--figure", type=Path, default=None, help="write the figure (PNG) here")
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--reach", action="store_true", help="the kinematic question instead (see the docstring)")
    parser.add_argument("--sweep", action="store_true", help="what turns the faces step sees (see the docstring)")
    parser.add_argument("--turns", type=float, nargs="+", default=[2, 3, 4, 5, 6, 7, 8, 10, 12, 15, 20, 30])
    args = parser.parse_args()
    if args.sweep or args.reach:
        found = sweep(args.turns) if args.sweep else turn_back_reach()
        if args.json is not None:
            args.json.write_text(json.dumps(found, indent=1))
        return
    demonstration = filmed_demonstration()
    perceiver = CameraPerceiver(random_state=0).fit(demonstration)
    faces = copy.deepcopy(perceiver).learn_turn(demonstration)
    rows, panels = [], []
    for wrist in ("free", "hold"):
        for seed in args.seeds:
            world = carry_green(wrist, seed)
            record = world.executions[-1]
            seen = perceived(world, perceiver)
            with_faces = perceived(world, faces)
            row = {"wrist": wrist, "seed": seed, "released_yaw_deg": record["released_yaw_deg"],
                   "placed_yaw_deg": record["placed_yaw_deg"], "placed_angle_deg": record["placed_angle_deg"],
                   "wrist_turn_deg": record["wrist_turn_deg"], "truth": asdict(world.truth()["green"]),
                   "perceived": seen, "perceived_with_faces": with_faces}
            rows.append(row)
            state = seen.get("state") or {}
            print(f"{wrist} seed {seed}: let go turned {record['released_yaw_deg']:+.1f} deg about the vertical "
                  f"(in the plane {record['wrist_turn_deg']:+.1f}), at rest {record['placed_yaw_deg']:+.1f} "
                  f"(in the plane {record['placed_angle_deg']:+.1f}); truly aligned: {row['truth']['aligned']}; "
                  f"perceived {state.get('location')} on {state.get('support')}, aligned {state.get('aligned')}, "
                  f"seen {seen.get('size_mm')} mm wide x high, centre {seen.get('centre_mm')}; with the faces step: "
                  f"aligned {(with_faces.get('state') or {}).get('aligned')}, turned {with_faces.get('turn_deg')} deg")
            if seed == args.seeds[0]:
                panels.append((f"{wrist} wrist, seed {seed}: green at rest turned "
                               f"{record['placed_yaw_deg']:+.0f} deg", world.camera.render_clean(), above(world)))
            world.close()
    if args.figure is not None:
        from PIL import Image, ImageDraw

        sheet = Image.new("RGB", (640, 270 * len(panels)), "white")
        for k, (title, front, top) in enumerate(panels):
            sheet.paste(Image.fromarray(front), (0, 270 * k + 26))
            sheet.paste(Image.fromarray(top), (320, 270 * k + 26))
            ImageDraw.Draw(sheet).text((6, 270 * k + 6), f"{title}: the robot's camera | from above (not seen)",
                                       fill="black")
        args.figure.parent.mkdir(parents=True, exist_ok=True)
        sheet.save(args.figure)
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1))
    turned = sum(abs(r["placed_yaw_deg"]) > 5.0 for r in rows)
    read_aligned = sum(bool((r["perceived"].get("state") or {}).get("aligned")) for r in rows)
    faces_aligned = sum(bool((r["perceived_with_faces"].get("state") or {}).get("aligned")) for r in rows)
    print(f"{turned} of {len(rows)} greens at rest turned about the vertical by over 5 degrees; "
          f"{read_aligned} of {len(rows)} perceived aligned on red and blue ({faces_aligned} with the faces step); "
          f"mean |turn| "
          f"{math.fsum(abs(r['placed_yaw_deg']) for r in rows) / len(rows):.1f} deg")


if __name__ == "__main__":
    main()
