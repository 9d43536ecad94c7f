"""The sim node in a subprocess on the test's own ROS domain, driven like an actor would."""

from __future__ import annotations

import math
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from geometry_msgs.msg import PointStamped
from hydrone_msgs.msg import StateBatch
from hydrone_msgs.srv import ResetSim
from hydrone_sim.lockstep_client import (
    BatchLockstepClient,
    LockstepClient,
    SimConnection,
    frame_from_messages,
    stamp_ns,
)
from hydrone_sim.vector import env_seed
from nav_msgs.msg import Odometry
from rcl_interfaces.srv import DescribeParameters, GetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

pytestmark = pytest.mark.ros

PERIOD_NS = 200_000_000  # the default control period, 0.2 s
INNER_WALL = 4.9  # m, inner faces of env1's walls (hydrone_sim/worlds/env1.yaml)


def sim_command(*ros_args: str) -> list[str]:
    return [sys.executable, "-m", "hydrone_sim.sim_node", "--ros-args", *ros_args]


@pytest.fixture
def client(ros_domain_env):
    created = []

    def make(qos=None, vertical=False, namespace="/hydrone") -> LockstepClient:
        conn = SimConnection(ros_domain_env, "test_client", namespace)
        created.append(conn)
        return LockstepClient(conn.node, conn.executor, vertical, reset_timeout=60.0,
                              **({"qos": qos} if qos else {}))

    yield make
    for conn in created:
        conn.close()


def start_sim(procs, ros_env, *ros_args: str):
    return procs.start(sim_command("-p", "world:=env1", *ros_args), env=ros_env)


def stop_cleanly(procs, proc, sig=signal.SIGINT) -> str:
    rc = procs.stop(proc, sig)
    output = proc.stdout.read()
    assert rc == 0, output
    assert "Traceback" not in output and "terminate called" not in output, output
    return output


def call(sim: LockstepClient, client, request, timeout: float = 10.0):
    assert sim.spin_until(client.service_is_ready, timeout), f"{client.srv_name} not served"
    future = client.call_async(request)
    assert sim.spin_until(future.done, timeout), f"{client.srv_name} not answered"
    return future.result()


def xyz(point) -> np.ndarray:
    return np.array([point.x, point.y, point.z])


def test_lockstep_scan_odom_clock_and_cmd_vel(procs, ros_env, client):
    proc = start_sim(procs, ros_env)
    sim = client()
    clocks: list[int] = []
    sim.node.create_subscription(
        Clock,
        "/clock",
        lambda m: clocks.append(stamp_ns(m.clock)),
        QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT),
    )
    sim.wait_connected()
    request = ResetSim.Request(use_goal=True)
    request.goal.x, request.goal.y, request.goal.z = 3.0, -3.0, 1.5
    response, (scan, odom, status) = sim.reset_messages(request)
    assert response.success
    assert xyz(response.start.position).tolist() == [0.0, 0.0, 2.5]

    # The scan: 23 beams over 360 deg, consistent angles, float32 ranges matching the room.
    assert len(scan.ranges) == 23
    assert scan.header.frame_id == "base_link"
    assert scan.angle_increment == pytest.approx(2 * math.pi / 23)
    assert scan.angle_max == pytest.approx(scan.angle_min + 22 * scan.angle_increment)
    assert scan.time_increment == 0.0
    assert scan.scan_time == pytest.approx(0.2)
    assert (scan.range_min, scan.range_max) == (pytest.approx(0.5), pytest.approx(10.0))
    angles = scan.angle_min + scan.angle_increment * np.arange(23)
    expected = INNER_WALL / np.maximum(np.abs(np.cos(angles)), np.abs(np.sin(angles)))
    np.testing.assert_allclose(np.array(scan.ranges), expected, atol=0.01)

    # The step-0 triple shares one stamp; odom carries the start pose and frames.
    assert (
        stamp_ns(scan.header.stamp)
        == stamp_ns(odom.header.stamp)
        == stamp_ns(status.header.stamp)
        == stamp_ns(response.stamp)
    )
    assert (odom.header.frame_id, odom.child_frame_id) == ("odom", "base_link")
    assert (status.step, status.episode, status.in_contact) == (0, response.episode, False)
    assert xyz(status.goal).tolist() == [3.0, -3.0, 1.5]

    # Full forward for 5 steps: 0.25 m/s * 0.2 s = 0.05 m per step, along +x (yaw 0).
    # An over-limit command (1 m/s) is clipped to 0.25 m/s.
    stamps = []
    for k in range(1, 6):
        scan, odom, status = sim.step_messages((0.25 if k % 2 else 1.0, 0.0, 0.0))
        assert status.step == k
        assert (
            stamp_ns(scan.header.stamp)
            == stamp_ns(odom.header.stamp)
            == stamp_ns(status.header.stamp)
        )
        stamps.append(stamp_ns(status.header.stamp))
        p = odom.pose.pose.position
        assert (p.x, p.y, p.z) == pytest.approx((0.05 * k, 0.0, 2.5), abs=1e-4)
        assert odom.twist.twist.linear.x == pytest.approx(0.25, abs=1e-4)
    assert np.diff(stamps).tolist() == [PERIOD_NS] * 4
    assert stamps[0] - stamp_ns(response.stamp) == PERIOD_NS
    sim.spin_until(lambda: clocks and clocks[-1] == stamps[-1], 2.0)
    assert clocks[-1] == stamps[-1]  # /clock follows the simulated time

    # Nothing moves without a command.
    sim.spin_until(lambda: False, 0.5)
    assert not sim.pending

    stop_cleanly(procs, proc)


def test_reset_puts_drone_back_and_sets_goal(procs, ros_env, client):
    proc = start_sim(procs, ros_env)
    sim = client()
    goals: list[PointStamped] = []
    goal_qos = QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
    )
    sim.node.create_subscription(PointStamped, "/hydrone/goal", goals.append, goal_qos)
    sim.wait_connected()
    sim.spin_until(lambda: goals, 5.0)
    assert goals, "the start-up goal is latched (transient local)"

    first, _ = sim.reset_messages()
    for _ in range(3):
        sim.step_messages((0.25, 0.1, 0.25))

    # A given start and goal.
    request = ResetSim.Request(use_start=True, use_goal=True)
    request.start.position.x, request.start.position.y, request.start.position.z = 1.0, -2.0, 1.0
    request.start.orientation.z, request.start.orientation.w = math.sin(0.5), math.cos(0.5)
    request.goal.x, request.goal.y, request.goal.z = -3.0, 3.0, 2.0
    response, (scan, odom, status) = sim.reset_messages(request)
    assert response.success and response.episode == first.episode + 1
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    assert (p.x, p.y, p.z) == pytest.approx((1.0, -2.0, 1.0), abs=1e-9)
    assert (q.z, q.w) == pytest.approx((math.sin(0.5), math.cos(0.5)), abs=1e-9)
    assert status.step == 0 and xyz(status.goal).tolist() == [-3.0, 3.0, 2.0]
    sim.spin_until(lambda: xyz(goals[-1].point).tolist() == [-3.0, 3.0, 2.0], 2.0)
    assert goals[-1].header.frame_id == "odom"
    assert xyz(goals[-1].point).tolist() == [-3.0, 3.0, 2.0]
    assert stamp_ns(goals[-1].header.stamp) == stamp_ns(response.stamp)

    # Heading yaw = 1 rad: forward moves along (cos 1, sin 1); twist stays in the body frame.
    _, odom, _ = sim.step_messages((0.25, 0.0, 0.0))
    p = odom.pose.pose.position
    assert (p.x, p.y) == pytest.approx(
        (1.0 + 0.05 * math.cos(1), -2.0 + 0.05 * math.sin(1)), abs=1e-4
    )
    assert odom.twist.twist.linear.x == pytest.approx(0.25, abs=1e-4)
    assert odom.twist.twist.linear.y == pytest.approx(0.0, abs=1e-4)

    # No start, no goal: the world's start and a sampled training goal; a seed repeats it.
    seeded = ResetSim.Request(use_seed=True, seed=7)
    response_a, (_, odom, _) = sim.reset_messages(seeded)
    p = odom.pose.pose.position
    assert (p.x, p.y, p.z) == (0.0, 0.0, 2.5)
    goal_a = xyz(response_a.goal)
    assert np.all(np.abs(goal_a[:2]) <= 3.5) and 0.5 <= goal_a[2] <= 3.5
    response_b, _ = sim.reset_messages()
    response_c, _ = sim.reset_messages(seeded)
    assert xyz(response_c.goal).tolist() == goal_a.tolist()
    assert xyz(response_b.goal).tolist() != goal_a.tolist()

    # A bad request is refused with a reason, and the sim carries on.
    bad = ResetSim.Request(use_goal=True)
    bad.goal.x = math.nan
    refused, triple = sim.reset_messages(bad)
    assert not refused.success and "goal" in refused.message and triple is None

    stop_cleanly(procs, proc, signal.SIGTERM)


def test_a_lost_reset_answer_is_asked_again(ros_domain_env):
    """call_resent (what LockstepClient.call_reset and the flight check use): the server's
    first answer never goes out, as when its response writer had not matched the client yet;
    the request is sent again after first_wait and the newest request's answer is returned.
    When nothing answers, it gives up (None) once the timeout has passed."""
    from hydrone_sim.ros_util import call_resent
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.task import Future

    conn = SimConnection(ros_domain_env, "resent_test", "/resent")
    never = Future()  # never done: a request awaiting it is never answered
    served = []

    async def on_reset(request, response):
        served.append(request.seed)
        response.episode = len(served)
        if len(served) == 1 or request.seed == 99:
            await never
        response.success = True
        return response

    try:
        # Reentrant: an awaiting (unanswered) call must not hold the node's callback group.
        conn.node.create_service(ResetSim, "reset", on_reset,
                                 callback_group=ReentrantCallbackGroup())
        reset = conn.node.create_client(ResetSim, "reset")

        def wait(done, seconds):
            deadline = time.monotonic() + seconds
            while not done() and time.monotonic() < deadline:
                conn.executor.spin_once(timeout_sec=0.02)
            return done()

        assert wait(reset.service_is_ready, 10)
        resends = []
        started = time.monotonic()
        response = call_resent(reset, ResetSim.Request(use_seed=True, seed=5), wait, 10.0,
                               first_wait=0.3, on_resend=lambda *a: resends.append(a))
        assert response is not None and response.success and response.episode == 2
        assert served == [5, 5] and resends == [(2, 0.3)]
        assert time.monotonic() - started < 5.0
        # Nothing answers: sent at 0, 0.2 and 0.6 s (waits double), then None at the 1 s timeout.
        resends.clear()
        started = time.monotonic()
        assert call_resent(reset, ResetSim.Request(use_seed=True, seed=99), wait, 1.0,
                           first_wait=0.2, on_resend=lambda *a: resends.append(a)) is None
        assert 1.0 <= time.monotonic() - started < 3.0
        assert resends == [(2, 0.2), (3, 0.4)] and served[2:] == [99, 99, 99]
    finally:
        conn.close()


def test_ros_path_equals_in_process_env(procs, ros_env, client):
    """Seeded reset and random actions: the node's messages carry exactly the env's numbers,
    so NavTask on the ROS side computes the env's observation and reward bit for bit."""
    from hydrone_sim.env import HydroneNavEnv

    proc = procs.start(sim_command("-p", "world:=env2"), env=ros_env)
    env = HydroneNavEnv(world="env2")
    sim = client()
    sim.wait_connected()
    obs, info = env.reset(seed=11)
    response, (scan, odom, status) = sim.reset_messages(ResetSim.Request(use_seed=True, seed=11))
    assert xyz(response.goal).tolist() == info["goal"].tolist()
    rng = np.random.default_rng(5)
    action = None  # the env's observation has no previous action at step 0
    for k in range(40):
        ranges = np.frombuffer(scan.ranges, dtype=np.float32)
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        position, quaternion = np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w])
        assert ranges.tobytes() == env.sim.scan().tobytes(), f"step {k}"
        assert position.tobytes() == env.sim.pose[0].tobytes(), f"step {k}"
        assert quaternion.tobytes() == env.sim.pose[1].tobytes(), f"step {k}"
        assert status.in_contact == env.sim.in_contact()
        ros_obs = env.task.observe(ranges, position, quaternion, xyz(status.goal), action)
        assert ros_obs.tobytes() == obs.tobytes(), f"step {k}"
        action = rng.uniform(-1, 1, 3).astype(np.float32)
        obs, *_ = env.step(action)
        scan, odom, status = sim.step_messages(env.task.action_to_cmd(action))
    env.close()
    stop_cleanly(procs, proc)


def test_nan_command_ignored_and_params_file(procs, ros_env, client, tmp_path):
    params = tmp_path / "sim.yaml"
    params.write_text(
        "/**:\n  ros__parameters:\n    n_beams: 12\n    range_max: 4.0\n    random_start: 0.0\n"
    )  # at the world's start, the centre of env1
    proc = start_sim(procs, ros_env, "--params-file", str(params))
    sim = client()
    sim.wait_connected()
    _, (scan, _, _) = sim.reset_messages()
    assert len(scan.ranges) == 12 and scan.range_max == pytest.approx(4.0)
    assert all(math.isinf(r) for r in scan.ranges)  # the walls are beyond 4 m

    # Every setting is a described, read-only parameter; the file's value won.
    describe = sim.node.create_client(DescribeParameters, "/hydrone/hydrone_sim/describe_parameters")
    get = sim.node.create_client(GetParameters, "/hydrone/hydrone_sim/get_parameters")
    names = ["n_beams", "control_period", "stepping", "goal_clearance", "odom_frame"]
    descriptors = call(sim, describe, DescribeParameters.Request(names=names)).descriptors
    assert [d.name for d in descriptors] == names
    assert all(d.description and d.read_only for d in descriptors)
    assert descriptors[0].integer_range[0].from_value == 1
    assert descriptors[1].floating_point_range[0].from_value > 0
    values = call(sim, get, GetParameters.Request(names=["n_beams", "stepping"])).values
    assert (values[0].integer_value, values[1].string_value) == (12, "lockstep")

    sim.send((math.nan, 0.0, 0.0))
    sim.send((0.1, math.inf, 0.0))
    sim.spin_until(lambda: False, 0.5)
    assert not sim.pending, "a NaN/inf command must not advance the sim"
    _, odom, status = sim.step_messages((0.25, 0.0, 0.0))
    assert status.step == 1
    assert odom.pose.pose.position.x == pytest.approx(0.05, abs=1e-4)
    output = stop_cleanly(procs, proc)
    assert "ignoring a cmd_vel with NaN or inf" in output
    assert output.count("ignoring a cmd_vel") == 1, "the warning is throttled"


def test_realtime_holds_command_then_stops(procs, ros_env, client):
    # 5x real time: a step every 0.04 s of wall time.
    proc = start_sim(procs, ros_env, "-p", "stepping:=realtime", "-p", "real_time_factor:=5.0",
                     "-p", "random_start:=0.0")  # fmt: skip
    sim = client(qos=qos_profile_sensor_data)
    sim.wait_connected()
    positions: list[tuple[float, float]] = []  # (wall time, x)
    sim.node.create_subscription(
        Odometry,
        "/hydrone/odom",
        lambda m: positions.append((time.monotonic(), m.pose.pose.position.x)),
        qos_profile_sensor_data,
    )
    response, _ = sim.reset_messages()
    assert response.success
    t0 = time.monotonic()
    while time.monotonic() - t0 < 1.0:  # command for 1 s wall = 5 s simulated
        sim.send((0.25, 0.0, 0.0))
        sim.spin_until(lambda: False, 0.1)
    t_last_cmd = time.monotonic()
    sim.spin_until(lambda: False, 1.5)  # cmd_timeout 0.5 s, then standing still
    moved = [x for t, x in positions if t <= t_last_cmd]
    still = [x for t, x in positions if t >= t_last_cmd + 0.7]
    assert moved[-1] > 0.5, f"5 simulated s at 0.25 m/s should move > 0.5 m, got {moved[-1]}"
    assert len(still) > 5, "the timer keeps stepping without commands (25 steps/s)"
    assert max(still) - min(still) < 1e-9, "the drone stops after cmd_timeout"
    # It held the last command for about cmd_timeout = 0.5 s wall = 2.5 s simulated (0.625 m).
    assert 0.3 < still[0] - moved[-1] < 0.7
    stop_cleanly(procs, proc)


def test_bad_configuration_is_one_line(procs, ros_env, tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("start: {position: [0, 0]}\nwalls: []\n")
    cases = [  # (ROS arguments, what the one line must say)
        (["-p", "world:=nowhere"], ["unknown world 'nowhere'", "env1", "env3"]),
        (["-p", f"world:={broken}"], [str(broken), "missing key", "env1", "env3"]),
        (["-p", "stepping:=sometimes"], ["stepping", "lockstep", "realtime"]),
        (["-p", "control_period:=-1.0"], ["control_period"]),
        (["-p", "real_time_factor:=2"], ["real_time_factor", "2.0"]),
        (["-p", "z_min:=5.0"], ["z_min", "z_max"]),
        (["-p", "broken"], ["bad ROS arguments"]),
        (["-p", "n_envs:=0"], ["n_envs"]),
        (["-p", "n_envs:=2", "-p", "stepping:=realtime"], ["n_envs", "lockstep"]),
    ]
    # All at once: the start-up (imports) dominates and overlaps.
    started = [(procs.start(sim_command(*args), env=ros_env), expect) for args, expect in cases]
    for proc, expect in started:
        proc.wait(timeout=60)
        lines = [line for line in proc.stdout.read().splitlines() if line.strip()]
        assert proc.returncode == 2, lines
        assert len(lines) == 1, lines
        assert lines[0].startswith("hydrone_sim: "), lines
        assert all(text in lines[0] for text in expect), lines[0]


def test_ros2_run_and_topic_echo_once(procs, ros_env):
    """`ros2 run hydrone_sim sim` starts the node; `ros2 topic echo --once /hydrone/scan` gets
    the idle lockstep sim's latest scan (transient local)."""
    ros2 = shutil.which("ros2", path=ros_env.get("PATH"))
    if ros2 is None:
        pytest.skip("no ros2 command (ros2cli or tools/ros2lite) on PATH")
    sim = procs.start([ros2, "run", "hydrone_sim", "sim", "--ros-args", "-p", "world:=env1"],
                      env=ros_env)
    echo = procs.start([ros2, "topic", "echo", "--once", "/hydrone/scan"], env=ros_env,
                       stderr=subprocess.PIPE)
    try:
        out, err = echo.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail("ros2 topic echo --once got no scan within 60 s")
    assert echo.returncode == 0, out + err
    message = next(doc for doc in yaml.safe_load_all(out.split("\n---")[0]) if doc)
    assert message["header"]["frame_id"] == "base_link"
    assert len(message["ranges"]) == 23
    assert message["angle_increment"] == pytest.approx(2 * math.pi / 23)
    stop_cleanly(procs, sim)


class BatchClient:
    """The test's side of batch/cmd -> batch/state: the project's BatchLockstepClient (one per
    batch size, so a batch that does not fit can be sent), whose raw replies the test reads."""

    def __init__(self, domain: int, n_envs: int, namespace: str = "/hydrone") -> None:
        self.conn = SimConnection(domain, "test_batch_client", namespace)
        self.node = self.conn.node
        self.clients: dict[int, BatchLockstepClient] = {}
        self.client(n_envs)

    def client(self, n_envs: int) -> BatchLockstepClient:
        if n_envs not in self.clients:
            self.clients[n_envs] = BatchLockstepClient(self.node, self.conn.executor, n_envs)
        return self.clients[n_envs]

    def spin_until(self, done, timeout: float) -> bool:
        return next(iter(self.clients.values())).spin_until(done, timeout)

    def connected(self) -> bool:
        return all(c.connected() for c in self.clients.values())

    def send(self, cmds, reset, goals=None, seed=None) -> StateBatch:
        reset = np.asarray(reset, bool)
        client = self.client(len(reset))
        client.send(np.asarray(cmds, np.float64), reset, goals, seed)
        assert client.spin_until(lambda: client.reply is not None, 10.0), "no state batch"
        return client.reply

    def close(self) -> None:
        self.conn.close()


def decode(reply: StateBatch) -> dict:
    n = reply.n_envs
    return {"ranges": np.frombuffer(reply.ranges, np.float32).reshape(n, reply.n_ranges),
            "positions": np.frombuffer(reply.positions, np.float64).reshape(n, 3),
            "quaternions": np.frombuffer(reply.quaternions, np.float64).reshape(n, 4),
            "in_contact": np.frombuffer(bytes(reply.in_contact), np.uint8),
            "step": np.frombuffer(reply.step, np.uint32).tolist(),
            "episode": np.frombuffer(reply.episode, np.uint64).tolist(),
            "goals": np.frombuffer(reply.goals, np.float64).reshape(n, 3)}


def test_batch_topics_equal_in_process_envs_and_env0_single_interface(
        procs, ros_env, ros_domain_env, client):
    """n_envs = 3: one CommandBatch steps all three exactly as three HydroneNavEnv instances
    with the node's per-env seeds; env 0's scan is published only for a subscriber; env 0 still
    answers /hydrone/reset and cmd_vel; a batch that does not fit is refused, nothing moves."""
    from hydrone_sim.env import HydroneNavEnv

    n = 3
    proc = procs.start(sim_command("-p", "world:=env2", "-p", f"n_envs:={n}"), env=ros_env)
    batch = BatchClient(ros_domain_env, n)
    envs = [HydroneNavEnv(world="env2") for _ in range(n)]
    try:
        assert batch.spin_until(batch.connected, 30.0), "batch topics not matched"
        reply = batch.send(np.zeros((n, 3)), [True] * n, seed=11)
        obs = [env.reset(seed=env_seed(11, i)) for i, env in enumerate(envs)]
        assert reply.error == "" and (reply.n_envs, reply.n_ranges) == (n, 23)
        rng = np.random.default_rng(5)
        for k in range(25):
            state = decode(reply)
            for i, env in enumerate(envs):
                where = f"step {k} env {i}"
                assert state["ranges"][i].tobytes() == env.sim.scan().tobytes(), where
                assert state["positions"][i].tobytes() == env.sim.pose[0].tobytes(), where
                assert state["quaternions"][i].tobytes() == env.sim.pose[1].tobytes(), where
                assert state["goals"][i].tobytes() == env.goal.tobytes(), where
                assert state["in_contact"][i] == env.sim.in_contact(), where
                assert state["step"][i] == env._steps, where
            actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
            reset = np.array([k == 10 and i == 1 or k == 15 and i == 2 for i in range(n)])
            goals = np.full((n, 3), np.nan)
            goals[2] = (2.0, -1.0, 1.5)  # given for env 2's reset; the others are sampled
            for i, env in enumerate(envs):
                if reset[i]:
                    obs[i] = env.reset(options={"goal": goals[i]} if i == 2 else None)
                else:
                    obs[i] = env.step(actions[i])
            reply = batch.send(envs[0].task.action_to_cmd(actions), reset, goals=goals)
            assert reply.error == ""
        assert decode(reply)["episode"] == [1, 2, 2]  # start-up, the seeded reset, one more
        stamp = stamp_ns(reply.header.stamp)

        # Nobody listened to env 0's topics: the latched scan is still the start-up one.
        scans: list = []
        latched = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        batch.node.create_subscription(LaserScan, "/hydrone/scan", scans.append, latched)
        assert batch.spin_until(lambda: scans, 10.0), "no latched scan"
        assert [stamp_ns(m.header.stamp) for m in scans] == [PERIOD_NS]
        # With a subscriber, each batch publishes env 0's scan (the sim may need a few steps
        # to match the new subscription).
        for _ in range(20):
            reply = batch.send(np.zeros((n, 3)), [False] * n)
            stamp = stamp_ns(reply.header.stamp)
            if batch.spin_until(lambda s=stamp: stamp_ns(scans[-1].header.stamp) == s, 0.5):
                break
        assert stamp_ns(scans[-1].header.stamp) == stamp, "env 0's scan follows the batches"
        assert np.frombuffer(scans[-1].ranges, np.float32).tobytes() == \
            decode(reply)["ranges"][0].tobytes()

        # Env 0 still serves the single-env interface, and it is the batch's env 0.
        sim = client()
        sim.wait_connected()
        response, _ = sim.reset_messages()
        assert response.success and response.episode == 2
        _, _, status = sim.step_messages((0.25, 0.0, 0.0))
        assert status.step == 1
        state = decode(batch.send(np.zeros((n, 3)), [False] * n))
        assert state["step"][0] == 2 and state["episode"][0] == 2

        # Bad batches: refused with a reason, nothing moves, the sim goes on.
        refused = batch.send(np.zeros((2, 3)), [False] * 2)
        assert "n_envs 3" in refused.error and len(refused.ranges) == 0
        nan = np.zeros((n, 3))
        nan[1, 0] = math.nan
        assert "NaN" in batch.send(nan, [False] * n).error
        assert decode(batch.send(np.zeros((n, 3)), [False] * n))["step"] == [
            s + 1 for s in state["step"]]
    finally:
        batch.close()
        for env in envs:
            env.close()
    output = stop_cleanly(procs, proc)
    assert "refused a command batch" in output and "3 env(s)" in output


def test_vertical_rangefinders_through_ros_equal_in_process_env(procs, ros_env,
                                                                ros_domain_env, client):
    """vertical_rangefinders: the single-env topics add range/up and range/down (Range, the
    scan's stamp, base_link) and the batch carries them too; a client's frame holds the gym
    env's ranges (beams, up, down) and NavTask gives the env's observation bit for bit."""
    from hydrone_sim.env import HydroneNavEnv
    from sensor_msgs.msg import Range

    proc = procs.start(sim_command("-p", "world:=env3", "-p", "vertical_rangefinders:=true",
                                   "-p", "n_envs:=2"), env=ros_env)
    cfg = {"vertical_rangefinders": True}
    envs = [HydroneNavEnv(world="env3", sim_config=cfg) for _ in range(2)]
    sim = client(vertical=True)
    batch = BatchClient(ros_domain_env, 2)
    try:
        sim.wait_connected(30.0)
        obs, info = envs[0].reset(seed=3)
        response, messages = sim.reset_messages(ResetSim.Request(use_seed=True, seed=3))
        assert len(messages) == 5
        scan, odom, status, up, down = messages
        for side in (up, down):
            assert side.header.frame_id == "base_link"
            assert stamp_ns(side.header.stamp) == stamp_ns(scan.header.stamp)
            assert side.radiation_type == Range.INFRARED and 0 < side.field_of_view < 0.1
            assert (side.min_range, side.max_range) == (pytest.approx(0.5), pytest.approx(10.0))
        # The floor is below the drone (z in 0.2..4); the rooms have no ceiling: +inf up.
        p = odom.pose.pose.position
        assert down.range == pytest.approx(p.z, abs=0.05) and math.isinf(up.range)
        rng = np.random.default_rng(2)
        action = None
        for k in range(30):
            frame = frame_from_messages(messages)
            assert frame.ranges.shape == (25,)
            assert frame.ranges.tobytes() == envs[0].sim.ranges().tobytes(), f"step {k}"
            ros_obs = envs[0].task.observe(frame.ranges, frame.position, frame.quaternion,
                                           info["goal"], action)
            assert ros_obs.tobytes() == obs.tobytes(), f"step {k}"
            action = rng.uniform(-1, 1, 3).astype(np.float32)
            obs, *_ = envs[0].step(action)
            messages = sim.step_messages(envs[0].task.action_to_cmd(action))

        # The batch path: both envs' 25 ranges equal the in-process envs'.
        assert batch.spin_until(batch.connected, 30.0), "batch topics not matched"
        reply = batch.send(np.zeros((2, 3)), [True, True], seed=5)
        for i, env in enumerate(envs):
            env.reset(seed=env_seed(5, i))
        for k in range(10):
            state = decode(reply)
            assert reply.n_ranges == 25
            for i, env in enumerate(envs):
                assert state["ranges"][i].tobytes() == env.sim.ranges().tobytes(), (k, i)
            actions = rng.uniform(-1, 1, (2, 3)).astype(np.float32)
            for i, env in enumerate(envs):
                env.step(actions[i])
            reply = batch.send(envs[0].task.action_to_cmd(actions), [False, False])
    finally:
        batch.close()
        for env in envs:
            env.close()
    stop_cleanly(procs, proc)


def test_two_namespaced_sims_share_one_domain(procs, ros_env, client):
    """`-r __ns:=/uav1` and `/uav2`: two sims on one domain, each driven by its own client in
    its namespace, move independently; nothing appears under the default /hydrone names."""
    sims = {ns: procs.start(sim_command("-p", "world:=env1", "-p", "random_start:=0.0",
                                        "-r", f"__ns:={ns}"), env=ros_env)
            for ns in ("/uav1", "/uav2")}
    clients = {ns: client(namespace=ns) for ns in sims}
    for c in clients.values():
        c.wait_connected(30.0)
    default = client()
    assert not default.spin_until(default.connected, 2.0), "no sim in /hydrone"
    starts = {ns: c.reset_messages()[1][1].pose.pose.position.x for ns, c in clients.items()}
    assert starts == {"/uav1": 0.0, "/uav2": 0.0}
    for _ in range(4):  # uav1 flies forward, uav2 stays
        odom1 = clients["/uav1"].step_messages((0.25, 0.0, 0.0))[1]
        odom2 = clients["/uav2"].step_messages((0.0, 0.0, 0.0))[1]
    assert odom1.pose.pose.position.x == pytest.approx(0.2, abs=1e-4)
    assert odom2.pose.pose.position.x == pytest.approx(0.0, abs=1e-9)
    assert odom1.header.frame_id == "odom"
    for proc in sims.values():
        stop_cleanly(procs, proc)


def test_markers_and_tf_for_a_viewer(procs, ros_env, client):
    """The room as a latched MarkerArray (one marker per wall, box and cylinder, in odom) and
    odom -> base_link on /tf with each step's stamp and pose, so RViz / Foxglove show it."""
    from hydrone_sim.world import load_world
    from tf2_msgs.msg import TFMessage
    from visualization_msgs.msg import Marker, MarkerArray

    proc = start_sim(procs, ros_env, "-p", "world:=env3")
    sim = client()
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    arrays: list = []
    transforms: list = []
    sim.node.create_subscription(MarkerArray, "/hydrone/markers", arrays.append, latched)
    sim.node.create_subscription(TFMessage, "/tf", transforms.append, QoSProfile(depth=100))
    sim.wait_connected(30.0)
    assert sim.spin_until(lambda: arrays, 10.0), "no latched markers"
    world = load_world("env3")
    markers = arrays[0].markers
    assert len(markers) == len(world.walls) + len(world.boxes) + len(world.cylinders) == 19
    assert {m.header.frame_id for m in markers} == {"odom"}
    assert len({(m.ns, m.id) for m in markers}) == len(markers)
    cylinders = [m for m in markers if m.type == Marker.CYLINDER]
    assert len(cylinders) == len(world.cylinders)
    first = world.cylinders[0]
    assert (cylinders[0].scale.x, cylinders[0].scale.z) == (2 * first.radius, first.length)
    wall = next(m for m in markers if m.ns == "walls")
    assert [wall.scale.x, wall.scale.y, wall.scale.z] == world.walls[0].size.tolist()

    sim.reset_messages()
    transforms.clear()
    scan, odom, _ = sim.step_messages((0.25, 0.05, 0.0))
    stamp = stamp_ns(odom.header.stamp)
    assert sim.spin_until(lambda: any(stamp_ns(t.transforms[0].header.stamp) == stamp
                                      for t in transforms), 5.0), "no /tf for the step"
    tf = next(t.transforms[0] for t in transforms
              if stamp_ns(t.transforms[0].header.stamp) == stamp)
    assert (tf.header.frame_id, tf.child_frame_id) == ("odom", "base_link")
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    t, r = tf.transform.translation, tf.transform.rotation
    assert (t.x, t.y, t.z, r.z, r.w) == (p.x, p.y, p.z, q.z, q.w)
    stop_cleanly(procs, proc)


def test_random_world_gives_a_room_per_reset_equal_to_the_gym_env(procs, ros_env, client):
    """world:=random: each reset draws a fresh room (the latched markers follow env 0's), from
    the same seeded stream as HydroneNavEnv, so a seeded reset gives the env's room, goal and
    scans bit for bit."""
    from hydrone_sim.env import HydroneNavEnv
    from hydrone_sim.scene import world_shapes
    from visualization_msgs.msg import Marker, MarkerArray

    proc = procs.start(sim_command("-p", "world:=random"), env=ros_env)
    sim = client()
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    arrays: list = []
    sim.node.create_subscription(MarkerArray, "/hydrone/markers", arrays.append, latched)
    sim.wait_connected(30.0)
    env = HydroneNavEnv(world="random")
    rooms = []
    for seed in (11, None):
        request = ResetSim.Request(use_seed=seed is not None, seed=seed or 0)
        response, (scan, odom, status) = sim.reset_messages(request)
        obs, info = env.reset(seed=seed)
        room = [shape.position.tolist() for shape in world_shapes(env.world)]

        def shown(room=room):
            return bool(arrays) and [[m.pose.position.x, m.pose.position.y, m.pose.position.z]
                                     for m in arrays[-1].markers[1:]] == room  # fmt: skip

        assert sim.spin_until(shown, 10.0), f"seed {seed}: the markers do not show the room"
        assert arrays[-1].markers[0].action == Marker.DELETEALL  # the previous room's go
        rooms.append(room)
        assert xyz(response.goal).tolist() == info["goal"].tolist()
        for k in range(5):
            ranges = np.frombuffer(scan.ranges, dtype=np.float32)
            assert ranges.tobytes() == env.sim.scan().tobytes(), f"seed {seed} step {k}"
            action = np.array([1.0, 0.5, 0.0], np.float32)
            env.step(action)
            scan, odom, status = sim.step_messages(env.task.action_to_cmd(action))
    assert rooms[0] != rooms[1]
    env.close()
    stop_cleanly(procs, proc)
