"""scripts/reproduce.sh and the results table next to the paper's numbers (training itself is
exercised by the graph's tests: here the runs are fabricated checkpoints, so reproduce.sh skips
to evaluation, the table and the figures)."""

from __future__ import annotations

import csv
import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
import torch
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import TrialResult, make_task, summarize
from pdsac_learner.evaluation.paper import (
    PAPER_RESULTS,
    aggregate,
    collect_by_updates,
    markdown_table,
    ordering_table,
    ordering_verdict,
    paper_name,
)
from pdsac_learner.sac import Agent

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "reproduce.sh"


def _climbing_checkpoint(path: Path, method: str, climb: float = 5.0) -> None:
    """climb 5: tanh(mean) ~ (0, 0, 1), into the ceiling in 31 steps; climb 0: hovers (times
    out)."""
    cfg = load_config(method, overrides={"actor_hidden": [16], "critic_hidden": [16]})
    agent = Agent(cfg, make_task("env1").obs_dim, 3)
    with torch.no_grad():
        agent.policy.net[-1].weight.zero_()
        agent.policy.net[-1].bias.copy_(torch.tensor([0.0, 0.0, climb, 0.0, 0.0, 0.0]))
    agent.updates = 5  # as if trained for 5 updates
    save_checkpoint(path, agent)


def test_paper_numbers_are_the_tables():
    assert PAPER_RESULTS["env3"]["pdsac-p"].success_rate == 61.61
    assert PAPER_RESULTS["env2"]["sac-p"].reward_std == 95.97
    assert [paper_name(m) for m in ("sac", "sac-p", "pdsac", "pdsac-p")] == [
        "SAC", "SAC-P", "PDSAC", "PDSAC-P"]


@pytest.mark.slow
def test_reproduce_evaluates_runs_and_writes_the_table_and_figures(tmp_path):
    """SAC with two seeds (seed 0 climbs into the ceiling, seed 1 hovers until the timeout),
    PDSAC-P with one (climbs): the table pools the seeds."""
    runs = [("sac", 0, 5.0), ("sac", 1, 0.0), ("pdsac-p", 0, 5.0)]
    for method, seed, climb in runs:
        run = tmp_path / "runs" / "env1" / method / f"seed{seed}"
        (run / "checkpoints").mkdir(parents=True)
        _climbing_checkpoint(run / "checkpoints" / "ckpt_000000005.pt", method, climb)
        with open(run / "episodes.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["learner_updates", "role", "episode_return", "outcome"])
            w.writerows([[i, "evaluate", -20.0 * (1 - seed), 2] for i in range(5)])
    # PDSAC-P's training log: 8 env steps per update at its end (a partial last line skipped).
    (tmp_path / "runs" / "env1" / "pdsac-p" / "seed0" / "metrics.csv").write_text(
        "wall_time,updates,env_steps\n1.0,0,300\n2.0,4,36\n3.0,5,40\n4.0,6")
    def reproduce(methods, seeds):
        proc = subprocess.run(
            ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1", "--methods", methods,
             "--seeds", seeds, "--trials-per-target", "1", "--out", str(tmp_path),
             "--protocols", "paper", "--report-reps", "200"],  # navigation: test_eval_reproduce_commit
            capture_output=True, text=True, timeout=150, cwd=ROOT)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        return proc.stdout

    assert reproduce("pdsac-p", "0").count("trained already") == 1
    out = reproduce("sac", "0,1")
    assert "[2/2] sac on env1, seed 1: trained already" in out
    with open(tmp_path / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [(r["world"], r["method"], r["seeds"]) for r in rows] == [
        ("env1", "sac", "0;1"), ("env1", "pdsac-p", "0")]
    sac, pdsac_p = rows
    assert (sac["trials"], float(sac["collision_rate"]), float(sac["timeout_rate"])) == (
        "8", 50.0, 50.0)
    # Pooled over the 8 trials: four -20 and four 0 rewards.
    assert float(sac["reward_mean"]) == -10.0
    assert math.isclose(float(sac["reward_std"]), math.sqrt(800 / 7), rel_tol=1e-6)
    assert (pdsac_p["trials"], float(pdsac_p["collision_rate"])) == ("4", 100.0)
    assert [float(r["paper_success_rate"]) for r in rows] == [50.0, 100.0]
    assert [r["updates"] for r in rows] == ["5", "5"]
    with open(tmp_path / "results_by_seed.csv", newline="") as f:
        by_seed = list(csv.DictReader(f))
    assert [(r["method"], r["seed"], float(r["timeout_rate"])) for r in by_seed] == [
        ("sac", "0", 0.0), ("sac", "1", 100.0), ("pdsac-p", "0", 0.0)]
    md = (tmp_path / "results.md").read_text()
    assert "| env1 | PDSAC-P | 5 | 0 | 0.00 | 100.00 | -20.00 +- 0.00 | 200.00 +- 0.00 |" in md
    assert "| 200.00 +- 0.00 | 100.00 | 0.00 | - | 8.00 |" in md  # collision, timeout, ttg, data
    assert [r["steps_per_update"] for r in rows] == ["", "8.0"]
    assert "| env1 | SAC | 5 | 0, 1 | 0.00 (0, 0) | 50.00 | -10.00 +- 10.69 |" in md
    assert "scripts/reproduce.sh --budget small --updates 5 --worlds env1 --methods sac " \
        "--seeds 0,1" in md
    for name in ("curves_env1", "trajectories_env1"):
        for ext in ("png", "pdf"):
            assert (tmp_path / "figures" / f"{name}.{ext}").stat().st_size > 1000
    # Every checkpoint scored too, and the ordering section built from them.
    for method, seed, climb in runs:
        per_ckpt = list(csv.DictReader(open(tmp_path / "runs" / "env1" / method /
                                            f"seed{seed}" / "eval" / "checkpoints_env1.csv")))
        assert [(r["updates"], float(r["collision_rate"])) for r in per_ckpt] == [
            ("5", 100.0 if climb else 0.0)]
    assert "## The paper's ordering at equal updates" in md
    assert "| env1 | 5 | 0 (0, 0) | - | - | 0 | - |" in md  # SAC vs PDSAC-P: no pair of the claim
    timing = list(csv.DictReader(open(tmp_path / "timing.csv")))
    assert [(t["method"], t["seed"], t["stage"]) for t in timing] == [
        (m, str(s), stage) for m, s, _ in (runs[2], *runs[:2])
        for stage in ("evaluate", "checkpoints")]
    # A second run keeps what is done: final and per-checkpoint scores of both seeds.
    assert reproduce("sac", "0,1").count("evaluated already") == 4


def test_reproduce_moves_a_run_without_checkpoint_aside(tmp_path):
    run = tmp_path / "runs" / "env1" / "sac" / "seed0"
    (run / "logs").mkdir(parents=True)
    (run / "episodes.csv").write_text("wall_time,learner_updates\n1.0,0\n")
    # The bogus train.sh argument stops the pipeline right after the move, before training
    # (as the folder's record of its train.sh arguments, or the folder would be refused).
    (tmp_path / "train_args.txt").write_text("--bogus\n")
    proc = subprocess.run(
        ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1", "--methods", "sac",
         "--out", str(tmp_path), "--train-arg", "--bogus"],
        capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert proc.returncode != 0 and "unknown argument '--bogus'" in proc.stderr
    aside = [p for p in run.parent.iterdir() if p.name.startswith("seed0.incomplete-")]
    assert len(aside) == 1 and f"had no checkpoint yet; moved to {aside[0]}" in proc.stdout
    assert (aside[0] / "episodes.csv").read_text() == "wall_time,learner_updates\n1.0,0\n"


@pytest.mark.parametrize("args, message", [
    (["--budget", "huge"], "unknown budget 'huge'"),
    (["--methods", "sac,dqn"], "unknown method 'dqn'"),
    (["--worlds", "env4"], "unknown world 'env4'"),
    (["--updates", "x"], "--updates must be an integer"),
    (["--seeds", "0,one"], "--seeds wants non-negative integers, got 'one'"),
    (["--seed", "1"], "--seed is ambiguous: --seeds LIST (training) or --eval-seed S"),
    (["--train-arg", "--param", "--train-arg", "seed:=3"], "give training seeds with --seeds"),
    (["--explorer-steps-per-update", "0"], "--explorer-steps-per-update must be a number > 0"),
    (["--explorer-steps-per-update", "-1"], "--explorer-steps-per-update must be a number > 0"),
    (["--generalization", "--generalization-rooms", "21"],
     "--generalization-rooms must be an integer from 0 to 20, got '21'"),
    (["--generalization-rooms", "2"], "--generalization-rooms needs --generalization"),
    (["--worlds", "env2,random"], "--worlds random: a run on generated rooms is scored on the "
     "generalisation suite only; add --generalization"),
])
def test_reproduce_bad_arguments(args, message, tmp_path):
    proc = subprocess.run(["bash", str(SCRIPT), *args, "--out", str(tmp_path / "r")],
                          capture_output=True, text=True, timeout=30, cwd=ROOT)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"reproduce.sh: {message}")
    assert not (tmp_path / "r").exists()


def test_reproduce_puts_each_seed_into_its_train_args(tmp_path):
    """{seed} in a --train-arg becomes the run's seed (each seed its own DAgger student): train.sh
    is called with seed 3's path, which it refuses in its one line as missing."""
    proc = subprocess.run(
        ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1", "--methods", "sac",
         "--seeds", "3", "--train-arg", "--init-policy", "--train-arg",
         str(tmp_path / "dagger" / "seed{seed}.pt"), "--out", str(tmp_path / "r")],
        capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert proc.returncode != 0
    assert f"train.sh: --init-policy '{tmp_path}/dagger/seed3.pt' does not exist" in proc.stderr
    assert "seed{seed}.pt" in (tmp_path / "r" / "train_args.txt").read_text()  # the template


@pytest.mark.slow
def test_reproduce_records_its_train_args_and_refuses_others(tmp_path):
    """--explorer-steps-per-update 2 reaches train.sh as --param explorer_steps_per_update:=2 and
    the folder's train_args.txt; the same folder with other arguments is refused in one line."""
    run = tmp_path / "runs" / "env1" / "sac" / "seed0"
    (run / "checkpoints").mkdir(parents=True)
    _climbing_checkpoint(run / "checkpoints" / "ckpt_000000005.pt", "sac")

    def reproduce(*extra):
        return subprocess.run(
            ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1", "--methods", "sac",
             "--trials-per-target", "1", "--out", str(tmp_path), *extra],
            capture_output=True, text=True, timeout=120, cwd=ROOT)

    # runs/ without a record: trained with no arguments, so pacing now is refused.
    proc = reproduce("--explorer-steps-per-update", "2")
    assert proc.returncode == 2 and proc.stderr.strip() == (
        f"reproduce.sh: {tmp_path} was trained with other train.sh arguments ('', now '--param "
        f"explorer_steps_per_update:=2'; {tmp_path}/train_args.txt); give the same ones or "
        f"another --out")
    assert not (tmp_path / "train_args.txt").exists() and not (tmp_path / "results.md").exists()
    (tmp_path / "train_args.txt").write_text("--param\nexplorer_steps_per_update:=2\n")
    proc = reproduce("--explorer-steps-per-update", "2")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "trained already" in proc.stdout
    assert "--seeds 0 --trials-per-target 1 --eval-seed 0 --backend inprocess " \
        "--explorer-steps-per-update 2" in (tmp_path / "results.md").read_text()
    # The ROS domains are where a run's graph lives, not a setting: another pair is the same.
    proc = reproduce("--explorer-steps-per-update", "2", "--train-arg", "--learner-domain",
                     "--train-arg", "40", "--train-arg", "--sim-domain-base", "--train-arg", "41")
    assert proc.returncode == 0 and "trained already" in proc.stdout, proc.stderr[-2000:]
    proc = reproduce("--train-arg", "--param", "--train-arg", "n_step:=5")
    assert proc.returncode == 2 and "('--param explorer_steps_per_update:=2', now '--param " \
        "n_step:=5'" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    # A new folder records what it was given.
    fresh = tmp_path / "fresh"
    subprocess.run(["bash", str(SCRIPT), "--out", str(fresh), "--worlds", "env1", "--methods",
                    "sac", "--explorer-steps-per-update", "1.5", "--train-arg", "--bogus",
                    "--train-arg", "--sim-domain-base", "--train-arg", "61"],
                   capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert (fresh / "train_args.txt").read_text() == (
        "--bogus\n--param\nexplorer_steps_per_update:=1.5\n")


def test_reproduce_refuses_the_one_seed_layout(tmp_path):
    """Runs of runs/<world>/<method>/ (before seed<N>/) would be left out of the table."""
    # A run set aside is no run of the table: the bogus train.sh argument stops the pipeline
    # at the first training, past the layout check.
    (tmp_path / "runs" / "env2" / "pdsac.incomplete-1" / "checkpoints").mkdir(parents=True)
    (tmp_path / "train_args.txt").write_text("--bogus\n")
    proc = subprocess.run(["bash", str(SCRIPT), "--out", str(tmp_path), "--worlds", "env1",
                           "--methods", "sac", "--train-arg", "--bogus"],
                          capture_output=True, text=True, timeout=30, cwd=ROOT)
    assert proc.returncode == 2 and "unknown argument '--bogus'" in proc.stderr
    (tmp_path / "timing.csv").unlink()
    (tmp_path / "runs" / "env2" / "pdsac" / "checkpoints").mkdir(parents=True)
    proc = subprocess.run(["bash", str(SCRIPT), "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=30, cwd=ROOT)
    assert proc.returncode == 2 and proc.stderr.strip() == (
        f"reproduce.sh: {tmp_path}/runs/env2/pdsac is in the one-seed layout; move its contents "
        f"into {tmp_path}/runs/env2/pdsac/seed0 (the seed it was trained with)")
    assert not (tmp_path / "timing.csv").exists()


def test_markdown_table_marks_missing_numbers():
    row = {"world": "custom", "method": "pdsac", "paper_method": "PDSAC", "updates": None,
           "seeds": [4], "success_by_seed": [10.0], "paper_success_rate": None,
           "reward_mean": 2.0, "reward_std": 60.0, "paper_reward_mean": None,
           "paper_reward_std": None, "collision_rate": 90.0, "timeout_rate": 0.0,
           "mean_time_to_goal": None}
    assert "| custom | PDSAC | - | 4 | 10.00 | - | 2.00 +- 60.00 | - | 90.00 | 0.00 | - | - |" in (
        markdown_table([row]))


def test_aggregate_pools_the_seeds_of_a_method():
    outcome = {200: "arrived", -20: "collision", 0: "timeout"}

    def row(seed, rewards, time_to_goal=0.0, method="pdsac", updates=100):
        """One seed's evaluation as collect gives it: its trials and their summary."""
        results = [TrialResult(i, i % 4, 0.0, 0.0, 1.5, i, outcome[g], float(g), 10,
                               time_to_goal, 0.1) for i, g in enumerate(rewards)]
        return {"world": "env2", "method": method, "seed": seed, "updates": updates,
                "results": results, **summarize(results)}

    a, b = [200, 200, -20, 200], [-20, -20, -20, 200]
    rows = [row(0, a, 10.0), row(1, b, 30.0), row(0, [-20] * 4, updates=50),
            row(2, [0] * 4, method="sac")]
    rows[0]["steps_per_update"], rows[1]["steps_per_update"] = 2.0, 3.5  # no run: None
    table = aggregate(rows)
    assert [(r["method"], r["updates"], r["seeds"]) for r in table] == [
        ("sac", 100, [2]), ("pdsac", 50, [0]), ("pdsac", 100, [0, 1])]
    pdsac = table[2]
    assert pdsac["success_rate"] == 50.0 and pdsac["success_by_seed"] == [75.0, 25.0]
    assert pdsac["trials"] == 8 and pdsac["collision_rate"] == 50.0
    assert math.isclose(pdsac["reward_mean"], np.mean(a + b))
    assert math.isclose(pdsac["reward_std"], np.std(a + b, ddof=1))
    assert pdsac["mean_time_to_goal"] == 15.0  # (3 x 10 + 1 x 30) / 4 arrivals
    assert pdsac["paper_success_rate"] == 81.81
    assert pdsac["steps_per_update"] == 2.75 and table[0]["steps_per_update"] is None
    assert table[1]["mean_time_to_goal"] is None


def test_ordering_verdict_checks_each_relation_of_the_claim():
    assert ordering_verdict({"pdsac-p": 100, "pdsac": 75, "sac-p": 50, "sac": 50}) == "holds"
    # PDSAC > SAC-P is strict; the two >= relations allow ties.
    assert ordering_verdict({"pdsac-p": 75, "pdsac": 75, "sac-p": 75, "sac": 75}) == (
        "PDSAC > SAC-P fails (75 vs 75)")
    assert ordering_verdict({"pdsac-p": 50, "pdsac": 75, "sac-p": 0, "sac": 25}) == (
        "PDSAC-P >= PDSAC fails (50 vs 75); SAC-P >= SAC fails (0 vs 25)")
    assert ordering_verdict({"pdsac": 50, "sac-p": 25}) == "holds"  # only the pair present
    assert ordering_verdict({"sac": 50, "pdsac-p": 25}) == "-"  # no pair of the claim


def test_ordering_table_from_checkpoint_evaluations_and_final_rows(tmp_path):
    def per_checkpoint(world, method, rows, name=None, seed="seed0"):
        folder = tmp_path / "runs" / world / method / seed / "eval"
        folder.mkdir(parents=True, exist_ok=True)
        with open(folder / f"checkpoints_{name or world}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["checkpoint", "updates", "success_rate"])
            w.writerows([[f"ckpt_{u:09d}.pt", u, s] for u, s in rows])

    per_checkpoint("env3", "pdsac-p", [(10000, 75.0), (20000, 50.0)])
    per_checkpoint("env3", "pdsac", [(10000, 25.0), (20000, 50.0)])
    per_checkpoint("env3", "pdsac", [(10000, 100.0)], name="other_world")  # not env3: skipped
    per_checkpoint("env1", "sac", [(10000, 50.0)])
    per_checkpoint("env3", "pdsac", [(10000, 75.0)], seed="seed2")
    per_checkpoint("env3", "pdsac", [(10000, 0.0)], seed="seed1.incomplete-1")  # set aside
    final = [{"world": "env3", "method": "pdsac", "seed": 0, "updates": 20000,
              "success_rate": 25.0},
             {"world": "env3", "method": "sac-p", "seed": 0, "updates": 20000,
              "success_rate": 0.0}]
    by_updates = collect_by_updates(tmp_path, final)
    assert by_updates == {("env1", 10000): {"sac": {0: 50.0}},
                          ("env3", 10000): {"pdsac-p": {0: 75.0}, "pdsac": {0: 25.0, 2: 75.0}},
                          ("env3", 20000): {"pdsac-p": {0: 50.0}, "pdsac": {0: 25.0},
                                            "sac-p": {0: 0.0}}}
    table = ordering_table(by_updates).splitlines()
    assert table[0] == "| world | updates | SAC | SAC-P | PDSAC | PDSAC-P | PDSAC-P >= PDSAC > SAC-P >= SAC |"
    # The verdict compares the means over seeds (PDSAC: 50 from 25 and 75).
    assert table[2:] == ["| env1 | 10000 | 50 | - | - | - | - |",
                         "| env3 | 10000 | - | - | 50 (25, 75) | 75 | holds |",
                         "| env3 | 20000 | - | 0 | 25 | 50 | holds |"]
    by_updates[("env3", 10000)]["pdsac-p"][1] = 0.0  # PDSAC-P 37.5 (75, 0) < PDSAC 50
    assert ordering_table(by_updates).splitlines()[3] == (
        "| env3 | 10000 | - | - | 50 (25, 75) | 37.5 (75, 0) | "
        "PDSAC-P >= PDSAC fails (37.5 vs 50) |")
    by_updates[("env3", 10000)]["pdsac"] = {0: 12.5, 1: 25.0}  # PDSAC > SAC-P: no SAC-P
    assert "| 18.8 (12.5, 25) | 37.5 (75, 0) | holds |" in ordering_table(by_updates)


@pytest.mark.slow
@pytest.mark.timeout(400)
def test_reproduce_sim_param_reaches_training_record_and_every_evaluation(tmp_path):
    """--sim-param vertical_rangefinders:=true: a policy with the two extra ranges is scored on
    the paper protocol, its checkpoints and the suite (each would refuse its observation size
    without the setting), and the folder's record keeps the setting."""
    sim = {"vertical_rangefinders": True}
    run = tmp_path / "runs" / "env1" / "sac" / "seed0"
    (run / "checkpoints").mkdir(parents=True)
    cfg = load_config("sac", overrides={"actor_hidden": [16], "critic_hidden": [16]})
    agent = Agent(cfg, make_task("env1", sim).obs_dim, 3)
    with torch.no_grad():
        agent.policy.net[-1].weight.zero_()
        agent.policy.net[-1].bias.copy_(torch.tensor([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]))
    agent.updates = 5
    save_checkpoint(run / "checkpoints" / "ckpt_000000005.pt", agent)
    # The record a training with the setting leaves (a fabricated run has none).
    (tmp_path / "train_args.txt").write_text("--sim-param\nvertical_rangefinders:=true\n")
    proc = subprocess.run(
        ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1", "--methods", "sac",
         "--trials-per-target", "1", "--protocols", "paper", "--report-reps", "200",
         "--sim-param", "vertical_rangefinders:=true", "--generalization",
         "--generalization-rooms", "1", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=380, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    # Without the setting the same folder is refused: the runs were trained with it.
    again = subprocess.run(["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1",
                            "--methods", "sac", "--out", str(tmp_path)],
                           capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert again.returncode == 2 and "now ''" in again.stderr
    final = json.loads((tmp_path / "eval/env1/sac/seed0/eval_env1.json").read_text())
    assert final["summary"]["collision_rate"] == 100.0  # it flew: the climber hits the ceiling
    per_ckpt = list(csv.DictReader(open(run / "eval" / "checkpoints_env1.csv")))
    assert [(r["updates"], float(r["collision_rate"])) for r in per_ckpt] == [("5", 100.0)]
    suite = json.loads((tmp_path / "eval/env1/sac/seed0/generalization.json").read_text())
    assert suite["sim_params"] == sim and suite["heldout"]["collision_rate_mean"] == 100.0
    assert "--sim-param vertical_rangefinders:=true" in (tmp_path / "results.md").read_text()
    bad = subprocess.run(["bash", str(SCRIPT), "--sim-param", "vertical", "--out",
                          str(tmp_path / "x")], capture_output=True, text=True, timeout=30,
                         cwd=ROOT)
    assert bad.returncode == 2 and bad.stderr.strip() == (
        "reproduce.sh: --sim-param wants KEY:=VALUE, got 'vertical'")
