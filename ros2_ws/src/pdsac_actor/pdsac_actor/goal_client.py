"""Send one goal to the navigator's NavigateToPoint action and wait for its result.

    ros2 run pdsac_actor send_goal X Y Z [--action /hydrone/navigate_to_point] [--frame odom]
        [--timeout 300] [--quiet]
    (the real ros2cli's `ros2 action send_goal` does the same; ros2lite has no action verb)

Prints the feedback (distance left, time flown) about once a second unless --quiet, then one
line: `outcome: arrived (distance 0.84 m, 17.8 s flown): <message>`. Exit status 0 when the
drone arrived, 1 for any other outcome, 2 for bad arguments, no action server or a timeout.

Library API: GoalClient(node, action_name) with .send(xyz, frame="odom", timeout,
on_feedback=None, spin=...) -> GoalOutcome(outcome, message, distance, time_flown), or
GoalError; .cancel_active(); OUTCOME_NAMES.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import NamedTuple

OUTCOME_NAMES = {1: "arrived", 2: "collision", 3: "timeout", 4: "aborted", 5: "canceled"}


class GoalError(Exception):
    """No server, refused goal or no result in time (one line)."""


class GoalOutcome(NamedTuple):
    outcome: str
    message: str
    distance: float
    time_flown: float


class GoalClient:
    """An ActionClient for NavigateToPoint, spun by the caller's executor (spin(timeout_s))."""

    def __init__(self, node, action_name: str = "navigate_to_point") -> None:
        from hydrone_msgs.action import NavigateToPoint
        from rclpy.action import ActionClient

        self.node, self.action_name = node, action_name
        self._type = NavigateToPoint
        self.client = ActionClient(node, NavigateToPoint, action_name)
        self._handle = None

    def _wait(self, spin, future, timeout: float, what: str):
        deadline = time.monotonic() + timeout
        while not future.done():
            if time.monotonic() > deadline:
                raise GoalError(f"no {what} from {self.action_name} within {timeout:g} s")
            spin(0.05)
        return future.result()

    def send(self, xyz, spin, frame: str = "odom", timeout: float = 300.0,
             server_timeout: float = 20.0, on_feedback=None) -> GoalOutcome:
        deadline = time.monotonic() + server_timeout
        while not self.client.server_is_ready():
            if time.monotonic() > deadline:
                raise GoalError(f"no action server {self.action_name} within "
                                f"{server_timeout:g} s")
            spin(0.05)
        goal = self._type.Goal()
        goal.target.header.frame_id = frame
        goal.target.point.x, goal.target.point.y, goal.target.point.z = (float(v) for v in xyz)
        callback = (lambda msg: on_feedback(msg.feedback)) if on_feedback else None
        handle = self._wait(spin, self.client.send_goal_async(goal, feedback_callback=callback),
                            server_timeout, "goal response")
        if not handle.accepted:
            raise GoalError(f"{self.action_name} rejected the goal {list(xyz)} (see the "
                            "navigator's log)")
        self._handle = handle
        response = self._wait(spin, handle.get_result_async(), timeout, "result")
        self._handle = None
        r = response.result
        return GoalOutcome(OUTCOME_NAMES.get(r.outcome, f"unknown ({r.outcome})"), r.message,
                           float(r.distance), float(r.time_flown))

    def cancel_active(self, spin, timeout: float = 5.0) -> None:
        if self._handle is not None:
            self._wait(spin, self._handle.cancel_goal_async(), timeout, "cancel response")


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.utilities import remove_ros_args

    argv = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser(prog="send_goal", description=__doc__.split("\n")[0])
    parser.add_argument("x", type=float)
    parser.add_argument("y", type=float)
    parser.add_argument("z", type=float)
    parser.add_argument("--action", default="/hydrone/navigate_to_point",
                        help="action name (default /hydrone/navigate_to_point)")
    parser.add_argument("--frame", default="odom", help="frame of the point (default odom)")
    parser.add_argument("--timeout", type=float, default=300.0, help="s to wait for the result")
    parser.add_argument("--quiet", action="store_true", help="no feedback lines")
    try:
        args = parser.parse_args(remove_ros_args(argv)[1:])
    except SystemExit as exit_:
        return 2 if exit_.code else 0
    from rclpy.signals import SignalHandlerOptions

    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)  # Ctrl-C: cancel
    node = rclpy.create_node("send_goal")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    client = GoalClient(node, args.action)
    last = [0.0]

    def feedback(fb) -> None:
        if not args.quiet and time.monotonic() - last[0] >= 1.0:
            last[0] = time.monotonic()
            print(f"distance left {fb.distance_left:.2f} m, {fb.time_flown:.1f} s flown",
                  flush=True)

    def spin(timeout_s: float) -> None:
        executor.spin_once(timeout_sec=timeout_s)

    status = 2
    try:
        out = client.send((args.x, args.y, args.z), spin, args.frame, args.timeout,
                          on_feedback=feedback)
        print(f"outcome: {out.outcome} (distance {out.distance:.2f} m, {out.time_flown:.1f} s "
              f"flown): {out.message}")
        status = 0 if out.outcome == "arrived" else 1
    except GoalError as err:
        print(f"send_goal: {err}", file=sys.stderr)
    except KeyboardInterrupt:
        client.cancel_active(spin)
        print("send_goal: interrupted, goal canceled", file=sys.stderr)
        status = 130
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())
