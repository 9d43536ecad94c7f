"""The episode loop shared by both back ends, the evaluation of a policy on a protocol, and
its accounting (the paper's row).

    run_trial(sim, task, policy, trial) -> (TrialResult, Trajectory)
    evaluate(policy, world, backend="inprocess", ...) -> Evaluation
    summarize(results) -> dict, format_row(summary, label, world), ROW_HEADER
    make_task(world, sim_params), world_configs(world, sim_params) -> (World, SimConfig, TaskConfig)
    training_settings(checkpoint, sim_config="", echo=None) -> dict: what an evaluation repeats
        of the checkpoint's run (its sim_params.yaml), told to echo (stderr) where not default
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pdsac_learner.evaluation.backends import InProcessSim, RosSim, start_sim_process
from pdsac_learner.evaluation.policies import Policy, as_policy
from pdsac_learner.evaluation.trials import EvaluationError, Trial, make_trials, one_line

OUTCOMES = ("arrived", "collision", "timeout")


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
    collision_cause: str = ""  # a collision's: altitude, scan or contact (NavTask.collision_cause)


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
    the task says the episode ended. Returns the accounting and the trajectory. A privileged
    policy (one with see_frame, evaluation.expert) is shown each frame, the goal and the task
    before it acts; every other policy sees the observation alone. A policy with reset() (a
    recurrent one) is reset first."""
    goal = np.asarray(trial.target, dtype=np.float64)
    see_frame = getattr(policy, "see_frame", None)
    if callable(getattr(policy, "reset", None)):
        policy.reset()
    frames = [sim.reset(trial)]
    prev_action = np.zeros(task.act_dim, dtype=np.float32)
    actions, cmds, total = [], [], 0.0
    step, result, obs = 0, None, None
    while True:
        f = frames[-1]
        obs = task.observe(f.ranges, f.position, f.quaternion, goal, prev_action, obs)
        if see_frame is not None:
            see_frame(f, goal, task)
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
    cause = (task.collision_cause(f.ranges, f.position, f.in_contact)
             if result.outcome == "collision" else "")
    res = TrialResult(trial.index, trial.target_index, *trial.target, trial.seed,
                      result.outcome, total, step, step * period, final, cause)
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


def world_configs(world_arg: str, sim_params: dict | None = None):
    """(World, SimConfig, TaskConfig with shaping off) for a world name or file, with
    sim_params ({SimConfig field: value}) over config/sim.yaml."""
    from hydrone_sim.config import EVALUATION_FIELDS, load_sim_params
    from hydrone_sim.world import WorldError, load_world

    # The world is the world argument; of the task only what shapes the observation may change
    # (a policy trained with the previous action or the altitude in its input), never the
    # protocol's reward.
    unknown = sorted(set(sim_params or {}) - set(EVALUATION_FIELDS))
    if unknown:
        raise EvaluationError(f"unknown simulator setting {unknown[0]!r} (settings: "
                              f"{', '.join(EVALUATION_FIELDS)})")
    try:
        world = load_world(world_arg)
        overrides = {**(sim_params or {}), "world": str(world_arg), "shaping": 0.0,
                     "clearance_penalty": 0.0}
        sim_cfg, task_cfg = load_sim_params(overrides=overrides)
    except (WorldError, ValueError) as err:
        raise EvaluationError(one_line(err)) from None
    return world, sim_cfg, task_cfg


def parse_sim_params(text: str | Sequence[str]) -> dict:
    """'key:=value key:=value' (or a list of such items) -> {key: value}, values parsed as
    YAML like `-p` does."""
    import yaml

    out = {}
    for item in (text.split() if isinstance(text, str) else text):
        key, sep, value = item.partition(":=")
        if not sep or not key:
            raise EvaluationError(f"simulator setting {item!r} is not KEY:=VALUE")
        try:
            out[key] = yaml.safe_load(value)
        except yaml.YAMLError:
            out[key] = value
    return out


def training_settings(checkpoint: str | Path, sim_config: str | Path | None = "",
                      echo=None) -> dict:
    """What an evaluation repeats of the checkpoint's run (pdsac_learner.run_dir.run_settings:
    its drone, sensors, control limits and observation, RUN_FIELDS), from sim_config or else the
    run's sim_params.yaml; {} for a run without one. The values that differ from config/sim.yaml
    are told to echo (default: stderr), so the reader sees what the policy is flown with."""
    from pdsac_learner.run_dir import changed_settings, run_settings

    try:
        settings, source = run_settings(checkpoint, sim_config or None)
    except ValueError as err:
        raise EvaluationError(one_line(err)) from None
    changed = changed_settings(settings)
    if changed:
        (echo or (lambda text: print(text, file=sys.stderr)))(
            f"settings of the run ({source}): " + " ".join(
                f"{k}:={str(v).lower() if isinstance(v, bool) else v}" for k, v in changed.items()))
    return settings


def make_task(world_arg: str, sim_params: dict | None = None):
    """The evaluation NavTask of a world (the paper's reward: shaping off)."""
    from hydrone_sim.task import NavTask

    world, sim_cfg, task_cfg = world_configs(world_arg, sim_params)
    return NavTask(world, task_cfg, sim_cfg)


def evaluate(policy: Policy, world: str, backend: str = "inprocess",
             trials_per_target: int = 25, seed: int = 0, targets: np.ndarray | None = None,
             ros_domain: int | None = None, sim_timeout: float = 10.0, label: str = "",
             progress: bool = False, sim_log: str | Path | None = None,
             sim_params: dict | None = None, start_process=start_sim_process,
             starts: Sequence | None = None) -> Evaluation:
    """Runs the protocol and returns every trial's result and trajectory. sim_params
    ({SimConfig field: value}, e.g. noise) apply to both back ends alike, and so do starts
    (one (position, yaw) per target: pdsac_learner.evaluation.protocols)."""
    from hydrone_sim.task import NavTask

    if trials_per_target < 1:
        raise EvaluationError(f"trials_per_target must be >= 1, got {trials_per_target}")
    policy = as_policy(policy)
    world_obj, sim_cfg, task_cfg = world_configs(world, sim_params)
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
