"""The navigator's decisions, without ROS: when to act, what to command, when a goal ends.

API:
    NavigationCore(task, policy, observation, control_rate, stale_timeout=0.5, speed_scale=1.0)
        task: hydrone_sim.task.NavTask of the policy's training (observe, outcome, action_to_cmd:
        the very code the policy was trained and evaluated with, so arrival, collision and
        timeout cannot disagree with training); policy: obs -> action in [-1, 1]^3 (one
        with reset(), such as a recurrent policy, is reset at each goal's start);
        observation: the metadata's "observation" dict (lidar fan of the training).
      check_scan(n, angle_min, angle_increment) raises ScanMismatch (one line)
      on_scan(ranges, stamp, now) / on_odom(position, quaternion, stamp, now) /
      on_vertical(index, value, now) -> Output
      set_goal(target, now) -> (goal_id, Output); cancel(goal_id, now) -> Output
      tick(now) -> Output  (the wall-clock timer); shutdown(now) -> Output
      active_goal -> int | None; steps -> control steps of the active goal
    Output(cmd float64[3] (linear_x, angular_z, linear_z) or None, ended [GoalEnd], feedback)
    GoalEnd(goal_id, outcome, message, distance, time_flown); Feedback(goal_id, distance,
    time_flown). OUTCOMES: arrived, collision, timeout, aborted, canceled.

`now` is wall-clock seconds (time.monotonic in the node), `stamp` the sensor's own header
stamp in seconds (simulated time in the sim): ages and staleness use `now`, time flown uses
`stamp`.

Control step: one per scan, as the policy was trained (one step per scan): a scan whose
odometry of the same stamp or later is in hand acts at once, else when that odometry comes (the
sim publishes the scan first); a newer scan replaces a waiting one (the navigator is behind:
act on the newest). Clocks that never give the odometry a stamp as new as the scan's do not
stall it: after half a control period of waiting (wall time) the scan acts with the latest
odometry, at the next odometry message or timer tick. The step asks NavTask.outcome first (with the goal's step
count, so a timeout is the task's max_steps) and ends the goal on arrival, collision or
timeout; otherwise NavTask.observe -> policy -> action_to_cmd, scaled by speed_scale. The
timer (control_rate) keeps cmd_vel flowing when scans are late: it repeats the command when
no step published for 1.5 periods, and ends the goal (aborted) when the scan, the odometry
or a vertical rangefinder the policy needs is older than stale_timeout (counted from the
goal's start for data never seen). NaN in the scan or odometry, a non-finite action,
preemption by a new goal and shutdown end the goal too (aborted); cancel ends it canceled.
Every end commands zero. No goal: nothing is published after that zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from hydrone_sim.task import OutOfBounds

OUTCOMES = ("arrived", "collision", "timeout", "aborted", "canceled")
_ANGLE_TOLERANCE = 1e-3  # rad: float32 angles of a LaserScan against the float64 metadata
_REPEAT_PERIODS = 1.5  # the timer repeats the command after this many periods without a step
_ZERO = np.zeros(3)


class ScanMismatch(ValueError):
    """A scan that does not fit the policy's training (beam count, field of view)."""


@dataclass(frozen=True)
class GoalEnd:
    goal_id: int
    outcome: str  # one of OUTCOMES
    message: str
    distance: float  # m to the target at the end (NaN without odometry)
    time_flown: float  # s of sensor time since the goal's first control step


@dataclass(frozen=True)
class Feedback:
    goal_id: int
    distance: float
    time_flown: float


@dataclass
class Output:
    cmd: np.ndarray | None = None  # publish this now
    ended: list[GoalEnd] = field(default_factory=list)
    feedback: Feedback | None = None


@dataclass
class _Goal:
    goal_id: int
    target: np.ndarray
    started: float  # wall s
    prev_action: np.ndarray
    cmd: np.ndarray = field(default_factory=lambda: _ZERO.copy())
    steps: int = 0
    first_stamp: float | None = None
    time_flown: float = 0.0
    prev_obs: np.ndarray | None = None  # the earlier scans of the next input (scan_history)


class NavigationCore:
    def __init__(self, task, policy, observation: dict, control_rate: float,
                 stale_timeout: float = 0.5, speed_scale: float = 1.0) -> None:
        if not 0.0 < speed_scale <= 1.0:
            raise ValueError(f"speed_scale must be in (0, 1], got {speed_scale}")
        if not stale_timeout > 0.0:
            raise ValueError(f"stale_timeout must be > 0, got {stale_timeout}")
        if not control_rate > 0.0:
            raise ValueError(f"control_rate must be > 0, got {control_rate}")
        self.task, self.policy, self.observation = task, policy, observation
        self._reset = getattr(policy, "reset", None)
        self.period = 1.0 / control_rate
        self.stale_timeout, self.speed_scale = float(stale_timeout), float(speed_scale)
        self.n_vertical = task.n_ranges - task.n_beams
        self._goal: _Goal | None = None
        self._next_id = 1
        self._scan = self._scan_stamp = self._scan_time = None
        self._odom = self._odom_stamp = self._odom_time = None
        self._vertical = np.full(self.n_vertical, np.inf, dtype=np.float32)
        self._vertical_time: list[float | None] = [None] * self.n_vertical
        self._pending = False  # a scan waits for its odometry
        self._last_publish = -math.inf

    # --- state --------------------------------------------------------------------------
    @property
    def active_goal(self) -> int | None:
        return self._goal.goal_id if self._goal else None

    @property
    def steps(self) -> int:
        return self._goal.steps if self._goal else 0

    def distance(self) -> float:
        if self._goal is None or self._odom is None:
            return math.nan
        return self.task.distance(self._odom[0], self._goal.target)

    # --- sensors ------------------------------------------------------------------------
    def check_scan(self, n: int, angle_min: float, angle_increment: float) -> None:
        want = self.observation
        if n != want["n_beams"]:
            raise ScanMismatch(f"the scan has {n} beams, the policy was trained with "
                               f"{want['n_beams']}")
        full = abs(n * angle_increment - 2 * math.pi) < _ANGLE_TOLERANCE * n
        fov = n * angle_increment if full else (n - 1) * angle_increment
        if abs(fov - want["fov"]) > _ANGLE_TOLERANCE or \
                abs(angle_min - want["angle_min"]) > _ANGLE_TOLERANCE:
            raise ScanMismatch(
                f"the scan covers {math.degrees(fov):.1f} deg from {math.degrees(angle_min):.1f}"
                f" deg, the policy was trained with {math.degrees(want['fov']):.1f} deg from "
                f"{math.degrees(want['angle_min']):.1f} deg")

    def on_scan(self, ranges, stamp: float, now: float) -> Output:
        ranges = np.asarray(ranges, dtype=np.float32)
        self._scan, self._scan_stamp, self._scan_time = ranges, float(stamp), now
        if np.isnan(ranges).any():
            self._pending = False
            return self._end_active("aborted", "the scan holds NaN", now)
        if self._odom is not None and self._odom_stamp >= stamp:
            self._pending = False
            return self._step(now)
        self._pending = True
        return Output()

    def _pending_due(self, now: float) -> bool:
        """A waiting scan acts now: its odometry came, or it waited half a period."""
        if not self._pending or self._odom is None:
            return False
        return self._odom_stamp >= self._scan_stamp or now - self._scan_time >= 0.5 * self.period

    def on_odom(self, position, quaternion, stamp: float, now: float) -> Output:
        position = np.asarray(position, dtype=np.float64)
        quaternion = np.asarray(quaternion, dtype=np.float64)
        self._odom, self._odom_stamp, self._odom_time = (position, quaternion), float(stamp), now
        if not (np.isfinite(position).all() and np.isfinite(quaternion).all()):
            self._pending = False
            return self._end_active("aborted", "the odometry holds NaN or inf", now)
        if self._pending_due(now):
            self._pending = False
            return self._step(now)
        return Output()

    def on_vertical(self, index: int, value: float, now: float) -> Output:
        """Rangefinder `index` (0 up, 1 down) of a policy trained with vertical_rangefinders."""
        self._vertical[index] = value
        self._vertical_time[index] = now
        if math.isnan(value):
            return self._end_active("aborted", "a vertical rangefinder reads NaN", now)
        return Output()

    # --- goals --------------------------------------------------------------------------
    def set_goal(self, target, now: float) -> tuple[int, Output]:
        """Starts a goal (float64[3] in the odometry frame); a running one ends aborted."""
        target = np.asarray(target, dtype=np.float64).reshape(3)
        if not np.isfinite(target).all():
            raise ValueError(f"goal has NaN or inf: {target.tolist()}")
        out = self._end_active("aborted", "preempted by a new goal", now)
        goal_id, self._next_id = self._next_id, self._next_id + 1
        self._goal = _Goal(goal_id, target, now, np.zeros(self.task.act_dim, dtype=np.float32))
        if self._reset is not None:  # a goal is an episode: a memory starts empty, as trained
            self._reset()
        return goal_id, out

    def cancel(self, goal_id: int, now: float) -> Output:
        if self._goal is None or self._goal.goal_id != goal_id:
            return Output()
        return self._end_active("canceled", "canceled by the client", now)

    def shutdown(self, now: float) -> Output:
        out = self._end_active("aborted", "the navigator is shutting down", now)
        out.cmd = _ZERO.copy()
        return out

    # --- the timer ----------------------------------------------------------------------
    def tick(self, now: float) -> Output:
        goal = self._goal
        if goal is None:
            return Output()
        stale = self._stale(now, goal.started)
        if stale:
            return self._end_active("aborted", stale, now)
        if self._pending_due(now):
            self._pending = False
            return self._step(now)
        if now - self._last_publish >= _REPEAT_PERIODS * self.period:
            self._last_publish = now
            return Output(cmd=goal.cmd.copy())
        return Output()

    def _stale(self, now: float, since: float) -> str:
        sources = [("scan", self._scan_time), ("odometry", self._odom_time)]
        sources += [(f"{('up', 'down')[i]} rangefinder", t) for i, t in
                    enumerate(self._vertical_time)]
        for name, seen in sources:
            age = now - max(since, -math.inf if seen is None else seen)
            if age > self.stale_timeout:
                what = "no" if seen is None else "no new"
                return (f"{what} {name} for {age:.2f} s (stale_timeout "
                        f"{self.stale_timeout:g} s): stopped")
        return ""

    # --- the control step ---------------------------------------------------------------
    def _step(self, now: float) -> Output:
        goal = self._goal
        if goal is None or self._odom is None:
            return Output()
        stale = self._stale(now, goal.started)
        if stale:
            return self._end_active("aborted", stale, now)
        ranges = self._scan
        if self.n_vertical:
            if np.isnan(self._vertical).any():
                return self._end_active("aborted", "a vertical rangefinder reads NaN", now)
            ranges = np.concatenate([ranges, self._vertical])
        position, quaternion = self._odom
        try:  # what a real sensor cannot read (negative ranges, no unit quaternion): stop
            self.task.check_state(ranges, position, quaternion, goal.target)
        except OutOfBounds as err:
            return self._end_active("aborted", f"impossible sensor values: {err}", now)
        if goal.first_stamp is None:
            goal.first_stamp = self._scan_stamp
        goal.time_flown = self._scan_stamp - goal.first_stamp
        result = self.task.outcome(ranges, position, quaternion, goal.target, False, goal.steps)
        if result.terminated or result.truncated:
            return self._end_active(result.outcome, _MESSAGES[result.outcome], now)
        obs = self.task.observe(ranges, position, quaternion, goal.target, goal.prev_action,
                                goal.prev_obs)
        goal.prev_obs = obs
        action = np.asarray(self.policy(obs), dtype=np.float32).reshape(self.task.act_dim)
        if not np.isfinite(action).all():
            return self._end_active("aborted", f"the policy returned {action.tolist()}", now)
        action = np.minimum(np.maximum(action, -1.0), 1.0)
        goal.cmd = self.task.action_to_cmd(action) * self.speed_scale
        goal.prev_action = action
        goal.steps += 1
        self._last_publish = now
        feedback = Feedback(goal.goal_id, self.distance(), goal.time_flown)
        return Output(cmd=goal.cmd.copy(), feedback=feedback)

    def _end_active(self, outcome: str, message: str, now: float) -> Output:
        goal = self._goal
        if goal is None:
            return Output()
        end = GoalEnd(goal.goal_id, outcome, message, self.distance(), goal.time_flown)
        self._goal = None
        self._last_publish = now
        return Output(cmd=_ZERO.copy(), ended=[end])


_MESSAGES = {
    "arrived": "arrived: within the arrival radius",
    "collision": "collision: the collision range or the altitude limits were breached; stopped",
    "timeout": "timeout: the task's episode length ran out; stopped",
}
