"""`ros2 pkg list | prefix PKG | executables [PKG]`: what the ament index knows."""

from __future__ import annotations

import os

from ros2lite import ament
from ros2lite.cli import add_verbs


def add_command(commands) -> None:
    verbs = add_verbs(commands, "pkg", "Various package related sub-commands")
    parser = verbs.add_parser("list", help="Output a list of available packages")
    parser.set_defaults(main=list_packages)

    parser = verbs.add_parser("prefix", help="Output the prefix path of a package")
    parser.add_argument("package_name", help="The package name")
    parser.add_argument("--share", action="store_true",
                        help="Show share directory for the package")
    parser.set_defaults(main=prefix)

    parser = verbs.add_parser("executables", help="Output a list of package specific executables")
    parser.add_argument("package_name", nargs="?", help="The package name")
    parser.add_argument("--full-path", action="store_true",
                        help="Show the full path of each executable")
    parser.set_defaults(main=executables)


def list_packages(args) -> int:
    for name in ament.package_names():
        print(name)
    return 0


def prefix(args) -> int:
    try:
        path = ament.package_prefix(args.package_name)
    except ament.PackageNotFound:
        raise LookupError("Package not found") from None
    print(os.path.join(path, "share", args.package_name) if args.share else path)
    return 0


def executables(args) -> int:
    packages = [args.package_name] if args.package_name else ament.package_names()
    for package in packages:
        for path in ament.executable_paths(package):
            print(path if args.full_path else f"{package} {os.path.basename(path)}")
    return 0
