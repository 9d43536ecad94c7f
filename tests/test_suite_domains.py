"""conftest.py's share-out of ROS domain blocks, with and without `make test`'s grouping of the
domain tests on one xdist worker (scripts/test.sh: -n 2 --dist loadgroup)."""

from __future__ import annotations

import sys

import pytest


def _blocks(conftest, calls: int) -> list[int]:
    return [(conftest.allocate_domain_block() - conftest._DOMAIN_FIRST) // conftest.DOMAIN_BLOCK
            for _ in range(calls)]


def test_each_worker_has_its_own_blocks_unless_the_domain_tests_share_one(monkeypatch):
    conftest = sys.modules["conftest"]
    monkeypatch.setitem(conftest._counter, "n", 0)
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw1")
    monkeypatch.setenv("PYTEST_XDIST_WORKER_COUNT", "2")
    monkeypatch.delenv(conftest._GROUPED, raising=False)
    half = conftest._BLOCKS // 2
    # two workers, each its half of the blocks, cycled
    assert _blocks(conftest, 2 * half) == [*range(half, 2 * half)] * 2
    # grouped (make test): the one worker with domain tests cycles through all of them
    monkeypatch.setitem(conftest._counter, "n", 0)
    monkeypatch.setenv(conftest._GROUPED, "1")
    assert _blocks(conftest, conftest._BLOCKS + 1) == [*range(conftest._BLOCKS), 0]


def test_ros_tests_and_only_they_are_in_the_ros_group(request):
    def group(item):
        mark = item.get_closest_marker("xdist_group")
        return None if mark is None else (mark.args[0] if mark.args else mark.kwargs.get("name"))

    items = request.session.items
    ros = [i for i in items if i.get_closest_marker("ros") is not None]
    if not ros:
        pytest.skip("no ros test collected in this run (e.g. make test-fast)")
    assert {group(i) for i in ros} == {"ros"}
    assert group(request.node) is None  # a ROS-free test goes to either worker
