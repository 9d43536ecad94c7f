"""`ros2 topic list | info | type | echo | hz | pub`, with ros2topic's options and output."""

from __future__ import annotations

import argparse
import time

from ros2lite import ament, qos
from ros2lite.cli import CliError, add_graph_arguments, add_verbs
from ros2lite.rate import DEFAULT_WINDOW

DEFAULT_TRUNCATE_LENGTH = 128


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError("value must be non-negative integer")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value <= 0:
        raise argparse.ArgumentTypeError("value must be a positive integer")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = 0.0
    if value <= 0:
        raise argparse.ArgumentTypeError("value must be a positive number")
    return value


def add_command(commands) -> None:
    verbs = add_verbs(commands, "topic", "Various topic related sub-commands")

    parser = verbs.add_parser("list", help="Output a list of available topics")
    add_graph_arguments(parser)
    parser.add_argument("-t", "--show-types", action="store_true",
                        help="Additionally show the topic type")
    parser.add_argument("-c", "--count-topics", "--count", action="store_true",
                        help="Only display the number of topics discovered")
    parser.add_argument("--include-hidden-topics", "-a", "--all", action="store_true",
                        help="Consider hidden topics as well")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="List full details about each topic")
    parser.set_defaults(main=list_topics)

    parser = verbs.add_parser("info", help="Print information about a topic")
    add_graph_arguments(parser)
    parser.add_argument("topic_name", help="Name of the ROS topic to get info (e.g. '/chatter')")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="Prints detailed information like the node name, node namespace, "
                             "topic type, topic type hash, GUID, and QoS Profile of the "
                             "publishers and subscribers to this topic")
    parser.set_defaults(main=info)

    parser = verbs.add_parser("type", help="Print a topic's type")
    add_graph_arguments(parser)
    parser.add_argument("topic_name", help="Name of the ROS topic to get type (e.g. '/chatter')")
    parser.set_defaults(main=topic_type)

    parser = verbs.add_parser("echo", help="Output messages from a topic")
    add_graph_arguments(parser)
    parser.add_argument("topic_name", help="Name of the ROS topic to listen to (e.g. '/chatter')")
    parser.add_argument("message_type", nargs="?",
                        help="Type of the ROS message (e.g. 'std_msgs/msg/String')")
    qos.add_qos_arguments(parser, "subscribe", "sensor_data",
                          "default: adapted to the publishers")
    parser.add_argument("--csv", action="store_true",
                        help="Output all recursive fields separated by commas (e.g. for plotting)")
    parser.add_argument("--field", default=None,
                        help="Echo a selected field of a message. Use '.' to select sub-fields. "
                             "For example, to echo the position field of a nav_msgs/msg/Odometry "
                             "message: 'ros2 topic echo /odom --field pose.pose.position'")
    parser.add_argument("--full-length", "-f", action="store_true",
                        help="Output all elements for arrays, bytes, and string with a length > "
                             "'--truncate-length', by default they are truncated after "
                             "'--truncate-length' elements with '...'")
    parser.add_argument("--truncate-length", "-l", type=_non_negative_int,
                        default=DEFAULT_TRUNCATE_LENGTH,
                        help="The length to truncate arrays, bytes, and string to "
                             f"(default: {DEFAULT_TRUNCATE_LENGTH})")
    parser.add_argument("--no-arr", action="store_true", help="Don't print array fields of messages")
    parser.add_argument("--no-str", action="store_true",
                        help="Don't print string fields of messages")
    parser.add_argument("--flow-style", action="store_true",
                        help="Print collections in the flow style (not available with csv format)")
    parser.add_argument("--no-lost-messages", action="store_true",
                        help="Don't report when a message is lost")
    parser.add_argument("--raw", action="store_true", help="Echo the raw binary representation")
    parser.add_argument("--filter", dest="filter_expr",
                        help="Python expression to filter messages that are printed. Expression "
                             "can use Python builtins as well as m (the message).")
    parser.add_argument("--once", action="store_true",
                        help="Print the first message received and then exit.")
    parser.add_argument("--timeout", metavar="N", type=_positive_float,
                        help="Set a timeout in seconds for waiting")
    parser.set_defaults(main=echo)

    parser = verbs.add_parser("hz", help="Print the average receiving rate to screen",
                              description="Print the average receiving rate to screen.\n\n"
                                          "note:\n  This rate reflects the receiving rate on "
                                          "subscription, which might be affected by platform "
                                          "resources and QoS configuration, and may not exactly "
                                          "match the publisher's rate.",
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    add_graph_arguments(parser)
    parser.add_argument("topic_name", help="Name of the ROS topic to listen to (e.g. '/chatter')")
    parser.add_argument("--window", "-w", dest="window_size", type=_positive_int,
                        default=DEFAULT_WINDOW, metavar="WINDOW",
                        help="window size, in # of messages, for calculating rate "
                             f"(default: {DEFAULT_WINDOW})")
    parser.add_argument("--filter", dest="filter_expr", metavar="EXPR",
                        help="only measure messages matching the specified Python expression")
    parser.add_argument("--wall-time", dest="use_wtime", action="store_true",
                        help="calculates rate using wall time which can be helpful when clock "
                             "is not published during simulation")
    parser.set_defaults(main=hz)

    parser = verbs.add_parser("pub", help="Publish a message to a topic")
    add_graph_arguments(parser)
    parser.add_argument("topic_name", help="Name of the ROS topic to publish to (e.g. '/chatter')")
    parser.add_argument("message_type", help="Type of the ROS message (e.g. 'std_msgs/String')")
    parser.add_argument("values", nargs="?", default="{}",
                        help="Values to fill the message with in YAML format "
                             "(e.g. 'data: Hello World'), otherwise the message will be "
                             "published with default values")
    parser.add_argument("-r", "--rate", metavar="N", type=_positive_float, default=1.0,
                        help="Publishing rate in Hz (default: 1)")
    parser.add_argument("-p", "--print", metavar="N", type=int, default=1,
                        help="Only print every N-th published message (default: 1)")
    times = parser.add_mutually_exclusive_group()
    times.add_argument("-1", "--once", action="store_true", help="Publish one message and exit")
    times.add_argument("-t", "--times", type=_non_negative_int, default=0,
                       help="Publish this number of times and then exit")
    parser.add_argument("-w", "--wait-matching-subscriptions", type=_non_negative_int,
                        default=None,
                        help="Wait until finding the specified number of matching "
                             "subscriptions. Defaults to 1 when using \"-1\"/\"--once\"/"
                             "\"--times\", otherwise defaults to 0.")
    parser.add_argument("--keep-alive", metavar="N", type=_positive_float, default=0.1,
                        help="Keep publishing node alive for N seconds after the last msg "
                             "(default: 0.1)")
    parser.add_argument("-n", "--node-name", help="Name of the created publishing node")
    qos.add_qos_arguments(parser, "publish", None,
                          "default: reliable, transient_local, depth 1")
    parser.set_defaults(main=pub)


def _hidden(name: str) -> bool:
    return any(token.startswith("_") for token in name.split("/"))


def list_topics(args) -> int:
    from ros2lite import graph

    with graph.GraphNode(args) as node:
        graph.wait_for_graph(node, args.spin_time)
        topics = [(name, types) for name, types in node.get_topic_names_and_types()
                  if args.include_hidden_topics or not _hidden(name)]
        counts = {name: (node.count_publishers(name), node.count_subscribers(name))
                  for name, _ in topics} if args.verbose else {}
    if args.count_topics:
        print(len(topics))
    elif args.verbose:
        for title, index, noun in (("Published", 0, "publisher"), ("Subscribed", 1, "subscriber")):
            lines = [f"{title} topics:"]
            for name, types in topics:
                count = counts[name][index]
                if count:
                    lines.append(f" * {name} [{', '.join(types)}] {count} {noun}"
                                 f"{'s' if count > 1 else ''}")
            print("\n".join(lines) + "\n")
    else:
        for name, types in topics:
            print(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return 0


def info(args) -> int:
    from ros2lite import graph

    with graph.GraphNode(args) as node:
        topic = graph.full_topic_name(node, args.topic_name)
        graph.wait_for_graph(node, args.spin_time, want=lambda: graph.topic_types(node, topic),
                             probe=lambda: (node.count_publishers(topic),
                                            node.count_subscribers(topic)))
        types = graph.topic_types(node, topic)
        if not types:
            raise CliError(f"Unknown topic '{args.topic_name}'")
        end = "\n\n" if args.verbose else "\n"
        print(f"Type: {types[0] if len(types) == 1 else types}", end=end)
        print(f"Publisher count: {node.count_publishers(topic)}", end=end)
        if args.verbose:
            for endpoint in node.get_publishers_info_by_topic(topic):
                print(endpoint, end=end)
        print(f"Subscription count: {node.count_subscribers(topic)}", end=end)
        if args.verbose:
            for endpoint in node.get_subscriptions_info_by_topic(topic):
                print(endpoint, end=end)
    return 0


def topic_type(args) -> int:
    from ros2lite import graph

    with graph.GraphNode(args) as node:
        topic = graph.full_topic_name(node, args.topic_name)
        graph.wait_for_graph(node, args.spin_time, want=lambda: graph.topic_types(node, topic))
        types = graph.topic_types(node, topic)
    if not types:
        raise CliError(f"Unknown topic '{args.topic_name}'")
    for name in types:
        print(name)
    return 0


def _single_type(topic: str, publishers_info) -> str:
    types = sorted({endpoint.topic_type for endpoint in publishers_info})
    if len(types) > 1:
        raise CliError(f"Cannot echo topic '{topic}', as it contains more than one type: "
                       f"[{', '.join(types)}]")
    return types[0]


def _filter(expression: str | None):
    if not expression:
        return None
    try:
        code = compile(expression, "<filter>", "eval")
    except SyntaxError as error:
        raise CliError(f"Invalid filter expression '{expression}': {error.msg}") from None

    def keep(m) -> bool:
        try:
            return bool(eval(code, {}, {"m": m}))
        except Exception as error:  # the user's expression: any failure is theirs to see
            raise CliError(f"Filter expression '{expression}' failed: {error!r}") from None

    return keep


def _select(msg, field: list[str] | None):
    for name in field or ():
        try:
            msg = getattr(msg, name)
        except AttributeError as error:
            raise CliError(f"Invalid field '{'.'.join(field)}': {error}") from None
    return msg


def echo(args) -> int:
    import rclpy
    from rclpy.event_handler import SubscriptionEventCallbacks, UnsupportedEventTypeError

    from ros2lite import graph
    from ros2lite.convert import is_message, message_to_csv, message_to_yaml

    field = None
    if args.field is not None:
        field = [name for name in args.field.split(".") if name]
        if not field:
            raise CliError(f"Invalid field value '{args.field}'")
    truncate_length = None if args.full_length else args.truncate_length
    keep = _filter(args.filter_expr)
    msg_class = ament.message_class(args.message_type) if args.message_type else None
    if msg_class is not None and not args.raw:
        _select(msg_class(), field)  # a wrong --field fails now, not at the first message

    with graph.GraphNode(args) as node:
        topic = graph.full_topic_name(node, args.topic_name)
        if msg_class is not None and qos.has_overrides(args):
            profile = qos.profile_from_args(args)
        else:
            # The type and the QoS to match come from the publishers: wait until there is one.
            publishers = graph.wait_for_publishers(node, topic, args.spin_time)
            profile = (qos.profile_from_args(args) if qos.has_overrides(args)
                       else qos.adapted_profile(publishers, args.qos_profile))
            if msg_class is None:
                msg_class = ament.message_class(_single_type(topic, publishers))
                if not args.raw:
                    _select(msg_class(), field)
        received = 0

        def on_message(msg) -> None:
            nonlocal received
            value = msg if args.raw else _select(msg, field)
            if keep is not None and not keep(value):
                return
            received += 1
            if not is_message(value):  # a selected plain field, or raw bytes
                print(value, end="\n---\n")
            elif args.csv:
                print(message_to_csv(value, truncate_length=truncate_length,
                                     no_arr=args.no_arr, no_str=args.no_str))
            else:
                print(message_to_yaml(value, truncate_length=truncate_length, no_arr=args.no_arr,
                                      no_str=args.no_str, flow_style=args.flow_style), end="---\n")

        def on_lost(status) -> None:
            print(f"A message was lost!!!\n\ttotal count change:{status.total_count_change}"
                  f"\n\ttotal count: {status.total_count}", end="---\n")

        events = None if args.no_lost_messages else SubscriptionEventCallbacks(message_lost=on_lost)
        try:
            node.create_subscription(msg_class, topic, on_message, profile,
                                     event_callbacks=events, raw=args.raw)
        except UnsupportedEventTypeError:
            node.create_subscription(msg_class, topic, on_message, profile, raw=args.raw)
        deadline = time.monotonic() + args.timeout if args.timeout else None
        while not (args.once and received) and (deadline is None or time.monotonic() < deadline):
            rclpy.spin_once(node, timeout_sec=0.1)
    return 0


def hz(args) -> int:
    import rclpy
    from rclpy.clock import Clock, ClockType

    from ros2lite import graph
    from ros2lite.rate import RateWindow

    keep = _filter(args.filter_expr)
    with graph.GraphNode(args) as node:
        topic = graph.full_topic_name(node, args.topic_name)
        publishers = graph.wait_for_publishers(node, topic, args.spin_time)
        msg_class = ament.message_class(_single_type(topic, publishers))
        profile = qos.adapted_profile(publishers, "sensor_data")
        clock = Clock(clock_type=ClockType.SYSTEM_TIME) if args.use_wtime else node.get_clock()
        window = RateWindow(args.window_size)

        def on_message(msg) -> None:
            if keep is not None and not keep(msg):
                return
            notice = window.add(clock.now().nanoseconds)
            if notice:
                print(notice)

        # Without a filter the messages are never looked at: take them undeserialized.
        node.create_subscription(msg_class, topic, on_message, profile, raw=keep is None)
        while True:
            rclpy.spin_once(node, timeout_sec=0.1)
            report = window.report()
            if report:
                print(report)


def pub(args) -> int:
    import rclpy
    import yaml
    from rclpy.duration import Duration
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile, QoSReliabilityPolicy

    from ros2lite import graph
    from ros2lite.convert import FieldError, set_message_fields

    msg_class = ament.message_class(args.message_type)
    try:
        values = yaml.safe_load(args.values)
    except yaml.YAMLError as error:
        problem = getattr(error, "problem", None) or str(error).splitlines()[0]
        raise CliError(f"The passed value is not valid YAML: {problem}") from None
    if values is None:
        values = {}
    if not isinstance(values, dict):
        raise CliError("The passed value needs to be a dictionary in YAML format")
    msg = msg_class()
    try:
        stamp_setters = set_message_fields(msg, values, expand_header_auto=True,
                                           expand_time_now=True)
    except FieldError as error:
        raise CliError(f"Failed to populate field: {error}") from None

    if args.qos_profile is None:
        base = QoSProfile(reliability=QoSReliabilityPolicy.RELIABLE,
                          durability=QoSDurabilityPolicy.TRANSIENT_LOCAL, depth=1)
        profile = qos.profile_from_args(args, base=base)
    else:
        profile = qos.profile_from_args(args)
    times = 1 if args.once else args.times
    wait_for = (args.wait_matching_subscriptions if args.wait_matching_subscriptions is not None
                else int(times != 0))

    with graph.GraphNode(args, node_name=args.node_name) as node:
        topic = graph.full_topic_name(node, args.topic_name)
        publisher = node.create_publisher(msg_class, topic, profile)
        waited = 0
        while publisher.get_subscription_count() < wait_for:
            if waited % 10 == 0:  # say so every second, look every 100 ms
                print(f"Waiting for at least {wait_for} matching subscription(s)...")
            waited += 1
            graph.spin_for(node, 0.1)
        print("publisher: beginning loop")
        count = 0

        def publish() -> None:
            nonlocal count
            stamp = node.get_clock().now().to_msg()
            for set_stamp in stamp_setters:
                set_stamp(stamp)
            count += 1
            if args.print and count % args.print == 0:
                print(f"publishing #{count}: {msg!r}\n")
            publisher.publish(msg)

        publish()
        if times != 1:
            node.create_timer(1.0 / args.rate, publish)
            while times == 0 or count < times:
                rclpy.spin_once(node)
        # Give the last message time to reach the wire (and, when reliable, its readers).
        time.sleep(args.keep_alive)
        if profile.reliability == QoSReliabilityPolicy.RELIABLE:
            publisher.wait_for_all_acked(Duration(seconds=2.0))
    return 0
