"""Learner and actor on two "machines": separate network namespaces joined by a veth pair.

Discovery goes through ROS_STATIC_PEERS (the peer's veth address) and data over UDPv4 only
(FASTDDS_BUILTIN_TRANSPORTS), so experience and weights provably cross the veth link, as they
would cross a LAN between hosts (docs/multi_machine.md). Needs root and `ip netns`; skipped
with the reason otherwise. Only the addresses 10.203.0.1/.2 inside these namespaces are used.
"""

import os
import shutil
import subprocess

import pytest
from test_graph_common import FAST_PARAMS, executable, metrics, read_csv, short_episode_config

pytestmark = [pytest.mark.ros, pytest.mark.slow]

LEARNER_ADDR, ACTOR_ADDR = "10.203.0.1", "10.203.0.2"


def ip(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=10)


@pytest.fixture
def namespaces():
    """Two namespaces (learner, actor) with a veth pair 10.203.0.1 <-> 10.203.0.2."""
    if os.geteuid() != 0:
        pytest.skip("network namespaces need root")
    if shutil.which("ip") is None:
        pytest.skip("the `ip` command (iproute2) is not installed")
    tag = str(os.getpid() % 100000)
    learner_ns, actor_ns = f"hgl{tag}", f"hga{tag}"
    learner_if, actor_if = f"hgvl{tag}", f"hgva{tag}"
    made = ip("netns", "add", learner_ns)
    if made.returncode != 0:
        pytest.skip(f"cannot create a network namespace: {made.stderr.strip()}")
    try:
        steps = [("netns", "add", actor_ns),
                 ("link", "add", learner_if, "type", "veth", "peer", "name", actor_if),
                 ("link", "set", learner_if, "netns", learner_ns),
                 ("link", "set", actor_if, "netns", actor_ns),
                 ("-n", learner_ns, "addr", "add", f"{LEARNER_ADDR}/24", "dev", learner_if),
                 ("-n", actor_ns, "addr", "add", f"{ACTOR_ADDR}/24", "dev", actor_if),
                 ("-n", learner_ns, "link", "set", "lo", "up"),
                 ("-n", actor_ns, "link", "set", "lo", "up"),
                 ("-n", learner_ns, "link", "set", learner_if, "up"),
                 ("-n", actor_ns, "link", "set", actor_if, "up")]
        for step in steps:
            done = ip(*step)
            if done.returncode != 0:
                pytest.skip(f"cannot set up the veth pair (ip {' '.join(step)}): "
                            f"{done.stderr.strip()}")
        yield {"learner": learner_ns, "actor": actor_ns, "actor_if": actor_if}
    finally:
        ip("netns", "del", actor_ns)
        ip("netns", "del", learner_ns)


def rx_bytes(ns: str, interface: str) -> int:
    done = subprocess.run(["ip", "netns", "exec", ns, "cat",
                           f"/sys/class/net/{interface}/statistics/rx_bytes"],
                          capture_output=True, text=True, timeout=10)
    return int(done.stdout)


def test_experience_and_weights_cross_the_veth(namespaces, procs, ros_env, ros_domain,
                                               tmp_path, wait_for):
    def env(peer: str, domain: int) -> dict:
        return dict(ros_env, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET",
                    ROS_STATIC_PEERS=peer, FASTDDS_BUILTIN_TRANSPORTS="UDPv4")

    def in_ns(ns: str, args: list[str]) -> list[str]:
        return ["ip", "netns", "exec", ns, *args]

    run_dir = tmp_path / "run"
    config = short_episode_config(tmp_path)
    learner_args = [executable("pdsac_learner", "learner"), "--ros-args"]
    for param in (*FAST_PARAMS, f"run_dir:={run_dir}", "n_actors:=2", "min_replay:=100",
                  "max_updates:=1000000", f"sim_config:={config}"):
        learner_args += ["-p", param]
    logs = {name: open(tmp_path / f"{name}.log", "w") for name in ("learner", "sim", "actor")}
    procs.start(in_ns(namespaces["learner"], learner_args), env=env(ACTOR_ADDR, ros_domain),
                stdout=logs["learner"])
    procs.start(in_ns(namespaces["actor"], [executable("hydrone_sim", "sim"), "--ros-args",
                                             "-p", "world:=env1"]),
                env=env(LEARNER_ADDR, ros_domain + 1), stdout=logs["sim"])
    rx_before = rx_bytes(namespaces["actor"], namespaces["actor_if"])
    procs.start(in_ns(namespaces["actor"], [
        executable("pdsac_actor", "actor"), "--ros-args", "-p", "actor_id:=1",
        "-p", f"learner_domain:={ros_domain}", "-p", f"sim_domain_base:={ros_domain}",
        "-p", "actor_hidden:=[32,32]", "-p", f"sim_config:={config}"]),
        env=env(LEARNER_ADDR, ros_domain), stdout=logs["actor"])

    # Experience crossed: the learner's replay fills and it trains.
    wait_for(lambda: metrics(run_dir) and int(metrics(run_dir)[-1]["updates"]) >= 50, 150,
             what="50 updates on experience from the other namespace")
    # Weights crossed back: the actor's episodes (sent across too) carry learner versions.
    wait_for(lambda: any(int(r["policy_version"]) >= 1
                         for r in read_csv(run_dir / "episodes.csv")), 90,
             what="actor episodes played with the learner's weights")
    assert int(metrics(run_dir)[-1]["rejected_batches"]) == 0
    # ... and really over the link: the actor side received the weights traffic on its veth.
    assert rx_bytes(namespaces["actor"], namespaces["actor_if"]) - rx_before > 20_000
