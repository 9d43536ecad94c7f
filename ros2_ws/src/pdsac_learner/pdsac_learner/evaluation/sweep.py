"""Evaluates every checkpoint of a training run on the paper's protocol (and, with --protocols,
the navigation protocol and its lidar-noise variant): success against updates and training time
(how long a run took to reach a success rate).

    python -m pdsac_learner.evaluation.sweep runs/NAME --world env2 [--checkpoints DIR]
                                     [--trials-per-target 25] [--seed 0] [--no-plot]
                                     [--protocols paper,navigation,navigation-noise]
                                     [--sim-param KEY:=VALUE ...]

The learner keeps only its newest `keep_checkpoints` files: train with e.g.
`--param checkpoint_every:=10000 --param keep_checkpoints:=50` to keep them all. Each
checkpoint goes through pdsac_learner.evaluate (in-process back end, deterministic policy,
shaping off), with the run's drone, sensors, limits and observation (RUN/sim_params.yaml;
--sim-param goes over them). The training time of a checkpoint is read from the run's metrics.csv: the wall
time of the first row at or past its update count, minus the learner's start (the mtime of
config.json, which the learner writes first). Writes RUN/eval/checkpoints_<world>.csv (the
paper's protocol) and RUN/eval/checkpoints_<variant>_<world>.csv (the others, e.g.
checkpoints_navigation_<world>.csv), atomically, and, unless --no-plot, a figure of success %
against thousands of updates per protocol (PNG + PDF). Protocols: see
pdsac_learner.evaluation.protocols (paper, navigation, paper-noise, navigation-noise).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from pdsac_learner.csv_log import read_rows
from pdsac_learner.evaluation.loop import (
    Evaluation,
    evaluate,
    make_task,
    parse_sim_params,
    training_settings,
)
from pdsac_learner.evaluation.navigation import world_key
from pdsac_learner.evaluation.paper import paper_name
from pdsac_learner.evaluation.policies import CheckpointPolicy
from pdsac_learner.evaluation.protocols import (
    SWEEP_VARIANTS,
    ProtocolError,
    protocol_spec,
    split_variant,
)
from pdsac_learner.evaluation.trials import EvaluationError

COLUMNS = ("checkpoint", "updates", "train_minutes", "success_rate", "reward_mean",
           "reward_std", "collision_rate", "timeout_rate", "mean_time_to_goal")


def _metrics_times(run_dir: Path) -> list[tuple[int, float]]:
    """(updates, wall time) of every whole metrics.csv row; [] when the file is missing."""
    return [(int(float(r["updates"])), float(r["wall_time"]))
            for r in read_rows(run_dir / "metrics.csv", ("updates", "wall_time"))]


def train_minutes(updates: int, times: list[tuple[int, float]], start: float) -> float:
    """Minutes from the learner's start to the first metrics row with >= updates (NaN if the
    metrics end before it)."""
    for done, wall in times:
        if done >= updates:
            return (wall - start) / 60.0
    return math.nan


def evaluate_variant(policy, world: str, variant: str = "paper", trials_per_target: int = 25,
                     seed: int = 0, sim_params: dict | None = None) -> Evaluation:
    """One policy on one protocol variant (paper, navigation, <protocol>-noise), in-process;
    sim_params: the simulator settings the policy was trained with (e.g. its sensors), under
    the variant's own (the noise of -noise)."""
    protocol, robust = split_variant(variant)
    try:
        spec = protocol_spec(protocol, world_key(make_task(world, sim_params).world), robust,
                             sim_params=sim_params, trials_per_target=trials_per_target)
    except ProtocolError as err:
        raise EvaluationError(" ".join(str(err).split())) from None
    return evaluate(policy, world, trials_per_target=spec.trials_per_target, seed=seed,
                    targets=spec.targets, sim_params=spec.sim_params, starts=spec.starts)


def table_name(variant: str, world_name: str) -> str:
    """checkpoints_<world>.csv (the paper's protocol), else checkpoints_<variant>_<world>.csv."""
    return (f"checkpoints_{world_name}.csv" if variant == "paper"
            else f"checkpoints_{variant}_{world_name}.csv")


def evaluate_run(run_dir: Path, world: str, checkpoints: Path | None = None,
                 trials_per_target: int = 25, seed: int = 0,
                 echo=None, variants: tuple[str, ...] = ("paper",),
                 sim_params: dict | None = None) -> tuple[dict[str, list[dict]], str]:
    """({variant: one row of COLUMNS per checkpoint in update order}, the run's method);
    echo(variant, row) is called as each row is done; sim_params as in evaluate_variant."""
    for variant in variants:
        try:
            split_variant(variant)
        except ProtocolError as err:
            raise EvaluationError(str(err)) from None
    if not run_dir.is_dir():
        raise EvaluationError(f"run directory {run_dir} does not exist")
    folder = checkpoints or run_dir / "checkpoints"
    files = sorted(folder.glob("ckpt_*.pt"))
    if not files:
        raise EvaluationError(f"no checkpoints (ckpt_*.pt) in {folder}")
    task = make_task(world, sim_params)  # checks the world (and settings) before any work
    config = run_dir / "config.json"
    start = config.stat().st_mtime if config.is_file() else math.nan
    times = _metrics_times(run_dir)
    rows: dict[str, list[dict]] = {v: [] for v in variants}
    method = ""
    for path in files:
        policy = CheckpointPolicy(path, task.obs_dim, task.act_dim)
        method = policy.config.get("method", method)
        for variant in variants:
            summary = evaluate_variant(policy, world, variant, trials_per_target, seed,
                                       sim_params).summary
            row = {"checkpoint": path.name, "updates": policy.updates,
                   "train_minutes": train_minutes(policy.updates, times, start)}
            row.update({k: summary[k] for k in COLUMNS[3:]})
            rows[variant].append(row)
            if echo:
                echo(variant, row)
    return {v: sorted(r, key=lambda r: r["updates"]) for v, r in rows.items()}, method


HEADER = (f"{'updates':>8} {'minutes':>8} {'success %':>9} {'reward (mean +- std)':>20} "
          f"{'collision %':>11} {'timeout %':>9}")


def format_row(row: dict) -> str:
    minutes = f"{row['train_minutes']:.1f}" if math.isfinite(row["train_minutes"]) else "-"
    reward = f"{row['reward_mean']:.2f} +- {row['reward_std']:.2f}"
    return (f"{row['updates']:>8} {minutes:>8} {row['success_rate']:>9.2f} {reward:>20} "
            f"{row['collision_rate']:>11.2f} {row['timeout_rate']:>9.2f}")


def write_rows(rows: list[dict], path: Path) -> Path:
    from pdsac_learner.atomic import write_csv_atomic

    return write_csv_atomic(path, COLUMNS, rows)


def plot_rows(rows: list[dict], label: str, world: str, out_base: Path,
              variant: str = "paper") -> list[Path]:
    from pdsac_learner.evaluation.figures import plt, save_figure

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([r["updates"] / 1000 for r in rows], [r["success_rate"] for r in rows], "o-",
            label=label)
    what = "the paper's protocol" if variant == "paper" else f"protocol {variant}"
    ax.set(xlabel="learner updates (thousands)", ylabel="success % (100 trials)",
           ylim=(-3, 103), title=f"{world}: {what} on each checkpoint")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    return save_figure(fig, out_base)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="eval_run", description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path, help="train.sh run directory")
    parser.add_argument("--world", required=True, help="world name or world file")
    parser.add_argument("--checkpoints", type=Path, help="folder of ckpt_*.pt (default "
                        "RUN/checkpoints)")
    parser.add_argument("--trials-per-target", type=int, default=25)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--protocols", default="paper", help="comma-separated protocols: "
                        f"paper, navigation, paper-noise, navigation-noise (all of the sweep: "
                        f"{','.join(SWEEP_VARIANTS)}; default paper)")
    parser.add_argument("--sim-param", action="append", default=[], metavar="KEY:=VALUE",
                        help="simulator setting (repeatable) over the run's own "
                        "(RUN/sim_params.yaml: its drone, sensors, limits and observation)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    variants = tuple(v for v in args.protocols.split(",") if v)
    try:
        # The run's settings (RUN/sim_params.yaml, {} without one), --sim-param over them.
        sim_params = {**training_settings(args.run_dir / "sim_params.yaml"),
                      **parse_sim_params(args.sim_param)}
        several = variants != ("paper",)  # one protocol: the table as it always was
        print(f"{'protocol':<17} {HEADER}" if several else HEADER)
        rows, method = evaluate_run(
            args.run_dir, args.world, args.checkpoints, args.trials_per_target, args.seed,
            echo=lambda v, row: print(f"{v:<17} {format_row(row)}" if several
                                      else format_row(row), flush=True),
            variants=variants, sim_params=sim_params)
        world = make_task(args.world, sim_params).world.name
        out = args.run_dir / "eval"
        for variant, table in rows.items():
            name = table_name(variant, world)
            print(f"table: {write_rows(table, out / name)}")
            if not args.no_plot:
                for path in plot_rows(table, paper_name(method), world,
                                      out / name.removesuffix(".csv"), variant):
                    print(f"figure: {path}")
    except EvaluationError as err:
        print(f"eval_run: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("eval_run: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
