"""The curriculum of narrow ways (TaskConfig.narrow_fraction, not in the paper): training
episodes whose start reaches the goal only through a way that narrows below narrow_width.

The generalisation suite counts its episodes by their widest passage (the largest clearance at
which a 0.1 m flood fill connects start and goal); generated-room policies fail most on the ways
under 1.1 m. This module draws such episodes for training, from a coarser grid so that a room
costs ~0.1 s, not ~0.7 s.

API:
    NarrowGrid(world, goal_clearance): the CELL grid over the world's goal region (1 m wider in
        x and y): .points [nx, ny, nz, 3], .clearance (m) of each, .valid (inside the goal
        region and goal_clearance from every obstacle: where a start may lie), .world.
    sample_narrow(task, grid, rng) -> (start float64[3], goal float64[3]) | None: a goal from
        task.sample_goal, then a valid cell as the start, within task.config.start_radius of
        the goal (anywhere when 0) and min_goal_distance from it, connected to the goal through
        cells of REACH_CLEARANCE (0.7 m) but not through cells of narrow_width; None when
        TRIES goals in a row have no such start (a room without narrow ways).
"""

from __future__ import annotations

import numpy as np

from hydrone_sim.world import REACH_CLEARANCE, World, flood_fill, region_grid

CELL = 0.2  # m, the flood-fill grid (0.1 m, the suite's, costs 8 times as much)
TRIES = 20  # goals drawn before giving up on a room


class NarrowGrid:
    def __init__(self, world: World, goal_clearance: float) -> None:
        self.world = world
        z_range = (world.goal_low[2], world.goal_high[2])
        self.points, self.clearance = region_grid(world, CELL, z_range)
        inside = np.all((self.points >= world.goal_low) & (self.points <= world.goal_high), -1)
        self.valid = inside & (self.clearance >= goal_clearance)


def sample_narrow(task, grid: NarrowGrid, rng: np.random.Generator):
    cfg = task.config
    origin, shape = grid.points[0, 0, 0], np.array(grid.clearance.shape)
    flyable = grid.clearance >= REACH_CLEARANCE
    # A coarse grid misses some ways of narrow_width (they look narrow): half a cell less counts
    # them wide, so what it draws is narrow on the 0.1 m grid of the suite's widest_passage too.
    wide_free = grid.clearance >= cfg.narrow_width - 0.5 * CELL
    for _ in range(TRIES):
        goal = task.sample_goal(rng)
        index = tuple(np.clip(np.round((goal - origin) / CELL).astype(int), 0, shape - 1))
        far = np.linalg.norm(grid.points - goal, axis=-1)
        ok = grid.valid & (far >= cfg.min_goal_distance)
        if cfg.start_radius > 0.0:
            ok &= far <= cfg.start_radius
        if not ok.any():
            continue
        ok &= flood_fill(flyable, index) & ~flood_fill(wide_free, index)
        hits = np.flatnonzero(ok)
        if hits.size:
            return grid.points.reshape(-1, 3)[hits[int(rng.integers(hits.size))]].copy(), goal
    return None
