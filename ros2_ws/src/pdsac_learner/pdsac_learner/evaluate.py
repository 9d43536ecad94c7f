"""Evaluation on the paper's protocol, in-process or through the ROS graph.

    python -m pdsac_learner.evaluate --checkpoint runs/NAME/checkpoints/ckpt_000030000.pt \
        --world env2 [--backend inprocess|ros] [--trials-per-target 25] [--targets FILE] \
        [--seed S] [--out DIR] [--bag] [--video] [--no-plot] [--label NAME] [--ros-domain D] \
        [--sim-param lidar_noise:=0.02 ...] [--sim-config FILE] [--config evaluate.yaml]
    ros2 run pdsac_learner evaluate --ros-args -p checkpoint:=runs/NAME/checkpoints/... \
        -p world:=env2 [-p backend:=ros] ...       (the parameters of config/evaluate.yaml)

Protocol (the paper's): the world's four fixed targets (or a targets file), trials_per_target
trials each (25: 100 in all), the deterministic policy (tanh of the Gaussian mean), the task's
reward with shaping forced off (200 arrival / -20 collision / 0), success = arrival. Every trial
starts at the world's start pose; trial i gets its own seed derived from --seed (reseeding the
sim's noise), so both back ends see the same noise and give the same results. The drone is the
one the policy trained with: its run's sim_params.yaml (next to checkpoints/, or --sim-config)
gives the drone, sensors, control limits and observation (hydrone_sim.config.RUN_FIELDS; noise
and randomisation stay the protocol's), printed where they differ from config/sim.yaml;
--sim-param goes over them.

Back ends (one episode loop, `run_trial`, over the same hydrone_sim.task.NavTask code):
- inprocess: a hydrone_sim.physics.DroneSim in this process (fast). It is the very object the
  gym env and the sim node wrap, driven directly so that both back ends share this loop.
- ros: a hydrone_sim sim node started as a subprocess on a free ROS_DOMAIN_ID, driven in
  lockstep over /hydrone/reset, /hydrone/cmd_vel and /hydrone/{scan,odom,status} (and
  range/up, range/down with vertical rangefinders) by hydrone_sim.lockstep_client: what is
  evaluated is what runs on a robot.

Outputs in --out (default: <checkpoint folder>/eval): eval_<world>.json (summary + trials),
eval_<world>.csv (one row per trial; a collision's collision_cause: altitude, scan or
contact, hydrone_sim.task.NavTask.collision_cause), trajectories_<world>.npz, trajectories_<world>.png/.pdf
and, with --bag, bag_<world>/ (rosbag2, mcap: scan, odom, /tf, cmd_vel, goal, the room's
markers), with --video, video_<world>_target<i>.mp4 (pdsac_learner.evaluation.video). Another
protocol puts its name in each: eval_navigation_<world>.json, bag_navigation_<world>/,
video_navigation_<world>_target<i>.mp4, ..., so protocols share an --out. All written
atomically.

Library API (import it from here; each part lives in a module of its own, pdsac_learner.evaluation:
trials, policies, backends, loop, results): Policy (protocol: obs -> action), as_policy,
CheckpointPolicy, Trial, make_trials, load_targets, InProcessSim, RosSim, run_trial, evaluate,
make_task, world_configs, summarize, format_row, write_results, save_trajectories,
load_trajectories, EvaluationError. This module itself is the command line.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import yaml

# The library API, from the modules that own it (pdsac_learner.evaluation.*): import it from here.
from pdsac_learner.evaluation.backends import Frame, InProcessSim, RosSim  # noqa: F401
from pdsac_learner.evaluation.loop import (  # noqa: F401
    OUTCOMES,
    ROW_HEADER,
    Evaluation,
    Trajectory,
    TrialResult,
    evaluate,
    format_row,
    make_task,
    parse_sim_params,
    run_trial,
    summarize,
    training_settings,
    world_configs,
)
from pdsac_learner.evaluation.navigation import world_key
from pdsac_learner.evaluation.policies import CheckpointPolicy, Policy, as_policy  # noqa: F401
from pdsac_learner.evaluation.results import (  # noqa: F401
    load_trajectories,
    save_trajectories,
    write_results,
)
from pdsac_learner.evaluation.trials import (  # noqa: F401
    EvaluationError,
    Trial,
    load_targets,
    make_trials,
    one_line,
    trial_seed,
)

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
    "sim_config": (str, "the run's settings file; empty: <run>/sim_params.yaml when present"),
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
    parser.add_argument("--sim-config", help="the run's sim_params.yaml (default: the one of "
                        "the checkpoint's run when present)")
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


def _protocol(params: dict, world_name: str, sim_params: dict, targets):
    """The protocol's trials and settings (pdsac_learner.evaluation.protocols); world_name:
    the world's key (navigation.world_key)."""
    from pdsac_learner.evaluation.protocols import ProtocolError, protocol_spec

    try:
        return protocol_spec(params["protocol"], world_name, params["robustness"], sim_params,
                             targets, params["trials_per_target"], params["episodes"] or None)
    except ProtocolError as err:
        raise EvaluationError(one_line(err)) from None


def run(params: dict) -> int:
    if not params["checkpoint"]:
        raise EvaluationError("no checkpoint given (--checkpoint PATH or -p checkpoint:=PATH)")
    checkpoint = Path(params["checkpoint"]).expanduser()
    sim_params = {**training_settings(checkpoint, params["sim_config"]),
                  **parse_sim_params(params["sim_params"])}
    task = make_task(params["world"], sim_params)  # checks the world first: the cheaper mistake
    policy = CheckpointPolicy(checkpoint, task.obs_dim, task.act_dim)
    targets = load_targets(params["targets"]) if params["targets"] else None
    spec = _protocol(params, world_key(task.world), sim_params, targets)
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
                                    "episodes": spec.episodes_file,
                                    "sim_params": spec.sim_params}, stem=spec.stem)
    if params["plot"]:
        from pdsac_learner.evaluation.figures import plot_trajectories

        png, pdf = plot_trajectories({label: ev.trajectories}, params["world"],
                                     out / f"trajectories_{stem}")
        paths["figure"], paths["figure_pdf"] = png, pdf
    if params["bag"]:
        from hydrone_sim.world import load_world

        from pdsac_learner.evaluation.bag import write_bag

        paths["bag"] = write_bag(out / f"bag_{stem}", ev.trajectories,
                                 world=load_world(ev.world_path or ev.world))
    if params["video"]:
        from pdsac_learner.evaluation.video import write_videos

        world_obj, sim_cfg, task_cfg = world_configs(params["world"], sim_params)
        for i, path in enumerate(write_videos(ev.trajectories, world_obj, sim_cfg, task_cfg,
                                              out, stem)):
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
