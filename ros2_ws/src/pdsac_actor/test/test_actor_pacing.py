"""Pacing explorers to the learner (pdsac_actor.pacing), alone and in a closed loop with the
learner's rate limiter (pdsac_learner.sac.ReplayRatio at updates_per_transition)."""

import pytest
from pdsac_actor.pacing import ExperiencePacer
from pdsac_learner.config import load_config
from pdsac_learner.sac import ReplayRatio, updates_per_transition


def test_no_cap_until_the_learner_is_seen_rising_twice():
    pacer = ExperiencePacer(steps_per_update=1.0, rows_in_flight=60)
    pacer.add_steps(3000)
    assert pacer.allowed_steps() is None and not pacer.must_wait()
    pacer.observe(100)  # the first weights: no period known yet
    assert pacer.allowed_steps() is None
    pacer.observe(100)  # the same again (a republication): no rise
    assert pacer.allowed_steps() is None
    pacer.observe(200)  # first rise: period 100, still no cap
    assert pacer.allowed_steps() is None
    pacer.add_steps(500)
    pacer.observe(300)  # second rise: the cap starts here, at 3,500 steps
    # base 3500 + 1.0 x (300 - 300) + slack (2 x 1.0 x 100 + 60)
    assert pacer.allowed_steps() == 3500 + 260
    assert not pacer.must_wait()
    pacer.add_steps(260)
    assert pacer.must_wait()
    pacer.observe(400)  # the learner did 100 more updates: 100 more steps
    assert pacer.allowed_steps() == 3500 + 100 + 260 and not pacer.must_wait()


def test_fractional_rate_and_period_from_the_last_rise():
    pacer = ExperiencePacer(steps_per_update=0.5, rows_in_flight=10)
    for u in (1000, 2000, 2400):  # the period is the last rise: 400
        pacer.observe(u)
    assert pacer.allowed_steps() == 0 + 0 + (2 * 0.5 * 400 + 10)
    pacer.observe(2401)  # period 1 now; 0.5 x 1 = 0.5 step rounds down
    assert pacer.allowed_steps() == 0 + 0 + 1 + 10


def test_a_restarted_learner_lifts_the_cap_until_it_rises_twice_again():
    pacer = ExperiencePacer(steps_per_update=2.0, rows_in_flight=0)
    for u in (100, 200, 300):
        pacer.observe(u)
    pacer.add_steps(1000)
    assert pacer.must_wait()  # 1000 >= 0 + 2 x 0 + 2 x 2 x 100
    pacer.observe(150)  # resumed from an older checkpoint
    assert pacer.allowed_steps() is None and not pacer.must_wait()
    pacer.observe(250)
    assert not pacer.must_wait()
    pacer.observe(350)
    assert pacer.allowed_steps() == 1000 + 400


def test_zero_rate_never_waits_and_bad_arguments_raise():
    pacer = ExperiencePacer(0.0, 100)
    for u in (100, 200, 300, 400):
        pacer.observe(u)
    pacer.add_steps(10**9)
    assert pacer.allowed_steps() is None and not pacer.must_wait()
    with pytest.raises(ValueError, match="steps_per_update must be >= 0"):
        ExperiencePacer(-1.0, 0)
    with pytest.raises(ValueError, match="steps_per_update must be >= 0"):
        ExperiencePacer(float("inf"), 0)
    with pytest.raises(ValueError, match="rows_in_flight must be >= 0"):
        ExperiencePacer(1.0, -1)


def test_learner_ratio_follows_the_pacing():
    cfg = load_config("pdsac", overrides={"replay_ratio": 0.25, "explorer_steps_per_update": 0})
    assert updates_per_transition(cfg, 4) == 0.25
    assert updates_per_transition(cfg.replace(replay_ratio=0.5), 1) == 0.5  # pacing off
    cfg = cfg.replace(explorer_steps_per_update=1.0)
    assert updates_per_transition(cfg, 1) == 1.0
    assert updates_per_transition(cfg, 4) == 0.25
    cfg = cfg.replace(explorer_steps_per_update=2.0)
    assert updates_per_transition(cfg, 4) == 0.125
    with pytest.raises(ValueError, match="needs >= 1 explorer"):
        updates_per_transition(cfg, 0)


def run_graph(speeds, d, learner_speed, updates, start_updates=0, min_replay=2000,
              weights_every=100, batch=50, n_step=10):
    """A tick model of the graph: explorers step at speeds[i] per tick unless paced, send rows in
    batches (n-step tails held back), the learner runs at most learner_speed updates per tick as
    its ReplayRatio allows and publishes learner_updates every weights_every updates (and at once
    when it starts from start_updates > 0, like a resumed learner). Returns (updates done,
    transitions inserted, ticks); fails on a stall."""
    cfg = load_config("pdsac", overrides={"replay_ratio": 1.0, "explorer_steps_per_update": d})
    ratio = ReplayRatio(updates_per_transition(cfg, len(speeds)), min_replay)
    pacers = [ExperiencePacer(d, batch + n_step) for _ in speeds]
    pending = [0] * len(speeds)
    done, inserted, ticks, last_progress = start_updates, 0, 0, 0
    if start_updates:
        for pacer in pacers:
            pacer.observe(start_updates)
    while done < start_updates + updates:
        ticks += 1
        for i, pacer in enumerate(pacers):
            for _ in range(speeds[i]):
                if pacer.must_wait():
                    break
                pacer.add_steps(1)
                pending[i] += 1
                if pending[i] >= batch + n_step:  # a full batch leaves, the tail stays
                    pending[i] -= batch
                    inserted += batch
        owed = min(ratio.owed(done - start_updates, inserted), learner_speed)
        for _ in range(owed):
            done += 1
            if done % weights_every == 0:
                for pacer in pacers:
                    pacer.observe(done)
        if owed:
            last_progress = ticks
        assert ticks - last_progress < 1000, f"stalled at {done} updates, {inserted} inserted"
    return done - start_updates, inserted, ticks


@pytest.mark.parametrize("speeds", [[40], [10, 10, 10, 10], [30, 5, 12, 20]])
def test_paced_graph_converges_to_k_times_d_per_update(speeds):
    d = 1.0
    updates, inserted, _ = run_graph(speeds, d, learner_speed=8, updates=30000)
    # K explorers, D each: K transitions per update, plus the unpaced warm-up (min_replay and the
    # first two publication periods) and at most the slack per explorer.
    per_update = (inserted - 2000) / updates
    assert len(speeds) * d <= per_update <= len(speeds) * d * 1.08


def test_paced_graph_with_a_slow_learner_and_weights_every_1000():
    # The unpaced start (two periods of 1,000 updates at 50 / 3 steps per update) adds ~30k
    # transitions; from then on the explorer gives 2 per update (the difference of two runs).
    short = run_graph([50], 2.0, learner_speed=3, updates=20000, weights_every=1000)
    long = run_graph([50], 2.0, learner_speed=3, updates=40000, weights_every=1000)
    assert 2.0 * 0.98 <= (long[1] - short[1]) / (long[0] - short[0]) <= 2.0 * 1.02


def test_paced_graph_does_not_stall_on_a_resumed_learner():
    # The resumed learner publishes at once and waits for min_replay new transitions.
    updates, inserted, _ = run_graph([40], 1.0, learner_speed=8, updates=10000,
                                     start_updates=50000, min_replay=5000)
    assert updates == 10000 and 1.0 <= (inserted - 5000) / updates <= 1.1


def test_unpaced_explorers_give_what_their_speed_gives():
    # Without pacing the data per update follows the sims' speed: the imbalance the pacing fixes.
    updates, inserted, _ = run_graph([40], 0.0, learner_speed=8, updates=10000)
    assert (inserted - 2000) / updates > 4.5
