"""Block-stacking problems beyond the thesis: PDDL blocks-world instances in the block world.

- :func:`read_problem` reads a PDDL problem (IPC-2000 ``BLOCKS`` or the 3-operator
  ``blocksworld`` domain): its blocks, initial ``on``/``ontable`` facts and goal ``on`` facts.
  Block names become lower-case letters (``b1`` -> ``a``, ...; the map is kept) since object
  states name blocks by letters.
- :func:`plan` solves it with the package's own goal search: the problem is written as a
  P/T net (places ``on_x_y``, ``ontable_x``, ``clear_x`` and ``spot`` holding the free table
  spots; one transition per move of a clear block onto a clear block or the table) and
  :func:`petri_imitation.analysis.shortest_firing_sequence` finds a shortest plan.
- :func:`placements` turns the plan into placements in the world: the table has four spots,
  ``L``, ``CL``, ``CR``, ``R`` (40 mm blocks at C would touch CL and CR), each tower standing
  on one; a block put on the table takes the first free spot.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..petrinet.net import PetriNet
from ..states import TABLE, ObjectState
from .errors import TaskError

__all__ = ["Problem", "Move", "read_problem", "generated_problem", "random_problem", "coloured", "plan", "placements",
           "SPOTS", "block_specs"]

SPOTS: tuple[str, ...] = ("L", "CL", "CR", "R")
"""Table spots a tower can stand on, left to right."""
_TOKEN = re.compile(r"\(|\)|[^\s()]+")


@dataclass(frozen=True)
class Problem:
    """A blocks-world problem: ``blocks`` (letters), ``on`` (block -> block under it, or
    ``"table"``) at the start, ``goal_on`` the goal's ``on`` facts, ``names`` letter -> PDDL name."""

    name: str
    blocks: tuple[str, ...]
    on: Mapping[str, str]
    goal_on: Mapping[str, str]
    names: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Move:
    """Move ``block`` from ``source`` (a block or ``"table"``) onto ``target`` (a block or ``"table"``)."""

    block: str
    source: str
    target: str


def _parse(text: str) -> list[Any]:
    stack: list[list[Any]] = [[]]
    for token in _TOKEN.findall(re.sub(r";[^\n]*", "", text)):
        if token == "(":
            stack.append([])
        elif token == ")":
            if len(stack) == 1:
                raise TaskError("unbalanced ')' in the PDDL text")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(token.lower())
    if len(stack) != 1:
        raise TaskError("unbalanced '(' in the PDDL text")
    return stack[0]


def _section(tree: list[Any], key: str) -> list[Any]:
    for item in tree:
        if isinstance(item, list) and item and item[0] == key:
            return item[1:]
    raise TaskError(f"the PDDL problem has no ({key} ...) section")


def _letters(k: int) -> str:
    out = ""
    k += 1
    while k:
        k, r = divmod(k - 1, 26)
        out = chr(ord("a") + r) + out
    return out


def _facts(items: list[Any]) -> list[list[str]]:
    if len(items) == 1 and isinstance(items[0], list) and items[0] and items[0][0] == "and":
        items = items[0][1:]
    return [f for f in items if isinstance(f, list) and f and all(isinstance(x, str) for x in f)]


def read_problem(path: str | Path) -> Problem:
    """The blocks-world problem of a PDDL file (see the module docstring)."""
    text = Path(path).read_text()
    tree = _parse(text)
    problem = next((t for t in tree if isinstance(t, list) and t and t[0] == "define"), None)
    if problem is None:
        raise TaskError(f"{path}: no (define (problem ...)) found")
    name = next((t[1] for t in problem if isinstance(t, list) and t and t[0] == "problem"), Path(path).stem)
    objects = [o for o in _section(problem, ":objects") if o not in ("-", "block")]
    names = {_letters(k): o for k, o in enumerate(sorted(objects))}
    letter = {o: k for k, o in names.items()}
    on: dict[str, str] = {}
    for fact in _facts(_section(problem, ":init")):
        if fact[0] == "on" and len(fact) == 3:
            on[letter[fact[1]]] = letter[fact[2]]
        elif fact[0] in ("ontable", "on-table") and len(fact) == 2:
            on[letter[fact[1]]] = TABLE
    goal = {letter[f[1]]: letter[f[2]] for f in _facts(_section(problem, ":goal")) if f[0] == "on" and len(f) == 3}
    missing = sorted(set(names) - set(on))
    if missing:
        raise TaskError(f"{path}: the initial state does not say where {[names[m] for m in missing]} are")
    return Problem(str(name), tuple(sorted(names)), on, goal, names)


def generated_problem(n_blocks: int) -> Problem:
    """A problem of ``n_blocks`` blocks: dealt left to right into up to four towers, to be stacked
    into one tower ``a`` on ``b`` on ``c`` ... (the scaling study's problems)."""
    if n_blocks < 2:
        raise TaskError(f"a generated problem needs at least 2 blocks, got {n_blocks}")
    blocks = tuple(_letters(k) for k in range(n_blocks))
    towers: list[list[str]] = [[] for _ in range(min(len(SPOTS), n_blocks))]
    on: dict[str, str] = {}
    for k, block in enumerate(blocks):
        tower = towers[k % len(towers)]
        on[block] = tower[-1] if tower else TABLE
        tower.append(block)
    goal = {blocks[k]: blocks[k + 1] for k in range(n_blocks - 1)}
    return Problem(f"tower-{n_blocks}", blocks, on, goal, {b: b for b in blocks})


def coloured(problem: Problem) -> Problem:
    """The problem with its blocks named by the colours they are painted (:data:`petri_imitation.world.layout.PALETTE`,
    in block order), as a camera that names blocks by their colour sees them; at most six blocks."""
    from ..world.layout import PALETTE

    if len(problem.blocks) > len(PALETTE):
        raise TaskError(f"{problem.name}: {len(problem.blocks)} blocks, but only {len(PALETTE)} colours to paint them")
    colour = dict(zip(problem.blocks, sorted(PALETTE), strict=False))

    def rename(b: str) -> str:
        return b if b == TABLE else colour[b]

    names = {colour[b]: problem.names.get(b, b) for b in problem.blocks}
    return Problem(problem.name, tuple(sorted(colour.values())), {rename(b): rename(s) for b, s in problem.on.items()},
                   {rename(b): rename(s) for b, s in problem.goal_on.items()}, names)


def _towers(blocks: list[str], rng: Any, spots: int) -> dict[str, str]:
    """Each block's support when ``blocks`` (in this order) are dealt into 1 .. ``spots`` random towers."""
    k = int(rng.integers(1, min(spots, len(blocks)) + 1))
    cuts = sorted(int(c) for c in rng.choice(np.arange(1, len(blocks)), size=k - 1, replace=False)) if k > 1 else []
    on: dict[str, str] = {}
    for tower in np.split(np.array(blocks), cuts):
        for depth, block in enumerate(tower):
            on[str(block)] = TABLE if depth == 0 else str(tower[depth - 1])
    return on


def random_problem(n_blocks: int, seed: int, *, max_height: int = 3) -> Problem:
    """A seeded random task of ``n_blocks`` blocks of distinct colours (:data:`petri_imitation.world.layout.PALETTE`):
    random start and goal arrangements of towers on the table's spots, no tower taller than
    ``max_height`` (what the arms reach), the goal differing from the start. Its goal names where every
    block ends, on a block or on the table."""
    from ..world.layout import PALETTE

    if not 2 <= n_blocks <= len(PALETTE):
        raise TaskError(f"a random task has 2 to {len(PALETTE)} blocks (one colour each), not {n_blocks}")
    rng = np.random.default_rng([seed, n_blocks])
    blocks = [str(b) for b in rng.permutation(sorted(PALETTE))[:n_blocks]]
    for _ in range(1000):
        start = _towers(list(rng.permutation(blocks)), rng, len(SPOTS))
        goal = _towers(list(rng.permutation(blocks)), rng, len(SPOTS))
        if start != goal and max(_height(start), _height(goal)) <= max_height:
            names = tuple(sorted(str(b) for b in blocks))
            return Problem(f"custom-{n_blocks}-{seed}", names, start, goal, {b: b for b in names})
    raise TaskError(f"no random task of {n_blocks} blocks with towers of at most {max_height} found")


def _height(on: Mapping[str, str]) -> int:
    def depth(b: str) -> int:
        return 1 if on[b] == TABLE else 1 + depth(on[b])

    return max(depth(b) for b in on)


def _planning_net(problem: Problem) -> PetriNet:
    """The problem as a P/T net: a marking is a blocks-world state, a transition a move."""
    blocks = problem.blocks
    net = PetriNet(f"{problem.name}_domain")
    towers = sum(1 for b in blocks if problem.on[b] == TABLE)
    if towers > len(SPOTS):
        raise TaskError(f"{problem.name}: {towers} towers at the start, but the table has {len(SPOTS)} spots")
    covered = set(problem.on.values())
    for b in blocks:
        net.add_place(f"ontable_{b}", int(problem.on[b] == TABLE))
        net.add_place(f"clear_{b}", int(b not in covered))
        for c in blocks:
            if c != b:
                net.add_place(f"on_{b}_{c}", int(problem.on[b] == c))
    net.add_place("spot", len(SPOTS) - towers)
    for b in blocks:
        for src in (TABLE, *blocks):
            for dst in (TABLE, *blocks):
                if src == dst or b in (src, dst):
                    continue
                _add_move(net, b, src, dst)
    return net


def _add_move(net: PetriNet, b: str, src: str, dst: str) -> None:
    tid = f"move_{b}_{src}_{dst}"
    net.add_transition(tid)
    have = f"ontable_{b}" if src == TABLE else f"on_{b}_{src}"
    put = f"ontable_{b}" if dst == TABLE else f"on_{b}_{dst}"
    inputs = {have, f"clear_{b}"} | ({"spot"} if dst == TABLE else {f"clear_{dst}"})
    outputs = {put, f"clear_{b}"} | ({"spot"} if src == TABLE else {f"clear_{src}"})
    for p in sorted(inputs):
        net.add_arc(p, tid)
    for p in sorted(outputs):
        net.add_arc(tid, p)


def plan(problem: Problem, *, max_states: int = 2_000_000) -> list[Move]:
    """A shortest sequence of moves from the start to the goal (goal search on the planning net)."""
    from ..analysis import shortest_firing_sequence

    net = _planning_net(problem)
    goal = {(f"ontable_{b}" if c == TABLE else f"on_{b}_{c}"): 1 for b, c in problem.goal_on.items()}
    result = shortest_firing_sequence(net, goal, max_states=max_states)
    if not result.reachable:
        why = result.proof or result.stop_reason
        raise TaskError(f"{problem.name}: no plan reaches the goal ({why})")
    moves = []
    for tid in result.sequence or []:
        _, b, src, dst = tid.split("_")
        moves.append(Move(b, src, dst))
    return moves


@dataclass(frozen=True)
class _Placement:
    """Duck-typed like the world's ``Placement``: put ``block`` at ``location`` onto ``onto``."""

    block: str
    location: str
    onto: tuple[str, ...] = ()

    def goal_state(self) -> ObjectState:
        return ObjectState(self.block, self.location, "+".join(self.onto) if self.onto else TABLE)


def initial_spots(problem: Problem) -> dict[str, str]:
    """The spot of each tower's bottom block at the start (in block order, left to right)."""
    bottoms = [b for b in problem.blocks if problem.on[b] == TABLE]
    return {b: SPOTS[k] for k, b in enumerate(bottoms)}


def initial_scene(problem: Problem) -> dict[str, ObjectState]:
    """Every block's object state at the start."""
    spots = initial_spots(problem)

    def spot_of(b: str) -> str:
        return spots[b] if problem.on[b] == TABLE else spot_of(problem.on[b])

    return {b: ObjectState(b, spot_of(b), problem.on[b]) for b in problem.blocks}


def placements(problem: Problem, moves: list[Move]) -> list[Any]:
    """The world placements of a plan: stacked blocks go to their target tower's spot, a block
    put on the table to the first free spot."""
    scene = initial_scene(problem)
    used = {s.location for s in scene.values() if s.support == TABLE}
    out = []
    for move in moves:
        old = scene[move.block]
        if old.support == TABLE:
            used.discard(old.location)
        if move.target == TABLE:
            free = [s for s in SPOTS if s not in used]
            if not free:
                raise TaskError(f"{problem.name}: no free table spot for {move.block!r}")
            step = _Placement(move.block, free[0])
            used.add(free[0])
        else:
            step = _Placement(move.block, scene[move.target].location, (move.target,))
        scene[move.block] = step.goal_state()
        out.append(step)
    return out


def block_specs(problem: Problem) -> dict[str, Any]:
    """A 40 mm wooden cube per block, each its own hue (for the camera)."""
    import colorsys

    from ..world.layout import PALETTE, BlockSpec

    specs = {}
    for k, b in enumerate(problem.blocks):
        if b in PALETTE:
            specs[b] = BlockSpec(b, 40.0, 40.0, PALETTE[b])
            continue
        r, g, bl = colorsys.hsv_to_rgb(k / max(1, len(problem.blocks)), 0.85, 0.8)
        specs[b] = BlockSpec(b, 40.0, 40.0, (int(r * 255), int(g * 255), int(bl * 255)))
    return specs
