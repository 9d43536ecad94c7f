"""A hand-weighted GaussianPolicy that steers to the goal, saved as a learner checkpoint: a
deterministic policy for the deployment tests (a fresh clone has no trained checkpoint, and
training takes minutes).

API:
    steering_agent(task, cfg_overrides=None) -> pdsac_learner.sac.Agent whose policy's mean is
        angular = YAW_GAIN * yaw_error, vertical = CLIMB_GAIN * elevation_error,
        forward = FORWARD * relu(1 - |yaw_error| / TURN_IN_PLACE): it turns in place while the
        goal is more than TURN_IN_PLACE rad off the heading, then flies at it (tanh squashes
        all three into [-1, 1]). It ignores the lidar: in env 1 (an empty room) that reaches
        all four targets; near obstacles it collides.
    save_steering_checkpoint(path, world="env1", sim_config=None) -> Path, via
        pdsac_learner.checkpoint.save_checkpoint, as the learner writes one.

The network is the learner's GaussianPolicy (ReLU MLP, hidden [4, 5]): ReLU layers pass x on as
relu(x) and relu(-x) and the next layer takes their difference (x = relu(x) - relu(-x)), and
|x| = relu(x) + relu(-x).
"""

from __future__ import annotations

from pathlib import Path

YAW_GAIN = 10.0  # tanh(10 e): full turn rate beyond ~0.2 rad of yaw error
CLIMB_GAIN = 10.0
FORWARD = 3.0  # tanh(3) = 0.995 of the speed limit when the goal is dead ahead
TURN_IN_PLACE = 0.5  # rad
HIDDEN = [4, 5]


def steering_agent(task, cfg_overrides: dict | None = None):
    import torch
    from pdsac_learner.config import load_config
    from pdsac_learner.sac import Agent

    overrides = {"actor_hidden": HIDDEN, "critic_hidden": [8], "seed": 0,
                 **(cfg_overrides or {})}
    cfg = load_config("sac", overrides=overrides)
    agent = Agent(cfg, task.obs_dim, task.act_dim)
    n = task.n_ranges
    yaw, elev = n + 1, n + 2  # NavTask.observe: ranges, distance, yaw error, elevation error
    layers = [m for m in agent.policy.net if isinstance(m, torch.nn.Linear)]
    w1, w2, w3 = (torch.zeros_like(m.weight) for m in layers)
    b1, b2, b3 = (torch.zeros_like(m.bias) for m in layers)
    # layer 1: h = relu(+e), relu(-e), relu(+el), relu(-el)
    w1[0, yaw], w1[1, yaw], w1[2, elev], w1[3, elev] = 1.0, -1.0, 1.0, -1.0
    # layer 2: g = relu(e), relu(-e), relu(1 - |e| / TURN_IN_PLACE), relu(el), relu(-el)
    w2[0, 0], w2[0, 1] = 1.0, -1.0
    w2[1, 0], w2[1, 1] = -1.0, 1.0
    w2[2, 0] = w2[2, 1] = -1.0 / TURN_IN_PLACE
    b2[2] = 1.0
    w2[3, 2], w2[3, 3] = 1.0, -1.0
    w2[4, 2], w2[4, 3] = -1.0, 1.0
    # head: mean [linear_x, angular_z, linear_z], then log-std (constant)
    w3[0, 2] = FORWARD
    w3[1, 0], w3[1, 1] = YAW_GAIN, -YAW_GAIN
    w3[2, 3], w3[2, 4] = CLIMB_GAIN, -CLIMB_GAIN
    b3[task.act_dim:] = -2.0
    with torch.no_grad():
        for layer, w, b in zip(layers, (w1, w2, w3), (b1, b2, b3), strict=True):
            layer.weight.copy_(w)
            layer.bias.copy_(b)
    return agent


def save_steering_checkpoint(path: str | Path, world: str = "env1",
                             sim_config: str | Path | None = None) -> Path:
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.task import NavTask
    from hydrone_sim.world import load_world
    from pdsac_learner.checkpoint import save_checkpoint

    sim_cfg, task_cfg = load_sim_params(sim_config, {"world": world})
    task = NavTask(load_world(world), task_cfg, sim_cfg)
    agent = steering_agent(task, {"world": world})
    return save_checkpoint(path, agent, {"method": "hand-weighted steering", "world": world})
