"""Summary: what the NAO's wrist does to the blocks in the 3D world, from ``experiment task-3block`` runs.

Usage::

    for s in 0 1 2 3 4; do
      python -m petri_imitation.cli.main experiment task-3block --world mujoco --wrist hold --grip full \\
          --runs 1 --seed $s --out runs/hold-full-$s
    done
    python analysis/summarise_grip3d.py runs/hold-full-* [--json OUT.json]

For each run folder (its ``three_blocks_episodes.json``) and each episode: whether the robot perceived the goal
(``reached_goal``) and whether the world truly is at the goal (``goal_reached``, the scoring code's truth), and,
for each NAO carry, the block's turn about the vertical when let go (``released_yaw_deg``, the hand's) and at rest
(``placed_yaw_deg``) and its tilt in the camera's plane at rest. Then, per block: how often it came to rest turned
about the vertical by more than the world's 5 degrees (the thesis's "set down at an angle"), and the range.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

TOLERANCE_DEG = 5.0  # the world's rule for an aligned block (petri_imitation.world.truth.ANGLE_TOLERANCE_DEG)


def summarise(folders: list[Path]) -> dict[str, Any]:
    """The episodes of ``folders`` and their summary (see the module docstring)."""
    episodes: list[dict[str, Any]] = []
    for folder in folders:
        for episode in json.loads((folder / "three_blocks_episodes.json").read_text()):
            carries = [{"block": a["block"], "released_yaw_deg": a.get("released_yaw_deg"),
                        "placed_yaw_deg": a.get("placed_yaw_deg"), "placed_angle_deg": a.get("placed_angle_deg")}
                       for a in episode["arm"]]
            episodes.append({"run": folder.name, "kind": episode["kind"], "perceived_goal": episode["reached_goal"],
                             "true_goal": episode["goal_reached"], "asked": episode.get("asked"),
                             "reason": episode.get("reason"), "carries": carries})
    per_block: dict[str, dict[str, Any]] = {}
    for episode in episodes:
        for carry in episode["carries"]:
            yaw = carry["placed_yaw_deg"]
            if yaw is None:
                continue
            row = per_block.setdefault(carry["block"], {"carries": 0, "turned": 0, "placed_yaw_deg": []})
            row["carries"] += 1
            row["turned"] += int(abs(yaw) > TOLERANCE_DEG)
            row["placed_yaw_deg"].append(yaw)
    for row in per_block.values():
        yaws = row.pop("placed_yaw_deg")
        row["placed_yaw_deg_range"] = [min(yaws), max(yaws)]
    return {
        "episodes": len(episodes),
        "perceived_goal": sum(bool(e["perceived_goal"]) for e in episodes),
        "true_goal": sum(bool(e["true_goal"]) for e in episodes),
        "asked": sum(int(e["asked"] or 0) for e in episodes),
        "per_block": per_block,
        "runs": episodes,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--json", type=Path, default=None, help="write the whole summary here")
    args = parser.parse_args()
    summary = summarise(args.folders)
    print(f"{summary['episodes']} episodes: the robot perceived the goal in {summary['perceived_goal']}, the world "
          f"was truly at the goal in {summary['true_goal']}; the robot asked {summary['asked']} time(s)")
    for block, row in sorted(summary["per_block"].items()):
        low, high = row["placed_yaw_deg_range"]
        print(f"  {block}: {row['turned']} of {row['carries']} carries at rest turned about the vertical by over "
              f"{TOLERANCE_DEG:g} degrees (from {low:+.1f} to {high:+.1f})")
    if args.json is not None:
        args.json.write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
