"""The paper's evaluation numbers (its Tables I-III), as data, and ours side by side.

    python -m pdsac_learner.evaluation.paper results/NAME     (scripts/reproduce.sh runs it)
writes results/NAME/results.md, results.csv (one row per world, method and update count, over
its seeds), results_by_seed.csv and the figures in results/NAME/figures. results.md also checks
the paper's ordering, PDSAC-P >= PDSAC > SAC-P >= SAC on success (the means over seeds), at
every update count where the runs were scored (their checkpoints, pdsac_learner.evaluation.sweep).

Each entry is (success rate %, mean episode reward, std of episode reward) over the paper's
100 trials (25 per fixed target) with the deterministic policy and the 200 / -20 / 0 reward.
Source: /work/shared/REFERENCE.md section 2 (checked against the paper's tables).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from statistics import fmean

from pdsac_learner.atomic import write_csv_atomic, write_text_atomic
from pdsac_learner.csv_log import read_rows
from pdsac_learner.evaluation.loop import TrialResult, summarize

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
# A results folder (scripts/reproduce.sh) holds runs/<world>/<method>/seed<N>/ (train.sh run
# dirs) and eval/<world>/<method>/seed<N>/eval_<world>.json (pdsac_learner.evaluate outputs).

SEED_FIELDS = ("world", "method", "paper_method", "seed", "trials", "success_rate",
               "reward_mean", "reward_std", "collision_rate", "timeout_rate",
               "mean_time_to_goal", "arrived", "updates", "checkpoint", "steps_per_update")
CSV_FIELDS = ("world", "method", "paper_method", "updates", "seeds", "trials", "success_rate",
              "success_by_seed", "reward_mean", "reward_std", "collision_rate", "timeout_rate",
              "mean_time_to_goal", "steps_per_update", "paper_success_rate", "paper_reward_mean",
              "paper_reward_std")


def _order(world: str, method: str) -> tuple:
    w = WORLDS.index(world) if world in WORLDS else len(WORLDS)
    m = METHODS.index(method) if method in METHODS else len(METHODS)
    return (w, world, m, method)


def sorted_worlds(names) -> list[str]:
    """The paper's worlds in its order, then the others (generated rooms: random) by name."""
    return sorted(names, key=lambda w: (WORLDS.index(w) if w in WORLDS else 9, w))


def sorted_methods(names) -> list[str]:
    return sorted(names, key=lambda m: (METHODS.index(m) if m in METHODS else 9, m))


def seed_of(folder: Path) -> int | None:
    """N of a seed<N> folder; None for anything else (e.g. seed0.incomplete-<time>)."""
    name = folder.name
    return int(name[4:]) if name.startswith("seed") and name[4:].isdigit() else None


def one_seed_layout(results_dir: str | Path) -> list[Path]:
    """Runs and evaluations of the one-seed layout that came before seed<N>/ folders."""
    root = Path(results_dir)
    found = [p.parent for p in root.glob("runs/*/*/checkpoints")] + [
        p.parent for p in root.glob("eval/*/*/eval_*.json")]
    return sorted(p for p in found if p.name in METHODS)  # not runs set aside


def steps_per_update(run_dir: Path) -> float | None:
    """The run's env steps per learner update (the data each update had): the last row of its
    metrics.csv; None without one."""
    rows = [r for r in read_rows(run_dir / "metrics.csv", ("updates", "env_steps"))
            if float(r["updates"]) > 0]
    return float(rows[-1]["env_steps"]) / float(rows[-1]["updates"]) if rows else None


def collect(results_dir: str | Path) -> list[dict]:
    """One row per eval/<world>/<method>/seed<N>/eval_*.json (one seed's evaluation)."""
    stale = one_seed_layout(results_dir)
    if stale:
        raise ValueError(f"{stale[0]} is in the one-seed layout; move its contents into "
                         f"{stale[0]}/seed0 (the seed it was trained with)")
    rows = []
    for path in sorted(Path(results_dir).glob("eval/*/*/seed*/eval_*.json")):
        seed = seed_of(path.parent)
        if seed is None:
            continue
        doc = json.loads(path.read_text())
        world, method = path.parents[2].name, path.parents[1].name
        s = doc["summary"]
        rows.append({
            "world": world, "method": method, "paper_method": paper_name(method), "seed": seed,
            **{k: s[k] for k in ("trials", "success_rate", "reward_mean", "reward_std",
                                 "collision_rate", "timeout_rate", "mean_time_to_goal")},
            "arrived": s.get("arrived", round(s["success_rate"] * s["trials"] / 100)),
            "updates": doc.get("extra", {}).get("updates"),
            "checkpoint": doc.get("extra", {}).get("checkpoint", ""),
            "steps_per_update": steps_per_update(
                Path(results_dir) / "runs" / world / method / path.parent.name),
            "results": [TrialResult(**t) for t in doc["trials"]],  # for aggregate
        })
    rows.sort(key=lambda r: (*_order(r["world"], r["method"]), r["seed"]))
    return rows


def aggregate(rows: list[dict]) -> list[dict]:
    """One row per world, method and update count over its seeds: the evaluation's own summary
    (pdsac_learner.evaluate.summarize) of all their trials, each seed's success, and the
    paper's numbers beside."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["world"], r["method"], r["updates"]), []).append(r)
    out = []
    for (world, method, updates), group in groups.items():
        s = summarize([t for r in group for t in r["results"]])
        ttg = s["mean_time_to_goal"]
        paper = paper_row(world, method)
        data = [r["steps_per_update"] for r in group if r.get("steps_per_update") is not None]
        out.append({
            "world": world, "method": method, "paper_method": paper_name(method),
            "updates": updates, "seeds": [r["seed"] for r in group],
            **{k: s[k] for k in ("trials", "success_rate", "reward_mean", "reward_std",
                                 "collision_rate", "timeout_rate")},
            "success_by_seed": [r["success_rate"] for r in group],
            "mean_time_to_goal": None if ttg != ttg else ttg,  # NaN: none arrived
            "steps_per_update": fmean(data) if data else None,
            "paper_success_rate": paper.success_rate if paper else None,
            "paper_reward_mean": paper.reward_mean if paper else None,
            "paper_reward_std": paper.reward_std if paper else None,
        })
    out.sort(key=lambda r: (*_order(r["world"], r["method"]), r["updates"] or 0))
    return out


def _num(value, fmt: str = ".2f") -> str:
    return "-" if value is None or value != value else format(value, fmt)


def _success_cell(by_seed: list[float], whole: bool = False) -> str:
    """The mean over seeds (.2f, or _pct where whole), and with several seeds each seed's
    value: "62.50 (50, 75)"."""
    if not by_seed:
        return "-"
    mean = fmean(by_seed)
    cell = _pct(mean) if whole else f"{mean:.2f}"
    return cell if len(by_seed) == 1 else f"{cell} ({', '.join(_pct(v) for v in by_seed)})"


def markdown_table(rows: list[dict]) -> str:
    """Ours (aggregate rows) and the paper's: success rate and mean +- std of the reward."""
    lines = ["| world | method | updates | seeds | success % (ours) | success % (paper) | "
             "reward (ours) | reward (paper) | collision % | timeout % | time to goal s | "
             "env steps / update |",
             "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        paper_reward = ("-" if r["paper_reward_mean"] is None else
                        f"{r['paper_reward_mean']:.2f} +- {r['paper_reward_std']:.2f}")
        lines.append(
            f"| {r['world']} | {r['paper_method']} | {_num(r['updates'], 'd')} | "
            f"{', '.join(str(s) for s in r['seeds'])} | {_success_cell(r['success_by_seed'])} | "
            f"{_num(r['paper_success_rate'])} | "
            f"{r['reward_mean']:.2f} +- {_num(r['reward_std'])} | {paper_reward} | "
            f"{_num(r['collision_rate'])} | {_num(r['timeout_rate'])} | "
            f"{_num(r['mean_time_to_goal'], '.1f')} | "
            f"{_num(r.get('steps_per_update'))} |")
    return "\n".join(lines) + "\n"


# --- the paper's ordering at equal updates --------------------------------------------------
# Its claim: PDSAC-P >= PDSAC > SAC-P >= SAC (success rate). Each pair is (better, worse, strict).
ORDERING = (("pdsac-p", "pdsac", False), ("pdsac", "sac-p", True), ("sac-p", "sac", False))


def _pct(value: float) -> str:
    """A success % in the ordering table: one decimal where a mean over seeds needs it
    (62.5), none where it is whole (50); .0f would round 62.5 to 62 and 37.5 to 38."""
    return f"{value:.1f}".removesuffix(".0")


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
                          f"({_pct(a)} vs {_pct(b)})")
    if not compared:
        return "-"
    return "; ".join(failed) if failed else "holds"


def collect_by_updates(results_dir: str | Path, rows: list[dict]) -> dict[tuple, dict]:
    """{(world, updates): {method: {seed: success %}}} from every run's per-checkpoint
    evaluation (runs/<world>/<method>/seed<N>/eval/checkpoints_<world>.csv,
    pdsac_learner.evaluation.sweep) and from the final per-seed rows of collect (which win where both
    exist, as they may use the ROS back end)."""
    table: dict[tuple, dict] = {}
    root = Path(results_dir)
    for path in sorted(root.glob("runs/*/*/seed*/eval/checkpoints_*.csv")):
        seed = seed_of(path.parents[1])
        world, method = path.parents[3].name, path.parents[2].name
        if seed is None or path.stem != f"checkpoints_{world}":
            continue  # a run set aside, or scored on another world file
        with path.open(newline="") as f:
            for r in csv.DictReader(f):
                table.setdefault((world, int(r["updates"])), {}).setdefault(method, {})[
                    seed] = float(r["success_rate"])
    for r in rows:
        if r["updates"] is not None:
            table.setdefault((r["world"], int(r["updates"])), {}).setdefault(r["method"], {})[
                r["seed"]] = r["success_rate"]
    for cell in table.values():
        for method, by_seed in cell.items():
            cell[method] = dict(sorted(by_seed.items()))
    return dict(sorted(table.items(), key=lambda kv: (_order(kv[0][0], "")[:2], kv[0][1])))


def ordering_table(by_updates: dict[tuple, dict]) -> str:
    """Success % of every method at each update count (the mean over its seeds, and each
    seed's value where there are several) and whether the paper's order holds on the means."""
    lines = ["| world | updates | " + " | ".join(PAPER_NAMES[m] for m in METHODS) +
             " | PDSAC-P >= PDSAC > SAC-P >= SAC |",
             "|---|---:|" + "---:|" * len(METHODS) + "---|"]
    for (world, updates), success in by_updates.items():
        cells = " | ".join(_success_cell(list(success.get(m, {}).values()), whole=True)
                           for m in METHODS)
        means = {m: fmean(v.values()) for m, v in success.items() if v}
        lines.append(f"| {world} | {updates} | {cells} | {ordering_verdict(means)} |")
    return "\n".join(lines) + "\n"


def _flat(rows: list[dict]) -> list[dict]:
    """rows with their lists joined by ';' (one CSV cell each)."""
    return [{k: ";".join(map(str, v)) if isinstance(v, list) else v for k, v in r.items()}
            for r in rows]


def write_report(results_dir: str | Path, rows: list[dict], table: list[dict],
                 by_updates: dict[tuple, dict], command: str = "") -> list[Path]:
    """results.md (the table over seeds (aggregate of rows), the ordering by updates
    (collect_by_updates), how it was made), results.csv (table) and results_by_seed.csv
    (collect's rows)."""
    out = Path(results_dir)
    md = ["# Results next to the paper's", ""]
    if command:
        md += [f"Made by `{command}`.", ""]
    md += ["The paper's protocol: the world's four fixed targets, 25 trials each, deterministic "
           "policy, reward 200 / -20 / 0 (shaping off); std is the sample std (ddof 1). "
           "With several seeds: success, collision and timeout % are the mean over the seeds "
           "(each seed's success in brackets), the reward is over all their trials. "
           "Env steps / update: the transitions the learner had per update in training "
           "(runs/.../metrics.csv; the mean over seeds). "
           "Paper: its Tables I-III (pdsac_learner/evaluation/paper.py).", "",
           markdown_table(table)]
    if by_updates:
        md += ["## The paper's ordering at equal updates", "",
               "Success % on the same protocol at every update count with a checkpoint "
               "(runs/<world>/<method>/seed<N>/eval/checkpoints_<world>.csv, "
               "pdsac_learner.evaluation.sweep) or a row above; the verdict compares the means over "
               "seeds.", "", ordering_table(by_updates)]
    paths = [out / "results.md", out / "results.csv", out / "results_by_seed.csv"]
    write_text_atomic(paths[0], "\n".join(md))
    write_csv_atomic(paths[1], CSV_FIELDS, _flat(table), ignore_extra=True)
    write_csv_atomic(paths[2], SEED_FIELDS, _flat(rows), ignore_extra=True)
    return paths


def _seed_dirs(root: Path, pattern: str) -> list[Path]:
    """Files matching <world>/<method>/seed<N>/<name> under root, by method then seed."""
    found = [p for p in root.glob(pattern) if seed_of(p.parent) is not None]
    return sorted(found, key=lambda p: (_order("", p.parents[1].name), seed_of(p.parent)))


def write_figures(results_dir: str | Path) -> list[Path]:
    """Per world: training curves (Fig. 3) of every method (the mean over its seeds, with a
    band), trajectories (Fig. 4) of every method's evaluation (its first seed), in
    results_dir/figures."""
    from pdsac_learner.evaluation.figures import (
        plot_training_curves,
        plot_trajectories,
        read_eval_curve,
    )
    from pdsac_learner.evaluation.results import load_trajectories

    root = Path(results_dir)
    worlds = sorted({p.name for p in root.glob("runs/*")} | {p.name for p in root.glob("eval/*")},
                    key=lambda w: _order(w, "")[:2])
    paths: list[Path] = []
    for world in worlds:
        curves: dict[str, list] = {}
        for p in _seed_dirs(root, f"runs/{world}/*/seed*/episodes.csv"):
            curves.setdefault(paper_name(p.parents[1].name), []).append(read_eval_curve(p))
        if curves:
            paths += plot_training_curves(curves, root / "figures" / f"curves_{world}",
                                          title=f"{world}: evaluation agent")
        panels, world_arg = {}, world
        for p in _seed_dirs(root, f"eval/{world}/*/seed*/trajectories_*.npz"):
            name = paper_name(p.parents[1].name)
            if name in panels:
                continue  # the first seed's trajectories only
            panels[name] = load_trajectories(p)
            doc = json.loads(next(p.parent.glob("eval_*.json")).read_text())
            world_arg = doc.get("extra", {}).get("world_arg") or world
        if panels:
            paths += plot_trajectories(panels, world_arg,
                                       root / "figures" / f"trajectories_{world}")
    return paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="paper", description="results.md / results.csv (ours next to the "
        "paper's) and the figures of a scripts/reproduce.sh results folder")
    parser.add_argument("results", help="results folder (runs/<world>/<method>/seed<N>, "
                        "eval/...)")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--command", default="", help="the command line to cite in results.md")
    args = parser.parse_args(argv)
    root = Path(args.results)
    if not root.is_dir():
        print(f"paper: results folder {root} does not exist", file=sys.stderr)
        return 2
    try:
        rows = collect(root)
        table = aggregate(rows)
        by_updates = collect_by_updates(root, rows)
        paths = write_report(root, rows, table, by_updates, args.command)
        if not args.no_figures:
            paths += write_figures(root)
    except (OSError, ValueError, KeyError) as err:
        print(f"paper: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    print(markdown_table(table), end="")
    if by_updates:
        print(ordering_table(by_updates), end="")
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
