"""Task learning: Petri nets built from watched demonstrations (thesis chapter 5).

- :mod:`.events`: observations (scene - motion - scene ...);
- :mod:`.training`: incremental PN training (5.2.1);
- :mod:`.merging`: merging nets of several demonstrations (5.2.2);
- :mod:`.tasknet`: the learned task net, its meanings, goal, tables and PNML round trip;
- :mod:`.motions`: action labels and exemplar motion models carried by transitions;
- :mod:`.recognition`: DMP features and affinity propagation over the observed motions;
- :mod:`.watch`, :mod:`.observe`: demonstrations watched through the camera, perceived and cut
  into observations;
- :mod:`.planning`: the one planner (shortest plans to the goal, learned corrections first);
- :mod:`.targets`: actions from a transition and the percept (grasp and placement targets from
  perceived positions);
- :mod:`.plans`, :mod:`.blocksworld`: symbolic demonstrations from plans and block-stacking problems.

The executor that carries a task net out is the recovery layer's (imitation is recovery with
nobody to ask); the studies live in :mod:`petri_imitation.experiments`.

World-facing modules import the world, robot, vision and motion layers inside functions, so
the symbolic core needs none of them.

Conventions are documented in ``docs/task-learning.md``.
"""

from .errors import TaskError
from .events import Motion, Observation, changed_blocks, symbolic_observation
from .merging import learn_task, merge_task_nets
from .motions import effect_label, path_exemplar, recognise_by_effect, rollout
from .persist import load_task_net, save_task_net
from .tasknet import TaskNet
from .training import TaskTrainer, action_arcs, trace_of, train

__all__ = [
    "Motion", "Observation", "TaskError", "TaskNet", "TaskTrainer", "action_arcs", "changed_blocks",
    "effect_label", "learn_task", "load_task_net", "merge_task_nets", "path_exemplar", "recognise_by_effect",
    "rollout", "save_task_net", "symbolic_observation", "trace_of", "train",
]
