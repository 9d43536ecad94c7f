"""What evaluation flies: any callable obs -> action (Policy), or a learner checkpoint's
deterministic policy (CheckpointPolicy: tanh of the Gaussian mean).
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
        from pdsac_learner.policy import GaussianPolicy

        self.path = Path(path)
        try:
            payload = load_checkpoint(self.path)
        except CheckpointError as err:
            raise EvaluationError(one_line(err)) from None
        try:
            arch = payload["architecture"]["policy"]
            self.policy = GaussianPolicy(arch["obs_dim"], arch["act_dim"], arch["hidden"],
                                         arch["log_std_min"], arch["log_std_max"])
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
