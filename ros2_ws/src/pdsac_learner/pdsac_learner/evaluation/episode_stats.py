"""Outcome rates of a training run's episodes (RUN/episodes.csv, one row per EpisodeStats).

    python -m pdsac_learner.evaluation.episode_stats runs/NAME [--last 400] [--corner 2.6]

Prints, for the explorers and for the evaluator (actor 0), the share of arrivals, collisions,
timeouts and aborted episodes over their last --last episodes (the evaluator: a tenth of it).
With --corner D it also splits the explorers' episodes of the second half of the run by goal:
in a corner of the room (|x| > D and |y| > D, env 2's pillar pockets for D = 2.6) or not.
Plain csv + numpy: the file is small and the table is four numbers per line.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from pdsac_learner.csv_log import read_rows

OUTCOMES = {1: "arrived", 2: "collision", 3: "timeout", 4: "aborted"}  # EpisodeStats.OUTCOME_*


class StatsError(Exception):
    pass


def load_episodes(run_dir: str | Path) -> dict[str, np.ndarray]:
    """Columns role, outcome, goal_x, goal_y of RUN/episodes.csv, in file order."""
    path = Path(run_dir) / "episodes.csv"
    try:
        rows = read_rows(path, missing_ok=False)  # a live run's last row may be half written
    except OSError as err:
        raise StatsError(f"cannot read {path}: {err.strerror}") from None
    try:
        return {
            "role": np.array([r["role"] for r in rows], dtype=object),
            "outcome": np.array([int(r["outcome"]) for r in rows], dtype=np.int64),
            "goal_x": np.array([float(r["goal_x"]) for r in rows]),
            "goal_y": np.array([float(r["goal_y"]) for r in rows]),
        }
    except (KeyError, TypeError, ValueError) as err:
        raise StatsError(f"{path} is not an episodes.csv of a run ({err})") from None


def rates(outcomes: np.ndarray) -> dict[str, float]:
    """{'episodes': n, 'arrived': %, 'collision': %, 'timeout': %, 'aborted': %}."""
    n = len(outcomes)
    out = {"episodes": n}
    for code, name in OUTCOMES.items():
        out[name] = 100.0 * float(np.mean(outcomes == code)) if n else float("nan")
    return out


def summarize(episodes: dict[str, np.ndarray], last: int = 400,
              corner: float | None = None) -> dict[str, dict[str, float]]:
    explore = episodes["role"] == "explore"
    table = {
        "explorers": rates(episodes["outcome"][explore][-last:]),
        "evaluator": rates(episodes["outcome"][~explore][-max(1, last // 10):]),
    }
    if corner is not None:
        outcome = episodes["outcome"][explore]
        gx, gy = episodes["goal_x"][explore], episodes["goal_y"][explore]
        half = slice(len(outcome) // 2, None)
        inside = (np.abs(gx) > corner) & (np.abs(gy) > corner)
        table[f"explorers, 2nd half, goal in a corner (> {corner} m)"] = rates(
            outcome[half][inside[half]])
        table["explorers, 2nd half, other goals"] = rates(outcome[half][~inside[half]])
    return table


def format_table(table: dict[str, dict[str, float]]) -> str:
    lines = [f"{'episodes of':<52} {'n':>6} {'arrived %':>10} {'collision %':>12} "
             f"{'timeout %':>10} {'aborted %':>10}"]
    for name, r in table.items():
        lines.append(f"{name:<52} {r['episodes']:>6} {r['arrived']:>10.1f} "
                     f"{r['collision']:>12.1f} {r['timeout']:>10.1f} {r['aborted']:>10.1f}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="episode_stats", description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", help="train.sh run directory")
    parser.add_argument("--last", type=int, default=400, help="explorer episodes to count")
    parser.add_argument("--corner", type=float, default=None,
                        help="m: split goals with |x| and |y| above this")
    args = parser.parse_args(argv)
    try:
        if args.last < 1:
            raise StatsError(f"--last must be >= 1, got {args.last}")
        print(format_table(summarize(load_episodes(args.run_dir), args.last, args.corner)))
    except StatsError as err:
        print(f"episode_stats: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
