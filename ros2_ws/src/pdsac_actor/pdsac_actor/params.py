"""ROS parameters declared from a YAML parameter file, with descriptors (ROS-free helpers + one
function that takes a node).

Defaults come from the package's installed config/*.yaml (share/<pkg>/config), so
`--ros-args -p name:=value` overrides them and `ros2 param describe` shows what each one means.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pdsac_learner.config import coerce


def package_config(package: str, filename: str) -> Path:
    """share/<package>/config/<filename> when installed, else ros2_ws/src/<package>/config/."""
    try:
        from ament_index_python.packages import get_package_share_directory

        installed = Path(get_package_share_directory(package)) / "config" / filename
        if installed.is_file():
            return installed
    except (ImportError, LookupError):
        pass
    return Path(__file__).resolve().parents[2] / package / "config" / filename


def read_ros_params(path: Path) -> dict[str, Any]:
    """The flat `ros__parameters` of a one-entry ROS parameter file; ValueError (one line)."""
    try:
        document = yaml.safe_load(Path(path).read_text())
        return dict(next(iter(document.values()))["ros__parameters"])
    except OSError as err:
        raise ValueError(f"cannot read parameter file {path}: {err.strerror}") from None
    except (yaml.YAMLError, AttributeError, KeyError, TypeError, StopIteration):
        raise ValueError(f"{path} is not a ROS parameter file (/**: ros__parameters:)") from None


def yaml_comments(path: Path) -> dict[str, str]:
    """name -> the trailing comment of its line in the YAML (used as the description)."""
    out: dict[str, str] = {}
    for line in Path(path).read_text().splitlines():
        body, _, comment = line.partition("#")
        if ":" in body and comment:
            out[body.split(":", 1)[0].strip()] = comment.strip()
    return out


def declare_all(node, defaults: dict[str, Any], descriptions: dict[str, str]) -> dict[str, Any]:
    """Declares one read-only parameter per key (default = the YAML's value, -p overrides win)
    and returns the values, each in the type of its default (ValueError otherwise)."""
    from rcl_interfaces.msg import ParameterDescriptor

    values = {}
    for name, default in defaults.items():
        # dynamic typing so `-p x:=5` is accepted for a float x; coerce() checks the type.
        descriptor = ParameterDescriptor(description=descriptions.get(name, name),
                                         read_only=True, dynamic_typing=True)
        value = node.declare_parameter(name, default, descriptor).value
        values[name] = coerce(name, value, default, what="parameter")
    return values
