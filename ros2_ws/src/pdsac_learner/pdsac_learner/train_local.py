"""Single-process trainer: one gymnasium env, the replay and the agent in one loop.

For quick experiments and tests (the distributed graph is the learner and actor nodes). Any
gymnasium id works (`env` key); HydroneNav-v0 also gets world=<world>. Actions in [-1, 1] are
mapped linearly onto the env's action box.

Command line, two equivalent styles (ROS `-p key:=value` is parsed without rclpy):
    python -m pdsac_learner.train_local --method sac --env Pendulum-v1 --updates 5000 --out DIR
    ros2 run pdsac_learner train_local --ros-args -p method:=sac -p env:=Pendulum-v1 \
        -p updates:=5000 -p out:=DIR [--params-file FILE]
The settings are config/pdsac.yaml's `tuned` profile, as `make train` uses (`--profile paper`
or `-p profile:=paper`: the paper's). Every config key can be set with `--set key=value` or
`-p key:=value`;
`updates` is max_updates. Writes into DIR: checkpoint.pt (pdsac_learner.checkpoint),
metrics.csv (one row per episode: return, length, outcome and the mean update metrics of the
episode), config.yaml (the resolved config); Ctrl-C stops early, still writes both, exits 130.

API: train(cfg, out_dir, progress=True) -> summary dict (cfg: a config.LearnerConfig);
parse_args(argv) -> (LearnerConfig, out_dir, progress); main(argv=None) -> exit status.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from pathlib import Path

import numpy as np
import torch
import yaml

from pdsac_learner.atomic import write_csv_atomic, write_text_atomic
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import (
    DEFAULT_PROFILE,
    PROFILES,
    LearnerConfig,
    load_config,
    parse_value,
)
from pdsac_learner.nstep import NStepBuilder, transitions_to_arrays
from pdsac_learner.replay import make_replay
from pdsac_learner.sac import METRIC_NAMES, Agent, ReplayRatio, updates_per_transition

CSV_FIELDS = ["episode", "env_steps", "updates", "return", "length", "outcome", "wall_s",
              *METRIC_NAMES]


def make_env(cfg: LearnerConfig):
    import gymnasium as gym

    kwargs = {}
    if cfg.env.startswith("HydroneNav"):
        import hydrone_sim  # noqa: F401  (registers HydroneNav-v0)

        kwargs["world"] = cfg.world
    if cfg.max_episode_steps > 0:
        kwargs["max_episode_steps"] = cfg.max_episode_steps
    try:
        env = gym.make(cfg.env, **kwargs)
    except gym.error.Error as err:
        raise ValueError(f"cannot make env '{cfg.env}': {str(err).splitlines()[0]}") from None
    if not isinstance(env.action_space, gym.spaces.Box) or len(env.action_space.shape) != 1:
        raise ValueError(f"env '{cfg.env}' needs a 1-D Box action space")
    if len(env.observation_space.shape) != 1:
        raise ValueError(f"env '{cfg.env}' needs a 1-D observation space")
    return env


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


class EpisodeLog:
    """Per-episode rows for metrics.csv; update metrics are averaged over the episode."""

    def __init__(self, path: Path) -> None:
        self.path, self.rows = path, []
        self._sums = dict.fromkeys(METRIC_NAMES, 0.0)
        self._count = 0

    def add_metrics(self, metrics: dict) -> None:
        for key in METRIC_NAMES:
            self._sums[key] += metrics[key]
        self._count += 1

    def end_episode(self, **row) -> dict:
        means = {k: (v / self._count if self._count else "") for k, v in self._sums.items()}
        self.rows.append({**row, **means})
        self._sums = dict.fromkeys(METRIC_NAMES, 0.0)
        self._count = 0
        return self.rows[-1]

    def write(self) -> None:
        write_csv_atomic(self.path, CSV_FIELDS, self.rows)


def _progress_bar(total: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, unit="upd", disable=not enabled, dynamic_ncols=True, file=sys.stderr)


def train(cfg: LearnerConfig, out_dir: str | Path, progress: bool = True) -> dict:
    """Uniform random actions until min_replay transitions, then the policy; after each env
    step as many updates as the replay ratio allows, until max_updates. Returns a summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "config.yaml", yaml.safe_dump(cfg.to_dict(), sort_keys=True))
    torch.set_num_threads(cfg.torch_threads)
    seed_everything(cfg.seed)

    env = make_env(cfg)
    obs_dim, act_dim = env.observation_space.shape[0], env.action_space.shape[0]
    low, high = env.action_space.low.astype(np.float64), env.action_space.high.astype(np.float64)
    task = getattr(env.unwrapped, "task", None)  # HydroneNavEnv's NavTask: its mirror
    mirror = task.mirror() if hasattr(task, "mirror") else None
    if mirror is None and cfg.mirror_augment > 0:
        raise ValueError(f"mirror_augment {cfg.mirror_augment} needs a task with a mirror "
                         f"(HydroneNav); env '{cfg.env}' has none: --set mirror_augment=0 "
                         "or --profile paper")
    agent = Agent(cfg, obs_dim, act_dim, mirror=mirror)
    replay = make_replay(cfg, obs_dim, act_dim)
    nstep = NStepBuilder(cfg.n_step, cfg.gamma)
    ratio = ReplayRatio(updates_per_transition(cfg, 1), cfg.min_replay)  # one env
    rng = np.random.default_rng(cfg.seed)
    log = EpisodeLog(out / "metrics.csv")
    checkpoint_path = out / "checkpoint.pt"
    max_updates = cfg.max_updates

    start = time.perf_counter()
    obs, _ = env.reset(seed=cfg.seed)
    inserted = env_steps = episode = length = 0
    episode_return, returns = 0.0, []
    bar = _progress_bar(max_updates, progress)
    interrupted = False
    try:
        while agent.updates < max_updates:
            if inserted < cfg.min_replay:
                action = rng.uniform(-1.0, 1.0, act_dim).astype(np.float32)
            else:
                action = agent.act(obs)
            env_action = low + (action.astype(np.float64) + 1.0) * 0.5 * (high - low)
            next_obs, reward, terminated, truncated, info = env.step(env_action)
            env_steps += 1
            length += 1
            episode_return += float(reward)
            transitions = nstep.add(obs, action, float(reward), next_obs, terminated, truncated)
            if transitions:
                replay.add(**transitions_to_arrays(transitions))
                inserted += len(transitions)

            owed = min(ratio.owed(agent.updates, inserted), max_updates - agent.updates)
            for _ in range(owed):
                batch = replay.sample(cfg.batch_size)
                metrics, priorities = agent.update(batch)
                if replay.prioritized:
                    replay.update_priorities(batch["indexes"], priorities)
                    replay.set_progress(agent.updates / max_updates)
                log.add_metrics(metrics)
                every = cfg.checkpoint_every
                if every and agent.updates % every == 0:
                    save_checkpoint(checkpoint_path, agent, {"env_steps": env_steps})
            bar.update(owed)

            obs = next_obs
            if terminated or truncated:
                episode += 1
                returns.append(episode_return)
                log.end_episode(episode=episode, env_steps=env_steps, updates=agent.updates,
                                length=length, outcome=info.get("outcome", ""),
                                wall_s=round(time.perf_counter() - start, 2),
                                **{"return": episode_return})
                bar.set_postfix(episode=episode, ret=f"{episode_return:.1f}")
                if episode % 10 == 0:
                    log.write()
                obs, _ = env.reset()
                episode_return, length = 0.0, 0
    except KeyboardInterrupt:  # Ctrl-C: keep what was learned, then report it
        interrupted = True
    finally:
        bar.close()
        env.close()
    log.write()
    save_checkpoint(checkpoint_path, agent, {"env_steps": env_steps, "episodes": episode})
    return {
        "interrupted": interrupted,
        "method": cfg.method, "env": cfg.env, "episodes": episode, "env_steps": env_steps,
        "updates": agent.updates, "returns": returns, "wall_s": time.perf_counter() - start,
        "checkpoint": str(checkpoint_path), "metrics_csv": str(log.path),
        "precision": agent.precision,  # what precision "auto" resolved to
        "compiled": cfg.compile and agent.compiler.failed is None,
    }


def _split_ros_args(argv: list[str]) -> tuple[list[str], dict, list[str]]:
    """(plain arguments, -p overrides, --params-file paths) from argv with --ros-args blocks."""
    plain, params, files = [], {}, []
    i, in_ros = 0, False
    while i < len(argv):
        arg = argv[i]
        if arg == "--ros-args":
            in_ros = True
        elif in_ros and arg == "--":
            in_ros = False
        elif in_ros and arg in ("-p", "--param") and i + 1 < len(argv):
            key, sep, value = argv[i + 1].partition(":=")
            if not sep or not key:
                raise ValueError(f"-p needs key:=value, got '{argv[i + 1]}'")
            params[key] = parse_value(value)
            i += 1
        elif in_ros and arg == "--params-file" and i + 1 < len(argv):
            files.append(argv[i + 1])
            i += 1
        elif in_ros:
            raise ValueError(f"unsupported --ros-args argument '{arg}' (use -p or --params-file)")
        else:
            plain.append(arg)
        i += 1
    return plain, params, files


def _params_file_overrides(path: str) -> dict:
    try:
        document = yaml.safe_load(Path(path).read_text())
        params = dict(document["/**"]["ros__parameters"])
    except OSError as err:
        raise ValueError(f"cannot read params file {path}: {err.strerror}") from None
    except (yaml.YAMLError, TypeError, KeyError):
        raise ValueError(f"params file {path} has no '/**: ros__parameters:' section") from None
    params.pop("presets", None)
    params.pop("profiles", None)
    return params


def parse_args(argv: list[str]) -> tuple[LearnerConfig, Path, bool]:
    """(config, output folder, progress bar on) from either command-line style."""
    plain, params, files = _split_ros_args(argv)
    parser = argparse.ArgumentParser(
        prog="train_local", description="Train SAC / DSAC on one gymnasium env in one process."
    )
    parser.add_argument("--method", help="sac, sac-p, pdsac or pdsac-p")
    parser.add_argument("--env", help="gymnasium env id (default: the config's env)")
    parser.add_argument("--updates", type=int, help="learner updates to run (max_updates)")
    parser.add_argument("--out", help="output folder (default runs/train_local/<method>)")
    parser.add_argument("--config", help="defaults YAML (default: the installed pdsac.yaml)")
    parser.add_argument("--profile", choices=PROFILES, default=None,
                        help=f"settings profile of the config (default {DEFAULT_PROFILE}, as "
                        "make train)")
    parser.add_argument("--seed", type=int)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="any config key, repeatable")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(plain)

    overrides: dict = {}
    for path in files:
        overrides.update(_params_file_overrides(path))
    overrides.update(params)
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--set needs KEY=VALUE, got '{item}'")
        overrides[key] = parse_value(value)
    for key, value in (("method", args.method), ("env", args.env),
                       ("max_updates", args.updates), ("seed", args.seed)):
        if value is not None:
            overrides[key] = value
    if "updates" in overrides:
        overrides["max_updates"] = overrides.pop("updates")
    out = overrides.pop("out", None) or args.out
    progress = not (args.no_progress or bool(overrides.pop("no_progress", False)))
    cfg = load_config(path=args.config, overrides=overrides,
                      profile=args.profile or DEFAULT_PROFILE)
    out_dir = Path(str(out)) if out else Path("runs") / "train_local" / cfg.method
    return cfg, out_dir, progress


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        cfg, out_dir, progress = parse_args(argv)
        summary = train(cfg, out_dir, progress)
    except ValueError as err:
        print(f"train_local: error: {err}", file=sys.stderr)
        return 2
    returns = summary.pop("returns")
    last = returns[-10:]
    summary["mean_return_last10"] = round(float(np.mean(last)), 2) if last else None
    summary["wall_s"] = round(summary["wall_s"], 1)
    print(json.dumps(summary))
    return 130 if summary["interrupted"] else 0


if __name__ == "__main__":
    sys.exit(main())
