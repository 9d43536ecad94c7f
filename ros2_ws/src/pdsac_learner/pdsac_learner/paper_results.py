"""The paper's evaluation numbers (its Tables I-III), as data, and ours side by side.

    python -m pdsac_learner.paper_results results/NAME     (scripts/reproduce.sh runs it)
writes results/NAME/results.md and results.csv and the figures in results/NAME/figures.
results.md also checks the paper's ordering, PDSAC-P >= PDSAC > SAC-P >= SAC on success, at
every update count where the runs were scored (their checkpoints, pdsac_learner.eval_run).

Each entry is (success rate %, mean episode reward, std of episode reward) over the paper's
100 trials (25 per fixed target) with the deterministic policy and the 200 / -20 / 0 reward.
Source: /work/shared/REFERENCE.md section 2 (checked against the paper's tables).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from dataclasses import dataclass
from pathlib import Path

from pdsac_learner.atomic import write_text_atomic

# User-facing method names (the ones scripts and configs take) and the paper's spelling.
METHODS = ("sac", "sac-p", "pdsac", "pdsac-p")
PAPER_NAMES = {"sac": "SAC", "sac-p": "SAC-P", "pdsac": "PDSAC", "pdsac-p": "PDSAC-P"}
WORLDS = ("env1", "env2", "env3")


@dataclass(frozen=True)
class PaperRow:
    success_rate: float  # percent
    reward_mean: float
    reward_std: float


PAPER_RESULTS: dict[str, dict[str, PaperRow]] = {
    "env1": {
        "sac": PaperRow(50.00, 88.88, 110.55),
        "sac-p": PaperRow(50.00, 88.88, 110.55),
        "pdsac": PaperRow(100.00, 200.00, 0.00),
        "pdsac-p": PaperRow(100.00, 200.00, 0.00),
    },
    "env2": {
        "sac": PaperRow(0.00, -10.10, 10.05),
        "sac-p": PaperRow(25.25, 35.75, 95.97),
        "pdsac": PaperRow(81.81, 160.00, 85.28),
        "pdsac-p": PaperRow(100.00, 200.00, 0.00),
    },
    "env3": {
        "sac": PaperRow(0.00, -14.74, 8.84),
        "sac-p": PaperRow(0.00, -18.38, 5.47),
        "pdsac": PaperRow(50.50, 101.01, 100.50),
        "pdsac-p": PaperRow(61.61, 120.80, 101.01),
    },
}


def paper_name(method: str) -> str:
    """The paper's name of a method ("pdsac-p" -> "PDSAC-P"); unknown names pass through."""
    return PAPER_NAMES.get(method.lower(), method)


def paper_row(world: str, method: str) -> PaperRow | None:
    """The paper's numbers for a world and method, or None where the paper has none."""
    return PAPER_RESULTS.get(world, {}).get(method.lower())


# --- our results next to the paper's ------------------------------------------------------
# A results folder (scripts/reproduce.sh) holds runs/<world>/<method>/ (train.sh run dirs) and
# eval/<world>/<method>/eval_<world>.json (pdsac_learner.evaluate outputs).

CSV_FIELDS = ("world", "method", "paper_method", "trials", "success_rate", "reward_mean",
              "reward_std", "collision_rate", "timeout_rate", "mean_time_to_goal", "updates",
              "paper_success_rate", "paper_reward_mean", "paper_reward_std", "checkpoint")


def _order(world: str, method: str) -> tuple:
    w = WORLDS.index(world) if world in WORLDS else len(WORLDS)
    m = METHODS.index(method) if method in METHODS else len(METHODS)
    return (w, world, m, method)


def collect(results_dir: str | Path) -> list[dict]:
    """One row per eval/<world>/<method>/eval_*.json, with the paper's numbers beside."""
    rows = []
    for path in sorted(Path(results_dir).glob("eval/*/*/eval_*.json")):
        doc = json.loads(path.read_text())
        world, method = path.parent.parent.name, path.parent.name
        s = doc["summary"]
        paper = paper_row(world, method)
        rows.append({
            "world": world, "method": method, "paper_method": paper_name(method),
            **{k: s[k] for k in ("trials", "success_rate", "reward_mean", "reward_std",
                                 "collision_rate", "timeout_rate", "mean_time_to_goal")},
            "updates": doc.get("extra", {}).get("updates"),
            "paper_success_rate": paper.success_rate if paper else None,
            "paper_reward_mean": paper.reward_mean if paper else None,
            "paper_reward_std": paper.reward_std if paper else None,
            "checkpoint": doc.get("extra", {}).get("checkpoint", ""),
        })
    rows.sort(key=lambda r: _order(r["world"], r["method"]))
    return rows


def _num(value, fmt: str = ".2f") -> str:
    return "-" if value is None or value != value else format(value, fmt)


def markdown_table(rows: list[dict]) -> str:
    """Ours and the paper's: success rate and mean +- std of the episode reward per method."""
    lines = ["| world | method | updates | success % (ours) | success % (paper) | "
             "reward (ours) | reward (paper) | collision % | timeout % | time to goal s |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        paper_reward = ("-" if r["paper_reward_mean"] is None else
                        f"{r['paper_reward_mean']:.2f} +- {r['paper_reward_std']:.2f}")
        lines.append(
            f"| {r['world']} | {r['paper_method']} | {_num(r['updates'], 'd')} | "
            f"{_num(r['success_rate'])} | {_num(r['paper_success_rate'])} | "
            f"{r['reward_mean']:.2f} +- {r['reward_std']:.2f} | {paper_reward} | "
            f"{_num(r['collision_rate'])} | {_num(r['timeout_rate'])} | "
            f"{_num(r['mean_time_to_goal'], '.1f')} |")
    return "\n".join(lines) + "\n"


# --- the paper's ordering at equal updates --------------------------------------------------
# Its claim: PDSAC-P >= PDSAC > SAC-P >= SAC (success rate). Each pair is (better, worse, strict).
ORDERING = (("pdsac-p", "pdsac", False), ("pdsac", "sac-p", True), ("sac-p", "sac", False))


def ordering_verdict(success: dict[str, float]) -> str:
    """Whether the paper's ordering holds among the methods in success ({method: %}): "holds",
    or the relations that fail, with their numbers; "-" where no pair can be compared."""
    failed, compared = [], 0
    for better, worse, strict in ORDERING:
        if better not in success or worse not in success:
            continue
        compared += 1
        a, b = success[better], success[worse]
        if (a <= b) if strict else (a < b):
            sign = ">" if strict else ">="
            failed.append(f"{paper_name(better)} {sign} {paper_name(worse)} fails "
                          f"({a:.0f} vs {b:.0f})")
    if not compared:
        return "-"
    return "; ".join(failed) if failed else "holds"


def collect_by_updates(results_dir: str | Path, rows: list[dict]) -> dict[tuple, dict]:
    """{(world, updates): {method: success %}} from every run's per-checkpoint evaluation
    (runs/<world>/<method>/eval/checkpoints_<world>.csv, pdsac_learner.eval_run) and from the
    final rows (which win where both exist, as they may use the ROS back end)."""
    table: dict[tuple, dict] = {}
    root = Path(results_dir)
    for path in sorted(root.glob("runs/*/*/eval/checkpoints_*.csv")):
        world, method = path.parents[2].name, path.parents[1].name
        if path.stem != f"checkpoints_{world}":
            continue  # a run scored on another world file
        with path.open(newline="") as f:
            for r in csv.DictReader(f):
                table.setdefault((world, int(r["updates"])), {})[method] = float(
                    r["success_rate"])
    for r in rows:
        if r["updates"] is not None:
            table.setdefault((r["world"], int(r["updates"])), {})[r["method"]] = r[
                "success_rate"]
    return dict(sorted(table.items(), key=lambda kv: (_order(kv[0][0], "")[:2], kv[0][1])))


def ordering_table(by_updates: dict[tuple, dict]) -> str:
    """Success % of every method at each update count, and whether the paper's order holds."""
    lines = ["| world | updates | " + " | ".join(PAPER_NAMES[m] for m in METHODS) +
             " | PDSAC-P >= PDSAC > SAC-P >= SAC |",
             "|---|---:|" + "---:|" * len(METHODS) + "---|"]
    for (world, updates), success in by_updates.items():
        cells = " | ".join(_num(success.get(m), ".0f") for m in METHODS)
        lines.append(f"| {world} | {updates} | {cells} | {ordering_verdict(success)} |")
    return "\n".join(lines) + "\n"


def write_report(results_dir: str | Path, rows: list[dict], by_updates: dict[tuple, dict],
                 command: str = "") -> list[Path]:
    """results.md (table, ordering by updates (collect_by_updates), how it was made) and
    results.csv in results_dir."""
    out = Path(results_dir)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_FIELDS, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    md = ["# Results next to the paper's", ""]
    if command:
        md += [f"Made by `{command}`.", ""]
    md += ["The paper's protocol: the world's four fixed targets, 25 trials each, deterministic "
           "policy, reward 200 / -20 / 0 (shaping off); std is the sample std (ddof 1). "
           "Paper: its Tables I-III (pdsac_learner/paper_results.py).", "", markdown_table(rows)]
    if by_updates:
        md += ["## The paper's ordering at equal updates", "",
               "Success % on the same protocol at every update count with a checkpoint "
               "(runs/<world>/<method>/eval/checkpoints_<world>.csv, pdsac_learner.eval_run) "
               "or a row above.", "", ordering_table(by_updates)]
    paths = [out / "results.md", out / "results.csv"]
    write_text_atomic(paths[0], "\n".join(md))
    write_text_atomic(paths[1], buf.getvalue())
    return paths


def write_figures(results_dir: str | Path) -> list[Path]:
    """Per world: training curves (Fig. 3) of every method's run, trajectories (Fig. 4) of
    every method's evaluation, in results_dir/figures."""
    from pdsac_learner.evaluate import load_trajectories
    from pdsac_learner.plots import plot_training_curves, plot_trajectories, read_eval_curve

    root = Path(results_dir)
    worlds = sorted({p.name for p in root.glob("runs/*")} | {p.name for p in root.glob("eval/*")},
                    key=lambda w: _order(w, "")[:2])
    paths: list[Path] = []
    for world in worlds:
        runs = sorted(root.glob(f"runs/{world}/*/episodes.csv"),
                      key=lambda p: _order(world, p.parent.name))
        if runs:
            curves = {paper_name(p.parent.name): read_eval_curve(p) for p in runs}
            paths += plot_training_curves(curves, root / "figures" / f"curves_{world}",
                                          title=f"{world}: evaluation agent")
        evals = sorted(root.glob(f"eval/{world}/*/trajectories_*.npz"),
                       key=lambda p: _order(world, p.parent.name))
        if evals:
            panels = {paper_name(p.parent.name): load_trajectories(p) for p in evals}
            doc = json.loads(next(evals[0].parent.glob("eval_*.json")).read_text())
            paths += plot_trajectories(panels, doc.get("extra", {}).get("world_arg") or world,
                                       root / "figures" / f"trajectories_{world}")
    return paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="paper_results", description="results.md / results.csv (ours next to the "
        "paper's) and the figures of a scripts/reproduce.sh results folder")
    parser.add_argument("results", help="results folder (runs/<world>/<method>, eval/...)")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--command", default="", help="the command line to cite in results.md")
    args = parser.parse_args(argv)
    root = Path(args.results)
    if not root.is_dir():
        print(f"paper_results: results folder {root} does not exist", file=sys.stderr)
        return 2
    try:
        rows = collect(root)
        by_updates = collect_by_updates(root, rows)
        paths = write_report(root, rows, by_updates, args.command)
        if not args.no_figures:
            paths += write_figures(root)
    except (OSError, ValueError, KeyError) as err:
        print(f"paper_results: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    print(markdown_table(rows), end="")
    if by_updates:
        print(ordering_table(by_updates), end="")
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
