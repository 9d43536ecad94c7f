"""ROS-free cores of ros2lite: message <-> YAML/CSV, YAML -> message, hz statistics, QoS keys."""

from __future__ import annotations

import array
import math

import numpy as np
import pytest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header

from ros2lite import qos
from ros2lite.convert import FieldError, message_to_csv, message_to_yaml, set_message_fields
from ros2lite.rate import RateWindow
from ros2lite.test.ros2lite_test_nodes import scan_ranges


def f32(x: float) -> float:
    """What a float32 field reads back as after a trip through DDS."""
    return float(np.float32(x))


def make_scan() -> LaserScan:
    msg = LaserScan()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 500
    msg.header.frame_id = "base_link"
    msg.angle_min, msg.angle_max = f32(-math.pi), f32(math.pi)  # as received (float32)
    msg.range_min, msg.range_max = 0.5, 10.0
    msg.ranges = scan_ranges()
    return msg


def test_laser_scan_yaml_is_what_ros2_topic_echo_prints():
    text = message_to_yaml(make_scan())
    ranges = "".join(f"- {'.inf' if math.isinf(r) else repr(r)}\n" for r in scan_ranges())
    assert text == (
        "header:\n  stamp:\n    sec: 12\n    nanosec: 500\n  frame_id: base_link\n"
        f"angle_min: {f32(-math.pi)!r}\nangle_max: {f32(math.pi)!r}\n"
        "angle_increment: 0.0\ntime_increment: 0.0\nscan_time: 0.0\n"
        f"range_min: 0.5\nrange_max: 10.0\nranges:\n{ranges}intensities: []\n")
    assert text.count("- .inf\n") == 2


def test_flow_style_flows_only_the_sequences():
    text = message_to_yaml(make_scan(), flow_style=True)
    assert text.startswith("header:\n  stamp:\n    sec: 12\n")
    assert "ranges: [1.0, 1.25, 1.5, .inf, 2.0, " in text
    assert text.endswith("intensities: []\n")


def test_no_arr_and_no_str_placeholders():
    text = message_to_yaml(make_scan(), no_arr=True, no_str=True)
    assert "ranges: '<sequence type: float, length: 23>'\n" in text
    assert "intensities: '<sequence type: float, length: 0>'\n" in text
    assert "frame_id: '<string length: <9>>'\n" in text
    odom = message_to_yaml(Odometry(), no_arr=True)
    assert "covariance: '<array type: double[36]>'" in odom


def test_truncation_and_fixed_size_numpy_arrays():
    odom = Odometry()
    odom.pose.covariance[0] = 0.25
    text = message_to_yaml(odom, truncate_length=2)
    # numpy float64[36] comes out as plain floats, cut after 2 with a '...' item.
    assert "  covariance:\n  - 0.25\n  - 0.0\n  - '...'\ntwist:\n" in text
    assert "  pose:\n    position:\n      x: 0.0\n" in text


def test_csv_flattens_all_fields():
    twist = Twist()
    twist.linear.x, twist.angular.z = 0.25, -0.1
    assert message_to_csv(twist) == "0.25,0.0,0.0,0.0,0.0,-0.1"
    scan = make_scan()
    assert message_to_csv(scan, truncate_length=2).split(",")[-4:] == ["1.0", "1.25", "...", ""]


def test_set_message_fields_nested_arrays_and_stamps():
    scan = LaserScan()
    setters = set_message_fields(
        scan, {"header": "auto", "ranges": [1, 2.5, float("inf")], "range_max": 10},
        expand_header_auto=True)
    assert isinstance(scan.ranges, array.array) and list(scan.ranges) == [1.0, 2.5, math.inf]
    assert scan.range_max == 10.0
    assert len(setters) == 1
    stamp = Header().stamp
    stamp.sec = 42
    setters[0](stamp)
    assert scan.header.stamp.sec == 42

    odom = Odometry()
    set_message_fields(odom, {"pose": {"pose": {"position": {"x": 1.5}},
                                       "covariance": [0.5] * 36},
                              "child_frame_id": "base_link"})
    assert odom.pose.pose.position.x == 1.5 and odom.child_frame_id == "base_link"
    assert odom.pose.covariance.dtype == np.float64 and odom.pose.covariance[35] == 0.5

    header = Header()
    setters = set_message_fields(header, {"stamp": "now"}, expand_time_now=True)
    assert len(setters) == 1


@pytest.mark.parametrize(("values", "error"), [
    ({"linear": {"q": 1.0}}, "Vector3 has no field 'linear.q' (its fields: x, y, z)"),
    ({"linar": {}}, "Twist has no field 'linar' (its fields: linear, angular)"),
    ({"linear": {"x": "fast"}}, "invalid value 'fast' for field 'linear.x' (double)"),
    ({"linear": 3}, "expected a dictionary of Vector3 fields for 'linear', got int 3"),
])
def test_set_message_fields_errors_name_the_field(values, error):
    with pytest.raises(FieldError) as raised:
        set_message_fields(Twist(), values)
    assert error in str(raised.value)
    assert "\n" not in str(raised.value)


def test_rate_window_reports_like_ros2_topic_hz():
    window = RateWindow(window=10000)
    reports = []
    for i in range(61):  # 20 Hz for 3 s, with alternating 40/60 ms intervals
        window.add(1_000_000_000 + i * 50_000_000 + (10_000_000 if i % 2 else 0))
        report = window.report()
        if report:
            reports.append(report)
    # The first report is skipped (it would cover less than a second), then one a second of
    # message time: at t = 2.06 s (21 intervals) and 3.06 s (41 intervals over 2.06 s).
    assert len(reports) == 2
    assert reports[-1] == ("average rate: 19.903\n\tmin: 0.040s max: 0.060s "
                           "std dev: 0.01000s window: 41")
    assert window.add(0) == "time has reset, resetting counters"


def test_rate_window_slides():
    window = RateWindow(window=5)
    for i in range(100):
        window.add(1_000_000_000 + i * 100_000_000)
    assert len(window.intervals) == 5


def test_qos_choices_are_rclpy_short_keys():
    from rclpy.qos import (
        QoSDurabilityPolicy,
        QoSHistoryPolicy,
        QoSLivelinessPolicy,
        QoSPresetProfiles,
        QoSReliabilityPolicy,
    )

    assert qos.PRESETS == QoSPresetProfiles.short_keys()
    assert qos.RELIABILITY == QoSReliabilityPolicy.short_keys()
    assert qos.DURABILITY == QoSDurabilityPolicy.short_keys()
    assert qos.HISTORY == QoSHistoryPolicy.short_keys()
    assert qos.LIVELINESS == QoSLivelinessPolicy.short_keys()
