"""Receive-rate statistics of `ros2 topic hz` (ROS-free; times in integer nanoseconds).

Same rules as ros2topic's ROSTopicHz: intervals between consecutive arrivals over a sliding
window, a report at most once per second of message time, and the first report skipped so
that it covers a full second.
"""

from __future__ import annotations

import math
from collections import deque

DEFAULT_WINDOW = 10000


class RateWindow:
    def __init__(self, window: int = DEFAULT_WINDOW) -> None:
        self.intervals: deque[int] = deque(maxlen=window)
        self.first_ns = -1
        self.last_ns = 0
        self.last_report_ns = 0

    def add(self, now_ns: int) -> str | None:
        """Records one arrival; returns a notice when the clock was reset (simulated time)."""
        if now_ns == 0:
            if self.intervals:
                self.intervals.clear()
                return "time has reset, resetting counters"
            return None
        if self.first_ns < 0 or self.first_ns > now_ns:
            self.first_ns = self.last_ns = now_ns
            self.intervals.clear()
            return None
        self.intervals.append(now_ns - self.last_ns)
        self.last_ns = now_ns
        return None

    def stats(self) -> tuple[float, float, float, float, int] | None:
        """(rate Hz, min s, max s, std dev s, window) when a report is due, else None."""
        if not self.intervals:
            return None
        if self.last_report_ns == 0:
            self.last_report_ns = self.last_ns
            return None
        if self.last_ns < self.last_report_ns + 1_000_000_000:
            return None
        n = len(self.intervals)
        mean = sum(self.intervals) / n
        std_dev = math.sqrt(sum((x - mean) ** 2 for x in self.intervals) / n)
        self.last_report_ns = self.last_ns
        rate = 1e9 / mean if mean > 0 else 0.0
        return rate, min(self.intervals) * 1e-9, max(self.intervals) * 1e-9, std_dev * 1e-9, n

    def report(self) -> str | None:
        """The text `ros2 topic hz` prints, when a report is due."""
        result = self.stats()
        if result is None:
            return None
        rate, low, high, std_dev, n = result
        return (f"average rate: {rate:.3f}\n\tmin: {low:.3f}s max: {high:.3f}s "
                f"std dev: {std_dev:.5f}s window: {n}")
