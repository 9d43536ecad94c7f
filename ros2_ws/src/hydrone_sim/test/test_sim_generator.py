"""Procedural rooms (hydrone_sim.generator): seeded, reachable, written and read back exactly,
per-episode rooms in the gym env and the batched core, the held-out set."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hydrone_sim.config import TaskConfig, make_configs
from hydrone_sim.env import HydroneNavEnv
from hydrone_sim.generator import (
    GeneratorError,
    generate,
    is_generator_spec,
    load_spec,
    world_source,
)
from hydrone_sim.heldout import HELDOUT_COUNT, SETS, write_heldout
from hydrone_sim.physics import DroneSim
from hydrone_sim.task import NavTask
from hydrone_sim.vector import VectorSim, env_seed
from hydrone_sim.world import (
    WorldError,
    load_world,
    reachable,
    world_to_dict,
    write_world,
)

SPEC = load_spec("random")


def assert_worlds_equal(a, b):
    assert world_to_dict(a) == world_to_dict(b)
    for field in ("start_position", "goal_low", "goal_high", "eval_targets"):
        assert getattr(a, field).tobytes() == getattr(b, field).tobytes(), field
    assert a.start_yaw == b.start_yaw
    assert len(a.obstacles) == len(b.obstacles)
    for x, y in zip(a.obstacles, b.obstacles, strict=True):
        assert type(x) is type(y)
        assert x.center.tobytes() == y.center.tobytes()
        assert x.quaternion.tobytes() == y.quaternion.tobytes()
        if hasattr(x, "size"):
            assert x.size.tobytes() == y.size.tobytes()
        else:
            assert (x.radius, x.length) == (y.radius, y.length)


def test_same_seed_same_room_and_seeds_differ():
    a = generate(SPEC, np.random.default_rng(5))
    b = generate(SPEC, np.random.default_rng(5))
    assert_worlds_equal(a, b)
    rooms = [world_to_dict(generate(SPEC, np.random.default_rng(s))) for s in range(6)]
    assert len({str(r) for r in rooms}) == 6
    counts = [len(r.get("boxes", [])) + len(r.get("cylinders", [])) for r in rooms]
    assert len(set(counts)) > 1 and max(counts) > 3  # random numbers of obstacles
    assert all(len(r["walls"]) == 4 and len(r["eval_targets"]) == 4 for r in rooms)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_start_targets_and_sampled_goals_are_clear_and_reachable(seed):
    world = generate(SPEC, np.random.default_rng(seed))
    task = NavTask(world, TaskConfig())
    assert world.clearance(world.start_position) >= SPEC.start_clearance
    assert world.clearance(world.eval_targets).min() >= task.config.goal_clearance
    # env 3's targets' check: a 0.1 m grid, a way that keeps 0.7 m from every obstacle.
    axes, reached = reachable(world, clearance=0.7, z_range=(0.5, 3.5))
    rng = np.random.default_rng(seed)
    goals = np.array([task.sample_goal(rng) for _ in range(300)])
    for point in [world.start_position, *world.eval_targets, *goals]:
        index = tuple(int(round((point[i] - axes[i][0]) / 0.1)) for i in range(3))
        assert reached[index], f"seed {seed}: {point} cannot be reached"
    d = np.linalg.norm(world.eval_targets[:, None] - world.eval_targets[None], axis=-1)
    assert d[~np.eye(4, dtype=bool)].min() >= SPEC.target_spacing


def test_write_world_round_trips_exactly(tmp_path):
    for world in (generate(SPEC, np.random.default_rng(3)), load_world("env3"), load_world("env2")):
        path = write_world(world, tmp_path / f"{world.name}.yaml", "a header")
        assert path.read_text().startswith("# a header\n")
        assert_worlds_equal(load_world(path), world)
    assert not list(tmp_path.glob(".*"))  # no temp file left


@pytest.mark.parametrize("text, message", [
    ("generator: {}", "generator: missing key 'cell'"),
    ("generator: [1]", "expected a mapping"),
    ("generator: : :", "not valid YAML"),
])
def test_bad_spec_is_a_one_line_error(tmp_path, text, message):
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    with pytest.raises(GeneratorError, match=message) as err:
        load_spec(path)
    assert "\n" not in str(err.value) and str(path) in str(err.value)


@pytest.mark.parametrize("edit, message", [
    (("pillar:       {count: [0, 3]", "pillar:       {count: [3, 0]"), "obstacles.pillar.count: lower bound 3"),
    (("pillar:", "column:"), "unknown key 'column'"),
    (("radius: [0.3, 0.6]", "radius: [0.3, big]"), "obstacles.pillar.radius: expected a finite number"),
    (("max_tries: 50", "max_tries: 0"), "max_tries: expected an integer >= 1"),
])  # fmt: skip
def test_bad_values_in_the_default_spec_name_the_key(tmp_path, edit, message):
    path = tmp_path / "spec.yaml"
    text = SPEC.path.read_text()
    assert edit[0] in text
    path.write_text(text.replace(edit[0], edit[1], 1))
    assert is_generator_spec(path)
    with pytest.raises(WorldError, match=message):
        HydroneNavEnv(world=str(path))
    result = subprocess.run([sys.executable, "-m", "hydrone_sim.heldout", "sample", str(path),
                             "1", str(tmp_path / "x.yaml")], capture_output=True, text=True)  # fmt: skip
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and message in result.stderr


def test_a_spec_is_not_a_world_and_a_crowded_spec_gives_up(tmp_path):
    with pytest.raises(WorldError, match="generator spec, not a world"):
        load_world(SPEC.path)
    assert not is_generator_spec("env2") and is_generator_spec("random")
    crowded = tmp_path / "crowded.yaml"
    crowded.write_text(SPEC.path.read_text().replace("max_tries: 50", "max_tries: 2").replace(
        "pillar:       {count: [0, 3], radius: [0.3, 0.6]}",
        "pillar:       {count: [40, 40], radius: [0.6, 0.6]}"))  # fmt: skip
    with pytest.raises(GeneratorError, match="2 rooms in a row left a goal unreachable"):
        generate(load_spec(crowded), np.random.default_rng(0))


@pytest.mark.slow  # regenerates the 20 held-out rooms
@pytest.mark.parametrize("room_set", ["heldout", "confirm"])
def test_heldout_files_equal_a_regeneration_and_load_by_name(tmp_path, room_set):
    committed = sorted(SETS[room_set].glob("room*.yaml"))
    assert len(committed) == HELDOUT_COUNT == 20
    fresh = write_heldout(tmp_path, room_set)
    assert [p.name for p in fresh] == [p.name for p in committed]
    for new, old in zip(fresh, committed, strict=True):
        assert new.read_text() == old.read_text(), old.name
    for path in committed[::5]:  # env 3's targets' check on a quarter of the scoring rooms
        world = load_world(path)
        axes, reached = reachable(world, clearance=0.7, z_range=(0.5, 3.5))
        for point in [world.start_position, *world.eval_targets]:
            index = tuple(int(round((point[i] - axes[i][0]) / 0.1)) for i in range(3))
            assert reached[index], f"{path.name}: {point} cannot be reached"
    room = load_world(f"{room_set}/room07")
    assert room.name == "room07" and room.path == SETS[room_set] / "room07.yaml"
    assert_worlds_equal(room, load_world(SETS[room_set] / "room07.yaml"))
    # The two sets share no room: the confirmation set is the generator's draws 20..39.
    other = load_world(("confirm" if room_set == "heldout" else "heldout") + "/room07")
    assert repr(other.obstacles) != repr(room.obstacles)


def test_set_world_equals_a_sim_built_in_that_world():
    a, b = (generate(SPEC, np.random.default_rng(s)) for s in (1, 2))
    fresh, switched = DroneSim(b, seed=3), DroneSim(a, seed=3)
    try:
        for _ in range(30):  # a few room changes: bodies and shapes are freed and rebuilt
            switched.set_world(a)
            switched.set_world(b)
        switched.reseed(3)
        assert switched.world is b
        rng = np.random.default_rng(0)
        for _ in range(60):
            cmd = rng.uniform(-1, 1, 3) * [0.25, 0.1, 0.25]
            fresh.step(cmd)
            switched.step(cmd)
            assert fresh.ranges().tobytes() == switched.ranges().tobytes()
            assert fresh.pose[0].tobytes() == switched.pose[0].tobytes()
            assert fresh.in_contact() == switched.in_contact()
    finally:
        fresh.close()
        switched.close()


def _rooms(env, seed, n):
    env.reset(seed=seed)
    rooms = [world_to_dict(env.world)]
    for _ in range(n - 1):
        env.reset()
        rooms.append(world_to_dict(env.world))
    return rooms


def test_gym_env_draws_rooms_from_its_seed_and_world_every():
    env = HydroneNavEnv(world="random", task_config={"random_start": 0.5})
    try:
        rooms = _rooms(env, 4, 3)
        assert rooms[0] != rooms[1] != rooms[2] != rooms[0]
        assert env.task.world is env.world is env.sim.world  # goals follow the sim's room
        assert env.task.goal_is_valid(env.goal)
        assert _rooms(env, 4, 3) == rooms  # the same seed, the same rooms
        assert _rooms(env, 5, 1) != rooms[:1]
    finally:
        env.close()
    every = HydroneNavEnv(world=str(SPEC.path), sim_config={"world_every": 2})
    try:
        rooms = _rooms(every, 4, 5)
        assert rooms[0] == rooms[1] != rooms[2] == rooms[3] != rooms[4]
        assert every.sim_config.world_every == 2
    finally:
        every.close()
    with pytest.raises(ValueError, match="world_every must be an integer >= 1"):
        make_configs({"world_every": 0})


def test_vector_sim_equals_gym_envs_bit_for_bit_in_random_rooms():
    n, seed = 2, 9
    sim_cfg, task_cfg = make_configs({"world": "random"}, {"max_steps": 30})
    vec = VectorSim(world_source("random"), sim_cfg, task_cfg, n, seed)
    envs = [HydroneNavEnv(world="random", task_config=task_cfg) for _ in range(n)]
    rng = np.random.default_rng(1)
    try:
        state = vec.step(np.zeros((n, 3)), np.ones(n, bool), seed=seed)
        for i, env in enumerate(envs):
            env.reset(seed=env_seed(seed, i))
        for k in range(70):
            for i, env in enumerate(envs):
                where = f"step {k} env {i}"
                assert world_to_dict(vec.worlds[i]) == world_to_dict(env.world), where
                assert vec.tasks[i].world is vec.worlds[i] is vec.sims[i].world
                assert state.ranges[i].tobytes() == env.sim.ranges().tobytes(), where
                assert state.positions[i].tobytes() == env.sim.pose[0].tobytes(), where
                assert state.goals[i].tobytes() == env.goal.tobytes(), where
            actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
            reset = np.array([env._steps >= 10 + 3 * i for i, env in enumerate(envs)])
            for i, env in enumerate(envs):
                env.reset() if reset[i] else env.step(actions[i])
            state = vec.step(vec.task.action_to_cmd(actions), reset)
        assert (vec.episodes >= 4).all()
        assert world_to_dict(vec.worlds[0]) != world_to_dict(vec.worlds[1])
        every_cfg, _ = make_configs({"world_every": 2})
        paired = VectorSim("random", every_cfg, task_cfg, 1, seed)
        rooms = []
        for k in range(4):
            paired.reset_env(0, seed=seed if k == 0 else None)
            rooms.append(world_to_dict(paired.worlds[0]))
        paired.close()
        assert rooms[0] == rooms[1] != rooms[2] == rooms[3]
    finally:
        vec.close()
        for env in envs:
            env.close()
