"""Learner configuration: defaults from config/pdsac.yaml, method presets, validated overrides.

API:
    load_config(method=None, path=None, overrides=None, profile="paper") -> dict
        Flat dict of every key in the YAML's `ros__parameters` (except `profiles` and
        `presets`): the paper's values, then the profile's changes, then the method's preset
        (critic, prioritized, n_explorers), then `overrides` (these win, so `method=pdsac,
        critic=quantile` is a quantile DSAC). The method and the profile are overrides["method"]
        / overrides["profile"] if given, else the arguments, else the YAML's method; cfg["profile"]
        records the profile. Unknown keys, methods or profiles, wrong types and out-of-range
        values raise ValueError with one line.
    DEFAULT_PROFILE ("tuned"): the profile of every entry point (train_local, the learner and
        actor nodes, train.sh, benchmarks.graph) unless told otherwise; the library's default is the
        paper's, so that load_config() is the paper's algorithm.
    METHODS, PROFILES; default_config_path() -> Path of the installed pdsac.yaml.
    parse_value(text) -> value: a `-p key:=value` string parsed the way ROS does (YAML).

The YAML is in ROS parameter-file format (`/**: ros__parameters: {...}`) so that the learner
node can pass the same file as --params-file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

PRECISIONS = ("fp32", "bf16", "auto")  # the learner's precision option (pdsac_learner.accel)
METHODS = ("sac", "sac-p", "pdsac", "pdsac-p")
PROFILES = ("paper", "tuned")
DEFAULT_PROFILE = "tuned"
CRITICS = ("mlp", "categorical", "quantile")

# Checks beyond the type; each returns True when the value is acceptable.
_RANGES: dict[str, tuple[str, Any]] = {
    "critic": ("one of " + ", ".join(CRITICS), lambda v: v in CRITICS),
    "n_explorers": ("an integer >= 1", lambda v: v >= 1),
    "actor_hidden": ("a non-empty list of positive integers", lambda v: _positive_ints(v)),
    "critic_hidden": ("a non-empty list of positive integers", lambda v: _positive_ints(v)),
    "actor_lr": ("> 0", lambda v: v > 0),
    "critic_lr": ("> 0", lambda v: v > 0),
    "alpha_lr": ("> 0", lambda v: v > 0),
    "batch_size": ("an integer >= 1", lambda v: v >= 1),
    "gamma": ("in (0, 1]", lambda v: 0 < v <= 1),
    "tau": ("in (0, 1]", lambda v: 0 < v <= 1),
    "init_alpha": ("> 0", lambda v: v > 0),
    "n_step": ("an integer in 1..20", lambda v: 1 <= v <= 20),
    "n_atoms": ("an integer >= 2", lambda v: v >= 2),
    "n_quantiles": ("an integer >= 1", lambda v: v >= 1),
    "top_quantiles_to_drop": (">= 0", lambda v: v >= 0),
    "huber_kappa": ("> 0", lambda v: v > 0),
    "replay_capacity": ("an integer >= 1", lambda v: v >= 1),
    "per_alpha": ("in [0, 1]", lambda v: 0 <= v <= 1),
    "per_beta0": ("in [0, 1]", lambda v: 0 <= v <= 1),
    "per_eps": ("> 0", lambda v: v > 0),
    "max_updates": ("an integer >= 1", lambda v: v >= 1),
    "replay_ratio": ("> 0", lambda v: v > 0),
    "explorer_steps_per_update": (">= 0", lambda v: v >= 0),
    "min_replay": ("an integer >= 1", lambda v: v >= 1),
    "torch_threads": ("an integer >= 1", lambda v: v >= 1),
    "max_episode_steps": ("an integer >= 0", lambda v: v >= 0),
    "checkpoint_every": ("an integer >= 0", lambda v: v >= 0),
    "mirror_augment": ("in [0, 1]", lambda v: 0 <= v <= 1),
    "precision": ("one of " + ", ".join(PRECISIONS), lambda v: v in PRECISIONS),
}


def _positive_ints(value: list) -> bool:
    return len(value) > 0 and all(isinstance(x, int) and x > 0 for x in value)


def default_config_path() -> Path:
    """The installed share/pdsac_learner/config/pdsac.yaml, else the source tree's copy."""
    try:
        from ament_index_python.packages import get_package_share_directory

        installed = Path(get_package_share_directory("pdsac_learner")) / "config" / "pdsac.yaml"
        if installed.is_file():
            return installed
    except (ImportError, LookupError):
        pass
    return Path(__file__).resolve().parent.parent / "config" / "pdsac.yaml"


def parse_value(text: str) -> Any:
    """A command-line value as ROS parses `-p key:=value`: YAML scalars and lists."""
    try:
        return yaml.safe_load(text) if text != "" else ""
    except yaml.YAMLError:
        return text


def _read_yaml(path: Path) -> tuple[dict, dict, dict]:
    try:
        document = yaml.safe_load(path.read_text())
    except OSError as err:
        raise ValueError(f"cannot read config {path}: {err.strerror}") from None
    except yaml.YAMLError as err:
        raise ValueError(f"config {path} is not valid YAML: {str(err).splitlines()[0]}") from None
    try:
        params = dict(document["/**"]["ros__parameters"])
    except (TypeError, KeyError):
        raise ValueError(f"config {path} has no '/**: ros__parameters:' section") from None
    presets = params.pop("presets", {}) or {}
    profiles = params.pop("profiles", {}) or {}
    return params, presets, profiles


def coerce(key: str, value: Any, default: Any, what: str = "config key") -> Any:
    """`value` converted to the type of `default` (ints are fine for floats), or ValueError
    naming the key; `what` names the kind of key in the message (the actor says "parameter")."""
    kind = type(default).__name__
    if isinstance(default, bool):
        ok = isinstance(value, bool)
    elif isinstance(default, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(default, float):
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        value = float(value) if ok else value
    elif isinstance(default, list | tuple):
        ok = isinstance(value, list | tuple)
        value = list(value) if ok else value
        kind = "list"
    else:
        ok = isinstance(value, str)
    if not ok:
        raise ValueError(f"{what} '{key}' must be {kind}, got {value!r}")
    return value


def load_config(
    method: str | None = None, path: str | Path | None = None, overrides: dict | None = None,
    profile: str = "paper",
) -> dict:
    """Defaults + profile + preset of `method` + overrides, validated (see the docstring)."""
    path = Path(path) if path is not None else default_config_path()
    defaults, presets, profiles = _read_yaml(path)
    overrides = dict(overrides or {})
    method = overrides.pop("method", None) or method or defaults["method"]
    if method not in METHODS:
        raise ValueError(f"unknown method '{method}' (choose from {', '.join(METHODS)})")
    preset = presets.get(method.replace("-", "_"))
    if preset is None:
        raise ValueError(f"config {path} has no preset for method '{method}'")
    profile = overrides.pop("profile", None) or profile
    changes = profiles.get(profile) if profile in PROFILES else None
    if changes is None:
        raise ValueError(f"unknown profile '{profile}' (choose from {', '.join(PROFILES)})")

    cfg = dict(defaults)
    cfg["method"], cfg["profile"] = method, profile
    for key, value in list(changes.items()) + list(preset.items()) + list(overrides.items()):
        if key not in defaults:
            raise ValueError(f"unknown config key '{key}'")
        cfg[key] = coerce(key, value, defaults[key])
    for key, (expected, check) in _RANGES.items():
        if not check(cfg[key]):
            raise ValueError(f"config key '{key}' must be {expected}, got {cfg[key]!r}")
    if cfg["v_min"] >= cfg["v_max"]:
        raise ValueError(f"config needs v_min < v_max, got {cfg['v_min']} >= {cfg['v_max']}")
    if cfg["top_quantiles_to_drop"] >= 2 * cfg["n_quantiles"]:
        raise ValueError("config key 'top_quantiles_to_drop' must be < 2 * n_quantiles")
    if cfg["log_std_min"] >= cfg["log_std_max"]:
        raise ValueError("config needs log_std_min < log_std_max")
    return cfg
