"""`make bench-sim`: how fast the simulator runs, in process and as a ROS 2 lockstep node.

    python -m hydrone_sim.bench [--seconds S] [--worlds env1 env2 env3] [--ros-world env2]
                                [--domain 99] [--no-ros]

Prints one JSON object:
- in_process_steps_per_s: gymnasium env steps per second for each world (random actions,
  resets included, this one process, so one core), and per CPU second of this process;
- ros_lockstep: round trips per second of one sim node (a subprocess on its own ROS domain)
  driven from this process: cmd_vel out, then that step's scan + odom + status back, with the
  median and 99th-percentile round-trip time and the CPU time per round trip of the sim node
  and of this client (on a loaded machine the rate drops, the CPU time much less).

Goals on the project's 2-core machine: >= 3,000 steps/s in env2, >= 400 round trips/s.
LockstepClient is also what the node's tests drive the sim with.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np
import rclpy
from geometry_msgs.msg import Twist
from hydrone_msgs.msg import SimStatus
from hydrone_msgs.srv import ResetSim
from nav_msgs.msg import Odometry
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import LaserScan

from hydrone_sim.sim_node import FastSpinner

LOCKSTEP_QOS = QoSProfile(
    depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE
)
MAX_PENDING = 256  # stamps of incomplete or untaken triples kept
SPIN_TIMEOUT = 0.05  # s, the longest a spin_until overshoots its deadline
GOALS = {"in_process_env2_steps_per_s": 3000, "ros_lockstep_round_trips_per_s": 400}


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class SimUnavailable(RuntimeError):
    """The sim node did not answer in time."""


class LockstepClient:
    """A ROS client of one sim node on its own context (domain): reset, then step by step.

    Each step publishes one cmd_vel and spins this client's executor until the scan, odom and
    status of the expected (episode, step) have all arrived; they are returned together.
    """

    def __init__(self, domain: int, name: str = "sim_client", qos: QoSProfile = LOCKSTEP_QOS):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node(name, context=self.context, start_parameter_services=False)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.triples: dict[int, list] = {}  # stamp -> [scan, odom, status]
        self.subscriptions = [
            self.node.create_subscription(msg_type, topic, self._store(slot), qos)
            for slot, (msg_type, topic) in enumerate(
                [
                    (LaserScan, "/hydrone/scan"),
                    (Odometry, "/hydrone/odom"),
                    (SimStatus, "/hydrone/status"),
                ]
            )
        ]
        self.cmd_pub = self.node.create_publisher(Twist, "/hydrone/cmd_vel", 10)
        self.reset_client = self.node.create_client(ResetSim, "/hydrone/reset")
        self.spinner = FastSpinner(self.node, self.executor, hot=self.subscriptions)
        self.episode = 0
        self.step_index = 0
        self.twist = Twist()

    def _store(self, slot: int):
        def store(msg) -> None:
            self.triples.setdefault(stamp_ns(msg.header.stamp), [None, None, None])[slot] = msg
            if len(self.triples) > MAX_PENDING:  # a real-time sim publishes unasked
                del self.triples[min(self.triples)]

        return store

    def spin_until(self, done, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while not done():
            if time.monotonic() >= deadline:
                return False
            self.spinner.spin_once(SPIN_TIMEOUT)
        return True

    def connected(self) -> bool:
        return (
            all(sub.get_publisher_count() > 0 for sub in self.subscriptions)
            and self.cmd_pub.get_subscription_count() > 0
            and self.reset_client.service_is_ready()
        )

    def wait_connected(self, timeout: float = 20.0) -> None:
        if not self.spin_until(self.connected, timeout):
            raise SimUnavailable(f"no sim node discovered within {timeout:.0f} s")

    def take_triple(self, episode: int, step: int) -> tuple | None:
        """The complete (scan, odom, status) of that episode and step, dropping older ones."""
        for key in sorted(self.triples):
            triple = self.triples[key]
            status = triple[2]
            if None in triple or status.episode != episode or status.step != step:
                continue
            for old in [k for k in self.triples if k <= key]:
                del self.triples[old]
            return tuple(triple)
        return None

    def wait_triple(self, episode: int, step: int, timeout: float) -> tuple:
        found: list = [None]

        def complete() -> bool:
            found[0] = self.take_triple(episode, step)
            return found[0] is not None

        if not self.spin_until(complete, timeout):
            raise SimUnavailable(f"no scan/odom/status of episode {episode} step {step}")
        return found[0]

    def reset(self, request: ResetSim.Request | None = None, timeout: float = 10.0):
        """Calls /hydrone/reset; returns (response, step-0 triple)."""
        future = self.reset_client.call_async(request or ResetSim.Request())
        if not self.spin_until(future.done, timeout):
            raise SimUnavailable("/hydrone/reset not answered")
        response = future.result()
        if not response.success:
            return response, None
        self.episode, self.step_index = response.episode, 0
        return response, self.wait_triple(self.episode, 0, timeout)

    def send(self, linear_x: float, angular_z: float = 0.0, linear_z: float = 0.0) -> None:
        self.twist.linear.x, self.twist.angular.z, self.twist.linear.z = (
            float(linear_x),
            float(angular_z),
            float(linear_z),
        )
        self.cmd_pub.publish(self.twist)

    def step(
        self, linear_x: float, angular_z: float = 0.0, linear_z: float = 0.0, timeout: float = 5.0
    ) -> tuple:
        self.send(linear_x, angular_z, linear_z)
        self.step_index += 1
        return self.wait_triple(self.episode, self.step_index, timeout)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def bench_in_process(
    world: str, seconds: float, seed: int = 0, n_envs: int = 1
) -> tuple[float, float]:
    """Env steps per wall-clock second and per CPU second, random actions, resets included;
    with n_envs, that many envs stepped in turn (the in-process twin of a batched sim)."""
    from hydrone_sim.env import HydroneNavEnv

    envs = [HydroneNavEnv(world=world) for _ in range(n_envs)]
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1.0, 1.0, size=(4096, 3)).astype(np.float32)
    for i, env in enumerate(envs):
        env.reset(seed=seed + 1000 * i)
    steps = rounds = 0
    clock_every = max(1, 256 // n_envs)  # read the clock every ~256 steps
    cpu = time.process_time()
    start = time.perf_counter()
    deadline = start + seconds
    while rounds % clock_every or time.perf_counter() < deadline:
        for env in envs:
            _, _, terminated, truncated, _ = env.step(actions[steps % len(actions)])
            if terminated or truncated:
                env.reset()
            steps += 1
        rounds += 1
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    for env in envs:
        env.close()
    return steps / wall, steps / cpu


def start_sim_node(world: str, domain: int, log_path: str, extra: list[str] = ()):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    args = [
        sys.executable,
        "-m",
        "hydrone_sim.sim_node",
        "--ros-args",
        "-p",
        f"world:={world}",
        "--log-level",
        "warn",
        *extra,
    ]
    with open(log_path, "w") as log:
        return subprocess.Popen(
            args, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
        )


def process_cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process, all threads (Linux /proc)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def stop_process(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def bench_ros_lockstep(world: str, seconds: float, domain: int) -> dict:
    """Round trips per second of a sim node in lockstep driven from this process."""
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    with tempfile.NamedTemporaryFile("r", suffix=".log", prefix="bench_sim_") as log:
        proc = start_sim_node(world, domain, log.name)
        client = LockstepClient(domain, name="bench_sim_client")
        try:
            up = client.spin_until(lambda: client.connected() or proc.poll() is not None, 30.0)
            if proc.poll() is not None:
                raise SimUnavailable(f"sim node exited: {log.read().strip()[-300:]}")
            if not up:
                raise SimUnavailable(f"sim node not discovered within 30 s: {log.read()[-300:]}")
            client.reset()
            rng = np.random.default_rng(0)
            for _ in range(50):  # warm-up
                client.step(*rng.uniform(-0.25, 0.25, 3))
            times = []
            sim_cpu, client_cpu = process_cpu_seconds(proc.pid), time.process_time()
            start = time.perf_counter()
            deadline = start + seconds
            while True:
                t0 = time.perf_counter()
                if client.step_index >= 400:  # stay clear of the walls, as an actor would
                    client.reset()
                client.step(*rng.uniform(-0.25, 0.25, 3))
                t1 = time.perf_counter()
                times.append(t1 - t0)
                if t1 >= deadline:
                    break
            elapsed = time.perf_counter() - start
            sim_cpu = process_cpu_seconds(proc.pid) - sim_cpu
            client_cpu = time.process_time() - client_cpu
        finally:
            client.close()
            stop_process(proc)
    times_ms = np.array(times) * 1e3
    return {
        "world": world,
        "round_trips": len(times),
        "round_trips_per_s": round(len(times) / elapsed, 1),
        "p50_ms": round(float(np.percentile(times_ms, 50)), 3),
        "p99_ms": round(float(np.percentile(times_ms, 99)), 3),
        # CPU time per round trip (all threads): what a loaded machine cannot hide.
        "sim_cpu_ms_per_step": round(1e3 * sim_cpu / len(times), 3),
        "client_cpu_ms_per_step": round(1e3 * client_cpu / len(times), 3),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m hydrone_sim.bench",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--seconds", type=float, default=5.0, help="per measurement")
    parser.add_argument("--worlds", nargs="+", default=["env1", "env2", "env3"])
    parser.add_argument("--ros-world", default="env2", help="world of the ROS lockstep bench")
    parser.add_argument(
        "--domain",
        type=int,
        default=99,
        help="ROS_DOMAIN_ID of the benchmarked sim node (0-232, keep it free)",
    )
    parser.add_argument("--no-ros", action="store_true", help="skip the ROS lockstep bench")
    args = parser.parse_args(argv)
    if args.seconds <= 0:
        parser.error("--seconds must be positive")
    if not 0 <= args.domain <= 232:
        parser.error("--domain must be in 0..232")

    from hydrone_sim.world import WorldError

    result = {
        "cpus": os.cpu_count(),
        "load_avg_1min": round(os.getloadavg()[0], 2),
        "seconds": args.seconds,
        "goals": GOALS,
    }
    try:
        rates = {world: bench_in_process(world, args.seconds) for world in args.worlds}
        result["in_process_steps_per_s"] = {w: round(r[0], 1) for w, r in rates.items()}
        result["in_process_steps_per_cpu_s"] = {w: round(r[1], 1) for w, r in rates.items()}
        if not args.no_ros:
            result["ros_lockstep"] = bench_ros_lockstep(args.ros_world, args.seconds, args.domain)
    except (WorldError, SimUnavailable) as exc:
        print(f"bench: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
