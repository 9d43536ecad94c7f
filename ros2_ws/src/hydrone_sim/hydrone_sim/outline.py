"""The scan's outline (ROS-free): its returns and the segments between neighbouring returns, so
a wall between two beams is where they say it is. One place for the collision monitor
(hydrone_sim.monitor: the clearance ahead) and the observation's scan grid (TaskConfig.scan_grid,
NavTask.observe: the clearance around the drone). The outline is the best the scan knows: a
return between beams, below or above the scan's plane is not in it.

API:
    Outline(n_beams, fov, range_max): for the horizontal lidar fan (hydrone_sim.config).
      clearance(scan, points) -> float64[k]: the distance (m) from each body-frame point
          (float64[k, 2], x ahead, y left, m) to the outline of `scan` (the observation's first
          n_beams values: range / range_max, 1 = no return); +inf without any return.
    grid_points(cells, half_width) -> float64[cells * cells, 2]: the centres of a square grid
        of cells x cells points spanning [-half_width, half_width] in x and y, x-major (all
        y of the first x first, y ascending).
    grid_mirror(cells) -> int64[cells * cells]: where grid_points' reflection y -> -y puts
        each point (NavTask.mirror).
"""

from __future__ import annotations

import numpy as np

from hydrone_sim.config import beam_angles, full_circle


class Outline:
    def __init__(self, n_beams: int, fov: float, range_max: float) -> None:
        angles = beam_angles(n_beams, fov)
        self.n, self.range_max = n_beams, range_max
        self._cos, self._sin = np.cos(angles), np.sin(angles)
        self._closed = full_circle(fov)  # the last beam neighbours the first

    def clearance(self, scan, points) -> np.ndarray:
        scan = np.asarray(scan, dtype=np.float64)[: self.n]
        seen = scan < 1.0
        r = scan * self.range_max
        ax, ay = r * self._cos, r * self._sin  # the returns (unseen beams masked below)
        bx, by, pair = np.roll(ax, -1), np.roll(ay, -1), seen & np.roll(seen, -1)
        if not self._closed:
            pair[-1] = False
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        px, py = points[:, :1], points[:, 1:]
        ex, ey = bx - ax, by - ay
        t = np.clip(((px - ax) * ex + (py - ay) * ey) / np.maximum(ex * ex + ey * ey, 1e-12),
                    0.0, 1.0)
        segment = np.where(pair, np.hypot(ax + t * ex - px, ay + t * ey - py), np.inf)
        point = np.where(seen, np.hypot(ax - px, ay - py), np.inf)
        return np.minimum(segment.min(axis=1), point.min(axis=1))


def grid_points(cells: int, half_width: float) -> np.ndarray:
    axis = np.linspace(-half_width, half_width, cells) if cells > 1 else np.zeros(1)
    x, y = np.meshgrid(axis, axis, indexing="ij")
    return np.stack([x.ravel(), y.ravel()], axis=1)


def grid_mirror(cells: int) -> np.ndarray:
    return np.arange(cells * cells, dtype=np.int64).reshape(cells, cells)[:, ::-1].ravel()
