"""Procedural rooms: the paper's 10 x 10 m room with a random set of env 2 / env 3 obstacles,
placed so that the start and every goal stay reachable. ROS-free and seeded.

API:
    load_spec(name_or_path) -> GeneratorSpec: "random" (the bundled worlds/generators/random.yaml),
        a bundled spec name, or a path to a spec file; GeneratorError (a WorldError, one line).
    is_generator_spec(name_or_path) -> bool: "random", or a YAML file whose top-level key is
        `generator:` (a world file has none; load_world refuses such a file by name).
    generate(spec, rng, name="random", description="") -> World: one room, drawn from the
        np.random.Generator rng only (the same rng state gives the same room, bit for bit).
        GeneratorError when max_tries rooms in a row fail the reachability check.
    world_source(world, world_every=1) -> WorldSource: what a `world` setting names.
    WorldSource: random (bool); initial (World: the fixed world, or the spec's preview room,
        generate(spec, default_rng(PREVIEW_SEED)), which a sim is built in before its first reset);
        spec (GeneratorSpec | None); world_every.
      next_world(rng, resets) -> World | None: the room of a reset: a fresh one drawn from rng
          when random and resets % world_every == 0 (resets: resets since the last seeded one,
          this one excluded), else None (keep the current world; nothing is drawn).
    resolve_world(world) -> World: the world, or a spec's preview room (for a NavTask that
        only needs the dimensions: the learner's, the actors').
The held-out rooms and the command line: hydrone_sim.heldout.

Spec schema (every key checked; lengths m, angles deg; [lo, hi] ranges are drawn uniformly):
    generator:
      start: {position: [x, y, z], yaw_deg: 0.0}
      goal_region: {x: [lo, hi], y: [lo, hi], z: [lo, hi]}
      place_region: {x: [lo, hi], y: [lo, hi]}   # obstacle centres
      start_clearance: m    # no obstacle comes closer to the start
      path_clearance: m     # the flood fill's clearance (ways to the goals keep it)
      goal_clearance: m     # every goal-region cell this clear must be reachable; the targets'
      cell: m               # flood-fill grid spacing
      n_targets: 4          # eval targets: reachable cells, goal_clearance clear,
      target_spacing: m     # at least this far from the start and from each other
      max_tries: 50
      obstacles: {kind: {count: [lo, hi], <parameter>: [lo, hi], ...}, ...}   kinds, parameters:
        pillar, thin_bar (full-height cylinders): radius
        box (full-height, random yaw): size (each horizontal edge)
        tilted_bar: radius, length, z (centre), tilt_deg (from vertical, random direction)
        overhead_bar (horizontal, random yaw): radius, length, z
        low_block (on the floor, random yaw): size, height
        hanging_box (random yaw): size, height, bottom (m above the floor)
Walls are env1.yaml's (10 x 10 m inside, 5 m high). Reachability is checked on the grid:
every goal-region cell with clearance >= goal_clearance is connected to the start's cell through
cells with clearance >= path_clearance (hydrone_sim.world.flood_fill); the targets are such cells.
Values are rounded (positions and sizes to 1 cm, angles to 0.1 deg) so world files read well.

It is a few lines longer than the project's ~400 lines because the spec schema, its checks and
the sampler that reads every field of it are one role; splitting them would split the schema.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from hydrone_sim.world import (
    WORLDS_DIR,
    Box,
    Cylinder,
    World,
    WorldError,
    flood_fill,
    load_world,
    quaternion_from_rpy,
    shape_bounds,
    world_from_dict,
)

SPECS_DIR = WORLDS_DIR / "generators"
PREVIEW_SEED = 0
WALL_HEIGHT = 5.0
WALLS = [  # env1.yaml's: 0.2 m thick, 5 m high, inner faces at +-4.9 m
    {"center": [5.0, 0.0, 2.5], "size": [0.2, 10.2, 5.0]},
    {"center": [-5.0, 0.0, 2.5], "size": [0.2, 10.2, 5.0]},
    {"center": [0.0, 5.0, 2.5], "size": [10.2, 0.2, 5.0]},
    {"center": [0.0, -5.0, 2.5], "size": [10.2, 0.2, 5.0]},
]
KINDS: dict[str, tuple[str, ...]] = {  # kind -> its size parameters (each a [lo, hi] range)
    "pillar": ("radius",),
    "thin_bar": ("radius",),
    "box": ("size",),
    "tilted_bar": ("radius", "length", "z", "tilt_deg"),
    "overhead_bar": ("radius", "length", "z"),
    "low_block": ("size", "height"),
    "hanging_box": ("size", "height", "bottom"),
}
_SHAPE_TRIES = 50  # draws per obstacle before it is left out (it keeps off the start)


class GeneratorError(WorldError):
    """A malformed generator spec, or a spec whose rooms keep failing the checks (one line)."""


@dataclass(frozen=True)
class KindSpec:
    count: tuple[int, int]
    ranges: dict[str, tuple[float, float]]


@dataclass(frozen=True)
class GeneratorSpec:
    path: Path
    start_position: tuple[float, float, float]
    start_yaw_deg: float
    goal_region: dict[str, tuple[float, float]]  # x, y, z
    place_region: dict[str, tuple[float, float]]  # x, y
    start_clearance: float
    path_clearance: float
    goal_clearance: float
    cell: float
    n_targets: int
    target_spacing: float
    max_tries: int
    obstacles: dict[str, KindSpec]


# --- spec files -------------------------------------------------------------------------------


def _spec_path(name_or_path: str | Path) -> Path:
    text = str(name_or_path)
    if isinstance(name_or_path, Path) or text.endswith((".yaml", ".yml")) or "/" in text:
        return Path(text).expanduser()
    return SPECS_DIR / f"{text}.yaml"


def _read_yaml(path: Path) -> Any:
    try:
        return yaml.safe_load(path.read_text())
    except OSError as err:
        raise GeneratorError(f"cannot read generator spec {path}: {err.strerror}") from None
    except yaml.YAMLError as err:
        problem = " ".join(str(err).split())
        raise GeneratorError(f"generator spec {path} is not valid YAML: {problem}") from None


def is_generator_spec(name_or_path: str | Path) -> bool:
    path = _spec_path(name_or_path)
    if path.parent == SPECS_DIR and path.is_file():
        return True
    if not path.is_file() or path.suffix not in (".yaml", ".yml"):
        return False
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError):
        return False  # load_world reports what is wrong with it
    return isinstance(data, dict) and "generator" in data


class _SpecChecker:
    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, where: str, problem: str) -> GeneratorError:
        return GeneratorError(f"generator spec {self.path}: {where}: {problem}")

    def mapping(self, value: Any, where: str, required: set[str], optional=frozenset()) -> dict:
        if not isinstance(value, dict):
            raise self.fail(where, f"expected a mapping, got {type(value).__name__}")
        unknown = sorted(set(map(str, value)) - required - set(optional))
        if unknown:
            allowed = ", ".join(sorted(required | set(optional)))
            raise self.fail(where, f"unknown key {unknown[0]!r} (allowed: {allowed})")
        missing = sorted(required - set(value))
        if missing:
            raise self.fail(where, f"missing key {missing[0]!r}")
        return value

    def number(self, value: Any, where: str, low: float = -math.inf) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self.fail(where, f"expected a finite number, got {value!r}")
        if value < low:
            raise self.fail(where, f"must be >= {low}, got {value!r}")
        return float(value)

    def integer(self, value: Any, where: str, low: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise self.fail(where, f"expected an integer >= {low}, got {value!r}")
        return value

    def range(self, value: Any, where: str, low: float = -math.inf, integer=False) -> tuple:
        if not isinstance(value, list) or len(value) != 2:
            raise self.fail(where, f"expected [lo, hi], got {value!r}")
        pick = (lambda v: self.integer(v, where, int(low))) if integer else (
            lambda v: self.number(v, where, low))  # fmt: skip
        lo, hi = pick(value[0]), pick(value[1])
        if lo > hi:
            raise self.fail(where, f"lower bound {lo} is above {hi}")
        return lo, hi


def load_spec(name_or_path: str | Path) -> GeneratorSpec:
    path = _spec_path(name_or_path)
    if not path.is_file():
        names = ", ".join(sorted(p.stem for p in SPECS_DIR.glob("*.yaml")))
        raise GeneratorError(f"no generator spec {str(name_or_path)!r} (bundled: {names})")
    check = _SpecChecker(path)
    top = check.mapping(_read_yaml(path), "top level", {"generator"}, {"name", "description"})
    keys = {"start", "goal_region", "place_region", "start_clearance", "path_clearance",
            "goal_clearance", "cell", "n_targets", "target_spacing", "max_tries", "obstacles"}
    g = check.mapping(top["generator"], "generator", keys)
    start = check.mapping(g["start"], "start", {"position"}, {"yaw_deg"})
    position = start["position"]
    if not isinstance(position, list) or len(position) != 3:
        raise check.fail("start.position", f"expected [x, y, z], got {position!r}")
    region = check.mapping(g["goal_region"], "goal_region", {"x", "y", "z"})
    place = check.mapping(g["place_region"], "place_region", {"x", "y"})
    kinds = check.mapping(g["obstacles"], "obstacles", set(), set(KINDS))
    obstacles = {}
    for kind, item in kinds.items():
        where = f"obstacles.{kind}"
        item = check.mapping(item, where, {"count", *KINDS[kind]})
        ranges = {p: check.range(item[p], f"{where}.{p}", 0.0 if p in ("z", "tilt_deg") else 0.02)
                  for p in KINDS[kind]}  # fmt: skip
        obstacles[kind] = KindSpec(check.range(item["count"], f"{where}.count", 0, True), ranges)
    spec = GeneratorSpec(
        path=path,
        start_position=tuple(check.number(v, "start.position") for v in position),
        start_yaw_deg=check.number(start.get("yaw_deg", 0.0), "start.yaw_deg"),
        goal_region={a: check.range(region[a], f"goal_region.{a}") for a in "xyz"},
        place_region={a: check.range(place[a], f"place_region.{a}") for a in "xy"},
        start_clearance=check.number(g["start_clearance"], "start_clearance", 0.0),
        path_clearance=check.number(g["path_clearance"], "path_clearance", 0.0),
        goal_clearance=check.number(g["goal_clearance"], "goal_clearance", 0.0),
        cell=check.number(g["cell"], "cell", 0.02),
        n_targets=check.integer(g["n_targets"], "n_targets", 1),
        target_spacing=check.number(g["target_spacing"], "target_spacing", 0.0),
        max_tries=check.integer(g["max_tries"], "max_tries", 1),
        obstacles=obstacles,
    )
    for axis, (lo, hi) in spec.goal_region.items():
        if not (-4.9 < lo < hi < (4.9 if axis != "z" else WALL_HEIGHT)):
            raise check.fail(f"goal_region.{axis}", "must be a non-empty range inside the room")
    if spec.path_clearance > spec.goal_clearance:
        raise check.fail("path_clearance", "must not exceed goal_clearance")
    return spec


# --- rooms ------------------------------------------------------------------------------------


def _r(value: float, digits: int = 2) -> float:
    return float(round(float(value), digits))


def _draw_shape(kind: str, spec: KindSpec, rng: np.random.Generator, x: float, y: float):
    """(list name, schema dict) of one obstacle of `kind` centred (in plan) at (x, y)."""
    p = {name: float(rng.uniform(lo, hi)) for name, (lo, hi) in spec.ranges.items()}
    yaw = _r(rng.uniform(-180.0, 180.0), 1)
    if kind in ("pillar", "thin_bar"):
        return "cylinders", {"center": [x, y, WALL_HEIGHT / 2], "radius": _r(p["radius"]),
                             "length": WALL_HEIGHT}  # fmt: skip
    if kind == "box":
        size = [_r(p["size"]), _r(rng.uniform(*spec.ranges["size"])), WALL_HEIGHT]
        return "boxes", {"center": [x, y, WALL_HEIGHT / 2], "size": size, "rpy_deg": [0.0, 0.0, yaw]}
    if kind == "tilted_bar":
        return "cylinders", {"center": [x, y, _r(p["z"])], "radius": _r(p["radius"]),
                             "length": _r(p["length"]), "rpy_deg": [_r(p["tilt_deg"], 1), 0.0, yaw]}  # fmt: skip
    if kind == "overhead_bar":
        return "cylinders", {"center": [x, y, _r(p["z"])], "radius": _r(p["radius"]),
                             "length": _r(p["length"]), "rpy_deg": [90.0, 0.0, yaw]}  # fmt: skip
    size = [_r(p["size"]), _r(rng.uniform(*spec.ranges["size"])), _r(p["height"])]
    bottom = 0.0 if kind == "low_block" else _r(p["bottom"])
    return "boxes", {"center": [x, y, _r(bottom + size[2] / 2)], "size": size,
                     "rpy_deg": [0.0, 0.0, yaw]}  # fmt: skip


def _shape(group: str, item: dict) -> Box | Cylinder:
    q = quaternion_from_rpy(*np.radians(item.get("rpy_deg", [0.0, 0.0, 0.0])))
    if group == "boxes":
        return Box(np.array(item["center"]), np.array(item["size"]), q)
    return Cylinder(np.array(item["center"]), item["radius"], item["length"], q)


class _Grid:
    """The flood-fill grid of a spec: cell centres and the walls' clearance, computed once."""

    def __init__(self, spec: GeneratorSpec) -> None:
        c, (zlo, zhi) = spec.cell, spec.goal_region["z"]
        self.axes = [np.arange(-4.9, 4.9 + 1e-9, c), np.arange(-4.9, 4.9 + 1e-9, c),
                     np.arange(zlo, zhi + 1e-9, c)]  # fmt: skip
        self.points = np.stack(np.meshgrid(*self.axes, indexing="ij"), axis=-1)
        walls = world_from_dict(_room_dict(spec, {}, [list(spec.start_position)]))
        self.walls = walls.clearance(self.points)
        self.start = tuple(int(round((spec.start_position[i] - self.axes[i][0]) / c))
                           for i in range(3))  # fmt: skip
        g = spec.goal_region
        self.in_region = ((self.points[..., 0] >= g["x"][0]) & (self.points[..., 0] <= g["x"][1])
                          & (self.points[..., 1] >= g["y"][0]) & (self.points[..., 1] <= g["y"][1]))  # fmt: skip


    def add(self, clearance: np.ndarray, shape: Box | Cylinder, cap: float) -> None:
        """clearance = min(clearance, distance to shape) wherever that distance is < cap: the
        cells of the shape's bounding box grown by cap (a fraction of the grid)."""
        low, high = shape_bounds(shape)
        block = []
        for i, axis in enumerate(self.axes):
            first = int(np.searchsorted(axis, low[i] - cap))
            block.append(slice(first, max(first, int(np.searchsorted(axis, high[i] + cap)))))
        block = tuple(block)
        np.minimum(clearance[block], shape.signed_distance(self.points[block]),
                   out=clearance[block])  # fmt: skip


_GRIDS: dict[tuple, _Grid] = {}


def _grid(spec: GeneratorSpec) -> _Grid:
    key = (spec.cell, spec.goal_region["z"], spec.goal_region["x"], spec.goal_region["y"],
           spec.start_position)  # fmt: skip
    if key not in _GRIDS:
        _GRIDS[key] = _Grid(spec)
    return _GRIDS[key]


def _room_dict(spec: GeneratorSpec, groups: dict, targets: list, name="random", description=""):
    data = {"name": name, "description": description,
            "start": {"position": list(spec.start_position), "yaw_deg": spec.start_yaw_deg},
            "goal_region": {a: list(spec.goal_region[a]) for a in "xyz"},
            "eval_targets": targets, "walls": WALLS}  # fmt: skip
    data.update({k: v for k, v in groups.items() if v})
    return data


def generate(spec: GeneratorSpec, rng: np.random.Generator, name: str = "random",
             description: str = "") -> World:  # fmt: skip
    grid = _grid(spec)
    start = np.array(spec.start_position)
    cap = max(spec.path_clearance, spec.goal_clearance)  # only distances below it matter
    for _ in range(spec.max_tries):
        groups: dict[str, list] = {"boxes": [], "cylinders": []}
        clearance = grid.walls.copy()
        for kind, kind_spec in spec.obstacles.items():
            for _ in range(int(rng.integers(kind_spec.count[0], kind_spec.count[1] + 1))):
                for _ in range(_SHAPE_TRIES):
                    x = _r(rng.uniform(*spec.place_region["x"]))
                    y = _r(rng.uniform(*spec.place_region["y"]))
                    group, item = _draw_shape(kind, kind_spec, rng, x, y)
                    shape = _shape(group, item)
                    if shape.signed_distance(start[None])[0] >= spec.start_clearance:
                        groups[group].append(item)
                        grid.add(clearance, shape, cap)
                        break
        reached = flood_fill(clearance >= spec.path_clearance, grid.start)
        goals = grid.in_region & (clearance >= spec.goal_clearance)
        if not reached.any() or np.any(goals & ~reached):
            continue  # a goal cell is cut off from the start: draw the whole room again
        targets = _targets(spec, grid, goals, rng)
        if targets is None:
            continue
        return world_from_dict(_room_dict(spec, groups, targets, name, description),
                               f"<generated by {spec.path.name}>")  # fmt: skip
    raise GeneratorError(
        f"generator spec {spec.path}: {spec.max_tries} rooms in a row left a goal unreachable "
        "or no room for the targets (fewer or smaller obstacles, or a lower path_clearance)"
    )


def _targets(spec: GeneratorSpec, grid: _Grid, goals: np.ndarray, rng) -> list | None:
    """n_targets goal cells, drawn in turn, target_spacing from the start and each other."""
    cells = grid.points[goals]
    chosen = [np.array(spec.start_position)]
    for _ in range(spec.n_targets):
        far = np.all([np.linalg.norm(cells - c, axis=1) >= spec.target_spacing for c in chosen], 0)
        options = np.flatnonzero(far)
        if not options.size:
            return None
        chosen.append(cells[options[int(rng.integers(options.size))]])
    return [[_r(v) for v in c] for c in chosen[1:]]


# --- what a `world` setting names -------------------------------------------------------------


class WorldSource:
    def __init__(self, world: World | None, spec: GeneratorSpec | None, world_every: int = 1):
        if isinstance(world_every, bool) or not isinstance(world_every, int) or world_every < 1:
            raise ValueError(f"world_every must be an integer >= 1, got {world_every!r}")
        self.spec, self.world_every, self.random = spec, world_every, spec is not None
        if spec is not None:
            preview = np.random.default_rng(PREVIEW_SEED)
            world = generate(spec, preview, "random-preview", f"preview of {spec.path.name}")
        self.initial: World = world

    def next_world(self, rng: np.random.Generator, resets: int) -> World | None:
        if not self.random or resets % self.world_every:
            return None
        return generate(self.spec, rng, "random", f"drawn by {self.spec.path.name}")


def world_source(world: str | Path | World, world_every: int = 1) -> WorldSource:
    """A WorldSource of a World, a bundled world name or world file, "random" or a spec file."""
    if isinstance(world, World):
        return WorldSource(world, None, world_every)
    if is_generator_spec(world):
        return WorldSource(None, load_spec(world), world_every)
    return WorldSource(load_world(world), None, world_every)


def resolve_world(world: str | Path | World) -> World:
    """The one World a setting stands for: the world itself, or a spec's preview room (what the
    learner and the actors build their NavTask from: its shapes and targets do not matter)."""
    return world_source(world).initial
