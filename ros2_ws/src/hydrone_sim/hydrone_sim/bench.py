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
The client is hydrone_sim.lockstep_client, the one every ROS consumer uses.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np

from hydrone_sim.ros_util import process_cpu_seconds, start_group, stop_group

GOALS = {"in_process_env2_steps_per_s": 3000, "ros_lockstep_round_trips_per_s": 400}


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


def start_sim_node(world: str, domain: int, log, extra: list[str] = ()):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    args = [sys.executable, "-m", "hydrone_sim.sim_node", "--ros-args", "-p", f"world:={world}",
            "--log-level", "warn", *extra]
    return start_group(args, env, log)


def bench_ros_lockstep(world: str, seconds: float, domain: int) -> dict:
    """Round trips per second of a sim node in lockstep driven from this process."""
    from hydrone_sim.lockstep_client import LockstepClient, SimConnection, SimUnavailable

    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    with tempfile.TemporaryFile("w+") as log:
        proc = start_sim_node(world, domain, log)
        conn = SimConnection(domain, name="bench_sim_client")
        client = LockstepClient(conn.node, conn.executor, reset_timeout=30.0)
        try:
            up = client.spin_until(lambda: client.connected() or proc.poll() is not None, 30.0)
            if not up or proc.poll() is not None:
                log.seek(0)
                why = "exited" if proc.poll() is not None else "not discovered within 30 s"
                raise SimUnavailable(f"sim node {why}: {log.read().strip()[-300:]}")
            client.reset()
            rng = np.random.default_rng(0)
            for _ in range(50):  # warm-up
                client.step(rng.uniform(-0.25, 0.25, 3))
            times = []
            sim_cpu, client_cpu = process_cpu_seconds(proc.pid), time.process_time()
            start = time.perf_counter()
            deadline = start + seconds
            while True:
                t0 = time.perf_counter()
                if client.step_index >= 400:  # stay clear of the walls, as an actor would
                    client.reset()
                client.step(rng.uniform(-0.25, 0.25, 3))
                t1 = time.perf_counter()
                times.append(t1 - t0)
                if t1 >= deadline:
                    break
            elapsed = time.perf_counter() - start
            sim_cpu = process_cpu_seconds(proc.pid) - sim_cpu
            client_cpu = time.process_time() - client_cpu
        finally:
            conn.close()
            stop_group(proc)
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
    except (WorldError, RuntimeError) as exc:  # RuntimeError: SimUnavailable
        print(f"bench: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
