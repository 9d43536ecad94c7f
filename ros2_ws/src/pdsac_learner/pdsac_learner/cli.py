"""The two command lines every pdsac_learner tool takes (evaluate, export, ...): plain
`--name value` flags, or `--ros-args -p name:=value [--params-file F]` read by a short-lived
rclpy node that declares each parameter with a descriptor, as `ros2 run` users expect.

    ros_params(argv, node_name, defaults, docs, error) -> dict
    run_main(argv, prog, run, from_ros_args, from_cli, error) -> exit status

`error` is the tool's exception type for a bad input: it is raised with one line, and
run_main prints it as `prog: line` and returns 2 (130 on Ctrl-C), never a traceback.
"""

from __future__ import annotations

import sys


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split())


def ros_params(argv: list[str], node_name: str, defaults: dict, docs: dict,
               error: type[Exception]) -> dict:
    """The parameters in defaults (name -> default, whose type they take), overridden by
    argv's -p / --params-file; unknown names and bad values raise error."""
    import rclpy
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.exceptions import ParameterException

    for i, arg in enumerate(argv[:-1]):  # rclpy ignores overrides of undeclared parameters
        if arg in ("-p", "--param"):
            name = argv[i + 1].partition(":=")[0]
            if name not in defaults:
                raise error(f"unknown parameter {name!r} (parameters: {', '.join(defaults)})")
    context = rclpy.context.Context()
    try:
        rclpy.init(args=argv, context=context)
    except Exception as err:  # rclpy's RCLInvalidROSArgsError is in a private module
        raise error(f"bad ROS arguments: {_one_line(err).split(', at /')[0]}") from None
    try:
        node = rclpy.create_node(node_name, context=context)
        params = {}
        for name, default in defaults.items():
            descriptor = ParameterDescriptor(description=docs.get(name, name), read_only=True)
            try:
                params[name] = node.declare_parameter(name, default, descriptor).value
            except ParameterException as err:
                raise error(f"parameter {name}: {_one_line(err)}") from None
        node.destroy_node()
    finally:
        context.try_shutdown()
    return params


def run_main(argv: list[str], prog: str, run, from_ros_args, from_cli,
             error: type[Exception]) -> int:
    """run(params) with params from --ros-args (from_ros_args(argv)) or the plain flags
    (from_cli(argv[1:])); bad input is one line on stderr and exit 2."""
    try:
        if "--ros-args" in argv:
            from rclpy.utilities import remove_ros_args

            extra = remove_ros_args(argv)[1:]
            if extra:
                raise error(f"unexpected arguments {extra}; use --ros-args -p name:=value "
                            "(or the plain --name value CLI)")
            params = from_ros_args(argv)
        else:
            params = from_cli(argv[1:])
        return run(params)
    except error as err:
        print(f"{prog}: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
