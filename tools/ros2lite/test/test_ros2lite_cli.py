"""`ros2` without a ROS graph: help, bad input, interface show, pkg, run (via a temp prefix)."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import textwrap

import pytest

from ros2lite.test.ros2lite_helpers import ros2, ros2_command, tool_env

SUPPORTED = ("interface", "node", "pkg", "run", "topic")


def test_help_lists_the_commands():
    result = ros2("--help")
    assert result.returncode == 0
    assert "ros2 is an extensible command-line tool for ROS 2." in result.stdout
    for command in SUPPORTED:
        assert f"    {command} " in result.stdout
    topic = ros2("topic", "--help")
    assert topic.returncode == 0
    for verb in ("list", "info", "echo", "hz", "pub"):
        assert f"    {verb} " in topic.stdout
    echo = ros2("topic", "echo", "--help")
    for option in ("--once", "--field", "--no-arr", "--qos-reliability", "--qos-durability"):
        assert option in echo.stdout


@pytest.mark.parametrize(("args", "expected"), [
    (("bag", "record"), "ros2: error: unknown command 'bag'; ros2lite supports: "
                        "interface, node, pkg, run, topic (a real ros2cli has more)"),
    (("topic", "bw", "/x"), "ros2 topic: error: unknown verb 'bw'; ros2lite supports: "
                            "list, info, type, echo, hz, pub (a real ros2cli has more)"),
    (("topic", "echo"), "ros2 topic echo: error: the following arguments are required: "
                        "topic_name (see 'ros2 topic echo --help')"),
])
def test_usage_errors_are_one_line_exit_2(args, expected):
    result = ros2(*args)
    assert result.returncode == 2
    assert result.stderr == expected + "\n"
    assert result.stdout == ""


@pytest.mark.parametrize(("args", "expected"), [
    (("interface", "show", "nosuch_msgs/msg/Thing"), "Unknown package 'nosuch_msgs'"),
    (("interface", "show", "sensor_msgs/msg/Thing"), "Could not find the interface '"),
    (("interface", "show", "LaserScan"), "Invalid name 'LaserScan': expected"),
    (("topic", "pub", "/x", "sensor_msgs/msg/Thing", "{}"),
     "The passed message type is invalid: 'sensor_msgs/msg/Thing' "
     "(package 'sensor_msgs' has no message 'Thing')"),
    (("topic", "echo", "/x", "nosuch_msgs/msg/Thing"),
     "The passed message type is invalid: 'nosuch_msgs/msg/Thing' "
     "(no Python package 'nosuch_msgs' with messages found)"),
    (("topic", "pub", "/x", "geometry_msgs/msg/Twist", "{linear: {w: 1}}"),
     "Failed to populate field: Vector3 has no field 'linear.w' (its fields: x, y, z)"),
    (("topic", "pub", "/x", "geometry_msgs/msg/Twist", "[1, 2]"),
     "The passed value needs to be a dictionary in YAML format"),
    (("topic", "echo", "/x", "sensor_msgs/msg/LaserScan", "--field", "header.nope"),
     "Invalid field 'header.nope': 'Header' object has no attribute 'nope'"),
    (("run", "nosuch_pkg", "thing"), "Package 'nosuch_pkg' not found"),
    (("pkg", "prefix", "nosuch_pkg"), "Package not found"),
])
def test_bad_input_is_one_line_exit_1(args, expected):
    result = ros2(*args)
    assert result.returncode == 1
    assert result.stderr.startswith(expected)
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr


def test_interface_show_laser_scan_expands_the_header():
    result = ros2("interface", "show", "sensor_msgs/msg/LaserScan")
    assert result.returncode == 0
    lines = result.stdout.splitlines()
    assert lines[0] == "# Single scan from a planar laser range-finder"
    header = lines.index("std_msgs/Header header # timestamp in the header is the acquisition "
                         "time of")
    # Nested types one tab deeper per level, their comments left out.
    assert lines[header + 1:header + 5] == ["\tbuiltin_interfaces/Time stamp", "\t\tint32 sec",
                                            "\t\tuint32 nanosec", "\tstring frame_id"]
    assert "float32 angle_min            # start angle of the scan [rad]" in lines
    assert "float32[] ranges             # range data [m]" in lines
    assert ros2("interface", "show", "sensor_msgs/LaserScan").stdout == result.stdout


def test_interface_show_hydrone_messages_and_service():
    batch = ros2("interface", "show", "hydrone_msgs/msg/TransitionBatch", "--no-comments")
    assert batch.returncode == 0
    assert batch.stdout.splitlines() == [
        "std_msgs/Header header", "\tbuiltin_interfaces/Time stamp", "\t\tint32 sec",
        "\t\tuint32 nanosec", "\tstring frame_id", "uint32 actor_id", "uint64 policy_version",
        "uint64 sequence", "uint32 batch_size", "uint32 obs_dim", "uint32 act_dim",
        "float32[] obs", "float32[] actions", "float32[] rewards", "float32[] next_obs",
        "uint8[] n_steps", "uint8[] terminated", "float32[] priorities", "uint64 auth_nonce",
        "uint64 actor_session", "uint8[] signature"]
    with_comments = ros2("interface", "show", "hydrone_msgs/msg/TransitionBatch").stdout
    assert "float32[] obs                 # N*D, observation at time t" in with_comments

    reset = ros2("interface", "show", "hydrone_msgs/srv/ResetSim", "--no-comments").stdout
    request, response = reset.split("---\n")
    assert "geometry_msgs/Pose start\n\tPoint position\n\t\tfloat64 x\n" in request
    assert "bool use_seed\nint64 seed\n" in request
    assert response.startswith("bool success\nstring message\n")
    assert response.endswith("builtin_interfaces/Time stamp\n\tint32 sec\n\tuint32 nanosec\n")


def test_interface_list_and_package():
    listing = ros2("interface", "list").stdout.splitlines()
    assert listing[0] == "Messages:"
    assert "    sensor_msgs/msg/LaserScan" in listing
    assert "Services:" in listing and "    hydrone_msgs/srv/ResetSim" in listing
    package = ros2("interface", "package", "hydrone_msgs").stdout.splitlines()
    assert "hydrone_msgs/msg/TransitionBatch" in package
    assert "hydrone_msgs/srv/ResetSim" in package
    assert all(name.startswith("hydrone_msgs/") for name in package)


@pytest.fixture
def demo_prefix(tmp_path):
    """An install prefix with an ament index entry for demo_pkg and an executable in lib/."""
    index = tmp_path / "share" / "ament_index" / "resource_index" / "packages"
    index.mkdir(parents=True)
    (index / "demo_pkg").write_text("")
    lib = tmp_path / "lib" / "demo_pkg"
    lib.mkdir(parents=True)
    script = lib / "echo_args"
    script.write_text(textwrap.dedent("""\
        #!/usr/bin/env python3
        import signal, sys, time
        def on_sigint(signum, frame):
            print("got SIGINT", flush=True)
            sys.exit(7)
        signal.signal(signal.SIGINT, on_sigint)
        print("args:", sys.argv[1:], flush=True)
        if "--wait" in sys.argv:
            time.sleep(60)
        sys.exit(int(sys.argv[1]) if sys.argv[1:] and sys.argv[1].isdigit() else 0)
        """))
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    (lib / "not_executable").write_text("")
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = os.pathsep.join([str(tmp_path), env.get("AMENT_PREFIX_PATH", "")])
    return tmp_path, env


def test_run_passes_args_and_exit_code(demo_prefix):
    prefix, env = demo_prefix
    result = ros2("run", "demo_pkg", "echo_args", "3", "--flag", "--ros-args", "-p", "x:=1",
                  env=env)
    assert result.stdout == "args: ['3', '--flag', '--ros-args', '-p', 'x:=1']\n"
    assert result.returncode == 3
    missing = ros2("run", "demo_pkg", "not_executable", env=env)
    assert (missing.returncode, missing.stderr) == (1, "No executable found\n")


def test_run_delivers_sigint_to_the_executable(demo_prefix, procs):
    prefix, env = demo_prefix
    proc = procs.start(ros2_command("run", "demo_pkg", "echo_args", "--wait"), env=tool_env(env))
    assert proc.stdout.readline() == "args: ['--wait']\n"
    os.kill(proc.pid, signal.SIGINT)  # the `ros2 run` process only, not its process group
    assert proc.wait(timeout=10) == 7
    assert proc.stdout.read() == "got SIGINT\n"


def test_pkg_verbs(demo_prefix):
    prefix, env = demo_prefix
    assert ros2("pkg", "prefix", "demo_pkg", env=env).stdout == f"{prefix}\n"
    assert ros2("pkg", "prefix", "--share", "demo_pkg", env=env).stdout == \
        f"{prefix}/share/demo_pkg\n"
    assert ros2("pkg", "executables", "demo_pkg", env=env).stdout == "demo_pkg echo_args\n"
    assert ros2("pkg", "executables", "demo_pkg", "--full-path", env=env).stdout == \
        f"{prefix}/lib/demo_pkg/echo_args\n"
    packages = ros2("pkg", "list", env=env).stdout.splitlines()
    assert "demo_pkg" in packages and "sensor_msgs" in packages and "hydrone_msgs" in packages
    assert packages == sorted(packages)


def test_graph_free_verbs_do_not_load_rclpy():
    """help, interface, pkg and run must start fast: rclpy is only imported by graph verbs."""
    code = ("import sys\nfrom ros2lite.cli import main\n"
            "main(['interface', 'show', 'std_msgs/msg/Header'])\n"
            "main(['pkg', 'prefix', 'std_msgs'])\nmain(['topic'])\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'rclpy'))\n")
    result = subprocess.run([sys.executable, "-c", code], env=tool_env(), capture_output=True,
                            text=True, timeout=30)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[-1] == "[]"
