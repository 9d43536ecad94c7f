"""What a viewer draws of a world, as plain data (ROS-free): the one description behind the sim
node's visualization_msgs/MarkerArray, the evaluation bags' markers and the rendered videos.

    world_shapes(world) -> list[Shape]    walls, boxes and cylinders of the world, in the odom
                                          frame, with a colour per kind
    drone_shape(radius, position, quaternion) -> Shape   the drone (a sphere of its body radius)
    goal_shape(goal) -> Shape             the goal, a sphere of the task's arrival radius

Shape: kind ("cube" | "cylinder" | "sphere", the shapes visualization_msgs/Marker and pybullet
share), position float64[3], quaternion float64[4] xyzw, scale float64[3] (m: a cube's edge
lengths; a cylinder's diameter, diameter, length along its local z; a sphere's diameter x 3),
rgba float[4], group (a Marker namespace: "walls", "boxes", "cylinders", "drone", "goal").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydrone_sim.world import World

COLOURS = {  # rgba, 0..1
    "walls": (0.62, 0.64, 0.68, 0.35),
    "boxes": (0.85, 0.45, 0.20, 0.9),
    "cylinders": (0.20, 0.45, 0.85, 0.9),
    "drone": (0.10, 0.10, 0.10, 1.0),
    "goal": (0.10, 0.75, 0.25, 0.8),
}


@dataclass(frozen=True)
class Shape:
    kind: str
    position: np.ndarray
    quaternion: np.ndarray
    scale: np.ndarray
    rgba: tuple[float, float, float, float]
    group: str


def world_shapes(world: World) -> list[Shape]:
    shapes = []
    for group, boxes in (("walls", world.walls), ("boxes", world.boxes)):
        shapes += [Shape("cube", np.asarray(b.center, float), np.asarray(b.quaternion, float),
                         np.asarray(b.size, float), COLOURS[group], group) for b in boxes]
    shapes += [Shape("cylinder", np.asarray(c.center, float), np.asarray(c.quaternion, float),
                     np.array([2 * c.radius, 2 * c.radius, c.length]), COLOURS["cylinders"],
                     "cylinders") for c in world.cylinders]
    return shapes


def drone_shape(radius: float, position=(0.0, 0.0, 0.0), quaternion=(0.0, 0.0, 0.0, 1.0)) -> Shape:
    return Shape("sphere", np.asarray(position, float), np.asarray(quaternion, float),
                 np.full(3, 2 * radius), COLOURS["drone"], "drone")


def goal_shape(goal, arrival_radius: float) -> Shape:
    return Shape("sphere", np.asarray(goal, float), np.array([0.0, 0.0, 0.0, 1.0]),
                 np.full(3, 2 * arrival_radius), COLOURS["goal"], "goal")
