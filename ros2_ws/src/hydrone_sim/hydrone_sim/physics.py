"""The drone in a pybullet world: kinematic velocity control, contact, lidar.

API:
    DroneSim(world, config=SimConfig(), seed=None): one pybullet DIRECT client of its own (every
        call passes physicsClientId, so instances in one process never interfere).
      reset(pose=None): pose = (position float64[3], quaternion float64[4] xyzw); None: the
          world's start. Only the quaternion's yaw is used (roll and pitch stay 0). Velocities
          and the lag state go to zero; step count to 0; sim_time keeps running.
      reseed(seed): reseeds the command-noise and lidar-noise generators (two independent
          streams; lidar noise and dropouts are drawn when a step's scan is first read) and
          draws the episode's domain randomisation from a third (config.episode_params).
      params -> EpisodeParams: this episode's lidar_noise, lidar_dropout, cmd_noise,
          response_lag, drone_scale (the fixed SimConfig values when randomize_* are 0).
      set_world(world): replaces the room in the same pybullet client (its bodies are removed
          and rebuilt; the drone's body stays), then reset(): what a generated room per
          episode costs (docs/worlds.md: ~9 ms). pybullet never frees a mesh shape (it prints
          "TODO: dealloc" for removeCollisionShape), so each change keeps ~170 kB: hence
          world_every.
      reseed_from(rng): reseed(a seed drawn from the np.random.Generator rng): how an episode
          reset reseeds the sim on every path (gym env, VectorSim, evaluation).
      step(cmd): cmd = (linear_x m/s, angular_z rad/s, linear_z m/s) in the body frame, clipped
          to the limits (ValueError if not finite). Advances control_period s of simulated time.
      pose -> (position float64[3], quaternion float64[4] xyzw), copies.
      yaw -> float (rad).
      velocity -> (linear float64[3], angular float64[3]) in the body frame (base_link), as
          nav_msgs/Odometry's twist carries it.
      scan() -> float32[n_beams]: horizontal lidar ranges in m; +inf where nothing is hit
          within range_max; returns closer than range_min read range_min. Beam i points at
          angle_min + i * angle_increment (rad, counter-clockwise from the body's +x, REP-103),
          i.e. the fan is centred on the heading: for a full circle angle_increment = fov / n,
          otherwise fov / (n - 1). Computed once per step (one rayTestBatch), then cached.
      vertical_scan() -> float32[2]: (up, down) rangefinder ranges, same conventions; only with
          vertical_rangefinders (RuntimeError otherwise).
      ranges() -> float32[n_ranges]: what the task observes, scan() then, with
          vertical_rangefinders, vertical_scan() (NavTask.n_ranges values): the one scan builder.
      in_contact() -> bool: the body touched an obstacle or wall during the last step (or sits
          in one after reset).
      angle_min, angle_increment, angle_max, beam_angles float64[n] (rad): lidar geometry.
      steps (control steps since reset); sim_time (s) and sim_time_ns (int) of simulated time
          since construction (integer step count x control_period, so no drift).
      close(); also a context manager.

Motion model: roll and pitch stay 0; each control period is integrated in substeps, as many as
needed so that no substep moves the body more than max_substep (so even fast commands cannot
tunnel through thin obstacles). Optional first-order lag (time constant response_lag, exact
exponential per substep) and Gaussian command noise (std cmd_noise x limit, re-clipped). A
substep that would bring the body into contact (or deeper into one it already touches) is
undone: the drone stops at the obstacle, its velocity drops to 0 and in_contact() reports it.
A drone that touches something (e.g. reset into it) can still move out of it.

The static geometry exists twice in the client: as compound bodies of exact boxes and
cylinders (contacts: one getClosestPoints call per 16 shapes and substep) and as a triangle
mesh (rays: Bullet's ray test against convex cylinders iterates GJK and is ~7x slower than
against a BVH mesh; the polygons stay within MESH_TOLERANCE = 2 mm of the true cylinders).
Collision filter groups keep the rays off the exact bodies and off the drone. Both include the
ground (top face at z = 0, always present; world files describe only what stands on it), so the
down rangefinder reads the altitude and the body cannot sink below the floor.

It is longer than the project's ~400 lines because DroneSim is one role, the owner of one
pybullet client: its bodies, motion, contacts, sensors and per-episode randomisation share
that client's state; a quarter of the file is the API and model description above.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

from hydrone_sim.config import EpisodeParams, SimConfig, beam_angles, episode_params, lidar_fan
from hydrone_sim.world import Box, World, rotation_from_quaternion

Pose = tuple[np.ndarray, np.ndarray]

# Collision filter groups: rays see only the mesh; contacts use the exact shapes.
_RAY_GROUP, _CONTACT_GROUP, _DRONE_GROUP = 1, 2, 4
MESH_TOLERANCE = 0.002  # m, largest gap between a cylinder and its polygon (chord sagitta)
_MAX_COMPOUND = 16  # children per compound shape that pybullet keeps
_MAX_MESH_VERTICES = 50_000  # per mesh shape (pybullet refuses somewhat above 100k)
FLOOR_SIZE, FLOOR_DEPTH = 100.0, 1.0  # m: the ground, top face at z = 0 (not in world files)


def world_mesh(obstacles) -> tuple[np.ndarray, np.ndarray]:
    """Boxes and cylinders as one triangle mesh: (vertices float64[V, 3], triangles int[T, 3])."""
    vertices, triangles, offset = [], [], 0
    for obstacle in obstacles:
        if isinstance(obstacle, Box):
            local, faces = _box_mesh(obstacle.size / 2)
        else:
            local, faces = _cylinder_mesh(obstacle.radius, obstacle.length)
        rotation = rotation_from_quaternion(obstacle.quaternion)
        vertices.append(local @ rotation.T + obstacle.center)
        triangles.append(faces + offset)
        offset += len(local)
    return np.concatenate(vertices), np.concatenate(triangles)


def _mesh_chunks(shapes: list) -> list[list]:
    """Consecutive groups of shapes whose meshes stay under _MAX_MESH_VERTICES each."""
    chunks, current, count = [], [], 0
    for shape in shapes:
        n = 8 if isinstance(shape, Box) else len(_cylinder_mesh(shape.radius, shape.length)[0])
        if current and count + n > _MAX_MESH_VERTICES:
            chunks.append(current)
            current, count = [], 0
        current.append(shape)
        count += n
    return chunks + [current]


def _box_mesh(half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]  # fmt: skip
    return signs * half, np.array(faces)


def _cylinder_mesh(radius: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    # As few sides as keep every chord within MESH_TOLERANCE of the true surface.
    sides = max(8, math.ceil(math.pi / math.acos(max(1.0 - MESH_TOLERANCE / radius, -1.0))))
    angles = np.arange(sides) * (2 * math.pi / sides)
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1) * radius
    half = length / 2
    vertices = np.concatenate(
        [np.c_[ring, np.full(sides, -half)], np.c_[ring, np.full(sides, half)],
         [[0.0, 0.0, -half], [0.0, 0.0, half]]]
    )  # fmt: skip
    i = np.arange(sides)
    j = (i + 1) % sides
    bottom, top = 2 * sides, 2 * sides + 1
    faces = np.concatenate(
        [np.stack([i, j, sides + j], 1), np.stack([i, sides + j, sides + i], 1),
         np.stack([np.full(sides, bottom), j, i], 1), np.stack([np.full(sides, top), sides + i, sides + j], 1)]
    )  # fmt: skip
    return vertices, faces


def yaw_from_quaternion(q) -> float:
    x, y, z, w = (float(v) for v in q)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class DroneSim:
    def __init__(self, world: World, config: SimConfig | None = None, seed: int | None = None):
        self.world = world
        self.config = config = config or SimConfig()
        self._client = pb.connect(pb.DIRECT)
        self._contact_bodies, self._ray_bodies = self._build_world()
        self._drone, self._drone_scale = None, None
        top_speed = math.hypot(config.max_linear, config.max_vertical)
        self._substeps = max(1, math.ceil(top_speed * config.control_period / config.max_substep))
        self.reseed(seed)  # the drone's body and this episode's parameters

        self.angle_min, self.angle_increment = lidar_fan(config.n_beams, config.fov)
        self.beam_angles = beam_angles(config.n_beams, config.fov)
        self.angle_max = float(self.beam_angles[-1])
        self._beam_ends = [  # body-frame (x, y) of each beam's end at range_max
            (math.cos(a) * config.range_max, math.sin(a) * config.range_max)
            for a in self.beam_angles.tolist()
        ]

        self._total_steps = 0  # since construction: the clock, kept exact as an integer
        self.reset()

    # --- set-up -----------------------------------------------------------------------------

    def _build_world(self) -> tuple[list[int], list[int]]:
        """(exact compound bodies for contacts, triangle-mesh bodies for rays), floor included."""
        client = self._client
        floor = Box(np.array([0.0, 0.0, -FLOOR_DEPTH / 2]),
                    np.array([FLOOR_SIZE, FLOOR_SIZE, FLOOR_DEPTH]), np.array([0.0, 0.0, 0.0, 1.0]))  # fmt: skip
        shapes = [floor, *self.world.obstacles]
        contact_bodies, ray_bodies = [], []
        # pybullet keeps only the first 16 children of a compound shape (silently), and caps a
        # mesh's vertex count: so both come in chunks.
        for first in range(0, len(shapes), _MAX_COMPOUND):
            chunk = shapes[first : first + _MAX_COMPOUND]
            exact = pb.createCollisionShapeArray(
                shapeTypes=[pb.GEOM_BOX if isinstance(o, Box) else pb.GEOM_CYLINDER for o in chunk],
                halfExtents=[(o.size / 2).tolist() if isinstance(o, Box) else [0.0] * 3 for o in chunk],
                radii=[0.0 if isinstance(o, Box) else o.radius for o in chunk],
                lengths=[0.0 if isinstance(o, Box) else o.length for o in chunk],
                collisionFramePositions=[o.center.tolist() for o in chunk],
                collisionFrameOrientations=[o.quaternion.tolist() for o in chunk],
                physicsClientId=client,
            )  # fmt: skip
            body = pb.createMultiBody(0, exact, physicsClientId=client)
            pb.setCollisionFilterGroupMask(body, -1, _CONTACT_GROUP, 0, physicsClientId=client)
            contact_bodies.append(body)
        for chunk in _mesh_chunks(shapes):
            vertices, triangles = world_mesh(chunk)
            mesh = pb.createCollisionShape(
                pb.GEOM_MESH,
                vertices=vertices.tolist(),
                indices=triangles.ravel().tolist(),
                physicsClientId=client,
            )
            body = pb.createMultiBody(0, mesh, physicsClientId=client)
            pb.setCollisionFilterGroupMask(body, -1, _RAY_GROUP, _RAY_GROUP, physicsClientId=client)
            ray_bodies.append(body)
        return contact_bodies, ray_bodies

    def set_world(self, world: World) -> None:
        """The room becomes `world` (same client, new obstacle bodies), then reset()."""
        client = self._client
        for body in self._contact_bodies + self._ray_bodies:
            pb.removeBody(body, physicsClientId=client)
        self.world = world
        self._contact_bodies, self._ray_bodies = self._build_world()
        self.reset()

    def close(self) -> None:
        if self._client is not None and pb.isConnected(physicsClientId=self._client):
            pb.disconnect(physicsClientId=self._client)
        self._client = None

    def __enter__(self) -> DroneSim:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: pybullet may already be gone
            pass

    # --- state ------------------------------------------------------------------------------

    def reseed(self, seed: int | None) -> None:
        # Two streams, so the command noise does not depend on how often the scan is read; a
        # third for the episode's randomised parameters (spawn(3)'s first two equal spawn(2)'s).
        cmd_seed, lidar_seed, episode_seed = np.random.SeedSequence(seed).spawn(3)
        self._cmd_rng = np.random.default_rng(cmd_seed)
        self._lidar_rng = np.random.default_rng(lidar_seed)
        self._set_params(episode_params(self.config, np.random.default_rng(episode_seed)))

    def _set_params(self, params: EpisodeParams) -> None:
        """This episode's noise, dropout, lag and drone size (a new body when the size changes;
        pybullet keeps ~2 kB of each old one)."""
        cfg, client = self.config, self._client
        self.params = params
        lag = params.response_lag
        self._lag_gain = 1.0 - math.exp(-cfg.control_period / self._substeps / lag) if lag > 0 else 1.0
        if params.drone_scale == self._drone_scale:
            return
        if self._drone is not None:
            pb.removeBody(self._drone, physicsClientId=client)
        shape = pb.createCollisionShape(
            pb.GEOM_CYLINDER,
            radius=cfg.drone_radius * params.drone_scale,
            height=cfg.drone_height * params.drone_scale,
            physicsClientId=client,
        )
        self._drone = pb.createMultiBody(0, shape, physicsClientId=client)
        pb.setCollisionFilterGroupMask(self._drone, -1, _DRONE_GROUP, 0, physicsClientId=client)
        self._drone_scale = params.drone_scale

    def reseed_from(self, rng: np.random.Generator) -> None:
        self.reseed(int(rng.integers(2**63)))

    def reset(self, pose: Pose | None = None) -> None:
        if pose is None:
            position, yaw = self.world.start_position, self.world.start_yaw
        else:
            position, yaw = pose[0], yaw_from_quaternion(pose[1])
        x, y, z = (float(v) for v in position)
        if not all(math.isfinite(v) for v in (x, y, z, yaw)):
            raise ValueError("reset pose must be finite")
        self._x, self._y, self._z, self._yaw = x, y, z, yaw
        self._vx = self._wz = self._vz = 0.0
        self.steps = 0
        self._scan_cache = None
        self._depth = self._penetration(x, y, z)
        self._contact = self._depth is not None

    @property
    def pose(self) -> Pose:
        half = self._yaw / 2
        return (
            np.array([self._x, self._y, self._z]),
            np.array([0.0, 0.0, math.sin(half), math.cos(half)]),
        )

    @property
    def yaw(self) -> float:
        return self._yaw

    @property
    def velocity(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([self._vx, 0.0, self._vz]), np.array([0.0, 0.0, self._wz])

    def in_contact(self) -> bool:
        return self._contact

    @property
    def sim_time(self) -> float:
        return self._total_steps * self.config.control_period

    @property
    def sim_time_ns(self) -> int:
        """Simulated time in integer nanoseconds (for message stamps, free of float drift)."""
        return self._total_steps * round(self.config.control_period * 1e9)

    def _place(self, x: float, y: float, z: float) -> None:
        pb.resetBasePositionAndOrientation(
            self._drone, (x, y, z), (0.0, 0.0, 0.0, 1.0), physicsClientId=self._client
        )

    def _penetration(self, x: float, y: float, z: float) -> float | None:
        """Moves the body to (x, y, z): None if it touches nothing, else the deepest contact
        distance (m, <= 0)."""
        self._place(x, y, z)
        deepest = None
        for body in self._contact_bodies:
            points = pb.getClosestPoints(self._drone, body, 0.0, physicsClientId=self._client)
            if points:
                depth = min(point[8] for point in points)
                deepest = depth if deepest is None else min(deepest, depth)
        return deepest

    # --- motion -----------------------------------------------------------------------------

    def step(self, cmd) -> None:
        cfg = self.config
        linear, angular, vertical = np.asarray(cmd, dtype=np.float64).tolist()
        if not (math.isfinite(linear) and math.isfinite(angular) and math.isfinite(vertical)):
            raise ValueError(f"command must be finite, got {list(cmd)}")
        if self.params.cmd_noise > 0:
            noise = self._cmd_rng.normal(0.0, self.params.cmd_noise, 3)
            linear += noise[0] * cfg.max_linear
            angular += noise[1] * cfg.max_angular
            vertical += noise[2] * cfg.max_vertical
        linear = min(max(linear, -cfg.max_linear), cfg.max_linear)
        angular = min(max(angular, -cfg.max_angular), cfg.max_angular)
        vertical = min(max(vertical, -cfg.max_vertical), cfg.max_vertical)

        dt = cfg.control_period / self._substeps
        gain = self._lag_gain
        contact = False
        for _ in range(self._substeps):
            vx = self._vx + (linear - self._vx) * gain
            wz = self._wz + (angular - self._wz) * gain
            vz = self._vz + (vertical - self._vz) * gain
            # Exact arc for constant rates: chord along the midpoint heading, length v dt sinc.
            half_turn = wz * dt / 2
            chord = vx * dt * (math.sin(half_turn) / half_turn if half_turn else 1.0)
            heading = self._yaw + half_turn
            x = self._x + chord * math.cos(heading)
            y = self._y + chord * math.sin(heading)
            z = self._z + vz * dt
            depth = self._penetration(x, y, z)
            if depth is not None:
                contact = True
                # Blocked unless already touching and this move goes no deeper (escaping).
                if self._depth is None or depth < self._depth - 1e-9:
                    self._place(self._x, self._y, self._z)
                    self._vx = self._wz = self._vz = 0.0
                    break
            self._depth = depth
            self._x, self._y, self._z = x, y, z
            self._yaw = math.remainder(self._yaw + wz * dt, 2 * math.pi)
            self._vx, self._wz, self._vz = vx, wz, vz
        self._contact = contact
        self.steps += 1
        self._total_steps += 1
        self._scan_cache = None

    # --- sensing ----------------------------------------------------------------------------

    def _cast(self) -> np.ndarray:
        """All ranges of this step (horizontal beams, then up/down), one rayTestBatch."""
        if self._scan_cache is not None:
            return self._scan_cache
        cfg = self.config
        x, y, z = self._x, self._y, self._z
        c, s = math.cos(self._yaw), math.sin(self._yaw)
        # Plain tuples: pybullet reads Python floats faster than numpy scalars.
        ray_to = [(x + c * bx - s * by, y + s * bx + c * by, z) for bx, by in self._beam_ends]
        if cfg.vertical_rangefinders:
            ray_to += [(x, y, z + cfg.range_max), (x, y, z - cfg.range_max)]
        hits = pb.rayTestBatch(
            [(x, y, z)] * len(ray_to),
            ray_to,
            numThreads=1,
            collisionFilterMask=_RAY_GROUP,
            physicsClientId=self._client,
        )
        range_max, range_min, inf = cfg.range_max, cfg.range_min, math.inf
        noise, dropout = self.params.lidar_noise, self.params.lidar_dropout
        if noise > 0 or dropout > 0:
            ranges = np.array([h[2] * range_max if h[0] >= 0 else inf for h in hits])
            finite = np.isfinite(ranges)
            if noise > 0:
                ranges[finite] += self._lidar_rng.normal(0.0, noise, int(finite.sum()))
            ranges[finite] = np.clip(ranges[finite], range_min, range_max)
            if dropout > 0:
                ranges[self._lidar_rng.random(len(ranges)) < dropout] = inf
        else:
            ranges = [max(h[2] * range_max, range_min) if h[0] >= 0 else inf for h in hits]
        self._scan_cache = np.array(ranges, dtype=np.float32)
        return self._scan_cache

    def scan(self) -> np.ndarray:
        return self._cast()[: self.config.n_beams].copy()

    def ranges(self) -> np.ndarray:
        return self._cast().copy()

    def vertical_scan(self) -> np.ndarray:
        if not self.config.vertical_rangefinders:
            raise RuntimeError("vertical rangefinders are off (vertical_rangefinders: false)")
        return self._cast()[self.config.n_beams :].copy()
