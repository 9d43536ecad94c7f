"""`ros2 run PKG EXECUTABLE [args...]`: runs <prefix>/lib/PKG/EXECUTABLE from the ament index."""

from __future__ import annotations

import argparse
import os
import shlex

from ros2lite import ament
from ros2lite.cli import CliError


def add_command(commands) -> None:
    parser = commands.add_parser("run", help="Run a package specific executable",
                                 description="Run a package specific executable")
    parser.add_argument("--prefix", metavar="PREFIX",
                        help="Prefix command, which should go before the executable. "
                             "Command must be wrapped in quotes if it contains spaces "
                             "(e.g. --prefix 'gdb -ex run --args').")
    parser.add_argument("package_name", help="Name of the ROS package")
    parser.add_argument("executable_name", help="Name of the executable")
    parser.add_argument("argv", nargs=argparse.REMAINDER,
                        help="Pass arbitrary arguments to the executable")
    parser.set_defaults(main=main)


def main(args) -> int:
    path = ament.executable_path(args.package_name, args.executable_name)
    if path is None:
        raise CliError("No executable found")
    command = shlex.split(args.prefix) if args.prefix else []
    command += [path, *args.argv]
    # exec, not a child process: Ctrl-C, SIGTERM and any other signal reach the executable
    # directly (no forwarding, no second SIGINT from the terminal) and its exit status is ours.
    try:
        os.execvp(command[0], command)
    except OSError as error:
        raise CliError(f"Cannot run '{command[0]}': {error.strerror}") from None
