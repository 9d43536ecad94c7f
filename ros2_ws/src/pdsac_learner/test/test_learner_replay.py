"""Replay memories: PER frequencies and weights, beta annealing, stale updates, wrap-around."""

import threading

import numpy as np
import pytest
from pdsac_learner.config import load_config
from pdsac_learner.replay import PrioritizedReplay, UniformReplay, make_replay

OBS_DIM, ACT_DIM = 4, 3
# Chi-square critical values at p = 0.001 (scipy.stats.chi2.ppf(0.999, df)).
CHI2_999 = {9: 27.877, 49: 85.351}


def rows(n, start=0, obs_dim=OBS_DIM):
    """n transitions whose obs, next_obs and reward all hold their row number start..start+n-1."""
    ids = np.arange(start, start + n, dtype=np.float32)
    return (np.repeat(ids[:, None], obs_dim, 1), np.zeros((n, ACT_DIM), np.float32), ids,
            np.repeat(ids[:, None], obs_dim, 1) + 0.5, np.ones(n, np.uint8),
            np.zeros(n, np.uint8))


def draw_counts(replay, draws, batch=1000):
    counts = np.zeros(replay.capacity, np.int64)
    for _ in range(draws // batch):
        counts += np.bincount(replay.sample(batch)["slots"], minlength=replay.capacity)
    return counts


def chi_square(counts, probs):
    expected = probs * counts.sum()
    return float(((counts - expected) ** 2 / expected).sum())


@pytest.mark.parametrize("top_level", [12, 1])  # 10 slots: flat root search only / 3 levels
def test_per_sampling_frequencies_follow_priority_to_the_alpha(monkeypatch, top_level):
    monkeypatch.setattr(PrioritizedReplay, "TOP_LEVEL", top_level)
    replay = PrioritizedReplay(10, OBS_DIM, ACT_DIM, alpha=0.6, eps=1e-4, seed=1)
    raw = np.array([0.0, 0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 13.0, 0.05])
    replay.add(*rows(10), priorities=raw)
    probs = (raw + 1e-4) ** 0.6 / ((raw + 1e-4) ** 0.6).sum()
    counts = draw_counts(replay, 100_000)
    assert counts.sum() == 100_000
    assert chi_square(counts, probs) < CHI2_999[9]
    np.testing.assert_allclose(counts / 1e5, probs, atol=0.004)
    # The zero-error row is still sampled thanks to eps: P = 1e-4^0.6 / 16.3 = 0.024 %.
    assert probs[0] == pytest.approx(2.44e-4, rel=0.01)
    assert 5 < counts[0] < 60


def test_importance_weights_match_hand_computed_values():
    # alpha 0.5 and |delta| + eps = 1, 4, 9, 16 give p = 1, 2, 3, 4 and P = 0.1 .. 0.4.
    replay = PrioritizedReplay(4, OBS_DIM, ACT_DIM, alpha=0.5, beta0=0.4, eps=1e-4, seed=0)
    replay.add(*rows(4), priorities=[0.9999, 3.9999, 8.9999, 15.9999])
    np.testing.assert_allclose(replay.priority_of([0, 1, 2, 3]), [1, 2, 3, 4], rtol=1e-9)
    assert replay.total_priority() == pytest.approx(10.0)
    # w_i = (N P_i)^-beta / max_j (N P_j)^-beta = (p_i / p_min)^-beta, max over the buffer.
    expected = {0.4: [1.0, 0.757858, 0.644394, 0.574349], 1.0: [1.0, 0.5, 1 / 3, 0.25]}
    for progress, beta in ((0.0, 0.4), (1.0, 1.0)):
        replay.set_progress(progress)
        for _ in range(20):
            batch = replay.sample(4)
            np.testing.assert_allclose(batch["weights"], np.take(expected[beta], batch["slots"]),
                                       rtol=1e-5)
            assert batch["weights"].dtype == np.float32


def test_weights_are_normalised_by_the_buffer_minimum_not_the_batch():
    replay = PrioritizedReplay(2, OBS_DIM, ACT_DIM, alpha=1.0, beta0=1.0, eps=1e-4, seed=0)
    replay.add(*rows(2), priorities=[0.0, 99.9999])  # p = 1e-4 and 100
    # Batches of one draw row 1 (P = 1 - 1e-6); its weight stays relative to row 0's:
    # (100 / 1e-4)^-1, where normalising by the batch maximum would give 1.
    weights = np.array([replay.sample(1)["weights"][0] for _ in range(50)])
    np.testing.assert_allclose(weights, 1e-6, rtol=1e-4)


def test_beta_anneals_linearly_from_beta0_to_one():
    replay = PrioritizedReplay(8, OBS_DIM, ACT_DIM, beta0=0.4)
    assert replay.beta == pytest.approx(0.4)
    for fraction, beta in ((0.0, 0.4), (0.25, 0.55), (0.5, 0.7), (1.0, 1.0), (3.0, 1.0),
                           (-1.0, 0.4)):
        replay.set_progress(fraction)
        assert replay.beta == pytest.approx(beta)


def test_new_transitions_get_the_largest_priority_seen():
    replay = PrioritizedReplay(16, OBS_DIM, ACT_DIM, alpha=0.6, eps=1e-4, seed=0)
    replay.add(*rows(2))
    np.testing.assert_allclose(replay.priority_of([0, 1]), [1.0, 1.0])  # empty memory: 1
    replay.add(*rows(2, 2), priorities=[4.0, 2.0])
    replay.add(*rows(1, 4))
    assert replay.priority_of([4])[0] == pytest.approx((4.0 + 1e-4) ** 0.6)
    batch = replay.sample(16)
    replay.update_priorities(batch["indexes"], np.full(16, 9.0))
    replay.add(*rows(1, 5))
    assert replay.priority_of([5])[0] == pytest.approx((9.0 + 1e-4) ** 0.6)


def test_updates_to_overwritten_slots_are_ignored():
    replay = PrioritizedReplay(8, OBS_DIM, ACT_DIM, seed=0)
    replay.add(*rows(8))
    batch = replay.sample(64)
    assert set(batch["slots"]) == set(range(8))  # every slot drawn (stratified, equal p)
    replay.add(*rows(3, 8), priorities=[0.0, 0.0, 0.0])  # serials 8..10 overwrite slots 0..2
    new_data = replay.priority_of([0, 1, 2]).copy()
    applied = replay.update_priorities(batch["indexes"], np.full(64, 50.0))
    assert applied == int(np.isin(batch["slots"], [3, 4, 5, 6, 7]).sum())
    np.testing.assert_array_equal(replay.priority_of([0, 1, 2]), new_data)
    np.testing.assert_allclose(replay.priority_of([3, 4, 5, 6, 7]), (50 + 1e-4) ** 0.6)
    # A full wrap-around later, none of the old indexes apply any more.
    replay.add(*rows(8, 11))
    before = replay.priority_of(range(8)).copy()
    assert replay.update_priorities(batch["indexes"], np.full(64, 1e6)) == 0
    np.testing.assert_array_equal(replay.priority_of(range(8)), before)


def test_ring_buffer_wraps_around_and_indexes_are_write_serials():
    replay = UniformReplay(5, OBS_DIM, ACT_DIM, seed=0)
    replay.add(*rows(3))
    replay.add(*rows(4, 3))
    assert len(replay) == 5
    batch = replay.sample(500)
    assert set(batch["rewards"].astype(int)) == {2, 3, 4, 5, 6}
    np.testing.assert_array_equal(batch["indexes"], batch["rewards"].astype(np.int64))
    np.testing.assert_array_equal(batch["slots"], batch["indexes"] % 5)
    np.testing.assert_array_equal(batch["obs"][:, 0], batch["rewards"])
    np.testing.assert_array_equal(batch["next_obs"][:, 0], batch["rewards"] + 0.5)
    replay.add(*rows(12, 100))  # more rows than capacity in one call: the last 5 survive
    assert set(replay.sample(500)["rewards"].astype(int)) == {107, 108, 109, 110, 111}


@pytest.mark.parametrize("top_level", [12, 2])  # 1024 leaves: 0 or 8 tree levels walked
def test_per_wraps_around_with_consistent_trees(monkeypatch, top_level):
    monkeypatch.setattr(PrioritizedReplay, "TOP_LEVEL", top_level)
    replay = PrioritizedReplay(1000, OBS_DIM, ACT_DIM, beta0=0.5, seed=3)
    rng = np.random.default_rng(0)
    replay.add(*rows(900), priorities=rng.exponential(1.0, 900))  # bulk: full rebuild
    added = 900
    for _ in range(30):  # small writes and updates: per-level refresh
        replay.add(*rows(37, added), priorities=rng.exponential(1.0, 37))
        added += 37
        batch = replay.sample(32)
        replay.update_priorities(batch["indexes"], rng.exponential(1.0, 32))
    leaves = replay.priority_of(range(1000))
    assert replay.total_priority() == pytest.approx(leaves.sum(), rel=1e-12)
    batch = replay.sample(2000)
    assert set(batch["rewards"].astype(int)) <= set(range(added - 1000, added))
    expected = (replay.priority_of(batch["slots"]) / leaves.min()) ** -0.5
    np.testing.assert_allclose(batch["weights"], expected, rtol=1e-6)
    # Frequencies over the whole buffer still follow the leaves.
    counts = draw_counts(replay, 100_000)
    bins = np.arange(1000) // 100  # 10 bins of 100 slots
    assert chi_square(np.bincount(bins, counts), np.bincount(bins, leaves) / leaves.sum()) \
        < CHI2_999[9]


def test_uniform_sampling_covers_every_slot_evenly():
    replay = UniformReplay(50, OBS_DIM, ACT_DIM, seed=2)
    replay.add(*rows(50))
    counts = draw_counts(replay, 100_000)
    assert counts.min() > 0
    assert chi_square(counts, np.full(50, 1 / 50)) < CHI2_999[49]
    np.testing.assert_array_equal(replay.sample(8)["weights"], np.ones(8, np.float32))
    assert replay.update_priorities(np.arange(8), np.ones(8)) == 0


def test_samples_have_the_pinned_fields_and_dtypes():
    replay = PrioritizedReplay(32, OBS_DIM, ACT_DIM, seed=0)
    obs, actions, rewards, next_obs, _, _ = rows(32)
    replay.add(obs, actions, rewards, next_obs, np.full(32, 5), np.arange(32) % 2 == 0)
    batch = replay.sample(16)
    dtypes = {"obs": np.float32, "actions": np.float32, "rewards": np.float32,
              "next_obs": np.float32, "n_steps": np.uint8, "terminated": np.uint8,
              "weights": np.float32, "indexes": np.int64}
    for name, dtype in dtypes.items():
        assert batch[name].dtype == dtype, name
    assert batch["obs"].shape == (16, OBS_DIM) and batch["actions"].shape == (16, ACT_DIM)
    assert set(batch["n_steps"]) == {5}
    np.testing.assert_array_equal(batch["terminated"], batch["rewards"].astype(int) % 2 == 0)


def test_memory_stays_under_half_a_gigabyte_per_million_26_dim_transitions():
    replay = PrioritizedReplay(1_000_000, 26, 3)
    # float32 obs + next_obs: 2 * 26 * 4 = 208 bytes per transition.
    assert replay._obs.nbytes + replay._next_obs.nbytes == 208 * 1_000_000
    assert replay.nbytes <= 0.5e9
    assert UniformReplay(1_000_000, 26, 3).nbytes < replay.nbytes


def test_make_replay_reads_the_config_fields():
    cfg = load_config("sac")
    uniform = make_replay(cfg.replace(replay_capacity=1000), 26, 3)
    assert isinstance(uniform, UniformReplay) and not uniform.prioritized
    assert uniform.capacity == 1000
    per = make_replay(cfg.replace(replay_capacity=500, prioritized=True, per_alpha=0.7,
                                  per_beta0=0.5, per_eps=1e-3, seed=4), 26, 3)
    assert isinstance(per, PrioritizedReplay)
    assert (per.capacity, per.alpha, per.beta, per.eps) == (500, 0.7, 0.5, 1e-3)
    assert make_replay(cfg, 26, 3).capacity == 1_000_000  # the paper's, from pdsac.yaml


def test_same_seed_gives_the_same_samples():
    def draws(seed):
        replay = PrioritizedReplay(64, OBS_DIM, ACT_DIM, seed=seed)
        replay.add(*rows(64), priorities=np.arange(64.0))
        return replay.sample(32)["indexes"]

    np.testing.assert_array_equal(draws(7), draws(7))
    assert not np.array_equal(draws(7), draws(8))


def test_bad_input_raises_one_line_errors():
    replay = PrioritizedReplay(8, OBS_DIM, ACT_DIM)
    with pytest.raises(ValueError, match="empty replay"):
        replay.sample(4)
    obs, actions, rewards, next_obs, n_steps, terminated = rows(4)
    with pytest.raises(ValueError, match="rewards has 3 rows, obs has 4"):
        replay.add(obs, actions, rewards[:3], next_obs, n_steps, terminated)
    with pytest.raises(ValueError, match="n_steps"):
        replay.add(obs, actions, rewards, next_obs, np.zeros(4), terminated)
    with pytest.raises(ValueError, match="finite"):
        replay.add(obs, actions, rewards, next_obs, n_steps, terminated,
                   priorities=[1, np.nan, 1, 1])
    assert len(replay) == 0  # rejected calls write nothing
    replay.add(*rows(4))
    batch = replay.sample(4)
    with pytest.raises(ValueError, match="finite"):
        replay.update_priorities(batch["indexes"], [1.0, np.inf, 1.0, 1.0])
    with pytest.raises(ValueError, match="4 indexes but 3 priorities"):
        replay.update_priorities(batch["indexes"], [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="capacity"):
        UniformReplay(0, OBS_DIM, ACT_DIM)


def test_concurrent_ingest_and_sampling_keep_the_trees_consistent():
    replay = PrioritizedReplay(512, OBS_DIM, ACT_DIM, seed=0)
    replay.add(*rows(64))
    errors = []

    def ingest():
        rng = np.random.default_rng(1)
        try:
            for start in range(64, 20_000, 50):
                replay.add(*rows(50, start), priorities=rng.exponential(1.0, 50))
        except Exception as error:  # reported below; a thread's exception is otherwise lost
            errors.append(error)

    thread = threading.Thread(target=ingest)
    thread.start()
    rng = np.random.default_rng(2)
    rounds = 0
    while thread.is_alive() or rounds < 50:
        batch = replay.sample(64)
        assert np.all(batch["weights"] <= 1.0) and np.all(batch["weights"] > 0)
        np.testing.assert_array_equal(batch["obs"][:, 0], batch["rewards"])
        replay.update_priorities(batch["indexes"], rng.exponential(1.0, 64))
        rounds += 1
    thread.join()
    assert not errors
    assert len(replay) == 512
    assert replay.total_priority() == pytest.approx(replay.priority_of(range(512)).sum(),
                                                    rel=1e-12)
