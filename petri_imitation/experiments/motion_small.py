"""Thesis 4.4.2: the small motion data set (block moves LR, RL, LRt, RLt) clustered by affinity propagation.

Recordings of the scripted demonstrator's hand at 6 frames per second are segmented, one
DMP is fitted per carry, and AP over the (per-DoF normalised) weights finds the groups.
Writes: the preference sweep (figure 4.5), the confusion matrix (table 4.1, md + json), the
members of the LR cluster with the exemplars of AP and K-medoids (figure 4.6), a segmented
recording (figure 4.2), and the exemplars rolled out to their own and to moved goals.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .base import Experiment, ExperimentResult, Option

_GROUP_ORDER = ("LR", "RL", "LRt", "RLt")


def _confusion(truth: list[str], labels: list[int]) -> tuple[list[list[int]], list[int]]:
    clusters = sorted(set(labels))
    table = [[sum(1 for t, c in zip(truth, labels, strict=True) if t == g and c == k) for k in clusters]
             for g in _GROUP_ORDER]
    return table, clusters


def _cluster_of_group(truth: list[str], labels: list[int], group: str) -> int:
    from collections import Counter

    return Counter(c for t, c in zip(truth, labels, strict=True) if t == group).most_common(1)[0][0]


def _write_tables(out: Path, table: list[list[int]], clusters: list[int], data: dict[str, Any]) -> list[Path]:
    from ..files import write_json_atomic, write_text_atomic
    from ..motion.plots import markdown_table

    header = ["true group \\ cluster"] + [f"c{k}" for k in clusters]
    rows = [[g, *row] for g, row in zip(_GROUP_ORDER, table, strict=True)]
    text = "# Table 4.1: clusters against true groups (AP, median preference)\n\n" + markdown_table(header, rows)
    text += f"\nclusters: {data['n_clusters']}, purity: {data['purity']:.3f}, segments: {len(data['truth'])}\n"
    return [
        write_text_atomic(out / "table_4_1_confusion.md", text),
        write_json_atomic(out / "table_4_1_confusion.json", {"rows": list(_GROUP_ORDER), "columns": clusters,
                                                             "counts": table}),
    ]


def _figures(out: Path, dataset: Any, dmps: list[Any], result: dict[str, Any]) -> list[Path]:
    import numpy as np

    from ..files import save_figure_atomic
    from ..motion import plots
    from ..motion.segmentation import fill_gaps, smoothed_speed

    files = []
    files.append(save_figure_atomic(plots.sweep_figure(result["sweep"], result["marks"],
                                                       "Figure 4.5: preference against clusters (small set)"),
                                    out / "figure_4_5_preference_sweep.png", dpi=120))
    rec = dataset.recordings[0]
    spans = [(s.start, s.stop, g) for (r, s), g in zip(dataset.segments, dataset.groups, strict=True) if r == 0]
    speed = smoothed_speed(fill_gaps(rec.positions_mm), rec.dt_s)
    files.append(save_figure_atomic(plots.segmentation_figure(rec.positions_mm, rec.dt_s, speed, spans),
                                    out / "figure_4_2_segmentation.png", dpi=120))
    members = [i for i, c in enumerate(result["labels_ap"]) if c == result["lr_cluster"]]
    exemplars = {"AP": result["lr_ap_exemplar"], "K-medoids": result["lr_km_exemplar"]}
    files.append(save_figure_atomic(plots.members_figure(dataset.motions, members, exemplars,
                                                         "Figure 4.6: members of the LR cluster"),
                                    out / "figure_4_6_lr_cluster.png", dpi=120))
    paths: dict[str, list[np.ndarray]] = {}
    for k, index in enumerate(result["exemplars_ap"]):
        dmp = dmps[index]
        moved = dmp.goal_ + np.array([30.0, 20.0])
        paths[f"c{k}: {dataset.groups[index]}"] = [dmp.rollout(dt=0.02), dmp.rollout(goal=moved, dt=0.02)]
    files.append(save_figure_atomic(plots.paths_figure(paths, "Exemplar DMPs: demonstrated goal (solid), "
                                                       "goal moved by (30, 20) mm (dashed)"),
                                    out / "exemplars_rollout.png", dpi=120))
    return files


def _cluster(features: Any, seed: int) -> dict[str, Any]:
    import numpy as np

    from ..motion import KMedoids, affinity_propagation, preference_sweep, resolve_preference
    from ..motion.similarity import negative_squared_euclidean

    S = negative_squared_euclidean(features)
    median = float(resolve_preference(S, "median"))
    minimum = float(resolve_preference(S, "minimum"))
    ap = affinity_propagation(S, preference=median, random_state=seed)
    ap_min = affinity_propagation(S, preference=minimum, random_state=seed)
    km = KMedoids(len(_GROUP_ORDER), metric="precomputed").fit(np.sqrt(np.maximum(-S, 0.0)))
    grid = sorted({*np.linspace(2.0 * minimum, 0.0, 30).tolist(), median, minimum})
    sweep = preference_sweep(S, grid, random_state=seed)
    return {"ap": ap, "ap_min": ap_min, "km": km, "median": median, "minimum": minimum, "sweep": sweep}


def run(*, seed: int, out: Path, per_group: int = 10, noise_mm: float = 2.0, occlusion_frames: int = 2,
        n_basis: int = 5, formulation: str = "thesis") -> ExperimentResult:
    from ..motion import DMP
    from ..motion.datasets import make_small_dataset
    from ..motion.features import weight_features
    from ..motion.metrics import purity

    dataset = make_small_dataset(per_group, random_state=seed, noise_mm=noise_mm, occlusion_frames=occlusion_frames)
    dmps = [DMP(n_basis, formulation).fit(m, dataset.dt_s) for m in dataset.motions]
    c = _cluster(weight_features(dmps), seed)
    truth = list(dataset.groups)
    labels_ap = [int(v) for v in c["ap"].labels]
    labels_km = [int(v) for v in c["km"].labels_]
    table, clusters = _confusion(truth, labels_ap)
    lr_cluster = _cluster_of_group(truth, labels_ap, "LR")
    lr_km_cluster = _cluster_of_group(truth, labels_km, "LR")
    data: dict[str, Any] = {
        "seed": seed,
        "n_clusters": int(c["ap"].exemplars.size),
        "purity": purity(truth, labels_ap),
        "confusion": table,
        "confusion_rows": list(_GROUP_ORDER),
        "confusion_columns": clusters,
        "truth": truth,
        "labels": {"dmp_ap": labels_ap, "dmp_ap_minimum": [int(v) for v in c["ap_min"].labels],
                   "dmp_kmedoids": labels_km},
        "exemplars": {"dmp_ap": [int(v) for v in c["ap"].exemplars],
                      "dmp_kmedoids": [int(v) for v in c["km"].medoid_indices_]},
        "n_clusters_minimum": int(c["ap_min"].exemplars.size),
        "converged": bool(c["ap"].converged),
        "preference": {"median": c["median"], "minimum": c["minimum"]},
        "sweep": [[p, k] for p, k in c["sweep"]],
        "n_segments": len(truth),
        "segmentation_ok": dataset.segmentation_ok,
        "segmentation_errors": dataset.segmentation_errors,
        "settings": {"per_group": per_group, "noise_mm": noise_mm, "occlusion_frames": occlusion_frames,
                     "n_basis": n_basis, "formulation": formulation, "fps": 1.0 / dataset.dt_s},
    }
    figure_inputs = {
        "sweep": c["sweep"], "marks": {"median": c["median"], "minimum": c["minimum"]}, "labels_ap": labels_ap,
        "lr_cluster": lr_cluster, "lr_ap_exemplar": int(c["ap"].exemplars[lr_cluster]),
        "lr_km_exemplar": int(c["km"].medoid_indices_[lr_km_cluster]), "exemplars_ap": data["exemplars"]["dmp_ap"],
    }
    files = _write_tables(out, table, clusters, data) + _figures(out, dataset, dmps, figure_inputs)
    from ..files import write_json_atomic

    files.append(write_json_atomic(out / "result.json", data))
    summary = (f"motion-small seed {seed}: {len(truth)} segments, {data['n_clusters']} clusters at the median "
               f"preference, purity {data['purity']:.3f}, segmentation {'ok' if dataset.segmentation_ok else 'FAILED'}")
    return ExperimentResult("motion-small", data, summary, files)


EXPERIMENT = Experiment(
    name="motion-small",
    description="thesis 4.4.2: block moves LR/RL/LRt/RLt at 6 fps, segmented, DMPs, affinity propagation",
    run=run,
    options=(
        Option("per_group", int, 10, "carries per group", low=1),
        Option("noise_mm", float, 2.0, "tracking noise (standard deviation per axis, mm)", low=0),
        Option("occlusion_frames", int, 2, "frames of one occlusion in the first recording (0: none)", low=0),
        Option("n_basis", int, 5, "DMP basis functions per DoF", low=1),
        Option("formulation", str, "thesis", "DMP formulation", choices=("thesis", "modern")),
    ),
    default_seed=0,
)
