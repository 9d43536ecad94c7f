"""Worlds: the rooms of the paper as data (hydrone_sim/worlds/*.yaml), loaded and validated.

API:
    load_world(name_or_path) -> World: a bundled world by name (`env1`, `env2`, `env3`) or a
        path to a world file (anything with a .yaml/.yml suffix or a path separator).
    available_worlds() -> list[str]: the bundled world names.
    WorldError(ValueError): unknown world or malformed file; its message is one line naming the
        file and the problem (and the available worlds for an unknown name).
    World: name, path, walls / boxes / cylinders (tuples of Box / Cylinder), obstacles (all of
        them), start_position float64[3], start_yaw (rad), start_quaternion float64[4] (xyzw),
        goal_low / goal_high float64[3] (training-goal region), eval_targets float64[n, 3],
        clearance(points[..., 3]) -> float64[...]: signed distance (m) from each point to the
        nearest obstacle surface (negative inside one); extent() -> (low, high) float64[3]: the
        box holding the world; extent_diagonal() -> float (m): its diagonal.
    reachable(world, clearance, z_range, cell=0.1) -> (axes, reached bool[nx, ny, nz]): the
        grid cells (centres axes[i][k], inside the walls' inner faces at +-4.9 m) reachable from
        the start by 6-neighbour steps through cells at least `clearance` from every obstacle
        (flood fill); what env 3's targets and the generator's rooms are checked with.
    flood_fill(free bool[nx, ny, nz], index) -> bool[...]: the cells connected to index.
    region_grid(world, cell, z_range) -> (points [nx, ny, nz, 3], clearance): the goal region,
        1 m wider in x and y (the navigation protocol's and the narrow-way curriculum's grid).
    REACH_CLEARANCE (0.7 m): the clearance a way must keep to count as flyable (the navigation
        protocol's episodes and the narrow-way curriculum of NavTask use it).
    world_to_dict(world) -> dict of the schema below; write_world(world, path) -> Path: the
        world file, written atomically; load_world(write_world(w, p)) equals w exactly (angles
        are written as the rpy_deg / yaw_deg they were read or generated from).
    world_from_dict(data, path) -> World: the schema's checks on an in-memory mapping.

World file schema (every key is checked; unknown keys are errors; lengths in m, angles in deg):
    name: env2                       # optional, default: the file's stem
    description: "..."               # optional
    start: {position: [x, y, z], yaw_deg: 0.0}
    goal_region: {x: [lo, hi], y: [lo, hi], z: [lo, hi]}
    eval_targets: [[x, y, z], ...]   # at least one
    walls: [box, ...]                # the room's walls, as boxes
    boxes: [box, ...]                # optional
    cylinders: [cylinder, ...]       # optional
    box:      {center: [x, y, z], size: [sx, sy, sz], rpy_deg: [roll, pitch, yaw]}  # rpy optional
    cylinder: {center: [x, y, z], radius: r, length: l, rpy_deg: [...]}  # axis = local z

The ground (z = 0) is implicit: DroneSim adds it to the physics; clearance() leaves it out, so
goal clearance counts obstacles and walls only. A name with a slash that is no file resolves
under the bundled folder too: load_world("heldout/room03") is worlds/heldout/room03.yaml. Orientation: rpy_deg are fixed-axis roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll), as in ROS);
a cylinder with rpy_deg [0, 90, 0] lies along x. Hand-written signed-distance functions (boxes,
finite cylinders) serve goal sampling because the actor must check goals without a pybullet
client.

It is longer than the project's ~400 lines because it is one role, the world as data: the schema and its checks, the signed
distances, reachability and the round-trip writer all read or serve the same World.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import yaml

# libyaml's loader when PyYAML has it: parsing the world files in pure Python takes ~0.1 s.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

WORLDS_DIR = Path(__file__).resolve().parent / "worlds"
_CLEARANCE_CHUNK = 4096  # points per vectorised batch


class WorldError(ValueError):
    """An unknown world name or a malformed world file (one-line message)."""


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion (x, y, z, w) of fixed-axis roll, pitch, yaw in radians."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ]
    )


def rotation_from_quaternion(q: np.ndarray) -> np.ndarray:
    """3 x 3 rotation matrix (columns: the local axes in world coordinates) of xyzw."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True)
class Box:
    center: np.ndarray  # m, float64[3]
    size: np.ndarray  # m, full edge lengths along the local axes
    quaternion: np.ndarray  # xyzw
    rpy_deg: np.ndarray | None = None  # as read (None: derive from the quaternion to write)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        local = (points - self.center) @ rotation_from_quaternion(self.quaternion)
        q = np.abs(local) - self.size / 2
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
        return outside + np.minimum(q.max(axis=-1), 0.0)


@dataclass(frozen=True)
class Cylinder:
    center: np.ndarray  # m, float64[3]
    radius: float  # m
    length: float  # m, along the local z axis
    quaternion: np.ndarray  # xyzw
    rpy_deg: np.ndarray | None = None  # as read (None: derive from the quaternion to write)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        local = (points - self.center) @ rotation_from_quaternion(self.quaternion)
        radial = np.hypot(local[..., 0], local[..., 1]) - self.radius
        axial = np.abs(local[..., 2]) - self.length / 2
        outside = np.hypot(np.maximum(radial, 0.0), np.maximum(axial, 0.0))
        return outside + np.minimum(np.maximum(radial, axial), 0.0)


def shape_bounds(shape: Box | Cylinder) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) corners of the shape's exact axis-aligned bounding box (m)."""
    rotation = rotation_from_quaternion(shape.quaternion)
    if isinstance(shape, Box):
        reach = np.abs(rotation) @ (shape.size / 2)
    else:  # a finite cylinder along its local z axis
        axis = rotation[:, 2]
        reach = np.abs(axis) * shape.length / 2 + shape.radius * np.sqrt(np.maximum(1.0 - axis**2, 0))
    return shape.center - reach, shape.center + reach


@dataclass(frozen=True)
class World:
    name: str
    path: Path
    description: str
    walls: tuple[Box, ...]
    boxes: tuple[Box, ...]
    cylinders: tuple[Cylinder, ...]
    start_position: np.ndarray
    start_yaw: float
    goal_low: np.ndarray
    goal_high: np.ndarray
    eval_targets: np.ndarray
    start_yaw_deg: float | None = None  # as read (None: degrees(start_yaw) to write)

    @property
    def obstacles(self) -> tuple[Box | Cylinder, ...]:
        return self.walls + self.boxes + self.cylinders

    @property
    def start_quaternion(self) -> np.ndarray:
        return quaternion_from_rpy(0.0, 0.0, self.start_yaw)

    def extent_diagonal(self) -> float:
        """Diagonal (m) of the box extent() (every obstacle, the goal region, targets, start)."""
        low, high = self.extent()
        return float(np.linalg.norm(high - low))

    def extent(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) float64[3]: the smallest box holding every obstacle, the goal region, the
        evaluation targets and the start (the walls bound where a drone can be)."""
        corners = [self.goal_low, self.goal_high, self.start_position, *self.eval_targets]
        for o in self.obstacles:
            corners += list(shape_bounds(o))
        corners = np.array(corners)
        return corners.min(axis=0), corners.max(axis=0)

    def clearance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (m) from each point [..., 3] to the nearest obstacle surface."""
        points = np.asarray(points, dtype=np.float64)
        flat = points.reshape(-1, 3)
        best = np.full(len(flat), np.inf)
        for first in range(0, len(flat), _CLEARANCE_CHUNK):  # bounded memory for big grids
            chunk = flat[first : first + _CLEARANCE_CHUNK]
            best[first : first + len(chunk)] = self._clearance(chunk)
        return best.reshape(points.shape[:-1])

    def _clearance(self, points: np.ndarray) -> np.ndarray:
        best = np.full(len(points), np.inf)
        boxes, cylinders = self._shape_arrays
        if boxes is not None:
            centers, rotations, halves = boxes
            local = np.einsum("pbi,bij->pbj", points[:, None, :] - centers, rotations)
            q = np.abs(local) - halves
            d = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(axis=-1), 0.0)
            best = np.minimum(best, d.min(axis=1))
        if cylinders is not None:
            centers, rotations, radii, half_lengths = cylinders
            local = np.einsum("pbi,bij->pbj", points[:, None, :] - centers, rotations)
            radial = np.hypot(local[..., 0], local[..., 1]) - radii
            axial = np.abs(local[..., 2]) - half_lengths
            d = np.hypot(np.maximum(radial, 0.0), np.maximum(axial, 0.0)) + np.minimum(
                np.maximum(radial, axial), 0.0
            )
            best = np.minimum(best, d.min(axis=1))
        return best

    @cached_property
    def _shape_arrays(self):
        """Obstacles stacked per kind, so clearance() is a few vectorised numpy calls."""
        boxes = self.walls + self.boxes
        box_arrays = cylinder_arrays = None
        if boxes:
            box_arrays = (
                np.array([b.center for b in boxes]),
                np.array([rotation_from_quaternion(b.quaternion) for b in boxes]),
                np.array([b.size / 2 for b in boxes]),
            )
        if self.cylinders:
            cylinder_arrays = (
                np.array([c.center for c in self.cylinders]),
                np.array([rotation_from_quaternion(c.quaternion) for c in self.cylinders]),
                np.array([c.radius for c in self.cylinders]),
                np.array([c.length / 2 for c in self.cylinders]),
            )
        return box_arrays, cylinder_arrays


def available_worlds() -> list[str]:
    """Names of the bundled worlds."""
    return sorted(p.stem for p in WORLDS_DIR.glob("*.yaml"))


REACH_CLEARANCE = 0.7  # m: neither the 0.65 m range rule nor the 0.25 m body ends such a way


def region_grid(world: World, cell: float, z_range) -> tuple[np.ndarray, np.ndarray]:
    """(cell centres float64[nx, ny, nz, 3], their clearance): the grid of spacing `cell` over
    the goal region, 1 m wider in x and y, z in z_range; its first cell is the low corner."""
    low = np.array([*(world.goal_low[:2] - 1.0), z_range[0]])
    high = np.array([*(world.goal_high[:2] + 1.0), z_range[1]])
    shape = tuple(int(round(n)) + 1 for n in (high - low) / cell)
    axes = [low[i] + cell * np.arange(shape[i]) for i in range(3)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    return points, world.clearance(points)


def reachable(
    world: World, clearance: float, z_range: tuple[float, float], cell: float = 0.1
) -> tuple[list[np.ndarray], np.ndarray]:
    """Cells reachable from the start through points at least `clearance` from obstacles."""
    axes = [np.arange(-4.9, 4.9 + 1e-9, cell), np.arange(-4.9, 4.9 + 1e-9, cell),
            np.arange(z_range[0], z_range[1] + 1e-9, cell)]  # fmt: skip
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    index = tuple(int(round((world.start_position[i] - axes[i][0]) / cell)) for i in range(3))
    return axes, flood_fill(world.clearance(grid) >= clearance, index)


def flood_fill(free: np.ndarray, index: tuple[int, ...]) -> np.ndarray:
    """The cells of the bool grid `free` connected to cell `index` by 6-neighbour steps
    (all False when that cell is outside the grid or not free)."""
    reached = np.zeros_like(free)
    if not all(0 <= k < n for k, n in zip(index, free.shape, strict=True)) or not free[index]:
        return reached
    reached[index] = True
    # Sweeps along each axis: a reached cell reaches its whole run of free cells on that line
    # in one step (running maxima of the last reached / last blocked index), so the loop runs
    # once per turn of the longest way, not once per cell of it. numpy only: no scipy here.
    sweeps = []  # (axis, flipped, index along the axis, last blocked index): fixed per grid
    for axis in range(3):
        shape = [1, 1, 1]
        shape[axis] = free.shape[axis]
        idx = np.arange(free.shape[axis], dtype=np.int16).reshape(shape)
        for flip in (False, True):
            blocked = ~(np.flip(free, axis) if flip else free)
            last = np.maximum.accumulate(np.where(blocked, idx, np.int16(-1)), axis=axis)
            sweeps.append((axis, flip, idx, last))
    while True:
        before = int(np.count_nonzero(reached))
        for axis, flip, idx, last_blocked in sweeps:
            r = np.flip(reached, axis) if flip else reached
            grown = np.maximum.accumulate(np.where(r, idx, np.int16(-1)), axis=axis) > last_blocked
            reached = reached | (np.flip(grown, axis) if flip else grown)
        if int(np.count_nonzero(reached)) == before:
            return reached


def _shape_dict(shape: Box | Cylinder) -> dict:
    if isinstance(shape, Box):
        item = {"center": shape.center.tolist(), "size": shape.size.tolist()}
    else:
        item = {"center": shape.center.tolist(), "radius": float(shape.radius),
                "length": float(shape.length)}  # fmt: skip
    if shape.rpy_deg is not None:
        item["rpy_deg"] = np.asarray(shape.rpy_deg, dtype=np.float64).tolist()
    elif not np.array_equal(shape.quaternion, [0.0, 0.0, 0.0, 1.0]):
        x, y, z, w = shape.quaternion.tolist()  # the ZYX Euler angles of the quaternion
        roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
        pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
        yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        item["rpy_deg"] = [math.degrees(roll), math.degrees(pitch), math.degrees(yaw)]
    return item


def world_to_dict(world: World) -> dict:
    """The world file's mapping (plain Python floats: YAML writes each one exactly)."""
    yaw = world.start_yaw_deg if world.start_yaw_deg is not None else math.degrees(world.start_yaw)
    data = {
        "name": world.name,
        "description": world.description,
        "start": {"position": world.start_position.tolist(), "yaw_deg": float(yaw)},
        "goal_region": {axis: [float(world.goal_low[i]), float(world.goal_high[i])]
                        for i, axis in enumerate("xyz")},  # fmt: skip
        "eval_targets": world.eval_targets.tolist(),
        "walls": [_shape_dict(w) for w in world.walls],
    }
    if world.boxes:
        data["boxes"] = [_shape_dict(b) for b in world.boxes]
    if world.cylinders:
        data["cylinders"] = [_shape_dict(c) for c in world.cylinders]
    return data


def write_world(world: World, path: str | Path, header: str = "") -> Path:
    """Writes the world file atomically (temp file + rename); returns its path. `header`:
    comment lines put first. Hand-written rename rather than pdsac_learner.atomic: hydrone_sim
    must not import the learner's package."""
    path = Path(path)
    text = "".join(f"# {line}\n" for line in header.splitlines())
    text += yaml.safe_dump(world_to_dict(world), sort_keys=False, default_flow_style=None,
                           width=100)  # fmt: skip
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)  # atomic: readers never see half a file
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_world(name_or_path: str | Path) -> World:
    """A bundled world by name, or the world file at a path; WorldError if neither works."""
    text = str(name_or_path)
    looks_like_path = (
        isinstance(name_or_path, Path) or text.endswith((".yaml", ".yml")) or ("/" in text)
    )
    if looks_like_path:
        path = Path(text).expanduser()
        bundled = WORLDS_DIR / (text if text.endswith((".yaml", ".yml")) else f"{text}.yaml")
        if not path.is_file() and not path.is_absolute() and bundled.is_file():
            path = bundled  # e.g. "heldout/room03": a bundled world in a subfolder
        if not path.is_file():
            raise WorldError(f"world file {text} does not exist")
    else:
        path = WORLDS_DIR / f"{text}.yaml"
        if not path.is_file():
            names = ", ".join(available_worlds())
            raise WorldError(
                f"unknown world {text!r} (available: {names}; or a path to a .yaml world file)"
            )
    try:
        data = yaml.load(path.read_text(), Loader=_YAML_LOADER)
    except OSError as err:
        raise WorldError(f"cannot read world file {path}: {err.strerror}") from None
    except yaml.YAMLError as err:
        problem = " ".join(str(err).split())
        raise WorldError(f"world file {path} is not valid YAML: {problem}") from None
    return _parse(data, path)


# --- schema checks: each raises WorldError("<file>: <where>: <problem>") ---------------------

_TOP_REQUIRED = {"start", "goal_region", "eval_targets", "walls"}
_TOP_OPTIONAL = {"name", "description", "boxes", "cylinders"}


class _Checker:
    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, where: str, problem: str) -> WorldError:
        return WorldError(f"world file {self.path}: {where}: {problem}")

    def mapping(self, value: Any, where: str, required: set[str], optional: set[str]) -> dict:
        if not isinstance(value, dict):
            raise self.fail(where, f"expected a mapping, got {type(value).__name__}")
        unknown = sorted(set(map(str, value)) - required - optional)
        if unknown:
            allowed = ", ".join(sorted(required | optional))
            raise self.fail(where, f"unknown key {unknown[0]!r} (allowed: {allowed})")
        missing = sorted(required - set(value))
        if missing:
            raise self.fail(where, f"missing key {missing[0]!r}")
        return value

    def number(self, value: Any, where: str, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(where, f"expected a number, got {value!r}")
        if not math.isfinite(value):
            raise self.fail(where, f"expected a finite number, got {value!r}")
        if positive and value <= 0:
            raise self.fail(where, f"must be > 0, got {value!r}")
        return float(value)

    def vector(self, value: Any, where: str, n: int = 3, positive: bool = False) -> np.ndarray:
        if not isinstance(value, list) or len(value) != n:
            raise self.fail(where, f"expected a list of {n} numbers, got {value!r}")
        return np.array([self.number(v, where, positive) for v in value])

    def items(self, value: Any, where: str) -> list:
        if not isinstance(value, list):
            raise self.fail(where, f"expected a list, got {type(value).__name__}")
        return value

    def orientation(self, item: dict, where: str) -> tuple[np.ndarray, np.ndarray | None]:
        if "rpy_deg" not in item:
            return quaternion_from_rpy(0.0, 0.0, 0.0), None
        rpy = self.vector(item["rpy_deg"], f"{where}.rpy_deg")
        return quaternion_from_rpy(*np.radians(rpy)), rpy

    def box(self, item: Any, where: str) -> Box:
        item = self.mapping(item, where, {"center", "size"}, {"rpy_deg"})
        return Box(
            self.vector(item["center"], f"{where}.center"),
            self.vector(item["size"], f"{where}.size", positive=True),
            *self.orientation(item, where),
        )

    def cylinder(self, item: Any, where: str) -> Cylinder:
        item = self.mapping(item, where, {"center", "radius", "length"}, {"rpy_deg"})
        return Cylinder(
            self.vector(item["center"], f"{where}.center"),
            self.number(item["radius"], f"{where}.radius", positive=True),
            self.number(item["length"], f"{where}.length", positive=True),
            *self.orientation(item, where),
        )


def world_from_dict(data: Any, path: str | Path = "<memory>") -> World:
    """The World of a schema mapping (every check of load_world; errors name `path`)."""
    return _parse(data, Path(path))


def _parse(data: Any, path: Path) -> World:
    check = _Checker(path)
    if isinstance(data, dict) and "generator" in data:
        raise check.fail("top level", "this is a generator spec, not a world (hydrone_sim."
                         "generator reads it: world:=<spec path> or world:=random)")
    data = check.mapping(data, "top level", _TOP_REQUIRED, _TOP_OPTIONAL)
    name = data.get("name", path.stem)
    description = data.get("description", "")
    if not isinstance(name, str) or not isinstance(description, str):
        raise check.fail("name/description", "expected strings")

    start = check.mapping(data["start"], "start", {"position"}, {"yaw_deg"})
    region = check.mapping(data["goal_region"], "goal_region", {"x", "y", "z"}, set())
    bounds = [check.vector(region[axis], f"goal_region.{axis}", n=2) for axis in "xyz"]
    for axis, (low, high) in zip("xyz", bounds, strict=True):
        if low >= high:
            raise check.fail(f"goal_region.{axis}", f"lower bound {low} is not below {high}")
    yaw_deg = check.number(start.get("yaw_deg", 0.0), "start.yaw_deg")
    targets = check.items(data["eval_targets"], "eval_targets")
    if not targets:
        raise check.fail("eval_targets", "expected at least one target")

    return World(
        name=name,
        path=path,
        description=description,
        walls=tuple(
            check.box(b, f"walls[{i}]") for i, b in enumerate(check.items(data["walls"], "walls"))
        ),
        boxes=tuple(
            check.box(b, f"boxes[{i}]")
            for i, b in enumerate(check.items(data.get("boxes", []), "boxes"))
        ),
        cylinders=tuple(
            check.cylinder(c, f"cylinders[{i}]")
            for i, c in enumerate(check.items(data.get("cylinders", []), "cylinders"))
        ),
        start_position=check.vector(start["position"], "start.position"),
        start_yaw=math.radians(yaw_deg),
        goal_low=np.array([b[0] for b in bounds]),
        goal_high=np.array([b[1] for b in bounds]),
        eval_targets=np.array(
            [check.vector(t, f"eval_targets[{i}]") for i, t in enumerate(targets)]
        ),
        start_yaw_deg=yaw_deg,
    )
