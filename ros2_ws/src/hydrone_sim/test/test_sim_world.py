"""World files: the three rooms of the paper, the schema checks, the signed distances."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from hydrone_sim.world import WORLDS_DIR, Box, Cylinder, WorldError, available_worlds, load_world


def test_bundled_worlds_match_the_paper():
    assert available_worlds() == ["env1", "env2", "env2_moved", "env3"]
    env1, env2, env3 = (load_world(n) for n in ("env1", "env2", "env3"))
    assert len(env1.obstacles) == 4  # walls only
    assert [tuple(c.center[:2]) for c in env2.cylinders] == [(2, 2), (-2, 2), (-2, -2), (2, -2)]
    assert all(c.radius == 0.6 and c.length == 5.0 for c in env2.cylinders)
    assert len(env3.boxes) + len(env3.cylinders) == 15
    centers = {tuple(o.center[:2]) for o in env3.boxes + env3.cylinders}
    for xy in [(-2, -4.4), (-2, -3.4), (4.4, -1.5), (3.4, -1.5), (2, 2), (0.95, 2.5),
               (-3.5, 3), (-2, 2.8), (0, -1.5)]:  # fmt: skip
        assert xy in centers
    for world in (env1, env2, env3):
        np.testing.assert_array_equal(world.start_position, [0, 0, 2.5])
        assert world.eval_targets.shape == (4, 3)
        assert world.goal_low[2] == 0.5 and world.goal_high[2] == 3.5
    assert env3.goal_high[0] == 4.0 and env2.goal_high[0] == 4.0


def test_walls_close_the_room_at_five_metres():
    world = load_world("env1")
    # Inner faces at +-4.9, so a point 4.9 m out along an axis is on a wall surface.
    assert world.clearance(np.array([4.9, 0.0, 2.5])) == pytest.approx(0.0, abs=1e-12)
    assert world.clearance(np.array([0.0, -4.8, 2.5])) == pytest.approx(0.1)
    assert world.clearance(np.array([0.0, 5.0, 2.5])) < 0  # inside the wall


def test_signed_distance_of_boxes_and_tilted_cylinders():
    box = Box(np.zeros(3), np.array([2.0, 1.0, 1.0]), np.array([0.0, 0.0, 0.0, 1.0]))
    points = np.array([[2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [2.0, 1.5, 0.0]])
    np.testing.assert_allclose(box.signed_distance(points), [1.0, -0.5, math.hypot(1.0, 1.0)])
    # A cylinder tilted 90 deg about y lies along x.
    s = math.sqrt(0.5)
    bar = Cylinder(np.zeros(3), 0.1, 4.0, np.array([0.0, s, 0.0, s]))
    points = np.array([[1.5, 0.0, 0.5], [3.0, 0.0, 0.0], [0.0, 0.0, 2.0]])
    np.testing.assert_allclose(bar.signed_distance(points), [0.4, 1.0, 1.9], atol=1e-12)


def test_user_world_file_by_path(tmp_path):
    data = yaml.safe_load((WORLDS_DIR / "env2.yaml").read_text())
    data["name"] = "mine"
    data["cylinders"] = data["cylinders"][:1]
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(data))
    world = load_world(str(path))
    assert world.name == "mine" and len(world.cylinders) == 1 and world.path == path


def test_env2_moved_is_env2_with_each_pillar_moved():
    """env2_moved.yaml (issue 22): env2 but for the pillars' centres, each moved 0.75 m, a
    quarter turn apart (its reachability: test_sim_task's check of the paper's targets)."""
    env2, moved = load_world("env2"), load_world("env2_moved")
    assert moved.name == "env2_moved"
    for field in ("start_position", "goal_low", "goal_high", "eval_targets"):
        np.testing.assert_array_equal(getattr(moved, field), getattr(env2, field))
    assert [(w.center.tolist(), w.size.tolist()) for w in moved.walls] == \
        [(w.center.tolist(), w.size.tolist()) for w in env2.walls]
    assert len(moved.boxes) == len(env2.boxes) == 0 and len(moved.cylinders) == 4
    offsets = [m.center - c.center for m, c in zip(moved.cylinders, env2.cylinders, strict=True)]
    np.testing.assert_allclose(offsets, [[0.75, 0, 0], [0, 0.75, 0], [-0.75, 0, 0],
                                         [0, -0.75, 0]])
    for m, c in zip(moved.cylinders, env2.cylinders, strict=True):
        assert (m.radius, m.length) == (c.radius, c.length)
        np.testing.assert_array_equal(m.quaternion, c.quaternion)
    # The move matters: a point by an old pillar is clear now, one by a new pillar is not.
    old_side, new_side = np.array([2.0, 1.2, 2.5]), np.array([3.55, 2.0, 2.5])
    assert env2.clearance(old_side) < 0.3 < moved.clearance(old_side)
    assert moved.clearance(new_side) < 0.3 < env2.clearance(new_side)


def test_unknown_world_names_the_available_ones():
    with pytest.raises(WorldError) as err:
        load_world("env9")
    assert str(err.value) == (
        "unknown world 'env9' (available: env1, env2, env2_moved, env3; or a path to a .yaml "
        "world file)"
    )


def _broken(tmp_path, edit) -> str:
    data = yaml.safe_load((WORLDS_DIR / "env3.yaml").read_text())
    edit(data)
    path = tmp_path / "w.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(WorldError) as err:
        load_world(path)
    message = str(err.value)
    assert "\n" not in message and str(path) in message
    return message


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (lambda d: d.update(lights=1), "top level: unknown key 'lights'"),
        (lambda d: d.pop("walls"), "top level: missing key 'walls'"),
        (lambda d: d["boxes"][2].update(colour="red"), "boxes[2]: unknown key 'colour'"),
        (lambda d: d["boxes"][0].update(size=[1, 2]), "boxes[0].size: expected a list of 3"),
        (lambda d: d["cylinders"][1].update(radius="thin"), "cylinders[1].radius: expected a num"),
        (lambda d: d["cylinders"][1].update(radius=-0.2), "cylinders[1].radius: must be > 0"),
        (lambda d: d["cylinders"][0].update(rpy_deg=[0, True, 0]), "rpy_deg: expected a number"),
        (lambda d: d["goal_region"].update(z=[3, 1]), "goal_region.z: lower bound"),
        (lambda d: d.update(eval_targets=[]), "eval_targets: expected at least one"),
        (lambda d: d.update(walls={"a": 1}), "walls: expected a list"),
        (lambda d: d["start"].update(position=[0, 0, "up"]), "start.position: expected a number"),
    ],
)
def test_malformed_world_files_raise_one_line(tmp_path, edit, expected):
    assert expected in _broken(tmp_path, edit)


def test_unreadable_world_files(tmp_path):
    bad_yaml = tmp_path / "bad.yaml"
    bad_yaml.write_text("walls: [\n")
    for target, expected in [(bad_yaml, "is not valid YAML"),
                             (tmp_path / "none.yaml", "does not exist"),
                             (tmp_path, "does not exist")]:  # fmt: skip
        with pytest.raises(WorldError, match=expected) as err:
            load_world(target)
        assert "\n" not in str(err.value)
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(WorldError, match="top level: expected a mapping"):
        load_world(tmp_path / "list.yaml")
