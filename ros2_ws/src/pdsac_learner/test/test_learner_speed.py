"""Issue 23: precision and compile options, the update refactor, the fast quantile loss."""

import numpy as np
import pytest
import torch
from pdsac_learner import accel, train_local
from pdsac_learner import distributional as dist
from pdsac_learner.benchmarks.reference import LegacyAgent
from pdsac_learner.config import load_config
from pdsac_learner.sac import Agent

OBS, ACT = 6, 3


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def make_agent(critic="categorical", cls=Agent, hidden=(32, 32), log=None, **overrides):
    torch.manual_seed(0)
    cfg = load_config("pdsac", overrides={"critic": critic, "actor_hidden": list(hidden),
                                          "critic_hidden": list(hidden), **overrides})
    return LegacyAgent(cfg, OBS, ACT) if cls is LegacyAgent else Agent(cfg, OBS, ACT, log=log)


def random_batch(size=64, seed=0):
    rng = np.random.default_rng(seed)
    return {
        "obs": rng.standard_normal((size, OBS)).astype(np.float32),
        "actions": rng.uniform(-1, 1, (size, ACT)).astype(np.float32),
        "rewards": (20 * rng.standard_normal(size)).astype(np.float32),
        "next_obs": rng.standard_normal((size, OBS)).astype(np.float32),
        "n_steps": rng.integers(1, 4, size).astype(np.uint8),
        "terminated": (rng.random(size) < 0.2).astype(np.uint8),
        "weights": rng.uniform(0.3, 1.0, size).astype(np.float32),
    }


def run_updates(agent, n=4, update=None):
    """n updates on fixed batches with a fixed torch seed; (metrics list, priorities list)."""
    torch.manual_seed(123)
    out = [(update or agent.update)(random_batch(seed=k)) for k in range(n)]
    return [m for m, _ in out], [p for _, p in out]


def state(agent):
    return [t.detach().clone() for t in (*agent.policy.parameters(), *agent.critic.parameters(),
                                         *agent.critic_target.parameters(), agent.log_alpha)]


# -- options -------------------------------------------------------------------------------------

@pytest.mark.parametrize("overrides, message", [
    ({"precision": "fp16"}, "config key 'precision' must be one of fp32, bf16, auto, got 'fp16'"),
    ({"compile": "yes"}, "config key 'compile' must be bool, got 'yes'"),
])
def test_bad_speed_options_give_one_line_errors(overrides, message):
    with pytest.raises(ValueError) as err:
        load_config("pdsac", overrides=overrides)
    assert str(err.value) == message


def test_train_local_refuses_a_bad_precision_with_one_line(tmp_path, capsys):
    code = train_local.main(["--set", "precision=tf32", "--out", str(tmp_path), "--no-progress"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err
    assert err == ("train_local: error: config key 'precision' must be one of fp32, bf16, auto, "
                   "got 'tf32'")


def test_defaults_are_fp32_eager():
    cfg = load_config()
    assert (cfg.precision, cfg.compile) == ("fp32", False)


@pytest.mark.parametrize("flags, expected", [
    ("fpu sse avx2 fma", "fp32"), ("fpu avx512f avx512_bf16", "bf16"), ("fpu amx_bf16", "bf16"),
])
def test_auto_precision_reads_the_cpu_flags(tmp_path, flags, expected):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text(f"processor\t: 0\nmodel name\t: X\nflags\t\t: {flags}\n\nprocessor\t: 1\n")
    assert accel.resolve_precision("auto", cpuinfo) == expected
    assert accel.resolve_precision("fp32", cpuinfo) == "fp32"
    assert accel.resolve_precision("bf16", cpuinfo) == "bf16"
    assert accel.resolve_precision("auto", tmp_path / "missing") == "fp32"


# -- bf16 ----------------------------------------------------------------------------------------

def test_bf16_update_is_finite_close_to_fp32_and_keeps_fp32_state():
    fp32 = make_agent(hidden=(64, 64), precision="fp32")
    bf16 = make_agent(hidden=(64, 64), precision="bf16")
    assert bf16.precision == "bf16" and fp32.precision == "fp32"
    start = torch.cat([t.flatten() for t in state(fp32)])
    m32, p32 = run_updates(fp32, 3)
    m16, p16 = run_updates(bf16, 3)
    for a, b in zip(m32, m16, strict=True):
        assert all(np.isfinite(v) for v in b.values())
        for key in ("critic_loss", "q_mean", "priority_mean", "entropy"):
            assert b[key] == pytest.approx(a[key], rel=0.03, abs=0.05), key
    assert p16[-1].dtype == np.float32
    np.testing.assert_allclose(p16[-1], p32[-1], rtol=0.1, atol=0.05)
    assert all(t.dtype == torch.float32 for t in state(bf16))
    # Adam moves every weight by about lr per step whatever the gradient's size, so compare
    # the directions of the 3-update parameter changes: the same, up to bf16 rounding.
    step32 = torch.cat([t.flatten() for t in state(fp32)]) - start
    step16 = torch.cat([t.flatten() for t in state(bf16)]) - start
    assert not torch.equal(step16, step32)  # the bf16 products really ran
    assert torch.nn.functional.cosine_similarity(step16, step32, dim=0) > 0.95
    exp_avg = bf16.critic_opt.state[bf16._critic_params[0]]["exp_avg"]
    assert exp_avg.dtype == torch.float32
    # the network outputs and hence losses are float32; the parameter names are unchanged
    assert bf16.critic(torch.zeros(2, OBS), torch.zeros(2, ACT)).dtype == torch.float32
    assert list(bf16.policy.state_dict()) == list(fp32.policy.state_dict())


# -- the fp32 refactor ---------------------------------------------------------------------------

def old_update(agent, batch):
    """Agent.update as it was before issue 23, op for op (with the agent's own optimizers)."""
    t = agent._tensors(batch)
    obs, actions, weights = t["obs"], t["actions"], t["weights"]
    alpha = agent.log_alpha.detach().exp()
    target = agent._target(t["next_obs"], t["rewards"], t["discounts"], alpha)
    per_sample, priorities = agent._critic_losses(agent.critic(obs, actions), target)
    critic_loss = (per_sample * weights).mean()
    agent.critic_opt.zero_grad(set_to_none=True)
    critic_loss.backward()
    agent.critic_opt.step()
    agent.critic.requires_grad_(False)
    new_actions, log_prob = agent.policy.sample(obs)
    q = agent.policy_q(agent.critic(obs, new_actions))
    actor_loss = (alpha * log_prob - q).mean()
    agent.actor_opt.zero_grad(set_to_none=True)
    actor_loss.backward()
    agent.actor_opt.step()
    agent.critic.requires_grad_(True)
    log_prob = log_prob.detach()
    alpha_loss = -(agent.log_alpha * (log_prob + agent.target_entropy)).mean()
    agent.alpha_opt.zero_grad(set_to_none=True)
    alpha_loss.backward()
    agent.alpha_opt.step()
    with torch.no_grad():
        torch._foreach_lerp_(agent._target_params, agent._critic_params, agent.tau)
    agent.updates += 1
    values = torch.stack([critic_loss.detach(), actor_loss.detach(), alpha_loss.detach(), alpha,
                          -log_prob.mean(), q.detach().mean(), priorities.mean()]).tolist()
    return dict(zip(("critic_loss", "actor_loss", "alpha_loss", "alpha", "entropy", "q_mean",
                     "priority_mean"), values, strict=True)), priorities.numpy()


@pytest.mark.parametrize("critic", ["mlp", "categorical"])
def test_fp32_update_is_bit_identical_to_the_old_code_path(critic):
    new, old = make_agent(critic), make_agent(critic)
    new_metrics, new_prio = run_updates(new, 4)
    old_metrics, old_prio = run_updates(old, 4, update=lambda b: old_update(old, b))
    assert new_metrics == old_metrics
    assert all(np.array_equal(a, b) for a, b in zip(new_prio, old_prio, strict=True))
    assert all(torch.equal(a, b) for a, b in zip(state(new), state(old), strict=True))


@pytest.mark.parametrize("critic", ["categorical", "quantile"])
def test_new_update_matches_the_legacy_agent_to_rounding(critic):
    # Legacy: foreach Adam, pairwise quantile loss. Fused Adam and the sort-based loss differ
    # from them by float rounding only.
    new, legacy = make_agent(critic), make_agent(critic, cls=LegacyAgent)
    new_metrics, new_prio = run_updates(new, 5)
    legacy_metrics, legacy_prio = run_updates(legacy, 5)
    for a, b in zip(new_metrics, legacy_metrics, strict=True):
        assert a == pytest.approx(b, rel=1e-4, abs=1e-5)
    np.testing.assert_allclose(new_prio[-1], legacy_prio[-1], rtol=1e-4, atol=1e-5)
    for a, b in zip(state(new), state(legacy), strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-5)


def test_checkpoint_optimizer_flags_become_fused_on_load():
    legacy, agent = make_agent(cls=LegacyAgent), make_agent()
    run_updates(legacy, 1)
    agent.load_state_dict(legacy.state_dict())
    assert all(g["fused"] and not g["foreach"] for g in agent.critic_opt.param_groups)
    run_updates(agent, 1)  # and the fused step accepts the foreach state


# -- quantile loss -------------------------------------------------------------------------------

@pytest.mark.parametrize("members, batch, n, m, kappa", [
    (2, 256, 51, 51, 1.0), (2, 64, 25, 48, 0.5), (1, 8, 5, 7, 2.0), (2, 3, 1, 1, 1.0),
])
def test_fast_quantile_loss_equals_the_pairwise_one(members, batch, n, m, kappa):
    g = torch.Generator().manual_seed(n + m)
    pred = (5 * torch.randn(members, batch, n, generator=g)).requires_grad_()
    target = 5 * torch.randn(batch, m, generator=g)
    target[:, 0] = pred.detach()[0, :, 0]  # a tie: error exactly 0
    if m > 1:
        target[:, 1] = pred.detach()[-1, :, -1] + kappa  # |error| exactly kappa
    taus = dist.quantile_midpoints(n)
    fast = dist.quantile_huber_loss(pred, target, taus, kappa)
    (fast_grad,) = torch.autograd.grad(fast.sum(), pred)
    slow = dist.quantile_huber_loss_pairwise(pred, target, taus, kappa)
    (slow_grad,) = torch.autograd.grad(slow.sum(), pred)
    assert fast.shape == slow.shape == (members, batch) and fast.dtype == torch.float32
    torch.testing.assert_close(fast, slow, rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(fast_grad, slow_grad, rtol=1e-5, atol=1e-6)


def test_pairwise_quantile_loss_hand_computed():
    pred, target = torch.tensor([[[0.0, 1.0]]]), torch.tensor([[0.5, 3.0]])
    loss = dist.quantile_huber_loss_pairwise(pred, target, dist.quantile_midpoints(2), 1.0)
    assert loss.item() == pytest.approx(0.90625, abs=1e-6)  # as test_learner_dist's fast form


# -- compile -------------------------------------------------------------------------------------

def test_compile_fallback_when_torch_compile_raises(monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("no compiler here\nsecond line")

    monkeypatch.setattr(torch, "compile", broken)
    lines = []
    agent = make_agent("mlp", compile=True, log=lines.append)
    eager = make_agent("mlp")
    assert run_updates(agent, 2)[0] == run_updates(eager, 2)[0]
    assert lines == ["compile: torch.compile failed (RuntimeError: no compiler here); the "
                     "learner update runs eagerly"]


MISSING_COMPILER = """
import json, sys, torch
import torch._inductor.config as inductor
from pdsac_learner.config import load_config
from pdsac_learner.sac import Agent
inductor.cpp.cxx = (None, "/nonexistent/c++")  # what a machine without a C++ compiler sees
inductor.fx_graph_cache = False
torch.set_num_threads(1)
cfg = load_config("sac", overrides={"actor_hidden": [8], "critic_hidden": [8], "compile": True})
lines, metrics = [], {}
for compile_ in (True, False):
    torch.manual_seed(0)
    agent = Agent(cfg.replace(compile=compile_), 6, 3, log=lines.append)
    rng = __import__("numpy").random.default_rng(0)
    batch = {"obs": rng.standard_normal((32, 6)).astype("float32"),
             "actions": rng.uniform(-1, 1, (32, 3)).astype("float32"),
             "rewards": rng.standard_normal(32).astype("float32"),
             "next_obs": rng.standard_normal((32, 6)).astype("float32"),
             "n_steps": __import__("numpy").ones(32, "uint8"),
             "terminated": __import__("numpy").zeros(32, "uint8")}
    metrics[compile_] = [agent.update(batch)[0] for _ in range(3)]
json.dump({"lines": lines, "same": metrics[True] == metrics[False]}, sys.stdout)
"""


@pytest.mark.slow  # a torch.compile attempt in a subprocess: ~18 s of CPU
def test_compile_fallback_when_the_c_compiler_is_missing():
    # In a child process: inductor keeps the compiler it found in process-wide caches.
    import json
    import subprocess
    import sys

    child = subprocess.run([sys.executable, "-c", MISSING_COMPILER], capture_output=True,
                           text=True, timeout=170)
    assert child.returncode == 0, child.stderr[-2000:]
    result = json.loads(child.stdout)
    assert result["same"]  # the failed compile fell back to the eager update
    assert len(result["lines"]) == 1 and "\n" not in result["lines"][0]
    line = result["lines"][0]
    assert line.startswith("compile: torch.compile failed (") and "runs eagerly" in line
    assert "nonexistent" in line or "compiler" in line.lower(), line


@pytest.mark.timeout(240)
@pytest.mark.slow  # torch.compile of the update
def test_compiled_update_runs_and_learns():
    torch._dynamo.reset()
    lines = []
    agent = make_agent("categorical", hidden=(16,), compile=True, log=lines.append)
    before = state(agent)
    metrics, priorities = run_updates(agent, 3)
    assert lines == [] and agent.compiler.failed is None
    assert all(np.isfinite(v) for m in metrics for v in m.values())
    assert priorities[-1].shape == (64,) and np.isfinite(priorities[-1]).all()
    assert any(not torch.equal(a, b) for a, b in zip(before, state(agent), strict=True))
    torch._dynamo.reset()


def test_train_local_reports_the_resolved_precision(tmp_path):
    cfg = load_config("pdsac", overrides={
        "env": "Pendulum-v1", "max_updates": 10, "min_replay": 40, "batch_size": 16,
        "actor_hidden": [16], "critic_hidden": [16], "precision": "auto"})
    summary = train_local.train(cfg, tmp_path, progress=False)
    assert summary["updates"] == 10
    assert summary["precision"] == accel.resolve_precision("auto")
    assert summary["compiled"] is False
