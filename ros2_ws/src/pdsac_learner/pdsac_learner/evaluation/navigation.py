"""The navigation protocol's episodes: per world, 100 committed (start, start yaw, goal) triples.

    python -m pdsac_learner.evaluation.navigation generate --world env2 [--seed 20261216]
                                                   [--episodes 100] [--out FILE]
    python -m pdsac_learner.evaluation.navigation check [WORLD | FILE ...]

WORLD is a bundled world's key (env2, env2_moved, heldout/room07) or a world file; a bundled
world's episodes are packaged as episodes/<key>.yaml (episodes/heldout/room07.yaml), and
`check` with no argument checks every packaged file.

The paper's protocol starts every trial at the world's start and aims at four fixed targets,
so a deterministic policy reaches each target in all 25 trials or in none. This protocol
draws, once, from NAV_SEED (a seed no training run uses), starts and goals anywhere in the
room: both are drawn by hydrone_sim.task.NavTask.sample_episode with random_start 1 and
start_radius 0 (a start like a goal, uniform yaw, then a goal), so they keep the world's
goal_clearance from every obstacle and lie in its goal region; the goal is at least
MIN_GOAL_DISTANCE (3 m) from the start; and the goal is reachable from the start by a flood fill
(`reach_labels`: 6-connected cells of REACH_CELL m that keep REACH_CLEARANCE m from every
obstacle between REACH_Z, the criterion the tests apply to the paper's targets). Pairs that fail
the flood fill are drawn again. Each episode is one trial of the deterministic policy.

API:
    NAV_SEED, N_EPISODES, MIN_GOAL_DISTANCE, REACH_CLEARANCE, REACH_Z, REACH_CELL,
    PASSAGE_LEVELS
    Episode(start float64[3], yaw (rad), goal float64[3])
    NavigationError(ValueError): one-line message.
    navigation_task(world, sim_params=None) -> NavTask drawing the protocol's pairs
        (config/sim.yaml's settings, sim_params over them).
    reach_labels(world, clearance=REACH_CLEARANCE) -> Reach: connected free cells (cells at
        least `clearance` m from every obstacle); .same_component(a, b) -> bool.
    widest_passage(world, start, goal, levels=PASSAGE_LEVELS) -> float: the largest level (m)
        at which start and goal connect, 0.0 at none: how narrow the way an episode needs is
        (the generalisation suite's outcomes by_passage); widest_passages(world, pairs,
        levels) -> [float]: the same for many (start, goal) pairs.
    generate(world, seed=NAV_SEED, n=N_EPISODES) -> list[Episode] (deterministic in seed).
    validate(world, episodes) -> list[str]: every problem (empty: valid).
    world_key(world) -> str: the name load_world finds a bundled world by (env2,
        heldout/room07: its file's path under hydrone_sim/worlds), else world.name.
    episodes_path(key) -> Path of the packaged file (episodes/<key>.yaml).
    packaged_keys() -> sorted keys of every packaged episode file.
    load_episodes(path_or_world) -> (header dict, list[Episode]); write_episodes(path, ...).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml
from hydrone_sim.world import REACH_CLEARANCE, region_grid  # 0.7 m: one flyable-way rule

NAV_SEED = 20261216  # drawn once; training seeds are small integers (0-4)
N_EPISODES = 100
MIN_GOAL_DISTANCE = 3.0  # m
REACH_Z = (0.5, 3.5)  # m
REACH_CELL = 0.1  # m
# m: clearances at which widest_passage tests whether start and goal connect; an episode's
# passage is the largest that does (REACH_CLEARANCE, the first, always does for a valid one).
PASSAGE_LEVELS = (REACH_CLEARANCE, 0.9, 1.1, 1.5)
EPISODES_DIR = Path(__file__).resolve().parent / "episodes"
_DECIMALS = 3  # mm in the file; validity is checked on the rounded values


class NavigationError(ValueError):
    """A missing or malformed episode file, or an unknown world (one-line message)."""


@dataclass(frozen=True)
class Episode:
    start: tuple[float, float, float]  # m, odom frame
    yaw: float  # rad
    goal: tuple[float, float, float]  # m


def _world(world):
    from hydrone_sim.world import WorldError, load_world

    if not isinstance(world, str | Path):
        return world
    try:
        return load_world(world)
    except WorldError as err:
        raise NavigationError(str(err)) from None


def navigation_task(world, sim_params: dict | None = None):
    """The NavTask whose sample_episode draws this protocol's pairs: config/sim.yaml's
    settings (with sim_params, {SimConfig or TaskConfig field: value}, over them) with
    random_start 1, start_radius 0 and min_goal_distance MIN_GOAL_DISTANCE."""
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.task import NavTask

    world = _world(world)
    sim_cfg, task_cfg = load_sim_params(overrides=sim_params)
    task_cfg = dataclasses.replace(task_cfg, random_start=1.0, start_radius=0.0,
                                   min_goal_distance=MIN_GOAL_DISTANCE)
    return NavTask(world, task_cfg, sim_cfg)


class _Grid(NamedTuple):
    origin: np.ndarray  # m, the cell (0, 0, 0)
    clearance: np.ndarray  # m, float64[nx, ny, nz]: distance of each cell to the obstacles


def _grid(world) -> _Grid:
    """The REACH_CELL grid over the goal region (+ 1 m each side in x and y, z in REACH_Z)."""
    points, clearance = region_grid(world, REACH_CELL, REACH_Z)
    return _Grid(points[0, 0, 0], clearance)


class Reach:
    """Connected components of the free cells (clearance >= `clearance`, default
    REACH_CLEARANCE; z in REACH_Z)."""

    def __init__(self, world, clearance: float = REACH_CLEARANCE, grid: _Grid | None = None):
        from scipy import ndimage  # connected-component labelling (a flood fill of every cell)

        grid = grid or _grid(world)
        self.origin = grid.origin
        self.shape = grid.clearance.shape
        # default structure: 6 neighbours in 3-D
        self.labels, self.count = ndimage.label(grid.clearance >= clearance)

    def label(self, point) -> int:
        """Component of the cell nearest to point (0: blocked or outside the grid)."""
        index = np.round((np.asarray(point, dtype=np.float64) - self.origin) / REACH_CELL)
        index = index.astype(int)
        if np.any(index < 0) or np.any(index >= self.shape):
            return 0
        return int(self.labels[tuple(index)])

    def same_component(self, a, b) -> bool:
        la = self.label(a)
        return la != 0 and la == self.label(b)


@lru_cache(maxsize=2)
def _grid_cached(name: str, path: str) -> _Grid:
    return _grid(_world(path))


@lru_cache(maxsize=8)
def _reach_cached(name: str, path: str, clearance: float = REACH_CLEARANCE) -> Reach:
    return Reach(None, clearance, _grid_cached(name, path))


def reach_labels(world, clearance: float = REACH_CLEARANCE) -> Reach:
    world = _world(world)
    return _reach_cached(world.name, str(world.path), clearance)


def widest_passage(world, start, goal, levels=PASSAGE_LEVELS) -> float:
    """The largest of `levels` (m) at which start and goal connect through cells at least that
    far from every obstacle (0.0: at none of them): how wide the way an episode needs is; the
    drone ends an episode nearer than collision_range (0.65 m) to an obstacle."""
    return widest_passages(world, [(start, goal)], levels)[0]


def widest_passages(world, pairs, levels=PASSAGE_LEVELS) -> list[float]:
    """widest_passage of each (start, goal) pair, the world read and labelled once."""
    world = _world(world)
    reaches = [(c, reach_labels(world, c)) for c in levels]
    return [max((c for c, r in reaches if r.same_component(a, b)), default=0.0)
            for a, b in pairs]


def _rounded(start, yaw: float, goal) -> Episode:
    r = lambda v: tuple(round(float(x), _DECIMALS) for x in v)  # noqa: E731
    return Episode(r(start), math.radians(round(math.degrees(yaw), _DECIMALS)), r(goal))


def episode_problems(task, reach: Reach, e: Episode) -> list[str]:
    """What is wrong with one episode ([] when nothing)."""
    problems = []
    start, goal = np.array(e.start), np.array(e.goal)
    if not task.goal_is_valid(start):
        problems.append(f"start {list(e.start)} is outside the goal region or closer than "
                        f"{task.config.goal_clearance} m to an obstacle")
    if not task.goal_is_valid(goal):
        problems.append(f"goal {list(e.goal)} is outside the goal region or closer than "
                        f"{task.config.goal_clearance} m to an obstacle")
    distance = float(np.linalg.norm(goal - start))
    if distance < MIN_GOAL_DISTANCE:
        problems.append(f"goal {list(e.goal)} is {distance:.2f} m from the start "
                        f"(< {MIN_GOAL_DISTANCE} m)")
    if not math.isfinite(e.yaw) or abs(e.yaw) > math.pi + 1e-9:
        problems.append(f"start yaw {e.yaw} is not in [-pi, pi]")
    if not reach.same_component(start, goal):
        problems.append(f"goal {list(e.goal)} is not reachable from start {list(e.start)} "
                        "by the flood fill")
    return problems


def generate(world, seed: int = NAV_SEED, n: int = N_EPISODES) -> list[Episode]:
    """n valid episodes drawn from seed (the same list for the same seed and world)."""
    from hydrone_sim.task import yaw_pitch

    task = navigation_task(world)
    reach = reach_labels(task.world)
    rng = np.random.default_rng(seed)
    episodes: list[Episode] = []
    for _ in range(1000 * n):
        (start, quaternion), goal = task.sample_episode(rng)
        e = _rounded(start, yaw_pitch(quaternion)[0], goal)
        if not episode_problems(task, reach, e):  # rounding or the flood fill: draw again
            episodes.append(e)
            if len(episodes) == n:
                return episodes
    raise NavigationError(f"world {task.world.name}: found only {len(episodes)} of {n} "
                          "reachable episodes")


def validate(world, episodes: list[Episode]) -> list[str]:
    """Every problem of an episode list ("episode i: ..."), [] when it is valid."""
    task = navigation_task(world)
    reach = reach_labels(task.world)
    problems = [f"episode {i}: {p}" for i, e in enumerate(episodes)
                for p in episode_problems(task, reach, e)]
    if len(episodes) != N_EPISODES:
        problems.append(f"{len(episodes)} episodes, expected {N_EPISODES}")
    return problems


def world_key(world) -> str:
    """env2 / heldout/room07 for a bundled world (whatever path it was loaded by), else its name."""
    from hydrone_sim.world import WORLDS_DIR

    world = _world(world)
    try:
        relative = Path(world.path).resolve().relative_to(WORLDS_DIR.resolve())
    except (TypeError, ValueError):  # no file, or a file outside the bundled folder
        return world.name
    return relative.with_suffix("").as_posix()


def episodes_path(world_key: str) -> Path:
    return EPISODES_DIR / f"{world_key}.yaml"


def packaged_keys() -> list[str]:
    return sorted(p.relative_to(EPISODES_DIR).with_suffix("").as_posix()
                  for p in EPISODES_DIR.rglob("*.yaml"))


def _vector(value, where: str, path) -> tuple[float, float, float]:
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
            or not all(math.isfinite(v) for v in value)):
        raise NavigationError(f"episode file {path}: {where}: expected [x, y, z], got {value!r}")
    return tuple(float(v) for v in value)


def load_episodes(path_or_world: str | Path) -> tuple[dict, list[Episode]]:
    """(header, episodes) of an episode file, or of a world's packaged one by its key."""
    text = str(path_or_world)
    packaged = episodes_path(text)
    is_path = text.endswith((".yaml", ".yml")) or ("/" in text and not packaged.is_file())
    path = Path(text) if is_path else packaged
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as err:
        hint = (f"; make it with python -m pdsac_learner.evaluation.navigation generate --world "
                f"{path.stem} --out {path}") if not path.exists() else ""
        raise NavigationError(f"cannot read episode file {path}: {err.strerror}{hint}") from None
    except yaml.YAMLError as err:
        raise NavigationError(f"episode file {path} is not valid YAML: "
                              f"{' '.join(str(err).split())}") from None
    if not isinstance(data, dict) or not isinstance(data.get("episodes"), list):
        raise NavigationError(f"episode file {path}: expected a mapping with an 'episodes' list")
    episodes = []
    for i, item in enumerate(data["episodes"]):
        if not isinstance(item, dict) or set(item) != {"start", "yaw_deg", "goal"}:
            raise NavigationError(f"episode file {path}: episodes[{i}]: expected the keys "
                                  "start, yaw_deg, goal")
        yaw = item["yaw_deg"]
        if isinstance(yaw, bool) or not isinstance(yaw, int | float) or not math.isfinite(yaw):
            raise NavigationError(f"episode file {path}: episodes[{i}].yaw_deg: expected a "
                                  f"number, got {yaw!r}")
        episodes.append(Episode(_vector(item["start"], f"episodes[{i}].start", path),
                                math.radians(yaw), _vector(item["goal"], f"episodes[{i}].goal",
                                                           path)))
    header = {k: v for k, v in data.items() if k != "episodes"}
    return header, episodes


def episode_text(world_name: str, episodes: list[Episode], seed: int) -> str:
    """The file's text: a header and one flow-style line per episode (hand-written so that
    each episode is one line of the diff; yaml.safe_dump would spread it over nine)."""
    command = (f"python -m pdsac_learner.evaluation.navigation generate --world {world_name} "
               f"--seed {seed}")
    lines = [f"# The navigation protocol's episodes of {world_name} (pdsac_learner.evaluation."
             "navigation): drawn once, do not edit.", f"# Made by: {command}",
             f"world: {world_name}", f"seed: {seed}", f"command: \"{command}\"",
             f"min_goal_distance: {MIN_GOAL_DISTANCE}",
             f"reach: {{clearance: {REACH_CLEARANCE}, z: [{REACH_Z[0]}, {REACH_Z[1]}], "
             f"cell: {REACH_CELL}}}", "episodes:"]
    f = lambda v: ", ".join(f"{x:.{_DECIMALS}f}" for x in v)  # noqa: E731
    for e in episodes:
        lines.append(f"  - {{start: [{f(e.start)}], yaw_deg: "
                     f"{math.degrees(e.yaw):.{_DECIMALS}f}, goal: [{f(e.goal)}]}}")
    return "\n".join(lines) + "\n"


def write_episodes(path: str | Path, world_name: str, episodes: list[Episode],
                   seed: int) -> Path:
    from pdsac_learner.atomic import write_text_atomic

    return write_text_atomic(path, episode_text(world_name, episodes, seed))


def _check(target: str) -> list[str]:
    header, episodes = load_episodes(target)
    world = header.get("world", Path(target).stem)
    problems = validate(str(world), episodes)
    seed = header.get("seed")
    if isinstance(seed, int) and not problems and generate(str(world), seed) != episodes:
        problems.append(f"the episodes are not those seed {seed} draws (regenerate them)")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="navigation", description=__doc__.split("\n\n")[1])
    sub = parser.add_subparsers(dest="command", required=True)
    gen = sub.add_parser("generate", help="draw a world's episodes and write the file")
    gen.add_argument("--world", required=True, help="env1 | env2 | env3 | env2_moved | "
                     "heldout/room07 | world YAML")
    gen.add_argument("--seed", type=int, default=NAV_SEED)
    gen.add_argument("--episodes", type=int, default=N_EPISODES)
    gen.add_argument("--out", type=Path, help="default: the packaged episodes/<world>.yaml")
    chk = sub.add_parser("check", help="validate episode files (default: every packaged one)")
    chk.add_argument("files", nargs="*", help="episode files or world names")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if args.command == "generate":
            if args.episodes < 1:
                raise NavigationError(f"--episodes must be >= 1, got {args.episodes}")
            world = _world(args.world)
            episodes = generate(world, args.seed, args.episodes)
            key = world_key(world)
            out = args.out or episodes_path(key)
            write_episodes(out, key, episodes, args.seed)
            print(f"{len(episodes)} episodes of {key} (seed {args.seed}): {out}")
            return 0
        targets = args.files or packaged_keys()
        failed = 0
        for target in targets:
            problems = _check(target)
            failed += bool(problems)
            print(f"{target}: {'valid' if not problems else problems[0]}"
                  + (f" (+{len(problems) - 1} more)" if len(problems) > 1 else ""))
        return 1 if failed else 0
    except NavigationError as err:
        print(f"navigation: {' '.join(str(err).split())}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
