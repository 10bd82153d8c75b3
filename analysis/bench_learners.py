"""Benchmark: our motion learners against the peers, in one process, same inputs.

DMP fitting (3 DoF, 1000 samples, 50 basis functions, 1 s at 1 ms steps; clean and with
5 mm Gaussian noise): ours (``petri_imitation.motion.DMP``, modern and thesis
formulations) against pydmps (``DMPs_discrete.imitate_path``) and movement_primitives
(``DMP.imitate``). Fit time is the median of ``--runs`` fits; the reproduction error is
the largest and the RMS distance, in mm, between each library's rollout to the
demonstrated start and goal and the *clean* demonstration.

Affinity propagation at N = 500 and 2000 points (10-D blobs, 8 centres, the same numeric
preference: the median of the similarities, as scikit-learn's default, and the same
``random_state``): ours against ``sklearn.cluster.AffinityPropagation``. Time: median of
``--runs`` fits (at most 3 at N = 2000); peak memory: ``tracemalloc`` peak of one more fit;
labels compared. One untimed warm-up fit of each library first (our first fit in a process
imports numba and loads the compiled loops: ``ap_first_call_s``, reported apart). The runs of
all libraries are interleaved, and both wall-clock and CPU time (``process_time``) are
reported, since the machine is shared. ``--blas-threads 1`` limits BLAS for both libraries (the
one BLAS call of each, the Gram matrix of X, gains nothing from threads at this size, and
OpenBLAS's idle threads spin for a while after it, which adds CPU time to both).

    python analysis/bench_learners.py            # 5 runs (3 for AP at N = 2000)
    python analysis/bench_learners.py --runs 3
    python analysis/bench_learners.py --cross-check 60   # AP labels vs scikit-learn, random inputs, 60 s

Writes ``analysis/out/bench_learners.{md,json}``. Needs the ``bench`` extra (pydmps,
movement-primitives; movement_primitives also imports pytransform3d).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
import tracemalloc
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from petri_imitation.files import write_json_atomic, write_text_atomic  # noqa: E402
from petri_imitation.motion import DMP, AffinityPropagation, negative_squared_euclidean  # noqa: E402

SAMPLES, DT, BASIS = 1000, 0.001, 50


def demonstration() -> np.ndarray:
    """The 3-DoF demonstration, shape (1000, 3), in mm: a reach with a loop, a rise, a wave."""
    t = np.linspace(0.0, 1.0, SAMPLES)
    s = t**3 * (10 - 15 * t + 6 * t**2)
    return np.column_stack([300.0 * s + 40.0 * np.sin(2 * np.pi * s), 120.0 * np.sin(np.pi * s),
                            60.0 * s + 30.0 * np.sin(3 * np.pi * s)])


def interleaved(functions: dict[str, Callable[[], Any]], runs: int) -> dict[str, tuple[float, float, Any]]:
    """Median wall-clock and CPU seconds of each function, the runs of all functions interleaved
    (so a change of the machine's load hits every library alike), and each one's last result."""
    wall: dict[str, list[float]] = {name: [] for name in functions}
    cpu: dict[str, list[float]] = {name: [] for name in functions}
    last: dict[str, Any] = {}
    for _ in range(runs):
        for name, function in functions.items():
            start, start_cpu = time.perf_counter(), time.process_time()
            last[name] = function()
            wall[name].append(time.perf_counter() - start)
            cpu[name].append(time.process_time() - start_cpu)
    return {name: (statistics.median(wall[name]), statistics.median(cpu[name]), last[name]) for name in functions}


def _errors(rollout: np.ndarray, clean: np.ndarray) -> dict[str, float]:
    n = min(len(rollout), len(clean))
    diff = np.linalg.norm(rollout[:n] - clean[:n], axis=1)
    return {"max_mm": float(diff.max()), "rms_mm": float(np.sqrt((diff**2).mean()))}


def dmp_ours(formulation: str) -> Callable[[np.ndarray], tuple[Callable[[], Any], Callable[[Any], np.ndarray]]]:
    def setup(y: np.ndarray) -> tuple[Callable[[], Any], Callable[[Any], np.ndarray]]:
        return (lambda: DMP(BASIS, formulation).fit(y, DT)), (lambda model: model.rollout())
    return setup


def dmp_pydmps(y: np.ndarray) -> tuple[Callable[[], Any], Callable[[Any], np.ndarray]]:
    import pydmps.dmp_discrete

    def fit() -> Any:
        model = pydmps.dmp_discrete.DMPs_discrete(n_dmps=3, n_bfs=BASIS, dt=DT)
        model.imitate_path(y.T.copy())
        return model

    def rollout(model: Any) -> np.ndarray:
        model.reset_state()
        return np.asarray(model.rollout(timesteps=SAMPLES)[0])

    return fit, rollout


def dmp_movement_primitives(y: np.ndarray) -> tuple[Callable[[], Any], Callable[[Any], np.ndarray]]:
    from movement_primitives.dmp import DMP as PeerDMP

    t = np.arange(SAMPLES) * DT

    def fit() -> Any:
        model = PeerDMP(n_dims=3, execution_time=t[-1], dt=DT, n_weights_per_dim=BASIS)
        model.imitate(t, y)
        return model

    def rollout(model: Any) -> np.ndarray:
        model.configure(start_y=y[0], goal_y=y[-1])
        return np.asarray(model.open_loop()[1])

    return fit, rollout


def bench_dmp(runs: int) -> list[dict[str, Any]]:
    clean = demonstration()
    noisy = clean + np.random.default_rng(0).normal(0.0, 5.0, clean.shape)
    libraries = {"ours (modern)": dmp_ours("modern"), "ours (thesis)": dmp_ours("thesis"),
                 "pydmps": dmp_pydmps, "movement_primitives": dmp_movement_primitives}
    rows = []
    for condition, y in (("clean", clean), ("5 mm noise", noisy)):
        setups = {name: setup(y) for name, setup in libraries.items()}
        for fit, _ in setups.values():
            fit()  # warm-up: imports and caches, not timed
        timings = interleaved({name: fit for name, (fit, _) in setups.items()}, runs)
        for name, (wall, cpu, model) in timings.items():
            errors = _errors(setups[name][1](model), clean)
            rows.append({"condition": condition, "library": name, "fit_s": wall, "fit_cpu_s": cpu, **errors})
    return rows


def _peak(function: Callable[[], Any]) -> int:
    tracemalloc.start()
    try:
        function()
        return int(tracemalloc.get_traced_memory()[1])
    finally:
        tracemalloc.stop()


def _fit_ap(cls: Any, X: np.ndarray, preference: float) -> Any:
    return cls(preference=preference, random_state=0).fit(X)


def ap_first_call_s() -> float:
    """Seconds of our first AP fit in this process (numba import and compiled-code loading, or compiling
    when its cache is cold); later fits skip it. Call before anything else has fitted."""
    X, _ = _blobs(50)
    start = time.perf_counter()
    _fit_ap(AffinityPropagation, X, -100.0)
    return time.perf_counter() - start


def _blobs(n: int) -> tuple[np.ndarray, np.ndarray]:
    from sklearn.datasets import make_blobs

    X, y = make_blobs(n, centers=8, n_features=10, cluster_std=2.0, random_state=0)
    return np.asarray(X), np.asarray(y)


def _blas_limit(threads: int | None) -> Any:
    """A context limiting the BLAS threads (threadpoolctl), or none when ``threads`` is None."""
    from contextlib import nullcontext

    if threads is None:
        return nullcontext()
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=threads, user_api="blas")


def bench_ap(runs: int, sizes: tuple[int, ...], blas_threads: int | None = None) -> list[dict[str, Any]]:
    """Our AP against scikit-learn's at each N: medians of ``runs`` interleaved fits (at most 3 above
    N = 500), after one untimed warm-up fit of each library; ``blas_threads`` limits BLAS (both libraries)."""
    from sklearn.cluster import AffinityPropagation as PeerAP

    rows = []
    with _blas_limit(blas_threads):
        warm = _blobs(60)[0]
        for cls in (AffinityPropagation, PeerAP):
            _fit_ap(cls, warm, -100.0)  # imports and compiled code loaded, not timed
        for n in sizes:
            X, _ = _blobs(n)
            preference = float(np.median(negative_squared_euclidean(X)))
            fits: dict[str, Callable[[], Any]] = {
                "ours": partial(_fit_ap, AffinityPropagation, X, preference),
                "scikit-learn": partial(_fit_ap, PeerAP, X, preference),
            }
            reps = runs if n <= 500 else max(1, min(runs, 3))
            timings = interleaved(fits, reps)
            same = bool(np.array_equal(timings["ours"][2].labels_, timings["scikit-learn"][2].labels_))
            for name, (wall, cpu, model) in timings.items():
                peak = _peak(fits[name]) / 2**20
                rows.append({"n": n, "library": name, "fit_s": wall, "fit_cpu_s": cpu, "peak_mib": peak,
                             "clusters": int(len(model.cluster_centers_indices_)), "n_iter": int(model.n_iter_),
                             "labels_identical": same, "blas_threads": blas_threads or "default"})
    return rows


def ap_ratios(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per N: scikit-learn's time over ours (wall, CPU) and our peak memory over theirs."""
    out = []
    for n in sorted({r["n"] for r in rows}):
        ours = next(r for r in rows if r["n"] == n and r["library"] == "ours")
        peer = next(r for r in rows if r["n"] == n and r["library"] == "scikit-learn")
        out.append({"n": n, "speedup_wall": peer["fit_s"] / ours["fit_s"],
                    "speedup_cpu": peer["fit_cpu_s"] / ours["fit_cpu_s"],
                    "peak_ratio": ours["peak_mib"] / peer["peak_mib"], "labels_identical": ours["labels_identical"]})
    return out


def _random_features(rng: np.random.Generator) -> np.ndarray:
    """A random feature set (n, d): Gaussian, integer grid (ties), far from the origin, duplicates, any scale."""
    n, d = int(rng.integers(2, 300)), int(rng.integers(1, 22))
    kind = int(rng.integers(0, 5))
    if kind == 1:
        return rng.integers(0, 3, size=(n, d)).astype(float)
    if kind == 2:
        return 10.0 ** rng.uniform(-3, 6) + rng.normal(size=(n, d))
    if kind == 3:
        return rng.normal(size=(max(1, n // 4), d))[rng.integers(0, max(1, n // 4), n)]
    return rng.normal(size=(n, d)) * (10.0 ** rng.uniform(-8, 8) if kind == 4 else 1.0)


def cross_check_ap(seconds: float, seed: int = 0) -> dict[str, Any]:
    """Random settings (preference quantile, damping, seed, max_iter, convergence_iter) on random features
    for ``seconds``: how many fits gave scikit-learn's labels, exemplars and iteration count."""
    import warnings

    from sklearn.cluster import AffinityPropagation as PeerAP

    rng = np.random.default_rng(seed)
    start, runs, mismatches = time.perf_counter(), 0, []
    while time.perf_counter() - start < seconds:
        X = _random_features(rng)
        settings: dict[str, Any] = {"preference": float(np.quantile(negative_squared_euclidean(X), rng.uniform(0, 1))),
                    "damping": float(rng.choice([0.5, 0.6, 0.75, 0.9, 0.95])), "random_state": int(rng.integers(1000)),
                    "max_iter": int(rng.choice([5, 50, 200])), "convergence_iter": int(rng.choice([3, 15]))}
        ours = AffinityPropagation(**settings).fit(X)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            peer = PeerAP(**settings).fit(X)
        runs += 1
        if not (np.array_equal(ours.labels_, peer.labels_) and ours.n_iter_ == peer.n_iter_
                and np.array_equal(ours.cluster_centers_indices_, peer.cluster_centers_indices_)):
            mismatches.append({"shape": list(X.shape), **settings})
    return {"runs": runs, "mismatches": mismatches, "seed": seed}


def _markdown(dmp_rows: list[dict[str, Any]], ap_rows: list[dict[str, Any]], meta: dict[str, Any]) -> str:
    from petri_imitation.motion.plots import markdown_table

    text = "# Motion learners benchmark\n\n" + "\n".join(f"- {k}: {v}" for k, v in meta.items()) + "\n\n"
    text += "## DMP fitting (3 DoF, 1000 samples, 50 basis functions)\n\n"
    text += markdown_table(["condition", "library", "fit (ms)", "fit CPU (ms)", "max error (mm)", "RMS error (mm)"],
                           [[r["condition"], r["library"], f"{1e3 * r['fit_s']:.2f}", f"{1e3 * r['fit_cpu_s']:.2f}",
                             f"{r['max_mm']:.2f}", f"{r['rms_mm']:.2f}"] for r in dmp_rows])
    text += "\n## Affinity propagation (10-D blobs, equal preference and random_state)\n\n"
    text += f"Our first fit in the process (numba import, compiled code loaded): {meta['ap_first_call_s']:.2f} s.\n\n"
    text += markdown_table(["N", "library", "fit (s)", "fit CPU (s)", "peak memory (MiB)", "clusters", "iterations",
                            "labels identical"],
                           [[r["n"], r["library"], f"{r['fit_s']:.3f}", f"{r['fit_cpu_s']:.3f}", f"{r['peak_mib']:.1f}",
                             r["clusters"], r["n_iter"], r["labels_identical"]] for r in ap_rows])
    text += "\n" + markdown_table(["N", "scikit-learn / ours (wall)", "(CPU)", "our peak / theirs", "labels identical"],
                                  [[r["n"], f"{r['speedup_wall']:.2f}", f"{r['speedup_cpu']:.2f}",
                                    f"{r['peak_ratio']:.3f}", r["labels_identical"]] for r in ap_ratios(ap_rows)])
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs per measurement (median)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[500, 2000], help="AP problem sizes")
    parser.add_argument("--out", type=Path, default=HERE / "out", help="output folder")
    parser.add_argument("--cross-check", type=float, default=0.0, metavar="SECONDS",
                        help="only compare AP labels with scikit-learn on random inputs for SECONDS")
    parser.add_argument("--blas-threads", type=int, default=None,
                        help="limit BLAS threads for both AP libraries (default: as the machine has)")
    args = parser.parse_args(argv)
    if args.cross_check > 0:
        result = cross_check_ap(args.cross_check)
        sys.stdout.write(f"AP cross-check: {result['runs']} random fits, {len(result['mismatches'])} differ from "
                         f"scikit-learn {result['mismatches']}\n")
        return 0 if not result["mismatches"] else 1
    import pydmps
    import sklearn

    meta = {"machine": f"{platform.processor() or platform.machine()}, {platform.python_version()}",
            "numpy": np.__version__, "scikit-learn": sklearn.__version__,
            "pydmps": getattr(pydmps, "__version__", "0.2"), "runs": args.runs,
            "started": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
            "load_average": " ".join(f"{v:.2f}" for v in os.getloadavg()), "cpus": os.cpu_count()}
    meta["ap_first_call_s"] = ap_first_call_s()
    dmp_rows = bench_dmp(args.runs)
    ap_rows = bench_ap(args.runs, tuple(args.sizes), args.blas_threads)
    text = _markdown(dmp_rows, ap_rows, meta)
    write_text_atomic(args.out / "bench_learners.md", text)
    write_json_atomic(args.out / "bench_learners.json", {"meta": meta, "dmp": dmp_rows, "ap": ap_rows})
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
