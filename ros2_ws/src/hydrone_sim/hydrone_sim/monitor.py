"""A collision monitor: the policy's forward command limited by what the scan shows ahead, as
nav2's collision_monitor slows a robot before its footprint meets a return (not in the paper).

API:
    CollisionMonitor(task, margin=0.05, horizon=0.4): for a NavTask (its sim's lidar fan,
        range_max and max_linear, its collision_range).
      clearance(obs, shifts float64[k]) -> float64[k]: the nearest distance (m) from the body
          moved `shift` m along its x axis to the scan's outline (hydrone_sim.outline: the
          returns and the segments between neighbouring returns: a wall between two beams is
          where they say it is).
      limit(obs, action) -> float32[3]: action with linear_x scaled down so that, flown for
          `horizon` s, the clearance (checked at SAMPLES points on the way) stays at least
          collision_range + margin, or, already nearer, does not shrink; the turn and the
          climb pass unchanged (turning on the spot moves no return nearer).
      interventions: how many limit() calls scaled the command.
    Monitored(policy, monitor): a Policy (obs -> action) whose actions go through
        monitor.limit; reset() and act(obs, deterministic) pass through (evaluation, DAgger's
        flights and the navigator fly it like the bare policy).

The observation's first n_beams values are the scan (NavTask.observe: range / range_max,
clipped to 1; 1 is no return). A return between beams is unseen: the outline is the best the
scan knows. The monitor never turns: a blocked policy must turn away itself (DAgger with
`imitation --monitor` teaches it there, docs/experiments.md E33).
"""

from __future__ import annotations

import numpy as np

from hydrone_sim.outline import Outline

SAMPLES = 5  # points checked along the horizon's way
_SLACK = 1e-3  # m: a clearance this much below the bound still passes (float noise)


class CollisionMonitor:
    def __init__(self, task, margin: float = 0.05, horizon: float = 0.4) -> None:
        if not (np.isfinite(margin) and margin >= 0):
            raise ValueError(f"the collision monitor's margin must be >= 0 m, got {margin}")
        if not (np.isfinite(horizon) and horizon > 0):
            raise ValueError(f"the collision monitor's horizon must be > 0 s, got {horizon}")
        sim = task.sim_config
        self._outline = Outline(sim.n_beams, sim.fov, sim.range_max)
        self.max_linear = sim.max_linear
        self.bound = task.config.collision_range + margin
        self.margin, self.horizon = margin, horizon
        self._fractions = np.linspace(0.0, 1.0, SAMPLES + 1)
        self.interventions = 0

    def clearance(self, obs, shifts) -> np.ndarray:
        x = np.asarray(shifts, dtype=np.float64).reshape(-1)
        return self._outline.clearance(obs, np.stack([x, np.zeros_like(x)], axis=1))

    def limit(self, obs, action) -> np.ndarray:
        action = np.array(action, dtype=np.float32).reshape(-1)
        way = float(action[0]) * self.max_linear * self.horizon
        if way == 0.0:
            return action
        clearance = self.clearance(obs, self._fractions * way)
        floor = min(self.bound, clearance[0]) - _SLACK
        short = np.flatnonzero(clearance[1:] < floor)
        if len(short):
            action[0] *= self._fractions[short[0]]  # the last point of the way still clear
            self.interventions += 1
        return action


class Monitored:
    """A policy flown through a CollisionMonitor (module docstring)."""

    def __init__(self, policy, monitor: CollisionMonitor) -> None:
        self.policy, self.monitor = policy, monitor
        act = getattr(policy, "act", None)
        self._act = act if callable(act) else (lambda obs, deterministic=True: policy(obs))

    def reset(self) -> None:
        if callable(getattr(self.policy, "reset", None)):
            self.policy.reset()

    def act(self, obs, deterministic: bool = True) -> np.ndarray:
        return self.monitor.limit(obs, self._act(obs, deterministic=deterministic))

    def __call__(self, obs) -> np.ndarray:
        return self.act(obs)
