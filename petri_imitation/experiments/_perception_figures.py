"""Figures of the perception experiment: example frames with what was perceived, accuracy by perturbation."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

PERTURBATIONS = ("noise", "blur", "gradient", "cast", "dark")


def draw(out: Path, data: dict[str, Any], test: list[Any]) -> list[Path]:
    """Write ``perception_examples.png`` and ``perception_by_perturbation.png`` into ``out``."""
    return [_examples(out, test), _by_perturbation(out, data["per_frame"])]


def _examples(out: Path, test: list[Any]) -> Path:
    """The camera's view beside what the robot read, in frames it judged still: the first frames it
    got wrong, then one frame of each kind of scene."""
    from matplotlib.figure import Figure

    from ..files import save_figure_atomic

    scored = [r for r in test if r.perceived and r.judged_still]  # what the robot reads and acts on
    wrong = [r for r in scored if not r.occluded and any(r.perceived[b] != s.describe() for b, s in r.truth.items())]
    first_of_kind: dict[str, Any] = {}
    for r in scored:
        first_of_kind.setdefault(r.kind if not r.occluded else "hand over a block", r)
    shown: list[Any] = []
    for r in wrong[:2] + list(first_of_kind.values()) + scored:
        if len(shown) < 6 and all(r.scene != other.scene for other in shown):
            shown.append(r)
    figure = Figure(figsize=(12, 6.4))
    for k, record in enumerate(shown):
        ax = figure.add_subplot(2, 3, k + 1)
        ax.imshow(record.image)
        ax.set_axis_off()
        lines = [
            f"{b}: {'ok' if record.perceived.get(b) == s.describe() else 'WRONG, read ' + record.perceived.get(b, '?')}"
            f" {s.place_id()}" for b, s in sorted(record.truth.items())
        ]
        where = f"{record.kind}, hand over a block" if record.occluded else record.kind
        ax.set_title(f"scene {record.scene} ({where})\n" + "\n".join(lines), fontsize=7, loc="left")
    figure.tight_layout()
    return save_figure_atomic(figure, out / "perception_examples.png", dpi=110)


def strength_bins(rows: list[dict[str, Any]], name: str, bins: int = 3) -> list[tuple[str, int, float]]:
    """Frames right by strength of perturbation ``name``: ``(label, frames, share right)`` per bin.

    The first bin holds the frames without the perturbation; the others split the rest into
    ``bins`` ranges of equal counts.
    """
    strengths = np.array([abs(r["perturbations"].get(name, 0.0)) for r in rows])
    correct = np.array([r["correct"] for r in rows], dtype=float)
    out = []
    off = strengths == 0
    if off.any():
        out.append(("none", int(off.sum()), float(correct[off].mean())))
    on = strengths[~off]
    if len(on):
        edges = np.unique(np.quantile(on, np.linspace(0, 1, bins + 1)))
        if len(edges) == 1:
            edges = np.array([edges[0], edges[0]])
        for k, (low, high) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
            last = k == len(edges) - 2
            inside = ~off & (strengths >= low) & ((strengths <= high) if last else (strengths < high))
            if inside.any():
                out.append((f"{low:.3g}-{high:.3g}", int(inside.sum()), float(correct[inside].mean())))
    return out


def _by_perturbation(out: Path, rows: list[dict[str, Any]]) -> Path:
    from matplotlib.figure import Figure

    from ..files import save_figure_atomic

    clean = [r for r in rows if not r["occluded"] and r.get("still_detected", True)]  # what the robot acts on
    groups_by_name = {name: strength_bins(clean, name) for name in PERTURBATIONS}
    low = min([0.9] + [g[2] for groups in groups_by_name.values() for g in groups])
    figure = Figure(figsize=(13, 3.4))
    for k, name in enumerate(PERTURBATIONS):
        ax = figure.add_subplot(1, len(PERTURBATIONS), k + 1)
        groups = groups_by_name[name]
        ax.bar(range(len(groups)), [g[2] for g in groups], color="tab:blue")
        ax.set_xticks(range(len(groups)), [f"{g[0]}\n(n={g[1]})" for g in groups], fontsize=7)
        ax.set_ylim(max(0.0, low - 0.02), 1.0)
        ax.set_title(name, fontsize=9)
        if k == 0:
            ax.set_ylabel("still frames right (no occlusion)")
    figure.tight_layout()
    return save_figure_atomic(figure, out / "perception_by_perturbation.png", dpi=110)
