"""An independent second opinion on an accepted extension, by temporal logic (the logic layer's CTL checker).

:func:`verify_extension` decides acceptance; this module checks the accepted net again by
other means, so a sweep can count extensions that were accepted but should not have been:

- ``AG EF goal`` on the extended net (any transition) and on its actions alone from the
  error marking;
- ``AG (deadlock -> goal)``: no dead marking but the goal;
- per block, ``AG (sum of the block's places = 1)``: one token per block;
- every shortest firing sequence of the old net from its initial marking to the goal
  still fires in the new one.
"""

from __future__ import annotations

from ..analysis import all_shortest_firing_sequences
from ..logic import All, And, Compare, Deadlock, Exists, Finally, Globally, Implies, Tokens, check
from ..logic.formulas import Formula
from ..petrinet.errors import NotEnabledError
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..task.tasknet import state_from_meta
from .known import planning_net

__all__ = ["recheck_extension"]


def _goal_formula(goal: Marking) -> Formula:
    atoms = [Compare("=", Tokens((p,)), Tokens((), n))
             for p, n in zip(goal.place_ids or (), goal.tokens, strict=True) if n]
    return And(tuple(atoms)) if len(atoms) > 1 else atoms[0]


def _ag_ef(goal: Formula) -> Formula:
    return All(Globally(Exists(Finally(goal))))


def recheck_extension(old: PetriNet, new: PetriNet, goal: Marking, error: Marking) -> list[str]:
    """The problems found with an accepted extension (empty when none). ``goal``, ``error``: markings of ``new``."""
    problems = []
    g = _goal_formula(goal)
    if check(new, _ag_ef(g), max_states=100_000).verdict is not True:
        problems.append("AG EF goal fails on the extended net")
    from_error = planning_net(new)
    from_error.set_initial_marking(error)
    if check(from_error, _ag_ef(g), max_states=100_000).verdict is not True:
        problems.append("AG EF goal fails on the actions from the error marking")
    if check(new, All(Globally(Implies(Deadlock(), g))), max_states=100_000).verdict is not True:
        problems.append("a dead marking other than the goal")
    blocks: dict[str, list[str]] = {}
    for pid in new.place_ids:
        blocks.setdefault(state_from_meta(pid, new.place(pid).meta).block, []).append(pid)
    for block, places in sorted(blocks.items()):
        one = All(Globally(Compare("=", Tokens(tuple(places)), Tokens((), 1))))
        if check(new, one, max_states=100_000).verdict is not True:
            problems.append(f"block {block} does not keep one token")
    old_goal = old.marking({p: n for p, n in zip(goal.place_ids or (), goal.tokens, strict=True) if p in old.places})
    for seq in all_shortest_firing_sequences(old, old_goal).sequences:
        try:
            new.fire_sequence(new.initial_marking, seq)
        except NotEnabledError:
            problems.append(f"old sequence {' '.join(seq)} no longer fires")
    return problems
