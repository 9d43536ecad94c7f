"""Messages <-> YAML/CSV/dicts, with the exact output of rosidl_runtime_py (not installable here).

message_to_yaml / message_to_csv print what `ros2 topic echo` prints; set_message_fields fills a
message from the YAML dict of `ros2 topic pub`. Hand-written because rosidl_runtime_py has no
wheel for this platform; behaviour (truncation, `--no-arr` placeholders, 'auto'/'now' stamps)
follows rosidl_runtime_py 0.13 (Jazzy). No rclpy import: only rosidl_parser type descriptions.
"""

from __future__ import annotations

import array
import importlib
import sys
from collections.abc import Callable
from typing import Any

import numpy
import yaml
from rosidl_parser import definition

SEQUENCE_TYPES = (list, tuple, array.array, numpy.ndarray)


class FieldError(ValueError):
    """A YAML value that does not fit the message: unknown field or wrong type (one line)."""


def is_message(value: Any) -> bool:
    return hasattr(value, "get_fields_and_field_types") and hasattr(value, "SLOT_TYPES")


def _type_name(value_type) -> str:
    if isinstance(value_type, definition.BasicType):
        return value_type.typename
    if isinstance(value_type, definition.AbstractString):
        return "string"
    if isinstance(value_type, definition.AbstractWString):
        return "wstring"
    if isinstance(value_type, definition.NamedType):
        return value_type.name
    if isinstance(value_type, definition.NamespacedType):
        return "/".join(value_type.namespaced_name())
    return "unknown"


def _describe(slot_type) -> str:
    """A field type as .msg files spell it: float, float[], float[23], geometry_msgs/Point."""
    if isinstance(slot_type, definition.Array):
        return f"{_type_name(slot_type.value_type)}[{slot_type.size}]"
    if isinstance(slot_type, definition.AbstractNestedType):
        return f"{_type_name(slot_type.value_type)}[]"
    return _type_name(slot_type)


def abbreviate_array(value, field_type) -> str:
    """The `--no-arr` placeholder, e.g. '<sequence type: float, length: 23>'."""
    name = _type_name(field_type.value_type)
    if isinstance(field_type, definition.Array):
        return f"<array type: {name}[{field_type.size}]>"
    if isinstance(field_type, definition.BoundedSequence):
        return f"<sequence type: {name}[{field_type.maximum_size}], length: {len(value)}>"
    if isinstance(field_type, definition.UnboundedSequence):
        return f"<sequence type: {name}, length: {len(value)}>"
    return "unknown"


def message_to_dict(msg, *, truncate_length=None, no_arr=False, no_str=False) -> dict:
    """Field name -> plain Python value (dicts, lists, str, int, float, bool), in .msg order."""
    fields = msg.get_fields_and_field_types().keys()
    return {
        name: _plain(getattr(msg, name, None), field_type, truncate_length, no_arr, no_str)
        for name, field_type in zip(fields, msg.SLOT_TYPES, strict=True)
    }


def _plain(value, field_type, truncate_length, no_arr, no_str):
    if isinstance(value, bytes):
        text = "".join(chr(c) for c in value[:truncate_length])
        return text + "..." if truncate_length is not None and len(value) > truncate_length else text
    if isinstance(value, str):
        if no_str:
            return f"<string length: <{len(value)}>>"
        if truncate_length is not None and len(value) > truncate_length:
            return value[:truncate_length] + "..."
        return value
    if isinstance(value, SEQUENCE_TYPES):
        if no_arr and field_type is not None:
            return abbreviate_array(value, field_type)
        kind = tuple if isinstance(value, tuple) else list
        truncated = truncate_length is not None and len(value) > truncate_length
        items = [
            _plain(v, None, truncate_length, no_arr, no_str)
            for v in (value[:truncate_length] if truncated else value)
        ]
        return kind(items + ["..."] if truncated else items)
    if isinstance(value, dict):
        return {_plain(k, None, None, False, False): _plain(v, None, truncate_length, no_arr, no_str)
                for k, v in value.items()}
    if isinstance(value, numpy.number | numpy.bool_):
        return value.item()
    if isinstance(value, bool | int | float) or value is None:
        return value
    return message_to_dict(value, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str)


class _EchoDumper(yaml.Dumper):
    """yaml.Dumper whose mappings keep field order and never take a flow style of their own:
    the representer rosidl_runtime_py registers, so that --flow-style only flows the lists."""


def _represent_fields(dumper, data: dict):
    items = [(dumper.represent_data(k), dumper.represent_data(v)) for k, v in data.items()]
    return yaml.nodes.MappingNode("tag:yaml.org,2002:map", items)


_EchoDumper.add_representer(dict, _represent_fields)


def message_to_yaml(msg, *, truncate_length=None, no_arr=False, no_str=False,
                    flow_style=False) -> str:
    """The YAML block `ros2 topic echo` prints (without the '---' separator)."""
    data = message_to_dict(msg, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str)
    return yaml.dump(data, Dumper=_EchoDumper, allow_unicode=True, width=sys.maxsize,
                     default_flow_style=flow_style)


def message_to_csv(msg, *, truncate_length=None, no_arr=False, no_str=False) -> str:
    """All fields, recursively, comma separated (`ros2 topic echo --csv`)."""
    def to_string(value, field_type=None) -> str:
        if isinstance(value, SEQUENCE_TYPES):
            if no_arr and field_type is not None:
                return abbreviate_array(value, field_type)
            parts = []
            for i, item in enumerate(value):
                if truncate_length is not None and i >= truncate_length:
                    parts.append("...")
                    break
                parts.append(to_string(item))
            return ",".join(parts)
        if isinstance(value, bool | bytes | float | int | str | numpy.number):
            if no_str and isinstance(value, str):
                value = f"<string length: <{len(value)}>>"
            elif isinstance(value, bytes | str):
                if truncate_length is not None and len(value) > truncate_length:
                    value = value[:truncate_length] + (b"..." if isinstance(value, bytes) else "...")
            return str(value)
        return message_to_csv(value, truncate_length=truncate_length, no_arr=no_arr,
                              no_str=no_str)

    fields = msg.get_fields_and_field_types().keys()
    return ",".join(to_string(getattr(msg, name), field_type)
                    for name, field_type in zip(fields, msg.SLOT_TYPES, strict=True))


def _message_class(namespaced_type: definition.NamespacedType):
    module = importlib.import_module(".".join(namespaced_type.namespaces))
    return getattr(module, namespaced_type.name)


def set_message_fields(msg, values: dict, *, expand_header_auto=False,
                       expand_time_now=False) -> list[Callable[[Any], None]]:
    """Fills msg from a (YAML) dict, nested dicts for nested messages, lists for arrays.

    With expand_header_auto, `header: auto` leaves the header to be stamped; with
    expand_time_now, a builtin_interfaces/Time field given as `now` does too. Returns the
    setters to call with the current time (a builtin_interfaces/Time) before each publish.
    Raises FieldError naming the field path for unknown fields and values of the wrong type.
    """
    stamp_setters: list[Callable[[Any], None]] = []
    _fill(msg, values, "", stamp_setters, expand_header_auto, expand_time_now)
    return stamp_setters


def _fill(msg, values, path, stamp_setters, header_auto, time_now) -> None:
    msg_name = type(msg).__name__
    if not isinstance(values, dict):
        where = f" for '{path[:-1]}'" if path else ""
        raise FieldError(f"expected a dictionary of {msg_name} fields{where}, got "
                         f"{type(values).__name__} {values!r}")
    slot_types = dict(zip(msg.get_fields_and_field_types(), msg.SLOT_TYPES, strict=True))
    for name, value in values.items():
        field_path = f"{path}{name}"
        if name not in slot_types:
            raise FieldError(f"{msg_name} has no field '{field_path}' "
                             f"(its fields: {', '.join(slot_types)})")
        current = getattr(msg, name)
        kind = type(current)
        qualified = f"{kind.__module__}.{kind.__name__}"
        if header_auto and value == "auto" and qualified == "std_msgs.msg._header.Header":
            stamp_setters.append(lambda stamp, header=current: setattr(header, "stamp", stamp))
            continue
        if time_now and value == "now" and qualified == "builtin_interfaces.msg._time.Time":
            stamp_setters.append(lambda stamp, m=msg, n=name: setattr(m, n, stamp))
            continue
        try:
            new_value = _field_value(current, value, slot_types[name], field_path,
                                     stamp_setters, header_auto, time_now)
            setattr(msg, name, new_value)
        except FieldError:
            raise
        except (TypeError, ValueError, AssertionError, OverflowError) as error:
            raise FieldError(f"invalid value {value!r} for field '{field_path}' "
                             f"({_describe(slot_types[name])}): {error}") from None


def _field_value(current, value, slot_type, path, stamp_setters, header_auto, time_now):
    if is_message(current):
        nested = type(current)()
        _fill(nested, value, path + ".", stamp_setters, header_auto, time_now)
        return nested
    if isinstance(slot_type, definition.AbstractNestedType):
        if not isinstance(value, list | tuple):
            raise TypeError(f"expected a list, got {type(value).__name__}")
        if isinstance(slot_type.value_type, definition.NamespacedType):
            element_class = _message_class(slot_type.value_type)
            elements = []
            for i, item in enumerate(value):
                element = element_class()
                _fill(element, item, f"{path}[{i}].", stamp_setters, header_auto, time_now)
                elements.append(element)
            return elements
        if isinstance(current, array.array):
            return array.array(current.typecode, value)
        if isinstance(current, numpy.ndarray):
            return numpy.array(value, dtype=current.dtype)
        return list(value)
    if isinstance(current, bytes) and isinstance(value, int):
        return bytes([value])
    if type(value) is type(current):
        return value
    return type(current)(value)
