"""Benchmark: perception against the world's ground truth per perturbation, frames per second, SOM vs MiniSom.

Usage::

    python analysis/bench_perception.py [--frames 160] [--seed 0] [--repeat 3] [--out analysis/out]
                                        [--figure docs/images/vision_accuracy_by_perturbation.png]

1. Accuracy by perturbation. The same seeded scenes of the perception experiment (settled by
   physics, the hand held somewhere) are filmed once per setting: clean, each perturbation
   alone at half, once and twice its realistic maximum (noise sd 8 grey levels, blur kernel
   5 px, gradient +-30 %, colour cast 20 levels, a frame at half brightness), and the full mix
   at perturb 0.5 / 1 / 2. The robot's perceiver (:class:`CameraPerceiver`) learns (no labels)
   from full-mix scenes; a copy of it reads each setting's frames in order, learning online as
   in the loop, and the setting is scored as the experiment does (stationary frames without
   occlusion that the perceiver judges still; a frame is right when every block's state is).
   (The perceiver always flattens the illumination first, so there is no run without it.)
2. Frames per second of perception on full-mix frames: measuring a frame (features), a whole
   percept (features, stillness, SOM states), and the camera's rendering for scale (median over
   ``--repeat`` passes).
3. Our :class:`SelfOrganizingMap` (batch, PCA initialisation, its default convergence phase
   ``refine=True``) against MiniSom (online, PCA initialisation, the same number of sample
   presentations: epochs x samples) on the same data: the perception experiment's block feature
   vectors, and scikit-learn's digits (standardised). Time of training only, wall-clock and CPU,
   the two timed interleaved (median of ``--repeat``; MiniSom's run i uses seed + i, its QE is the
   median over those seeds and their spread is reported), quantisation and topographic error
   (each library's own, ours also without the convergence phase, and ours on MiniSom's weights as
   a cross-check). MiniSom is run at its default sigma 1.0 and at a quarter of the map, learning
   rate 0.5, its default asymptotic decay (which ends at sigma / 3); ours starts at half the map
   and ends at the same sigma / 3. Both train with BLAS limited to one thread (ours does so
   itself; MiniSom's per-sample updates do not use BLAS, the limit can only help it).
   Target: our quantisation error within 5 % of MiniSom's, in at most a third of its CPU time.

Needs ``pip install minisom`` (the ``bench`` extra).
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from petri_imitation.embodiment.protocols import Frame
from petri_imitation.experiments import _perception_scenes as scenes
from petri_imitation.experiments._perception_figures import PERTURBATIONS
from petri_imitation.experiments.perception import read_frames
from petri_imitation.files import save_figure_atomic, write_json_atomic, write_text_atomic
from petri_imitation.vision import SelfOrganizingMap
from petri_imitation.vision.learned_states import StateScales, is_resting, state_vector
from petri_imitation.vision.perceiver import CameraPerceiver
from petri_imitation.world.camera import Camera, Perturbations

ONLY_ZERO = {"noise_sd": 0.0, "blur_kernel_px": 1, "gradient": 0.0, "cast_levels": 0.0, "dark_probability": 0.0}
REALISTIC = {"noise": 8.0, "blur": 5, "gradient": 0.3, "cast": 20.0, "dark": 0.5}


def _alone(kind: str, level: float) -> Perturbations:
    fields: dict[str, Any] = dict(ONLY_ZERO)
    if kind == "noise":
        fields["noise_sd"] = level
    elif kind == "blur":
        fields["blur_kernel_px"] = int(level)
    elif kind == "gradient":
        fields["gradient"] = level
    elif kind == "cast":
        fields["cast_levels"] = level
    else:
        fields["dark_probability"], fields["dark_drop"] = 1.0, level
    return Perturbations(**fields)


def _settings() -> list[tuple[str, str, float, float, Perturbations | None]]:
    """(name, kind, level, perturb, perturbations) per setting."""
    out: list[tuple[str, str, float, float, Perturbations | None]] = [("clean", "clean", 0.0, 0.0, None)]
    for kind in PERTURBATIONS:
        for factor in (0.5, 1.0, 2.0):
            level = REALISTIC[kind] * factor
            if kind == "blur":
                level = {0.5: 3, 1.0: 5, 2.0: 9}[factor]
            if kind == "dark":
                level = min(0.25 * factor * 2, 0.85)
            out.append((f"{kind} x{factor:g}", kind, float(level), 1.0, _alone(kind, level)))
    for perturb in (0.5, 1.0, 2.0):
        out.append((f"full mix x{perturb:g}", "mix", perturb, perturb, None))
    return out


def _score(perceiver: CameraPerceiver, records: list[Any]) -> tuple[float, int]:
    """Accuracy over the unoccluded stationary frames a copy of ``perceiver`` judges still."""
    rows = [r for r in read_frames(copy.deepcopy(perceiver), records) if r["still_detected"] and not r["occluded"]]
    return (sum(r["correct"] for r in rows) / len(rows) if rows else float("nan")), len(rows)


def _learned(frames: int, seed: int) -> CameraPerceiver:
    """The robot's perceiver, fitted on ``frames`` frames of full-mix scenes."""
    mix = scenes.record(frames, seed=seed, perturb=1.0, frames_per_scene=5)
    return CameraPerceiver(random_state=seed).fit([r.image for r in mix])


def accuracy_by_perturbation(frames: int, seed: int) -> tuple[list[dict[str, Any]], CameraPerceiver]:
    """Per setting, a copy of the perceiver learned on the full mix reads (and learns from) its frames."""
    perceiver = _learned(frames, seed + 1)
    rows = []
    for name, kind, level, perturb, config in _settings():
        records = scenes.record(frames, seed=seed, perturb=perturb, frames_per_scene=5, perturbations=config)
        accuracy, n = _score(perceiver, records)
        rows.append({"setting": name, "kind": kind, "level": level, "accuracy": accuracy, "frames": n})
    return rows, perceiver


def frames_per_second(perceiver: CameraPerceiver, seed: int, repeat: int) -> dict[str, float]:
    images: list[np.ndarray] = []
    scenes.record(100, seed=seed + 7, perturb=1.0, frames_per_scene=5, on_image=images.append)
    images = images[:100]
    reader = copy.deepcopy(perceiver)

    def per_frame(job: Any) -> float:
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            for image in images:
                job(image)
            times.append((time.perf_counter() - start) / len(images))
        return statistics.median(times)

    features_s = per_frame(reader.observe)
    states_s = per_frame(lambda image: reader.perceive(Frame(0, 0.0, image=image)))
    from petri_imitation.world.physics import BlockWorld

    world = BlockWorld({"red": -22.0, "blue": 22.0})
    camera = Camera()
    render_s = per_frame(lambda _: camera.render(world))
    return {"features_fps": 1 / features_s, "states_fps": 1 / states_s, "render_fps": 1 / render_s}


def _datasets(perceiver: CameraPerceiver, seed: int) -> dict[str, np.ndarray]:
    from sklearn.datasets import load_digits
    from sklearn.preprocessing import StandardScaler

    records = scenes.record(600, seed=seed + 3, perturb=1.0, frames_per_scene=5)
    scales = perceiver.scales or StateScales()
    blocks = np.array([state_vector(f, seen, scales) for r in records
                       for seen in [perceiver.observe(r.image).features] for f in seen.values() if is_resting(f)])
    digits = StandardScaler().fit_transform(load_digits().data)
    return {"perception features": blocks, "digits (standardised)": digits}


def _timed(job: Any) -> tuple[Any, float, float]:
    """``job()``, its wall-clock and its CPU (process) time in seconds."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = job()
    return result, time.perf_counter() - wall, time.process_time() - cpu


def _minisom_run(X: np.ndarray, side: int, sigma: float, seed: int, epochs: int) -> tuple[Any, float, float]:
    from minisom import MiniSom
    from threadpoolctl import threadpool_limits

    som = MiniSom(side, side, X.shape[1], sigma=sigma, learning_rate=0.5, random_seed=seed)
    som.pca_weights_init(X)
    with threadpool_limits(limits=1, user_api="blas"):
        _, wall, cpu = _timed(lambda: som.train(X, epochs * len(X), random_order=True))
    return som, wall, cpu


def _compare(name: str, X: np.ndarray, side: int, sigma: float, seed: int, repeat: int, epochs: int) -> dict[str, Any]:
    """MiniSom at ``sigma`` against ours ending at the same neighbourhood width (MiniSom's decay ends at sigma / 3).

    The two are timed interleaved (MiniSom, ours, MiniSom, ...) so load on the machine hits both alike.
    MiniSom's run ``i`` uses seed ``seed + i`` (its sample order is random), ours is deterministic
    (PCA initialisation, batch training); MiniSom's quantisation error is the median over its seeds.
    """
    final = sigma / 3.0
    peers, ours_runs = [], []
    for i in range(repeat):
        peers.append(_minisom_run(X, side, sigma, seed + i, epochs))
        ours_runs.append(
            _timed(lambda: SelfOrganizingMap(side, side, epochs=epochs, final_sigma=final, random_state=seed).fit(X))
        )
    ours = ours_runs[-1][0]
    plain = SelfOrganizingMap(side, side, epochs=epochs, final_sigma=final, refine=False,
                              random_state=seed).fit(X)
    peer_qes = [float(p.quantization_error(X)) for p, _, _ in peers]
    peer_qe = statistics.median(peer_qes)
    peer = peers[peer_qes.index(sorted(peer_qes)[(len(peer_qes) - 1) // 2])][0]
    check = SelfOrganizingMap(side, side, epochs=1).fit(X[:2])
    check.weights_ = peer.get_weights().reshape(side * side, -1).copy()
    ours_s = statistics.median(t for _, t, _ in ours_runs)
    peer_s = statistics.median(t for _, t, _ in peers)
    ours_cpu = statistics.median(c for _, _, c in ours_runs)
    peer_cpu = statistics.median(c for _, _, c in peers)
    ours_qe = ours.quantization_error(X)
    return {
        "data": name,
        "samples": int(len(X)),
        "features": int(X.shape[1]),
        "map": f"{side}x{side}",
        "epochs": epochs,
        "minisom_sigma": sigma,
        "final_sigma": final,
        "ours_seconds": ours_s,
        "ours_cpu_seconds": ours_cpu,
        "ours_qe": ours_qe,
        "ours_te": ours.topographic_error(X),
        "ours_refine_moves": int(ours.n_refined_),
        "ours_qe_without_refine": plain.quantization_error(X),
        "ours_te_without_refine": plain.topographic_error(X),
        "minisom_seconds": peer_s,
        "minisom_cpu_seconds": peer_cpu,
        "minisom_qe": peer_qe,
        "minisom_qe_by_seed": peer_qes,
        "minisom_te": float(peer.topographic_error(X)),
        "minisom_qe_by_ours": check.quantization_error(X),
        "minisom_te_by_ours": check.topographic_error(X),
        "qe_ratio": ours_qe / peer_qe,
        "minisom_qe_ratio_range": [min(peer_qes) / peer_qe, max(peer_qes) / peer_qe],
        "time_ratio": ours_s / peer_s,
        "cpu_ratio": ours_cpu / peer_cpu,
        "met": bool(ours_qe <= 1.05 * peer_qe and ours_cpu <= peer_cpu / 3),
    }


def som_against_minisom(perception: CameraPerceiver, seed: int, repeat: int, epochs: int = 20) -> list[dict[str, Any]]:
    return [
        _compare(name, X, side, sigma, seed, repeat, epochs)
        for name, X in _datasets(perception, seed).items()
        for side in (10, 20)
        for sigma in (1.0, side / 4)
    ]


def _markdown(accuracy: list[dict[str, Any]], fps: dict[str, float], soms: list[dict[str, Any]], machine: str) -> str:
    lines = [
        f"Machine: {machine}",
        "",
        "| setting | frames judged still (no occlusion) | state accuracy |",
        "| --- | --- | --- |",
    ]
    lines += [f"| {r['setting']} | {r['frames']} | {r['accuracy']:.4f} |" for r in accuracy]
    lines += ["", "| perception | frames per second |", "| --- | --- |"]
    lines += [f"| {k} | {v:.1f} |" for k, v in fps.items()]
    lines += [
        "",
        "| data | map | MiniSom sigma | ours CPU s | MiniSom CPU s | CPU ratio | wall ratio | ours QE "
        "| MiniSom QE (median) | QE ratio | MiniSom seeds / median | ours TE | MiniSom TE "
        "| ours QE / TE without refine | target met |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in soms:
        low, high = r["minisom_qe_ratio_range"]
        lines.append(
            f"| {r['data']} ({r['samples']} x {r['features']}) | {r['map']} | {r['minisom_sigma']:g} | "
            f"{r['ours_cpu_seconds']:.3f} | {r['minisom_cpu_seconds']:.3f} | {r['cpu_ratio']:.3f} | "
            f"{r['time_ratio']:.3f} | {r['ours_qe']:.4f} | {r['minisom_qe']:.4f} | {r['qe_ratio']:.3f} | "
            f"{low:.2f}-{high:.2f} | {r['ours_te']:.3f} | {r['minisom_te']:.3f} | "
            f"{r['ours_qe_without_refine']:.4f} / {r['ours_te_without_refine']:.3f} | {'yes' if r['met'] else 'no'} |"
        )
    return "\n".join(lines) + "\n"


def _figure(accuracy: list[dict[str, Any]], path: Path) -> Path:
    from matplotlib.figure import Figure

    figure = Figure(figsize=(10, 3.6))
    ax = figure.add_subplot(1, 1, 1)
    names = [r["setting"] for r in accuracy]
    ax.bar(range(len(names)), [r["accuracy"] for r in accuracy], color="tab:blue")
    ax.axhline(0.99, color="tab:red", lw=1, ls="--", label="target 99 %")
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=7)
    ax.set_ylim(min(0.9, min(r["accuracy"] for r in accuracy) - 0.01), 1.0)
    ax.set_ylabel("stationary frames right")
    ax.legend(fontsize=8, loc="lower left")
    figure.tight_layout()
    return save_figure_atomic(figure, path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=160)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", type=Path, default=Path("analysis/out"))
    parser.add_argument("--figure", type=Path, default=Path("docs/images/vision_accuracy_by_perturbation.png"))
    parser.add_argument("--parts", default="accuracy,fps,som", help="comma-separated: accuracy, fps, som")
    args = parser.parse_args()
    parts = set(args.parts.split(","))
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}"
    if "accuracy" in parts:
        accuracy, perception = accuracy_by_perturbation(args.frames, args.seed)
    else:
        accuracy, perception = [], _learned(200, args.seed + 1)
    fps = frames_per_second(perception, args.seed, args.repeat) if "fps" in parts else {}
    soms = som_against_minisom(perception, args.seed, args.repeat) if "som" in parts else []
    result = {"machine": machine, "accuracy": accuracy, "fps": fps, "som": soms}
    args.out.mkdir(parents=True, exist_ok=True)
    write_json_atomic(args.out / "bench_perception.json", result)
    text = _markdown(accuracy, fps, soms, machine)
    write_text_atomic(args.out / "bench_perception.md", text)
    if accuracy:
        _figure(accuracy, args.figure)
    print(text, end="")  # a script's report, not library output


if __name__ == "__main__":
    main()
