"""Fixtures of the recovery tests: the thesis's 3-block task net (from the catalogue) and its markings."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from petri_imitation.states import ObjectState
from petri_imitation.task.plans import definition_task_net
from petri_imitation.task.tasknet import TaskNet
from petri_imitation.world.layout import TASKS


@dataclass
class Three:
    """The 3-block task: its net, start scene and goal scene."""

    task: TaskNet
    start: dict[str, ObjectState]
    goal: dict[str, ObjectState]

    @property
    def net(self):
        return self.task.net


@pytest.fixture
def three() -> Three:
    definition = TASKS["three_blocks"]
    return Three(definition_task_net(definition), definition.initial_scene(), definition.goal_scene())


@pytest.fixture
def markings(three):
    """The five valid markings by name: m0, after red (m1), after blue (m2), both (m3), goal (m4)."""
    net = three.net
    m0 = net.initial_marking
    m1 = net.fire(m0, "t1")
    m2 = net.fire(m0, "t2")
    m3 = net.fire(m1, "t2")
    return {"m0": m0, "m1": m1, "m2": m2, "m3": m3, "m4": three.task.goal_marking}


@pytest.fixture
def task(three):
    """(net, goal marking, the task with ``start`` and ``goal`` scenes) of the 3-block task."""
    return three.net, three.task.goal_marking, three
