"""QoS options of `ros2 topic echo/hz/pub` and ros2cli's adaptation to the publishers' QoS.

The choices are spelled out (they equal rclpy.qos.*.short_keys(), a test checks it) so that
building the argument parser does not load rclpy; profiles are made only when a verb runs.
"""

from __future__ import annotations

PRESETS = ["unknown", "default", "system_default", "sensor_data", "services_default",
           "parameters", "parameter_events", "action_status_default", "best_available"]
HISTORY = ["system_default", "keep_last", "keep_all", "unknown"]
RELIABILITY = ["system_default", "reliable", "best_effort", "unknown", "best_available"]
DURABILITY = ["system_default", "transient_local", "volatile", "unknown", "best_available"]
LIVELINESS = ["system_default", "automatic", "manual_by_topic", "unknown", "best_available"]

OVERRIDES = ("qos_depth", "qos_history", "qos_reliability", "qos_durability", "qos_liveliness",
             "qos_liveliness_lease_duration_seconds")


def add_qos_arguments(parser, entity: str, default_preset: str, defaults: str) -> None:
    """--qos-profile/-depth/-history/-reliability/-durability/-liveliness[-lease-duration]."""
    parser.add_argument("--qos-profile", choices=PRESETS, default=default_preset,
                        help=f"Quality of service preset profile to {entity} with "
                             f"(default: {default_preset})")
    parser.add_argument("--qos-depth", metavar="N", type=int,
                        help=f"Queue size setting to {entity} with (overrides depth value of "
                             "--qos-profile option)")
    parser.add_argument("--qos-history", choices=HISTORY,
                        help=f"History of samples setting to {entity} with (overrides history "
                             "value of --qos-profile option)")
    parser.add_argument("--qos-reliability", choices=RELIABILITY,
                        help=f"Quality of service reliability setting to {entity} with "
                             f"(overrides reliability value of --qos-profile option; {defaults})")
    parser.add_argument("--qos-durability", choices=DURABILITY,
                        help=f"Quality of service durability setting to {entity} with "
                             f"(overrides durability value of --qos-profile option; {defaults})")
    parser.add_argument("--qos-liveliness", choices=LIVELINESS,
                        help=f"Quality of service liveliness setting to {entity} with "
                             "(overrides liveliness value of --qos-profile option)")
    parser.add_argument("--qos-liveliness-lease-duration-seconds", type=float, metavar="S",
                        help=f"Quality of service liveliness lease duration setting to {entity} "
                             "with (overrides the value of --qos-profile option)")


def has_overrides(args) -> bool:
    return any(getattr(args, name) is not None for name in OVERRIDES)


def profile_from_args(args, base=None):
    """The --qos-profile preset (or base) with every --qos-* override applied."""
    from rclpy.duration import Duration
    from rclpy.qos import (
        QoSDurabilityPolicy,
        QoSHistoryPolicy,
        QoSLivelinessPolicy,
        QoSPresetProfiles,
        QoSReliabilityPolicy,
    )

    profile = base if base is not None else QoSPresetProfiles.get_from_short_key(args.qos_profile)
    if args.qos_history:
        profile.history = QoSHistoryPolicy.get_from_short_key(args.qos_history)
    if args.qos_durability:
        profile.durability = QoSDurabilityPolicy.get_from_short_key(args.qos_durability)
    if args.qos_reliability:
        profile.reliability = QoSReliabilityPolicy.get_from_short_key(args.qos_reliability)
    if args.qos_liveliness:
        profile.liveliness = QoSLivelinessPolicy.get_from_short_key(args.qos_liveliness)
    lease = args.qos_liveliness_lease_duration_seconds
    if lease is not None and lease >= 0:
        profile.liveliness_lease_duration = Duration(seconds=lease)
    if args.qos_depth is not None and args.qos_depth >= 0:
        profile.depth = args.qos_depth
    elif profile.durability == QoSDurabilityPolicy.TRANSIENT_LOCAL and profile.depth == 0:
        profile.depth = 1
    return profile


def adapted_profile(publishers_info, preset: str = "sensor_data"):
    """ros2cli's choose_qos without overrides: the preset made reliable / transient-local only
    when every publisher offers it, so that the subscription matches all publishers and still
    gets latched messages when they all keep them."""
    from rclpy.qos import QoSDurabilityPolicy, QoSPresetProfiles, QoSReliabilityPolicy

    profile = QoSPresetProfiles.get_from_short_key(preset)
    if not publishers_info:
        return profile
    reliable = sum(i.qos_profile.reliability == QoSReliabilityPolicy.RELIABLE
                   for i in publishers_info)
    transient = sum(i.qos_profile.durability == QoSDurabilityPolicy.TRANSIENT_LOCAL
                    for i in publishers_info)
    if reliable == len(publishers_info):
        profile.reliability = QoSReliabilityPolicy.RELIABLE
    else:
        if reliable:
            print("Some, but not all, publishers are offering QoSReliabilityPolicy.RELIABLE. "
                  "Falling back to QoSReliabilityPolicy.BEST_EFFORT as it will connect "
                  "to all publishers")
        profile.reliability = QoSReliabilityPolicy.BEST_EFFORT
    if transient == len(publishers_info):
        profile.durability = QoSDurabilityPolicy.TRANSIENT_LOCAL
    else:
        if transient:
            print("Some, but not all, publishers are offering QoSDurabilityPolicy."
                  "TRANSIENT_LOCAL. Falling back to QoSDurabilityPolicy.VOLATILE as it will "
                  "connect to all publishers")
        profile.durability = QoSDurabilityPolicy.VOLATILE
    return profile
