"""A live learner started from a trained policy (init_policy:=CKPT, e.g. a DAgger student): it
publishes that checkpoint's policy as version 1 before any update, so its actors fly it from
their first step; a checkpoint whose policy does not fit is one line and exit 2."""

import subprocess

import numpy as np
import pytest
import torch
from test_graph_common import FAST_PARAMS, executable, metrics, peer

pytestmark = pytest.mark.ros


def _student(path, hidden):
    """A checkpoint of a policy the learner's FAST_PARAMS agent can take (hidden [32, 32])."""
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.task import NavTask
    from hydrone_sim.world import load_world
    from pdsac_learner.checkpoint import save_checkpoint
    from pdsac_learner.config import load_config
    from pdsac_learner.sac import Agent

    sim_cfg, task_cfg = load_sim_params()
    task = NavTask(load_world("env1"), task_cfg, sim_cfg)
    cfg = load_config("pdsac-p", overrides={"actor_hidden": hidden, "critic_hidden": [16]})
    torch.manual_seed(7)
    agent = Agent(cfg, task.obs_dim, task.act_dim, mirror=task.mirror())
    save_checkpoint(path, agent, extra={"method": "dagger"})
    return agent


def _args(*params):
    args = [executable("pdsac_learner", "learner"), "--ros-args"]
    for param in params:
        args += ["-p", param]
    return args


def test_learner_publishes_the_initial_policy_at_once(procs, ros_env, ros_domain, tmp_path,
                                                      wait_for):
    from hydrone_msgs.msg import PolicyWeights
    from pdsac_learner.policy import flatten_policy

    student = _student(tmp_path / "student.pt", [32, 32])
    run_dir = tmp_path / "run"
    learner = procs.start(_args(*FAST_PARAMS, f"run_dir:={run_dir}", "min_replay:=100000",
                                f"init_policy:={tmp_path / 'student.pt'}",
                                "critic_warmup:=500"), env=ros_env)
    wait_for(lambda: metrics(run_dir), 60, "the learner's first metrics row")
    got = []
    with peer(ros_domain) as (node, spin, latched):
        node.create_subscription(PolicyWeights, "/pdsac/policy", got.append, latched)
        assert spin(lambda: got), "no PolicyWeights from a learner started with init_policy"
    architecture, data = flatten_policy(student.policy)
    assert got[-1].version == 1 and got[-1].learner_updates == 0
    assert got[-1].architecture == architecture
    np.testing.assert_array_equal(np.asarray(got[-1].data, dtype=np.float32), data)
    procs.stop(learner)
    output = learner.stdout.read()
    assert "student.pt; critic warm-up of 500 updates" in output and "Traceback" not in output


def test_a_policy_that_does_not_fit_is_one_line(ros_env, tmp_path):
    _student(tmp_path / "wide.pt", [64, 64])
    proc = subprocess.run(_args(*FAST_PARAMS, f"run_dir:={tmp_path / 'run'}",
                                f"init_policy:={tmp_path / 'wide.pt'}"),
                          env=ros_env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("learner: the policy of ")
    assert "does not match this agent's" in lines[0] and "hidden" in lines[0]
    proc = subprocess.run(_args(*FAST_PARAMS, f"run_dir:={tmp_path / 'run2'}",
                                f"init_policy:={tmp_path / 'missing.pt'}"),
                          env=ros_env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "missing.pt does not exist" in proc.stderr
