"""The SOM of continuous features: units read back as object states; new situations get units of their own."""

from __future__ import annotations

import numpy as np

from petri_imitation.states import ObjectState
from petri_imitation.vision.features import BlockFeatures
from petri_imitation.vision.learned_states import StateMap, StateScales, state_vector, support_of

HUES = {"red": 0.0, "blue": 228.0, "green": 128.0}
POSITIONS = {"L1": -100.0, "C": 0.0, "R1": 100.0}


def _block(
    name: str, x: float, bottom: float = 0.0, support: tuple[str, ...] = (), offset: float = 0.0
) -> BlockFeatures:
    return BlockFeatures(
        name, (x, bottom + 20.0), 1600.0, 1.0, 1.0, 0.0, bottom + 40.0, bottom, x - 20, x + 20, 700,
        on_table=not support, support=support, offset_mm=offset, hue_deg=HUES[name],
    )  # fmt: skip


def _samples(rng: np.random.Generator) -> list[dict[str, BlockFeatures]]:
    frames = []
    for _ in range(30):
        jitter = rng.normal(0.0, 0.8, 3)
        frames.append({"red": _block("red", -100 + jitter[0]), "blue": _block("blue", 100 + jitter[1])})
        red = _block("red", jitter[2])
        frames.append({"red": red, "blue": _block("blue", jitter[2] + jitter[0], 40.0, ("red",), jitter[0])})
    return frames


def _fitted() -> StateMap:
    frames = _samples(np.random.default_rng(0))
    rows = [(b, f) for f in frames for b in f.values()]
    X = np.array([state_vector(b, f, StateScales()) for b, f in rows])
    return StateMap(random_state=0).fit(X, [support_of(b) for b, _ in rows])


def test_every_situation_seen_reads_back_from_its_units() -> None:
    states = _fitted()
    read = {states.state_of(u, HUES, POSITIONS) for u in range(64)} - {None}
    assert read == {
        ObjectState("red", "L1"),
        ObjectState("blue", "R1"),
        ObjectState("red", "C"),
        ObjectState("blue", "C", "red"),
    }


def test_a_new_support_and_a_misalignment_get_units_of_their_own() -> None:
    states = _fitted()
    frame = {"green": _block("green", 0.0), "blue": _block("blue", 1.0, 40.0, ("green",), 1.0)}
    seen = ObjectState("blue", "C", "green")
    vector = state_vector(frame["blue"], frame, StateScales())
    assert states.read(vector, seen, HUES, POSITIONS) is None  # never seen: not read as blue on red
    unit = states.learn(vector, seen, HUES, POSITIONS)
    assert states.n_new_units_ == 1 and states.state_of(unit, HUES, POSITIONS) == seen
    assert states.read(vector, seen, HUES, POSITIONS) == unit
    frame = {"red": _block("red", 0.0), "blue": _block("blue", 10.0, 40.0, ("red",), 10.0)}
    vector = state_vector(frame["blue"], frame, StateScales())
    unit = states.learn(vector, ObjectState("blue", "C", "red"), HUES, POSITIONS)
    assert states.n_new_units_ == 2 and states.state_of(unit, HUES, POSITIONS) == ObjectState("blue", "C", "red", False)
