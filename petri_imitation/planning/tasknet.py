"""Block-stacking plans as task nets of object states, in the learned nets' form.

A plan of a block-stacking domain (a binary ``on`` and a unary ``ontable`` or
``on-table``: the IPC-2000 4-operator ``BLOCKS`` domain, the 3-operator ``blocksworld``)
is read as *moves*: a block leaves where it rests (on a block or the table), possibly via
the hand (``holding``), and comes to rest elsewhere. :func:`plan_moves` finds them by
replaying the plan on the grounded facts, so ``unstack(c, e); put-down(c)`` is one move and
``move-b-to-t(c, e)`` another.

:func:`plan_task_net` writes the moves as a :class:`~petri_imitation.task.TaskNet`: places
are the object states the blocks go through (ids like ``c_CL_table``, with the world's table
spots from :func:`petri_imitation.task.blocksworld.placements`), one transition per distinct
move (``t1``, ``t2``, ...; input the block's old state, output its new one, a self-loop on the
state of the block it is put on; ``meta["pnp"]`` the PNP names of the plan steps it stands for,
which execution rules name; ``meta["motion"]`` how the robot carries the block, :func:`carry_exemplar`,
as nobody showed it), one token per block, the goal the plan's final scene.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import Any

from ..petrinet.net import PetriNet
from ..states import TABLE, ObjectState
from ..task.blocksworld import SPOTS, Move, initial_scene, placements, read_problem
from ..task.errors import TaskError
from ..task.plans import plan_scenes
from ..task.tasknet import TaskNet, state_meta
from .errors import PlanningError
from .grounding import Fact, GroundedProblem
from .pddl import GroundAction

__all__ = ["is_block_stacking", "plan_moves", "plan_task_net", "carry_exemplar", "HELD", "CARRY_LIFT_MM", "CARRY_S"]

HELD = "hand"
#: How high a plan's carry lifts a block above the straight line from start to goal, mm.
CARRY_LIFT_MM = 60.0
#: How long a plan's carry takes, s.
CARRY_S = 1.5
_TABLE_PREDICATES = ("ontable", "on-table")


def carry_exemplar(lift_mm: float = CARRY_LIFT_MM, duration_s: float = CARRY_S, samples: int = 40) -> dict[str, Any]:
    """How the robot carries a block for a plan, where nobody showed the motion: a ``"path"`` exemplar
    (:mod:`petri_imitation.task.motions`) rising ``lift_mm`` above the straight line at its middle
    (a half sine), over ``duration_s``."""
    s = [k / (samples - 1) for k in range(samples)]
    points = [[round(100.0 * u, 3), round(lift_mm * math.sin(math.pi * u), 3)] for u in s]
    return {"kind": "path", "points_mm": points, "duration_s": float(duration_s)}


def is_block_stacking(problem: GroundedProblem) -> bool:
    """True when the facts have a binary ``on`` and a unary ``ontable`` / ``on-table``."""
    names = {(name, len(args)) for name, args in problem.facts}
    return ("on", 2) in names and any((t, 1) in names for t in _TABLE_PREDICATES)


def _positions(facts: set[Fact] | frozenset[Fact]) -> dict[str, str]:
    where: dict[str, str] = {}
    for name, args in facts:
        if name == "on" and len(args) == 2:
            where[args[0]] = args[1]
        elif name in _TABLE_PREDICATES and len(args) == 1:
            where[args[0]] = TABLE
        elif name == "holding" and len(args) == 1:
            where[args[0]] = HELD
    return where


def plan_moves(problem: GroundedProblem, plan: Sequence[GroundAction]) -> list[tuple[Move, list[GroundAction]]]:
    """The plan's moves, each with the plan steps that make it (see the module docstring).

    Raises PlanningError when a step is not applicable (the plan does not fit the problem).
    """
    state = set(problem.init)
    rest = {b: w for b, w in _positions(state).items() if w != HELD}
    moves: list[tuple[Move, list[GroundAction]]] = []
    steps: list[GroundAction] = []
    for k, step in enumerate(plan):
        action = problem.action(step)
        missing = [f for f in action.pre if f not in state] + [f for f in action.neg_pre if f in state]
        if missing:
            raise PlanningError(f"{problem.name}: plan step {k + 1} {step.label()} is not applicable")
        state = (state - action.delete) | action.add
        steps.append(step)
        for block, where in _positions(state).items():
            if where != HELD and rest.get(block) != where:
                moves.append((Move(block, rest.get(block, TABLE), where), steps))
                rest[block] = where
                steps = []
    return moves


def _letters(problem: Any) -> dict[str, str]:
    return {name: letter for letter, name in problem.names.items()}


def _scenes(problem: GroundedProblem, plan: Sequence[GroundAction], problem_file: str | os.PathLike[str],
            ) -> tuple[Any, list[tuple[Move, list[GroundAction]]], list[dict[str, ObjectState]]]:
    """The task layer's problem, the plan's moves in its letters, and the scenes they go through."""
    try:
        bw = read_problem(os.fspath(problem_file))
        letter = _letters(bw)
        moves = [(Move(letter[m.block], letter.get(m.source, m.source), letter.get(m.target, m.target)), s)
                 for m, s in plan_moves(problem, plan)]
        scenes = plan_scenes(initial_scene(bw), placements(bw, [m for m, _ in moves]))
    except TaskError as exc:
        raise PlanningError(f"{problem_file}: {exc} (a task net puts blocks on the world's table spots "
                            f"{', '.join(SPOTS)}; --facts writes the plan over ground facts)") from None
    except KeyError as exc:
        raise PlanningError(f"{problem_file}: block {exc} of the plan is not an object of the problem") from None
    return bw, moves, scenes


def plan_task_net(problem: GroundedProblem, plan: Sequence[GroundAction],
                  problem_file: str | os.PathLike[str]) -> TaskNet:
    """The plan as a task net of object states (see the module docstring).

    ``problem_file`` is the PDDL problem, read again by the task layer for the blocks' letters
    and table spots. Raises PlanningError for a domain that is not block stacking or a start
    the table's spots cannot hold.
    """
    if not is_block_stacking(problem):
        raise PlanningError(f"{problem.name}: not a block-stacking domain (no on/ontable facts); "
                            "write the fact net instead")
    bw, moves, scenes = _scenes(problem, plan, problem_file)
    net = PetriNet(f"{problem.name}_plan")
    places: dict[ObjectState, str] = {}

    def place(state: ObjectState, tokens: int = 0) -> str:
        if state not in places:
            places[state] = state.place_id()
            net.add_place(places[state], tokens, name=f"p{len(places)}", meta=state_meta(state))
        return places[state]

    for state in scenes[0].values():
        place(state, 1)
    specs: dict[tuple[str, str, str | None], dict[str, Any]] = {}
    for k, (move, steps) in enumerate(moves):
        old, new = scenes[k][move.block], scenes[k + 1][move.block]
        support = place(scenes[k][move.target]) if move.target != TABLE else None
        key = (place(old), place(new), support)
        if key in specs:
            specs[key]["instances"] += 1
            continue
        specs[key] = {"action": " ".join(s.label() for s in steps), "block": move.block, "instances": 1,
                      "effect": f"{new.describe()} (was {old.describe()})",
                      "move": {"block": move.block, "source": move.source, "target": move.target},
                      "pddl": [s.pddl() for s in steps], "pnp": [s.pnp_name() for s in steps],
                      "motion": carry_exemplar()}
    for k, ((source, target, support), meta) in enumerate(specs.items()):
        tid = f"t{k + 1}"
        net.add_transition(tid, meta=meta)
        net.add_arc(source, tid)
        net.add_arc(tid, target)
        if support is not None:
            net.add_arc(support, tid)
            net.add_arc(tid, support)
    goal = sorted(place(s) for s in scenes[-1].values())
    net.meta["goal"] = dict.fromkeys(goal, 1)
    net.meta["plan"] = [s.label() for s in plan]
    net.meta["objects"] = {letter: name for letter, name in bw.names.items()}
    return TaskNet(net, tuple(goal), (tuple(sorted(places[s] for s in scenes[0].values())),))
