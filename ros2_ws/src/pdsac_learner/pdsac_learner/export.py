"""Export a checkpoint's deterministic policy (tanh of the Gaussian mean) as ONNX, with what a
robot needs to feed it inside the file.

    python -m pdsac_learner.export --checkpoint runs/NAME/checkpoints/ckpt_000016000.pt \
        --out policy.onnx [--sim-config runs/NAME/sim_params.yaml]
    ros2 run pdsac_learner export --ros-args -p checkpoint:=CKPT -p out:=policy.onnx \
        [-p sim_config:=FILE]

The graph: input `obs` float32[batch, obs_dim] -> output `action` float32[batch, act_dim] in
[-1, 1], order [linear_x, angular_z, linear_z] (hydrone_sim.task), made by torch.onnx's
TorchScript exporter (dynamo=False: the dynamo exporter needs onnxscript, and these small
networks gain nothing from it). A recurrent student (imitation --student gru) adds its memory
as an input and an output: `state` float32[1, batch, hidden] in, `state_out` out; zeros at
each episode's (goal's) start, then each call's state_out fed back (pdsac_actor.onnx_policy
does both). The metadata is one JSON document in the model's metadata_props under
METADATA_KEY (onnxruntime: session.get_modelmeta().custom_metadata_map):

    format, version          "hydrone-policy"; 1, or 2 for a recurrent policy (so a reader
                             of version 1, which would feed no state, refuses it)
    memory                   version 2 only: input, output (the state's names), shape
                             [1, hidden] (per batch row: [1, batch, hidden]), initial "zeros"
    obs_dim, act_dim
    observation              n_beams, fov, angle_min, angle_increment (the lidar fan, as
                             hydrone_sim.physics lays it out), range_min, range_max,
                             vertical_rangefinders, include_prev_action, observe_altitude,
                             layout (name, start,
                             size of each block, as NavTask.observe writes them)
    action                   order, low/high (-1, 1), limits (m/s, rad/s, m/s: the scale of
                             NavTask.action_to_cmd)
    control_period           s per control step the policy was trained at
    sim_config, task_config  every SimConfig / TaskConfig field the policy was trained with
    task_source              the file those came from (the run's sim_params.yaml when train.sh
                             wrote one, else config/sim.yaml's defaults)
    training                 method, world, updates (the checkpoint's learner updates),
                             env_steps, policy_version, checkpoint (path, sha256)

The task settings: a checkpoint holds the learner config (world, method) but not the sim
settings; train.sh writes those to <run>/sim_params.yaml only when --sim-param was given, so
the default is that file when it sits in the checkpoint's run folder, else config/sim.yaml.
The observation size they give must equal the policy's input size, or the export refuses.

Library API: build_metadata(checkpoint, sim_config=None) -> (metadata dict, CheckpointPolicy);
export_policy(checkpoint, out, sim_config=None) -> (Path, metadata); lidar_fan(n_beams, fov)
(hydrone_sim.config's, the sim's fan);
ExportError. The reader is pdsac_actor.onnx_policy (onnxruntime, no torch). The file is written atomically (pdsac_learner.atomic).
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import io
import json
import sys
from pathlib import Path

from hydrone_sim.config import lidar_fan

from pdsac_learner.run_dir import default_sim_config

METADATA_KEY = "hydrone_policy"
FORMAT = "hydrone-policy"
VERSION = 1  # feed-forward files
VERSION_RECURRENT = 2  # files with a memory ("memory" in the metadata)
READABLE_VERSIONS = (VERSION, VERSION_RECURRENT)
STATE_INPUT, STATE_OUTPUT = "state", "state_out"
OPSET = 17
ACTION_ORDER = ("linear_x", "angular_z", "linear_z")


class ExportError(Exception):
    """Bad input; the message is the one line the user sees."""


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def observation_layout(task) -> list[dict]:
    """The blocks of NavTask.observe's output, in order."""
    blocks = [("ranges", task.n_beams, "horizontal lidar / range_max, clipped to [0, 1]")]
    if task.n_ranges > task.n_beams:
        blocks.append(("vertical_ranges", 2, "up, down rangefinders / range_max"))
    blocks += [("distance", 1, "m, 3-D distance to the goal"),
               ("yaw_error", 1, "rad, atan2(dy, dx) - yaw, wrapped"),
               ("elevation_error", 1, "rad, atan2(dz, hypot(dx, dy)) - pitch, wrapped")]
    if task.config.observe_altitude:
        blocks.append(("altitude", 1, "(z - z_min) / (z_max - z_min), clipped to [0, 1]"))
    if task.config.include_prev_action:
        blocks.append(("prev_action", 3, "previous action in [-1, 1]"))
    if task.config.scan_history > 1:
        blocks.append(("earlier_scans", (task.config.scan_history - 1) * task.n_ranges,
                       "the ranges (and vertical) of the steps before, newest first; at the "
                       "first step this step's repeated"))
    if task.config.scan_grid:
        k = task.config.scan_grid
        blocks.append(("scan_grid", k * k, f"{k} x {k} points over +-scan_grid_extent m, body "
                       "frame, x-major: clearance to the scan's outline / scan_grid_range, "
                       "clipped to [0, 1] (hydrone_sim.outline)"))
    out, start = [], 0
    for name, size, doc in blocks:
        out.append({"name": name, "start": start, "size": size, "doc": doc})
        start += size
    return out


def build_metadata(checkpoint: str | Path, sim_config: str | Path | None = None):
    """(metadata, CheckpointPolicy) of a checkpoint; ExportError with one line when the
    checkpoint is unusable or the task settings do not fit its policy."""
    from hydrone_sim.config import default_params_path, load_sim_params
    from hydrone_sim.task import NavTask

    from pdsac_learner.evaluate import CheckpointPolicy, EvaluationError

    checkpoint = Path(checkpoint).expanduser()
    try:
        policy = CheckpointPolicy(checkpoint)
    except EvaluationError as err:
        raise ExportError(str(err)) from None
    source = Path(sim_config).expanduser() if sim_config else default_sim_config(checkpoint)
    world = policy.config.get("world") or policy.extra.get("world") or "env1"
    try:
        sim_cfg, task_cfg = load_sim_params(source, {"world": str(world)})
    except ValueError as err:
        raise ExportError(_one_line(err)) from None
    task = NavTask(None, task_cfg, sim_cfg)
    if task.obs_dim != policy.policy.obs_dim or task.act_dim != policy.policy.act_dim:
        raise ExportError(
            f"checkpoint {checkpoint} has a policy for {policy.policy.obs_dim} inputs, but the "
            f"task settings of {source or default_params_path()} give {task.obs_dim}; pass the "
            f"run's settings with --sim-config / -p sim_config:=FILE")
    angle_min, increment = lidar_fan(sim_cfg.n_beams, sim_cfg.fov)
    extra = policy.extra
    meta = {
        "format": FORMAT,
        "version": VERSION_RECURRENT if policy.recurrent else VERSION,
        "obs_dim": task.obs_dim,
        "act_dim": task.act_dim,
        "observation": {
            "n_beams": sim_cfg.n_beams, "fov": sim_cfg.fov, "angle_min": angle_min,
            "angle_increment": increment, "range_min": sim_cfg.range_min,
            "range_max": sim_cfg.range_max,
            "vertical_rangefinders": sim_cfg.vertical_rangefinders,
            "include_prev_action": task_cfg.include_prev_action,
            "observe_altitude": task_cfg.observe_altitude,
            "scan_history": task_cfg.scan_history,
            "scan_grid": task_cfg.scan_grid, "scan_grid_extent": task_cfg.scan_grid_extent,
            "scan_grid_range": task_cfg.scan_grid_range,
            "layout": observation_layout(task),
        },
        "action": {
            "order": list(ACTION_ORDER), "low": -1.0, "high": 1.0,
            "limits": {"linear_x": sim_cfg.max_linear, "angular_z": sim_cfg.max_angular,
                       "linear_z": sim_cfg.max_vertical},
            "units": {"linear_x": "m/s", "angular_z": "rad/s", "linear_z": "m/s"},
        },
        "control_period": sim_cfg.control_period,
        "sim_config": dataclasses.asdict(sim_cfg),
        "task_config": dataclasses.asdict(task_cfg),
        "task_source": str(source) if source else f"defaults ({default_params_path()})",
        "training": {
            "method": policy.config.get("method", extra.get("method", "")),
            "world": str(world),
            "updates": policy.updates,
            "env_steps": int(extra.get("env_steps", 0)),
            "policy_version": int(extra.get("policy_version", 0)),
            "checkpoint": str(checkpoint),
            "checkpoint_sha256": _sha256(checkpoint),
        },
    }
    if policy.recurrent:
        meta["memory"] = {"input": STATE_INPUT, "output": STATE_OUTPUT,
                          "shape": [1, policy.policy.hidden_size], "initial": "zeros"}
    return meta, policy


def deterministic_module(policy):
    """The torch module obs -> tanh(mean(obs)) (GaussianPolicy.deterministic) to export, or for
    a RecurrentPolicy (obs, state) -> (action, state_out), one step."""
    from torch import nn

    from pdsac_learner.policy import RecurrentPolicy

    if isinstance(policy, RecurrentPolicy):  # the test CheckpointPolicy.recurrent makes
        class RecurrentStep(nn.Module):
            def __init__(self) -> None:
                super().__init__()
                self.policy = policy

            def forward(self, obs, state):
                action, state = self.policy(obs.unsqueeze(1), state)
                return action.squeeze(1), state

        return RecurrentStep().eval()

    class DeterministicActor(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.net, self.act_dim = policy.net, policy.act_dim

        def forward(self, obs):
            return (self.net(obs)[..., : self.act_dim]).tanh()

    return DeterministicActor().eval()


def onnx_bytes(policy, meta: dict) -> bytes:
    """The serialized ONNX model of policy's deterministic action, metadata attached."""
    import warnings

    import onnx
    import torch

    actor = deterministic_module(policy)
    args, names, outputs = (torch.zeros(1, policy.obs_dim),), ["obs"], ["action"]
    axes = {"obs": {0: "batch"}, "action": {0: "batch"}}
    memory = meta.get("memory")
    if memory:
        args += (torch.zeros(1, 1, memory["shape"][1]),)
        names.append(STATE_INPUT)
        outputs.append(STATE_OUTPUT)
        axes.update({STATE_INPUT: {1: "batch"}, STATE_OUTPUT: {1: "batch"}})
    buf = io.BytesIO()
    with warnings.catch_warnings():  # the TorchScript exporter's deprecation notice
        warnings.simplefilter("ignore")
        torch.onnx.export(actor, args, buf, dynamo=False, input_names=names,
                          output_names=outputs, opset_version=OPSET, dynamic_axes=axes)
    model = onnx.load_from_string(buf.getvalue())
    model.producer_name = "pdsac_learner.export"
    model.doc_string = ("Hydrone PDSAC deterministic policy: obs float32[batch, obs_dim] -> "
                        "action float32[batch, act_dim] in [-1, 1]"
                        + (f"; memory {STATE_INPUT} -> {STATE_OUTPUT} float32[1, batch, "
                           f"{memory['shape'][1]}], zeros at each episode's start"
                           if memory else "")
                        + f"; metadata_props '{METADATA_KEY}' holds the observation layout "
                        "and task (JSON).")
    entry = model.metadata_props.add()
    entry.key, entry.value = METADATA_KEY, json.dumps(meta, sort_keys=True)
    onnx.checker.check_model(model)
    return model.SerializeToString()


def export_policy(checkpoint: str | Path, out: str | Path, sim_config: str | Path | None = None):
    """Writes the ONNX file atomically; returns (path, metadata)."""
    from pdsac_learner.atomic import write_atomic

    meta, policy = build_metadata(checkpoint, sim_config)
    data = onnx_bytes(policy.policy, meta)
    out = Path(out).expanduser()
    if out.is_dir():
        raise ExportError(f"output {out} is a folder; give a file name such as policy.onnx")
    try:
        write_atomic(out, lambda f: f.write(data))
    except OSError as err:
        raise ExportError(f"cannot write {out}: {err.strerror or _one_line(err)}") from None
    return out, meta


# --- command line ---------------------------------------------------------------------------

PARAMS = {  # name -> description (all strings, default "")
    "checkpoint": "learner checkpoint (.pt) to export",
    "out": "ONNX file to write; empty: the checkpoint's name with .onnx",
    "sim_config": "task settings the policy was trained with (a run's sim_params.yaml); "
                  "empty: <run>/sim_params.yaml when present, else config/sim.yaml",
}


def params_from_ros_args(argv: list[str]) -> dict:
    """-p name:=value / --params-file, read by a node that declares each with a descriptor."""
    from pdsac_learner.cli import ros_params

    return ros_params(argv, "export", dict.fromkeys(PARAMS, ""), PARAMS, ExportError)


def params_from_cli(argv: list[str]) -> dict:
    parser = argparse.ArgumentParser(
        prog="export", description="Export a checkpoint's deterministic policy as ONNX, "
        "with its observation layout and task settings in the file's metadata.")
    parser.add_argument("--checkpoint", default="", help=PARAMS["checkpoint"])
    parser.add_argument("--out", default="", help=PARAMS["out"])
    parser.add_argument("--sim-config", dest="sim_config", default="", help=PARAMS["sim_config"])
    return vars(parser.parse_args(argv))


def run(params: dict) -> int:
    if not params["checkpoint"]:
        raise ExportError("no checkpoint given (--checkpoint PATH or -p checkpoint:=PATH)")
    checkpoint = Path(params["checkpoint"]).expanduser()
    out = Path(params["out"]) if params["out"] else checkpoint.with_suffix(".onnx")
    path, meta = export_policy(checkpoint, out, params["sim_config"] or None)
    obs = meta["observation"]
    print(f"{path}: obs_dim {meta['obs_dim']} ({obs['n_beams']} beams, fov {obs['fov']:.4f} "
          f"rad, vertical {str(obs['vertical_rangefinders']).lower()}, prev action "
          f"{str(obs['include_prev_action']).lower()}, altitude "
          f"{str(obs['observe_altitude']).lower()}, scans {obs['scan_history']}), act_dim "
          f"{meta['act_dim']}, " + (f"memory {meta['memory']['shape'][1]}, "
                                    if "memory" in meta else "") +
          f"{meta['training']['updates']} updates, task from {meta['task_source']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    from pdsac_learner.cli import run_main

    return run_main(sys.argv if argv is None else argv, "export", run, params_from_ros_args,
                    params_from_cli, ExportError)


if __name__ == "__main__":
    sys.exit(main())
