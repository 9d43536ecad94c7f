"""The ament index (AMENT_PREFIX_PATH): packages, their executables, interfaces and types.

ROS-free (no rclpy): what `ros2 run`, `ros2 pkg` and `ros2 interface` need, plus importing a
message class from a type name. Errors are LookupError/ValueError with a one-line message.
"""

from __future__ import annotations

import importlib
import os

from ament_index_python import get_packages_with_prefixes, get_resource, get_resources

INTERFACE_KINDS = ("msg", "srv", "action")


class PackageNotFound(LookupError):
    def __init__(self, package: str) -> None:
        super().__init__(f"Package '{package}' not found")
        self.package = package


def package_names() -> list[str]:
    return sorted(get_packages_with_prefixes())


def package_prefix(package: str) -> str:
    prefix = get_packages_with_prefixes().get(package)
    if prefix is None:
        raise PackageNotFound(package)
    return prefix


def executable_paths(package: str) -> list[str]:
    """Executable files under <prefix>/lib/<package> (hidden folders skipped), sorted."""
    base = os.path.join(package_prefix(package), "lib", package)
    paths = []
    for folder, subfolders, files in os.walk(base):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith("."))
        for name in sorted(files):
            path = os.path.join(folder, name)
            if os.access(path, os.X_OK):
                paths.append(path)
    return paths


def executable_path(package: str, executable: str) -> str | None:
    """The one executable of that name; None when there is none; LookupError when several."""
    matches = [p for p in executable_paths(package) if os.path.basename(p) == executable]
    if len(matches) > 1:
        raise LookupError("Multiple executables found:" + "".join(f"\n- {p}" for p in matches))
    return matches[0] if matches else None


def split_type(type_name: str, default_kind: str | None = "msg") -> tuple[str, str, str]:
    """'pkg/msg/Name' or 'pkg/Name' -> (pkg, kind, Name); ValueError when malformed."""
    parts = type_name.strip("/").split("/")
    if len(parts) == 2 and default_kind is not None and all(parts):
        return parts[0], default_kind, parts[1]
    if len(parts) == 3 and all(parts) and parts[1] in INTERFACE_KINDS:
        return parts[0], parts[1], parts[2]
    raise ValueError(f"Invalid type name '{type_name}': expected 'package/msg/Name' "
                     "(or 'package/Name')")


def interface_names(package: str | None = None) -> dict[str, list[str]]:
    """kind ('msg', 'srv', 'action') -> sorted 'pkg/kind/Name' from the rosidl_interfaces index."""
    packages = [package] if package else sorted(get_resources("rosidl_interfaces"))
    found: dict[str, list[str]] = {kind: [] for kind in INTERFACE_KINDS}
    for pkg in packages:
        try:
            content, _ = get_resource("rosidl_interfaces", pkg)
        except LookupError:
            raise LookupError(f"Unknown package '{pkg}'") from None
        for line in content.splitlines():
            kind, _, file_name = line.partition("/")
            stem, ext = os.path.splitext(file_name)
            # Each interface is listed once per file (.idl and .msg/.srv/.action): keep one.
            if kind in found and ext == ".idl":
                found[kind].append(f"{pkg}/{kind}/{stem}")
    return {kind: sorted(names) for kind, names in found.items()}


def interface_file(type_name: str) -> str:
    """Path of the .msg/.srv/.action file of a type, from <prefix>/share/<pkg>/<kind>/.

    'pkg/Name' (no kind) finds a message first, then a service, then an action.
    """
    parts = type_name.strip("/").split("/")
    if len(parts) == 2 and all(parts):
        (pkg, name), kinds = parts, INTERFACE_KINDS
    elif len(parts) == 3 and all(parts) and parts[1] in INTERFACE_KINDS:
        (pkg, _, name), kinds = parts, (parts[1],)
    else:
        raise ValueError(f"Invalid name '{type_name}': expected 'package/msg/Name', "
                         "'package/srv/Name' or 'package/action/Name'")
    try:
        prefix = package_prefix(pkg)
    except PackageNotFound:
        raise LookupError(f"Unknown package '{pkg}'") from None
    paths = [os.path.join(prefix, "share", pkg, kind, f"{name}.{kind}") for kind in kinds]
    for path in paths:
        if os.path.isfile(path):
            return path
    raise LookupError(f"Could not find the interface '{paths[0]}'")


def message_class(type_name: str):
    """The Python class of a message type ('sensor_msgs/msg/LaserScan' or 'sensor_msgs/LaserScan').

    Raises ValueError with one line when the type cannot be imported.
    """
    pkg, kind, name = split_type(type_name)
    if kind != "msg":
        raise ValueError(f"'{type_name}' is not a message type")
    try:
        module = importlib.import_module(f"{pkg}.{kind}")
    except ImportError:
        raise ValueError(f"The passed message type is invalid: '{type_name}' "
                         f"(no Python package '{pkg}' with messages found)") from None
    cls = getattr(module, name, None)
    if cls is None or not hasattr(cls, "get_fields_and_field_types"):
        raise ValueError(f"The passed message type is invalid: '{type_name}' "
                         f"(package '{pkg}' has no message '{name}')")
    return cls
