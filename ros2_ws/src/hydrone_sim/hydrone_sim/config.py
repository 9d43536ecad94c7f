"""Simulator and task settings: dataclasses with defaults read from config/sim.yaml.

API:
    SimConfig, TaskConfig: frozen dataclasses, one field per setting (units in the comments).
    load_sim_params(path=None, overrides=None) -> (SimConfig, TaskConfig)
        Reads the `ros__parameters` of the YAML (ROS parameter-file format, `/**:` or any single
        node name) and applies `overrides` ({field: value}). Keys of the file that are neither
        SimConfig nor TaskConfig fields are node parameters (sim_node's) and are ignored here;
        override keys must be fields. Wrong types, out-of-range values and unknown override keys
        raise ValueError with one line.
    make_configs(sim=None, task=None) -> (SimConfig, TaskConfig): defaults of the YAML with
        `sim` / `task` applied, each a dataclass instance or a {field: value} dict.
    read_param_file(path) -> dict: the flat `ros__parameters` of a parameter file.
    default_params_path() -> Path of the installed config/sim.yaml (else the source tree's).
    write_params_file(path, assignments) -> Path: config/sim.yaml with "key:=value" assignments
        (ROS -p syntax, values parsed as YAML) applied and checked, written atomically. What
        scripts/train.sh gives the sims (--params-file) and the learner and actors
        (sim_config), so a task setting such as shaping reaches every process of a run.
        CLI: python -m hydrone_sim.config write PATH KEY:=VALUE ... (one-line error, exit 2).
    SIM_FIELDS, TASK_FIELDS: field name -> (type, doc) for the node's parameter descriptors.
    EVALUATION_FIELDS (what an evaluation may set), PROTOCOL_FIELDS (its noise and
        randomisation, the protocol's), RUN_FIELDS (the rest: what it repeats of a run).
    episode_params(sim_config, rng=None) -> EpisodeParams(lidar_noise, lidar_dropout,
        cmd_noise, response_lag, drone_scale): one episode's domain randomisation.
    lidar_fan(n_beams, fov) -> (angle_min, angle_increment) in rad, beam_angles(n_beams, fov) ->
        float64[n_beams], full_circle(fov) -> bool: the lidar's geometry, one definition for
        the sim, the export's metadata and the monitor.
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple, get_type_hints

import numpy as np
import yaml

# libyaml's loader when PyYAML has it: parsing the world files in pure Python takes ~0.1 s.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _f(default: Any, doc: str) -> Any:
    """A dataclass field whose description feeds the node's parameter descriptor."""
    return field(default=default, metadata={"doc": doc})


@dataclass(frozen=True)
class SimConfig:
    """Physics and sensors of one simulated drone."""

    world: str = _f(
        "env1", "world name (hydrone_sim/worlds/<name>.yaml), path to a world file, 'random' or "
        "a generator spec file (a fresh room every world_every episodes)"
    )
    world_every: int = _f(1, "episodes per generated room (generated worlds only)")
    control_period: float = _f(0.2, "s of simulated time per step() (one scan per period)")
    max_substep: float = _f(0.1, "m: longest move between two contact checks (anti-tunnelling)")
    max_linear: float = _f(0.25, "m/s, |linear.x| limit (commands are clipped)")
    max_angular: float = _f(0.1, "rad/s, |angular.z| limit")
    max_vertical: float = _f(0.25, "m/s, |linear.z| limit")
    response_lag: float = _f(0.0, "s, first-order time constant of the velocity response (0: none)")
    cmd_noise: float = _f(0.0, "std of Gaussian command noise, as a fraction of each limit")
    drone_radius: float = _f(0.25, "m, collision cylinder of the body (Hydrone ~0.5 m across)")
    drone_height: float = _f(0.2, "m, height of the collision cylinder")
    n_beams: int = _f(23, "horizontal lidar beams")
    fov: float = _f(2.0 * math.pi, "rad, lidar field of view, centred on the heading")
    range_min: float = _f(0.5, "m, returns closer than this read range_min")
    range_max: float = _f(10.0, "m, no return within range_max reads +inf")
    lidar_noise: float = _f(0.0, "m, std of Gaussian noise on finite returns")
    lidar_dropout: float = _f(0.0, "fraction of beams that read +inf (no return), drawn per scan")
    # Domain randomisation: per episode, each value is drawn from the reset seed's stream
    # (DroneSim.reseed) as the fixed value + uniform(0, randomize_*); 0 draws nothing.
    randomize_lidar_noise: float = _f(0.0, "m, per-episode extra lidar_noise, up to this")
    randomize_lidar_dropout: float = _f(0.0, "per-episode extra lidar_dropout, up to this")
    randomize_cmd_noise: float = _f(0.0, "per-episode extra cmd_noise, up to this")
    randomize_response_lag: float = _f(0.0, "s, per-episode extra response_lag, up to this")
    randomize_drone_size: float = _f(
        0.0, "per-episode scale of drone_radius and drone_height: uniform(1 - this, 1 + this)"
    )
    vertical_rangefinders: bool = _f(False, "extra up/down rangefinders (not in the paper)")


@dataclass(frozen=True)
class TaskConfig:
    """The paper's navigation task: rewards, termination, observation, goal sampling."""

    arrival_radius: float = _f(0.85, "m, 3-D distance to the goal that counts as arrival")
    collision_range: float = _f(0.65, "m, a horizontal return below this is a collision")
    z_min: float = _f(0.2, "m, flying lower is a collision")
    z_max: float = _f(4.0, "m, flying higher is a collision")
    arrival_reward: float = _f(200.0, "reward on arrival (only if no collision that step)")
    collision_reward: float = _f(-20.0, "reward on collision")
    step_reward: float = _f(0.0, "reward of every other step (the paper's tables: 0)")
    max_steps: int = _f(500, "steps per episode, then truncation")
    shaping: float = _f(0.0, "progress shaping coefficient per m of distance gained (0: off)")
    include_prev_action: bool = _f(False, "append the previous action to the observation")
    observe_altitude: bool = _f(
        False, "append the altitude, (z - z_min) / (z_max - z_min) in [0, 1], to the observation"
    )
    scan_history: int = _f(
        1, "scans in the observation: this step's and the scan_history - 1 before it, newest "
        "first (at a reset the first scan repeated); 1: the paper's, a reactive policy"
    )
    scan_grid: int = _f(0, "cells per side of the scan grid in the observation (NavTask; 0: off)")
    scan_grid_extent: float = _f(1.5, "m, the scan grid spans +-this around the drone (body frame)")
    scan_grid_range: float = _f(0.6, "m, the clearance at which a scan grid cell reads 1 (free)")
    clearance_penalty: float = _f(
        0.0, "reward per step and per m the nearest horizontal return lies inside "
        "clearance_margin (training shaping; 0: off)"
    )
    clearance_margin: float = _f(1.0, "m, the band above collision_range clearance_penalty acts in")
    goal_clearance: float = _f(0.8, "m, sampled goals keep this distance from every obstacle")
    min_goal_distance: float = _f(1.0, "m, sampled goals keep this distance from the start")
    random_start: float = _f(
        0.5, "probability that a training episode starts at a random pose (0: the world's start)"
    )
    start_radius: float = _f(
        3.0, "m, random starts lie within this distance of the episode's goal (0: anywhere)"
    )
    narrow_fraction: float = _f(
        0.0, "probability that a random-start training episode needs a narrow way: its start "
        "reaches the goal only through ways narrower than narrow_width (a curriculum; 0: off)"
    )
    narrow_width: float = _f(
        1.1, "m, a narrow episode's way keeps less than this clearance somewhere (and at least "
        "REACH_CLEARANCE, 0.7 m, everywhere)"
    )


class EpisodeParams(NamedTuple):
    """What one episode's drone differs in (SimConfig's fixed values plus the randomize_*)."""

    lidar_noise: float  # m
    lidar_dropout: float  # fraction of beams
    cmd_noise: float  # fraction of each limit
    response_lag: float  # s
    drone_scale: float  # factor on drone_radius and drone_height


RANDOMIZED = ("randomize_lidar_noise", "randomize_lidar_dropout", "randomize_cmd_noise",
              "randomize_response_lag", "randomize_drone_size")  # fmt: skip


def episode_params(cfg: SimConfig, rng: np.random.Generator | None = None) -> EpisodeParams:
    """The episode's values: with rng and any randomize_* > 0, five uniform draws from rng (in
    the field order); otherwise the fixed values, and nothing is drawn."""
    if rng is None or not any(getattr(cfg, name) > 0 for name in RANDOMIZED):
        return EpisodeParams(cfg.lidar_noise, cfg.lidar_dropout, cmd_noise=cfg.cmd_noise,
                             response_lag=cfg.response_lag, drone_scale=1.0)  # fmt: skip
    u = rng.random(5)
    return EpisodeParams(
        cfg.lidar_noise + u[0] * cfg.randomize_lidar_noise,
        cfg.lidar_dropout + u[1] * cfg.randomize_lidar_dropout,
        cfg.cmd_noise + u[2] * cfg.randomize_cmd_noise,
        cfg.response_lag + u[3] * cfg.randomize_response_lag,
        1.0 + (2.0 * u[4] - 1.0) * cfg.randomize_drone_size,
    )


def full_circle(fov: float) -> bool:
    """Whether a fan of fov rad closes on itself (its last beam neighbours its first)."""
    return fov >= 2 * math.pi - 1e-9


def lidar_fan(n_beams: int, fov: float) -> tuple[float, float]:
    """(angle_min, angle_increment) in rad of the fan DroneSim casts, counter-clockwise from the
    body's +x (REP-103), centred on the heading: beam i at angle_min + i * angle_increment; a
    full circle spaces n beams by fov / n, a partial fan by fov / (n - 1) (both edges beams)."""
    increment = fov / n_beams if full_circle(fov) else fov / max(n_beams - 1, 1)
    return -increment * (n_beams - 1) / 2, increment


def beam_angles(n_beams: int, fov: float) -> np.ndarray:
    """Each beam's angle (rad, float64[n_beams]) in lidar_fan's fan."""
    angle_min, increment = lidar_fan(n_beams, fov)
    return angle_min + increment * np.arange(n_beams)


def _field_table(cls: type) -> dict[str, tuple[type, str]]:
    hints = get_type_hints(cls)
    return {f.name: (hints[f.name], f.metadata["doc"]) for f in dataclasses.fields(cls)}


SIM_FIELDS: dict[str, tuple[type, str]] = _field_table(SimConfig)
TASK_FIELDS: dict[str, tuple[type, str]] = _field_table(TaskConfig)

# The bounded fields, one table for the checks below and for the sim node's parameter
# descriptors: name -> (text of the error, low, high, low excluded).
_POSITIVE = ("> 0", 0.0, math.inf, True)
_NON_NEGATIVE = (">= 0", 0.0, math.inf, False)
_AT_LEAST_ONE = ("an integer >= 1", 1, math.inf, False)
FIELD_BOUNDS: dict[str, tuple[str, float, float, bool]] = {
    "world_every": _AT_LEAST_ONE,
    "control_period": _POSITIVE,
    "max_substep": _POSITIVE,
    "max_linear": _NON_NEGATIVE,
    "max_angular": _NON_NEGATIVE,
    "max_vertical": _NON_NEGATIVE,
    "response_lag": _NON_NEGATIVE,
    "cmd_noise": _NON_NEGATIVE,
    "drone_radius": _POSITIVE,
    "drone_height": _POSITIVE,
    "n_beams": _AT_LEAST_ONE,
    "fov": ("in (0, 2*pi]", 0.0, 2 * math.pi + 1e-9, True),
    "range_min": _NON_NEGATIVE,
    "range_max": _POSITIVE,
    "lidar_noise": _NON_NEGATIVE,
    "lidar_dropout": ("in [0, 1]", 0.0, 1.0, False),
    "randomize_lidar_noise": _NON_NEGATIVE,
    "randomize_lidar_dropout": ("in [0, 1]", 0.0, 1.0, False),
    "randomize_cmd_noise": _NON_NEGATIVE,
    "randomize_response_lag": _NON_NEGATIVE,
    "randomize_drone_size": ("in [0, 0.5]", 0.0, 0.5, False),
    "arrival_radius": _POSITIVE,
    "collision_range": _NON_NEGATIVE,
    "max_steps": _AT_LEAST_ONE,
    "goal_clearance": _NON_NEGATIVE,
    "min_goal_distance": _NON_NEGATIVE,
    "random_start": ("in [0, 1]", 0.0, 1.0, False),
    "start_radius": _NON_NEGATIVE,
    "narrow_fraction": ("in [0, 1]", 0.0, 1.0, False),
    "narrow_width": ("> 0.7 (REACH_CLEARANCE)", 0.7, math.inf, True),
    "clearance_penalty": _NON_NEGATIVE,
    "scan_history": _AT_LEAST_ONE,
    "scan_grid": ("an integer >= 0", 0, math.inf, False),
    "scan_grid_extent": _POSITIVE,
    "scan_grid_range": _POSITIVE,
    "clearance_margin": _NON_NEGATIVE,
}

# The task fields that shape the observation, so a policy's evaluation must repeat its
# training's values (the others are the protocol's, which evaluation keeps fixed).
OBSERVATION_FIELDS = ("include_prev_action", "observe_altitude", "scan_history", "scan_grid",
                      "scan_grid_extent", "scan_grid_range")
# What an evaluation may set (the world is its own argument).
EVALUATION_FIELDS = tuple(k for k in SIM_FIELDS if k != "world") + OBSERVATION_FIELDS
# The settings an evaluation protocol owns: the noise and the domain randomisation (clean by
# default; the robustness variant adds lidar noise), and how often a generated room changes.
PROTOCOL_FIELDS = ("world_every", "lidar_noise", "lidar_dropout", "cmd_noise", "response_lag",
                   *(k for k in SIM_FIELDS if k.startswith("randomize_")))
# What an evaluation repeats of a run's settings unless told otherwise: the drone, its sensors,
# its control limits and its observation (pdsac_learner.run_dir.run_settings).
RUN_FIELDS = tuple(k for k in EVALUATION_FIELDS if k not in PROTOCOL_FIELDS)


def default_params_path() -> Path:
    """The installed share/hydrone_sim/config/sim.yaml, else the source tree's copy."""
    try:
        from ament_index_python.packages import get_package_share_directory

        installed = Path(get_package_share_directory("hydrone_sim")) / "config" / "sim.yaml"
        if installed.is_file():
            return installed
    except (ImportError, LookupError):
        pass
    return Path(__file__).resolve().parent.parent / "config" / "sim.yaml"


def read_param_file(path: str | Path) -> dict[str, Any]:
    """The flat `ros__parameters` dict of a ROS parameter file (one node entry)."""
    path = Path(path)
    try:
        data = yaml.load(path.read_text(), Loader=_YAML_LOADER)
    except OSError as err:
        raise ValueError(f"cannot read parameter file {path}: {err.strerror}") from None
    except yaml.YAMLError as err:
        raise ValueError(f"parameter file {path} is not valid YAML: {_one_line(err)}") from None
    if not isinstance(data, dict) or len(data) != 1:
        raise ValueError(f"parameter file {path}: expected one node entry such as '/**:'")
    (entry,) = data.values()
    if not isinstance(entry, dict) or not isinstance(entry.get("ros__parameters"), dict):
        raise ValueError(f"parameter file {path}: expected 'ros__parameters:' under the node")
    return dict(entry["ros__parameters"])


def _check(name: str, value: Any, kind: type) -> Any:
    """The value converted to the field's type, or ValueError naming the field."""
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if kind is bool and not isinstance(value, bool):
        raise ValueError(f"{name} must be true or false, got {value!r}")
    if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if not isinstance(value, kind):
        raise ValueError(f"{name} must be a {kind.__name__}, got {value!r}")
    if kind is float and not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if name in FIELD_BOUNDS:
        text, low, high, low_excluded = FIELD_BOUNDS[name]
        if not ((value > low if low_excluded else value >= low) and value <= high):
            raise ValueError(f"{name} must be {text}, got {value!r}")
    return value


def _build(params: dict[str, Any]) -> tuple[SimConfig, TaskConfig]:
    sim = {k: _check(k, v, SIM_FIELDS[k][0]) for k, v in params.items() if k in SIM_FIELDS}
    task = {k: _check(k, v, TASK_FIELDS[k][0]) for k, v in params.items() if k in TASK_FIELDS}
    sim_cfg, task_cfg = SimConfig(**sim), TaskConfig(**task)
    if sim_cfg.lidar_dropout + sim_cfg.randomize_lidar_dropout > 1.0:
        raise ValueError("lidar_dropout + randomize_lidar_dropout must be <= 1")
    if sim_cfg.range_min >= sim_cfg.range_max:
        raise ValueError("range_min must be below range_max")
    if task_cfg.z_min >= task_cfg.z_max:
        raise ValueError("z_min must be below z_max")
    return sim_cfg, task_cfg


def load_sim_params(
    path: str | Path | None = None, overrides: dict[str, Any] | None = None
) -> tuple[SimConfig, TaskConfig]:
    """(SimConfig, TaskConfig) from the parameter file (default: config/sim.yaml) + overrides."""
    params = read_param_file(path or default_params_path())
    for key, value in (overrides or {}).items():
        if key not in SIM_FIELDS and key not in TASK_FIELDS:
            raise ValueError(f"unknown simulator/task setting {key!r}")
        params[key] = value
    return _build(params)


def make_configs(
    sim: SimConfig | dict[str, Any] | None = None, task: TaskConfig | dict[str, Any] | None = None
) -> tuple[SimConfig, TaskConfig]:
    """Defaults of config/sim.yaml with `sim` and `task` applied (instances or dicts)."""
    overrides: dict[str, Any] = {}
    for given, cls in ((sim, SimConfig), (task, TaskConfig)):
        if isinstance(given, cls):
            overrides.update(dataclasses.asdict(given))
        elif isinstance(given, dict):
            fields = SIM_FIELDS if cls is SimConfig else TASK_FIELDS
            unknown = [k for k in given if k not in fields]
            if unknown:
                raise ValueError(f"unknown {cls.__name__} setting {unknown[0]!r}")
            overrides.update(given)
        elif given is not None:
            raise ValueError(f"expected a {cls.__name__} or a dict, got {type(given).__name__}")
    return load_sim_params(overrides=overrides)


def _one_line(err: Exception) -> str:
    return " ".join(str(err).split())


def write_params_file(path: str | Path, assignments: list[str]) -> Path:
    params = read_param_file(default_params_path())
    fields = {**SIM_FIELDS, **TASK_FIELDS}
    for text in assignments:
        key, sep, raw = text.partition(":=")
        if not sep or not key:
            raise ValueError(f"expected KEY:=VALUE, got {text!r}")
        try:
            value = yaml.load(raw, Loader=_YAML_LOADER)
        except yaml.YAMLError:
            value = raw
        params[key] = _check(key, value, fields[key][0]) if key in fields else value
    _build(params)  # the cross-field checks
    path = Path(path)
    text = yaml.safe_dump({"/**": {"ros__parameters": params}}, sort_keys=False)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)  # atomic: readers never see half a file
    return path


def evaluation_params(assignments: list[str]) -> list[str]:
    """The KEY:=VALUE assignments of a run that its evaluation repeats (EVALUATION_FIELDS)."""
    return [text for text in assignments if text.partition(":=")[0] in EVALUATION_FIELDS]


_USAGE = ("usage: python -m hydrone_sim.config write PATH [KEY:=VALUE ...]\n"
          "       python -m hydrone_sim.config eval-params [KEY:=VALUE ...]  (one per line)")


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args[:1] == ["eval-params"]:
        print("\n".join(evaluation_params(args[1:])))
        return 0
    if len(args) < 2 or args[0] != "write":
        print(_USAGE, file=sys.stderr)
        return 2
    try:
        write_params_file(args[1], args[2:])
    except (ValueError, OSError) as err:
        print(f"hydrone_sim.config: {_one_line(err)}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
