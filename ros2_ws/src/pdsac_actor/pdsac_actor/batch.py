"""N concurrent episodes of one actor, fed by batched sim states (ROS-free).

The explorer with n_envs > 1 steps all of its sim's envs with one CommandBatch per control step
(hydrone_sim's batched lockstep). This module is what it does per env with each StateBatch:
observation, reward and termination from the shared NavTask, one NStepBuilder per env, and the
bookkeeping of each episode (return, steps, start stamp). An env whose episode ended is flagged
for a reset in the next command; the sim's answer then carries its step-0 state.

    episodes = BatchEpisodes(task, n_envs, n_step, gamma)
    while ...:
        reset = episodes.needs_reset()           # bool[N]: all True at first
        actions = policy(episodes.observations())  # float32[N, A] (rows of reset envs unused)
        state = sim.step(task.action_to_cmd(actions), reset)  # any object with the fields of
                                                 # hydrone_sim.vector.BatchState (+ stamp_ns)
        transitions, finished = episodes.update(state, actions, reset)
    episodes.abort_all() -> list[Finished]: the running episodes, cut short (sim lost).

Per env this computes exactly what the single-env actor loop computes (tested against it).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pdsac_learner.nstep import NStepBuilder


class Finished(NamedTuple):
    env: int
    episode_return: float
    steps: int
    outcome: str  # "arrived" | "collision" | "timeout" | "aborted"
    goal: np.ndarray  # float64[3]
    position: np.ndarray  # float64[3], at the last step
    duration: float  # s of simulated time


class BatchEpisodes:
    def __init__(self, task, n_envs: int, n_step: int, gamma: float) -> None:
        if n_envs < 1:
            raise ValueError(f"n_envs must be >= 1, got {n_envs}")
        self.task, self.n_envs = task, n_envs
        self.builders = [NStepBuilder(n_step, gamma) for _ in range(n_envs)]
        self._obs = [np.zeros(task.obs_dim, np.float32) for _ in range(n_envs)]
        self._running = np.zeros(n_envs, bool)
        self._returns = np.zeros(n_envs)
        self._steps = np.zeros(n_envs, np.int64)
        self._distance = np.zeros(n_envs)
        self._start_ns = np.zeros(n_envs, np.int64)
        self._goals = np.zeros((n_envs, 3))
        self._positions = np.zeros((n_envs, 3))
        self._last_ns = 0

    def needs_reset(self) -> np.ndarray:
        return ~self._running

    def observations(self) -> np.ndarray:
        """float32[N, obs_dim]: each env's current observation (one policy forward for all)."""
        return np.stack(self._obs)

    def update(self, state, actions: np.ndarray, reset: np.ndarray):
        """Takes the state answering a command (reset: the envs it reset) and the actions sent;
        returns (n-step transitions ready, episodes finished by this step)."""
        task, transitions, finished = self.task, [], []
        self._last_ns = state.stamp_ns
        for i in range(self.n_envs):
            ranges, position = state.ranges[i], state.positions[i]
            quaternion, goal = state.quaternions[i], state.goals[i]
            if reset[i]:  # the step-0 state of a new episode
                self._obs[i] = task.observe(ranges, position, quaternion, goal,
                                            np.zeros(task.act_dim, np.float32))
                self._running[i] = True
                self._returns[i], self._steps[i] = 0.0, 0
                self._distance[i] = task.distance(position, goal)  # for shaping, if enabled
                self._start_ns[i] = state.stamp_ns
                self._goals[i], self._positions[i] = goal, position
                self.builders[i].reset()
                continue
            if not self._running[i]:
                raise ValueError(f"env {i} stepped without a running episode (reset it first)")
            action = actions[i]
            next_obs = task.observe(ranges, position, quaternion, goal, action, self._obs[i])
            result = task.outcome(ranges, position, quaternion, goal, bool(state.in_contact[i]),
                                  int(state.steps[i]), float(self._distance[i]))
            self._distance[i] = task.distance(position, goal)
            self._returns[i] += result.reward
            self._steps[i] += 1
            self._positions[i] = position
            transitions += self.builders[i].add(self._obs[i], action.copy(), result.reward,
                                                next_obs, result.terminated, result.truncated)
            self._obs[i] = next_obs
            if result.terminated or result.truncated:
                finished.append(self._finish(i, result.outcome, state.stamp_ns))
        return transitions, finished

    def _finish(self, i: int, outcome: str, stamp_ns: int) -> Finished:
        self._running[i] = False
        return Finished(i, float(self._returns[i]), int(self._steps[i]), outcome,
                        self._goals[i].copy(), self._positions[i].copy(),
                        (stamp_ns - int(self._start_ns[i])) / 1e9)

    def abort_all(self) -> list[Finished]:
        """Ends every running episode as aborted; their n-step tails are dropped."""
        aborted = [self._finish(i, "aborted", self._last_ns)
                   for i in np.flatnonzero(self._running).tolist()]
        for builder in self.builders:
            builder.reset()
        return aborted

