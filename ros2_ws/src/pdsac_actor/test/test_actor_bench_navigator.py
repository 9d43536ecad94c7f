"""bench_navigator runs a navigator process and prints its latency and CPU figures as JSON
(figures on a shared machine are not asserted: only that they were measured)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros


def test_bench_navigator_prints_its_json(ros_env, ros_domain):
    proc = subprocess.run(
        [sys.executable, "-m", "pdsac_actor.bench_navigator", "--steps", "60", "--rate", "20",
         "--ros-domain", str(ros_domain)], capture_output=True, text=True, timeout=170,
        env=ros_env)
    assert proc.returncode == 0, proc.stderr[-2000:]
    report = json.loads(proc.stdout)
    assert report["steps"] == 60 and report["policy"] == "3 x 256 (learner init)"
    assert report["missed"] < 60  # the navigator answered scans with commands
    for key in ("latency_ms", "core_step_ms"):
        p50, p99 = report[key]["p50"], report[key]["p99"]
        assert 0 < p50 <= p99 <= report[key]["max"] and math.isfinite(p99)
    assert report["cpu_ms_per_step"] > 0
    assert report["p99_under_goal"] == (report["latency_ms"]["p99"] < report["goal_p99_ms"])


def test_bench_navigator_refuses_bad_arguments(ros_env):
    proc = subprocess.run([sys.executable, "-m", "pdsac_actor.bench_navigator", "--steps", "0"],
                          capture_output=True, text=True, timeout=60, env=ros_env)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "bench_navigator: --steps must be >= 1 and --rate > 0"
