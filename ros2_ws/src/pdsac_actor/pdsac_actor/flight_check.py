"""Real-time flight check: the sim node stepping in real time, the navigator, and the world's
evaluation targets sent through the NavigateToPoint action one after another, next to the
lockstep in-process evaluation (pdsac_learner.evaluate) of the same policy on the same targets.

    python -m pdsac_actor.flight_check [--policy policy.onnx | ckpt.pt] [--world env1]
        [--real-time-factor 4] [--scenario clean|noisy|all] [--seed 0] [--json FILE]
        [--ros-domain D]

Without --policy it flies the hand-weighted steering policy (pdsac_actor.steering_policy),
saved as a checkpoint and exported to ONNX in a temporary folder. Scenarios: clean (the task's
settings) and noisy (lidar_noise 0.02 m, cmd_noise 0.1, response_lag 0.1 s), both applied to
the sim node and to the lockstep evaluation alike. Each target: /hydrone/reset to the world's
start with the target as the sim's goal and the evaluation's trial seed, then the action goal.
Prints a Markdown table (outcome and sensor-time flown per target, success) and, with --json,
writes every number. Exit status 0 when every flight ran (whatever the outcomes), 2 on bad
input or a failed process.

Library API: SCENARIOS, lockstep_outcomes(policy, world, targets, sim_params, seed),
fly_realtime(policy_path, world, targets, sim_params, real_time_factor, domain, seed,
start_process, log_dir) -> list[dict], markdown_table(report), FlightError.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCENARIOS = {"clean": {},
             "noisy": {"lidar_noise": 0.02, "cmd_noise": 0.1, "response_lag": 0.1}}


class FlightError(Exception):
    """Bad input or a process that failed (one line)."""


def _ros_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def lockstep_outcomes(policy, world: str, targets, sim_params: dict, seed: int) -> list[dict]:
    """One lockstep in-process trial per target (the evaluation protocol's seeds)."""
    from pdsac_learner.evaluate import evaluate

    ev = evaluate(policy, world, backend="inprocess", trials_per_target=1, seed=seed,
                  targets=targets, sim_params=sim_params)
    return [{"outcome": r.outcome, "time_flown": r.duration, "distance": r.final_distance,
             "steps": r.steps} for r in ev.results]


def _start(args, env, log_path: Path) -> subprocess.Popen:
    from hydrone_sim.ros_util import start_group

    return start_group(args, env, open(log_path, "w"))


def _tail(path: Path) -> str:
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    except OSError:
        return "(no log)"
    return lines[-1] if lines else "(no output)"


def fly_realtime(policy_path, world: str, targets, sim_params: dict, real_time_factor: float,
                 domain: int, seed: int = 0, start_process=_start, log_dir=None,
                 stale_timeout: float = 0.5) -> list[dict]:
    """Starts the sim (realtime) and the navigator on `domain`, flies every target through
    the action and returns one dict per target (outcome, time_flown, distance, wall_s)."""
    import rclpy
    from hydrone_msgs.srv import ResetSim
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.ros_util import call_resent
    from pdsac_learner.evaluate import trial_seed
    from rclpy.executors import SingleThreadedExecutor

    from pdsac_actor.goal_client import GoalClient, GoalError

    sim_cfg, task_cfg = load_sim_params(overrides={"world": world, **sim_params})
    log_dir = Path(log_dir or tempfile.mkdtemp(prefix="flight_check_"))
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), PYTHONUNBUFFERED="1")
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    sim_args = [sys.executable, "-m", "hydrone_sim.sim_node", "--ros-args", "-p",
                f"world:={world}", "-p", "stepping:=realtime", "-p",
                f"real_time_factor:={float(real_time_factor)!r}", "-p", f"seed:={seed}"]
    for key, value in sim_params.items():
        sim_args += ["-p", f"{key}:={_ros_value(value)}"]
    rate = real_time_factor / sim_cfg.control_period  # one command per simulated step
    nav_args = [sys.executable, "-m", "pdsac_actor.navigator_node", "--ros-args",
                "-r", "__ns:=/hydrone", "-r", "goal:=/clicked_point",  # the sim owns /hydrone/goal
                "-p", f"policy:={policy_path}", "-p", f"control_rate:={rate!r}",
                "-p", f"stale_timeout:={float(stale_timeout)!r}"]
    logs = {"sim": log_dir / "sim.log", "navigator": log_dir / "navigator.log"}
    procs = {"sim": start_process(sim_args, env, logs["sim"]),
             "navigator": start_process(nav_args, env, logs["navigator"])}
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("flight_check", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)

    def spin(timeout_s: float) -> None:
        for name, proc in procs.items():
            if proc.poll() is not None:
                raise FlightError(f"the {name} exited (rc {proc.returncode}): "
                                  f"{_tail(logs[name])}")
        executor.spin_once(timeout_sec=timeout_s)

    def wait(done, seconds: float) -> bool:
        deadline = time.monotonic() + seconds
        while not done():
            if time.monotonic() > deadline:
                return False
            spin(0.05)
        return True

    reset = node.create_client(ResetSim, "/hydrone/reset")

    def call_reset(request):
        """The reset, sent again while its answer is lost (ros_util.call_resent)."""
        response = call_resent(reset, request, wait, 30.0)
        if response is None:
            raise FlightError("timed out after 30 s waiting for the sim's reset")
        return response

    client = GoalClient(node, "/hydrone/navigate_to_point")
    episode_wall = task_cfg.max_steps * sim_cfg.control_period / real_time_factor
    results = []
    try:
        if not wait(reset.service_is_ready, 60):
            raise FlightError("the sim's /hydrone/reset did not appear within 60 s")
        for i, target in enumerate(targets):
            request = ResetSim.Request(use_start=False, use_goal=True, use_seed=True,
                                       seed=trial_seed(seed, i))
            request.goal.x, request.goal.y, request.goal.z = (float(v) for v in target)
            response = call_reset(request)
            if not response.success:
                raise FlightError(f"the sim refused the reset: {response.message}")
            end = time.monotonic() + 0.25  # the reset's scan reaches the navigator first
            while time.monotonic() < end:
                spin(0.02)
            started = time.monotonic()
            try:
                out = client.send(target, spin, timeout=3 * episode_wall + 30,
                                  server_timeout=60)
            except GoalError as err:
                raise FlightError(str(err)) from None
            results.append({"outcome": out.outcome, "time_flown": out.time_flown,
                            "distance": out.distance, "message": out.message,
                            "wall_s": time.monotonic() - started})
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        from hydrone_sim.ros_util import stop_group

        for proc in procs.values():
            stop_group(proc)
    return results


def markdown_table(report: dict) -> str:
    targets = report["targets"]
    head = "| scenario | mode | " + " | ".join(
        f"target {tuple(round(v, 2) for v in t)}" for t in targets) + " | success |"
    lines = [head, "|" + "---|" * (len(targets) + 3)]
    for name, run in report["scenarios"].items():
        for mode, label in (("lockstep", "lockstep, in-process"),
                            ("realtime", f"real time x{report['real_time_factor']:g}, ROS")):
            cells = [f"{r['outcome']} ({r['time_flown']:.1f} s)" for r in run[mode]]
            arrived = sum(r["outcome"] == "arrived" for r in run[mode])
            lines.append(f"| {name} | {label} | " + " | ".join(cells) +
                         f" | {arrived}/{len(cells)} |")
    return "\n".join(lines)


def _policy_files(args, folder: Path) -> Path:
    if args.policy:
        path = Path(args.policy).expanduser()
        if not path.is_file():
            raise FlightError(f"policy file {path} does not exist")
        return path
    from pdsac_learner.export import export_policy

    from pdsac_actor.steering_policy import save_steering_checkpoint

    ckpt = save_steering_checkpoint(folder / "steering.pt", args.world)
    return export_policy(ckpt, folder / "steering.onnx")[0]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="flight_check", description=__doc__.split("\n")[0])
    parser.add_argument("--policy", default="", help="policy.onnx or checkpoint (default: the "
                        "hand-weighted steering policy)")
    parser.add_argument("--world", default="env1")
    parser.add_argument("--real-time-factor", type=float, default=4.0)
    parser.add_argument("--scenario", choices=("clean", "noisy", "all"), default="all")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--ros-domain", type=int, default=-1, help="-1: a free one")
    parser.add_argument("--json", default="", help="also write the report here")
    args = parser.parse_args(argv)
    from hydrone_sim.ros_util import free_domain
    from pdsac_learner.atomic import write_text_atomic
    from pdsac_learner.evaluate import EvaluationError, make_task

    from pdsac_actor.onnx_policy import PolicyLoadError, load_policy

    names = list(SCENARIOS) if args.scenario == "all" else [args.scenario]
    try:
        if args.real_time_factor <= 0:
            raise FlightError("--real-time-factor must be > 0")
        targets = make_task(args.world).eval_targets.tolist()
        domain = free_domain() if args.ros_domain < 0 else args.ros_domain
        with tempfile.TemporaryDirectory(prefix="flight_check_") as tmp:
            policy_path = _policy_files(args, Path(tmp))
            policy = load_policy(policy_path).policy
            report = {"policy": str(args.policy or "hand-weighted steering policy"),
                      "world": args.world, "real_time_factor": args.real_time_factor,
                      "seed": args.seed, "targets": targets, "scenarios": {}}
            for name in names:
                params = SCENARIOS[name]
                lock = lockstep_outcomes(policy, args.world, targets, params, args.seed)
                real = fly_realtime(policy_path, args.world, targets, params,
                                    args.real_time_factor, domain, args.seed,
                                    log_dir=Path(tmp))
                report["scenarios"][name] = {
                    "sim_params": params, "lockstep": lock, "realtime": real,
                    "outcomes_match": [r["outcome"] for r in lock] ==
                                      [r["outcome"] for r in real]}
    except (FlightError, EvaluationError, PolicyLoadError) as err:
        print(f"flight_check: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    print(markdown_table(report))
    for name, run in report["scenarios"].items():
        print(f"{name}: real-time outcomes {'match' if run['outcomes_match'] else 'differ from'}"
              f" the lockstep evaluation")
    if args.json:
        write_text_atomic(args.json, json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
