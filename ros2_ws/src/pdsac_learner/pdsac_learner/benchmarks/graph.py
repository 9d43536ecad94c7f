"""`make bench-graph`: throughput of the distributed graph next to in-process baselines (JSON).

    python -m pdsac_learner.benchmarks.graph [--explorers 1 2 4] [--envs-per-actor 16] [--seconds 15]
                                        [--domain 60] [--world env1]

For each number K of exploring actors it starts the learner node and K sim + actor pairs (the
installed executables, as scripts/train.sh does, sims and actors at nice 19 in this session),
each pair running N = --envs-per-actor envs through the sim's batched lockstep (N = 1: the
single-env topics), and measures, from the learner's metrics.csv:
- collect: aggregate env steps/s reaching the replay while the learner does not train, next to
  K in-process processes each stepping N HydroneNavEnv in turn with random actions, run in the
  same way (the cores the graph's envs get when the learner idles); ratio = graph / in-process
  (issue goal >= 0.6 with 4 explorers). Also env steps per CPU second of the whole graph
  (learner, sims, actors) and of the in-process envs, and their ratio: on a machine shared with
  other work the wall-clock ratio is skewed (the graph's 2K processes get a larger share of a
  busy CPU than K in-process ones), the CPU-time ratio much less;
- train: learner updates/s with no replay-ratio limit while the K actors keep running, next to
  the bare update rate (Agent.update + PER sampling in this process, one torch thread, same
  settings as the node); ratio = graph / bare (issue goal >= 0.8), and the env steps/s then.
The learner settings are the node's (pdsac.yaml's tuned profile, method pdsac-p). Figures on a
machine shared with other work are noisy: the JSON records the load average before and after.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from pdsac_learner.csv_log import read_rows

GOALS = {"env_ratio_4_explorers": 0.6, "update_ratio_4_explorers": 0.8}
# The per-message rclpy cost is paid once per batch: with 4 explorers, env steps per CPU second
# were 0.50 of in-process with 8 envs each, 0.70 with 16 (goal 0.6); more costs memory (each env
# is a pybullet client of ~28 MB) for less and less.
DEFAULT_ENVS_PER_ACTOR = 16


def node_settings(method: str):
    """The learner node's settings (pdsac.yaml with the entry points' default profile)."""
    from pdsac_learner.config import DEFAULT_PROFILE, load_config

    return load_config(method, profile=DEFAULT_PROFILE)


def bare_update_rate(cfg, seconds: float, world: str = "env1") -> float:
    """Updates/s of Agent.update with replay sampling and priority updates, one thread, for
    the learner node's agent of `world` (its task's dimensions and mirror, as the node)."""
    import torch
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.generator import resolve_world
    from hydrone_sim.task import NavTask

    from pdsac_learner.replay import make_replay
    from pdsac_learner.sac import Agent

    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    sim_cfg, task_cfg = load_sim_params()
    task = NavTask(resolve_world(world), task_cfg, sim_cfg)
    obs_dim, act_dim = task.obs_dim, task.act_dim
    agent = Agent(cfg, obs_dim, act_dim, mirror=task.mirror())
    replay = make_replay(cfg.replace(replay_capacity=20_000), obs_dim, act_dim)
    n = 20_000
    replay.add(rng.uniform(0, 1, (n, obs_dim)).astype(np.float32),
               rng.uniform(-1, 1, (n, act_dim)).astype(np.float32),
               rng.choice([0.0, 200.0, -20.0], n, p=[0.98, 0.01, 0.01]).astype(np.float32),
               rng.uniform(0, 1, (n, obs_dim)).astype(np.float32),
               np.full(n, cfg.n_step, np.uint8), rng.uniform(size=n) < 0.02)

    def step() -> None:
        batch = replay.sample(cfg.batch_size)
        _, priorities = agent.update(batch)
        if replay.prioritized:
            replay.update_priorities(batch["indexes"], priorities)

    for _ in range(10):
        step()
    done, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        step()
        done += 1
    return done / (time.perf_counter() - start)


def _env_worker(args: tuple) -> tuple[float, float]:
    world, seconds, seed, n_envs = args
    from hydrone_sim.bench import bench_in_process

    return bench_in_process(world, seconds, seed, n_envs)


def in_process_env_rate(n_procs: int, n_envs: int, world: str,
                        seconds: float) -> tuple[float, float]:
    """Aggregate random-action steps/s of n_procs processes of n_envs HydroneNavEnv each, and
    their steps per CPU second."""
    with multiprocessing.get_context("spawn").Pool(n_procs, initializer=os.nice,
                                                  initargs=(19,)) as pool:
        jobs = [(world, seconds, i, n_envs) for i in range(n_procs)]
        rates = pool.map(_env_worker, jobs)
    steps = [wall * seconds for wall, _ in rates]
    cpu = sum(n / per_cpu for n, (_, per_cpu) in zip(steps, rates, strict=True))
    return float(sum(wall for wall, _ in rates)), sum(steps) / cpu


def executable(package: str, name: str) -> list[str]:
    root = Path(__file__).resolve().parents[3] / "install"
    installed = root / package / "lib" / package / name
    if installed.exists():
        return [str(installed)]
    if shutil.which("ros2"):
        return ["ros2", "run", package, name]
    raise SystemExit(f"bench_graph: {package} {name} is not built; run 'make setup'")


class Graph:
    """A learner and K sim + actor pairs, each in its own process group of this session."""

    def __init__(self, n_explorers: int, world: str, domain: int, run_dir: Path,
                 learner_params: list[str], envs_per_actor: int = 1) -> None:
        self.run_dir, self.procs = run_dir, []
        env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")
        logs = run_dir / "logs"
        logs.mkdir(parents=True, exist_ok=True)
        params = [f"world:={world}", f"run_dir:={run_dir}", f"n_actors:={n_explorers + 1}",
                  "log_every:=1.0", "torch_threads:=1", "final_eval_episodes:=0",
                  *learner_params]
        self._start(executable("pdsac_learner", "learner") + _ros_args(params),
                    dict(env, ROS_DOMAIN_ID=str(domain)), logs / "learner.log")
        for i in range(1, n_explorers + 1):
            self._start(["nice", "-n", "19", *executable("hydrone_sim", "sim"),
                         *_ros_args([f"world:={world}", f"n_envs:={envs_per_actor}"])],
                        dict(env, ROS_DOMAIN_ID=str(domain + i)), logs / f"sim{i}.log")
            self._start(["nice", "-n", "19", *executable("pdsac_actor", "actor"),
                         *_ros_args([f"actor_id:={i}", f"world:={world}",
                                     f"learner_domain:={domain}",
                                     f"sim_domain_base:={domain}", "log_every:=1000.0",
                                     f"n_envs:={envs_per_actor}"])],
                        dict(env, ROS_DOMAIN_ID=str(domain)), logs / f"actor{i}.log")

    def _start(self, args: list[str], env: dict, log: Path) -> None:
        from hydrone_sim.ros_util import start_group

        with log.open("w") as out:
            self.procs.append(start_group(args, env, out))

    def rows(self) -> list[dict]:
        return read_rows(self.run_dir / "metrics.csv")

    def _poll(self, find, timeout: float, what: str):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            found = find(self.rows())
            if found is not None:
                return found
            if any(p.poll() is not None for p in self.procs):
                raise RuntimeError(f"a graph process died; see {self.run_dir / 'logs'}")
            time.sleep(0.5)
        raise RuntimeError(f"no {what} within {timeout:.0f} s; see {self.run_dir / 'logs'}")

    def first_time(self, key: str, timeout: float) -> float:
        """wall_time of the first metrics row where column `key` is above 0."""
        return self._poll(lambda rows: next((float(r["wall_time"]) for r in rows
                                             if float(r[key]) > 0), None), timeout, key)

    def rate(self, key: str, since: float, seconds: float, timeout: float) -> float:
        """Growth per second of column `key` over `seconds`, from the first row after since."""
        def find(rows):
            window = [r for r in rows if float(r["wall_time"]) >= since]
            if window and float(window[-1]["wall_time"]) - float(
                    window[0]["wall_time"]) >= seconds:
                first, last = window[0], window[-1]
                dt = float(last["wall_time"]) - float(first["wall_time"])
                return (float(last[key]) - float(first[key])) / dt
            return None
        return self._poll(find, timeout, f"{key} rate")

    def cpu_seconds(self) -> float:
        """User + system CPU time so far of every live process of the graph."""
        from hydrone_sim.ros_util import process_cpu_seconds

        total = 0.0
        for proc in self.procs:
            try:
                total += process_cpu_seconds(proc.pid)
            except OSError:  # gone meanwhile
                pass
        return total

    def stop(self) -> None:
        from hydrone_sim.ros_util import signal_group, stop_group

        for proc in reversed(self.procs):  # all at once, then each waited for
            signal_group(proc, signal.SIGINT)
        for proc in self.procs:
            stop_group(proc, timeout=15.0)


def _ros_args(params: list[str]) -> list[str]:
    out = ["--ros-args"]
    for param in params:
        out += ["-p", param]
    return out


def graph_phase(phase: str, n_explorers: int, args, scratch: Path) -> dict:
    run_dir = scratch / f"{phase}-{n_explorers}"
    if phase == "collect":  # the learner ingests only
        params = ["min_replay:=1000000000", "max_updates:=1000000"]
    else:  # no replay-ratio limit once 2,000 transitions are in
        params = ["min_replay:=2000", "replay_ratio:=1000.0", "max_updates:=1000000"]
    graph = Graph(n_explorers, args.world, args.domain, run_dir, params, args.envs_per_actor)
    try:
        if phase == "collect":
            since = graph.first_time("env_steps", args.timeout) + args.warmup
            time.sleep(max(0.0, since - time.time()))  # metrics' wall_time is time.time()
            cpu0, t0 = graph.cpu_seconds(), time.monotonic()
            steps = graph.rate("env_steps", since, args.seconds, args.timeout)
            cpu_per_s = (graph.cpu_seconds() - cpu0) / (time.monotonic() - t0)
            return {"env_steps_per_s": round(steps, 1),
                    "graph_cpu_cores": round(cpu_per_s, 2),
                    "env_steps_per_cpu_s": round(steps / cpu_per_s, 1)}
        since = graph.first_time("updates", args.timeout) + args.warmup
        updates = graph.rate("updates", since, args.seconds, args.timeout)
        steps = graph.rate("env_steps", since, args.seconds, args.timeout)
        return {"updates_per_s": round(updates, 2), "env_steps_per_s": round(steps, 1)}
    finally:
        graph.stop()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="bench_graph", description=__doc__.splitlines()[0])
    parser.add_argument("--explorers", type=int, nargs="+", default=[1, 2, 4])
    parser.add_argument("--envs-per-actor", type=int, default=DEFAULT_ENVS_PER_ACTOR,
                        help="envs each sim + actor pair steps at once (batched lockstep)")
    parser.add_argument("--seconds", type=float, default=15.0, help="measurement window")
    parser.add_argument("--warmup", type=float, default=3.0, help="s skipped after start")
    parser.add_argument("--timeout", type=float, default=180.0)
    parser.add_argument("--domain", type=int, default=60, help="learner domain; sims above it")
    parser.add_argument("--world", default="env1")
    parser.add_argument("--method", default="pdsac-p")
    args = parser.parse_args(argv)
    if min(args.explorers) < 1 or not 0 <= args.domain <= 232 - max(args.explorers):
        parser.error("explorers must be >= 1 and domain + explorers <= 232")
    if args.envs_per_actor < 1:
        parser.error(f"--envs-per-actor must be >= 1, got {args.envs_per_actor}")

    load_before = os.getloadavg()[0]
    cfg = node_settings(args.method)
    result: dict = {
        "machine": {"cpus": os.cpu_count(), "load_avg_1min_before": round(load_before, 2)},
        "settings": {"method": args.method, "world": args.world, "critic": cfg.critic,
                     "hidden": cfg.critic_hidden, "batch_size": cfg.batch_size,
                     "torch_threads": 1, "seconds": args.seconds,
                     "envs_per_actor": args.envs_per_actor},
        "bare_updates_per_s": round(bare_update_rate(cfg, args.seconds, args.world), 2),
        "explorers": {},
    }
    scratch = Path(tempfile.mkdtemp(prefix="bench_graph_"))
    try:
        for k in args.explorers:
            wall, per_cpu = in_process_env_rate(k, args.envs_per_actor, args.world, args.seconds)
            entry = {"envs": k * args.envs_per_actor, "in_process_env_steps_per_s": round(wall, 1),
                     "in_process_env_steps_per_cpu_s": round(per_cpu, 1)}
            entry["collect"] = graph_phase("collect", k, args, scratch)
            entry["train"] = graph_phase("train", k, args, scratch)
            entry["env_ratio"] = round(entry["collect"]["env_steps_per_s"]
                                       / entry["in_process_env_steps_per_s"], 3)
            entry["env_cpu_ratio"] = round(entry["collect"]["env_steps_per_cpu_s"]
                                           / entry["in_process_env_steps_per_cpu_s"], 3)
            entry["update_ratio"] = round(entry["train"]["updates_per_s"]
                                          / result["bare_updates_per_s"], 3)
            result["explorers"][str(k)] = entry
            print(f"bench_graph: {k} explorer(s): {json.dumps(entry)}", file=sys.stderr)
    except RuntimeError as err:
        print(f"bench_graph: {err}", file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    result["machine"]["load_avg_1min_after"] = round(os.getloadavg()[0], 2)
    if "4" in result["explorers"]:
        four = result["explorers"]["4"]
        result["goals"] = {
            "env_ratio_4_explorers": {"goal": GOALS["env_ratio_4_explorers"],
                                      "value": four["env_ratio"],
                                      "met": four["env_ratio"] >= GOALS["env_ratio_4_explorers"]},
            "update_ratio_4_explorers": {
                "goal": GOALS["update_ratio_4_explorers"], "value": four["update_ratio"],
                "met": four["update_ratio"] >= GOALS["update_ratio_4_explorers"]},
        }
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
