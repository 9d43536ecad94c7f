"""train_local: learning on Pendulum-v1 (SAC and categorical DSAC) and both command lines."""

import csv
import json
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from pdsac_learner.checkpoint import load_checkpoint
from pdsac_learner.config import default_config_path, load_config, stored_config
from pdsac_learner.sac import Agent
from pdsac_learner.train_local import main, train

# Small, fast settings that learn Pendulum in ~3.5k updates (fixed seed); a random policy
# scores about -1200 (-900 to -1800) per 200-step episode, a swung-up one -250 to 0.
PENDULUM = {
    "env": "Pendulum-v1", "actor_hidden": [64, 64], "critic_hidden": [64, 64],
    "max_updates": 4000, "min_replay": 1000, "batch_size": 128, "tau": 0.005,
    "actor_lr": 1e-3, "critic_lr": 1e-3, "alpha_lr": 1e-3, "replay_capacity": 100_000,
    "checkpoint_every": 0, "seed": 0,
}
# Pendulum returns per step are in [-16.3, 0]: discounted returns in about [-800, 0]
CATEGORICAL_SUPPORT = {"v_min": -800.0, "v_max": 100.0}


pytestmark = pytest.mark.usefixtures("one_torch_thread")


@pytest.mark.slow
@pytest.mark.timeout(400)  # ~30 s on 2 idle cores; shared, loaded cores have taken 120 s
@pytest.mark.parametrize("method, extra", [("sac", {}), ("pdsac", CATEGORICAL_SUPPORT)])
def test_pendulum_learns(tmp_path, method, extra):
    cfg = load_config(method, overrides={**PENDULUM, **extra})
    summary = train(cfg, tmp_path, progress=False)
    returns = summary["returns"]
    assert summary["updates"] == 4000 and summary["env_steps"] == 5000 and len(returns) == 25
    assert np.mean(returns[:5]) < -900  # random warm-up episodes
    assert np.mean(returns[-5:]) > -500, returns
    rows = list(csv.DictReader((tmp_path / "metrics.csv").open()))
    assert [float(r["return"]) for r in rows] == pytest.approx(returns)
    assert rows[-1]["updates"] == "4000" and float(rows[-1]["alpha"]) > 0


def run_cli(args, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, timeout=120, **kwargs)


TINY = ["--profile", "paper", "--set", "min_replay=64", "--set", "batch_size=32", "--set", "actor_hidden=[16]",
        "--set", "critic_hidden=[16]", "--no-progress"]


@pytest.mark.slow
def test_cli_plain_style_writes_checkpoint_metrics_and_config(tmp_path):
    out = tmp_path / "run"
    result = run_cli([sys.executable, "-m", "pdsac_learner.train_local", "--method", "sac-p",
                      "--env", "Pendulum-v1", "--updates", "300", "--out", str(out), *TINY,
                      "--set", "checkpoint_every=100"])
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["updates"] == 300 and summary["env_steps"] == 364
    assert summary["episodes"] == 1 and summary["method"] == "sac-p"
    payload = load_checkpoint(out / "checkpoint.pt")
    assert payload["agent"]["updates"] == 300 and payload["config"]["prioritized"] is True
    assert payload["extra"]["env_steps"] == 364
    rows = list(csv.DictReader((out / "metrics.csv").open()))
    assert [r["length"] for r in rows] == ["200"]
    assert load_config(path=default_config_path()).method == "pdsac-p"
    assert (out / "config.yaml").read_text().count("critic: mlp") == 1
    # the checkpoint loads into an agent of the same shape and acts
    agent = Agent(stored_config(payload["config"]), 3, 1)
    load_checkpoint(out / "checkpoint.pt", agent)
    assert agent.act(np.zeros(3, np.float32), deterministic=True).shape == (1,)


def installed_train_local() -> Path:
    share = default_config_path().parent.parent  # install/pdsac_learner/share/pdsac_learner
    return share.parent.parent / "lib" / "pdsac_learner" / "train_local"


@pytest.mark.slow
def test_cli_ros_args_style(tmp_path):
    exe = installed_train_local()
    assert exe.is_file(), exe
    out = tmp_path / "ros"
    result = run_cli([str(exe), "--no-progress", "--ros-args", "-p", "method:=pdsac",
                      "-p", "profile:=paper",
                      "-p", "env:=Pendulum-v1", "-p", "updates:=40", "-p", f"out:={out}",
                      "-p", "min_replay:=64", "-p", "batch_size:=32", "-p", "n_step:=3",
                      "-p", "actor_hidden:=[16]", "-p", "critic_hidden:=[16]"])
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["updates"] == 40 and summary["method"] == "pdsac"
    payload = load_checkpoint(out / "checkpoint.pt")
    assert payload["config"]["critic"] == "categorical" and payload["config"]["n_step"] == 3
    assert payload["architecture"]["critic_out"] == 51


@pytest.mark.parametrize("args, message", [
    (["--method", "ppo"], "unknown method 'ppo'"),
    (["--env", "NoSuchEnv-v9"], "cannot make env 'NoSuchEnv-v9'"),
    (["--set", "gamma=2"], "'gamma' must be in (0, 1]"),
    (["--ros-args", "-p", "gamma"], "-p needs key:=value"),
    (["--ros-args", "-p", "colour:=red"], "unknown config key 'colour'"),
    (["--ros-args", "-r", "__node:=x"], "unsupported --ros-args argument '-r'"),
    (["--profile", "paper", "--set", "mirror_augment=0.5"], "needs a task with a mirror"),
    ([], "mirror_augment 0.5 needs a task with a mirror (HydroneNav)"),  # the tuned profile's
    (["--ros-args", "-p", "profile:=fast"], "unknown profile 'fast' (choose from paper, tuned)"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, message):
    status = main(["--out", str(tmp_path / "x"), "--env", "Pendulum-v1", *args])
    lines = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(lines) == 1 and lines[0].startswith("train_local: error: ") and message in lines[0]


@pytest.mark.slow
def test_bad_input_from_the_command_line(tmp_path):
    result = run_cli([sys.executable, "-m", "pdsac_learner.train_local", "--method", "ppo"])
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "train_local: error: unknown method 'ppo' (choose from sac, sac-p, pdsac, pdsac-p)"]


@pytest.mark.slow
def test_ctrl_c_keeps_checkpoint_and_metrics(tmp_path, procs, wait_for):
    out = tmp_path / "stopped"
    proc = procs.start([sys.executable, "-m", "pdsac_learner.train_local", "--method", "sac",
                        "--env", "Pendulum-v1", "--updates", "1000000", "--out", str(out),
                        *TINY, "--set", "checkpoint_every=20"])
    wait_for(lambda: (out / "checkpoint.pt").exists() or proc.poll() is not None, 120,
             what="the first checkpoint")
    assert procs.stop(proc, signal.SIGINT, timeout=60) == 130
    summary = json.loads(proc.stdout.read().strip().splitlines()[-1])
    assert summary["interrupted"] is True and 20 <= summary["updates"] < 1000000
    assert load_checkpoint(out / "checkpoint.pt")["agent"]["updates"] == summary["updates"]
    assert (out / "metrics.csv").read_text().startswith("episode,env_steps,updates,return")


def test_train_is_reproducible_with_a_seed(tmp_path):
    cfg = load_config("sac", overrides={**PENDULUM, "max_updates": 30, "min_replay": 64,
                                        "batch_size": 16, "actor_hidden": [8],
                                        "critic_hidden": [8]})
    first = train(cfg, tmp_path / "a", progress=False)
    second = train(cfg, tmp_path / "b", progress=False)
    assert first["returns"] == second["returns"]
    a = load_checkpoint(tmp_path / "a" / "checkpoint.pt")["agent"]["policy"]
    b = load_checkpoint(tmp_path / "b" / "checkpoint.pt")["agent"]["policy"]
    assert all(torch.equal(a[k], b[k]) for k in a)


def test_mirror_augment_trains_on_hydrone_nav(tmp_path):
    """train_local hands HydroneNav's mirror to the agent (Pendulum has none: see above)."""
    cfg = load_config("sac", overrides={"env": "HydroneNav-v0", "world": "env2",
                                        "max_updates": 40, "min_replay": 64, "batch_size": 16,
                                        "actor_hidden": [8], "critic_hidden": [8],
                                        "mirror_augment": 0.5, "checkpoint_every": 0})
    summary = train(cfg, tmp_path, progress=False)
    assert summary["updates"] == 40
    assert load_checkpoint(tmp_path / "checkpoint.pt")["config"]["mirror_augment"] == 0.5
