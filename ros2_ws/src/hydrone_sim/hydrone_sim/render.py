"""Pictures of a flight from pybullet's own software renderer (TinyRenderer: headless, DIRECT
mode, no GPU or display), for evaluation videos. ROS-free.

    renderer = SceneRenderer(world, drone_radius, arrival_radius, width=480, height=360)
    image = renderer.frame(position, quaternion, goal)   # uint8[height, width, 3]
    renderer.close()                                     # also a context manager

The scene is hydrone_sim.scene's (the sim node's markers show the same): the room's walls,
boxes and cylinders (the walls as low kerbs, so they hide nothing), the drone, the goal sphere
(arrival radius) and a trail of the path flown since the last reset_trail(). The camera looks
at the room's centre from above one corner.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from hydrone_sim.scene import Shape, drone_shape, goal_shape, world_shapes

TRAIL_EVERY = 3  # frames between trail dots
WALL_HEIGHT = 0.3  # m, walls drawn as kerbs of this height
TRAIL_RGBA = (0.85, 0.10, 0.10, 1.0)


class SceneRenderer:
    def __init__(self, world, drone_radius: float, arrival_radius: float, width: int = 480,
                 height: int = 360, eye=(-6.5, -6.5, 10.0), target=(0.0, 0.0, 1.0)) -> None:
        import pybullet as pb

        self._pb, self.width, self.height = pb, int(width), int(height)
        self._client = pb.connect(pb.DIRECT)
        for shape in world_shapes(world):
            if shape.group == "walls":  # low kerbs, so the walls do not hide the room
                scale = np.array([*shape.scale[:2], WALL_HEIGHT])
                position = np.array([*shape.position[:2], WALL_HEIGHT / 2])
                shape = dataclasses.replace(shape, scale=scale, position=position)
            self._body(shape)
        self._drone = self._body(drone_shape(drone_radius))
        self._goal = self._body(goal_shape((0.0, 0.0, -10.0), arrival_radius))
        self._trail_shape = pb.createVisualShape(pb.GEOM_SPHERE, radius=0.07,
                                                 rgbaColor=TRAIL_RGBA,
                                                 physicsClientId=self._client)
        self._trail: list[int] = []
        self._frames = 0
        self._view = pb.computeViewMatrix(list(eye), list(target), [0.0, 0.0, 1.0])
        self._projection = pb.computeProjectionMatrixFOV(55.0, self.width / self.height, 0.1,
                                                         60.0)

    def _body(self, shape: Shape) -> int:
        pb, c = self._pb, self._client
        if shape.kind == "cube":
            visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(shape.scale / 2).tolist(),
                                          rgbaColor=shape.rgba, physicsClientId=c)
        elif shape.kind == "cylinder":
            visual = pb.createVisualShape(pb.GEOM_CYLINDER, radius=float(shape.scale[0] / 2),
                                          length=float(shape.scale[2]), rgbaColor=shape.rgba,
                                          physicsClientId=c)
        else:
            visual = pb.createVisualShape(pb.GEOM_SPHERE, radius=float(shape.scale[0] / 2),
                                          rgbaColor=shape.rgba, physicsClientId=c)
        return pb.createMultiBody(0, -1, visual, basePosition=shape.position.tolist(),
                                  baseOrientation=shape.quaternion.tolist(), physicsClientId=c)

    def reset_trail(self) -> None:
        for body in self._trail:
            self._pb.removeBody(body, physicsClientId=self._client)
        self._trail, self._frames = [], 0

    def frame(self, position, quaternion, goal) -> np.ndarray:
        pb, c = self._pb, self._client
        position = [float(v) for v in position]
        pb.resetBasePositionAndOrientation(self._drone, position, [float(v) for v in quaternion],
                                           physicsClientId=c)
        pb.resetBasePositionAndOrientation(self._goal, [float(v) for v in goal], [0, 0, 0, 1],
                                           physicsClientId=c)
        if self._frames % TRAIL_EVERY == 0:
            self._trail.append(pb.createMultiBody(0, -1, self._trail_shape,
                                                  basePosition=position, physicsClientId=c))
        self._frames += 1
        _, _, rgba, _, _ = pb.getCameraImage(self.width, self.height, self._view,
                                             self._projection, renderer=pb.ER_TINY_RENDERER,
                                             physicsClientId=c)
        return np.asarray(rgba, np.uint8).reshape(self.height, self.width, 4)[..., :3].copy()

    def close(self) -> None:
        if self._client is not None:
            self._pb.disconnect(physicsClientId=self._client)
            self._client = None

    def __enter__(self) -> SceneRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
