"""Pacing an explorer to the learner: at most D env steps per learner update (ROS-free).

The paper's actors each ran a real-time Gazebo, so every explorer gave the learner about the
same number of transitions per update and K explorers gave K times as many as one. Here the
sims run as fast as two cores allow and one explorer takes the CPU that four would share, so
without a cap SAC's single explorer collects almost as much per update as PDSAC's four. With
`explorer_steps_per_update` D > 0 each explorer waits while it is more than D steps per update
ahead of the learner (whose progress it reads from the PolicyWeights' learner_updates), and the
learner waits for K * D transitions per update (sac.updates_per_transition): the two limits meet
at exactly D per explorer per update.

The cap starts at the second increase of learner_updates the explorer sees: before it the
learner may still be filling its replay (a fresh start publishes its first weights after
weights_every updates, a resumed one at once and then waits for min_replay new transitions),
and the first increase gives the publication period. The slack, two periods' worth of steps
plus the rows still in flight (the packer's partial batch and the n-step tails), keeps the
learner from waiting on an explorer that waits on it. A learner_updates lower than the last
(the learner restarted from an older checkpoint) lifts the cap until it is seen rising again.

API:
    pacer = ExperiencePacer(steps_per_update, rows_in_flight)
    pacer.observe(learner_updates)   from each PolicyWeights (any thread)
    pacer.add_steps(n)               after each control step (n envs)
    pacer.must_wait() -> bool        before each control step
    pacer.allowed_steps() -> int | None, pacer.steps
"""

from __future__ import annotations

import math
import threading


class ExperiencePacer:
    def __init__(self, steps_per_update: float, rows_in_flight: int) -> None:
        if steps_per_update < 0 or not math.isfinite(steps_per_update):
            raise ValueError(f"steps_per_update must be >= 0, got {steps_per_update}")
        if rows_in_flight < 0:
            raise ValueError(f"rows_in_flight must be >= 0, got {rows_in_flight}")
        self.steps_per_update = float(steps_per_update)
        self.rows_in_flight = int(rows_in_flight)
        self.steps = 0
        self._lock = threading.Lock()
        self._last: int | None = None  # the newest learner_updates seen
        self._rises = 0  # increases of learner_updates since the start (or a restart)
        self._period = 0  # the last increase: the learner's publication period
        self._base: tuple[int, int] | None = None  # (learner_updates, steps) when the cap began

    def observe(self, learner_updates: int) -> None:
        u = int(learner_updates)
        with self._lock:
            if self._last is not None and u < self._last:  # a restarted learner
                self._rises, self._base = 0, None
            elif self._last is not None and u > self._last:
                self._rises += 1
                self._period = u - self._last
                if self._rises == 2:
                    self._base = (u, self.steps)
            self._last = u

    def add_steps(self, n: int = 1) -> None:
        with self._lock:
            self.steps += int(n)

    def allowed_steps(self) -> int | None:
        """Steps the explorer may have taken by now; None while there is no cap."""
        with self._lock:
            if self.steps_per_update == 0.0 or self._base is None:
                return None
            base_updates, base_steps = self._base
            d = self.steps_per_update
            slack = math.ceil(2 * d * self._period) + self.rows_in_flight
            return base_steps + math.floor(d * (self._last - base_updates)) + slack

    def must_wait(self) -> bool:
        allowed = self.allowed_steps()
        return allowed is not None and self.steps >= allowed
