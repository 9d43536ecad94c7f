"""ONNX export: onnxruntime agrees with the torch policy, the metadata describes the training,
bad input gives one line and exit status 2, and the ROS-style entry point works."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import onnx
import onnxruntime as ort
import pytest
import torch
from hydrone_sim.config import write_params_file
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import CheckpointPolicy
from pdsac_learner.export import METADATA_KEY, export_policy, main
from pdsac_learner.sac import Agent


@pytest.fixture(scope="module")
def trained_like(tmp_path_factory):
    """A checkpoint of the default 3 x 256 policy as the learner initialises it, its output
    layer scaled up so that tanh's saturated region is exercised too, 1234 updates."""
    folder = tmp_path_factory.mktemp("run") / "checkpoints"
    cfg = load_config("pdsac-p")
    torch.manual_seed(5)
    agent = Agent(cfg, 26, 3)
    with torch.no_grad():
        agent.policy.net[-1].weight.mul_(30.0)
    agent.updates = 1234
    return save_checkpoint(folder / "ckpt_000001234.pt", agent,
                           {"env_steps": 5678, "policy_version": 12, "method": "pdsac-p"})


def test_onnxruntime_matches_torch_on_10000_observations(trained_like, tmp_path):
    out, meta = export_policy(trained_like, tmp_path / "policy.onnx")
    torch_policy = CheckpointPolicy(trained_like)
    obs = np.random.default_rng(0).uniform(-4.0, 4.0, (10_000, 26)).astype(np.float32)
    obs[:, :23] = np.abs(obs[:, :23]) / 4.0  # ranges as observe gives them, in [0, 1]
    session = ort.InferenceSession(str(out), providers=["CPUExecutionProvider"])
    ours = session.run(None, {"obs": obs})[0]
    theirs = torch_policy(obs)
    assert ours.shape == theirs.shape == (10_000, 3)
    assert np.abs(ours - theirs).max() < 1e-5
    assert np.abs(theirs).max() > 0.99  # saturated actions are among them
    assert np.std(theirs, axis=0).min() > 0.01  # and no action is constant
    # one observation at a time (the navigator's batch of 1) gives the same
    assert np.abs(session.run(None, {"obs": obs[:1]})[0] - theirs[:1]).max() < 1e-5


def test_a_recurrent_student_exports_its_memory_as_an_input_and_an_output(tmp_path):
    """imitation --student gru: version 2, the state in and out; onnxruntime step by step (the
    navigator's OnnxPolicy) gives torch's actions along a whole flight, reset between flights,
    and a batch of flights at once gives the same as one at a time."""
    from pdsac_actor.onnx_policy import OnnxPolicy
    from pdsac_learner.policy import RecurrentPolicy

    torch.manual_seed(4)
    agent = Agent(load_config("pdsac-p"), 26, 3)
    agent.policy = RecurrentPolicy(26, 3)
    with torch.no_grad():  # larger weights: a state that matters and saturated actions
        for p in agent.policy.parameters():
            p.mul_(3.0)
    ckpt = save_checkpoint(tmp_path / "checkpoints" / "ckpt_4.pt", agent, {"method": "dagger"})
    out, meta = export_policy(ckpt, tmp_path / "gru.onnx")
    assert meta["version"] == 2
    assert meta["memory"] == {"input": "state", "output": "state_out", "shape": [1, 128],
                              "initial": "zeros"}
    onnx_policy, torch_policy = OnnxPolicy(out), CheckpointPolicy(ckpt)
    assert onnx_policy.recurrent and torch_policy.recurrent
    flights = np.random.default_rng(1).uniform(0.0, 1.0, (4, 40, 26)).astype(np.float32)
    ours, theirs = np.empty((4, 40, 3), np.float32), np.empty((4, 40, 3), np.float32)
    for f, flight in enumerate(flights):
        onnx_policy.reset()
        torch_policy.reset()
        for t, obs in enumerate(flight):
            ours[f, t], theirs[f, t] = onnx_policy(obs), torch_policy(obs)
    assert np.abs(ours - theirs).max() < 1e-5
    assert np.abs(theirs).max() > 0.99 and np.std(theirs, axis=(0, 1)).min() > 0.01
    # the memory matters: the same observation twice in a row gives two actions
    onnx_policy.reset()
    first, second = onnx_policy(flights[0, 0]), onnx_policy(flights[0, 0])
    assert np.abs(first - second).max() > 1e-3
    onnx_policy.reset()
    assert np.abs(onnx_policy(flights[0, 0]) - first).max() < 1e-6
    onnx_policy.reset()  # four flights at once, one state row each
    batched = np.stack([onnx_policy(flights[:, t]) for t in range(40)], axis=1)
    assert np.abs(batched - theirs).max() < 1e-5
    with pytest.raises(ValueError, match="reset"):
        onnx_policy(flights[0, 0])


def test_metadata_describes_the_observation_action_and_training(trained_like, tmp_path):
    out, _ = export_policy(trained_like, tmp_path / "policy.onnx")
    model = onnx.load(str(out))
    props = {p.key: p.value for p in model.metadata_props}
    meta = json.loads(props[METADATA_KEY])
    assert (meta["format"], meta["version"], meta["obs_dim"], meta["act_dim"]) == \
        ("hydrone-policy", 1, 26, 3)
    obs = meta["observation"]
    assert (obs["n_beams"], obs["range_min"], obs["range_max"]) == (23, 0.5, 10.0)
    assert obs["fov"] == pytest.approx(2 * math.pi)
    assert obs["angle_increment"] == pytest.approx(2 * math.pi / 23)
    assert obs["angle_min"] == pytest.approx(-11 * 2 * math.pi / 23)
    assert obs["vertical_rangefinders"] is False and obs["include_prev_action"] is False
    assert obs["observe_altitude"] is False
    assert [(b["name"], b["start"], b["size"]) for b in obs["layout"]] == [
        ("ranges", 0, 23), ("distance", 23, 1), ("yaw_error", 24, 1),
        ("elevation_error", 25, 1)]
    assert meta["action"]["order"] == ["linear_x", "angular_z", "linear_z"]
    assert meta["action"]["limits"] == {"linear_x": 0.25, "angular_z": 0.1, "linear_z": 0.25}
    assert meta["control_period"] == 0.2
    assert meta["task_config"]["arrival_radius"] == 0.85
    assert meta["task_config"]["max_steps"] == 500
    assert meta["sim_config"]["world"] == "env1"
    t = meta["training"]
    assert (t["updates"], t["env_steps"], t["policy_version"], t["method"]) == \
        (1234, 5678, 12, "pdsac-p")
    assert len(t["checkpoint_sha256"]) == 64
    assert meta["task_source"].startswith("defaults")
    graph_in = model.graph.input[0].type.tensor_type.shape.dim
    assert graph_in[0].dim_param == "batch" and graph_in[1].dim_value == 26


def test_the_runs_sim_params_become_the_task_settings(tmp_path):
    """A run trained with --sim-param (train.sh writes <run>/sim_params.yaml): the export finds
    it, and a policy whose inputs do not fit the settings is refused."""
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    write_params_file(run / "sim_params.yaml", ["include_prev_action:=true", "shaping:=10.0",
                                                "observe_altitude:=true", "scan_history:=2",
                                                "scan_grid:=3"])
    agent = Agent(load_config("sac", overrides={"actor_hidden": [16]}), 62, 3)
    ckpt = save_checkpoint(run / "checkpoints" / "ckpt_000000010.pt", agent)
    _, meta = export_policy(ckpt, tmp_path / "p.onnx")
    assert meta["task_source"] == str(run / "sim_params.yaml")
    assert meta["task_config"]["include_prev_action"] is True
    assert meta["task_config"]["shaping"] == 10.0
    assert meta["observation"]["observe_altitude"] is True
    assert meta["observation"]["scan_history"] == 2
    assert meta["observation"]["scan_grid"] == 3
    assert [(b["name"], b["start"], b["size"]) for b in meta["observation"]["layout"][-4:]] == [
        ("altitude", 26, 1), ("prev_action", 27, 3), ("earlier_scans", 30, 23),
        ("scan_grid", 53, 9)]
    from pdsac_actor.onnx_policy import task_from_metadata

    assert task_from_metadata(meta).obs_dim == 62  # the navigator builds the same input
    (run / "sim_params.yaml").unlink()  # defaults: 26 inputs, the policy takes 62
    rc = main(["export", "--checkpoint", str(ckpt), "--out", str(tmp_path / "q.onnx")])
    assert rc == 2 and not (tmp_path / "q.onnx").exists()


def _run(*args):
    return subprocess.run([sys.executable, "-m", "pdsac_learner.export", *args],
                          capture_output=True, text=True, timeout=120)


def test_bad_checkpoint_path_is_one_line_and_exit_2(tmp_path):
    proc = _run("--checkpoint", str(tmp_path / "missing.pt"), "--out", str(tmp_path / "p.onnx"))
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"export: checkpoint {tmp_path / 'missing.pt'} does not exist"]
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint")
    proc = _run("--checkpoint", str(garbage))
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "truncated or corrupt" in proc.stderr
    assert not list(tmp_path.glob("*.onnx"))
    proc = _run()
    assert proc.returncode == 2 and "no checkpoint given" in proc.stderr


@pytest.mark.ros
def test_ros_args_entry_point_writes_the_file_atomically(trained_like, tmp_path, ros_env):
    out = tmp_path / "policy.onnx"
    proc = subprocess.run(
        [sys.executable, "-m", "pdsac_learner.export", "--ros-args", "-p",
         f"checkpoint:={trained_like}", "-p", f"out:={out}"],
        capture_output=True, text=True, timeout=120, env=ros_env)
    assert proc.returncode == 0, proc.stderr
    assert f"{out}: obs_dim 26 (23 beams" in proc.stdout and "1234 updates" in proc.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["policy.onnx"]  # no temp file left
    proc = subprocess.run(
        [sys.executable, "-m", "pdsac_learner.export", "--ros-args", "-p", "checkpont:=x"],
        capture_output=True, text=True, timeout=120, env=ros_env)
    assert proc.returncode == 2 and "unknown parameter 'checkpont'" in proc.stderr
