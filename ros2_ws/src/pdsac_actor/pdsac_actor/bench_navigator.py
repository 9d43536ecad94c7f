"""Navigator latency benchmark: scan published -> cmd_vel received, and CPU per control step.

    python -m pdsac_actor.bench_navigator [--policy policy.onnx] [--steps 1000] [--rate 20]
        [--ros-domain D]          (make bench-navigator ARGS="...")

A navigator node runs as its own process (as on a robot) with an ONNX policy (default: the
paper's 3 x 256 network as the learner initialises it, exported by pdsac_learner.export). This
process plays the robot: every 1 / rate s it publishes a LaserScan (random ranges, all beyond
the collision range) and the Odometry of the same stamp, as the sim does, and waits for the
cmd_vel they cause. Printed as JSON:
    latency_ms     p50 / p99 / max of scan publish -> cmd_vel receipt in this process: the
                   navigator's scan received -> cmd_vel published plus both transports (an
                   upper bound of the node's own latency); goal: p99 < 5 ms
    core_step_ms   p50 / p99 of the ROS-free part alone (NavigationCore.on_scan + on_odom with
                   the same ONNX policy, in this process)
    cpu_ms_per_step  the navigator process's CPU time (user + system, /proc) over the
                   measured steps, divided by their number (its timer and spinning included)
The first 50 steps are warm-up. The goal is far away and max_steps huge, so no goal ends.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from hydrone_sim.ros_util import process_cpu_seconds, start_group, stop_group

WARMUP = 50
GOAL_P99_MS = 5.0


def _percentiles(values_s) -> dict:
    ms = np.asarray(values_s) * 1e3
    return {"p50": round(float(np.percentile(ms, 50)), 3),
            "p99": round(float(np.percentile(ms, 99)), 3), "max": round(float(ms.max()), 3)}


def default_policy(folder: Path) -> Path:
    import torch
    from pdsac_learner.checkpoint import save_checkpoint
    from pdsac_learner.config import load_config
    from pdsac_learner.export import export_policy
    from pdsac_learner.sac import Agent

    torch.manual_seed(0)
    agent = Agent(load_config("pdsac-p"), 26, 3)  # actor 3 x 256 (config/pdsac.yaml)
    ckpt = save_checkpoint(folder / "bench.pt", agent)
    return export_policy(ckpt, folder / "bench.onnx")[0]


def core_step_times(policy_path: Path, steps: int, rng) -> list[float]:
    from pdsac_actor.navigation_core import NavigationCore
    from pdsac_actor.onnx_policy import load_policy

    loaded = load_policy(policy_path)
    task = type(loaded.task)(None, dataclasses.replace(loaded.task.config, max_steps=10**9),
                             loaded.task.sim_config)  # no timeout during the run
    core = NavigationCore(task, loaded.policy, loaded.meta["observation"], 20.0)
    core.set_goal([100.0, 0.0, 2.5], 0.0)
    times = []
    position, quaternion = np.array([0.0, 0.0, 2.5]), np.array([0.0, 0.0, 0.0, 1.0])
    for k in range(steps + WARMUP):
        ranges = rng.uniform(1.0, 10.0, task.n_beams).astype(np.float32)
        t0 = time.perf_counter()
        core.on_scan(ranges, 0.2 * k, t0)
        out = core.on_odom(position, quaternion, 0.2 * k, t0)
        times.append(time.perf_counter() - t0)
        assert out.cmd is not None
    return times[WARMUP:]


def run(policy_path: Path, steps: int, rate: float, domain: int) -> dict:
    import rclpy
    from geometry_msgs.msg import PointStamped, Twist
    from nav_msgs.msg import Odometry
    from pdsac_learner.export import lidar_fan
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from sensor_msgs.msg import LaserScan

    from pdsac_actor.onnx_policy import load_policy

    meta = load_policy(policy_path).meta
    n_beams = meta["observation"]["n_beams"]
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), PYTHONUNBUFFERED="1")
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    log = tempfile.TemporaryFile("w+")
    nav = start_group(
        [sys.executable, "-m", "pdsac_actor.navigator_node", "--ros-args", "-r", "__ns:=/bench",
         "-p", f"policy:={policy_path}", "-p", f"control_rate:={float(rate)!r}",
         "-p", "max_steps:=1000000000", "-p", "stale_timeout:=5.0"], env, log)
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("bench_navigator", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    reliable = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
    scan_pub = node.create_publisher(LaserScan, "/bench/scan", qos_profile_sensor_data)
    odom_pub = node.create_publisher(Odometry, "/bench/odom", qos_profile_sensor_data)
    goal_pub = node.create_publisher(PointStamped, "/bench/goal", reliable)
    received: list[float] = []
    node.create_subscription(Twist, "/bench/cmd_vel",
                             lambda _: received.append(time.perf_counter()), reliable)
    scan, odom = LaserScan(), Odometry()
    scan.angle_min, scan.angle_increment = lidar_fan(n_beams, meta["observation"]["fov"])
    odom.header.frame_id, odom.pose.pose.position.z, odom.pose.pose.orientation.w = "odom", 2.5, 1.0
    rng = np.random.default_rng(0)
    latencies, cpu = [], [0.0, 0.0]

    def publish(k: int) -> float:
        stamp = 0.2 * k
        for msg in (scan, odom):
            msg.header.stamp.sec, msg.header.stamp.nanosec = int(stamp), int((stamp % 1) * 1e9)
        scan.ranges = rng.uniform(1.0, 10.0, n_beams).astype(np.float32).tolist()
        t = time.perf_counter()
        scan_pub.publish(scan)
        odom_pub.publish(odom)
        return t

    try:
        deadline = time.monotonic() + 60
        while goal_pub.get_subscription_count() == 0 or scan_pub.get_subscription_count() == 0:
            if nav.poll() is not None or time.monotonic() > deadline:
                log.seek(0)
                raise RuntimeError(f"the navigator did not start: {log.read().strip()[-300:]}")
            executor.spin_once(timeout_sec=0.05)
        goal = PointStamped()
        goal.header.frame_id, goal.point.x, goal.point.z = "odom", 100.0, 2.5
        goal_pub.publish(goal)
        period = 1.0 / rate
        next_at = time.perf_counter() + 0.5  # the goal arrives first
        for k in range(steps + WARMUP):
            while time.perf_counter() < next_at:
                executor.spin_once(timeout_sec=max(0.0, next_at - time.perf_counter()))
            if k == WARMUP:
                cpu[0] = process_cpu_seconds(nav.pid)
            before = len(received)
            sent = publish(k)
            next_at = sent + period
            while len(received) == before and time.perf_counter() < sent + period:
                executor.spin_once(timeout_sec=period)
            if k >= WARMUP:
                latencies.append(received[before] - sent if len(received) > before else math.inf)
        cpu[1] = process_cpu_seconds(nav.pid)
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        stop_group(nav)
        log.close()
    answered = [x for x in latencies if math.isfinite(x)]
    if not answered:
        raise RuntimeError("the navigator answered no scan with a cmd_vel")
    return {"latency_ms": _percentiles(answered), "missed": len(latencies) - len(answered),
            "cpu_ms_per_step": round((cpu[1] - cpu[0]) * 1e3 / steps, 3)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="bench_navigator", description=__doc__.split("\n")[0])
    parser.add_argument("--policy", default="", help="policy.onnx (default: a 3 x 256 policy)")
    parser.add_argument("--steps", type=int, default=1000, help="measured control steps")
    parser.add_argument("--rate", type=float, default=20.0, help="control steps per second")
    parser.add_argument("--ros-domain", type=int, default=-1, help="-1: a free one")
    args = parser.parse_args(argv)
    from hydrone_sim.ros_util import free_domain

    if args.steps < 1 or args.rate <= 0:
        print("bench_navigator: --steps must be >= 1 and --rate > 0", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="bench_navigator_") as tmp:
        policy = Path(args.policy) if args.policy else default_policy(Path(tmp))
        if not policy.is_file():
            print(f"bench_navigator: policy file {policy} does not exist", file=sys.stderr)
            return 2
        core = core_step_times(policy, args.steps, np.random.default_rng(1))
        domain = free_domain() if args.ros_domain < 0 else args.ros_domain
        try:
            result = run(policy, args.steps, args.rate, domain)
        except RuntimeError as err:
            print(f"bench_navigator: {' '.join(str(err).split())}", file=sys.stderr)
            return 2
    report = {"policy": args.policy or "3 x 256 (learner init)", "steps": args.steps,
              "rate_hz": args.rate, **result, "core_step_ms": _percentiles(core),
              "goal_p99_ms": GOAL_P99_MS,
              "p99_under_goal": result["latency_ms"]["p99"] < GOAL_P99_MS,
              "load_average_1min": round(os.getloadavg()[0], 2), "cpus": os.cpu_count()}
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
