"""The chaos run's bookkeeping without ROS: which faults fire in a tick, and how restarts are
counted from a process's log (the short schedule itself is in test_chaos.py)."""

import random

from pdsac_learner.chaos import due_now, schedule
from pdsac_learner.run_dir import Run, actor_sessions


def test_a_random_kill_never_doubles_a_scheduled_kill_in_the_same_tick():
    victims = ["sim0", "actor0", "sim1", "actor1"]
    for seed in range(200):
        rng = random.Random(seed)
        events = [(0.15, "kill", "actor1"), (0.2, "flood", "rogue")]
        due = due_now(events, 0.3, rng, victims, stopped="sim0")
        assert due[:2] == [("kill", "actor1"), ("flood", "rogue")] and events == []
        assert due[2][0] == "kill" and due[2][1] in {"actor0", "sim1"}
    # Without a random kill due, only the scheduled events reached fire; later ones wait.
    events = [(0.15, "kill", "sim1"), (0.6, "kill", "learner")]
    assert due_now(events, 0.2, None, victims, None) == [("kill", "sim1")]
    assert events == [(0.6, "kill", "learner")]


def test_the_short_schedule_kills_two_victims_and_the_learner_twice():
    events, _, paused = schedule(1, 2, short=True)
    kills = [target for _, action, target in events if action == "kill"]
    assert kills.count("learner") == 2 and len(kills) == 4 and paused not in kills
    assert [p for p, _, _ in events] == sorted(p for p, _, _ in events)


def test_starts_are_counted_also_after_a_cut_off_last_line(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "actor1.log").write_text(
        "=== 2026-12-18T15:43:00Z start: ros2 run pdsac_actor actor\n"
        "[INFO] [1.5] [actor_1]: session 0123456789abcdef started\n"
        "[INFO] [2.5] [actor_1]: sent 4 batch"  # SIGKILLed mid-line
        "=== 2026-12-18T15:43:09Z start: ros2 run pdsac_actor actor\n"
        "[INFO] [9.5] [actor_1]: session fedcba9876543210 started\n"
        "[INFO] [10.5] [actor_1]: sent 3 batches\n")
    assert Run(tmp_path).starts("actor1") == 2
    sessions = actor_sessions((logs / "actor1.log").read_text())
    assert sessions == {"0123456789abcdef": [(1.5, 0)], "fedcba9876543210": [(9.5, 0), (10.5, 3)]}
