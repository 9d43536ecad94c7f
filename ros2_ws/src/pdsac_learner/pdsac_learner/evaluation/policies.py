"""What evaluation flies: any callable obs -> action (Policy; one with reset() is told when an
episode starts), or a learner checkpoint's deterministic policy (CheckpointPolicy: tanh of the
Gaussian mean, or a recurrent student's action, its memory reset at each episode's start), or
several checkpoints' policies flown as one (EnsemblePolicy: the mean of their actions, each
member keeping its own memory).
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from pdsac_learner.evaluation.trials import EvaluationError, one_line


@runtime_checkable
class Policy(Protocol):
    """Anything that maps one observation float32[obs_dim] to one action in [-1, 1]^act_dim."""

    def __call__(self, obs: np.ndarray) -> np.ndarray: ...


class CheckpointPolicy:
    """The deterministic policy (tanh of the mean) of a learner checkpoint."""

    def __init__(self, path: str | Path, obs_dim: int | None = None, act_dim: int = 3):
        from pdsac_learner.checkpoint import CheckpointError, load_checkpoint
        from pdsac_learner.policy import RecurrentPolicy, build_policy

        self.path = Path(path)
        try:
            payload = load_checkpoint(self.path)
        except CheckpointError as err:
            raise EvaluationError(one_line(err)) from None
        try:
            arch = payload["architecture"]["policy"]
            self.policy = build_policy(arch)
        except (KeyError, TypeError, ValueError) as err:
            raise EvaluationError(
                f"checkpoint {self.path} has no usable policy architecture ({one_line(err)})"
            ) from None
        if obs_dim is not None and (self.policy.obs_dim, self.policy.act_dim) != (obs_dim, act_dim):
            raise EvaluationError(
                f"checkpoint {self.path} has a policy for obs_dim {self.policy.obs_dim}, "
                f"act_dim {self.policy.act_dim}; this world's task needs obs_dim {obs_dim}, "
                f"act_dim {act_dim} (pass the observation settings of its training, e.g. "
                f"--sim-param observe_altitude:=true, as in its run's sim_params.yaml)"
            )
        try:
            self.policy.load_state_dict(payload["agent"]["policy"])
        except (KeyError, TypeError, RuntimeError) as err:
            raise EvaluationError(
                f"checkpoint {self.path} policy weights do not fit its architecture "
                f"({one_line(err).split('. ')[0]})"
            ) from None
        self.policy.eval()
        self.config = payload.get("config", {})
        self.extra = payload.get("extra", {})
        self.updates = int(payload.get("agent", {}).get("updates", 0))
        self.recurrent = isinstance(self.policy, RecurrentPolicy)

    def reset(self) -> None:
        """An episode starts: a recurrent policy forgets (evaluation.loop.run_trial calls it)."""
        if self.recurrent:
            self.policy.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.policy.act(obs, deterministic=True)


class EnsemblePolicy:
    """Several checkpoints' deterministic policies as one: each member sees every observation
    (a recurrent one keeps its own memory), the action is the mean of theirs (in [-1, 1] as
    each of them is). Its method, config, extra and updates are the first member's."""

    def __init__(self, members: list[CheckpointPolicy]):
        if len(members) < 2:
            raise EvaluationError(f"an ensemble needs at least 2 checkpoints, got {len(members)}")
        dims = {(m.policy.obs_dim, m.policy.act_dim) for m in members}
        if len(dims) > 1:
            raise EvaluationError("the ensemble's checkpoints have policies of different "
                                  f"(obs_dim, act_dim): {sorted(dims)}")
        self.members = list(members)
        first = self.members[0]
        self.path, self.config, self.extra, self.updates = (first.path, first.config,
                                                             first.extra, first.updates)

    def reset(self) -> None:
        for member in self.members:
            member.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.mean([member(obs) for member in self.members], axis=0).astype(np.float32)


def as_policy(obj) -> Policy:
    """A Policy from anything with `.act(obs, deterministic)` (GaussianPolicy, sac.Agent) used
    deterministically, or from a callable obs -> action as it is."""
    act = getattr(obj, "act", None)
    if callable(act):
        return lambda obs: act(obs, deterministic=True)
    if callable(obj):
        return obj
    raise EvaluationError(f"{type(obj).__name__} is neither a policy nor a callable")
