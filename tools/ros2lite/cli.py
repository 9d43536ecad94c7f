"""`ros2 COMMAND VERB ...`: argument parsing and error handling shared by every command.

Each command module (run, pkg, topic, node, interface) registers its argparse sub-parser and
verb functions; only the chosen verb imports rclpy, so `ros2 --help`, `ros2 run` and
`ros2 interface show` start fast. A verb returns an exit code or raises CliError (or the
LookupError/ValueError of ament/convert) with a one-line message: printed to stderr, exit 1,
as ros2cli does. Usage errors print one line and exit 2. Ctrl-C exits quietly with 2, as
ros2cli's `rc = signal.SIGINT`.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys

DESCRIPTION = (
    "ros2 is an extensible command-line tool for ROS 2.\n\n"
    "This is ros2lite, the subset of ros2cli installed by this project because no ros2cli\n"
    "exists for its pip-installed ROS 2; a real ros2cli, where installed, is always used\n"
    "instead."
)


class CliError(RuntimeError):
    """A user-facing failure: its message is printed as one line, exit code 1."""


class ArgumentParser(argparse.ArgumentParser):
    """argparse, but errors are one line (no usage dump), still exit code 2."""

    def error(self, message: str):
        unknown = re.match(r"argument (COMMAND|VERB): invalid choice: '(.*)' \(choose from (.*)\)",
                           message)
        if unknown:
            what, name, choices = unknown.groups()
            message = (f"unknown {what.lower()} '{name}'; ros2lite supports: "
                       f"{choices.replace(chr(39), '')} (a real ros2cli has more)")
        else:
            message += f" (see '{self.prog} --help')"
        self.exit(2, f"{self.prog}: error: {message}\n")


def add_verbs(subparsers, command: str, help_text: str):
    """A command parser whose verbs are added with .add_parser on the returned object."""
    parser = subparsers.add_parser(command, help=help_text, description=help_text,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.set_defaults(help_parser=parser)
    verbs = parser.add_subparsers(title="Commands", dest="verb", metavar="VERB",
                                  parser_class=ArgumentParser)
    return verbs


DEFAULT_SPIN_TIME = 0.5  # ros2cli's DirectNode default


def add_graph_arguments(parser) -> None:
    """Options of every verb that looks at the ROS graph."""
    parser.add_argument("--spin-time", type=float, default=DEFAULT_SPIN_TIME,
                        help="Spin time in seconds to wait for discovery "
                             f"(default: {DEFAULT_SPIN_TIME}, then until the graph is stable)")
    parser.add_argument("--no-daemon", action="store_true",
                        help="Accepted for compatibility: ros2lite never uses a daemon")
    parser.add_argument("--use-sim-time", action="store_true",
                        help="Enable ROS simulation time")


def build_parser() -> ArgumentParser:
    from ros2lite import interface, node, pkg, run, topic

    parser = ArgumentParser(prog="ros2", description=DESCRIPTION,
                            formatter_class=argparse.RawDescriptionHelpFormatter,
                            epilog="Call `ros2 <command> -h` for more detailed usage.")
    parser.add_argument("--use-python-default-buffering", action="store_true",
                        help="Do not force line buffering of stdout")
    commands = parser.add_subparsers(title="Commands", dest="command", metavar="COMMAND",
                                     parser_class=ArgumentParser)
    for module in (interface, node, pkg, run, topic):
        module.add_command(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not args.use_python_default_buffering:
        sys.stdout.reconfigure(line_buffering=True)
    verb = getattr(args, "main", None)
    if verb is None:  # `ros2` or `ros2 topic` alone: the list of what there is
        getattr(args, "help_parser", parser).print_help()
        return 0
    try:
        return verb(args) or 0
    except KeyboardInterrupt:
        return int(signal.SIGINT)
    except BrokenPipeError:  # `ros2 topic echo ... | head`: the reader is gone, stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (CliError, LookupError, ValueError) as error:
        print(str(error).strip() or type(error).__name__, file=sys.stderr)
        return 1
