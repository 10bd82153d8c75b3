"""Benchmark: the 3D world's physics speed (times real time, one core) and its camera's frame time.

Usage::

    python analysis/bench_mujoco.py [--repeat 5] [--json analysis/out/bench_mujoco.json]

Measures, as medians over ``--repeat`` runs on this machine, on the 3-block scene with the NAO
(``mujoco_world``, seed 0; MuJoCo steps on the calling thread only):

- physics, bare: ``mujoco.mj_step`` for 10 simulated seconds with the arms holding still (the floor
  of what the scene costs);
- physics, the world: :meth:`MujocoSim.step` while the person does the 3-block task (grip welds,
  contacts, the NAO's servos and velocity-limited commands every control step);
- physics, the NAO carrying: :meth:`NaoBody.carry` of red from L to CL (an IK solve per control step);
- the 2D peer: the pymunk world while the 2D person does the same task (its own real-time factor);
- frames: :meth:`MujocoCamera.render_clean` (the offscreen render alone) and ``render`` with the full
  perturbation mix (``perturb=1``), 320 x 240, against the 2D camera's ``Camera.render``.

Real-time factor = simulated seconds / wall-clock seconds. Targets (issue 24): physics >= 20 x real
time on one core, a frame <= 0.1 s.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from petri_imitation.files import write_json_atomic


def _median(repeat: int, run: Callable[[], tuple[float, float]]) -> tuple[float, float]:
    """Median (simulated s, wall s) ratio over ``repeat`` runs; returns (real-time factor, wall s)."""
    results = [run() for _ in range(repeat)]
    factors = [sim / wall for sim, wall in results]
    return statistics.median(factors), statistics.median(w for _, w in results)


def main() -> None:  # noqa: C901 - one measurement after another
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", type=Path, default=Path("analysis/out/bench_mujoco.json"))
    args = parser.parse_args()

    from petri_imitation.embodiment.mujoco.camera import MujocoCamera
    from petri_imitation.embodiment.mujoco.gl import gl_backend
    from petri_imitation.embodiment.mujoco.person import Person
    from petri_imitation.embodiment.mujoco.world import mujoco_world
    from petri_imitation.embodiment.protocols import Action
    from petri_imitation.world import Camera, Demonstrator, task_world
    from petri_imitation.world.hand_motion import carry_trajectory
    from petri_imitation.world.layout import TASKS

    definition = TASKS["three_blocks"]
    order = definition.orders()[0]

    def fresh():  # type: ignore[no-untyped-def]
        return mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=0, jitter_mm=0.0)

    def bare() -> tuple[float, float]:
        world = fresh()
        sim = world.sim
        steps = int(10.0 / sim.model.opt.timestep)
        start = time.perf_counter()
        sim.mj.mj_step(sim.model, sim.data, nstep=steps)
        return steps * sim.model.opt.timestep, time.perf_counter() - start

    def person() -> tuple[float, float]:
        world = fresh()
        t0, start = world.time_s, time.perf_counter()
        Person(world.sim, random_state=0).perform(definition, order)
        return world.time_s - t0, time.perf_counter() - start

    def carry() -> tuple[float, float]:
        world = fresh()
        sim = world.sim
        x, y, _ = sim.pose_mm("red")
        path = carry_trajectory((x, y), (-22.0, 20.0), dt_s=sim.dt_s, random_state=0).positions_mm
        t0, start = world.time_s, time.perf_counter()
        outcome = world.body.carry(Action("red", definition.goal_scene()["red"], path))
        assert outcome.ok, outcome.cause
        return world.time_s - t0, time.perf_counter() - start

    def flat() -> tuple[float, float]:
        world = task_world(definition)
        t0, start = world.time_s, time.perf_counter()
        Demonstrator(world, random_state=0).perform(definition, order)
        return world.time_s - t0, time.perf_counter() - start

    results: dict[str, object] = {"gl": gl_backend(), "machine": platform.processor() or platform.machine(),
                                  "cpus": os.cpu_count(), "repeat": args.repeat}
    for name, run in (("bare_mj_step", bare), ("world_person", person), ("world_nao_carry", carry),
                      ("pymunk_2d_person", flat)):
        factor, wall = _median(args.repeat, run)
        results[name] = {"x_real_time": round(factor, 1), "wall_s": round(wall, 3)}
        print(f"{name}: {factor:.1f} x real time ({wall:.2f} s wall)")

    world = fresh()
    frames = 30

    def per_frame(render: Callable[[], object]) -> float:
        render()  # warm up (GL context, shaders)
        times = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            for _ in range(frames):
                render()
            times.append((time.perf_counter() - start) / frames)
        return statistics.median(times)

    clean = MujocoCamera(world.sim, perturb=0.0)
    full = MujocoCamera(world.sim, perturb=1.0, random_state=3)
    flat_world, flat_camera = task_world(definition), Camera(perturb=1.0, random_state=3)
    for name, render in (("frame_3d_clean", clean.render_clean), ("frame_3d_perturbed", full.render),
                         ("frame_2d_perturbed", lambda: flat_camera.render(flat_world))):
        seconds = per_frame(render)
        results[name] = {"s_per_frame": round(seconds, 4)}
        print(f"{name}: {seconds * 1000:.1f} ms a frame")
    write_json_atomic(args.json, results)
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
