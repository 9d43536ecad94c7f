"""What a sim reports after a reset or a step, in the one form every consumer reads (ROS-free).

    Frame: one env (env 0 of a sim node through hydrone_sim.lockstep_client.LockstepClient, or
        a DroneSim in process through pdsac_learner.evaluation.backends.InProcessSim).
    BatchState: all N envs of a VectorSim, in process (VectorSim.step / state) or through a
        sim node's batch topics (hydrone_sim.lockstep_client.BatchLockstepClient).

Values are exactly the core's: ranges float32 as DroneSim.ranges() makes them (the horizontal
beams, then up and down with vertical rangefinders), poses float64, so a NavTask computes the
same observation from either source bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


@dataclass
class Frame:
    """One env after a reset or a step (what scan + odom + status carry)."""

    ranges: np.ndarray  # float32[n_ranges], m, +inf = no return
    position: np.ndarray  # float64[3], m, odom frame
    quaternion: np.ndarray  # float64[4] xyzw
    linear_velocity: np.ndarray  # float64[3], m/s, body frame
    angular_velocity: np.ndarray  # float64[3], rad/s, body frame
    in_contact: bool
    step: int  # control steps since the episode's reset (0 at the reset)
    episode: int  # the env's reset counter
    stamp_ns: int  # simulated time, ns (the sim node's clock: one period per reset and step)


class BatchState(NamedTuple):
    """All envs after one batched step; array i is env i."""

    ranges: np.ndarray  # float32[N, n_ranges], m, +inf = no return
    positions: np.ndarray  # float64[N, 3]
    quaternions: np.ndarray  # float64[N, 4] xyzw
    in_contact: np.ndarray  # uint8[N], 1 = touching an obstacle
    steps: np.ndarray  # int64[N]
    episodes: np.ndarray  # int64[N]
    goals: np.ndarray  # float64[N, 3]
    stamp_ns: int = 0  # simulated time of the sim node's reply, ns; 0 in process
