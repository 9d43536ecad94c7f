"""A privileged expert: what the drone's limits and the episode's 100 s allow when the map is
known. It plans on the room's obstacles and is shown the true pose, so it is no mapless policy
and no baseline to beat; it bounds what a policy of the same drone can reach on a protocol
(issue 22 asks for 90 % of the held-out rooms: can the paper's 0.25 m/s and 0.1 rad/s fly them
at all in 500 steps?).

    python -m pdsac_learner.evaluation.generalization --expert --out DIR [--rooms N]
        the generalisation suite flown by the expert (generalization.json, label "expert").

    Expert(reverse=True, turn_scale=0.0): a Policy for evaluation.loop.run_trial. Before each action the loop shows it the
        frame, the goal and the task (see_frame); it keeps, per world, a grid of CELL (m) over
        the goal region and, per goal, the cost to go from every free cell (Dijkstra; free:
        clearance >= MIN_CLEARANCE, cost per m 1 + CROWDING * how far the clearance is below
        PREFERRED_CLEARANCE), and flies toward the point LOOKAHEAD (m) down that field from its
        cell: yaw toward it at up to max_angular (proportionally to the heading error with
        turn_scale), forward (or backward, whichever needs less turning, unless reverse is
        False) at max_linear scaled down as the heading error grows, climb at max_vertical.

The planner is written here (scipy's csgraph Dijkstra on a numpy-built grid graph): no kept
library plans for a unicycle over a signed-distance room, and the bound needs only a good one.
"""

from __future__ import annotations

import math

import numpy as np

from pdsac_learner.evaluation.trials import EvaluationError

CELL = 0.2  # m, the planning grid (x, y, z)
Z_RANGE = (0.5, 3.5)  # m, the altitudes planned through (the navigation goals' REACH_Z)
MIN_CLEARANCE = 0.7  # m, free cells (navigation.REACH_CLEARANCE: every episode's way has it)
PREFERRED_CLEARANCE = 1.2  # m, below this a cell costs more ...
CROWDING = 4.0  # ... 1 + CROWDING * (PREFERRED_CLEARANCE - clearance) per m
LOOKAHEAD = 0.6  # m down the field: the point flown toward
FULL_SPEED_ERROR = 0.05  # rad: heading errors up to this fly at max_linear ...
STOP_ERROR = 0.4  # rad: ... falling to 0 here (turn on the spot)
SWITCH_MARGIN = 0.3  # rad: forward <-> backward only when the other is this much better
CLIMB_TIME = 0.8  # s, altitude error / this = the vertical speed asked (then clipped)
# The 26 neighbours of a cell (one of each +-offset pair: the graph is undirected).
_OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)
                     if (i, j, k) > (0, 0, 0)])


class _Grid:
    """The free cells of one world and the weighted graph between neighbours."""

    def __init__(self, world) -> None:
        from hydrone_sim.world import region_grid
        from scipy.sparse import coo_matrix

        points, clearance = region_grid(world, CELL, Z_RANGE)
        self.origin, self.shape = points[0, 0, 0], clearance.shape
        free = clearance >= MIN_CLEARANCE
        self.index = np.full(self.shape, -1, dtype=np.int64)
        self.index[free] = np.arange(int(free.sum()))
        self.points = points[free]  # float64[n, 3], node order
        self.clearance = clearance[free]
        crowd = 1.0 + CROWDING * np.maximum(PREFERRED_CLEARANCE - clearance, 0.0)
        rows, cols, weights = [], [], []
        n = np.array(self.shape)
        for off in _OFFSETS:
            a = tuple(slice(max(0, -o), s - max(0, o)) for o, s in zip(off, n, strict=True))
            b = tuple(slice(max(0, o), s - max(0, -o)) for o, s in zip(off, n, strict=True))
            both = free[a] & free[b]
            length = CELL * float(np.linalg.norm(off))
            rows.append(self.index[a][both])
            cols.append(self.index[b][both])
            weights.append(length * 0.5 * (crowd[a][both] + crowd[b][both]))
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        size = len(self.points)
        self.graph = coo_matrix((np.concatenate(weights), (rows, cols)),
                                shape=(size, size)).tocsr()

    def node(self, point) -> int:
        """The free cell nearest to point (-1: none within 3 cells)."""
        center = np.round((np.asarray(point, dtype=np.float64) - self.origin) / CELL).astype(int)
        best, best_d = -1, math.inf
        for reach in range(4):
            lo = np.maximum(center - reach, 0)
            hi = np.minimum(center + reach + 1, self.shape)
            if np.any(lo >= hi):
                continue
            block = self.index[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]
            nodes = block[block >= 0]
            if len(nodes):
                d = np.linalg.norm(self.points[nodes] - point, axis=1)
                i = int(np.argmin(d))
                if d[i] < best_d:
                    best, best_d = int(nodes[i]), float(d[i])
                if reach >= 1:
                    return best
        return best


_GRIDS: dict[str, _Grid] = {}  # by world content (generated rooms share a name and path)


def _grid(world) -> _Grid:
    import hashlib

    key = hashlib.sha256(repr((world.name, world.obstacles)).encode()).hexdigest()
    if key not in _GRIDS:
        if len(_GRIDS) >= 4:
            _GRIDS.pop(next(iter(_GRIDS)))
        _GRIDS[key] = _Grid(world)
    return _GRIDS[key]


class Expert:
    """The privileged expert (module docstring): a Policy with see_frame."""

    label = "expert"

    def __init__(self, reverse: bool = True, turn_scale: float = 0.0) -> None:
        """reverse: fly backward when that needs less turning (False: forward only, turning on
        the spot first). turn_scale (rad): the heading error asked to turn at max_angular,
        smaller errors proportionally slower (0: the error turned away within one control
        period, nearly always max_angular: the fastest turn, a bang-bang label)."""
        if turn_scale < 0:
            raise EvaluationError(f"the expert's turn_scale must be >= 0, got {turn_scale}")
        self.reverse, self.turn_scale = reverse, turn_scale
        self._world = self._grid = self._goal_key = None
        self._next = None  # per node: the next node toward the goal (-9999: none)
        self._target = -1  # the goal's node
        self._frame = self._goal = self._task = None
        self._backward = False

    def plan(self, world, goal) -> None:
        """The cost-to-go field toward goal in world (kept while both stay the same)."""
        if world is not self._world:
            self._world, self._grid, self._goal_key = world, _grid(world), None
        grid, key = self._grid, tuple(np.round(goal, 6))
        if key != self._goal_key:
            from scipy.sparse.csgraph import dijkstra

            target = grid.node(goal)
            if target < 0:
                raise EvaluationError(f"the expert finds no free cell near the goal "
                                      f"{np.round(goal, 3).tolist()} in {world.name}")
            _, pred = dijkstra(grid.graph, directed=False, indices=target,
                               return_predecessors=True)
            self._goal_key, self._next, self._target = key, pred, target
            self._backward = False
        self._goal = np.asarray(goal, dtype=np.float64)

    def reaches(self, point) -> bool:
        """Whether the planned goal can be reached from point (its cell joins the goal's)."""
        node = self._grid.node(point)
        return node >= 0 and (node == self._target or self._next[node] >= 0)

    def see_frame(self, frame, goal, task) -> None:
        self.plan(task.world, goal)
        self._frame, self._task = frame, task

    def _aim(self, position) -> np.ndarray:
        """The point LOOKAHEAD down the field from position's cell (the goal near its end)."""
        grid, node = self._grid, self._grid.node(position)
        if node < 0 or self._next[node] < 0 and node != self._target:
            return self._goal
        travelled, here = 0.0, grid.points[node]
        while travelled < LOOKAHEAD:
            nxt = self._next[node]
            if nxt < 0:
                return self._goal
            travelled += float(np.linalg.norm(grid.points[nxt] - here))
            node, here = nxt, grid.points[nxt]
        return here

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        from hydrone_sim.task import yaw_pitch

        if self._frame is None:
            raise EvaluationError("the expert flies only through evaluation.loop.run_trial, "
                                  "which shows it each frame (see_frame)")
        position = np.asarray(self._frame.position, dtype=np.float64)
        sim = self._task.sim_config
        aim = self._aim(position)
        if np.linalg.norm(self._goal - position) < LOOKAHEAD + CELL:
            aim = self._goal
        yaw, _ = yaw_pitch(self._frame.quaternion)
        dx, dy = aim[0] - position[0], aim[1] - position[1]
        error = math.remainder(math.atan2(dy, dx) - yaw, 2 * math.pi)
        back_error = math.remainder(error - math.pi, 2 * math.pi)
        current, other = (back_error, error) if self._backward else (error, back_error)
        if self.reverse and abs(other) + SWITCH_MARGIN < abs(current):
            self._backward = not self._backward
            current = other
        if math.hypot(dx, dy) < 1e-6:
            current = 0.0
        speed = min(max((STOP_ERROR - abs(current)) / (STOP_ERROR - FULL_SPEED_ERROR), 0.0), 1.0)
        turn = current / (self.turn_scale or sim.max_angular * sim.control_period)
        climb = (aim[2] - position[2]) / CLIMB_TIME / sim.max_vertical
        action = np.array([-speed if self._backward else speed, turn, climb], dtype=np.float32)
        return np.clip(action, -1.0, 1.0)
