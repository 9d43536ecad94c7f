"""Evaluation on the paper's protocol, in-process or through the ROS graph.

    python -m pdsac_learner.evaluate --checkpoint runs/NAME/checkpoints/ckpt_000030000.pt \
        --world env2 [--backend inprocess|ros] [--trials-per-target 25] [--targets FILE] \
        [--seed S] [--out DIR] [--bag] [--video] [--no-plot] [--label NAME] [--ros-domain D] \
        [--sim-param lidar_noise:=0.02 ...] [--config evaluate.yaml]
    ros2 run pdsac_learner evaluate --ros-args -p checkpoint:=runs/NAME/checkpoints/... \
        -p world:=env2 [-p backend:=ros] ...       (the parameters of config/evaluate.yaml)

Protocol (the paper's): the world's four fixed targets (or a targets file), trials_per_target
trials each (25: 100 in all), the deterministic policy (tanh of the Gaussian mean), the task's
reward with shaping forced off (200 arrival / -20 collision / 0), success = arrival. Every trial
starts at the world's start pose; trial i gets its own seed derived from --seed (reseeding the
sim's noise), so both back ends see the same noise and give the same results.

Back ends (one episode loop, `run_trial`, over the same hydrone_sim.task.NavTask code):
- inprocess: a hydrone_sim.physics.DroneSim in this process (fast). It is the very object the
  gym env and the sim node wrap, driven directly so that both back ends share this loop.
- ros: a hydrone_sim sim node started as a subprocess on a free ROS_DOMAIN_ID, driven in
  lockstep over /hydrone/reset, /hydrone/cmd_vel and /hydrone/{scan,odom,status} (and
  range/up, range/down with vertical rangefinders) by hydrone_sim.lockstep_client: what is
  evaluated is what runs on a robot.

Outputs in --out (default: <checkpoint folder>/eval): eval_<world>.json (summary + trials),
eval_<world>.csv (one row per trial), trajectories_<world>.npz, trajectories_<world>.png/.pdf
and, with --bag, bag_<world>/ (rosbag2, mcap: scan, odom, /tf, cmd_vel, goal, the room's
markers), with --video, video_<world>_target<i>.mp4 (pdsac_learner.video). All written
atomically.

Library API: Policy (protocol: obs -> action), as_policy, CheckpointPolicy, make_trials, InProcessSim,
RosSim, run_trial, evaluate, summarize, format_row, write_results, save_trajectories,
load_trajectories, EvaluationError.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
import yaml

from pdsac_learner.atomic import write_atomic
from pdsac_learner.csv_log import is_number

OUTCOMES = ("arrived", "collision", "timeout")


class EvaluationError(Exception):
    """Bad input or a failed back end; the message is the one line the user sees."""


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


# --- policies -------------------------------------------------------------------------------


@runtime_checkable
class Policy(Protocol):
    """Anything that maps one observation float32[obs_dim] to one action in [-1, 1]^act_dim."""

    def __call__(self, obs: np.ndarray) -> np.ndarray: ...


class CheckpointPolicy:
    """The deterministic policy (tanh of the mean) of a learner checkpoint."""

    def __init__(self, path: str | Path, obs_dim: int | None = None, act_dim: int = 3):
        from pdsac_learner.checkpoint import CheckpointError, load_checkpoint
        from pdsac_learner.policy import GaussianPolicy

        self.path = Path(path)
        try:
            payload = load_checkpoint(self.path)
        except CheckpointError as err:
            raise EvaluationError(_one_line(err)) from None
        try:
            arch = payload["architecture"]["policy"]
            self.policy = GaussianPolicy(arch["obs_dim"], arch["act_dim"], arch["hidden"],
                                         arch["log_std_min"], arch["log_std_max"])
        except (KeyError, TypeError, ValueError) as err:
            raise EvaluationError(
                f"checkpoint {self.path} has no usable policy architecture ({_one_line(err)})"
            ) from None
        if obs_dim is not None and (self.policy.obs_dim, self.policy.act_dim) != (obs_dim, act_dim):
            raise EvaluationError(
                f"checkpoint {self.path} has a policy for obs_dim {self.policy.obs_dim}, "
                f"act_dim {self.policy.act_dim}; this world's task needs obs_dim {obs_dim}, "
                f"act_dim {act_dim}"
            )
        try:
            self.policy.load_state_dict(payload["agent"]["policy"])
        except (KeyError, TypeError, RuntimeError) as err:
            raise EvaluationError(
                f"checkpoint {self.path} policy weights do not fit its architecture "
                f"({_one_line(err).split('. ')[0]})"
            ) from None
        self.policy.eval()
        self.config = payload.get("config", {})
        self.extra = payload.get("extra", {})
        self.updates = int(payload.get("agent", {}).get("updates", 0))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.policy.act(obs, deterministic=True)


def as_policy(obj) -> Policy:
    """A Policy from anything with `.act(obs, deterministic)` (GaussianPolicy, sac.Agent) used
    deterministically, or from a callable obs -> action as it is."""
    act = getattr(obj, "act", None)
    if callable(act):
        return lambda obs: act(obs, deterministic=True)
    if callable(obj):
        return obj
    raise EvaluationError(f"{type(obj).__name__} is neither a policy nor a callable")


# --- trials ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Trial:
    index: int
    target_index: int
    target: tuple[float, float, float]
    seed: int
    start: tuple[float, float, float] | None = None  # None: the world's start (the paper's)
    start_yaw: float = 0.0  # rad, with start

    def start_pose(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(position, quaternion xyzw) of the start, or None for the world's."""
        if self.start is None:
            return None
        from hydrone_sim.world import quaternion_from_rpy

        return np.array(self.start, dtype=np.float64), quaternion_from_rpy(0.0, 0.0,
                                                                           self.start_yaw)


def trial_seed(seed: int, index: int) -> int:
    """Seed of trial `index`: independent of the number of trials, the same in every back end."""
    return int(np.random.SeedSequence([int(seed), int(index)]).generate_state(1, np.uint32)[0])


def make_trials(targets: np.ndarray, trials_per_target: int, seed: int,
                starts: Sequence | None = None) -> list[Trial]:
    """trials_per_target trials per target, target by target, each with its own seed; starts
    (one (position, yaw) per target, the navigation protocol's) or the world's start."""
    targets = np.asarray(targets, dtype=np.float64).reshape(-1, 3)
    if starts is not None and len(starts) != len(targets):
        raise EvaluationError(f"{len(starts)} starts for {len(targets)} targets")
    trials = []
    for t, target in enumerate(targets):
        start, yaw = (None, 0.0) if starts is None else (
            tuple(float(v) for v in starts[t][0]), float(starts[t][1]))
        for _ in range(trials_per_target):
            i = len(trials)
            trials.append(Trial(i, t, tuple(float(v) for v in target), trial_seed(seed, i),
                                start, yaw))
    return trials


def load_targets(path: str | Path) -> np.ndarray:
    """Targets [[x, y, z], ...] from a YAML (a list, or {targets: [...]}) or CSV/text file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise EvaluationError(f"cannot read targets file {path}: {err.strerror}") from None
    try:
        if path.suffix.lower() in (".csv", ".txt"):
            rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
            if rows and not is_number(rows[0][0]):
                rows = rows[1:]  # a header line
            data = [[float(v) for v in row] for row in rows]
        else:
            data = yaml.safe_load(text)
            if isinstance(data, dict):
                data = data.get("targets", data.get("eval_targets"))
        targets = np.array(data, dtype=np.float64)
    except (ValueError, TypeError, yaml.YAMLError) as err:
        raise EvaluationError(f"targets file {path} is not a list of [x, y, z] "
                              f"({_one_line(err)[:80]})") from None
    if targets.ndim != 2 or targets.shape[1] != 3 or len(targets) == 0:
        raise EvaluationError(f"targets file {path} must hold at least one [x, y, z] target, "
                              f"got shape {list(targets.shape)}")
    if not np.isfinite(targets).all():
        raise EvaluationError(f"targets file {path} has NaN or infinite coordinates")
    return targets


# --- simulators -----------------------------------------------------------------------------


@dataclass
class Frame:
    """What the drone senses after a reset or a step (what scan + odom + status carry)."""

    ranges: np.ndarray  # float32[n_beams]
    position: np.ndarray  # float64[3]
    quaternion: np.ndarray  # float64[4] xyzw
    linear_velocity: np.ndarray  # float64[3], body frame
    angular_velocity: np.ndarray  # float64[3], body frame
    in_contact: bool
    stamp_ns: int  # simulated time


class InProcessSim:
    """The DroneSim of this process; reset reseeds its noise like the sim node's reset does."""

    def __init__(self, world, sim_config) -> None:
        from hydrone_sim.quiet_import import import_drone_sim

        self.sim = import_drone_sim()(world, sim_config)
        self.period_ns = round(sim_config.control_period * 1e9)
        self.stamp_ns = self.period_ns  # the sim node's clock after its start-up reset
        self.scan_geometry = {
            "angle_min": float(self.sim.angle_min), "angle_max": float(self.sim.angle_max),
            "angle_increment": float(self.sim.angle_increment),
            "range_min": float(sim_config.range_min), "range_max": float(sim_config.range_max),
            "scan_time": float(sim_config.control_period),
        }

    def _frame(self) -> Frame:
        self.stamp_ns += self.period_ns  # the sim node's clock: one period per reset and step
        position, quaternion = self.sim.pose
        linear, angular = self.sim.velocity
        return Frame(self.sim.ranges(), position, quaternion, linear, angular,
                     bool(self.sim.in_contact()), self.stamp_ns)

    def reset(self, trial: Trial) -> Frame:
        # The sim node's (and HydroneNavEnv's) reset(seed): a generator seeded with the seed
        # draws the seed of the sim's noise generator.
        self.sim.reseed_from(np.random.default_rng(trial.seed))
        self.sim.reset(trial.start_pose())
        return self._frame()

    def step(self, cmd: np.ndarray) -> Frame:
        self.sim.step(cmd)
        return self._frame()

    def close(self) -> None:
        self.sim.close()


def _ros_value(value) -> str:
    """A Python value as `-p key:=value` text (YAML: true/false, floats keep their point)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def _start_process(args: list[str], env: dict, log) -> subprocess.Popen:
    from hydrone_sim.ros_util import start_group

    return start_group(args, env, log)


class RosSim:
    """A hydrone_sim sim node in a subprocess on its own domain, driven in lockstep by the one
    client (hydrone_sim.lockstep_client.LockstepClient).

    start_process(args, env, log) -> Popen starts the node (default: its own session, output to
    log); tests pass their process-group fixture so nothing outlives them."""

    def __init__(self, world_arg: str, domain: int | None = None, timeout: float = 10.0,
                 log_path: str | Path | None = None, sim_params: dict | None = None,
                 start_process=_start_process, vertical: bool = False) -> None:
        from hydrone_sim.lockstep_client import LockstepClient, SimConnection
        from hydrone_sim.ros_util import free_domain

        try:
            self.domain = free_domain() if domain is None or domain < 0 else int(domain)
        except RuntimeError as err:
            raise EvaluationError(f"{err} (pass ros_domain / --ros-domain)") from None
        env = dict(os.environ, ROS_DOMAIN_ID=str(self.domain), PYTHONUNBUFFERED="1")
        env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        self._log = open(log_path, "w+") if log_path else tempfile.TemporaryFile("w+")
        args = [sys.executable, "-m", "hydrone_sim.sim_node", "--ros-args",
                "-p", f"world:={world_arg}", "-p", "stepping:=lockstep"]
        for key, value in (sim_params or {}).items():
            args += ["-p", f"{key}:={_ros_value(value)}"]
        self.proc = start_process(args, env, self._log)
        self.conn = SimConnection(self.domain, "pdsac_evaluate")
        self.client = LockstepClient(self.conn.node, self.conn.executor, vertical,
                                     step_timeout=timeout, reset_timeout=timeout)
        self.scan_geometry: dict[str, float] = {}
        try:
            self._wait(self.client.connected, 30.0, "the sim node to start")
        except BaseException:
            self.close()
            raise

    def _wait(self, ready, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not ready():
            if self.proc.poll() is not None:
                raise EvaluationError(f"the sim node exited (rc {self.proc.returncode}) "
                                      f"while waiting for {what}: {self._log_tail()}")
            if time.monotonic() > deadline:
                raise EvaluationError(f"timed out after {timeout:.0f} s waiting for {what} "
                                      f"(domain {self.domain})")
            self.client.spin_until(lambda: False, 0.05)

    def _log_tail(self) -> str:
        try:
            self._log.flush()
            self._log.seek(0)
            lines = [ln.strip() for ln in self._log.read().splitlines() if ln.strip()]
        except (OSError, io.UnsupportedOperation):
            return "(no log)"
        return lines[-1] if lines else "(no output)"

    def _frame(self, messages: tuple) -> Frame:
        from hydrone_sim.lockstep_client import frame_from_messages

        scan = messages[0]
        if not self.scan_geometry:
            self.scan_geometry = {
                "angle_min": scan.angle_min, "angle_max": scan.angle_max,
                "angle_increment": scan.angle_increment, "range_min": scan.range_min,
                "range_max": scan.range_max, "scan_time": scan.scan_time}
        f = frame_from_messages(messages)
        return Frame(f.ranges, f.position, f.quaternion, f.linear_velocity, f.angular_velocity,
                     f.in_contact, f.stamp_ns)

    def _call(self, what: str, call):
        from hydrone_sim.lockstep_client import SimUnavailable

        try:
            return call()
        except SimUnavailable as err:
            if self.proc.poll() is not None:
                raise EvaluationError(f"the sim node exited (rc {self.proc.returncode}): "
                                      f"{self._log_tail()}") from None
            raise EvaluationError(f"{what}: {err} (domain {self.domain})") from None

    def reset(self, trial: Trial) -> Frame:
        from hydrone_msgs.srv import ResetSim

        request = ResetSim.Request(use_goal=True, use_seed=True, seed=int(trial.seed))
        request.goal.x, request.goal.y, request.goal.z = trial.target
        start = trial.start_pose()
        if start is not None:
            request.use_start = True
            p, o = request.start.position, request.start.orientation
            p.x, p.y, p.z = start[0].tolist()
            o.x, o.y, o.z, o.w = start[1].tolist()
        response, messages = self._call("the sim's reply to reset",
                                        lambda: self.client.reset_messages(request))
        if messages is None:
            raise EvaluationError(f"the sim refused the reset of trial {trial.index}: "
                                  f"{response.message}")
        return self._frame(messages)

    def step(self, cmd: np.ndarray) -> Frame:
        return self._frame(self._call("a step of the sim",
                                      lambda: self.client.step_messages(cmd)))

    def close(self) -> None:
        from hydrone_sim.ros_util import stop_group

        try:
            self.conn.close()
        finally:
            stop_group(self.proc, timeout=5.0)
            self._log.close()


# --- the episode loop -----------------------------------------------------------------------


@dataclass
class TrialResult:
    trial: int
    target_index: int
    target_x: float
    target_y: float
    target_z: float
    seed: int
    outcome: str
    episode_return: float
    steps: int
    duration: float  # s of simulated time
    final_distance: float  # m


@dataclass
class Trajectory:
    """One evaluation episode, step 0 (after the reset) to the last step."""

    trial: int
    target_index: int
    goal: np.ndarray  # float64[3]
    outcome: str
    episode_return: float
    stamps_ns: np.ndarray  # int64[T + 1]
    positions: np.ndarray  # float64[T + 1, 3]
    quaternions: np.ndarray  # float64[T + 1, 4]
    linear_velocity: np.ndarray  # float64[T + 1, 3]
    angular_velocity: np.ndarray  # float64[T + 1, 3]
    ranges: np.ndarray  # float32[T + 1, n_beams]
    actions: np.ndarray  # float32[T, 3] in [-1, 1]
    cmds: np.ndarray  # float64[T, 3] (linear_x, angular_z, linear_z)
    scan_geometry: dict = field(default_factory=dict)


def run_trial(sim, task, policy: Policy, trial: Trial) -> tuple[TrialResult, Trajectory]:
    """One episode: reset to the world's start with the trial's goal and seed, then act until
    the task says the episode ended. Returns the accounting and the trajectory."""
    goal = np.asarray(trial.target, dtype=np.float64)
    frames = [sim.reset(trial)]
    prev_action = np.zeros(task.act_dim, dtype=np.float32)
    actions, cmds, total = [], [], 0.0
    step, result = 0, None
    while True:
        f = frames[-1]
        obs = task.observe(f.ranges, f.position, f.quaternion, goal, prev_action)
        action = np.clip(np.asarray(policy(obs), dtype=np.float32).reshape(task.act_dim), -1, 1)
        if not np.isfinite(action).all():
            raise EvaluationError(f"the policy returned a non-finite action in trial "
                                  f"{trial.index}: {action.tolist()}")
        cmd = np.asarray(task.action_to_cmd(action), dtype=np.float64)
        frames.append(sim.step(cmd))
        step += 1
        f = frames[-1]
        result = task.outcome(f.ranges, f.position, f.quaternion, goal, f.in_contact, step)
        total += float(result.reward)
        actions.append(action)
        cmds.append(cmd)
        prev_action = action
        if result.terminated or result.truncated:
            break
    period = (frames[-1].stamp_ns - frames[0].stamp_ns) / 1e9 / step
    final = float(np.linalg.norm(frames[-1].position - goal))
    res = TrialResult(trial.index, trial.target_index, *trial.target, trial.seed,
                      result.outcome, total, step, step * period, final)
    traj = Trajectory(
        trial.index, trial.target_index, goal, result.outcome, total,
        np.array([f.stamp_ns for f in frames], dtype=np.int64),
        np.array([f.position for f in frames]), np.array([f.quaternion for f in frames]),
        np.array([f.linear_velocity for f in frames]),
        np.array([f.angular_velocity for f in frames]),
        np.array([f.ranges for f in frames], dtype=np.float32),
        np.array(actions, dtype=np.float32), np.array(cmds),
        dict(getattr(sim, "scan_geometry", {})))
    return res, traj


@dataclass
class Evaluation:
    world: str
    backend: str
    seed: int
    trials_per_target: int
    targets: list
    results: list[TrialResult]
    trajectories: list[Trajectory]
    label: str = ""
    world_path: str = ""  # the world file evaluated in (for the bag's markers)

    @property
    def summary(self) -> dict:
        return summarize(self.results)


def _configs(world_arg: str, sim_params: dict | None = None):
    """(World, SimConfig, TaskConfig with shaping off) for a world name or file, with
    sim_params ({SimConfig field: value}) over config/sim.yaml."""
    from hydrone_sim.config import SIM_FIELDS, load_sim_params
    from hydrone_sim.world import WorldError, load_world

    # The world is the world argument; of the task only what shapes the observation may change
    # (a policy trained with the previous action in its input), never the protocol's reward.
    settable = [k for k in SIM_FIELDS if k != "world"] + ["include_prev_action"]
    unknown = sorted(set(sim_params or {}) - set(settable))
    if unknown:
        raise EvaluationError(f"unknown simulator setting {unknown[0]!r} (settings: "
                              f"{', '.join(settable)})")
    try:
        world = load_world(world_arg)
        overrides = {**(sim_params or {}), "world": str(world_arg), "shaping": 0.0}
        sim_cfg, task_cfg = load_sim_params(overrides=overrides)
    except (WorldError, ValueError) as err:
        raise EvaluationError(_one_line(err)) from None
    return world, sim_cfg, task_cfg


def make_task(world_arg: str, sim_params: dict | None = None):
    """The evaluation NavTask of a world (the paper's reward: shaping off)."""
    from hydrone_sim.task import NavTask

    world, sim_cfg, task_cfg = _configs(world_arg, sim_params)
    return NavTask(world, task_cfg, sim_cfg)


def evaluate(policy: Policy, world: str, backend: str = "inprocess",
             trials_per_target: int = 25, seed: int = 0, targets: np.ndarray | None = None,
             ros_domain: int | None = None, sim_timeout: float = 10.0, label: str = "",
             progress: bool = False, sim_log: str | Path | None = None,
             sim_params: dict | None = None, start_process=_start_process,
             starts: Sequence | None = None) -> Evaluation:
    """Runs the protocol and returns every trial's result and trajectory. sim_params
    ({SimConfig field: value}, e.g. noise) apply to both back ends alike, and so do starts
    (one (position, yaw) per target: pdsac_learner.evaluation.protocols)."""
    from hydrone_sim.task import NavTask

    if trials_per_target < 1:
        raise EvaluationError(f"trials_per_target must be >= 1, got {trials_per_target}")
    policy = as_policy(policy)
    world_obj, sim_cfg, task_cfg = _configs(world, sim_params)
    task = NavTask(world_obj, task_cfg, sim_cfg)
    targets = np.asarray(world_obj.eval_targets if targets is None else targets, dtype=np.float64)
    trials = make_trials(targets, trials_per_target, seed, starts)
    if backend == "inprocess":
        sim = InProcessSim(world_obj, sim_cfg)
    elif backend == "ros":
        world_arg = str(Path(world).resolve()) if world_obj.path.stem != world else world
        sim = RosSim(world_arg, ros_domain, sim_timeout, sim_log, sim_params, start_process,
                     vertical=sim_cfg.vertical_rangefinders)
    else:
        raise EvaluationError(f"unknown backend {backend!r} (use inprocess or ros)")
    results, trajectories = [], []
    try:
        for trial in trials:
            res, traj = run_trial(sim, task, policy, trial)
            results.append(res)
            trajectories.append(traj)
            if progress:
                print(f"\rtrial {trial.index + 1}/{len(trials)}: {res.outcome}", end="",
                      file=sys.stderr, flush=True)
    finally:
        if progress:
            print(file=sys.stderr)
        sim.close()
    return Evaluation(world_obj.name, backend, seed, trials_per_target, targets.tolist(),
                      results, trajectories, label, str(world_obj.path))


# --- accounting and output ------------------------------------------------------------------


def summarize(results: Sequence[TrialResult]) -> dict:
    """The paper's row: success rate %, mean and std (sample, ddof=1, like the paper's tables)
    of the episode reward; plus collision and timeout rates and mean time to goal (s)."""
    n = len(results)
    returns = np.array([r.episode_return for r in results], dtype=np.float64)
    counts = {o: sum(r.outcome == o for r in results) for o in OUTCOMES}
    arrived = [r.duration for r in results if r.outcome == "arrived"]
    return {
        "trials": n,
        "success_rate": 100.0 * counts["arrived"] / n if n else math.nan,
        "reward_mean": float(returns.mean()) if n else math.nan,
        "reward_std": float(returns.std(ddof=1)) if n > 1 else 0.0,
        "collision_rate": 100.0 * counts["collision"] / n if n else math.nan,
        "timeout_rate": 100.0 * counts["timeout"] / n if n else math.nan,
        "mean_time_to_goal": float(np.mean(arrived)) if arrived else math.nan,
        "arrived": counts["arrived"],
        "collisions": counts["collision"],
        "timeouts": counts["timeout"],
    }


ROW_HEADER = (f"{'method':<10} {'world':<6} {'trials':>6} {'success %':>9} "
              f"{'reward (mean +- std)':>22} {'collision %':>11} {'timeout %':>9} "
              f"{'time to goal s':>14}")


def format_row(summary: dict, label: str, world: str) -> str:
    ttg = summary["mean_time_to_goal"]
    reward = f"{summary['reward_mean']:.2f} +- {summary['reward_std']:.2f}"
    return (f"{label:<10} {world:<6} {summary['trials']:>6} {summary['success_rate']:>9.2f} "
            f"{reward:>22} {summary['collision_rate']:>11.2f} {summary['timeout_rate']:>9.2f} "
            f"{(f'{ttg:.1f}' if math.isfinite(ttg) else '-'):>14}")


def _json_safe(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    return value


def save_trajectories(path: Path, trajectories: Sequence[Trajectory]) -> None:
    """All trajectories in one npz: per-step arrays concatenated, `offsets` splits them."""
    lengths = [len(t.stamps_ns) for t in trajectories]
    arrays = {
        "offsets": np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        "trial": np.array([t.trial for t in trajectories], dtype=np.int64),
        "target_index": np.array([t.target_index for t in trajectories], dtype=np.int64),
        "goal": np.array([t.goal for t in trajectories]).reshape(-1, 3),
        "outcome": np.array([t.outcome for t in trajectories], dtype="U9"),
        "episode_return": np.array([t.episode_return for t in trajectories]),
        "scan_geometry": np.array(json.dumps(trajectories[0].scan_geometry if trajectories
                                             else {})),
    }
    for name in ("stamps_ns", "positions", "quaternions", "linear_velocity",
                 "angular_velocity", "ranges"):
        arrays[name] = np.concatenate([getattr(t, name) for t in trajectories])
    # actions/cmds have one row fewer per episode: pad each with a last row of NaN.
    for name in ("actions", "cmds"):
        arrays[name] = np.concatenate(
            [np.vstack([getattr(t, name), np.full((1, 3), np.nan)]) for t in trajectories])
    write_atomic(path, lambda f: np.savez_compressed(f, **arrays))


def load_trajectories(path: str | Path) -> list[Trajectory]:
    with np.load(path) as z:
        o = z["offsets"]
        geometry = json.loads(str(z["scan_geometry"]))
        out = []
        for i in range(len(z["trial"])):
            a, b = o[i], o[i + 1]
            out.append(Trajectory(
                int(z["trial"][i]), int(z["target_index"][i]), z["goal"][i],
                str(z["outcome"][i]), float(z["episode_return"][i]), z["stamps_ns"][a:b],
                z["positions"][a:b], z["quaternions"][a:b], z["linear_velocity"][a:b],
                z["angular_velocity"][a:b], z["ranges"][a:b], z["actions"][a:b - 1],
                z["cmds"][a:b - 1], geometry))
    return out


def write_results(ev: Evaluation, out_dir: str | Path, extra: dict | None = None,
                  stem: str | None = None) -> dict:
    """eval_<world>.json / .csv and trajectories_<world>.npz in out_dir; another stem (e.g.
    navigation_<world>) gives <stem>.json / .csv and trajectories_<stem>.npz. Returns the paths."""
    out = Path(out_dir)
    json_stem = stem or f"eval_{ev.world}"
    stem = json_stem.removeprefix("eval_")
    summary = ev.summary
    doc = {
        "label": ev.label, "world": ev.world, "backend": ev.backend, "seed": ev.seed,
        "trials_per_target": ev.trials_per_target, "targets": ev.targets,
        "summary": summary, "extra": extra or {},
        "trials": [asdict(r) for r in ev.results],
    }
    paths = {"json": out / f"{json_stem}.json", "csv": out / f"{json_stem}.csv",
             "trajectories": out / f"trajectories_{stem}.npz"}
    text = json.dumps(_json_safe(doc), indent=1)
    write_atomic(paths["json"], lambda f: f.write(text.encode()))
    buf = io.StringIO()
    names = list(asdict(ev.results[0]).keys()) if ev.results else []
    writer = csv.DictWriter(buf, fieldnames=names)
    writer.writeheader()
    for r in ev.results:
        writer.writerow(asdict(r))
    write_atomic(paths["csv"], lambda f: f.write(buf.getvalue().encode()))
    save_trajectories(paths["trajectories"], ev.trajectories)
    return paths


# --- command line ---------------------------------------------------------------------------

PARAMS = {  # name -> (type, description); defaults come from config/evaluate.yaml
    "checkpoint": (str, "learner checkpoint to evaluate"),
    "world": (str, "env1 | env2 | env3 | path to a world YAML"),
    "backend": (str, "inprocess | ros"),
    "trials_per_target": (int, "trials per target (the paper: 25)"),
    "targets": (str, "targets file (YAML or CSV); empty: the world's four"),
    "seed": (int, "seed the per-trial seeds derive from"),
    "out": (str, "output folder; empty: <checkpoint folder>/eval"),
    "bag": (bool, "also write a rosbag2 (mcap) of the episodes"),
    "plot": (bool, "also draw the trajectories (PNG + PDF)"),
    "video": (bool, "also render one MP4 per target (its first trial; pybullet, headless)"),
    "ros_domain": (int, "ros back end: the sim's ROS_DOMAIN_ID (-1: a free one)"),
    "sim_timeout": (float, "s to wait for the sim node's reply"),
    "sim_params": (str, "simulator settings for both back ends, 'key:=value key:=value'"),
    "protocol": (str, "paper (4 targets x trials_per_target) | navigation (100 episodes)"),
    "robustness": (bool, "lidar noise 0.02 m on the protocol's trials"),
    "episodes": (str, "navigation protocol: episode file; empty: the world's packaged one"),
}


def default_config_path() -> Path:
    """The installed share/pdsac_learner/config/evaluate.yaml, else the source tree's copy."""
    try:
        from ament_index_python.packages import get_package_share_directory

        installed = Path(get_package_share_directory("pdsac_learner")) / "config" / "evaluate.yaml"
        if installed.is_file():
            return installed
    except (ImportError, LookupError):
        pass
    return Path(__file__).resolve().parent.parent / "config" / "evaluate.yaml"


def load_defaults(path: str | Path | None = None) -> dict:
    path = Path(path) if path else default_config_path()
    try:
        params = yaml.safe_load(path.read_text())["/**"]["ros__parameters"]
    except OSError as err:
        raise EvaluationError(f"cannot read config {path}: {err.strerror}") from None
    except (yaml.YAMLError, TypeError, KeyError):
        raise EvaluationError(f"config {path} has no '/**: ros__parameters:' section") from None
    unknown = sorted(set(params) - set(PARAMS))
    if unknown:
        raise EvaluationError(f"config {path}: unknown parameter {unknown[0]!r}")
    missing = sorted(set(PARAMS) - set(params))
    if missing:
        raise EvaluationError(f"config {path}: missing parameter {missing[0]!r}")
    return dict(params)


def params_from_ros_args(argv: list[str]) -> dict:
    """Parameters given as `--ros-args -p name:=value` / `--params-file`, read by a ROS node
    that declares each with a descriptor (defaults from config/evaluate.yaml)."""
    from pdsac_learner.cli import ros_params

    docs = {name: doc for name, (_, doc) in PARAMS.items()}
    params = ros_params(argv, "evaluate", load_defaults(), docs, EvaluationError)
    params["label"] = ""
    return params


def params_from_cli(argv: list[str]) -> dict:
    parser = argparse.ArgumentParser(
        prog="evaluate", description="Evaluate a policy on the paper's protocol "
        "(4 fixed targets x 25 trials, deterministic policy, reward 200 / -20 / 0).")
    parser.add_argument("--config", help="parameter file (default: config/evaluate.yaml)")
    parser.add_argument("--checkpoint")
    parser.add_argument("--world")
    parser.add_argument("--backend", choices=("inprocess", "ros"))
    parser.add_argument("--trials-per-target", type=int)
    parser.add_argument("--targets")
    parser.add_argument("--seed", type=int)
    parser.add_argument("--out")
    parser.add_argument("--bag", action="store_true", default=None)
    parser.add_argument("--no-plot", dest="plot", action="store_false", default=None)
    parser.add_argument("--video", action="store_true", default=None)
    parser.add_argument("--ros-domain", type=int)
    parser.add_argument("--sim-timeout", type=float)
    parser.add_argument("--sim-param", action="append", default=[], metavar="KEY:=VALUE",
                        help="simulator setting (repeatable), e.g. lidar_noise:=0.02")
    parser.add_argument("--protocol", choices=("paper", "navigation"))
    parser.add_argument("--robustness", action="store_true", default=None,
                        help="lidar noise 0.02 m")
    parser.add_argument("--episodes", help="navigation protocol: episode file")
    parser.add_argument("--label", default="", help="method name in the printed row")
    args = parser.parse_args(argv)
    params = load_defaults(args.config)
    for name in PARAMS:
        value = getattr(args, name, None)  # sim_params: merged from --sim-param below
        if value is not None:
            params[name] = value
    if args.sim_param:
        params["sim_params"] = " ".join([params["sim_params"], *args.sim_param]).strip()
    params["label"] = args.label
    return params


def parse_sim_params(text: str) -> dict:
    """'key:=value key:=value' -> {key: value}, values parsed as YAML like `-p` does."""
    out = {}
    for item in text.split():
        key, sep, value = item.partition(":=")
        if not sep or not key:
            raise EvaluationError(f"simulator setting {item!r} is not KEY:=VALUE")
        try:
            out[key] = yaml.safe_load(value)
        except yaml.YAMLError:
            out[key] = value
    return out


def _protocol(params: dict, world_name: str, sim_params: dict, targets):
    """The protocol's trials and settings (pdsac_learner.evaluation.protocols)."""
    from pdsac_learner.evaluation.protocols import ProtocolError, protocol_spec

    try:
        return protocol_spec(params["protocol"], world_name, params["robustness"], sim_params,
                             targets, params["trials_per_target"], params["episodes"] or None)
    except ProtocolError as err:
        raise EvaluationError(_one_line(err)) from None


def run(params: dict) -> int:
    if not params["checkpoint"]:
        raise EvaluationError("no checkpoint given (--checkpoint PATH or -p checkpoint:=PATH)")
    checkpoint = Path(params["checkpoint"]).expanduser()
    sim_params = parse_sim_params(params["sim_params"])
    task = make_task(params["world"], sim_params)  # checks the world first: the cheaper mistake
    policy = CheckpointPolicy(checkpoint, task.obs_dim, task.act_dim)
    targets = load_targets(params["targets"]) if params["targets"] else None
    spec = _protocol(params, task.world.name, sim_params, targets)
    out = Path(params["out"]) if params["out"] else checkpoint.parent / "eval"
    label = params.get("label") or policy.config.get("method", "") or checkpoint.stem
    started = time.monotonic()
    ev = evaluate(policy, params["world"], params["backend"], spec.trials_per_target,
                  params["seed"], spec.targets, params["ros_domain"], params["sim_timeout"],
                  label=label, progress=sys.stderr.isatty(), sim_params=spec.sim_params,
                  starts=spec.starts)
    seconds = time.monotonic() - started
    steps = sum(r.steps for r in ev.results)
    stem = spec.stem.removeprefix("eval_")
    paths = write_results(ev, out, {"checkpoint": str(checkpoint), "updates": policy.updates,
                                    "world_arg": params["world"], "wall_seconds": seconds,
                                    "steps": steps, "protocol": spec.variant,
                                    "episodes": spec.episodes_file}, stem=spec.stem)
    if params["plot"]:
        from pdsac_learner.plots import plot_trajectories

        png, pdf = plot_trajectories({label: ev.trajectories}, params["world"],
                                     out / f"trajectories_{stem}")
        paths["figure"], paths["figure_pdf"] = png, pdf
    if params["bag"]:
        from hydrone_sim.world import load_world

        from pdsac_learner.bag import write_bag

        paths["bag"] = write_bag(out / f"bag_{ev.world}", ev.trajectories,
                                 world=load_world(ev.world_path or ev.world))
    if params["video"]:
        from pdsac_learner.video import write_videos

        world_obj, sim_cfg, task_cfg = _configs(params["world"], sim_params)
        for i, path in enumerate(write_videos(ev.trajectories, world_obj, sim_cfg, task_cfg,
                                              out, ev.world)):
            paths[f"video{i}"] = path
    print(ROW_HEADER)
    print(format_row(ev.summary, label, ev.world))
    print(f"{len(ev.results)} trials, {steps} steps in {seconds:.1f} s "
          f"({steps / max(seconds, 1e-9):.0f} steps/s, {ev.backend} back end)")
    for kind, path in paths.items():
        print(f"{kind}: {path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    from pdsac_learner.cli import run_main

    return run_main(sys.argv if argv is None else argv, "evaluate", run, params_from_ros_args,
                    params_from_cli, EvaluationError)


if __name__ == "__main__":
    sys.exit(main())
