"""The two evaluation back ends, one interface (reset(trial) -> Frame, step(cmd) -> Frame,
close(), scan_geometry): InProcessSim, a hydrone_sim DroneSim in this process, and RosSim, a sim
node in a subprocess on its own domain driven by hydrone_sim.lockstep_client.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from hydrone_sim.frames import Frame

from pdsac_learner.evaluation.trials import EvaluationError, Trial


class InProcessSim:
    """The DroneSim of this process; reset reseeds its noise like the sim node's reset does."""

    def __init__(self, world, sim_config) -> None:
        from hydrone_sim.quiet_import import import_drone_sim

        self.sim = import_drone_sim()(world, sim_config)
        self.period_ns = round(sim_config.control_period * 1e9)
        self.stamp_ns = self.period_ns  # the sim node's clock after its start-up reset
        self.episode, self.steps = 0, 0  # the sim node's counters (its start-up reset is 0)
        self.scan_geometry = {
            "angle_min": float(self.sim.angle_min), "angle_max": float(self.sim.angle_max),
            "angle_increment": float(self.sim.angle_increment),
            "range_min": float(sim_config.range_min), "range_max": float(sim_config.range_max),
            "scan_time": float(sim_config.control_period),
        }

    def _frame(self) -> Frame:
        self.stamp_ns += self.period_ns  # the sim node's clock: one period per reset and step
        position, quaternion = self.sim.pose
        linear, angular = self.sim.velocity
        return Frame(self.sim.ranges(), position, quaternion, linear, angular,
                     bool(self.sim.in_contact()), self.steps, self.episode, self.stamp_ns)

    def reset(self, trial: Trial) -> Frame:
        # The sim node's (and HydroneNavEnv's) reset(seed): a generator seeded with the seed
        # draws the seed of the sim's noise generator.
        self.sim.reseed_from(np.random.default_rng(trial.seed))
        self.sim.reset(trial.start_pose())
        self.episode, self.steps = self.episode + 1, 0
        return self._frame()

    def step(self, cmd: np.ndarray) -> Frame:
        self.sim.step(cmd)
        self.steps += 1
        return self._frame()

    def close(self) -> None:
        self.sim.close()


def _ros_value(value) -> str:
    """A Python value as `-p key:=value` text (YAML: true/false, floats keep their point)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def start_sim_process(args: list[str], env: dict, log) -> subprocess.Popen:
    from hydrone_sim.ros_util import start_group

    return start_group(args, env, log)


class RosSim:
    """A hydrone_sim sim node in a subprocess on its own domain, driven in lockstep by the one
    client (hydrone_sim.lockstep_client.LockstepClient).

    start_process(args, env, log) -> Popen starts the node (default: its own session, output to
    log); tests pass their process-group fixture so nothing outlives them."""

    def __init__(self, world_arg: str, domain: int | None = None, timeout: float = 10.0,
                 log_path: str | Path | None = None, sim_params: dict | None = None,
                 start_process=start_sim_process, vertical: bool = False) -> None:
        from hydrone_sim.lockstep_client import LockstepClient, SimConnection
        from hydrone_sim.ros_util import free_domain

        try:
            self.domain = free_domain() if domain is None or domain < 0 else int(domain)
        except RuntimeError as err:
            raise EvaluationError(f"{err} (pass ros_domain / --ros-domain)") from None
        env = dict(os.environ, ROS_DOMAIN_ID=str(self.domain), PYTHONUNBUFFERED="1")
        env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        self._log = open(log_path, "w+") if log_path else tempfile.TemporaryFile("w+")
        args = [sys.executable, "-m", "hydrone_sim.sim_node", "--ros-args",
                "-p", f"world:={world_arg}", "-p", "stepping:=lockstep"]
        for key, value in (sim_params or {}).items():
            args += ["-p", f"{key}:={_ros_value(value)}"]
        self.proc = start_process(args, env, self._log)
        self.conn = SimConnection(self.domain, "pdsac_evaluate")
        self.client = LockstepClient(self.conn.node, self.conn.executor, vertical,
                                     step_timeout=timeout, reset_timeout=timeout)
        self.scan_geometry: dict[str, float] = {}
        try:
            self._wait(self.client.connected, 30.0, "the sim node to start")
        except BaseException:
            self.close()
            raise

    def _wait(self, ready, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not ready():
            if self.proc.poll() is not None:
                raise EvaluationError(f"the sim node exited (rc {self.proc.returncode}) "
                                      f"while waiting for {what}: {self._log_tail()}")
            if time.monotonic() > deadline:
                raise EvaluationError(f"timed out after {timeout:.0f} s waiting for {what} "
                                      f"(domain {self.domain})")
            self.client.spin_until(lambda: False, 0.05)

    def _log_tail(self) -> str:
        try:
            self._log.flush()
            self._log.seek(0)
            lines = [ln.strip() for ln in self._log.read().splitlines() if ln.strip()]
        except (OSError, io.UnsupportedOperation):
            return "(no log)"
        return lines[-1] if lines else "(no output)"

    def _frame(self, messages: tuple) -> Frame:
        from hydrone_sim.lockstep_client import frame_from_messages

        scan = messages[0]
        if not self.scan_geometry:
            self.scan_geometry = {
                "angle_min": scan.angle_min, "angle_max": scan.angle_max,
                "angle_increment": scan.angle_increment, "range_min": scan.range_min,
                "range_max": scan.range_max, "scan_time": scan.scan_time}
        return frame_from_messages(messages)

    def _call(self, what: str, call):
        from hydrone_sim.lockstep_client import SimUnavailable

        try:
            return call()
        except SimUnavailable as err:
            if self.proc.poll() is not None:
                raise EvaluationError(f"the sim node exited (rc {self.proc.returncode}): "
                                      f"{self._log_tail()}") from None
            raise EvaluationError(f"{what}: {err} (domain {self.domain})") from None

    def reset(self, trial: Trial) -> Frame:
        from hydrone_msgs.srv import ResetSim

        request = ResetSim.Request(use_goal=True, use_seed=True, seed=int(trial.seed))
        request.goal.x, request.goal.y, request.goal.z = trial.target
        start = trial.start_pose()
        if start is not None:
            request.use_start = True
            p, o = request.start.position, request.start.orientation
            p.x, p.y, p.z = start[0].tolist()
            o.x, o.y, o.z, o.w = start[1].tolist()
        response, messages = self._call("the sim's reply to reset",
                                        lambda: self.client.reset_messages(request))
        if messages is None:
            raise EvaluationError(f"the sim refused the reset of trial {trial.index}: "
                                  f"{response.message}")
        return self._frame(messages)

    def step(self, cmd: np.ndarray) -> Frame:
        return self._frame(self._call("a step of the sim",
                                      lambda: self.client.step_messages(cmd)))

    def close(self) -> None:
        from hydrone_sim.ros_util import stop_group

        try:
            self.conn.close()
        finally:
            stop_group(self.proc, timeout=5.0)
            self._log.close()
