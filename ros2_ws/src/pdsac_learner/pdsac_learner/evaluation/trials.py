"""The paper's protocol as data: trials (target, seed, optional start), their seeds, targets
files, and the one error type of evaluation (a one-line message).

    Trial, trial_seed(seed, index), make_trials(targets, trials_per_target, seed, starts=None),
    load_targets(path), EvaluationError, one_line(err)
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from pdsac_learner.csv_log import is_number


class EvaluationError(Exception):
    """Bad input or a failed back end; the message is the one line the user sees."""


def one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


@dataclass(frozen=True)
class Trial:
    index: int
    target_index: int
    target: tuple[float, float, float]
    seed: int
    start: tuple[float, float, float] | None = None  # None: the world's start (the paper's)
    start_yaw: float = 0.0  # rad, with start

    def start_pose(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(position, quaternion xyzw) of the start, or None for the world's."""
        if self.start is None:
            return None
        from hydrone_sim.world import quaternion_from_rpy

        return np.array(self.start, dtype=np.float64), quaternion_from_rpy(0.0, 0.0,
                                                                           self.start_yaw)


def trial_seed(seed: int, index: int) -> int:
    """Seed of trial `index`: independent of the number of trials, the same in every back end."""
    return int(np.random.SeedSequence([int(seed), int(index)]).generate_state(1, np.uint32)[0])


def make_trials(targets: np.ndarray, trials_per_target: int, seed: int,
                starts: Sequence | None = None) -> list[Trial]:
    """trials_per_target trials per target, target by target, each with its own seed; starts
    (one (position, yaw) per target, the navigation protocol's) or the world's start."""
    targets = np.asarray(targets, dtype=np.float64).reshape(-1, 3)
    if starts is not None and len(starts) != len(targets):
        raise EvaluationError(f"{len(starts)} starts for {len(targets)} targets")
    trials = []
    for t, target in enumerate(targets):
        start, yaw = (None, 0.0) if starts is None else (
            tuple(float(v) for v in starts[t][0]), float(starts[t][1]))
        for _ in range(trials_per_target):
            i = len(trials)
            trials.append(Trial(i, t, tuple(float(v) for v in target), trial_seed(seed, i),
                                start, yaw))
    return trials


def load_targets(path: str | Path) -> np.ndarray:
    """Targets [[x, y, z], ...] from a YAML (a list, or {targets: [...]}) or CSV/text file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise EvaluationError(f"cannot read targets file {path}: {err.strerror}") from None
    try:
        if path.suffix.lower() in (".csv", ".txt"):
            rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
            if rows and not is_number(rows[0][0]):
                rows = rows[1:]  # a header line
            data = [[float(v) for v in row] for row in rows]
        else:
            data = yaml.safe_load(text)
            if isinstance(data, dict):
                data = data.get("targets", data.get("eval_targets"))
        targets = np.array(data, dtype=np.float64)
    except (ValueError, TypeError, yaml.YAMLError) as err:
        raise EvaluationError(f"targets file {path} is not a list of [x, y, z] "
                              f"({one_line(err)[:80]})") from None
    if targets.ndim != 2 or targets.shape[1] != 3 or len(targets) == 0:
        raise EvaluationError(f"targets file {path} must hold at least one [x, y, z] target, "
                              f"got shape {list(targets.shape)}")
    if not np.isfinite(targets).all():
        raise EvaluationError(f"targets file {path} has NaN or infinite coordinates")
    return targets
