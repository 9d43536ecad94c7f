"""scripts/reproduce.sh --commit-results in a temporary git repository: each finished run's
small files are committed (never checkpoints or trajectories), and a fresh clone continues from
them without the checkpoints and regenerates the reports from committed data alone."""

from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path

import pytest
import torch
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import make_task
from pdsac_learner.sac import Agent

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "reproduce.sh"
GIT_ENV = {"GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org",
           "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.org",
           "GIT_CONFIG_GLOBAL": "/dev/null", "GIT_CONFIG_NOSYSTEM": "1"}


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True,
                          check=True, env={**os.environ, **GIT_ENV}).stdout


def _checkpoint(path: Path, method: str) -> None:
    """A policy that climbs into the ceiling (a collision in ~31 steps): quick to evaluate."""
    cfg = load_config(method, overrides={"actor_hidden": [16], "critic_hidden": [16]})
    agent = Agent(cfg, make_task("env1").obs_dim, 3)
    with torch.no_grad():
        agent.policy.net[-1].weight.zero_()
        agent.policy.net[-1].bias.copy_(torch.tensor([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]))
    agent.updates = 5
    save_checkpoint(path, agent)


def _reproduce(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1", "--methods", "sac,pdsac-p",
         "--trials-per-target", "1", "--protocols", "paper,navigation", "--report-reps", "200",
         "--out", os.path.relpath(out, ROOT),  # relative, as a user types it
         *extra], capture_output=True, text=True, timeout=400, cwd=ROOT,
        env={**os.environ, **GIT_ENV})


def _new_repo(tmp_path):
    """(a git repository with one commit, its results/small folder)."""
    repo = tmp_path / "repo"
    _git(tmp_path, "init", "-q", str(repo))
    (repo / "README").write_text("x\n")
    _git(repo, "add", "README")
    _git(repo, "commit", "-q", "-m", "start")
    return repo, repo / "results" / "small"


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_commit_results_commits_each_run_and_a_clone_continues_from_them(tmp_path):
    repo, out = _new_repo(tmp_path)
    for method in ("sac", "pdsac-p"):
        run = out / "runs" / "env1" / method / "seed0"
        (run / "checkpoints").mkdir(parents=True)
        _checkpoint(run / "checkpoints" / "ckpt_000000005.pt", method)
        (run / "metrics.csv").write_text("wall_time,updates,env_steps\n1.0,5,40\n")
        (run / "episodes.csv").write_text("learner_updates,role,episode_return,outcome\n"
                                          "5,evaluate,-20.0,2\n")
    proc = _reproduce(out, "--commit-results")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    log = _git(repo, "log", "--format=%s").splitlines()
    assert log == ["results: reports of small", "results: env1 pdsac-p seed 0, 5 updates",
                   "results: env1 sac seed 0, 5 updates", "start"]
    files = _git(repo, "show", "--name-only", "--format=", "HEAD~1").split()
    assert set(files) == {f"results/small/{p}" for p in (
        "timing.csv", "runs/env1/pdsac-p/seed0/metrics.csv",
        "runs/env1/pdsac-p/seed0/episodes.csv",
        "runs/env1/pdsac-p/seed0/eval/checkpoints_env1.csv",
        "runs/env1/pdsac-p/seed0/eval/checkpoints_navigation_env1.csv",
        "eval/env1/pdsac-p/seed0/complete.json", "eval/env1/pdsac-p/seed0/eval_env1.json",
        "eval/env1/pdsac-p/seed0/eval_env1.csv", "eval/env1/pdsac-p/seed0/navigation_env1.json",
        "eval/env1/pdsac-p/seed0/navigation_env1.csv")}
    tracked = _git(repo, "ls-files").split()
    assert not [f for f in tracked if f.endswith((".pt", ".npz", ".log"))]
    assert "results/small/report.md" in tracked and "results/small/statistics.json" in tracked
    assert "results/small/train_args.txt" in _git(repo, "show", "--name-only", "HEAD~2")
    nav = json.loads((out / "eval/env1/sac/seed0/navigation_env1.json").read_text())
    assert nav["summary"]["trials"] == 100 and nav["summary"]["collision_rate"] == 100.0
    with (out / "runs/env1/sac/seed0/eval/checkpoints_navigation_env1.csv").open() as f:
        rows = list(csv.DictReader(f))  # eval_run's sweep on the navigation protocol
    assert [(r["updates"], float(r["collision_rate"])) for r in rows] == [("5", 100.0)]
    assert "| env1 | SAC | 0 | 0.0 (1 seed) |" in (out / "report.md").read_text()  # no interval from one seed
    assert not _git(repo, "status", "--porcelain", "--untracked-files=no")

    # A fresh clone has no checkpoints: the committed runs are done, the reports regenerate.
    clone = tmp_path / "clone"
    _git(tmp_path, "clone", "-q", str(repo), str(clone))
    assert not list((clone / "results" / "small").rglob("*.pt"))
    again = _reproduce(clone / "results" / "small", "--commit-results")
    assert again.returncode == 0, again.stdout[-3000:] + again.stderr[-3000:]
    assert again.stdout.count("done already (committed results") == 2
    assert "training" not in again.stdout
    assert (clone / "results/small/report.md").read_text() == (out / "report.md").read_text()
    assert _git(clone, "log", "--format=%s").splitlines()[0] in (
        "results: reports of small", "start")  # nothing new, or the regenerated figures


def test_commit_results_outside_a_work_tree_is_refused(tmp_path):
    proc = _reproduce(tmp_path / "out", "--commit-results")
    assert proc.returncode == 2
    assert "--commit-results:" in proc.stderr and "not inside a git work tree" in proc.stderr


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_generalization_option_scores_the_final_checkpoint_and_commits_its_json(tmp_path):
    """env1 gets its protocol, its checkpoint sweep and the suite; a run on generated rooms
    (--worlds random) the suite alone, and the reports take both."""
    repo, out = _new_repo(tmp_path)
    for world in ("env1", "random"):
        run = out / "runs" / world / "sac" / "seed0"
        (run / "checkpoints").mkdir(parents=True)
        _checkpoint(run / "checkpoints" / "ckpt_000000005.pt", "sac")
    args = ["bash", str(SCRIPT), "--updates", "5", "--worlds", "env1,random", "--methods", "sac",
            "--trials-per-target", "1", "--protocols", "paper", "--report-reps", "200",
            "--out", str(out), "--generalization", "--generalization-rooms", "1",
            "--commit-results"]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=500, cwd=ROOT,
                          env={**os.environ, **GIT_ENV})
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "scoring ckpt_000000005.pt on the generalisation suite" in proc.stdout
    doc = json.loads((out / "eval/env1/sac/seed0/generalization.json").read_text())
    assert doc["rooms"] == 1 and doc["label"] == "sac" and doc["updates"] == 5
    assert [e["world"] for e in doc["results"]][-1] == "heldout/room00"
    assert doc["heldout"]["collision_rate_mean"] == 100.0  # the climber hits the ceiling
    files = _git(repo, "show", "--name-only", "--format=", "HEAD~2").split()
    assert "results/small/eval/env1/sac/seed0/generalization.json" in files
    files = _git(repo, "show", "--name-only", "--format=", "HEAD~1").split()
    assert sorted(f for f in files if "/eval/random/" in f) == [
        "results/small/eval/random/sac/seed0/complete.json",
        "results/small/eval/random/sac/seed0/generalization.json"]
    assert json.loads((out / "eval/random/sac/seed0/complete.json").read_text())[
        "protocols"] == "generalization"
    timing = list(csv.DictReader((out / "timing.csv").open()))
    assert [(t["world"], t["stage"]) for t in timing] == [
        ("env1", "evaluate"), ("env1", "checkpoints"), ("env1", "generalization"),
        ("random", "generalization")]
    stats_doc = json.loads((out / "statistics.json").read_text())
    assert sorted(stats_doc["generalization"]["table"]) == ["env1", "random"]
    assert "| random | SAC | 0 | " in (out / "report.md").read_text()
    # Rerun: the suite's JSON is newer than the checkpoint, so it is kept.
    again = subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=ROOT,
                           env={**os.environ, **GIT_ENV})
    assert again.returncode == 0, again.stderr[-3000:]
    assert "generalisation suite scored already" in again.stdout
