"""A policy for the navigator: an exported ONNX file run by onnxruntime (no torch), or a learner
checkpoint run by torch (its metadata built as pdsac_learner.export would write it).

API:
    load_policy(path, sim_config=None) -> LoadedPolicy(policy, meta, task, kind)
        path ending in .onnx: OnnxPolicy, meta from the file's metadata; anything else: a
        checkpoint (torch), meta from pdsac_learner.export.build_metadata(path, sim_config).
    OnnxPolicy(path): __call__(obs float32[obs_dim]) -> float32[act_dim]; .meta (dict);
        .recurrent: the file has a memory (metadata version 2), carried from call to call;
        reset() at each episode's (goal's) start zeros it (a feed-forward file: no-op).
    task_from_metadata(meta) -> NavTask: the task the policy was trained with.
    PolicyLoadError(ValueError): one-line reason (missing, corrupt, foreign or wrong version).

The ONNX path imports onnxruntime, numpy and hydrone_sim's task code only, so a robot image
needs no torch (pdsac_learner.export is imported for its constants: it loads torch lazily).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

import numpy as np
from pdsac_learner.export import FORMAT, METADATA_KEY, READABLE_VERSIONS


class PolicyLoadError(ValueError):
    """A policy file that cannot be used, with a one-line reason."""


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


def task_from_metadata(meta: dict):
    """The NavTask of the policy's training (SimConfig / TaskConfig checked by hydrone_sim.config).
    The navigator flies mapless: NavTask.observe and outcome read no world, so none is loaded
    (the training world need not exist where the robot flies)."""
    from hydrone_sim.config import make_configs
    from hydrone_sim.task import NavTask

    try:
        sim_cfg, task_cfg = make_configs(meta["sim_config"], meta["task_config"])
    except (KeyError, TypeError, ValueError) as err:
        raise PolicyLoadError(f"policy metadata has unusable task settings ({_one_line(err)})") \
            from None
    task = NavTask(None, task_cfg, sim_cfg)
    if (task.obs_dim, task.act_dim) != (meta.get("obs_dim"), meta.get("act_dim")):
        raise PolicyLoadError(f"policy metadata says obs_dim {meta.get('obs_dim')}, its task "
                              f"settings give {task.obs_dim}")
    return task


class OnnxPolicy:
    """The deterministic policy of an exported ONNX file, one observation at a time."""

    def __init__(self, path: str | Path, threads: int = 1) -> None:
        import onnxruntime as ort

        self.path = Path(path)
        if not self.path.is_file():
            raise PolicyLoadError(f"policy file {self.path} does not exist")
        options = ort.SessionOptions()
        # One thread: a 3 x 256 MLP is done in microseconds; more threads only add wake-ups.
        options.intra_op_num_threads = options.inter_op_num_threads = threads
        try:
            self.session = ort.InferenceSession(str(self.path), options,
                                                providers=["CPUExecutionProvider"])
        except Exception as err:  # onnxruntime raises its own Fail / InvalidGraph types
            raise PolicyLoadError(f"policy file {self.path} is not a usable ONNX model "
                                  f"({_one_line(err)[:160]})") from None
        raw = self.session.get_modelmeta().custom_metadata_map.get(METADATA_KEY)
        try:
            self.meta = json.loads(raw) if raw else None
        except ValueError:
            self.meta = None
        if not isinstance(self.meta, dict) or self.meta.get("format") != FORMAT:
            raise PolicyLoadError(f"{self.path} has no Hydrone policy metadata (not written by "
                                  "pdsac_learner.export)")
        if self.meta.get("version") not in READABLE_VERSIONS:
            readable = " and ".join(str(v) for v in READABLE_VERSIONS)
            raise PolicyLoadError(f"{self.path} has policy metadata version "
                                  f"{self.meta.get('version')}, this code reads {readable}")
        self.input = self.session.get_inputs()[0].name
        self.obs_dim, self.act_dim = int(self.meta["obs_dim"]), int(self.meta["act_dim"])
        self._batch = np.zeros((1, self.obs_dim), dtype=np.float32)
        self.memory = self.meta.get("memory")
        self.recurrent = bool(self.memory)
        self._state = None  # the memory's state float32[1, batch, hidden]; None: zeros
        if self.recurrent:
            names = {i.name for i in self.session.get_inputs()}
            if self.memory.get("input") not in names:
                raise PolicyLoadError(f"{self.path}: its metadata names the state input "
                                      f"{self.memory.get('input')!r}, the graph has "
                                      f"{sorted(names)}")
            self._outputs = ["action", self.memory["output"]]

    def reset(self) -> None:
        """An episode starts: the memory forgets (zeros, as in training)."""
        self._state = None

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float32)
        single = obs.ndim == 1
        if single:
            self._batch[0] = obs
            obs = self._batch
        if not self.recurrent:
            action = self.session.run(None, {self.input: obs})[0]
            return action[0] if single else action
        if self._state is None or self._state.shape[1] != len(obs):
            if self._state is not None:
                raise ValueError(f"{self.path} holds the memory of {self._state.shape[1]} "
                                 f"episode(s), got {len(obs)} observation(s): reset() first")
            self._state = np.zeros((1, len(obs), self.memory["shape"][1]), dtype=np.float32)
        action, self._state = self.session.run(
            self._outputs, {self.input: obs, self.memory["input"]: self._state})
        return action[0] if single else action


class LoadedPolicy(NamedTuple):
    policy: object  # callable obs -> action in [-1, 1]
    meta: dict
    task: object  # hydrone_sim.task.NavTask
    kind: str  # "onnx" | "checkpoint"


def load_policy(path: str | Path, sim_config: str | Path | None = None) -> LoadedPolicy:
    path = Path(path).expanduser()
    if path.suffix.lower() == ".onnx":
        policy = OnnxPolicy(path)
        return LoadedPolicy(policy, policy.meta, task_from_metadata(policy.meta), "onnx")
    from pdsac_learner.export import ExportError, build_metadata  # torch from here on

    try:
        meta, checkpoint = build_metadata(path, sim_config)
    except ExportError as err:
        raise PolicyLoadError(str(err)) from None
    return LoadedPolicy(checkpoint, meta, task_from_metadata(meta), "checkpoint")
