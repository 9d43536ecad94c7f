"""The paper's figures with matplotlib (Agg): training curves (Fig. 3) and trajectories (Fig. 4).

    python -m pdsac_learner.evaluation.figures curves --out results/env1/curves [--title T] \
        SAC=runs/sac-env1 PDSAC-P=runs/pdsac-p-env1 ...
    python -m pdsac_learner.evaluation.figures trajectories --world env2 --out results/env2/trajectories \
        PDSAC-P=results/env2/pdsac-p/eval/trajectories_env2.npz ...

- Training curves: moving average (window 100, trailing; shorter at the start) of the evaluation
  agent's episode reward (episodes.csv rows with role "evaluate") against thousands of learner
  updates, one line per run / method, the paper's method names; several runs (seeds) of a
  method: their mean, with a min-max band (mean_curve).
- Trajectories: 3-D paths in blue, start in green, goals in red, obstacles in black (wire
  frames of the world file's walls, boxes and cylinders), one panel per method.
Each figure is written as PNG and PDF (atomically: temp file + os.replace).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after selecting the Agg back end)
import numpy as np  # noqa: E402

from pdsac_learner.atomic import write_atomic
from pdsac_learner.csv_log import read_rows

# Line colours per paper method name, so every figure uses the same one for a method.
METHOD_COLORS = {"SAC": "tab:orange", "SAC-P": "tab:green", "PDSAC": "tab:purple",
                 "PDSAC-P": "tab:blue"}


ABORTED = ("4", "aborted")


class PlotError(ValueError):
    """Unreadable input for a figure (one-line message)."""


def moving_average(values: Sequence[float], window: int = 100) -> np.ndarray:
    """Trailing mean over the last `window` values (over all so far for the first ones)."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        return x
    sums = np.cumsum(np.concatenate([[0.0], x]))
    idx = np.arange(1, x.size + 1)
    lo = np.maximum(idx - window, 0)
    return (sums[idx] - sums[lo]) / (idx - lo)


def read_eval_curve(run_dir: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(learner updates, episode return) of the evaluator's episodes in run_dir/episodes.csv."""
    path = Path(run_dir)
    if path.is_dir():
        path = path / "episodes.csv"
    try:
        rows = read_rows(path, missing_ok=False)  # a live run's last row may be half written
    except OSError as err:
        raise PlotError(f"cannot read {path}: {err.strerror}") from None
    if rows and not {"role", "learner_updates", "episode_return"} <= set(rows[0]):
        raise PlotError(f"{path} lacks the columns role, learner_updates, episode_return")
    try:
        # outcome 4 is EpisodeStats.OUTCOME_ABORTED: an episode cut short is no evaluation
        rows = [r for r in rows if r["role"] == "evaluate" and r.get("outcome") not in ABORTED]
        updates = np.array([float(r["learner_updates"]) for r in rows])
        returns = np.array([float(r["episode_return"]) for r in rows])
    except (TypeError, ValueError) as err:
        raise PlotError(f"{path} has a malformed row ({err})") from None
    order = np.argsort(updates, kind="stable")
    return updates[order], returns[order]


def save_figure(fig, out_base: str | Path) -> list[Path]:
    """Writes out_base.png and out_base.pdf atomically; returns both paths."""
    out_base = Path(out_base)
    out_base.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in ("png", "pdf"):
        path = out_base.with_name(out_base.name + "." + ext)
        write_atomic(path, lambda f, ext=ext: fig.savefig(f, format=ext, dpi=150,
                                                          bbox_inches="tight"))
        paths.append(path)
    plt.close(fig)
    return paths


def mean_curve(curves: Sequence[tuple[Sequence[float], Sequence[float]]], window: int = 100,
               points: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(updates, mean, min, max) over several runs (seeds) of one method: each run's moving
    average interpolated onto a common grid that all runs cover (first to last shared update)."""
    runs = [(np.asarray(u, float), moving_average(r, window)) for u, r in curves if len(u)]
    if not runs:
        empty = np.zeros(0)
        return empty, empty, empty, empty
    lo, hi = max(u[0] for u, _ in runs), min(u[-1] for u, _ in runs)
    grid = np.linspace(lo, hi, points) if hi > lo else np.array([hi])
    ys = np.stack([np.interp(grid, u, avg) for u, avg in runs])
    return grid, ys.mean(axis=0), ys.min(axis=0), ys.max(axis=0)


def plot_training_curves(curves: Mapping[str, tuple | Sequence[tuple]], out_base: str | Path,
                         title: str = "", window: int = 100) -> list[Path]:
    """One line per label: moving average of the return against thousands of updates. A label
    may map to a list of (updates, returns) runs (seeds): their mean, with a min-max band."""
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    for label, value in curves.items():
        color = METHOD_COLORS.get(label)
        if isinstance(value, tuple):  # one run
            updates, returns = np.asarray(value[0], float), np.asarray(value[1], float)
            if updates.size:
                ax.plot(updates / 1000.0, moving_average(returns, window), label=label,
                        color=color, linewidth=1.5)
            continue
        grid, mean, low, high = mean_curve(value, window)
        if grid.size == 0:
            continue
        n = sum(1 for u, _ in value if len(u))
        ax.plot(grid / 1000.0, mean, label=f"{label} ({n} seeds)" if n > 1 else label,
                color=color, linewidth=1.5)
        if n > 1:
            ax.fill_between(grid / 1000.0, low, high, color=ax.lines[-1].get_color(), alpha=0.2,
                            linewidth=0)
    ax.set_xlabel("learner update steps (thousands)")
    ax.set_ylabel(f"episode reward (moving average, {window})")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if ax.lines:
        ax.legend(loc="upper left")  # the curves rise to the right; bands fill the lower right
    return save_figure(fig, out_base)


# --- trajectories ---------------------------------------------------------------------------


def _box_edges(box) -> list[np.ndarray]:
    from hydrone_sim.world import rotation_from_quaternion

    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = (signs * box.size / 2) @ rotation_from_quaternion(box.quaternion).T + box.center
    edges = []
    for i in range(8):
        for j in range(i + 1, 8):
            if np.sum(signs[i] != signs[j]) == 1:  # corners that differ along one axis
                edges.append(corners[[i, j]])
    return edges


def _cylinder_edges(cyl, sides: int = 24) -> list[np.ndarray]:
    from hydrone_sim.world import rotation_from_quaternion

    rot = rotation_from_quaternion(cyl.quaternion)
    angle = np.linspace(0.0, 2 * math.pi, sides + 1)
    ring = np.stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)], 1) * cyl.radius
    edges = []
    for h in (-cyl.length / 2, cyl.length / 2):
        edges.append((ring + [0.0, 0.0, h]) @ rot.T + cyl.center)
    for k in range(0, sides, sides // 6):
        line = np.array([ring[k] + [0, 0, -cyl.length / 2], ring[k] + [0, 0, cyl.length / 2]])
        edges.append(line @ rot.T + cyl.center)
    return edges


def obstacle_lines(world) -> list[np.ndarray]:
    """Polylines (each float[k, 3]) of every obstacle's wire frame."""
    from hydrone_sim.world import Box

    lines: list[np.ndarray] = []
    for obstacle in world.obstacles:
        lines += _box_edges(obstacle) if isinstance(obstacle, Box) else _cylinder_edges(obstacle)
    return lines


def plot_trajectories(panels: Mapping[str, Sequence], world, out_base: str | Path,
                      title: str = "") -> list[Path]:
    """One 3-D panel per label: every trajectory's path (blue), start (green), goal (red)."""
    from hydrone_sim.world import load_world

    if isinstance(world, str | Path):
        world = load_world(world)
    lines = obstacle_lines(world)
    n = max(len(panels), 1)
    fig = plt.figure(figsize=(4.2 * n, 4.4))
    for k, (label, trajectories) in enumerate(panels.items()):
        ax = fig.add_subplot(1, n, k + 1, projection="3d")
        for line in lines:
            ax.plot(line[:, 0], line[:, 1], line[:, 2], color="black", linewidth=0.6, alpha=0.6)
        for traj in trajectories:
            p = np.asarray(traj.positions)
            ax.plot(p[:, 0], p[:, 1], p[:, 2], color="tab:blue", linewidth=0.8, alpha=0.7)
        if trajectories:
            starts = np.array([t.positions[0] for t in trajectories])
            goals = np.unique(np.round([t.goal for t in trajectories], 6), axis=0)
            ax.scatter(*starts.T, color="green", s=25, depthshade=False, label="start")
            ax.scatter(*goals.T, color="red", s=30, depthshade=False, label="goal")
        ax.set_title(label)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.set_xlim(-5, 5)
        ax.set_ylim(-5, 5)
        ax.set_zlim(0, 5)
    if title:
        fig.suptitle(title)
    return save_figure(fig, out_base)


# --- command line ---------------------------------------------------------------------------


def _pairs(items: Sequence[str]) -> list[tuple[str, str]]:
    pairs = []
    for item in items:
        label, sep, path = item.partition("=")
        if not sep or not label or not path:
            raise PlotError(f"expected LABEL=PATH, got {item!r}")
        pairs.append((label, path))
    return pairs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="figures", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="figure", required=True)
    curves = sub.add_parser("curves", help="training curves (Fig. 3) from run directories")
    curves.add_argument("runs", nargs="+", help="LABEL=RUN_DIR (or LABEL=episodes.csv)")
    curves.add_argument("--out", required=True, help="output path without extension")
    curves.add_argument("--title", default="")
    curves.add_argument("--window", type=int, default=100)
    trajs = sub.add_parser("trajectories", help="trajectories (Fig. 4) from evaluation npz")
    trajs.add_argument("evals", nargs="+", help="LABEL=trajectories_<world>.npz")
    trajs.add_argument("--world", required=True, help="world name or file (for the obstacles)")
    trajs.add_argument("--out", required=True, help="output path without extension")
    trajs.add_argument("--title", default="")
    args = parser.parse_args(argv)
    try:
        if args.figure == "curves":
            data = {label: read_eval_curve(path) for label, path in _pairs(args.runs)}
            paths = plot_training_curves(data, args.out, args.title, args.window)
        else:
            from hydrone_sim.world import WorldError

            from pdsac_learner.evaluation.results import load_trajectories

            panels = {}
            for label, path in _pairs(args.evals):
                try:
                    panels[label] = load_trajectories(path)
                except (OSError, KeyError, ValueError) as err:
                    raise PlotError(f"cannot read trajectories {path}: {err}") from None
            try:
                paths = plot_trajectories(panels, args.world, args.out, args.title)
            except WorldError as err:
                raise PlotError(str(err)) from None
    except PlotError as err:
        print(f"figures: {err}", file=sys.stderr)
        return 2
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
