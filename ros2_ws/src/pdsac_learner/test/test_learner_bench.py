"""make bench-learner: its JSON report, run with tiny durations."""

import json

import pytest
import torch
from pdsac_learner.benchmarks import learner as bench


@pytest.fixture(autouse=True)
def restore_threads():
    previous = torch.get_num_threads()
    yield
    torch.set_num_threads(previous)


def analytic_update_flops(obs, act, hidden, out, batch, members=2):
    """Matrix-product FLOPs of one SAC update, counted by hand from the layer sizes."""
    def forward(sizes):  # 2 * batch * in * out per layer
        return sum(2 * batch * a * b for a, b in zip(sizes[:-1], sizes[1:], strict=True))

    critic_sizes = [obs + act, *hidden, out]
    actor_sizes = [obs, *hidden, 2 * act]
    critic = members * forward(critic_sizes)
    critic_first = members * 2 * batch * critic_sizes[0] * critic_sizes[1]
    actor, actor_first = forward(actor_sizes), 2 * batch * actor_sizes[0] * actor_sizes[1]
    target = actor + critic  # no-grad policy sample and target critic
    critic_step = critic + critic + (critic - critic_first)  # fwd, weight grads, input grads
    actor_step = actor + critic + critic + actor + (actor - actor_first)  # critic: input grads
    return target + critic_step + actor_step


def test_bench_reports_every_requested_variant_with_flops_and_peak(capsys):
    code = bench.main(["--seconds", "0.05", "--rounds", "1", "--batch", "64",
                       "--critics", "categorical", "quantile",
                       "--variants", "legacy", "fp32-eager", "bf16-eager",
                       "--min-updates", "1", "--replay-stored", "2048"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["threads"] == 1 and report["batch"] == 64
    peak = report["gemm_peak_gflop_per_s"]
    assert peak["fp32"] > 0 and peak["bf16"] > 0
    assert report["auto_precision"] in ("fp32", "bf16")
    assert isinstance(report["native_bf16"], bool)
    hidden = report["hidden"]
    for critic in ("categorical", "quantile"):
        entry = report[critic]
        assert entry["flops_per_update"] == analytic_update_flops(26, 3, hidden, 51, 64)
        assert set(entry["variants"]) == {"legacy", "fp32-eager", "bf16-eager"}
        for name, variant in entry["variants"].items():
            assert variant["updates_per_s"] > 0 and variant["updates_per_wall_s"] > 0
            assert variant["first_update_s"] >= 0.0005  # one update of batch 64 (3 x 256)
            precision = "bf16" if name.startswith("bf16") else "fp32"
            expected = entry["flops_per_update"] * variant["updates_per_s"] / 1e9 / peak[precision]
            assert variant["fraction_of_peak"] == pytest.approx(expected, rel=0.02, abs=2e-3)
        fp32 = entry["variants"]["fp32-eager"]
        assert fp32["speedup_vs_legacy"] == pytest.approx(
            fp32["updates_per_s"] / entry["variants"]["legacy"]["updates_per_s"], rel=0.02)
        assert "speedup_vs_fp32_eager" in entry["variants"]["bf16-eager"]
    assert report["bare_categorical"]["project_slowdown"] > 0
    assert report["per_fraction_of_update"] > 0 and report["replay"]["per"]["rounds_per_s"] > 0


def test_bench_refuses_bad_arguments(capsys):
    assert bench.main(["--seconds", "0"]) == 2
    assert "need --seconds > 0" in capsys.readouterr().err
