"""The annealed last fit of a DAgger student (pdsac_learner.imitation_anneal, imitation_fit's
anneal): its rate falls to 0, its files, its determinism, its errors."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner import imitation, imitation_anneal, imitation_fit

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def test_the_annealed_rate_falls_to_zero_the_plain_one_stays():
    import torch

    policy = torch.nn.Linear(1, 1)
    for anneal, last in ((True, 0.0), (False, imitation_fit.LR)):
        opt, schedule = imitation_fit._optimiser(policy, 40, anneal)
        rates = []
        for _ in range(40):
            opt.step()
            schedule.step()
            rates.append(opt.param_groups[0]["lr"])
        assert rates[-1] == pytest.approx(last, abs=1e-12)
        assert rates[19] == pytest.approx(imitation_fit.LR / 2 if anneal else imitation_fit.LR)


def test_both_fits_anneal_over_exactly_their_passes(monkeypatch):
    """The schedule spans every batch of every pass: the rate is 0 after the last (a schedule
    too long would end above 0, one too short would climb its cosine again)."""
    import torch
    from pdsac_learner.policy import GaussianPolicy, RecurrentPolicy

    made = []
    real = imitation_fit._optimiser
    monkeypatch.setattr(imitation_fit, "_optimiser",
                        lambda *args: made.append(real(*args)) or made[-1])
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, (1500, 8)).astype(np.float32)  # 3 batches of 512 per pass
    y = rng.uniform(-1, 1, (1500, 3)).astype(np.float32)
    lengths = np.array([100] * 15, dtype=np.int64)  # 2 groups of SEQUENCES flights
    torch.manual_seed(0)
    for anneal, last in ((True, 0.0), (False, imitation_fit.LR)):
        imitation_fit.fit(GaussianPolicy(8, 3, [16]), x, y, 4, torch.Generator().manual_seed(0),
                          anneal=anneal)
        imitation_fit.fit_sequences(RecurrentPolicy(8, 3, hidden=8, encoder=16), x, y, lengths,
                                    3, torch.Generator().manual_seed(0), anneal=anneal)
        for opt, _ in made[-2:]:
            assert opt.param_groups[0]["lr"] == pytest.approx(last, abs=1e-12)
        assert [s.last_epoch for _, s in made[-2:]] == [4 * 3, 3 * 2]


def test_sequence_loss_is_the_mean_error_of_each_flight_from_its_start():
    import torch
    from pdsac_learner.policy import RecurrentPolicy

    rng = np.random.default_rng(1)
    lengths = np.array([5, 9, 3], dtype=np.int64)
    x = rng.normal(size=(lengths.sum(), 6)).astype(np.float32)
    y = rng.uniform(-1, 1, (lengths.sum(), 3)).astype(np.float32)
    torch.manual_seed(0)
    policy = RecurrentPolicy(6, 3, hidden=8, encoder=16)
    errors, first = [], 0
    with torch.no_grad():
        for n in lengths:
            a = policy(torch.as_tensor(x[None, first:first + n]))[0][0].numpy()
            errors.append(((a - y[first:first + n]) ** 2).sum(-1))
            first += n
    expected = float(np.concatenate(errors).mean())
    assert imitation_fit.sequence_loss(policy, x, y, lengths) == pytest.approx(expected, rel=1e-5)


@pytest.fixture(scope="module")
def gru_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("anneal") / "seed0"
    imitation.train(out, seed=0, n_rooms=1, episodes=2, iterations=2, epochs=1, mirror=True,
                    student="gru", sim_params={"scan_grid": 5}, echo=lambda text: None)
    return out


def test_anneal_writes_a_checkpoint_the_suite_flies_and_its_losses(gru_run):
    import torch
    from pdsac_learner.checkpoint import load_checkpoint
    from pdsac_learner.evaluation.loop import training_settings
    from pdsac_learner.evaluation.policies import CheckpointPolicy

    source = gru_run / "checkpoints" / "ckpt_1.pt"
    kept = load_checkpoint(source)["agent"]["policy"]
    row = imitation_anneal.anneal(gru_run, epochs=3, echo=lambda text: None)
    with (gru_run / "annealed.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["iteration"] for r in rows] == ["1"] and int(rows[0]["epochs"]) == 3
    with np.load(gru_run / "frames.npz") as data:
        assert int(rows[0]["frames"]) == 2 * len(data["observations"])  # and their mirrors
    assert float(rows[0]["loss_after"]) < float(rows[0]["loss_before"])
    assert row["loss_after"] == float(rows[0]["loss_after"])
    path = gru_run / "checkpoints" / "annealed_1.pt"
    payload = load_checkpoint(path)
    assert payload["extra"]["method"] == "dagger" and payload["extra"]["annealed"] == 3
    assert not all(torch.equal(kept[k], payload["agent"]["policy"][k]) for k in kept)
    assert all(torch.equal(kept[k], load_checkpoint(source)["agent"]["policy"][k])
               for k in kept)  # the run's own checkpoint untouched
    assert training_settings(path, echo=lambda text: None)["scan_grid"] == 5
    obs_dim = payload["agent"]["policy"]["encoder.0.weight"].shape[1]
    policy = CheckpointPolicy(path, obs_dim, 3)
    assert policy.recurrent and np.all(np.abs(policy(np.zeros(obs_dim, np.float32))) < 1)
    # a rerun fits again from ckpt_1: the same student
    imitation_anneal.anneal(gru_run, epochs=3, echo=lambda text: None)
    again = load_checkpoint(path)["agent"]["policy"]
    assert all(torch.equal(again[k], payload["agent"]["policy"][k]) for k in again)


def test_anneal_bad_input_is_one_line(tmp_path, gru_run):
    cases = [[str(tmp_path / "none")], [str(gru_run), "--epochs", "0"]]
    (tmp_path / "empty" / "checkpoints").mkdir(parents=True)
    (tmp_path / "empty" / "config.json").write_text("{}")
    cases.append([str(tmp_path / "empty")])
    for extra in cases:
        proc = subprocess.run([sys.executable, "-m", "pdsac_learner.imitation_anneal", "--out",
                               *extra], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr.startswith("imitation_anneal: ") and proc.stderr.count("\n") == 1


def test_anneal_fits_a_reactive_student_of_a_run_without_flight_lengths(tmp_path):
    """The mlp student's anneal, frame by frame; frames.npz of a run from before the flights'
    lengths were kept reads as one block (its batch count only)."""
    out = tmp_path / "mlp"
    imitation.train(out, seed=1, n_rooms=1, episodes=2, iterations=1, epochs=1,
                    echo=lambda text: None)
    with np.load(out / "frames.npz") as data:
        observations, labels = data["observations"], data["labels"]
    np.savez(out / "frames.npz", observations=observations, labels=labels)
    row = imitation_anneal.anneal(out, epochs=4, echo=lambda text: None)
    assert row["iteration"] == 0 and row["frames"] == len(observations)  # no mirror images
    assert row["loss_after"] < row["loss_before"]
    assert (out / "checkpoints" / "annealed_0.pt").is_file()
