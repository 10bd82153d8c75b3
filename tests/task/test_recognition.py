"""Action recognition over demonstrated motions: kinds apart, repetitions of a kind together."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.cluster import AffinityPropagation as SklearnAP

from petri_imitation.states import ObjectState
from petri_imitation.task import Observation, TaskError
from petri_imitation.task.events import Motion
from petri_imitation.task.motions import effect_label
from petri_imitation.task.recognition import motion_features, recognise_actions, threshold_preferences
from tests.learned import learned


def _effects(observations: list[Observation]) -> list[str]:
    return [effect_label(m, o.scenes[j + 1][m.block]) for o in observations for j, m in enumerate(o.motions)]


@pytest.mark.parametrize(("task_name", "demos", "seed"),
                         [("two_blocks", 3, 0), ("three_blocks", 2, 0), ("three_blocks", 2, 1), ("three_blocks", 3, 2)])
def test_watched_motions_of_one_kind_share_one_action_and_kinds_differ(task_name: str, demos: int, seed: int) -> None:
    seen = learned(task_name, demos, seed).watched
    merged, labelled, clusters = seen.task, seen.observations, seen.clusters
    effects = _effects(labelled)
    assert clusters.labels == effects  # every kind its own action, named after it
    assert sorted(clusters.exemplar_of) == sorted(set(effects)) and clusters.converged
    models = {}
    for o in labelled:
        for m in o.motions:
            models.setdefault(m.action, m.exemplar)
            assert m.exemplar == models[m.action]  # one exemplar per action
    for transition in merged.net.transitions.values():
        assert transition.meta["action"] == transition.meta["effect"]


def _arc(x0: float, x1: float, y0: float = 20.0, y1: float = 20.0, lift: float = 40.0, n: int = 12) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    smooth = 10 * s**3 - 15 * s**4 + 6 * s**5
    return np.column_stack([x0 + (x1 - x0) * smooth, y0 + (y1 - y0) * smooth + lift * np.sin(np.pi * s)])


def _there_and_back(name: str, shift_mm: float = 0.0) -> Observation:
    """Red L -> R and back R -> L, exact mirror images of each other (about x = shift)."""
    scenes = [{"red": ObjectState("red", "L")}, {"red": ObjectState("red", "R")}, {"red": ObjectState("red", "L")}]
    left, right = -100 + shift_mm, 100 + shift_mm
    motions = (Motion("red", _arc(left, right)), Motion("red", _arc(right, left)))
    return Observation(scenes, motions, name=name)


def test_mirrored_motions_are_different_actions_and_repetitions_one() -> None:
    labelled, clusters = recognise_actions([_there_and_back("a"), _there_and_back("b", 3.0)])
    assert clusters.labels == ["LR", "RL", "LR", "RL"]
    assert clusters.exemplar_of == {"LR": (0, 0), "RL": (0, 1)}  # the first demonstrated motion of each kind
    assert labelled[1].motions[1].exemplar == labelled[0].motions[1].exemplar


def test_a_move_onto_a_block_differs_from_one_onto_the_table() -> None:
    scenes = [{"red": ObjectState("red", "R"), "blue": ObjectState("blue", "L")},
              {"red": ObjectState("red", "L", "blue"), "blue": ObjectState("blue", "L")},
              {"red": ObjectState("red", "R"), "blue": ObjectState("blue", "L")},
              {"red": ObjectState("red", "CL"), "blue": ObjectState("blue", "L")}]
    motions = (Motion("red", _arc(100, -100, 20, 60)), Motion("red", _arc(-100, 100, 60, 20)),
               Motion("red", _arc(100, -100)))
    _, clusters = recognise_actions([Observation(scenes, motions)])
    assert len(set(clusters.labels)) == 3 and clusters.labels[0] == "RLt"


def test_features_keep_the_displacement_and_preferences_break_pair_ties() -> None:
    from petri_imitation.motion.dmp import DMP

    dmps = [DMP(n_basis=5).fit(_arc(-100, 100), 1 / 6), DMP(n_basis=5).fit(_arc(100, -100), 1 / 6)]
    features = motion_features(dmps)
    np.testing.assert_allclose(features[:, :2], [[200.0, 0.0], [-200.0, 0.0]], atol=0.05)  # the fit smooths the ends
    assert np.sqrt(np.mean((features[:, 2:] - features[:, 2:].mean(axis=0)) ** 2)) == pytest.approx(2.0)
    p = threshold_preferences(4, 25.0)
    assert p[0] == -625.0 and np.all(np.diff(p) < 0) and p[-1] == pytest.approx(-625.0 * 1.05)


def test_clusters_as_scikit_learn_at_the_same_preferences() -> None:
    observations = [_there_and_back("a"), _there_and_back("b", 3.0), _there_and_back("c", -2.0)]
    _, clusters = recognise_actions(observations)
    theirs = SklearnAP(preference=threshold_preferences(6), random_state=0).fit(clusters.features)
    relabel = {c: clusters.labels[int(np.flatnonzero(theirs.labels_ == c)[0])] for c in set(theirs.labels_)}
    assert [relabel[c] for c in theirs.labels_] == clusters.labels


def test_other_preferences_are_still_accepted_and_bad_settings_named() -> None:
    _, clusters = recognise_actions([_there_and_back("a")], preference="median")
    assert len(clusters.labels) == 2
    with pytest.raises(TaskError, match="new_motion_mm"):
        recognise_actions([_there_and_back("a")], new_motion_mm=0.0)
    with pytest.raises(TaskError, match="shape_mm"):
        recognise_actions([_there_and_back("a")], shape_mm=float("nan"))
