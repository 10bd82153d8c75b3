"""Task nets as PNML files: meanings, goal and motion models travel in the toolspecific element."""

from __future__ import annotations

import os

from .. import pnml
from .tasknet import TaskNet
from .validate import validate_task_net

__all__ = ["save_task_net", "load_task_net", "task_net_bytes"]


def task_net_bytes(task: TaskNet) -> bytes:
    """The PNML document of a task net (deterministic bytes)."""
    return pnml.dumps(task.to_net())


def save_task_net(task: TaskNet, path: str | os.PathLike[str]) -> None:
    """Write ``task`` as PNML to ``path`` (atomically)."""
    pnml.dump(task.to_net(), path)


def load_task_net(path: str | os.PathLike[str]) -> TaskNet:
    """The task net of a PNML file written by :func:`save_task_net`.

    Raises ``PNMLError`` for a file that cannot be read, TaskError for a net without a task
    or one that cannot be executed (:func:`~.validate.validate_task_net`: the goal, and each
    transition's block and motion), naming the file and the field or transition.
    """
    net = pnml.load(path)
    validate_task_net(net, str(path))
    return TaskNet.from_net(net)
