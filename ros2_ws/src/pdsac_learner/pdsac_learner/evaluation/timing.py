"""What a results folder's runs cost here, from its timing.csv (scripts/reproduce.sh writes
one line per training and evaluation: world, method, seed, stage, updates, seconds).

    summary(root) -> {runs, train_hours, eval_hours, train_minutes: [min, median, max]}
        ({} without timing.csv; a resumed run's training parts add up; a line cut short by an
        interrupted run is skipped)
    cost_lines(summary) -> the report's "Cost here" paragraph (none for an empty summary)
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


def summary(root: Path) -> dict:
    """What the folder's runs cost (timing.csv, reproduce.sh): runs trained, hours of training
    and of evaluation, and the minutes of training per run (min, median, max)."""
    path = root / "timing.csv"
    if not path.is_file():
        return {}
    train: dict[tuple, int] = {}
    evaluation = 0
    with path.open(newline="") as f:
        for row in csv.DictReader(f):
            try:
                seconds = int(row["seconds"])
            except (KeyError, TypeError, ValueError):
                continue  # a line cut short by an interrupted run
            key = (row.get("world"), row.get("method"), row.get("seed"))
            if row.get("stage") == "train":
                train[key] = train.get(key, 0) + seconds  # a resumed run: both parts
            else:
                evaluation += seconds
    minutes = sorted(v / 60 for v in train.values())
    return {"runs": len(train), "train_hours": sum(train.values()) / 3600,
            "eval_hours": evaluation / 3600,
            "train_minutes": [minutes[0], float(np.median(minutes)), minutes[-1]] if minutes
            else []}


def _duration(hours: float) -> str:
    return f"{hours * 60:.0f} min" if hours < 1 else f"{hours:.1f} h"


def cost_lines(t: dict) -> list[str]:
    if not t.get("runs"):
        return []
    low, mid, high = t["train_minutes"]
    each = "" if t["runs"] == 1 else f" ({low:.0f}-{high:.0f} min a run, median {mid:.0f})"
    return [f"Cost here (timing.csv): {t['runs']} run{'s' * (t['runs'] > 1)}, "
            f"{_duration(t['train_hours'])} of training{each} and "
            f"{_duration(t['eval_hours'])} of evaluation on the 2-core machine.", ""]
