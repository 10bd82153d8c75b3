"""Study: the camera perceiver over seeds, with 3, 4 and 5 blocks, scored against the world's truth.

Usage::

    python analysis/study_perceiver.py [--seeds 5] [--blocks 3 4 5] [--misplace MM] [--json OUT.json]

For each block count and seed: one scripted demonstration (person and camera seeded, full
perturbations) to learn from, and another (other seeds) to perceive, optionally with the last
block put ``--misplace`` mm off-centre (a situation never seen). Reported per run: blocks
found right, positions learned, frames scored (truly and perceived still), the share of block
states read right there, the largest centre error (mm), still precision (share of perceived
still frames in which the world rests) and recall (share of truly still 3-frame windows
perceived still), new units learned online, and the CPU time per frame. The tasks are the
test suite's (``tests/vision/scripted.py``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from petri_imitation.vision.perceiver import CameraPerceiver  # noqa: E402
from tests.vision.scripted import demonstrate  # noqa: E402
from tests.vision.test_perceiver_world import score  # noqa: E402


def run(n_blocks: int, seed: int, misplace: float) -> dict[str, object]:
    training = demonstrate(n_blocks, seed=100 + seed)
    start = time.process_time()
    perceiver = CameraPerceiver(random_state=seed).fit(training.frames())
    fit_s = time.process_time() - start
    last = training.task.steps[-1][0].block
    test = demonstrate(n_blocks, seed=200 + seed, misplace={last: misplace} if misplace else None)
    start = time.process_time()
    result, _ = score(perceiver, test)
    per_frame_ms = 1000 * (time.process_time() - start) / len(test.episode)
    return {
        "blocks": n_blocks,
        "seed": seed,
        "blocks_right": sorted(perceiver.blocks_) == sorted(training.task.blocks),
        "positions": len(perceiver.positions_),
        "scored_frames": result.scored_frames,
        "block_frames": result.block_frames,
        "state_share": round(result.state_share, 4),
        "max_centre_error_mm": round(result.max_centre_error_mm, 2),
        "still_precision": round(result.still_precision, 3),
        "still_recall": round(result.still_recall, 3),
        "moved_while_still": result.moved_while_still,
        "hidden_right": round(result.hidden_right, 4),
        "new_units": perceiver.states_.n_new_units_,
        "fit_s": round(fit_s, 2),
        "perceive_ms_per_frame": round(per_frame_ms, 1),
        "wrong": result.wrong[:5],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--blocks", type=int, nargs="+", default=[3, 4, 5])
    parser.add_argument("--misplace", type=float, default=0.0)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rows = [run(n, s, args.misplace) for n in args.blocks for s in range(args.seeds)]
    for row in rows:
        print(json.dumps({k: v for k, v in row.items() if k != "wrong"}), row["wrong"] or "")
    for n in args.blocks:
        mine = [r for r in rows if r["blocks"] == n]
        right = sum(float(r["state_share"]) * int(r["block_frames"]) for r in mine)  # type: ignore[arg-type]
        total = sum(int(r["block_frames"]) for r in mine)  # type: ignore[call-overload]
        worst = max(float(r["max_centre_error_mm"]) for r in mine)  # type: ignore[arg-type]
        print(f"{n} blocks: states right {right / max(total, 1):.4f} of {total} block-frames, worst centre {worst} mm")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
