"""ROS and process helpers shared by every package: the one spinner, the one process-group
start / stop, and the one free-domain finder.

    FastSpinner(node, executor, hot).spin_once(timeout_sec)
    spin_until(spinner, done, timeout) -> bool
    call_resent(client, request, wait, timeout) -> response | None   sent again while unanswered
    start_group(args, env, log) -> Popen         in a session (process group) of its own
    stop_group(proc, sig=SIGINT, timeout=10.0) -> rc   sig to the group, then SIGKILL what is left
    process_cpu_seconds(pid) -> float            user + system CPU time of a process
    domain_is_free(domain) -> bool, free_domain() -> int

rclpy is imported lazily (by FastSpinner only), so the process helpers serve ROS-free callers
(benchmarks, evaluation's in-process back end) without the 0.4 s rclpy start-up.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time


class FastSpinner:
    """Spins one node on rclpy's WaitSet directly: messages of the hot subscriptions are taken
    and handed to their callbacks here; anything else that is ready (services, timers, clients,
    QoS events, other subscriptions) goes to the executor.

    Why hand-written: the executor rebuilds its wait set from every entity and creates a
    timeout timer on each wake; one message through publish + spin_once cost 0.35-0.46 ms here,
    through publish + this wait 0.09 ms, which halved the sim node's CPU per lockstep step
    (1.17 -> 0.59 ms) and the client's (1.2 -> 0.57 ms). rclpy's own wait_for_message waits
    the same way. Entities created later are picked up on the next spin.
    """

    def __init__(self, node, executor, hot: list) -> None:
        self.node, self.executor = node, executor
        self.hot = [(sub.handle, sub.msg_type, sub.raw, sub.callback) for sub in hot]
        self.signature = None

    def _entities(self) -> tuple:
        node = self.node
        return (
            tuple(node.subscriptions),
            tuple(node.services),
            tuple(node.timers),
            tuple(node.clients),
            tuple(node.guards),
            tuple(node.waitables),
        )

    def _rebuild(self, entities: tuple) -> None:
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        from rclpy.waitable import NumberOfEntities

        subs, services, timers, clients, guards, waitables = entities
        counts = NumberOfEntities(len(subs), len(guards), len(timers), len(clients), len(services))
        for waitable in waitables:
            counts += waitable.get_num_entities()
        self.wait_set = _rclpy.WaitSet(
            counts.num_subscriptions,
            counts.num_guard_conditions,
            counts.num_timers,
            counts.num_clients,
            counts.num_services,
            counts.num_events,
            self.node.context.handle,
        )
        self.handles = [
            [e.handle for e in subs],
            [e.handle for e in services],
            [e.handle for e in timers],
            [e.handle for e in clients],
            [e.handle for e in guards],
        ]
        self.waitables = waitables
        self.signature = tuple(map(len, entities))

    def spin_once(self, timeout_sec: float) -> None:
        entities = self._entities()
        if tuple(map(len, entities)) != self.signature:
            self._rebuild(entities)
        ws = self.wait_set
        ws.clear_entities()
        subs, services, timers, clients, guards = self.handles
        for handle in subs:
            ws.add_subscription(handle)
        for handle in services:
            ws.add_service(handle)
        for handle in timers:
            ws.add_timer(handle)
        for handle in clients:
            ws.add_client(handle)
        for handle in guards:
            ws.add_guard_condition(handle)
        for waitable in self.waitables:
            waitable.add_to_wait_set(ws)
        ws.wait(round(timeout_sec * 1e9))

        ready_subs = ws.get_ready_entities("subscription")
        others = len(ready_subs)
        for handle, msg_type, raw, callback in self.hot:
            if handle.pointer in ready_subs:
                others -= 1
                while (taken := handle.take_message(msg_type, raw)) is not None:
                    callback(taken[0])
        if (
            others
            or ws.get_ready_entities("service")
            or ws.get_ready_entities("timer")
            or ws.get_ready_entities("client")
            or ws.get_ready_entities("guard_condition")
            or any(w.is_ready(ws) for w in self.waitables)
        ):
            self.executor.spin_once(timeout_sec=0)


def spin_until(spinner, done, timeout: float, slice_s: float = 0.1) -> bool:
    """Spins until done() is true (True) or timeout s have passed (False); each wait lasts at
    most slice_s, so a deadline is overshot by no more than that."""
    deadline = time.monotonic() + timeout
    while not done():
        left = deadline - time.monotonic()
        if left <= 0:
            return False
        spinner.spin_once(timeout_sec=min(left, slice_s))
    return True


def call_resent(client, request, wait, timeout: float, first_wait: float = 1.0,
                on_resend=None):
    """The response to `request` on the rclpy `client`, sending it again while it is
    unanswered (after first_wait s, then twice as long each time), or None once timeout s have
    passed. wait(done, seconds) -> bool spins until done() or the seconds are over.

    Why: right after discovery a Fast DDS server can answer before its response writer has
    matched this client's reader (rmw: "failed to send response"), and that answer is lost for
    good; under load the window is seconds wide. Only for requests that mean the same when
    repeated (a reset: seeded or to a given pose the same reset, else a fresh draw). Only the
    newest request's answer is taken: an older one was for an episode the newer one replaced.
    on_resend(attempt, waited_s) is called before each resend (attempt 2, 3, ...)."""
    deadline = time.monotonic() + timeout
    waited, attempt = first_wait, 1
    while True:
        future = client.call_async(request)
        if wait(future.done, max(0.0, min(waited, deadline - time.monotonic()))):
            return future.result()
        client.remove_pending_request(future)  # its answer, if it comes late, is dropped
        if time.monotonic() >= deadline:
            return None
        attempt += 1
        if on_resend is not None:
            on_resend(attempt, waited)
        waited *= 2


# --- processes --------------------------------------------------------------------------------

def start_group(args: list[str], env: dict | None = None, log=None, **kwargs) -> subprocess.Popen:
    """Starts args in a session of its own (so stop_group reaches its children too); output to
    log (a file object or None for the caller's), stdin closed."""
    kwargs.setdefault("stdin", subprocess.DEVNULL)
    if log is not None:
        kwargs.setdefault("stdout", log)
        kwargs.setdefault("stderr", subprocess.STDOUT)
    return subprocess.Popen(args, env=env, start_new_session=True, **kwargs)


def signal_group(proc: subprocess.Popen, sig: int) -> None:
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass


def stop_group(proc: subprocess.Popen, sig: int = signal.SIGINT, timeout: float = 10.0) -> int:
    """Sends sig to the process group (SIGINT: a node's clean shutdown), waits up to timeout s,
    then SIGKILLs whatever is left of the group (children included); returns the return code."""
    if proc.poll() is None:
        signal_group(proc, sig)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            pass
    signal_group(proc, signal.SIGKILL)  # anything the process left in its group goes too
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        pass
    return proc.returncode


def process_cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process, all threads (Linux /proc)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


# --- domains ----------------------------------------------------------------------------------

# Fast DDS (RTPS) well-known ports: 7400 + 250 * domain is the discovery multicast port and
# + 10 + 2 * i the unicast discovery port of the domain's participant i. Domains 216..232 sit
# above Linux's ephemeral ports and above the test suite's blocks (120..215); 60..101 below.
DOMAIN_CANDIDATES = (*range(216, 233), *range(60, 102))


def domain_is_free(domain: int, participants: int = 4) -> bool:
    """True when no DDS participant on this host holds one of the domain's first unicast
    discovery ports (each participant binds its own, exclusively)."""
    for i in range(participants):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
            try:
                sock.bind(("0.0.0.0", 7400 + 250 * domain + 10 + 2 * i))
            except OSError:
                return False
    return True


def free_domain() -> int:
    """The first free domain of DOMAIN_CANDIDATES; RuntimeError (one line) when none is."""
    for domain in DOMAIN_CANDIDATES:
        if domain_is_free(domain):
            return domain
    raise RuntimeError("no free ROS_DOMAIN_ID found; pass one explicitly")
