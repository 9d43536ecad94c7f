"""Shared by the ros2lite tests: running `ros2` (python -m ros2lite) and the test nodes."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TOOLS = HERE.parent.parent  # .../tools, which holds the ros2lite package
TEST_NODES = HERE / "ros2lite_test_nodes.py"


def tool_env(env: dict[str, str] | None = None) -> dict[str, str]:
    env = dict(os.environ if env is None else env)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(TOOLS), env.get("PYTHONPATH")) if p)
    return env


def ros2_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "ros2lite", *args]


def ros2(*args: str, env: dict[str, str] | None = None, timeout: float = 30.0):
    """Runs `ros2 ARGS` to completion; CompletedProcess with text stdout and stderr."""
    return subprocess.run(ros2_command(*args), env=tool_env(env), capture_output=True,
                          text=True, timeout=timeout)


def ros2_until(*args: str, env, until, timeout: float = 30.0):
    """Runs `ros2 ARGS` again until until(result) holds (discovery can take seconds on a busy
    machine, as it can for the real ros2cli without its daemon); returns the last result."""
    deadline = time.monotonic() + timeout
    while True:
        result = ros2(*args, env=env, timeout=timeout)
        if until(result) or time.monotonic() > deadline:
            return result
        time.sleep(0.2)


def start_node(procs, role: str, *args: str, env):
    """Starts a test node (see ros2lite_test_nodes.py) and waits for its ready line."""
    proc = procs.start([sys.executable, str(TEST_NODES), role, *args], env=env)
    ready = proc.stdout.readline()
    assert ready.strip() in ("publishing", "subscribed"), f"test node failed: {ready!r}"
    return proc
