"""Agent checkpoints: one torch.save file, written atomically, validated on load.

API:
    save_checkpoint(path, agent, extra=None) -> Path
        Writes {format, version, architecture, config (agent.cfg.to_dict()), agent (networks,
        target networks, optimizers, log-temperature, update counter), rng (torch, numpy
        global, python), extra} to path via a temporary file in the same folder and
        os.replace, so a crash never leaves a half-written checkpoint under the final name.
    load_checkpoint(path, agent=None, restore_rng=True) -> dict
        Reads and checks the file; with `agent`, checks the architecture and loads the state
        into it (and the RNG states unless restore_rng=False). Returns the checkpoint dict
        (its "config", a dict, rebuilds a matching Agent through config.stored_config, which
        also reads the configs of files written before LearnerConfig, with fewer keys; its
        "extra" holds the caller's counters).
    load_policy(path, agent) -> dict
        Loads only the checkpoint's policy weights into agent (a new run that starts from a
        trained policy: its critics, temperature, optimizers and counters stay as they are);
        the policies' architectures must match. Returns the checkpoint dict.
    agent_from_checkpoint(path, mirror=None) -> (Agent, dict): a checkpoint trained with
        mirror_augment > 0 needs the task's mirror (NavTask.mirror()) to rebuild its Agent.
    agent_from_payload(payload, path, mirror=None) -> Agent: the same for a payload already read
        (a caller that looks at the architecture first reads the file once).
    CheckpointError(ValueError): the one-line error for every unreadable, truncated, foreign or
        mismatching file.

The replay memory is not included (as in most RL libraries): a resumed run refills it. Files
load with torch.load(weights_only=True): only tensors and plain Python values, no pickled code.
"""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import torch

from pdsac_learner.atomic import write_atomic
from pdsac_learner.config import stored_config

FORMAT = "pdsac-checkpoint"
VERSION = 1


class CheckpointError(ValueError):
    """A checkpoint that cannot be used, with a one-line reason."""


def _rng_state() -> dict:
    kind, keys, pos, has_gauss, cached = np.random.get_state()
    return {
        "torch": torch.get_rng_state(),
        "numpy": {"kind": kind, "keys": torch.from_numpy(keys.astype(np.int64)), "pos": int(pos),
                  "has_gauss": int(has_gauss), "cached": float(cached)},
        "python": random.getstate(),
    }


def _set_rng_state(state: dict) -> None:
    torch.set_rng_state(state["torch"])
    n = state["numpy"]
    keys = n["keys"].numpy().astype(np.uint32)
    np.random.set_state((n["kind"], keys, n["pos"], n["has_gauss"], n["cached"]))
    version, internal, gauss = state["python"]
    random.setstate((version, tuple(internal), gauss))


def save_checkpoint(path: str | Path, agent, extra: dict | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "architecture": agent.architecture(),
        "config": agent.cfg.to_dict(),
        "agent": agent.state_dict(),
        "rng": _rng_state(),
        "extra": dict(extra or {}),
    }
    return write_atomic(path, lambda f: torch.save(payload, f))


def _first_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return text[0] if text else type(err).__name__


def _differences(theirs: dict, ours: dict) -> str:
    keys = sorted(set(theirs) | set(ours))
    diffs = [f"{k}: {theirs.get(k)!r} vs {ours.get(k)!r}" for k in keys
             if theirs.get(k) != ours.get(k)]
    return "; ".join(diffs)


def load_checkpoint(path: str | Path, agent=None, restore_rng: bool = True) -> dict:
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises RuntimeError, EOFError, UnpicklingError, ...
        raise CheckpointError(
            f"checkpoint {path} is truncated or corrupt ({_first_line(err)})"
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not a PDSAC checkpoint")
    if payload.get("version") != VERSION:
        raise CheckpointError(
            f"checkpoint {path} has version {payload.get('version')}, this code reads {VERSION}"
        )
    if agent is not None:
        _load_into(agent, payload, path, restore_rng)
    return payload


def _load_into(agent, payload: dict, path: Path, restore_rng: bool) -> None:
    ours = agent.architecture()
    if payload["architecture"] != ours:
        raise CheckpointError(
            f"checkpoint {path} does not match this agent: "
            f"{_differences(payload['architecture'], ours)}"
        )
    try:
        agent.load_state_dict(payload["agent"])
    except (KeyError, RuntimeError, ValueError) as err:
        raise CheckpointError(
            f"checkpoint {path} has unusable agent state ({_first_line(err)})"
        ) from None
    if restore_rng:
        _set_rng_state(payload["rng"])


def load_policy(path: str | Path, agent) -> dict:
    """The checkpoint's policy weights into agent.policy; nothing else of either changes."""
    from pdsac_learner.policy import policy_architecture

    payload = load_checkpoint(path)
    theirs = payload["architecture"].get("policy")
    ours = policy_architecture(agent.policy)
    if theirs != ours:
        raise CheckpointError(f"the policy of {path} does not match this agent's: "
                              f"{_differences(theirs or {}, ours)}")
    try:
        agent.policy.load_state_dict(payload["agent"]["policy"])
    except (KeyError, RuntimeError, ValueError) as err:
        raise CheckpointError(
            f"checkpoint {path} has unusable policy weights ({_first_line(err)})"
        ) from None
    return payload


def agent_from_checkpoint(path: str | Path, mirror=None):
    """A new Agent built from the checkpoint's own config, with its state loaded."""
    payload = load_checkpoint(path)
    return agent_from_payload(payload, path, mirror), payload


def agent_from_payload(payload: dict, path: str | Path, mirror=None):
    """agent_from_checkpoint for a payload already read by load_checkpoint (path: for errors)."""
    from pdsac_learner.sac import Agent

    arch = payload["architecture"]
    try:
        cfg = stored_config(payload.get("config"))
    except ValueError as err:
        raise CheckpointError(f"checkpoint {path} has an unusable config ({err})") from None
    if cfg.mirror_augment > 0.0 and mirror is None:
        raise CheckpointError(f"checkpoint {path} was trained with mirror_augment "
                              f"{cfg.mirror_augment}: pass the task's mirror "
                              f"(NavTask.mirror()) to rebuild its agent")
    agent = Agent(cfg, arch["obs_dim"], arch["act_dim"], mirror=mirror)
    _load_into(agent, payload, Path(path), restore_rng=True)
    return agent
