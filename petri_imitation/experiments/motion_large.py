"""Thesis 4.4.3 and 4.4.4: the large motion data set (mocap6 exercises) and the cost of each clusterer.

Each labelled exercise segment of mocap6 is cut into single repetitions; each repetition is
modelled by a DMP (5 weights per DoF, as the thesis) and by a 5-state left-to-right HMM.
Clusterings: AP on DMP weights and on negative symmetric-KL HMM similarities (at the median
and minimum preference), Ward on DMP weights (cut at the number of exercises, dendrogram
with the 8- and 9-cluster cuts too) and K-medoids on DMP weights. Scores: adjusted Rand
index against the per-frame labels. Table 4.2: measured time and peak memory against N
for each algorithm, with the fitted growth exponent.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .base import Experiment, ExperimentError, ExperimentResult, Option


def default_data_dir() -> Path | None:
    """``../shared/data/mocap`` beside the project root, when it exists."""
    candidate = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "mocap"
    return candidate if candidate.is_dir() else None


def _ap(S: Any, preference: Any, seed: int) -> Any:
    """AP at damping 0.5; rerun at 0.9 for up to 1000 iterations when it oscillates (Frey and Dueck's advice)."""
    from ..motion import affinity_propagation

    result = affinity_propagation(S, preference=preference, random_state=seed)
    if not result.converged:
        result = affinity_propagation(S, preference=preference, random_state=seed, damping=0.9, max_iter=1000)
    return result


def _models(reps: list[Any], n_basis: int, formulation: str, seed: int, hmm_draws: int) -> dict[str, Any]:
    from ..motion import DMP, HMMSimilarity
    from ..motion.features import weight_features
    from ..motion.similarity import negative_squared_euclidean

    dmps = [DMP(n_basis, formulation).fit(r.X, 0.1) for r in reps]
    features = weight_features(dmps)
    hmm = HMMSimilarity(n_states=5, n_draws=hmm_draws, random_state=seed).fit([r.X for r in reps])
    return {"dmps": dmps, "features": features, "S_dmp": negative_squared_euclidean(features),
            "S_hmm": hmm.similarity_}


def _clusterings(models: dict[str, Any], k: int, seed: int) -> dict[str, Any]:
    import numpy as np

    from ..motion import KMedoids, WardClustering

    out: dict[str, Any] = {}
    for name, S in (("dmp", models["S_dmp"]), ("hmm", models["S_hmm"])):
        for pref in ("median", "minimum"):
            out[f"{name}_ap" + ("" if pref == "median" else "_minimum")] = _ap(S, pref, seed)
    out["ward"] = WardClustering(k).fit(models["features"])
    out["kmedoids"] = KMedoids(k, metric="precomputed").fit(np.sqrt(np.maximum(-models["S_dmp"], 0.0)))
    return out


def _labels(c: dict[str, Any]) -> dict[str, list[int]]:
    return {
        "dmp_ap": [int(v) for v in c["dmp_ap"].labels],
        "hmm_ap": [int(v) for v in c["hmm_ap"].labels],
        "dmp_ward": [int(v) for v in c["ward"].labels_],
        "dmp_kmedoids": [int(v) for v in c["kmedoids"].labels_],
        "dmp_ap_minimum": [int(v) for v in c["dmp_ap_minimum"].labels],
        "hmm_ap_minimum": [int(v) for v in c["hmm_ap_minimum"].labels],
    }


def _composition_table(truth: list[str], labels: list[int], exemplars: list[int]) -> list[list[Any]]:
    from collections import Counter

    rows = []
    for k in sorted(set(labels)):
        counts = Counter(t for t, c in zip(truth, labels, strict=True) if c == k)
        exemplar = truth[exemplars[k]] if k < len(exemplars) else "-"
        rows.append([f"c{k}", exemplar, ", ".join(f"{name} x{n}" for name, n in counts.most_common())])
    return rows


def _write_tables(out: Path, truth: list[str], c: dict[str, Any], data: dict[str, Any]) -> list[Path]:
    from ..files import write_json_atomic, write_text_atomic
    from ..motion.plots import markdown_table

    text = "# Large motion data set (mocap6 repetitions)\n\n"
    text += markdown_table(["method", "clusters", "ARI"],
                           [[m, data["n_clusters"][m], f"{v:.3f}"] for m, v in data["ari_all"].items()])
    for key, title in (("dmp_ap", "Figure 4.10: AP on DMP weights"), ("hmm_ap", "Figure 4.12: AP on HMM similarities")):
        for suffix, pref in (("", "median"), ("_minimum", "minimum")):
            result = c[key + suffix]
            rows = _composition_table(truth, [int(v) for v in result.labels], [int(v) for v in result.exemplars])
            text += f"\n## {title}, {pref} preference: {result.exemplars.size} clusters\n\n"
            text += markdown_table(["cluster", "exemplar's exercise", "members"], rows)
    files = [write_text_atomic(out / "large_clusters.md", text)]
    files.append(write_json_atomic(out / "large_ari.json", {"ari": data["ari"], "ari_all": data["ari_all"],
                                                            "n_clusters": data["n_clusters"]}))
    return files


def _figures(out: Path, reps: list[Any], truth: list[str], models: dict[str, Any], c: dict[str, Any],
             channel_names: list[str], seed: int) -> list[Path]:
    from matplotlib.figure import Figure

    from ..files import save_figure_atomic
    from ..motion import plot_dendrogram, preference_sweep, resolve_preference
    from ..motion.plots import channels_figure, sweep_figure

    files = []
    for name, number in (("S_dmp", "4_9"), ("S_hmm", "4_11")):
        S = models[name]
        marks = {"median": float(resolve_preference(S, "median")), "minimum": float(resolve_preference(S, "minimum"))}
        sweep = preference_sweep(S, n_values=20, random_state=seed)
        figure = sweep_figure(sweep, marks, f"Figure {number.replace('_', '.')}: preference against clusters "
                              f"({'DMP weights' if name == 'S_dmp' else 'HMM similarities'})")
        files.append(save_figure_atomic(figure, out / f"figure_{number}_preference_sweep.png", dpi=120))
    figure = Figure(figsize=(12, 4.5))
    ax = figure.add_subplot()
    plot_dendrogram(c["ward"], ax, labels=truth, cuts=(8, 9, c["ward"].n_clusters))
    ax.set_title("Figure 4.13: Ward's dendrogram on DMP weights")
    figure.tight_layout()
    files.append(save_figure_atomic(figure, out / "figure_4_13_ward_dendrogram.png", dpi=120))
    shown = {}
    exemplars = [int(v) for v in c["dmp_ap"].exemplars]
    for exercise in ("Squat", "KneeRaise", "JumpJack"):
        chosen = [e for e in exemplars if truth[e] == exercise]
        if chosen:
            dmp = models["dmps"][chosen[0]]
            shown[f"{exercise}: exemplar #{chosen[0]} ({reps[chosen[0]].sequence}), DMP rollout"] = dmp.rollout()
    if shown:
        figure = channels_figure(shown, channel_names, 0.1, "Figures 4.14/4.15: representative motions")
        files.append(save_figure_atomic(figure, out / "figure_4_14_representatives.png", dpi=110))
    return files


def run(*, seed: int, out: Path, data: Path | None = None, n_basis: int = 5, formulation: str = "thesis",
        hmm_draws: int = 2, no_complexity: bool = False) -> ExperimentResult:
    from ..files import write_json_atomic
    from ..motion.datasets import load_mocap6_repetitions
    from ..motion.errors import MotionError
    from ..motion.metrics import adjusted_rand_index

    folder = Path(data) if data is not None else default_data_dir()
    if folder is None:
        raise ExperimentError("no mocap data: ../shared/data/mocap is absent; pass --data DIR (the folder holding "
                              "mocap6/mocap6.mat)")
    try:
        reps, action_names = load_mocap6_repetitions(folder)
    except MotionError as exc:
        raise ExperimentError(str(exc)) from None
    truth = [action_names[r.label] for r in reps]
    k = len(set(truth))
    models = _models(reps, n_basis, formulation, seed, hmm_draws)
    c = _clusterings(models, k, seed)
    labels = _labels(c)
    ari_all = {name: adjusted_rand_index(truth, value) for name, value in labels.items()}
    result: dict[str, Any] = {
        "seed": seed,
        "ari": {key: ari_all[key] for key in ("dmp_ap", "hmm_ap", "dmp_ward", "dmp_kmedoids")},
        "ari_all": ari_all,
        "n_clusters": {name: len(set(value)) for name, value in labels.items()},
        "truth": truth,
        "labels": labels,
        "repetitions": [{"sequence": r.sequence, "start": r.start, "stop": r.stop} for r in reps],
        "n_repetitions": len(reps),
        "settings": {"n_basis": n_basis, "formulation": formulation, "hmm_states": 5, "hmm_draws": hmm_draws,
                     "ward_clusters": k, "kmedoids_clusters": k, "data": str(folder)},
    }
    files = _write_tables(out, truth, c, result)
    from ..motion.datasets import load_mocap6_channel_names

    files += _figures(out, reps, truth, models, c, load_mocap6_channel_names(folder), seed)
    if not no_complexity:
        from ..motion.complexity import measure_complexity

        result["complexity"], extra = measure_complexity(out, reps, seed)
        files += extra
    files.append(write_json_atomic(out / "result.json", result))
    ari = result["ari"]
    summary = (f"motion-large: {len(reps)} repetitions of {k} exercises; ARI dmp_ap {ari['dmp_ap']:.3f}, "
               f"hmm_ap {ari['hmm_ap']:.3f}, dmp_ward {ari['dmp_ward']:.3f}, dmp_kmedoids {ari['dmp_kmedoids']:.3f}")
    return ExperimentResult("motion-large", result, summary, files)


EXPERIMENT = Experiment(
    name="motion-large",
    description="thesis 4.4.3/4.4.4: mocap6 exercise repetitions; DMP+AP, HMM+AP, Ward, K-medoids; table 4.2",
    run=run,
    options=(
        Option("data", Path, None, "mocap folder holding mocap6/mocap6.mat (default ../shared/data/mocap)"),
        Option("n_basis", int, 5, "DMP basis functions per DoF", low=1),
        Option("formulation", str, "thesis", "DMP formulation", choices=("thesis", "modern")),
        Option("hmm_draws", int, 2, "Monte Carlo sequences per HMM for the KL distance", low=1),
        Option("no_complexity", bool, False, "skip table 4.2 (time and memory against N)"),
    ),
    default_seed=0,
)
