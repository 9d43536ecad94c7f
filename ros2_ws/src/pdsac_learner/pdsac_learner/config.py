"""Learner configuration: the typed LearnerConfig, built from config/pdsac.yaml.

API:
    LearnerConfig: frozen dataclass, one typed field per learner setting, plus `method` and
        `profile`. The fields have no defaults in Python: config/pdsac.yaml is the one source
        of the values and of what each means (its comments; field_docs() reads them). Building
        one checks every field against its annotation (bool, int, float (an int is taken and
        made a float; finite), str, tuple[int, ...] (a list is taken)), the ranges and the
        cross-field rules (v_min < v_max, log_std_min < log_std_max,
        top_quantiles_to_drop < 2 * n_quantiles): ValueError with one line.
        cfg.replace(**changes) -> LearnerConfig: dataclasses.replace with the same checks
            (unknown fields: ValueError; only the named fields change).
        cfg.to_dict() -> {field: value} of plain data (lists, not tuples: JSON, YAML, ROS
            parameters and torch.load(weights_only) take it): what checkpoints, the learner's
            config.json and train_local's config.yaml store.
        LearnerConfig.from_dict(d): its inverse (exactly the fields).
    load_config(method=None, path=None, overrides=None, profile="paper") -> LearnerConfig
        The YAML's paper values, then the profile's changes, then the method's preset (critic,
        prioritized, n_explorers), then `overrides` (these win, so `method=pdsac,
        critic=quantile` is a quantile DSAC). The method and the profile are overrides["method"]
        / overrides["profile"] if given, else the arguments, else the YAML's method; cfg.profile
        records the profile. Unknown keys, methods or profiles, wrong types and out-of-range
        values raise ValueError with one line; so does a YAML whose keys are not exactly the
        fields (less `profile`, which is not a YAML key but the choice among `profiles`).
    stored_config(values) -> LearnerConfig: a config as a checkpoint stored it (a dict; older
        files hold fewer keys): the paper values of its method under the stored keys, so a
        setting added since (mirror_augment, precision, ...) reads as the paper's (off); keys
        this code does not know any more are dropped. ValueError (one line) for bad values.
    DEFAULT_PROFILE ("tuned"): the profile of every entry point (train_local, the learner and
        actor nodes, train.sh, benchmarks.graph) unless told otherwise; the library's default
        is the paper's, so that load_config() is the paper's algorithm.
    METHODS, PROFILES, CRITICS, PRECISIONS; FIELDS (field name -> type); default_config_path()
        -> Path of the installed pdsac.yaml; field_docs(path=None) -> {field: the first line of
        its YAML comment} (the learner and actor nodes' parameter descriptions).
    parse_value(text) -> value: a `-p key:=value` string parsed the way ROS does (YAML).
    coerce(key, value, default, what): a value in the type of a default (the actor's own
        parameters use it).

The YAML is in ROS parameter-file format (`/**: ros__parameters: {...}`) so that the learner
node can pass the same file as --params-file.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_type_hints

import yaml

PRECISIONS = ("fp32", "bf16", "auto")  # the learner's precision option (pdsac_learner.accel)
METHODS = ("sac", "sac-p", "pdsac", "pdsac-p")
PROFILES = ("paper", "tuned")
DEFAULT_PROFILE = "tuned"
CRITICS = ("mlp", "categorical", "quantile")


@dataclass(frozen=True)
class LearnerConfig:
    """Every learner setting; values and meanings in config/pdsac.yaml (no defaults here)."""

    method: str
    profile: str
    critic: str
    prioritized: bool
    n_explorers: int
    actor_hidden: tuple[int, ...]
    critic_hidden: tuple[int, ...]
    log_std_min: float
    log_std_max: float
    actor_lr: float
    critic_lr: float
    alpha_lr: float
    batch_size: int
    gamma: float
    tau: float
    init_alpha: float
    target_entropy_per_dim: float
    n_step: int
    mirror_augment: float
    critic_warmup: int
    n_atoms: int
    v_min: float
    v_max: float
    n_quantiles: int
    top_quantiles_to_drop: int
    huber_kappa: float
    replay_capacity: int
    per_alpha: float
    per_beta0: float
    per_eps: float
    max_updates: int
    replay_ratio: float
    explorer_steps_per_update: float
    min_replay: int
    torch_threads: int
    precision: str
    compile: bool
    seed: int
    env: str
    world: str
    max_episode_steps: int
    checkpoint_every: int

    def __post_init__(self) -> None:
        for name, kind in FIELDS.items():
            object.__setattr__(self, name, _typed(name, getattr(self, name), kind))
        _check(self)

    def replace(self, **changes: Any) -> LearnerConfig:
        """A copy with `changes` applied and checked like a new config (only the named fields
        change: a new method's preset or a profile's values are load_config's job)."""
        unknown = sorted(set(changes) - set(FIELDS))
        if unknown:
            raise ValueError(f"unknown config key '{unknown[0]}'")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """{field: value} in field order, tuples as lists."""
        values = {name: getattr(self, name) for name in FIELDS}
        return {k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> LearnerConfig:
        """The config of a to_dict(): exactly the fields, else ValueError (one line)."""
        unknown = sorted(set(values) - set(FIELDS))
        if unknown:
            raise ValueError(f"unknown config key '{unknown[0]}'")
        missing = [name for name in FIELDS if name not in values]
        if missing:
            raise ValueError(f"config has no '{missing[0]}'")
        return cls(**values)


FIELDS: dict[str, Any] = get_type_hints(LearnerConfig)
_NOT_IN_YAML = ("profile",)  # the choice among the YAML's `profiles`, not a setting of its own

# Checks beyond the type; each returns True when the value is acceptable.
_RANGES: dict[str, tuple[str, Any]] = {
    "method": ("one of " + ", ".join(METHODS), lambda v: v in METHODS),
    "profile": ("one of " + ", ".join(PROFILES), lambda v: v in PROFILES),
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
    "critic_warmup": ("an integer >= 0", lambda v: v >= 0),
    "precision": ("one of " + ", ".join(PRECISIONS), lambda v: v in PRECISIONS),
}


def _positive_ints(value: tuple) -> bool:
    return len(value) > 0 and all(x > 0 for x in value)


def _typed(name: str, value: Any, kind: Any) -> Any:
    """`value` as the annotation `kind` asks (ints are fine for floats, lists for tuples)."""
    wrong = ValueError(f"config key '{name}' must be {_type_name(kind)}, got {value!r}")
    if kind is bool:
        if not isinstance(value, bool):
            raise wrong
    elif kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise wrong
    elif kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise wrong
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"config key '{name}' must be finite, got {value!r}")
    elif kind is str:
        if not isinstance(value, str):
            raise wrong
    else:  # tuple[int, ...]
        if not isinstance(value, list | tuple) or any(
                isinstance(x, bool) or not isinstance(x, int) for x in value):
            raise wrong
        value = tuple(value)
    return value


def _type_name(kind: Any) -> str:
    return getattr(kind, "__name__", None) if kind in (bool, int, float, str) else "a list of int"


def _check(cfg: LearnerConfig) -> None:
    for key, (expected, check) in _RANGES.items():
        if not check(getattr(cfg, key)):
            raise ValueError(f"config key '{key}' must be {expected}, got {getattr(cfg, key)!r}")
    if cfg.v_min >= cfg.v_max:
        raise ValueError(f"config needs v_min < v_max, got {cfg.v_min} >= {cfg.v_max}")
    if cfg.top_quantiles_to_drop >= 2 * cfg.n_quantiles:
        raise ValueError("config key 'top_quantiles_to_drop' must be < 2 * n_quantiles")
    if cfg.log_std_min >= cfg.log_std_max:
        raise ValueError("config needs log_std_min < log_std_max")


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
    unknown = [key for key in params if key not in FIELDS or key in _NOT_IN_YAML]
    if unknown:
        raise ValueError(f"config {path} has key '{unknown[0]}', which is no LearnerConfig field")
    missing = [key for key in FIELDS if key not in params and key not in _NOT_IN_YAML]
    if missing:
        raise ValueError(f"config {path} has no '{missing[0]}' (a LearnerConfig field)")
    return params, presets, profiles


def field_docs(path: str | Path | None = None) -> dict[str, str]:
    """{field: the trailing comment of its line in the YAML} (parameter descriptions)."""
    path = Path(path) if path is not None else default_config_path()
    docs: dict[str, str] = {}
    for line in path.read_text().splitlines():
        body, _, comment = line.partition("#")
        key = body.split(":", 1)[0].strip()
        if ":" in body and comment and key in FIELDS and key not in docs:
            docs[key] = comment.strip()
    docs.setdefault("profile", "pdsac.yaml profile: " + " | ".join(PROFILES))
    return docs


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
) -> LearnerConfig:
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

    values = dict(defaults, method=method, profile=profile)
    for key, value in list(changes.items()) + list(preset.items()) + list(overrides.items()):
        if key not in FIELDS or key in ("method", "profile"):
            raise ValueError(f"unknown config key '{key}'")
        values[key] = value
    return LearnerConfig(**values)


def stored_config(values: dict[str, Any]) -> LearnerConfig:
    """The LearnerConfig of a stored config dict (see the docstring)."""
    if not isinstance(values, dict):
        raise ValueError(f"stored config is a {type(values).__name__}, not a mapping")
    method = values.get("method")
    base = load_config(method if method in METHODS else None).to_dict()
    base.update({k: v for k, v in values.items() if k in FIELDS})
    return LearnerConfig.from_dict(base)
