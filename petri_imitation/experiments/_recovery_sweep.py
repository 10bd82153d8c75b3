"""Seeded recovery sweeps: many episodes of a task with faults, in parallel over processes or on a Dask cluster.

An episode runs the task net once with one fault (:mod:`._recovery_faults`), a scripted person to
ask, and the one executor: in the physical world (the pymunk block world, the NAO arms or the
plain hand, perceived through the camera by a copy of the perception learned from the
demonstrations) or in the fast symbolic world (named so in every output). Episodes are pure
functions of their job (task, fault, seed), so the same seeds give the same results on one
process, on a process pool and on a Dask cluster.

Knowledge carries over as a robot's would: the first episode of each teachable fault
variant (in episode order) runs first, one after another, each with the net learned so far;
the net they grow is then used by all other episodes, which run in parallel. So each
unknown fault variant needs a person once, and later episodes with it recover alone.
"""

from __future__ import annotations

import contextlib
import time
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..embodiment.protocols import Embodiment, Perception
from ..embodiment.symbolic import SymbolicPerception
from ..petrinet.marking import Marking
from ..recovery.errors import RecoveryError
from ..recovery.help import person_help
from ..recovery.recheck import recheck_extension
from ..task.tasknet import TaskNet
from ._pool import map_in_processes
from ._recovery_faults import FAULT_KINDS, TEACHABLE, FaultSpec, physical_world_for, world_for

__all__ = ["EpisodeJob", "run_episode", "recovery_sweep", "SweepResult", "OUTCOMES"]

OUTCOMES = ("recovered_alone", "taught", "recovered_after_teaching", "tolerated", "failed", "unrecoverable")


@dataclass(frozen=True)
class EpisodeJob:
    """Everything one episode needs (picklable): its index, fault, task net, nominal run and plan, and
    for the physical world the executor (``"nao"`` or ``"hand"``) and the learned perception."""

    index: int
    spec: FaultSpec
    task: TaskNet
    run: list[Marking]
    plan: list[str]
    taught_before: frozenset[str] = frozenset()
    return_net: bool = False
    max_actions: int = 20
    world: str = "symbolic"
    perception: Perception | None = None
    executor: str = "nao"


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
    from .session import run_task

    t0 = time.perf_counter()
    world: Embodiment
    perception: Perception
    if job.world == "physics":
        if job.perception is None:
            raise RecoveryError("a physical episode needs the robot's learned perception")
        world = physical_world_for(job.spec, job.task, job.run, seed=job.index, executor=job.executor)
        perception = job.perception
    else:
        world = world_for(job.spec, job.task, job.run)
        perception = SymbolicPerception()
    result, _ = run_task(job.task, world, perception, helper=person_help(world), max_actions=job.max_actions)
    detected = any(e.kind in ("known_error", "unknown_error", "perception_noise") for e in result.events)
    unsafe = 0
    for ext, report in result.extensions:
        goal = ext.net.marking(dict(job.task.goal_marking.named()))
        if report.accepted and recheck_extension(job.task.net, ext.net, goal, ext.error):
            unsafe += 1
    out: dict[str, Any] = {
        "index": job.index, "kind": job.spec.kind, "variant": job.spec.variant, "step": job.spec.step,
        "outcome": _outcome(job, result.reached_goal, detected, result.taught),
        "reached_goal": result.reached_goal, "detected": detected, "asked": result.asked,
        "taught": result.taught, "proposed": len(result.extensions), "refused": len(result.extensions) - result.taught,
        "unsafe_accepted": unsafe, "reason": result.reason, "fired": result.fired,
        "recoveries": [e.detail.get("recovery") for e in result.events if e.kind == "known_error"],
        "world_at_goal": bool(result.world_at_goal), "world": result.world,
        "seconds": time.perf_counter() - t0,
    }
    if job.return_net:
        out["task"] = result.task
    return out


@dataclass
class SweepResult:
    """All episodes (sorted by index), the task after teaching, and the summary of :meth:`summary`."""

    episodes: list[dict[str, Any]]
    task: TaskNet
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
            "net": {"places": len(self.task.net.place_ids), "transitions": len(self.task.net.transition_ids)},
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


@contextlib.contextmanager
def connected(dask: Any) -> Iterator[Any]:
    """``dask`` as a ``distributed.Client`` within the block: an address is connected to at once (RecoveryError
    when no scheduler answers, before any work) and the client closed after the block; a client or None is
    passed through as it is."""
    if not isinstance(dask, str):
        yield dask
        return
    client = _connect(dask)
    try:
        yield client
    finally:
        with contextlib.suppress(Exception):  # a scheduler gone meanwhile: nothing left to close
            client.close()


def _label(dask: Any) -> str:
    if isinstance(dask, str):
        return f"dask {dask}"
    address = getattr(getattr(dask, "scheduler", None), "address", None)
    return f"dask {address}" if isinstance(address, str) else "dask client"


#: ``mapper(fn, jobs, deliver)`` runs ``fn`` on every job and hands each result to ``deliver`` as soon as it is
#: back (in any order: a result carries its episode's index), so the sweep's progress advances during the run.
Mapper = Callable[[Callable[[EpisodeJob], dict[str, Any]], Sequence[EpisodeJob], Callable[[dict[str, Any]], None]],
                  None]


#: How long a sweep waits on a Dask cluster that has no worker left before it stops, in seconds.
DASK_NO_WORKER_GRACE_S = 30.0


def _wait_on_dask(client: Any, futures: list[Any], grace_s: float,
                  deliver: Callable[[Any], None] = lambda result: None) -> None:
    """Wait for ``futures``, handing each finished one's result to ``deliver`` as it comes (checked every second);
    RecoveryError when the cluster has had no worker for ``grace_s`` or is gone."""
    from distributed import wait

    idle_since: float | None = None
    pending = list(futures)
    while True:
        with contextlib.suppress(TimeoutError):  # a second passed: deliver what finished, look at the workers
            wait(pending, timeout=1.0)
        ready = [f.done() for f in pending]  # looked at once: a future finishing meanwhile waits for the next pass
        for future, done in zip(pending, ready, strict=True):
            if done:
                deliver(future.result())
        pending = [f for f, done in zip(pending, ready, strict=True) if not done]
        if not pending:
            return
        try:
            n_workers = len(client.scheduler_info().get("workers", {}))
        except (OSError, TimeoutError) as exc:
            raise RecoveryError(f"lost the Dask scheduler: {exc}") from None
        if n_workers:
            idle_since = None
            continue
        idle_since = time.monotonic() if idle_since is None else idle_since
        if time.monotonic() - idle_since >= grace_s:
            left = len(pending)
            raise RecoveryError(f"the Dask cluster has had no worker for {grace_s:g} s (all died or left); "
                                f"{left} of {len(futures)} episodes unfinished")


def _mapper(workers: int, dask: Any) -> tuple[Mapper, str]:
    if dask is not None:
        client = _connect(dask) if isinstance(dask, str) else dask

        def on_dask(fn: Callable[[EpisodeJob], dict[str, Any]], jobs: Sequence[EpisodeJob],
                    deliver: Callable[[dict[str, Any]], None]) -> None:
            from distributed import KilledWorker

            futures = client.map(fn, list(jobs), pure=False)
            try:
                _wait_on_dask(client, futures, DASK_NO_WORKER_GRACE_S, deliver)
            except KilledWorker as exc:
                raise RecoveryError(f"Dask workers died running an episode (distributed.KilledWorker: {exc})") from None
            finally:
                client.cancel([f for f in futures if not f.done()])

        return on_dask, _label(dask)
    if workers > 1:
        def on_pool(fn: Callable[[EpisodeJob], dict[str, Any]], jobs: Sequence[EpisodeJob],
                    deliver: Callable[[dict[str, Any]], None]) -> None:
            # workers stopped with the sweep: on SIGTERM, an error, or their parent's death (.pool)
            map_in_processes(fn, jobs, workers, chunksize=max(1, len(jobs) // (4 * workers)), on_result=deliver)

        return on_pool, f"{workers} processes"

    def in_process(fn: Callable[[EpisodeJob], dict[str, Any]], jobs: Sequence[EpisodeJob],
                   deliver: Callable[[dict[str, Any]], None]) -> None:
        for one in jobs:
            deliver(fn(one))

    return in_process, "1 process"


def _first_teachable(specs: Sequence[FaultSpec]) -> list[tuple[str, int]]:
    """``(variant, index)`` of the first episode of each teachable fault variant, in episode order."""
    first: dict[str, int] = {}
    for i, spec in enumerate(specs):
        if spec.kind in TEACHABLE:
            first.setdefault(spec.variant, i)
    return sorted(first.items(), key=lambda kv: kv[1])


def recovery_sweep(
    task: TaskNet,
    specs: Sequence[FaultSpec],
    run: list[Marking],
    plan: list[str],
    *,
    workers: int = 1,
    dask: Any = None,
    world: str = "symbolic",
    progress: Callable[[int, int], None] | None = None,
    perception: Perception | None = None,
    executor: str = "nao",
) -> SweepResult:
    """Run one episode per fault spec (module docstring).

    ``dask``: a scheduler address or a ``distributed.Client``; ``world``: ``"physics"`` (the pymunk
    block world, the robot of ``executor``, faults as shifted releases, a person's actions and
    camera glitches, perceived by a copy of ``perception``) or ``"symbolic"`` (true states, faults
    set outcomes: the fast mode).
    """
    if workers < 1:
        raise RecoveryError(f"workers must be at least 1, got {workers}")
    if world not in ("symbolic", "physics"):
        raise RecoveryError(f"world must be 'symbolic' or 'physics', not {world!r}")
    with connected(dask) as client:  # an address that does not answer stops the sweep before any episode
        return _sweep(task, specs, run, plan, workers, client, world, progress, perception, executor)


def _sweep(task: TaskNet, specs: Sequence[FaultSpec], run: list[Marking], plan: list[str], workers: int, dask: Any,
           world: str, progress: Callable[[int, int], None] | None, perception: Perception | None,
           executor: str) -> SweepResult:
    t0 = time.perf_counter()
    done: dict[int, dict[str, Any]] = {}
    current, taught = task, frozenset[str]()
    mapper, label = _mapper(workers, dask)

    def job(i: int, task: TaskNet, return_net: bool = False) -> EpisodeJob:
        return EpisodeJob(i, specs[i], task, run, plan, taught, return_net, world=world, perception=perception,
                          executor=executor)

    for variant, i in _first_teachable(specs):
        out = run_episode(job(i, current, True))
        current = out.pop("task")
        if out["taught"]:
            taught = taught | {variant}
        done[i] = out
        if progress is not None:
            progress(len(done), len(specs))
    rest = [job(i, current) for i in range(len(specs)) if i not in done]

    def deliver(out: dict[str, Any]) -> None:
        done[out["index"]] = out
        if progress is not None:
            progress(len(done), len(specs))

    mapper(run_episode, rest, deliver)
    episodes = [done[i] for i in range(len(specs))]
    return SweepResult(episodes, current, time.perf_counter() - t0, label, sorted(taught))
