"""eval_run: every checkpoint of a run on the paper's protocol, with training minutes."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import pytest
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import CheckpointPolicy, evaluate, make_task
from pdsac_learner.evaluation.sweep import main, train_minutes
from pdsac_learner.sac import Agent


def _run_dir(tmp_path, updates=(1000, 2000)):
    run = tmp_path / "run"
    obs_dim = make_task("env1").obs_dim
    cfg = load_config("pdsac-p", overrides={"actor_hidden": [32, 32], "critic_hidden": [32]})
    for seed, n in enumerate(updates):
        agent = Agent(cfg.replace(seed=seed), obs_dim, 3)
        agent.updates = n
        save_checkpoint(run / "checkpoints" / f"ckpt_{n:09d}.pt", agent)
    (run / "config.json").write_text(json.dumps({"learner": cfg.to_dict()}))
    os.utime(run / "config.json", (1000.0, 1000.0))  # the learner started at t = 1000 s
    with (run / "metrics.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["wall_time", "updates", "env_steps"])
        for wall, n in [(1030, 500), (1060, 1000), (1120, 1800), (1180, 2100)]:
            writer.writerow([wall, n, 4 * n])
    return run


def test_minutes_come_from_the_first_metrics_row_at_the_update_count():
    times = [(500, 1030.0), (1000, 1060.0), (1800, 1120.0)]
    assert train_minutes(1000, times, 1000.0) == pytest.approx(1.0)
    assert train_minutes(1500, times, 1000.0) == pytest.approx(2.0)
    assert train_minutes(5000, times, 1000.0) != train_minutes(5000, times, 1000.0)  # NaN


@pytest.mark.slow
def test_every_checkpoint_is_evaluated_and_the_table_written(tmp_path, capsys):
    run = _run_dir(tmp_path)
    assert main([str(run), "--world", "env1", "--trials-per-target", "1", "--seed", "4"]) == 0
    with (run / "eval" / "checkpoints_env1.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["updates"]) for r in rows] == [1000, 2000]
    assert [float(r["train_minutes"]) for r in rows] == pytest.approx([1.0, 3.0])
    for row in rows:  # the same numbers as evaluating that checkpoint by itself
        policy = CheckpointPolicy(run / "checkpoints" / row["checkpoint"])
        summary = evaluate(policy, "env1", trials_per_target=1, seed=4).summary
        assert float(row["success_rate"]) == summary["success_rate"]
        assert float(row["reward_mean"]) == pytest.approx(summary["reward_mean"])
        assert float(row["collision_rate"]) + float(row["timeout_rate"]) + float(
            row["success_rate"]) == pytest.approx(100.0)
    for ext in ("png", "pdf"):
        assert (run / "eval" / f"checkpoints_env1.{ext}").stat().st_size > 1000
    out = capsys.readouterr().out
    assert out.splitlines()[0].split()[:3] == ["updates", "minutes", "success"]
    assert "checkpoints_env1.csv" in out


@pytest.mark.parametrize("args, message", [
    (["missing-run", "--world", "env1"], "does not exist"),
    (["EMPTY", "--world", "env1"], "no checkpoints"),
    (["RUN", "--world", "env9"], "env9"),
])  # fmt: skip
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, message):
    run = _run_dir(tmp_path)
    (tmp_path / "empty").mkdir()
    args = [str(run) if a == "RUN" else str(tmp_path / "empty") if a == "EMPTY" else
            str(tmp_path / a) if a == "missing-run" else a for a in args]
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.sweep", *args],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and message in proc.stderr, proc.stderr
