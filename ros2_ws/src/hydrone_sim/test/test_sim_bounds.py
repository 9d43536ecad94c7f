"""The sim node refuses CommandBatch values its task cannot take (issue 21): velocities beyond the
limits and goals outside the world, with a reason; nothing moves and the sim goes on."""

import numpy as np
import pytest
from test_sim_node import BatchClient, decode, sim_command, stop_cleanly

pytestmark = pytest.mark.ros


def test_out_of_bounds_command_batches_are_refused(procs, ros_env, ros_domain_env):
    n = 2
    proc = procs.start(sim_command("-p", "world:=env1", "-p", f"n_envs:={n}"), env=ros_env)
    batch = BatchClient(ros_domain_env, n)
    try:
        assert batch.spin_until(batch.connected, 30.0), "batch topics not matched"
        assert batch.send(np.zeros((n, 3)), [True] * n, seed=3).error == ""
        before = decode(batch.send(np.zeros((n, 3)), [False] * n))["step"]
        huge = np.zeros((n, 3))
        huge[1, 0] = 1e30  # finite, but no actor's action_to_cmd gives it
        assert "exceeds the velocity limits" in batch.send(huge, [False] * n).error
        fast = np.zeros((n, 3))
        fast[0, 1] = 0.5  # 5 x max_angular
        assert "exceeds" in batch.send(fast, [False] * n).error
        far = np.array([[np.nan] * 3, [0.0, 0.0, 1e6]])
        assert "goal lies outside" in batch.send(np.zeros((n, 3)), [False, True],
                                                  goals=far).error
        # The limits themselves are fine, and nothing moved meanwhile.
        state = decode(batch.send(np.array([[0.25, -0.1, 0.25]] * n), [False] * n))
        assert state["step"] == [s + 1 for s in before]
    finally:
        batch.close()
    output = stop_cleanly(procs, proc)
    assert "3 refused so far" in output or "refused a command batch" in output
