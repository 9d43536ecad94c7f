"""Small live nodes for the ros2lite tests, run as subprocesses on the test's own domain.

  scan_pub [--rate HZ] [--qos sensor|reliable|latched] [--node NAME] [--count N]
      LaserScan on /hydrone/scan, frame base_link, 23 ranges (beams 3 and 17 = +inf);
      with --count, N scans only (then it stays up, so that latched ones can be fetched).
  twist_sub [--node NAME]
      Prints "received linear.x=<x> angular.z=<z>" for each Twist on /hydrone/cmd_vel.
"""

from __future__ import annotations

import argparse
import math

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSDurabilityPolicy, QoSProfile, QoSReliabilityPolicy, qos_profile_sensor_data

N_BEAMS = 23
INF_BEAMS = (3, 17)


def scan_ranges() -> list[float]:
    """1.0, 1.25, 1.5, ... m with +inf (no return) at INF_BEAMS."""
    return [math.inf if i in INF_BEAMS else 1.0 + 0.25 * i for i in range(N_BEAMS)]


def qos_profile(name: str) -> QoSProfile:
    if name == "sensor":
        return qos_profile_sensor_data
    durability = (QoSDurabilityPolicy.TRANSIENT_LOCAL if name == "latched"
                  else QoSDurabilityPolicy.VOLATILE)
    return QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE, durability=durability)


def scan_pub(args) -> None:
    from sensor_msgs.msg import LaserScan

    node = rclpy.create_node(args.node)
    publisher = node.create_publisher(LaserScan, "/hydrone/scan", qos_profile(args.qos))
    msg = LaserScan()
    msg.header.frame_id = "base_link"
    msg.angle_min, msg.angle_max = -math.pi, math.pi
    msg.angle_increment = 2 * math.pi / N_BEAMS
    msg.scan_time = 1.0 / args.rate
    msg.range_min, msg.range_max = 0.5, 10.0
    msg.ranges = scan_ranges()

    sent = 0

    def publish() -> None:
        nonlocal sent
        if args.count and sent >= args.count:
            return
        msg.header.stamp = node.get_clock().now().to_msg()
        publisher.publish(msg)
        sent += 1

    node.create_timer(1.0 / args.rate, publish)
    print("publishing", flush=True)
    rclpy.spin(node)


def twist_sub(args) -> None:
    from geometry_msgs.msg import Twist

    node = rclpy.create_node(args.node)

    def on_twist(msg) -> None:
        print(f"received linear.x={msg.linear.x} angular.z={msg.angular.z}", flush=True)

    node.create_subscription(Twist, "/hydrone/cmd_vel", on_twist, 10)
    print("subscribed", flush=True)
    rclpy.spin(node)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("role", choices=["scan_pub", "twist_sub"])
    parser.add_argument("--rate", type=float, default=20.0)
    parser.add_argument("--qos", choices=["sensor", "reliable", "latched"], default="sensor")
    parser.add_argument("--node", default="ros2lite_test_node")
    parser.add_argument("--count", type=int, default=0, help="0: publish forever")
    args = parser.parse_args()
    rclpy.init()
    try:
        {"scan_pub": scan_pub, "twist_sub": twist_sub}[args.role](args)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
