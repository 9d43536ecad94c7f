"""rosbag2 export of evaluation episodes, written with the `rosbags` library (no ROS needed).

One bag holds every trajectory given, stamped with simulated time, on the topics a user of the
real robot sees: /hydrone/scan (sensor_msgs/LaserScan), /hydrone/odom (nav_msgs/Odometry),
/tf (tf2_msgs/TFMessage, odom -> base_link per step), /hydrone/cmd_vel (geometry_msgs/Twist),
/hydrone/goal (geometry_msgs/PointStamped, once per episode) and, given the world,
/hydrone/markers (visualization_msgs/MarkerArray of the room, hydrone_sim.scene, once at the
start), so Foxglove's 3-D panel shows the room, the drone, its scan and the goal. Episodes follow each other on one time line: each starts `EPISODE_GAP_NS` after the
previous one ended, since every episode's simulated clock restarts near zero.
The bag directory is built next to the target and moved into place (atomic for readers).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

if TYPE_CHECKING:
    from pdsac_learner.evaluation.loop import Trajectory

TOPICS = {
    "/hydrone/scan": "sensor_msgs/msg/LaserScan",
    "/hydrone/odom": "nav_msgs/msg/Odometry",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/hydrone/cmd_vel": "geometry_msgs/msg/Twist",
    "/hydrone/goal": "geometry_msgs/msg/PointStamped",
    "/hydrone/markers": "visualization_msgs/msg/MarkerArray",
}

EPISODE_GAP_NS = 1_000_000_000
STORAGES = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}

_TS = get_typestore(Stores.ROS2_JAZZY)
_T = _TS.types
_COV0 = np.zeros(36, dtype=np.float64)


def _time(ns: int):
    return _T["builtin_interfaces/msg/Time"](sec=int(ns // 1_000_000_000),
                                             nanosec=int(ns % 1_000_000_000))


def _header(ns: int, frame_id: str):
    return _T["std_msgs/msg/Header"](stamp=_time(ns), frame_id=frame_id)


def _vec3(v) -> object:
    return _T["geometry_msgs/msg/Vector3"](x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _scan(traj: Trajectory, i: int, ns: int):
    g = traj.scan_geometry
    return _T["sensor_msgs/msg/LaserScan"](
        header=_header(ns, "base_link"),
        angle_min=g["angle_min"], angle_max=g["angle_max"],
        angle_increment=g["angle_increment"], time_increment=0.0,
        scan_time=g.get("scan_time", 0.0), range_min=g["range_min"], range_max=g["range_max"],
        ranges=np.asarray(traj.ranges[i], dtype=np.float32),
        intensities=np.zeros(0, dtype=np.float32))


def _odom(traj: Trajectory, i: int, ns: int):
    p, q = traj.positions[i], traj.quaternions[i]
    pose = _T["geometry_msgs/msg/Pose"](
        position=_T["geometry_msgs/msg/Point"](x=float(p[0]), y=float(p[1]), z=float(p[2])),
        orientation=_T["geometry_msgs/msg/Quaternion"](x=float(q[0]), y=float(q[1]),
                                                       z=float(q[2]), w=float(q[3])))
    twist = _T["geometry_msgs/msg/Twist"](linear=_vec3(traj.linear_velocity[i]),
                                          angular=_vec3(traj.angular_velocity[i]))
    return _T["nav_msgs/msg/Odometry"](
        header=_header(ns, "odom"), child_frame_id="base_link",
        pose=_T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=_COV0),
        twist=_T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=_COV0))


def _quat(q) -> object:
    return _T["geometry_msgs/msg/Quaternion"](x=float(q[0]), y=float(q[1]), z=float(q[2]),
                                              w=float(q[3]))


def _tf(traj: Trajectory, i: int, ns: int):
    transform = _T["geometry_msgs/msg/Transform"](translation=_vec3(traj.positions[i]),
                                                  rotation=_quat(traj.quaternions[i]))
    stamped = _T["geometry_msgs/msg/TransformStamped"](
        header=_header(ns, "odom"), child_frame_id="base_link", transform=transform)
    return _T["tf2_msgs/msg/TFMessage"](transforms=[stamped])


def _markers(world, ns: int):
    from hydrone_sim.scene import world_shapes

    marker, markers = _T["visualization_msgs/msg/Marker"], []
    for i, shape in enumerate(world_shapes(world)):
        p = shape.position
        pose = _T["geometry_msgs/msg/Pose"](
            position=_T["geometry_msgs/msg/Point"](x=float(p[0]), y=float(p[1]), z=float(p[2])),
            orientation=_quat(shape.quaternion))
        r, g, b, a = (float(v) for v in shape.rgba)
        markers.append(marker(
            header=_header(ns, "odom"), ns=shape.group, id=i, type=getattr(marker, shape.kind.upper()),
            action=0, pose=pose, scale=_vec3(shape.scale),
            color=_T["std_msgs/msg/ColorRGBA"](r=r, g=g, b=b, a=a),
            lifetime=_T["builtin_interfaces/msg/Duration"](sec=0, nanosec=0),
            frame_locked=True, points=[], colors=[], texture_resource="",
            texture=_T["sensor_msgs/msg/CompressedImage"](
                header=_header(0, ""), format="", data=np.zeros(0, np.uint8)),
            uv_coordinates=[], text="", mesh_resource="",
            mesh_file=_T["visualization_msgs/msg/MeshFile"](filename="",
                                                            data=np.zeros(0, np.uint8)),
            mesh_use_embedded_materials=False))
    return _T["visualization_msgs/msg/MarkerArray"](markers=markers)


def _cmd(cmd) -> object:
    # cmd is (linear_x, angular_z, linear_z), the task's action order (docs/DESIGN.md).
    return _T["geometry_msgs/msg/Twist"](linear=_vec3((cmd[0], 0.0, cmd[2])),
                                         angular=_vec3((0.0, 0.0, cmd[1])))


def _goal(goal, ns: int):
    return _T["geometry_msgs/msg/PointStamped"](
        header=_header(ns, "odom"),
        point=_T["geometry_msgs/msg/Point"](x=float(goal[0]), y=float(goal[1]), z=float(goal[2])))


def write_bag(path: str | Path, trajectories: Iterable[Trajectory], storage: str = "mcap",
              world=None) -> Path:
    """Writes the trajectories as one rosbag2 directory at path (replaced if it exists); with
    a hydrone_sim World, its markers too."""
    if storage not in STORAGES:
        raise ValueError(f"unknown bag storage {storage!r}; use one of {sorted(STORAGES)}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    tmp = scratch / "bag"
    try:
        with Writer(tmp, version=9, storage_plugin=STORAGES[storage]) as writer:
            topics = {t: m for t, m in TOPICS.items() if world is not None or "markers" not in t}
            conns = {topic: writer.add_connection(topic, msgtype, typestore=_TS)
                     for topic, msgtype in topics.items()}

            def put(topic: str, msg, ns: int) -> None:
                writer.write(conns[topic], ns, _TS.serialize_cdr(msg, TOPICS[topic]))

            if world is not None:
                put("/hydrone/markers", _markers(world, 0), 0)
            offset = 0
            for traj in trajectories:
                stamps = np.asarray(traj.stamps_ns, dtype=np.int64)
                start = offset - int(stamps[0])
                put("/hydrone/goal", _goal(traj.goal, offset), offset)
                for i in range(len(stamps)):
                    ns = int(stamps[i]) + start
                    put("/hydrone/scan", _scan(traj, i, ns), ns)
                    put("/hydrone/odom", _odom(traj, i, ns), ns)
                    put("/tf", _tf(traj, i, ns), ns)
                    if i < len(traj.cmds):
                        put("/hydrone/cmd_vel", _cmd(traj.cmds[i]), ns)
                offset = int(stamps[-1]) + start + EPISODE_GAP_NS
        if path.exists():  # a directory cannot be replaced in one step: move the old one aside
            os.replace(path, scratch / "old")
        os.replace(tmp, path)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return path


def message_counts(path: str | Path) -> dict[str, int]:
    """Messages per topic in a rosbag2 directory (read back with rosbags)."""
    with Reader(Path(path)) as reader:
        return {c.topic: c.msgcount for c in reader.connections}
