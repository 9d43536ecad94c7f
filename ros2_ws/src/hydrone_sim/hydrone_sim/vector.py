"""N drones of one world stepped together: the ROS-free core of the sim node's batched lockstep
(/hydrone/batch/cmd -> /hydrone/batch/state) and of its single-env interface (env 0).

API:
    env_seed(seed, i) -> int: the seed of env i's stream for a node seed; env_seed(seed, 0) ==
        seed, so env 0 is seeded exactly as the single-env sim (and HydroneNavEnv.reset(seed)).
    VectorSim(world, sim_config, task_config, n_envs, seed=0)
      world: a World, a world setting (name, file, "random", spec file: world_source(world,
          sim_config.world_every)) or a hydrone_sim.generator.WorldSource (its own
          world_every). Generated rooms: one per env and per world_every resets, drawn from
          the env's stream as HydroneNavEnv does.
      sims (list of DroneSim), tasks (one NavTask per env, its world the env's room), task
          (tasks[0]), worlds (the envs' current rooms), rngs (one np.random.Generator per env),
      goals float64[N, 3], steps int64[N], episodes int64[N] (-1 before the first reset).
      reset_env(i, start=None, goal=None, seed=None): one env's reset, exactly as
          HydroneNavEnv.reset(seed=env_seed(seed, i), options=...) does for a training
          episode: reseed the sim from the env's stream, a random start (random_start) when
          neither start nor goal is given, the start (None: the world's), the goal (None:
          sampled away from the start). RuntimeError when no valid goal exists.
      step(cmds float64[N, 3], reset=None bool[N], goals=None float64[N, 3] (NaN rows:
          sample), seed=None) -> hydrone_sim.frames.BatchState: envs flagged in `reset` are reset (their command
          ignored), the others step one control period; then every env's state is read.
      state() -> BatchState of the current state (arrays owned by the VectorSim, overwritten
          by the next call: copy what you keep).
      close()

Each env is a HydroneNavEnv without the task's bookkeeping: the same seed, the same resets and
the same commands give the same ranges, poses and contacts bit for bit (tested), generated
rooms included. Envs share nothing but a fixed world; each DroneSim is its own pybullet client.
"""

from __future__ import annotations

import numpy as np

from hydrone_sim.config import SimConfig, TaskConfig
from hydrone_sim.frames import BatchState
from hydrone_sim.generator import WorldSource, world_source
from hydrone_sim.quiet_import import import_drone_sim
from hydrone_sim.task import NavTask
from hydrone_sim.world import World


def env_seed(seed: int, i: int) -> int:
    """Seed of env i: SeedSequence([seed, i]) equals SeedSequence(seed) for i = 0 (trailing zero
    words do not change its state), so env 0 keeps the node seed; others get distinct streams
    that do not repeat another node's env 0 (seed + i would: actors use seed + actor_id)."""
    if i == 0:
        return int(seed)
    state = np.random.SeedSequence([int(seed), int(i)]).generate_state(2, np.uint32)
    return int(state[0]) | (int(state[1]) & 0x7FFF_FFFF) << 32  # < 2**63, fits an int64


class VectorSim:
    def __init__(
        self,
        world: World | WorldSource | str,
        sim_config: SimConfig,
        task_config: TaskConfig,
        n_envs: int,
        seed: int = 0,
    ) -> None:
        if not isinstance(n_envs, int) or n_envs < 1:
            raise ValueError(f"n_envs must be an integer >= 1, got {n_envs!r}")
        drone_sim = import_drone_sim()
        if isinstance(world, WorldSource):
            self.source = world
        else:
            self.source = world_source(world, sim_config.world_every)
        self.n_envs, self.world = n_envs, self.source.initial
        world = self.world
        self.worlds = [world] * n_envs
        self.tasks = [NavTask(world, task_config, sim_config) for _ in range(n_envs)]
        self.task = self.tasks[0]
        self.sims = []
        try:
            for _ in range(n_envs):
                self.sims.append(drone_sim(world, sim_config))
        except BaseException:
            self.close()
            raise
        self.n_ranges = self.task.n_ranges
        self.rngs = [np.random.default_rng(env_seed(seed, i)) for i in range(n_envs)]
        self.goals = np.zeros((n_envs, 3))
        self.steps = np.zeros(n_envs, np.int64)
        self.episodes = np.full(n_envs, -1, np.int64)
        self._since_seed = np.zeros(n_envs, np.int64)  # resets since the stream was seeded
        self._ranges = np.empty((n_envs, self.n_ranges), np.float32)
        self._positions = np.empty((n_envs, 3))
        self._quaternions = np.empty((n_envs, 4))
        self._contact = np.empty(n_envs, np.uint8)

    def reseed(self, i: int, seed: int) -> None:
        """Restarts env i's stream from the node seed `seed` (as ResetSim's use_seed)."""
        self.rngs[i] = np.random.default_rng(env_seed(seed, i))
        self._since_seed[i] = 0

    def reset_env(self, i: int, start=None, goal=None, seed: int | None = None) -> None:
        if seed is not None:
            self.reseed(i, seed)
        rng, sim, task = self.rngs[i], self.sims[i], self.tasks[i]
        room = self.source.next_world(rng, int(self._since_seed[i]))
        self._since_seed[i] += 1
        if room is not None:  # as HydroneNavEnv.reset: the room first, then the sim's seed
            self.worlds[i] = task.world = room
            sim.set_world(room)
        sim.reseed_from(rng)
        if start is None and goal is None:  # a training episode, as HydroneNavEnv.reset
            start, goal = task.sample_episode(rng)
        sim.reset(start)
        if goal is None:
            goal = task.sample_goal(rng, start=sim.pose[0])
        self.goals[i] = goal
        self.episodes[i] += 1
        self.steps[i] = 0

    def step(self, cmds, reset=None, goals=None, seed: int | None = None) -> BatchState:
        cmds = np.asarray(cmds, dtype=np.float64)
        if cmds.shape != (self.n_envs, 3):
            raise ValueError(f"expected commands of shape ({self.n_envs}, 3), got {cmds.shape}")
        for i, sim in enumerate(self.sims):
            if reset is not None and reset[i]:
                goal = None if goals is None or np.isnan(goals[i, 0]) else goals[i]
                self.reset_env(i, None, goal, seed)
            else:
                sim.step(cmds[i])
                self.steps[i] += 1
        return self.state()

    def state(self) -> BatchState:
        for i, sim in enumerate(self.sims):
            self._ranges[i] = sim.ranges()
            self._positions[i], self._quaternions[i] = sim.pose
            self._contact[i] = sim.in_contact()
        return BatchState(self._ranges, self._positions, self._quaternions, self._contact,
                          self.steps, self.episodes, self.goals)

    def close(self) -> None:
        for sim in self.sims:
            sim.close()
