"""Result files of an evaluation, written atomically: eval_<world>.json / .csv (summary and
one row per trial) and trajectories_<world>.npz (save_trajectories / load_trajectories);
json_safe(value): NaN and infinities as null, for every JSON result file.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

import numpy as np

from pdsac_learner.atomic import write_atomic, write_csv_atomic
from pdsac_learner.evaluation.loop import Evaluation, Trajectory


def json_safe(value):
    """value with every non-finite float replaced by None (JSON has no NaN), recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


def save_trajectories(path: Path, trajectories: Sequence[Trajectory]) -> None:
    """All trajectories in one npz: per-step arrays concatenated, `offsets` splits them."""
    lengths = [len(t.stamps_ns) for t in trajectories]
    arrays = {
        "offsets": np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        "trial": np.array([t.trial for t in trajectories], dtype=np.int64),
        "target_index": np.array([t.target_index for t in trajectories], dtype=np.int64),
        "goal": np.array([t.goal for t in trajectories]).reshape(-1, 3),
        "outcome": np.array([t.outcome for t in trajectories], dtype="U9"),
        "episode_return": np.array([t.episode_return for t in trajectories]),
        "scan_geometry": np.array(json.dumps(trajectories[0].scan_geometry if trajectories
                                             else {})),
    }
    for name in ("stamps_ns", "positions", "quaternions", "linear_velocity",
                 "angular_velocity", "ranges"):
        arrays[name] = np.concatenate([getattr(t, name) for t in trajectories])
    # actions/cmds have one row fewer per episode: pad each with a last row of NaN.
    for name in ("actions", "cmds"):
        arrays[name] = np.concatenate(
            [np.vstack([getattr(t, name), np.full((1, 3), np.nan)]) for t in trajectories])
    write_atomic(path, lambda f: np.savez_compressed(f, **arrays))


def load_trajectories(path: str | Path) -> list[Trajectory]:
    with np.load(path) as z:
        o = z["offsets"]
        geometry = json.loads(str(z["scan_geometry"]))
        out = []
        for i in range(len(z["trial"])):
            a, b = o[i], o[i + 1]
            out.append(Trajectory(
                int(z["trial"][i]), int(z["target_index"][i]), z["goal"][i],
                str(z["outcome"][i]), float(z["episode_return"][i]), z["stamps_ns"][a:b],
                z["positions"][a:b], z["quaternions"][a:b], z["linear_velocity"][a:b],
                z["angular_velocity"][a:b], z["ranges"][a:b], z["actions"][a:b - 1],
                z["cmds"][a:b - 1], geometry))
    return out


def write_results(ev: Evaluation, out_dir: str | Path, extra: dict | None = None,
                  stem: str | None = None) -> dict:
    """eval_<world>.json / .csv and trajectories_<world>.npz in out_dir; another stem (e.g.
    navigation_<world>) gives <stem>.json / .csv and trajectories_<stem>.npz. Returns the paths."""
    out = Path(out_dir)
    json_stem = stem or f"eval_{ev.world}"
    stem = json_stem.removeprefix("eval_")
    summary = ev.summary
    doc = {
        "label": ev.label, "world": ev.world, "backend": ev.backend, "seed": ev.seed,
        "trials_per_target": ev.trials_per_target, "targets": ev.targets,
        "summary": summary, "extra": extra or {},
        "trials": [asdict(r) for r in ev.results],
    }
    paths = {"json": out / f"{json_stem}.json", "csv": out / f"{json_stem}.csv",
             "trajectories": out / f"trajectories_{stem}.npz"}
    text = json.dumps(json_safe(doc), indent=1)
    write_atomic(paths["json"], lambda f: f.write(text.encode()))
    names = list(asdict(ev.results[0]).keys()) if ev.results else []
    write_csv_atomic(paths["csv"], names, (asdict(r) for r in ev.results))
    save_trajectories(paths["trajectories"], ev.trajectories)
    return paths
