"""Scoring what the robot saw: one function for a 2D episode and a 3D film."""

from __future__ import annotations

import pytest

from petri_imitation.embodiment.mujoco.film import Film
from petri_imitation.embodiment.protocols import BlockView, Percept
from petri_imitation.experiments.scoring import score_percepts, true_scenes
from petri_imitation.states import ObjectState
from petri_imitation.world.episode import Episode
from petri_imitation.world.truth import TrueState

RED_LEFT = ObjectState("red", "L", "table")
RED_CENTRE = ObjectState("red", "C", "table")
POSITIONS = {"L1": -98.0, "C": 0.0}  # the robot's own names: L1 is nearest the layout's L


def _percept(state: ObjectState, *, still: bool = True) -> Percept:
    return Percept(blocks={"red": BlockView("red", state)}, still=still)


def _true(state: ObjectState) -> dict[str, TrueState]:
    return {"red": TrueState(state, x_mm=0.0, y_mm=20.0, offset_mm=0.0, angle_deg=0.0, held=False, airborne=False)}


def _percepts() -> list[Percept]:
    # right (named the robot's way), wrong, right but moving (not judged)
    return [_percept(ObjectState("red", "L1", "table")), _percept(RED_LEFT), _percept(RED_CENTRE, still=False)]


def test_an_episode_and_a_film_with_the_same_truth_score_the_same() -> None:
    truths = [RED_LEFT, RED_CENTRE, RED_CENTRE]
    episode = Episode(fps=6.0, frames=[None] * 3, truth=[_true(s) for s in truths])  # type: ignore[list-item]
    film = Film(fps=6.0, frames=[None] * 3, truth=[{"red": s} for s in truths])  # type: ignore[list-item]
    assert true_scenes(episode) == true_scenes(film) == [{"red": s} for s in truths]
    scores = [score_percepts(_percepts(), record, POSITIONS) for record in (episode, film)]
    assert scores[0] == scores[1]
    assert scores[0]["still_frames"] == 2 and scores[0]["correct"] == 1 and scores[0]["accuracy"] == 0.5


def test_percepts_and_truth_of_different_lengths_are_refused() -> None:
    film = Film(fps=6.0, frames=[None] * 2, truth=[{"red": RED_LEFT}] * 2)  # type: ignore[list-item]
    with pytest.raises(ValueError, match="3 percepts for a recording of 2 frames"):
        score_percepts(_percepts(), film, POSITIONS)
