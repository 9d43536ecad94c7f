"""The short-lived node every graph verb uses, like ros2cli's DirectNode (there is no daemon).

Named `_ros2cli_<pid>` as ros2cli names its nodes (hidden: `ros2 node list` leaves it out
unless -a). ROS_DOMAIN_ID and ROS_AUTOMATIC_DISCOVERY_RANGE are honoured by rclpy.init().
Without a daemon that already knows the graph, discovery takes a moment: wait_for_graph spins
at least --spin-time seconds and then until the graph stops changing.
"""

from __future__ import annotations

import os
import signal
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.expand_topic_name import expand_topic_name
from rclpy.parameter import Parameter
from rclpy.validate_full_topic_name import validate_full_topic_name

from ros2lite.cli import DEFAULT_SPIN_TIME, CliError

NODE_NAME = f"_ros2cli_{os.getpid()}"
SETTLE_TIME = 0.3  # the graph must stay unchanged this long to count as discovered
MAX_EXTRA_WAIT = 3.0  # beyond --spin-time, however slow discovery is
# A process (python -m ros2lite) sets this: once its node is done, it has this many seconds to
# tear down and exit, or SIGALRM's default action ends it (no GIL needed). Fast DDS can hang in
# participant destruction (eProsima/Fast-DDS#235 and kin); a CLI must not hang after its
# output. None (ros2lite used as a library, e.g. in a test process): no alarm.
TEARDOWN_LIMIT_S: int | None = None


class GraphNode:
    """`with GraphNode(args) as node:` an rclpy node on the default context, shut down after."""

    def __init__(self, args=None, node_name: str | None = None) -> None:
        self.args = args
        self.node_name = node_name or NODE_NAME
        self.node = None

    def __enter__(self):
        rclpy.init()
        overrides = []
        if getattr(self.args, "use_sim_time", False):
            overrides = [Parameter("use_sim_time", value=True)]
        try:
            self.node = rclpy.create_node(self.node_name, start_parameter_services=False,
                                          enable_rosout=False, parameter_overrides=overrides)
        except Exception as error:  # e.g. an invalid --node-name
            rclpy.try_shutdown()
            reason = str(error).splitlines()[0].rstrip(":")
            raise CliError(f"Cannot create node '{self.node_name}': {reason}") from None
        return self.node

    def __exit__(self, exc_type, exc, tb):
        if TEARDOWN_LIMIT_S and signal.getsignal(signal.SIGALRM) is signal.SIG_DFL:
            sys.stdout.flush()
            sys.stderr.flush()
            signal.alarm(TEARDOWN_LIMIT_S)
        if self.node is not None:
            self.node.destroy_node()
        rclpy.try_shutdown()
        if exc_type is ExternalShutdownException:
            # rclpy's SIGINT handler shut the context down mid-spin: that is a Ctrl-C.
            raise KeyboardInterrupt from None
        return False


def spin_for(node, seconds: float) -> None:
    deadline = time.monotonic() + seconds
    while (left := deadline - time.monotonic()) > 0:
        rclpy.spin_once(node, timeout_sec=min(left, 0.05))


def _graph_snapshot(node, probe):
    topics = sorted((name, tuple(types)) for name, types in node.get_topic_names_and_types())
    return topics, sorted(node.get_node_names_and_namespaces()), probe() if probe else None


def sees_other_nodes(node) -> bool:
    return any(name != node.get_name() for name, _ in node.get_node_names_and_namespaces())


def wait_for_graph(node, spin_time: float = DEFAULT_SPIN_TIME, probe=None, want=None) -> None:
    """Spins spin_time s, then until want() holds (default: some other node is known) and the
    graph (topics, nodes, probe()) has not changed for SETTLE_TIME s; MAX_EXTRA_WAIT s more
    at most. On a busy machine discovery of a running node can take over a second."""
    want = want or (lambda: sees_other_nodes(node))
    spin_for(node, spin_time)
    deadline = time.monotonic() + MAX_EXTRA_WAIT
    snapshot, stable_since = _graph_snapshot(node, probe), time.monotonic()
    while time.monotonic() < deadline:
        if time.monotonic() - stable_since >= SETTLE_TIME and want():
            return
        spin_for(node, 0.05)
        current = _graph_snapshot(node, probe)
        if current != snapshot:
            snapshot, stable_since = current, time.monotonic()


def full_topic_name(node, topic: str) -> str:
    """A topic as the graph lists it ('scan' -> '/scan'); CliError when the name is invalid."""
    try:
        name = expand_topic_name(topic, node.get_name(), node.get_namespace())
        validate_full_topic_name(name)
    except Exception as error:  # rclpy raises several types, all meaning "bad name"
        raise CliError(f"Invalid topic name '{topic}': {error}") from None
    return name


def topic_types(node, topic: str) -> list[str]:
    for name, types in node.get_topic_names_and_types():
        if name == topic:
            return list(types)
    return []


def wait_for_publishers(node, topic: str, spin_time: float = DEFAULT_SPIN_TIME):
    """Blocks until the topic has a publisher; returns get_publishers_info_by_topic(topic).

    Says once, like ros2cli, when there is none after the first spin_time seconds.
    """
    deadline, warned = time.monotonic() + spin_time, False
    while True:
        info = node.get_publishers_info_by_topic(topic)
        if info:
            return info
        if not warned and time.monotonic() > deadline:
            print(f"WARNING: topic [{topic}] does not appear to be published yet")
            warned = True
        spin_for(node, 0.05)
