"""The critic's Q over a grid of (linear, yaw) actions at one state of an evaluation episode.

    python -m pdsac_learner.evaluation.q_grid --checkpoint CKPT --trajectories runs/NAME/eval/trajectories_env2.npz
        --world env2 [--trial 1] [--step 300] [--size 9] [--sim-config runs/NAME/sim_params.yaml]

The state is rebuilt from the trajectory (the scan, pose and goal of that step) with the same
NavTask.observe the policy saw, under the run's observation settings: its sim_params.yaml
(--sim-config; default <run>/sim_params.yaml next to checkpoints/, as the export finds it), else
config/sim.yaml. Prints the policy's deterministic action and its Q, then the
Q that the actor maximises (Agent.policy_q: the lower twin's expected Q) for linear (rows) x yaw
(columns) actions in [-1, 1], the vertical action held at the policy's. A flat grid means the
critic cannot tell the actions apart there (no gradient for the actor); a grid whose maximum is
far from the policy's action means the actor lags the critic. Bad input: one line on stderr, exit 2.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import torch

from pdsac_learner.checkpoint import CheckpointError, agent_from_payload, load_checkpoint
from pdsac_learner.evaluation.loop import make_task
from pdsac_learner.evaluation.results import load_trajectories
from pdsac_learner.evaluation.trials import EvaluationError
from pdsac_learner.run_dir import run_settings


class GridError(Exception):
    pass


def q_grid(agent, obs: np.ndarray, size: int = 9) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(levels float[size], Q float[size (linear), size (yaw)], policy action float[3], its Q)."""
    x = torch.as_tensor(obs, dtype=torch.float32)[None]
    levels = np.linspace(-1.0, 1.0, size)
    with torch.no_grad():
        action = agent.policy.deterministic(x)[0].numpy()
        grid = np.array([[lin, yaw, action[2]] for lin in levels for yaw in levels], np.float32)
        acts = torch.as_tensor(np.vstack([grid, action[None]]))
        out = agent.critic(x.expand(len(acts), -1), acts)
        q = agent.policy_q(out).numpy()  # the Q the actor ascends
    return levels, q[:-1].reshape(size, size), action, float(q[-1])


def format_grid(levels: np.ndarray, q: np.ndarray) -> str:
    head = "linear \\ yaw " + " ".join(f"{v:7.2f}" for v in levels)
    rows = [f"{lin:12.2f} " + " ".join(f"{v:7.2f}" for v in row) for lin, row in zip(levels, q, strict=True)]
    return "\n".join([head, *rows])


def training_settings(checkpoint: str, sim_config: str | None = None) -> dict:
    """The settings of the checkpoint's run that an evaluation may take (EVALUATION_FIELDS of
    its sim_params.yaml: noise does not change the observation's layout); {} when it has none."""
    from hydrone_sim.config import EVALUATION_FIELDS

    try:
        return run_settings(checkpoint, sim_config, EVALUATION_FIELDS)[0]
    except ValueError as err:
        raise GridError(" ".join(str(err).split())) from None


def observation(task, traj, step: int) -> np.ndarray:
    """What the policy saw at step: with scan_history > 1 rebuilt from the scan_history - 1
    steps before (starting there, its earlier scans are all replaced by step)."""
    obs = None
    for s in range(max(0, step - task.config.scan_history + 1), step + 1):
        prev = traj.actions[s - 1] if s > 0 else None
        obs = task.observe(traj.ranges[s], traj.positions[s], traj.quaternions[s],
                           traj.goal, prev_action=prev, prev_obs=obs)
    return obs


def run(args) -> str:
    if args.size < 2:
        raise GridError(f"--size must be >= 2, got {args.size}")
    payload = load_checkpoint(args.checkpoint)
    obs_dim = payload["architecture"]["obs_dim"]
    task = make_task(args.world, training_settings(args.checkpoint, args.sim_config))
    if obs_dim != task.obs_dim:
        raise GridError(f"checkpoint observes {obs_dim} values, {args.world}'s task {task.obs_dim} "
                        f"(pass its run's sim_params.yaml with --sim-config)")
    agent = agent_from_payload(payload, args.checkpoint, mirror=task.mirror())
    try:
        trajectories = load_trajectories(args.trajectories)
    except (OSError, KeyError, ValueError) as err:
        raise GridError(f"cannot read trajectories {args.trajectories}: {err}") from None
    if not 0 <= args.trial < len(trajectories):
        raise GridError(f"--trial {args.trial} not in 0..{len(trajectories) - 1}")
    traj = trajectories[args.trial]
    if not 0 <= args.step < len(traj.positions):
        raise GridError(f"--step {args.step} not in 0..{len(traj.positions) - 1} (trial "
                        f"{args.trial} has {len(traj.positions)} states)")
    levels, q, action, q_action = q_grid(agent, observation(task, traj, args.step), args.size)
    pos = ", ".join(f"{v:.2f}" for v in traj.positions[args.step])
    goal = ", ".join(f"{v:.2f}" for v in traj.goal)
    return "\n".join([
        f"trial {args.trial} ({traj.outcome}), step {args.step}: position ({pos}), goal ({goal})",
        "policy action (linear, yaw, vertical) " + ", ".join(f"{v:.2f}" for v in action)
        + f": Q {q_action:.2f}; grid Q from {q.min():.2f} to {q.max():.2f}",
        format_grid(levels, q)])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="q_grid", description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--trajectories", required=True, help="trajectories_<world>.npz of evaluate")
    parser.add_argument("--world", required=True, help="the world the trajectories were flown in")
    parser.add_argument("--trial", type=int, default=0)
    parser.add_argument("--step", type=int, default=0)
    parser.add_argument("--size", type=int, default=9, help="grid points per action axis")
    parser.add_argument("--sim-config", default=None,
                        help="the run's sim_params.yaml (default: <run>/sim_params.yaml when present)")
    args = parser.parse_args(argv)
    try:
        print(run(args))
    except (GridError, CheckpointError, EvaluationError) as err:
        print(f"q_grid: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
