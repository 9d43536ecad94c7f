"""`ros2 node list`: the nodes of the graph, hidden ones (name starting with '_') with -a."""

from __future__ import annotations

import sys

from ros2lite.cli import add_graph_arguments, add_verbs


def add_command(commands) -> None:
    verbs = add_verbs(commands, "node", "Various node related sub-commands")
    parser = verbs.add_parser("list", help="Output a list of available nodes")
    add_graph_arguments(parser)
    parser.add_argument("-a", "--all", action="store_true", help="Display all nodes even hidden ones")
    parser.add_argument("-c", "--count-nodes", action="store_true",
                        help="Only display the number of nodes discovered")
    parser.set_defaults(main=list_nodes)


def full_name(name: str, namespace: str) -> str:
    return f"{namespace.rstrip('/')}/{name}"


def list_nodes(args) -> int:
    from ros2lite import graph

    with graph.GraphNode(args) as node:
        graph.wait_for_graph(node, args.spin_time)
        names = [full_name(name, namespace)
                 for name, namespace in node.get_node_names_and_namespaces()
                 if args.all or not name.startswith("_")]
    if args.count_nodes:
        print(len(names))
        return 0
    if len(names) != len(set(names)):
        print("WARNING: Be aware that there are nodes in the graph that share an exact name, "
              "which can have unintended side effects.", file=sys.stderr)
    for name in sorted(names):
        print(name)
    return 0
