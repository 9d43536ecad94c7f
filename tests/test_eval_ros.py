"""Both evaluation back ends agree exactly: the in-process DroneSim and a sim node driven in
lockstep through the ROS graph, on a fixed seed with sensor and command noise switched on."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys

import numpy as np
import pytest
import torch
from hydrone_sim.ros_util import domain_is_free
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import evaluate, make_task
from pdsac_learner.sac import Agent

pytestmark = pytest.mark.ros

# Noise on, so that agreement also proves both back ends seed each trial the same way.
NOISE = {"lidar_noise": 0.05, "cmd_noise": 0.1}


class FlyToTarget:
    def __init__(self, task) -> None:
        self.n = task.n_ranges

    def __call__(self, obs):
        distance, yaw_error, elevation = obs[self.n], obs[self.n + 1], obs[self.n + 2]
        forward = 1.0 if abs(yaw_error) < 0.3 else 0.0
        climb = distance * math.sin(elevation) / 0.05
        return np.clip([forward, yaw_error / 0.02, climb], -1.0, 1.0).astype(np.float32)


@pytest.mark.parametrize("sensors", [{}, {"vertical_rangefinders": True}],
                         ids=["lidar", "lidar+vertical"])
def test_ros_and_inprocess_back_ends_agree_exactly(ros_domain, procs, sensors):
    task = make_task("env2", sensors)
    policy, targets = FlyToTarget(task), task.eval_targets[:2]  # few trials: the graph is slow

    def start_in_group(args, env, log):  # the fixture's group: no sim outlives the test
        return procs.start(args, env=env, stdout=log, stderr=subprocess.STDOUT)

    runs = {backend: evaluate(policy, "env2", backend=backend, trials_per_target=1, seed=11,
                              targets=targets, ros_domain=ros_domain + 1,
                              sim_params={**NOISE, **sensors}, start_process=start_in_group)
            for backend in ("inprocess", "ros")}
    local, ros = runs["inprocess"], runs["ros"]
    assert len(ros.results) == 2
    assert ros.trajectories[0].ranges.shape[1] == task.n_ranges == 23 + 2 * bool(sensors)
    assert [r.outcome for r in ros.results] == [r.outcome for r in local.results]
    assert ros.results == local.results  # returns, steps, durations, distances: all equal
    assert ros.summary == local.summary
    for a, b in zip(local.trajectories, ros.trajectories, strict=True):
        assert np.array_equal(a.positions, b.positions)
        assert np.array_equal(a.quaternions, b.quaternions)
        assert np.array_equal(a.ranges, b.ranges)
        assert np.array_equal(a.actions, b.actions)
        assert np.array_equal(a.stamps_ns, b.stamps_ns)
    # The noise did something: the same trial without it flies another path.
    quiet = evaluate(policy, "env2", trials_per_target=1, seed=11, targets=targets,
                     sim_params=sensors)
    assert not np.array_equal(quiet.trajectories[0].ranges[1], local.trajectories[0].ranges[1])
    assert procs.procs and all(p.poll() is not None for p in procs.procs)  # the sim was stopped


def test_ros_args_entry_point_with_the_ros_back_end(ros_env, ros_domain, procs, tmp_path):
    obs_dim = make_task("env1").obs_dim
    cfg = load_config("sac", overrides={"actor_hidden": [32], "critic_hidden": [32]})
    agent = Agent(cfg, obs_dim, 3)
    with torch.no_grad():  # a policy that only climbs: tanh(mean) ~ (0, 0, 1), so all collide
        agent.policy.net[-1].weight.zero_()
        agent.policy.net[-1].bias.copy_(torch.tensor([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]))
    ckpt = save_checkpoint(tmp_path / "ckpt.pt", agent)
    targets = tmp_path / "targets.csv"
    targets.write_text("x,y,z\n3.0,3.0,1.5\n")
    proc = procs.start(
        [sys.executable, "-m", "pdsac_learner.evaluate", "--ros-args",
         "-p", f"checkpoint:={ckpt}", "-p", "world:=env1", "-p", "backend:=ros",
         "-p", "trials_per_target:=2", "-p", f"targets:={targets}", "-p", f"ros_domain:={ros_domain + 2}",
         "-p", f"out:={tmp_path / 'eval'}", "-p", "plot:=false",
         "-p", "sim_timeout:=60.0"], env=ros_env)  # generous: CI machines can be loaded
    output, _ = proc.communicate(timeout=180)
    assert proc.returncode == 0, output
    summary = json.loads((tmp_path / "eval" / "eval_env1.json").read_text())["summary"]
    assert summary["trials"] == 2 and summary["collision_rate"] == 100.0
    assert summary["reward_mean"] == -20.0
    assert any(line.startswith("sac ") and " env1 " in line for line in output.splitlines())


def test_a_domain_whose_discovery_port_is_taken_is_not_free(ros_domain):
    domain = ros_domain + 3
    assert domain_is_free(domain)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("0.0.0.0", 7400 + 250 * domain + 12))  # what DDS participant 1 holds
        assert not domain_is_free(domain)
    assert domain_is_free(domain)


def test_navigation_starts_agree_on_both_back_ends(ros_domain, procs):
    """The navigation protocol's own start poses reach the sim node through ResetSim's start:
    both back ends fly the same episodes from the same poses, bit for bit."""
    from pdsac_learner.evaluation.protocols import protocol_spec

    task = make_task("env2")
    spec = protocol_spec("navigation", "env2")

    def start_in_group(args, env, log):
        return procs.start(args, env=env, stdout=log, stderr=subprocess.STDOUT)

    runs = {backend: evaluate(FlyToTarget(task), "env2", backend=backend, trials_per_target=1,
                              seed=2, targets=spec.targets[:2], starts=spec.starts[:2],
                              ros_domain=ros_domain + 1, start_process=start_in_group)
            for backend in ("inprocess", "ros")}
    assert runs["ros"].results == runs["inprocess"].results
    for i, (a, b) in enumerate(zip(runs["inprocess"].trajectories, runs["ros"].trajectories,
                                   strict=True)):
        assert np.array_equal(a.positions, b.positions) and np.array_equal(a.ranges, b.ranges)
        np.testing.assert_allclose(b.positions[0], spec.starts[i][0], atol=1e-12)
