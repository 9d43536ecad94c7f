"""The paper's navigation task: observation, reward, termination, goals (shared by the gym env
and the ROS actor node, so both compute the very same numbers).

API:
    NavTask(world, config=TaskConfig(), sim_config=SimConfig())
      world: the World goals are drawn in (an attribute: HydroneNavEnv and VectorSim set it
          to the sim's room whenever a generated room replaces it). None: mapless (a robot's
          navigator): observe / outcome / action_to_cmd / check_state work, goal sampling and
          eval targets do not, and positions and goals are only checked to be finite.
      obs_dim = n_ranges + 3 (+ 1 with observe_altitude, + 3 with include_prev_action,
          + (scan_history - 1) * n_ranges, + scan_grid ** 2); act_dim = 3; n_ranges = n_beams
          (+ 2 with vertical_rangefinders)
      eval_targets -> float64[n, 3]: the world's fixed evaluation targets.
      action_to_cmd(action) -> float64[3]: action in [-1, 1]^3, order [linear_x, angular_z,
          linear_z] (clipped), scaled by the limits to (m/s, rad/s, m/s).
      observe(ranges, position, quaternion, goal, prev_action=None, prev_obs=None)
          -> float32[obs_dim]; prev_obs: the observation of the step before (None at a reset),
          which the earlier scans come from when scan_history > 1 (ignored otherwise)
      outcome(ranges, position, quaternion, goal, in_contact, step, prev_distance=None)
          -> StepResult(reward, terminated, truncated, outcome)
      distance(position, goal) -> float: 3-D distance (m).
      sample_goal(rng: np.random.Generator, start=None) -> float64[3]
      sample_episode(rng) -> (start, goal): a training episode; start is None (the world's
          start) or (position float64[3], quaternion float64[4]) when random_start draws one.
      sample_narrow(rng) -> ((position, quaternion), goal) | None: a random-start episode
          that needs a way narrower than narrow_width (what narrow_fraction draws).
      observation_bounds() -> (low float32[obs_dim], high float32[obs_dim]); the distance's
          bound is the diagonal of the world's bounding box (World.extent_diagonal). What
          observe() can produce; the learner rejects experience outside them.
      check_state(ranges, position, quaternion, goal): raises OutOfBounds (one line) unless
          the values could come from this world's sim: ranges >= 0 (+inf and NaN allowed, see
          observe), position and goal finite and inside World.extent(), unit quaternion. Works
          on one env or a batch (leading dims); then observe() stays within the bounds.
      check_commands(cmds float64[..., 3]): raises OutOfBounds unless finite and within the
          velocity limits (what action_to_cmd can produce); check_goals(goals [..., 3]) the
          same for goals (finite, inside World.extent()).
      mirror() -> Mirror(obs_index int64[obs_dim], obs_sign float32[obs_dim],
          act_sign float32[act_dim]): the left-right reflection of the body frame; the
          mirrored observation is obs[obs_index] * obs_sign, the mirrored action a * act_sign.

`ranges` are m, float32 as DroneSim.scan() / LaserScan give them: the n_beams horizontal beams,
followed by (up, down) when the sim config has vertical_rangefinders. `position` float64[3],
`quaternion` float64[4] (x, y, z, w), `goal` float64[3], all in the odom (world) frame.

Observation (float32), in this order:
    ranges / range_max, clipped to [0, 1]  (+inf, no return -> 1; NaN -> range_min / range_max)
    distance to the goal                    m, 3-D
    yaw error                               rad, atan2(dy, dx) - yaw, wrapped to [-pi, pi]
    elevation error                         rad, atan2(dz, hypot(dx, dy)) - pitch, wrapped
    altitude                                only with observe_altitude: (z - z_min) /
                                            (z_max - z_min), clipped to [0, 1]
    previous action (3)                     only with include_prev_action (zeros at step 0)
    earlier scans ((scan_history - 1) x n)  only with scan_history > 1: the scans of the steps
                                            before, newest first, as the first block (at a
                                            reset, without prev_obs, this scan repeated): a
                                            short memory for a policy that is otherwise
                                            reactive (not in the paper)
    scan grid (scan_grid ** 2)              only with scan_grid > 0: the clearance of each
                                            point of outline.grid_points(scan_grid,
                                            scan_grid_extent) to this scan's outline
                                            / scan_grid_range, clipped to 1 (not in the paper)

Outcome of a step (`step` = control steps since the reset, this one included):
    collision  min horizontal range < collision_range (NaN counts as range_min), z < z_min,
               z > z_max, or in_contact (collision_cause: which) -> collision_reward, terminated
    arrived    distance < arrival_radius, no collision -> arrival_reward, terminated
    timeout    step >= max_steps otherwise             -> step_reward, truncated
    running    otherwise                               -> step_reward
plus shaping * (prev_distance - distance) on every step when shaping != 0 and prev_distance is
given (progress shaping), and - clearance_penalty * max(0, clearance_margin - nearest) with the
nearest horizontal return (clearance shaping, not in the paper): both for training only, every
reported number uses shaping = clearance_penalty = 0.

Goals: uniform in the world's goal region, rejected while closer than goal_clearance to any
obstacle surface (World.clearance, exact signed distances) or, when `start` is given, closer
than min_goal_distance to it.

Training starts (random_start > 0, a deviation from the paper, whose episodes all start at the
world's start): with that probability a pose drawn like a goal (same region and clearance) with
a uniform yaw, so that many training goals lie behind an obstacle. With start_radius > 0 the goal
is drawn first and the random start within start_radius of it (at least min_goal_distance away):
a reverse curriculum, so that goals in tight pockets are reached early in training and their
value spreads to longer ways in. With narrow_fraction > 0, that fraction of the random starts
is drawn (sample_narrow) among the cells from which every way to the goal narrows below
narrow_width somewhere while one keeps REACH_CLEARANCE (0.7 m): a curriculum of the narrow ways
(widest passage under 1.1 m) on which generated-room policies fail. Evaluation never uses any.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from hydrone_sim.config import SimConfig, TaskConfig
from hydrone_sim.narrow import NarrowGrid, sample_narrow
from hydrone_sim.outline import Outline, grid_mirror, grid_points
from hydrone_sim.world import World, quaternion_from_rpy

OUTCOMES = ("running", "arrived", "collision", "timeout")

_GOAL_BATCH = 16  # candidates per try: most are valid, so keep the batch small
_GOAL_MAX_BATCHES = 2000


class OutOfBounds(ValueError):
    """A value this task cannot produce or consume (the message says which and why)."""


class Mirror(NamedTuple):
    """Index map and signs of the left-right reflection (body y -> -y) of observations and
    actions: what a drone would sense and do in the mirror image of its world."""

    obs_index: np.ndarray  # int64[obs_dim]
    obs_sign: np.ndarray  # float32[obs_dim]
    act_sign: np.ndarray  # float32[act_dim]


class StepResult(NamedTuple):
    reward: float
    terminated: bool
    truncated: bool
    outcome: str  # one of OUTCOMES


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


def yaw_pitch(quaternion) -> tuple[float, float]:
    """Yaw and pitch (rad, ZYX Euler) of an xyzw quaternion."""
    x, y, z, w = np.asarray(quaternion, dtype=np.float64).tolist()
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    return yaw, pitch


class NavTask:
    act_dim = 3

    def __init__(
        self,
        world: World | None,
        config: TaskConfig | None = None,
        sim_config: SimConfig | None = None,
    ) -> None:
        self.world = world
        self.config = config or TaskConfig()
        self.sim_config = sim = sim_config or SimConfig()
        self.n_beams = sim.n_beams
        self.n_ranges = sim.n_beams + (2 if sim.vertical_rangefinders else 0)
        cfg = self.config
        # Index of the altitude (None without it), then where the previous action starts.
        self._altitude = self.n_ranges + 3 if cfg.observe_altitude else None
        self._prev = self.n_ranges + 3 + (1 if cfg.observe_altitude else 0)
        # Where the earlier scans start (scan_history - 1 blocks of n_ranges; none at 1).
        self._history = self._prev + (3 if cfg.include_prev_action else 0)
        # Where the scan grid starts (scan_grid ** 2 cells; none at 0).
        self._grid = self._history + (cfg.scan_history - 1) * self.n_ranges
        self.obs_dim = self._grid + cfg.scan_grid**2
        if cfg.scan_grid:
            self._outline = Outline(sim.n_beams, sim.fov, sim.range_max)
            self._grid_points = grid_points(cfg.scan_grid, cfg.scan_grid_extent)
        self._band = (cfg.z_min, 1.0 / (cfg.z_max - cfg.z_min))
        self._limits = np.array([sim.max_linear, sim.max_angular, sim.max_vertical])
        self._range_min, self._range_max = sim.range_min, sim.range_max
        # Ranges are float32 (LaserScan's type): compare them with the float32 threshold, so a
        # return of exactly collision_range is not a collision.
        self._collision_range = float(np.float32(self.config.collision_range))
        # Where a drone or goal of this world can be; None (no world: a robot's navigator,
        # mapless): positions and goals need only be finite.
        self._extent = world.extent() if world is not None else None
        self._narrow = None  # sample_narrow's NarrowGrid of self.world, built on first use

    @property
    def eval_targets(self) -> np.ndarray:
        return self.world.eval_targets.copy()

    def action_to_cmd(self, action) -> np.ndarray:
        action = np.asarray(action, dtype=np.float64)
        return np.minimum(np.maximum(action, -1.0), 1.0) * self._limits  # np.clip is slower

    @staticmethod
    def distance(position, goal) -> float:
        dx, dy, dz = np.subtract(goal, position, dtype=np.float64).tolist()
        return math.sqrt(dx * dx + dy * dy + dz * dz)

    def observe(self, ranges, position, quaternion, goal, prev_action=None,
                prev_obs=None) -> np.ndarray:
        ranges = np.asarray(ranges, dtype=np.float32)
        if ranges.shape != (self.n_ranges,):
            raise ValueError(f"expected {self.n_ranges} ranges, got shape {ranges.shape}")
        obs = np.empty(self.obs_dim, dtype=np.float32)
        n = self.n_ranges
        if np.isnan(ranges).any():
            ranges = np.nan_to_num(ranges, nan=self._range_min)  # a copy: never edit the caller's
        np.minimum(ranges, self._range_max, out=obs[:n])
        obs[:n] *= 1.0 / self._range_max

        dx, dy, dz = np.subtract(goal, position, dtype=np.float64).tolist()
        yaw, pitch = yaw_pitch(quaternion)
        obs[n] = math.sqrt(dx * dx + dy * dy + dz * dz)
        obs[n + 1] = _wrap(math.atan2(dy, dx) - yaw)
        obs[n + 2] = _wrap(math.atan2(dz, math.hypot(dx, dy)) - pitch)
        if self._altitude is not None:
            z_min, scale = self._band
            obs[self._altitude] = min(max((float(position[2]) - z_min) * scale, 0.0), 1.0)
        if self.config.include_prev_action:
            obs[self._prev : self._history] = (
                0.0 if prev_action is None else np.minimum(np.maximum(prev_action, -1), 1)
            )
        if self._grid > self._history:
            h, g = self._history, self._grid
            if prev_obs is None:  # a reset: no earlier scan, as if it had hovered
                obs[h:g] = np.tile(obs[:n], self.config.scan_history - 1)
            else:
                if np.shape(prev_obs) != (self.obs_dim,):
                    raise ValueError(f"expected a previous observation of {self.obs_dim} "
                                     f"values, got shape {np.shape(prev_obs)}")
                obs[h : h + n] = prev_obs[:n]  # its scan, then all but its oldest
                obs[h + n : g] = prev_obs[h : g - n]
        if self.obs_dim > self._grid:
            clearance = self._outline.clearance(obs[: self.n_beams], self._grid_points)
            np.minimum(clearance * (1.0 / self.config.scan_grid_range), 1.0, out=obs[self._grid :],
                       casting="unsafe")
        return obs

    def outcome(
        self, ranges, position, quaternion, goal, in_contact, step, prev_distance=None
    ) -> StepResult:
        cfg = self.config
        distance = self.distance(position, goal)
        reward = 0.0
        if cfg.shaping != 0.0 and prev_distance is not None:
            reward = cfg.shaping * (prev_distance - distance)
        nearest = self._nearest(ranges)  # once per step: the penalty and the collision rule
        if cfg.clearance_penalty != 0.0 and nearest < cfg.clearance_margin:
            reward -= cfg.clearance_penalty * (cfg.clearance_margin - nearest)
        if self._cause(position, nearest, in_contact) is not None:
            return StepResult(reward + cfg.collision_reward, True, False, "collision")
        if distance < cfg.arrival_radius:
            return StepResult(reward + cfg.arrival_reward, True, False, "arrived")
        if step >= cfg.max_steps:
            return StepResult(reward + cfg.step_reward, False, True, "timeout")
        return StepResult(reward + cfg.step_reward, False, False, "running")

    def collision_cause(self, ranges, position, in_contact) -> str | None:
        """Why this step is a collision, or None: "altitude" (z outside [z_min, z_max]), else
        "scan" (an obstacle in the horizontal scan nearer than collision_range), else "contact"
        (touching a shape the scan does not see, e.g. a low block or an overhead bar)."""
        return self._cause(position, self._nearest(ranges), in_contact)

    def _cause(self, position, nearest: float, in_contact) -> str | None:
        z = float(position[2])
        if z < self.config.z_min or z > self.config.z_max:
            return "altitude"
        if nearest < self._collision_range:
            return "scan"
        return "contact" if in_contact else None

    def _nearest(self, ranges) -> float:
        """The nearest horizontal return (m; NaN, a return too close to measure: range_min)."""
        nearest = float(np.asarray(ranges)[: self.n_beams].min())
        return self._range_min if nearest != nearest else nearest

    def goal_is_valid(self, goal, start=None) -> bool:
        goal = np.asarray(goal, dtype=np.float64)
        return bool(self._valid(goal[None], start)[0])

    def _valid(self, goals: np.ndarray, start) -> np.ndarray:
        inside = np.all((goals >= self.world.goal_low) & (goals <= self.world.goal_high), axis=1)
        ok = inside & (self.world.clearance(goals) >= self.config.goal_clearance)
        if start is not None:
            far = np.linalg.norm(goals - np.asarray(start, dtype=np.float64), axis=1)
            ok &= far >= self.config.min_goal_distance
        return ok

    def sample_goal(self, rng: np.random.Generator, start=None) -> np.ndarray:
        for _ in range(_GOAL_MAX_BATCHES):
            goals = rng.uniform(self.world.goal_low, self.world.goal_high, (_GOAL_BATCH, 3))
            ok = np.flatnonzero(self._valid(goals, start))
            if ok.size:
                return goals[ok[0]]
        raise RuntimeError(
            f"world {self.world.name}: no goal in the goal region keeps goal_clearance "
            f"{self.config.goal_clearance} m from the obstacles"
        )

    def sample_episode(self, rng: np.random.Generator):
        """(start, goal) of a training episode: start None (the world's start) or (position,
        quaternion). Draws nothing but the goal when random_start is 0, so seeded runs of the
        paper's task stay what they were."""
        p = self.config.random_start
        if p <= 0.0 or (p < 1.0 and rng.random() >= p):
            return None, self.sample_goal(rng, start=self.world.start_position)
        q = self.config.narrow_fraction
        if q > 0.0 and rng.random() < q:
            episode = self.sample_narrow(rng)
            if episode is not None:
                return episode
        if self.config.start_radius > 0.0:
            goal = self.sample_goal(rng)
            return self._random_pose(rng, self._sample_near(rng, goal)), goal
        start = self._random_pose(rng, self.sample_goal(rng))
        return start, self.sample_goal(rng, start=start[0])

    def sample_narrow(self, rng: np.random.Generator):
        """A random-start episode that needs a way narrower than narrow_width, or None
        (hydrone_sim.narrow.sample_narrow; the flood-fill grid is cached per world)."""
        if self._narrow is None or self._narrow.world is not self.world:
            self._narrow = NarrowGrid(self.world, self.config.goal_clearance)
        pair = sample_narrow(self, self._narrow, rng)
        return None if pair is None else (self._random_pose(rng, pair[0]), pair[1])

    @staticmethod
    def _random_pose(rng: np.random.Generator, position: np.ndarray):
        return position, quaternion_from_rpy(0.0, 0.0, float(rng.uniform(-math.pi, math.pi)))

    def _sample_near(self, rng: np.random.Generator, goal: np.ndarray):
        """A valid start within start_radius of goal (and min_goal_distance from it), drawn
        uniformly from the goal region's part of the cube around goal; anywhere when none is."""
        radius = self.config.start_radius
        low = np.maximum(self.world.goal_low, goal - radius)
        high = np.minimum(self.world.goal_high, goal + radius)
        for _ in range(_GOAL_MAX_BATCHES):
            points = rng.uniform(low, high, (_GOAL_BATCH, 3))
            ok = self._valid(points, goal) & (np.linalg.norm(points - goal, axis=1) <= radius)
            hits = np.flatnonzero(ok)
            if hits.size:
                return points[hits[0]]
        return self.sample_goal(rng, start=goal)

    def mirror(self) -> Mirror:
        """The reflection y -> -y of the body frame. The beam fan is centred on the heading
        (beam i at angle_min + i * increment, angle_min = -angle_max), so beam i sees what beam
        n-1-i sees in the mirror world; the yaw error and the yaw rate change sign; distance,
        elevation, the vertical rangefinders, linear and vertical speeds do not. A mapless
        policy sees only these, so a mirrored transition is a valid one (of the mirror world)."""
        n, b = self.n_ranges, self.n_beams
        index = np.arange(self.obs_dim, dtype=np.int64)
        index[:b] = index[:b][::-1]
        obs_sign = np.ones(self.obs_dim, dtype=np.float32)
        obs_sign[n + 1] = -1.0  # yaw error (the altitude keeps its sign)
        act_sign = np.array([1.0, -1.0, 1.0], dtype=np.float32)  # [linear, angular, vertical]
        if self.config.include_prev_action:
            obs_sign[self._prev : self._history] = act_sign
        for start in range(self._history, self._grid, n):  # each earlier scan, as the first
            index[start : start + b] = index[start : start + b][::-1]
        if self.obs_dim > self._grid:  # the scan grid's columns of y, reversed
            index[self._grid :] = self._grid + grid_mirror(self.config.scan_grid)
        return Mirror(index, obs_sign, act_sign)

    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.n_ranges
        low = np.zeros(self.obs_dim, dtype=np.float32)
        high = np.ones(self.obs_dim, dtype=np.float32)
        # No position in the room is farther; without a world, any finite distance.
        high[n] = self.world.extent_diagonal() if self.world is not None else np.inf
        low[n + 1 : n + 3], high[n + 1 : n + 3] = -math.pi, math.pi
        if self.config.include_prev_action:
            low[self._prev : self._history] = -1.0
        return low, high  # the earlier scans: [0, 1], as the first

    # --- bounds of what the sim sends and takes (one place: the task) -----------------------
    def check_state(self, ranges, position, quaternion, goal) -> None:
        ranges = np.asarray(ranges, dtype=np.float32)
        if ranges.shape[-1:] != (self.n_ranges,):
            raise OutOfBounds(f"expected {self.n_ranges} ranges, got shape {ranges.shape}")
        if (ranges < 0).any():  # NaN compares False: allowed (a return too close to measure)
            raise OutOfBounds(f"a range is negative ({float(np.nanmin(ranges)):.4g} m)")
        self._inside("position", position)
        self.check_goals(goal)
        quaternion = np.asarray(quaternion, dtype=np.float64)
        norm = np.linalg.norm(quaternion, axis=-1)
        if not (np.isfinite(norm).all() and (np.abs(norm - 1.0) <= 1e-3).all()):
            raise OutOfBounds("an orientation is not a unit quaternion")

    def check_goals(self, goals) -> None:
        self._inside("goal", goals)

    def check_commands(self, cmds) -> None:
        cmds = np.asarray(cmds, dtype=np.float64)
        if not np.isfinite(cmds).all():
            raise OutOfBounds("a command has NaN or inf")
        if (np.abs(cmds) > self._limits * (1.0 + 1e-9)).any():
            lin, ang, vert = self._limits.tolist()
            raise OutOfBounds(f"a command exceeds the velocity limits ({lin:g} m/s, "
                              f"{ang:g} rad/s, {vert:g} m/s)")

    def _inside(self, what: str, points) -> None:
        points = np.asarray(points, dtype=np.float64)
        if not np.isfinite(points).all():
            raise OutOfBounds(f"a {what} has NaN or inf")
        if self._extent is None:
            return
        low, high = self._extent
        if ((points < low - 1e-6) | (points > high + 1e-6)).any():
            raise OutOfBounds(f"a {what} lies outside the world's extent "
                              f"{np.round(low, 2).tolist()}..{np.round(high, 2).tolist()} m")
