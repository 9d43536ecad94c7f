"""Gymnasium env of the task: `gymnasium.make("HydroneNav-v0", world="env2", ...)`.

API:
    HydroneNavEnv(world=None, sim_config=None, task_config=None, eval_mode=False,
                  render_mode=None)
        world: a bundled world name, a path to a world file, or a World; "random" or a
            generator spec file (hydrone_sim.generator): a fresh room on the first reset and
            then every sim_config.world_every resets, drawn from the env's np_random (so the
            same seed gives the same rooms); None: sim_config's world (default env1). sim_config / task_config: SimConfig / TaskConfig instances or
            {field: value} dicts applied over config/sim.yaml. eval_mode: goals are the world's
            fixed evaluation targets in turn (target i on the i-th reset since the last
            seeded one) instead of samples.
    reset(seed=None, options=None) -> (obs, info)
        options: {"goal": xyz} sets the goal; {"start": (position, quaternion xyzw) or
        position} sets the start (default: the world's; in a training episode, one with neither
        option outside eval_mode, a random pose with probability random_start, as the sim node
        does). The seed drives goal sampling, random starts and the
        sim's noise: the same seed and actions give the same trajectory bit for bit.
    step(action) -> (obs, reward, terminated, truncated, info); action float32[3] in [-1, 1],
        order [linear_x, angular_z, linear_z].
    info: outcome ("running" | "arrived" | "collision" | "timeout"), position float64[3], goal
        float64[3], distance (m), step.
    Attributes: task (NavTask), sim (DroneSim), world (World: the current room), source
        (hydrone_sim.generator.WorldSource), sim_config, task_config, goal.
Observation, reward and termination: hydrone_sim.task (truncation after max_steps is the
task's, so no TimeLimit wrapper is registered).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np

from hydrone_sim.config import SimConfig, TaskConfig, make_configs
from hydrone_sim.generator import world_source
from hydrone_sim.physics import DroneSim
from hydrone_sim.task import NavTask
from hydrone_sim.world import World, quaternion_from_rpy


class HydroneNavEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(
        self,
        world: str | World | None = None,
        sim_config: SimConfig | dict[str, Any] | None = None,
        task_config: TaskConfig | dict[str, Any] | None = None,
        eval_mode: bool = False,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r} is not supported (none is)")
        sim_cfg, task_cfg = make_configs(sim_config, task_config)
        self.source = world_source(world or sim_cfg.world, sim_cfg.world_every)
        self.world = self.source.initial
        if world is not None:  # keep the config's record of the world truthful
            source = str(self.world.path) if isinstance(world, World) else str(world)
            sim_cfg = dataclasses.replace(sim_cfg, world=source)
        self.sim_config, self.task_config = sim_cfg, task_cfg
        self.sim = DroneSim(self.world, sim_cfg)
        self.task = NavTask(self.world, task_cfg, sim_cfg)
        self.eval_mode = eval_mode
        low, high = self.task.observation_bounds()
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        self._resets = 0
        self.goal = self.world.eval_targets[0].copy()
        self._steps = 0
        self._distance = 0.0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._resets = 0  # a seeded reset restarts the evaluation cycle too
        options = dict(options or {})
        unknown = sorted(set(options) - {"goal", "start"})
        if unknown:
            raise ValueError(f"unknown reset option {unknown[0]!r} (known: goal, start)")
        room = self.source.next_world(self.np_random, self._resets)  # None: a fixed world
        if room is not None:  # as VectorSim.reset_env: the room first, then the sim's seed
            self.world = self.task.world = room
            self.sim.set_world(room)
        self.sim.reseed_from(self.np_random)
        start = _start_pose(options["start"]) if "start" in options else None
        goal = None
        if start is None and "goal" not in options and not self.eval_mode:
            start, goal = self.task.sample_episode(self.np_random)  # training episodes only
        self.sim.reset(start)
        position, quaternion = self.sim.pose
        if "goal" in options:
            goal = np.asarray(options["goal"], dtype=np.float64)
            if goal.shape != (3,) or not np.all(np.isfinite(goal)):
                raise ValueError(f"goal must be 3 finite numbers, got {options['goal']!r}")
            self.goal = goal.copy()
        elif goal is not None:
            self.goal = goal
        elif self.eval_mode:
            targets = self.world.eval_targets
            self.goal = targets[self._resets % len(targets)].copy()
        else:
            self.goal = self.task.sample_goal(self.np_random, start=position)
        self._resets += 1
        self._steps = 0
        ranges = self.sim.ranges()
        self._distance = self.task.distance(position, self.goal)
        obs = self.task.observe(ranges, position, quaternion, self.goal, None)
        self._obs = obs  # the earlier scans of the next observation (scan_history > 1)
        return obs, self._info("running", position)

    def step(self, action):
        action = np.minimum(np.maximum(np.asarray(action, dtype=np.float32), -1.0), 1.0)
        self.sim.step(self.task.action_to_cmd(action))
        self._steps += 1
        ranges = self.sim.ranges()
        position, quaternion = self.sim.pose
        result = self.task.outcome(
            ranges, position, quaternion, self.goal, self.sim.in_contact(), self._steps,
            prev_distance=self._distance,
        )  # fmt: skip
        self._distance = self.task.distance(position, self.goal)
        obs = self.task.observe(ranges, position, quaternion, self.goal, action, self._obs)
        self._obs = obs
        info = self._info(result.outcome, position)
        return obs, result.reward, result.terminated, result.truncated, info

    def _info(self, outcome: str, position: np.ndarray) -> dict[str, Any]:
        return {
            "outcome": outcome,
            "position": position,
            "goal": self.goal.copy(),
            "distance": self._distance,
            "step": self._steps,
        }

    def close(self) -> None:
        self.sim.close()


def _start_pose(start) -> tuple[np.ndarray, np.ndarray]:
    """(position, quaternion) from an options["start"] of either form."""
    if isinstance(start, tuple | list) and len(start) == 2:
        position = np.asarray(start[0], dtype=np.float64)
        quaternion = np.asarray(start[1], dtype=np.float64)
    else:
        position, quaternion = np.asarray(start, dtype=np.float64), quaternion_from_rpy(0, 0, 0)
    if position.shape != (3,) or quaternion.shape != (4,):
        raise ValueError("start must be (position[3], quaternion[4] xyzw) or a position[3]")
    return position, quaternion
