"""The actor node against a live sim node, with this test as its learner: experience and episode
stats buffered while no learner listens, weights taken at once, weights of another architecture
rejected."""

import array
import re
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import torch

pytestmark = [pytest.mark.ros, pytest.mark.slow]

INSTALL = Path(__file__).resolve().parents[3] / "install"


def exe(package: str, name: str) -> str:
    return str(INSTALL / package / "lib" / package / name)


def short_episodes(folder: Path, max_steps: int = 30) -> Path:
    from hydrone_sim.config import default_params_path

    lines = [f"    max_steps: {max_steps}" if line.strip().startswith("max_steps:") else line
             for line in default_params_path().read_text().splitlines()]
    path = folder / "sim_short.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def unsent(log: Path) -> list[int]:
    """The actor's progress lines' counts of episode stats waiting for a learner."""
    return [int(n) for n in re.findall(r"(\d+) episode\(s\) unsent", log.read_text())]


def weights_message(version: int, hidden, truncate: bool = False):
    from hydrone_msgs.msg import PolicyWeights
    from pdsac_learner.policy import GaussianPolicy, flatten_policy

    torch.manual_seed(version)
    architecture, data = flatten_policy(GaussianPolicy(26, 3, hidden))
    msg = PolicyWeights(version=version, learner_updates=100 * version, architecture=architecture)
    flat = array.array("f")
    flat.frombytes(data[:-5].tobytes() if truncate else data.tobytes())
    msg.data = flat
    return msg


class FakeLearner:
    """This test's side of the learner domain: weights out, episodes and experience in."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from hydrone_msgs.msg import PolicyWeights
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = Node("fake_learner", context=self.context)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.weights = self.node.create_publisher(PolicyWeights, "/pdsac/policy", latched)
        self.episodes, self.batches = [], []
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def listen_to_episodes(self) -> None:
        from hydrone_msgs.msg import EpisodeStats

        self.node.create_subscription(EpisodeStats, "/pdsac/episodes", self.episodes.append,
                                      self.reliable)

    def listen_to_experience(self) -> None:
        from hydrone_msgs.msg import TransitionBatch

        self.node.create_subscription(TransitionBatch, "/pdsac/experience", self.batches.append,
                                      self.reliable)

    def versions_since(self, count: int) -> set[int]:
        return {int(m.policy_version) for m in self.episodes[count:]}

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=2.0)
        self.thread.join(timeout=2.0)
        self.node.destroy_node()
        self.context.try_shutdown()


def test_actor_buffers_takes_and_rejects_weights(procs, ros_env, ros_domain, tmp_path,
                                                 wait_for):
    sim_env = dict(ros_env, ROS_DOMAIN_ID=str(ros_domain + 1))
    config = short_episodes(tmp_path)
    procs.start([exe("hydrone_sim", "sim"), "--ros-args", "-p", "world:=env1"], env=sim_env,
                stdout=open(tmp_path / "sim.log", "w"))
    actor_log = tmp_path / "actor.log"
    actor = procs.start(
        [exe("pdsac_actor", "actor"), "--ros-args", "-p", "actor_id:=1", "-p", "role:=explore",
         "-p", f"learner_domain:={ros_domain}", "-p", f"sim_domain_base:={ros_domain}",
         "-p", "actor_hidden:=[16,16]", "-p", f"sim_config:={config}", "-p", "batch_size:=20",
         "-p", "step_timeout:=3.0", "-p", "log_every:=0.5"],
        env=ros_env, stdout=open(actor_log, "w"))
    learner = FakeLearner(ros_domain)
    try:
        # Nobody listens yet: after 3 episodes (> 20 transitions) their stats and the batches
        # wait in the actor's outboxes (its progress line counts the unsent episodes).
        wait_for(lambda: max(unsent(actor_log), default=0) >= 3, 90, what="3 episodes unsent")
        learner.listen_to_episodes()
        wait_for(lambda: len(learner.episodes) >= 3, 30, what="the 3 kept episodes")
        assert [m.episode for m in learner.episodes[:3]] == [0, 1, 2]  # none lost, in order
        assert all(m.policy_version == 0 and m.actor_id == 1 for m in learner.episodes)
        assert all(m.steps <= 30 and m.outcome in (1, 2, 3) for m in learner.episodes)
        learner.listen_to_experience()
        wait_for(lambda: len(learner.batches) >= 2, 30, what="experience batches")
        first = learner.batches[0]
        assert first.sequence == 0  # the outbox kept it while nobody listened
        assert (first.actor_id, first.obs_dim, first.act_dim, first.batch_size) == (1, 26, 3, 20)
        assert len(first.obs) == 20 * 26 and np.abs(np.frombuffer(first.actions, np.float32)).max() <= 1
        sequences = [m.sequence for m in learner.batches]
        assert sequences == list(range(len(sequences)))

        # Weights v1 fit: the actor switches at once (its next episodes report v1).
        learner.weights.publish(weights_message(1, [16, 16]))
        wait_for(lambda: 1 in learner.versions_since(0), 60, what="episodes with weights v1")
        wait_for(lambda: any(m.policy_version == 1 for m in learner.batches), 30,
                 what="experience made with weights v1")

        # v2 has another architecture and v3 too few values: both rejected, v1 stays.
        for bad in (weights_message(2, [32, 32]), weights_message(3, [16, 16], truncate=True)):
            learner.weights.publish(bad)
            time.sleep(1.0)
        seen = len(learner.episodes)
        wait_for(lambda: len(learner.episodes) >= seen + 3, 60, what="3 more episodes")
        assert learner.versions_since(seen) == {1}
        assert actor.poll() is None

        # A fitting v4 is taken again.
        learner.weights.publish(weights_message(4, [16, 16]))
        wait_for(lambda: 4 in learner.versions_since(seen), 60, what="episodes with v4")
    finally:
        learner.close()
    assert procs.stop(actor) == 0  # SIGINT: clean exit code, no abort
    log = actor_log.read_text()
    assert "rejected policy version 2" in log and "rejected policy version 3" in log
    assert "terminate called" not in log and "Traceback" not in log


def test_actor_refuses_a_sim_of_another_n_envs(procs, ros_env, ros_domain, tmp_path):
    """An explorer with n_envs 3 against a sim with n_envs 2: one line naming both, exit 2."""
    sim_env = dict(ros_env, ROS_DOMAIN_ID=str(ros_domain + 1))
    procs.start([exe("hydrone_sim", "sim"), "--ros-args", "-p", "world:=env1", "-p", "n_envs:=2"],
                env=sim_env, stdout=open(tmp_path / "sim.log", "w"))
    actor = procs.start(
        [exe("pdsac_actor", "actor"), "--ros-args", "-p", "actor_id:=1", "-p", "n_envs:=3",
         "-p", f"learner_domain:={ros_domain}", "-p", f"sim_domain_base:={ros_domain}",
         "-p", "actor_hidden:=[16,16]", "-p", "reset_timeout:=30.0"],
        env=ros_env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, err = actor.communicate(timeout=90)
    assert actor.returncode == 2, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("actor: sim refused the command batch") and "n_envs 2" in last, err
    assert "Traceback" not in err and "terminate called" not in err


def test_actor_refuses_a_sim_or_learner_of_another_world(procs, ros_env, ros_domain, tmp_path):
    """World given separately to sim, actor and learner: the actor asks both for their `world`
    parameter and stops with one line naming the two worlds (exit 2) when one differs."""
    sim_env = dict(ros_env, ROS_DOMAIN_ID=str(ros_domain + 1))
    sim = procs.start([exe("hydrone_sim", "sim"), "--ros-args", "-p", "world:=env2"],
                      env=sim_env, stdout=open(tmp_path / "sim.log", "w"))
    common = ["-p", "actor_id:=1", "-p", f"learner_domain:={ros_domain}",
              "-p", f"sim_domain_base:={ros_domain}", "-p", "actor_hidden:=[16,16]",
              "-p", "reset_timeout:=30.0"]
    actor = procs.start([exe("pdsac_actor", "actor"), "--ros-args", "-p", "world:=env1", *common],
                        env=ros_env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, err = actor.communicate(timeout=90)
    assert actor.returncode == 2, err
    assert err.strip().splitlines()[-1] == (
        f"actor: the sim on domain {ros_domain + 1} runs world 'env2', this actor 'env1': "
        "give both the same world"), err
    procs.stop(sim)

    # The sim agrees (env2), the learner does not (env3): refused once the learner answers.
    sim = procs.start([exe("hydrone_sim", "sim"), "--ros-args", "-p", "world:=env2"],
                      env=sim_env, stdout=open(tmp_path / "sim2.log", "w"))
    learner = procs.start([exe("pdsac_learner", "learner"), "--ros-args", "-p", "world:=env3",
                           "-p", f"run_dir:={tmp_path / 'run'}", "-p", "actor_hidden:=[16,16]",
                           "-p", "critic_hidden:=[16,16]"], env=ros_env,
                          stdout=open(tmp_path / "learner.log", "w"))
    actor = procs.start([exe("pdsac_actor", "actor"), "--ros-args", "-p", "world:=env2", *common],
                        env=ros_env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, err = actor.communicate(timeout=90)
    assert actor.returncode == 2, err
    assert err.strip().splitlines()[-1] == (
        "actor: the learner runs world 'env3', this actor 'env2': give both the same world"), err
    assert "Traceback" not in err
    procs.stop(learner)
    procs.stop(sim)
