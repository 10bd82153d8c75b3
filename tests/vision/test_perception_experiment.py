"""The perception experiment on a few dozen frames: the JSON holds what is needed to recompute its figures."""

from __future__ import annotations

import json
from collections import Counter, defaultdict
from pathlib import Path

import pytest

from petri_imitation import experiments
from petri_imitation.experiments import ExperimentError


@pytest.fixture(scope="module")
def result(tmp_path_factory: pytest.TempPathFactory) -> dict:
    out = tmp_path_factory.mktemp("perception")
    return experiments.run("perception", seed=6, out=out, frames=24, train_frames=40).to_json()


def test_the_json_has_the_documented_fields(result: dict) -> None:
    for key in ("frames", "state_accuracy", "occluded_state_accuracy", "som_consistency", "per_frame"):
        assert key in result
    assert result["frames"] == len(result["per_frame"]) >= 24
    row = result["per_frame"][0]
    assert set(row) >= {"perturbations", "occluded", "true", "perceived", "som_unit"}
    assert set(row["perturbations"]) >= {"noise", "blur", "gradient", "cast", "dark"}
    assert set(row["true"]) == set(row["perceived"])
    assert all(isinstance(u, int) for u in row["som_unit"].values())
    assert all(Path(f).exists() for f in result["files"])
    json.dumps(result)


def test_the_figures_can_be_recomputed_from_per_frame(result: dict) -> None:
    clean = [r for r in result["per_frame"] if not r["occluded"] and r["still_detected"]]
    right = sum(r["true"] == r["perceived"] for r in clean)
    assert result["state_accuracy"] == pytest.approx(right / len(clean))
    stationary = [r for r in result["per_frame"] if not r["occluded"]]
    assert result["stationary_state_accuracy"] == pytest.approx(
        sum(r["true"] == r["perceived"] for r in stationary) / len(stationary))
    units: dict[str, Counter] = defaultdict(Counter)
    for r in clean:
        for block, desc in r["true"].items():
            if block in r["som_unit"]:  # a block read as no learned state has no unit
                units[desc][r["som_unit"][block]] += 1
    majority = sum(c.most_common(1)[0][1] for c in units.values()) / sum(sum(c.values()) for c in units.values())
    assert result["som_consistency"] == pytest.approx(majority)


def test_perception_reads_most_clean_frames_right(result: dict) -> None:
    assert result["state_accuracy"] >= 0.9
    assert result["som_consistency"] >= 0.6 and result["units_per_true_state"] < 2.0


def test_the_robot_found_the_blocks_and_positions_itself(result: dict) -> None:
    """The robot's own perceiver: the colours and the positions come from the frames, not a list."""
    true_blocks = {b for r in result["per_frame"] for b in r["true"]}
    assert set(result["blocks_found"]) == true_blocks
    assert "CameraPerceiver" in result["perceiver"]
    assert min(abs(x) for x in result["positions_mm"].values()) < 3.0  # the centre, found where blocks stood
    assert 0 < result["judged_still_frames"] <= result["frames"]


def test_bad_options_are_named(tmp_path: Path) -> None:
    with pytest.raises(ExperimentError, match="--perturb must be at least 0 and at most 3, got 5.0"):
        experiments.run("perception", out=tmp_path, frames=4, perturb=5.0)
    with pytest.raises(ExperimentError, match="--learn-from must be one of all, train, online"):
        experiments.run("perception", out=tmp_path, frames=4, learn_from="test")
