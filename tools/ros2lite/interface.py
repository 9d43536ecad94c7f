"""`ros2 interface show TYPE | list | package PKG`, from the .msg/.srv/.action files.

show prints the interface file as written (comments included) and, below each field of a
nested type, that type's definition indented by one tab per level (nested comments left out
unless --all-comments), as ros2cli's ros2interface does. Lines are parsed with rosidl_adapter.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator

from ros2lite import ament
from ros2lite.cli import add_verbs

SEPARATOR = "---"  # between request/response (srv) and goal/result/feedback (action)


def add_command(commands) -> None:
    verbs = add_verbs(commands, "interface", "Show information about ROS interfaces")
    parser = verbs.add_parser("show", help="Output the interface definition")
    comments = parser.add_mutually_exclusive_group()
    comments.add_argument("--all-comments", action="store_true",
                          help="Show all comments, including for nested interface definitions")
    comments.add_argument("--no-comments", action="store_true",
                          help="Show no comments or whitespace")
    parser.add_argument("type", action=_ReadStdinPipe,
                        help="Show an interface definition (e.g. 'std_msgs/msg/String'). "
                             "Passing '-' reads the argument from stdin (e.g. "
                             "'ros2 topic type /chatter | ros2 interface show -').")
    parser.set_defaults(main=show)

    parser = verbs.add_parser("list", help="List all interface types available")
    only = parser.add_mutually_exclusive_group()
    only.add_argument("-m", "--only-msgs", action="store_true", help="Print out only the messages")
    only.add_argument("-s", "--only-srvs", action="store_true", help="Print out only the services")
    only.add_argument("-a", "--only-actions", action="store_true",
                      help="Print out only the actions")
    parser.set_defaults(main=list_interfaces)

    parser = verbs.add_parser("package", help="Output a list of available interface types "
                                              "within one package")
    parser.add_argument("package_name", help="Name of the ROS package")
    parser.set_defaults(main=package)


class _ReadStdinPipe(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        if values == "-":
            if sys.stdin.isatty():
                parser.error("expected stdin pipe")
            values = sys.stdin.readline().strip()
        if not values:
            parser.error("the passed value is empty")
        setattr(namespace, self.dest, values)


class _Line:
    """One line of an interface file, with what rosidl_adapter makes of it."""

    def __init__(self, package: str, name: str, text: str) -> None:
        from rosidl_adapter.parser import parse_message_string

        self.text = text
        self.comment_only = text.lstrip().startswith("#")
        spec = None
        if text != SEPARATOR and not self.comment_only:
            spec = parse_message_string(package, name, text)
        self.field = spec.fields[0] if spec and spec.fields else None
        members = (spec.fields + spec.constants) if spec else []
        self.trailing_comment = next(
            (m.annotations["comment"][0] for m in members if m.annotations.get("comment")), None)

    def without_comment(self) -> str:
        if self.trailing_comment is None:
            return self.text
        comment_at = self.text.rfind(self.trailing_comment)
        return self.text[:self.text.rfind("#", 0, comment_at)].rstrip()

    @property
    def nested_type(self) -> str | None:
        """'pkg/msg/Name' of a field of message type (arrays included), else None."""
        if self.field is None or "/" not in str(self.field.type):
            return None
        type_text = str(self.field.type)
        if self.field.type.is_array:
            type_text = type_text[:type_text.find("[")]
        return type_text.replace("/", "/msg/")


def _lines(type_name: str) -> Iterator[_Line]:
    path = ament.interface_file(type_name)
    package = type_name.strip("/").split("/")[0]
    name = type_name.strip("/").split("/")[-1]
    with open(path, encoding="utf-8") as file:
        for text in file:
            yield _Line(package, name, text.rstrip())


def interface_text(type_name: str, show_comments=True, show_nested_comments=False,
                   indent=0) -> Iterator[str]:
    """The lines `ros2 interface show` prints for type_name."""
    for line in _lines(type_name):
        text = line.text
        if not show_comments:
            if not text.strip() or line.comment_only:
                continue
            text = line.without_comment()
        yield "\t" * indent + text if text else ""
        if line.nested_type:
            yield from interface_text(line.nested_type, show_nested_comments,
                                      show_nested_comments, indent + 1)


def show(args) -> int:
    lines = interface_text(args.type, show_comments=args.all_comments or not args.no_comments,
                           show_nested_comments=args.all_comments)
    for text in lines:
        print(text)
    return 0


def list_interfaces(args) -> int:
    names = ament.interface_names()
    sections = [("Messages", "msg", args.only_msgs), ("Services", "srv", args.only_srvs),
                ("Actions", "action", args.only_actions)]
    only_one = args.only_msgs or args.only_srvs or args.only_actions
    for title, kind, chosen in sections:
        if only_one and not chosen:
            continue
        print(f"{title}:")
        for name in names[kind]:
            print(f"    {name}")
    return 0


def package(args) -> int:
    names = ament.interface_names(args.package_name)
    for kind in ament.INTERFACE_KINDS:
        for name in names[kind]:
            print(name)
    return 0
