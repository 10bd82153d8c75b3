"""Seeded recovery sweeps: many episodes of a task with faults, in parallel over processes or on a Dask cluster.

An episode runs the task net once in the world of true states (:mod:`.symbolic`) with one
fault (:mod:`.faults`), a scripted demonstrator to ask, and the executor of :mod:`.executor`.
Episodes are pure functions of their job (net, fault, start), so the same seeds give the same
results on one process, on a process pool and on a Dask cluster.

Knowledge carries over as a robot's would: the first episode of each teachable fault
variant (in episode order) runs first, one after another, each with the net learned so far;
the net they grow is then used by all other episodes, which run in parallel. So each
unknown fault variant needs a person once, and later episodes with it recover alone.
"""

from __future__ import annotations

import copy
import time
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..states import ObjectState
from .errors import RecoveryError
from .executor import RecoveringExecutor
from .faults import FAULT_KINDS, TEACHABLE, FaultSpec, physical_world_for, world_for
from .pool import map_in_processes
from .recheck import recheck_extension
from .symbolic import scripted_help

__all__ = ["EpisodeJob", "run_episode", "recovery_sweep", "SweepResult", "OUTCOMES"]

OUTCOMES = ("recovered_alone", "taught", "recovered_after_teaching", "tolerated", "failed", "unrecoverable")


@dataclass(frozen=True)
class EpisodeJob:
    """Everything one episode needs (picklable): its index, fault, net, goal tokens, start scene, nominal run."""

    index: int
    spec: FaultSpec
    net: PetriNet
    goal: tuple[int, ...]
    start: dict[str, ObjectState]
    run: list[Marking]
    plan: list[str]
    taught_before: frozenset[str] = frozenset()
    return_net: bool = False
    max_actions: int = 20
    world: str = "symbolic"
    camera: Any = None


def _outcome(job: EpisodeJob, reached: bool, detected: bool, taught: int) -> str:
    if job.spec.kind == "fall" and not reached:
        return "unrecoverable"
    if not reached:
        return "failed"
    if taught:
        return "taught"
    if not detected:
        return "tolerated"
    return "recovered_after_teaching" if job.spec.variant in job.taught_before else "recovered_alone"


def run_episode(job: EpisodeJob) -> dict[str, Any]:
    """One episode; a JSON-ready dict (plus ``"net"``, the net it ended with, when ``job.return_net``)."""
    t0 = time.perf_counter()
    if job.world == "physics":
        from .physical import physical_help

        camera = copy.deepcopy(job.camera) if job.camera is not None else None  # each episode from the fitted map
        world: Any = physical_world_for(job.spec, job.run, job.plan, seed=job.index, camera=camera)
        helper = physical_help(world)
    else:
        world = world_for(job.spec, job.start, job.run, job.plan)
        helper = scripted_help(world)
    executor = RecoveringExecutor(job.net, job.net.marking(job.goal), helper=helper, max_actions=job.max_actions)
    result = executor.run(world)
    detected = any(e.kind in ("known_error", "unknown_error", "perception_noise") for e in result.events)
    unsafe = 0
    for ext, report in result.extensions:
        if report.accepted and recheck_extension(job.net, ext.net, ext.net.marking(
                {p: n for p, n in zip(job.net.place_ids, job.goal, strict=True) if n}), ext.error):
            unsafe += 1
    out: dict[str, Any] = {
        "index": job.index, "kind": job.spec.kind, "variant": job.spec.variant, "step": job.spec.step,
        "outcome": _outcome(job, result.reached_goal, detected, result.taught),
        "reached_goal": result.reached_goal, "detected": detected, "asked": result.asked,
        "taught": result.taught, "proposed": len(result.extensions), "refused": len(result.extensions) - result.taught,
        "unsafe_accepted": unsafe, "reason": result.reason, "fired": result.fired,
        "recoveries": [e.detail.get("recovery") for e in result.events if e.kind == "known_error"],
        "world_at_goal": world.scene == {s.block: s for s in _goal_states(job)},
        "seconds": time.perf_counter() - t0,
    }
    if job.return_net:
        out["net"] = result.net
    return out


def _goal_states(job: EpisodeJob) -> list[ObjectState]:
    from ..states import parse_place_id

    return [parse_place_id(p) for p, n in zip(job.net.place_ids, job.goal, strict=True) if n]


@dataclass
class SweepResult:
    """All episodes (sorted by index), the net after teaching, and the summary of :meth:`summary`."""

    episodes: list[dict[str, Any]]
    net: PetriNet
    seconds: float
    workers: str
    taught_variants: list[str] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        """The JSON summary: counts per fault kind, extensions, failure causes, seconds per episode."""
        by_fault: dict[str, dict[str, int]] = {}
        for kind in FAULT_KINDS:
            eps = [e for e in self.episodes if e["kind"] == kind]
            if not eps:
                continue
            row = {"injected": len(eps), "detected": sum(e["detected"] for e in eps)}
            row.update({o: sum(e["outcome"] == o for e in eps) for o in OUTCOMES})
            row["reached_goal"] = sum(e["reached_goal"] for e in eps)
            by_fault[kind] = row
        asking = Counter(e["variant"] for e in self.episodes if e["asked"])
        teaching = Counter(e["variant"] for e in self.episodes if e["taught"])
        secs = sorted(e["seconds"] for e in self.episodes)
        recoverable = [e for e in self.episodes if e["outcome"] != "unrecoverable"]
        return {
            "trials": len(self.episodes), "by_fault": by_fault,
            "extensions_proposed": sum(e["proposed"] for e in self.episodes),
            "extensions_refused": sum(e["refused"] for e in self.episodes),
            "unsafe_extensions_accepted": sum(e["unsafe_accepted"] for e in self.episodes),
            "episodes_asking_per_variant": dict(sorted(asking.items())),
            "episodes_teaching_per_variant": dict(sorted(teaching.items())),
            "recoverable": len(recoverable),
            "recoverable_reached_goal": sum(e["reached_goal"] and e["world_at_goal"] for e in recoverable),
            "failure_causes": dict(Counter(e["reason"] for e in self.episodes if not e["reached_goal"])),
            "seconds_per_episode": {"mean": sum(secs) / len(secs) if secs else 0.0,
                                    "median": secs[len(secs) // 2] if secs else 0.0},
            "seconds_total": self.seconds, "workers": self.workers,
            "net": {"places": len(self.net.place_ids), "transitions": len(self.net.transition_ids)},
        }


def _client_class() -> Any:
    """``distributed.Client``; RecoveryError saying how to install it when the ``dask`` extra is absent."""
    try:
        from distributed import Client
    except ImportError:
        raise RecoveryError("--dask needs Dask's distributed scheduler, which is not installed: "
                            "pip install 'petri_imitation[dask]' (or run without --dask)") from None
    return Client


def _connect(address: str) -> Any:
    """A ``distributed.Client`` on the scheduler at ``address``; RecoveryError naming it when none answers."""
    client_class = _client_class()
    try:
        return client_class(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise RecoveryError(f"no Dask scheduler answers at {address!r} within 10 s: {exc}") from None


Mapper = Callable[[Callable[[EpisodeJob], dict[str, Any]], Sequence[EpisodeJob]], Iterable[dict[str, Any]]]


#: How long a sweep waits on a Dask cluster that has no worker left before it stops, in seconds.
DASK_NO_WORKER_GRACE_S = 30.0


def _wait_on_dask(client: Any, futures: list[Any], grace_s: float) -> None:
    """Wait for ``futures``; RecoveryError when the cluster has had no worker for ``grace_s`` or is gone."""
    from distributed import wait

    idle_since: float | None = None
    while True:
        try:
            wait(futures, timeout=1.0)
            return
        except TimeoutError:
            pass
        try:
            n_workers = len(client.scheduler_info().get("workers", {}))
        except (OSError, TimeoutError) as exc:
            raise RecoveryError(f"lost the Dask scheduler: {exc}") from None
        if n_workers:
            idle_since = None
            continue
        idle_since = time.monotonic() if idle_since is None else idle_since
        if time.monotonic() - idle_since >= grace_s:
            left = sum(not f.done() for f in futures)
            raise RecoveryError(f"the Dask cluster has had no worker for {grace_s:g} s (all died or left); "
                                f"{left} of {len(futures)} episodes unfinished")


def _mapper(workers: int, dask: Any) -> tuple[Mapper, str]:
    if dask is not None:
        client = dask if isinstance(dask, _client_class()) else _connect(dask)

        def on_dask(fn: Callable[[EpisodeJob], dict[str, Any]], jobs: Sequence[EpisodeJob]) -> list[dict[str, Any]]:
            from distributed import KilledWorker

            futures = client.map(fn, list(jobs), pure=False)
            try:
                _wait_on_dask(client, futures, DASK_NO_WORKER_GRACE_S)
                return list(client.gather(futures))
            except KilledWorker as exc:
                raise RecoveryError(f"Dask workers died running an episode (distributed.KilledWorker: {exc})") from None
            finally:
                client.cancel([f for f in futures if not f.done()])

        return on_dask, f"dask {dask if isinstance(dask, str) else 'client'}"
    if workers > 1:
        def on_pool(fn: Callable[[EpisodeJob], dict[str, Any]], jobs: Sequence[EpisodeJob]) -> list[dict[str, Any]]:
            # workers stopped with the sweep: on SIGTERM, an error, or their parent's death (.pool)
            return map_in_processes(fn, jobs, workers, chunksize=max(1, len(jobs) // (4 * workers)))

        return on_pool, f"{workers} processes"
    return (lambda fn, jobs: [fn(j) for j in jobs]), "1 process"


def recovery_sweep(
    net: PetriNet,
    goal: Marking,
    start: Mapping[str, ObjectState],
    specs: Sequence[FaultSpec],
    run: list[Marking],
    plan: list[str],
    *,
    workers: int = 1,
    dask: Any = None,
    world: str = "symbolic",
    progress: Callable[[int, int], None] | None = None,
    camera: Any = None,
) -> SweepResult:
    """Run one episode per fault spec (module docstring).

    ``dask``: a scheduler address or a ``distributed.Client``; ``world``: ``"symbolic"`` (true
    states, faults set outcomes) or ``"physics"`` (the pymunk block world with the plain hand,
    faults as shifted releases and a person's actions, :func:`~.faults.physical_world_for`);
    ``camera`` (physics only): a fitted :class:`~petri_imitation.task.vision_mode.CameraPerception`
    that perceives every episode, each from a copy of it as fitted (None: the true states).
    """
    if workers < 1:
        raise RecoveryError(f"workers must be at least 1, got {workers}")
    if world not in ("symbolic", "physics"):
        raise RecoveryError(f"world must be 'symbolic' or 'physics', not {world!r}")
    t0 = time.perf_counter()
    goal_tokens = tuple(net.marking(goal).tokens)
    first: dict[str, int] = {}
    for i, spec in enumerate(specs):
        if spec.kind in TEACHABLE:
            first.setdefault(spec.variant, i)
    done: dict[int, dict[str, Any]] = {}
    current, taught = net, frozenset[str]()
    for variant, i in sorted(first.items(), key=lambda kv: kv[1]):
        job = EpisodeJob(i, specs[i], current, _grow(goal_tokens, net, current), dict(start), run, plan, taught, True,
                         world=world, camera=camera)
        out = run_episode(job)
        current = out.pop("net")
        if out["taught"]:
            taught = taught | {variant}
        done[i] = out
        if progress is not None:
            progress(len(done), len(specs))
    goal_now = _grow(goal_tokens, net, current)
    rest = [EpisodeJob(i, s, current, goal_now, dict(start), run, plan, taught, world=world,
                       camera=camera)
            for i, s in enumerate(specs) if i not in done]
    mapper, label = _mapper(workers, dask)
    for out in mapper(run_episode, rest):
        done[out["index"]] = out
        if progress is not None:
            progress(len(done), len(specs))
    episodes = [done[i] for i in range(len(specs))]
    return SweepResult(episodes, current, time.perf_counter() - t0, label, sorted(taught))


def _grow(goal: tuple[int, ...], old: PetriNet, new: PetriNet) -> tuple[int, ...]:
    named = dict(zip(old.place_ids, goal, strict=True))
    return tuple(named.get(p, 0) for p in new.place_ids)
