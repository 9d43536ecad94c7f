"""Shared pytest fixtures for every package's test/ and for tests/.

ROS tests get a ROS_DOMAIN_ID of their own (never shared by two tests of one run, nor by two
pytest-xdist workers) and discovery limited to this host, so tests never cross-talk. Processes
started through `procs` are killed with their whole process group when the test ends, passed
or failed, so no orphan outlives a test.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Iterator

import pytest

# Domains 120..215 by default: above the usual 0..101 that people use by hand. Each test takes a block of
# DOMAIN_BLOCK consecutive ids (a graph test needs a learner domain plus one per actor).
# HYDRONE_TEST_DOMAIN_BASE moves the range, so two checkouts can run their suites side by side.
_DOMAIN_FIRST = int(os.environ.get("HYDRONE_TEST_DOMAIN_BASE", "120"))
DOMAIN_BLOCK = 6
# 96 ids (16 blocks) from the first, fewer where a high base would pass 232: up to 215 by default, below evaluate's free-domain
# candidates (216..232). Blocks are shared out among the xdist workers, and a worker reuses a
# block only after all of its others, so a node a test left behind in DDS (a participant that
# is still going) is not seen by the next tests.
_MAX_DOMAIN = 232  # the highest id Linux's DDS ports allow (ROS 2's domain ID docs)
_BLOCKS = min(16, (_MAX_DOMAIN + 1 - _DOMAIN_FIRST) // DOMAIN_BLOCK)
if _BLOCKS < 1:
    raise pytest.UsageError(f"HYDRONE_TEST_DOMAIN_BASE={_DOMAIN_FIRST} leaves no block of "
                            f"{DOMAIN_BLOCK} domain ids up to {_MAX_DOMAIN}")
_counter = {"n": 0}


def _worker_index() -> int:
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    return int(worker[2:]) if worker.startswith("gw") else 0


_GROUPED = "HYDRONE_TEST_DOMAINS_ON_ONE_WORKER"  # set for the workers by pytest_configure


def allocate_domain_block() -> int:
    """First id of a block of DOMAIN_BLOCK domain ids not used by any other live test."""
    if os.environ.get(_GROUPED) == "1":  # one worker runs every test that takes a domain
        workers, index = 1, 0
    else:
        workers = max(1, int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))
        index = _worker_index()
    per_worker = max(1, _BLOCKS // workers)
    block = index * per_worker + _counter["n"] % per_worker
    _counter["n"] += 1
    return _DOMAIN_FIRST + block * DOMAIN_BLOCK


def pytest_configure(config) -> None:
    """Under --dist loadgroup the workers (started after this) learn that all the domain
    tests share one worker, which then cycles through every block, as a run without xdist
    does: a block comes back only after 15 others, time enough for a finished test's DDS
    participants (an in-process rclpy context's go when it is collected) to be gone."""
    if getattr(config.option, "dist", "no") == "loadgroup" and not hasattr(config, "workerinput"):
        os.environ[_GROUPED] = "1"


def pytest_collection_modifyitems(config, items) -> None:
    """Under pytest-xdist's --dist loadgroup (make test), every `ros` test (and any test that
    takes a ROS domain) runs on one worker, one after another as without xdist: their node
    graphs and timing checks never meet each other, while the ROS-free tests share both."""
    domain_fixtures = {"ros_domain", "ros_env", "ros_domain_env"}
    for item in items:
        if (item.get_closest_marker("ros") is not None
                or domain_fixtures & set(getattr(item, "fixturenames", ()))):
            item.add_marker(pytest.mark.xdist_group("ros"))


@pytest.fixture
def ros_domain() -> int:
    """A ROS_DOMAIN_ID for this test alone (the first of a block of DOMAIN_BLOCK ids)."""
    return allocate_domain_block()


@pytest.fixture
def ros_env(ros_domain: int) -> dict[str, str]:
    """os.environ for child processes of this test: own domain, localhost-only discovery."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(ros_domain)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PYTHONUNBUFFERED"] = "1"
    return env


@pytest.fixture
def ros_domain_env(ros_domain: int, monkeypatch: pytest.MonkeyPatch) -> int:
    """Sets this process's own ROS_DOMAIN_ID (for rclpy used inside the test) to the test's."""
    monkeypatch.setenv("ROS_DOMAIN_ID", str(ros_domain))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return ros_domain


def _default_signals() -> None:
    """In the child before exec: SIGINT / SIGTERM at their defaults and unblocked. An in-process
    rclpy of an earlier test can leave them ignored or blocked in pytest, and a child inherits
    that (bash cannot even trap a signal ignored at its start), so Ctrl-C drills would hang."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})


class ProcessGroup:
    """Starts child processes in their own sessions and kills each whole group at the end
    (hydrone_sim.ros_util's start_group / stop_group, the project's one process-group helper)."""

    def __init__(self) -> None:
        self.procs: list[subprocess.Popen] = []

    def start(self, args: list[str], **kwargs) -> subprocess.Popen:
        from hydrone_sim.ros_util import start_group

        kwargs.setdefault("stdout", subprocess.PIPE)
        kwargs.setdefault("stderr", subprocess.STDOUT)
        kwargs.setdefault("text", True)
        kwargs.setdefault("stdin", None)
        proc = start_group(args, kwargs.pop("env", None), preexec_fn=_default_signals, **kwargs)
        self.procs.append(proc)
        return proc

    @staticmethod
    def signal_group(proc: subprocess.Popen, sig: int) -> None:
        from hydrone_sim.ros_util import signal_group

        signal_group(proc, sig)

    def stop(self, proc: subprocess.Popen, sig: int = signal.SIGINT, timeout: float = 10.0) -> int:
        """Sends sig to the process group, waits, then SIGKILLs what is left; returns the rc."""
        from hydrone_sim.ros_util import stop_group

        return stop_group(proc, sig, timeout)

    def stop_all(self) -> None:
        for proc in reversed(self.procs):
            self.stop(proc, timeout=5.0)


@pytest.fixture
def one_torch_thread() -> Iterator[None]:
    """One torch thread for the test, as `python -m pdsac_learner.imitation` and train_local run on
    this 2-core machine: two threads per fit on shared, busy cores crawl (make bench-learner). A
    module that fits or updates networks takes it with
    `pytestmark = pytest.mark.usefixtures("one_torch_thread")`."""
    import torch

    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(previous)


@pytest.fixture
def procs() -> Iterator[ProcessGroup]:
    group = ProcessGroup()
    try:
        yield group
    finally:
        group.stop_all()


def wait_for(predicate, timeout: float, what: str = "condition", interval: float = 0.05):
    """Polls predicate() until it returns a truthy value; fails the test after timeout s."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    pytest.fail(f"timed out after {timeout:.0f} s waiting for {what}")


@pytest.fixture(name="wait_for")
def wait_for_fixture():
    """The wait_for helper as a fixture: wait_for(predicate, timeout, what=...)."""
    return wait_for
