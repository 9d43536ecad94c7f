"""`ros2` against live nodes, each test on its own ROS_DOMAIN_ID (conftest's ros_env)."""

from __future__ import annotations

import math
import re
import signal
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from ros2lite.test.ros2lite_helpers import ros2, ros2_command, ros2_until, start_node, tool_env
from ros2lite.test.ros2lite_test_nodes import scan_ranges

pytestmark = pytest.mark.ros

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
NOT_YET = "WARNING: topic [/hydrone/scan] does not appear to be published yet\n"


def f32_repr(x: float) -> str:
    return repr(float(np.float32(x)))


def expected_scan_tail() -> str:
    """The echoed LaserScan from angle_min on (the header stamp differs each time)."""
    ranges = "".join(f"- {'.inf' if math.isinf(r) else repr(r)}\n" for r in scan_ranges())
    return (f"angle_min: {f32_repr(-math.pi)}\nangle_max: {f32_repr(math.pi)}\n"
            f"angle_increment: {f32_repr(2 * math.pi / 23)}\ntime_increment: 0.0\n"
            f"scan_time: {f32_repr(1 / 20)}\nrange_min: 0.5\nrange_max: 10.0\n"
            f"ranges:\n{ranges}intensities: []\n---\n")


def test_echo_once_field_and_no_arr(procs, ros_env):
    start_node(procs, "scan_pub", "--node", "ros2lite_scanner", env=ros_env)
    # Three echoes at once (each waits for the publisher and adapts to its best-effort QoS).
    echoes = {name: procs.start(ros2_command("topic", "echo", "--once", "/hydrone/scan", *extra),
                                env=tool_env(ros_env))
              for name, extra in (("full", ()), ("field", ("--field", "ranges")),
                                  ("no_arr", ("--no-arr",)))}
    # Discovery can take over --spin-time on a busy machine: echo then says it waits.
    out = {name: proc.communicate(timeout=60)[0].removeprefix(NOT_YET)
           for name, proc in echoes.items()}
    assert all(proc.returncode == 0 for proc in echoes.values()), out

    full = out["full"]
    assert re.match(r"header:\n  stamp:\n    sec: \d+\n    nanosec: \d+\n"
                    r"  frame_id: base_link\n", full), full
    assert full.endswith(expected_scan_tail()), full
    assert full.count("- .inf\n") == 2 and full.count("---\n") == 1

    values = ", ".join("inf" if math.isinf(r) else repr(r) for r in scan_ranges())
    assert out["field"] == f"array('f', [{values}])\n---\n"

    assert "ranges: '<sequence type: float, length: 23>'\n" in out["no_arr"]
    assert "intensities: '<sequence type: float, length: 0>'\n" in out["no_arr"]
    assert "  frame_id: base_link\n" in out["no_arr"]


def test_echo_waits_for_the_topic_and_gets_latched_messages(procs, ros_env):
    # Started before any publisher: echo says so and waits.
    echo = procs.start(ros2_command("topic", "echo", "--once", "/hydrone/scan", "--field",
                                    "header.frame_id"), env=tool_env(ros_env))
    time.sleep(1.5)
    assert echo.poll() is None
    # One latched scan (reliable, transient local) published once: only a subscription that
    # adapted its durability to the publisher's receives it.
    start_node(procs, "scan_pub", "--qos", "latched", "--count", "1", env=ros_env)
    output = echo.communicate(timeout=60)[0]
    assert echo.returncode == 0
    assert output == NOT_YET + "base_link\n---\n"

    # And one started afterwards still gets that single message.
    late = ros2("topic", "echo", "--once", "/hydrone/scan", "--field", "header.frame_id",
                env=ros_env, timeout=60)
    assert (late.returncode, late.stdout.removeprefix(NOT_YET)) == (0, "base_link\n---\n")


def test_topic_list_info_type_and_node_list(procs, ros_env):
    start_node(procs, "scan_pub", "--node", "ros2lite_scanner", env=ros_env)
    checks = {  # command -> what its output must show once discovery is done
        ("topic", "list", "-t"): "/hydrone/scan",
        ("topic", "info", "-v", "/hydrone/scan"): "Node name: ros2lite_scanner",
        ("topic", "info", "/hydrone/scan"): "Publisher count: 1",
        ("topic", "type", "/hydrone/scan"): SCAN_TYPE,
        ("node", "list"): "/ros2lite_scanner",
        ("node", "list", "-a"): "/ros2lite_scanner",
    }
    with ThreadPoolExecutor(len(checks)) as pool:  # independent processes: run them at once
        futures = {args: pool.submit(ros2_until, *args, env=ros_env,
                                     until=lambda r, want=want: want in r.stdout)
                   for args, want in checks.items()}
        out = {args: future.result().stdout for args, future in futures.items()}

    assert f"/hydrone/scan [{SCAN_TYPE}]\n" in out[("topic", "list", "-t")]
    info = out[("topic", "info", "-v", "/hydrone/scan")]
    assert info.startswith(f"Type: {SCAN_TYPE}\n\nPublisher count: 1\n\n"
                           "Node name: ros2lite_scanner\nNode namespace: /\n"
                           f"Topic type: {SCAN_TYPE}\nTopic type hash: RIHS01_"), info
    assert "Endpoint type: PUBLISHER\nGID: " in info
    assert ("QoS profile:\n  Reliability: BEST_EFFORT\n  History (Depth): UNKNOWN\n"
            "  Durability: VOLATILE\n") in info
    assert info.endswith("Subscription count: 0\n\n")
    assert out[("topic", "info", "/hydrone/scan")] == \
        f"Type: {SCAN_TYPE}\nPublisher count: 1\nSubscription count: 0\n"
    assert out[("topic", "type", "/hydrone/scan")] == f"{SCAN_TYPE}\n"
    assert out[("node", "list")] == "/ros2lite_scanner\n"  # its own node is hidden
    # -a adds the hidden ros2cli nodes: its own and those of the other commands running now.
    every = out[("node", "list", "-a")].splitlines()
    assert every[-1] == "/ros2lite_scanner" and len(every) >= 2
    assert all(re.fullmatch(r"/_ros2cli_\d+", name) for name in every[:-1]), every

    unknown = ros2("topic", "info", "/no/such/topic", "--spin-time", "0.2", env=ros_env)
    assert (unknown.returncode, unknown.stderr) == (1, "Unknown topic '/no/such/topic'\n")


def test_hz_reports_the_publishing_rate(procs, ros_env):
    start_node(procs, "scan_pub", "--rate", "20", env=ros_env)
    hz = procs.start(ros2_command("topic", "hz", "/hydrone/scan"), env=tool_env(ros_env))
    deadline, output = time.monotonic() + 30, ""
    while output.count("average rate:") < 2 and time.monotonic() < deadline:
        output += hz.stdout.readline()
    assert procs.stop(hz, signal.SIGINT) == 2  # Ctrl-C: quiet, ros2cli's exit code
    output += hz.stdout.read()
    assert "Traceback" not in output
    # (No final newline required: the Ctrl-C may land between a report and its end of line.)
    reports = re.findall(r"average rate: ([\d.]+)\n\tmin: [\d.]+s max: [\d.]+s "
                         r"std dev: [\d.]+s window: (\d+)", output)
    assert len(reports) >= 2, output
    rate, window = float(reports[-1][0]), int(reports[-1][1])
    assert 14.0 <= rate <= 26.0, output
    assert window > 20


def test_pub_once_reaches_a_subscriber(procs, ros_env):
    listener = start_node(procs, "twist_sub", env=ros_env)
    result = ros2("topic", "pub", "--once", "/hydrone/cmd_vel", "geometry_msgs/msg/Twist",
                  "{linear: {x: 0.25}, angular: {z: -0.1}}", env=ros_env, timeout=60)
    assert result.returncode == 0, result.stderr
    assert "publisher: beginning loop\npublishing #1: geometry_msgs.msg.Twist(linear=" \
           "geometry_msgs.msg.Vector3(x=0.25, y=0.0, z=0.0), angular=geometry_msgs.msg." \
           "Vector3(x=0.0, y=0.0, z=-0.1))\n\n" in result.stdout
    assert listener.stdout.readline() == "received linear.x=0.25 angular.z=-0.1\n"


def test_other_domains_are_not_seen(procs, ros_env, ros_domain):
    other_env = dict(ros_env, ROS_DOMAIN_ID=str(ros_domain + 1))
    start_node(procs, "scan_pub", "--node", "other_domain_scanner", env=other_env)
    # Seen on its own domain (so the check below could fail)...
    seen = ros2_until("node", "list", env=other_env,
                      until=lambda r: "/other_domain_scanner" in r.stdout)
    assert "/other_domain_scanner" in seen.stdout
    # ...and not on ours.
    with ThreadPoolExecutor(2) as pool:
        topics = pool.submit(ros2, "topic", "list", "--spin-time", "1.5", env=ros_env)
        nodes = pool.submit(ros2, "node", "list", "--spin-time", "1.5", env=ros_env)
        assert "/hydrone/scan" not in topics.result().stdout
        assert nodes.result().stdout == ""


def test_a_teardown_that_hangs_ends_by_alarm_after_the_output(procs, ros_env):
    """`python -m ros2lite` gives its node 10 s to shut down (graph.TEARDOWN_LIMIT_S): here
    rclpy's shutdown never returns, as Fast DDS's participant destruction once did in CI."""
    import subprocess
    import sys

    start_node(procs, "scan_pub", "--node", "ros2lite_scanner", env=ros_env)
    info = f"Type: {SCAN_TYPE}\nPublisher count: 1\nSubscription count: 0\n"
    ros2_until("topic", "info", "/hydrone/scan", env=ros_env, until=lambda r: r.stdout == info)
    hang = ("import runpy, time, rclpy\n"
            "rclpy.try_shutdown = lambda *a, **k: time.sleep(3600)\n"
            "runpy.run_module('ros2lite', run_name='__main__')\n")
    started = time.monotonic()
    result = subprocess.run([sys.executable, "-c", hang, "topic", "info", "/hydrone/scan"],
                            env=tool_env(ros_env), capture_output=True, text=True, timeout=60)
    elapsed = time.monotonic() - started
    assert result.returncode == -signal.SIGALRM, (result.returncode, result.stderr)
    assert 10.0 <= elapsed < 30.0, elapsed
    assert result.stdout == info  # all of it, flushed before the teardown began
