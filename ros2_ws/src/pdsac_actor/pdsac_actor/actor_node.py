"""PDSAC actor: runs episodes against its own sim and feeds the learner (one process, two domains).

`ros2 run pdsac_actor actor --ros-args -p actor_id:=1 -p role:=explore -p world:=env1`

- Sim side: a context on ROS domain sim_domain_base + actor_id drives the hydrone_sim node in
  lockstep (hydrone_sim.lockstep_client), spun in the main thread. Its names are relative to
  the /hydrone namespace, so `-r __ns:=/uav1` pairs it with a sim started in /uav1.
- Learner side: a context on learner_domain, spun by its own thread: subscribes
  /pdsac/policy (the newest PolicyWeights only), publishes /pdsac/experience (TransitionBatch,
  explore role) and /pdsac/episodes (EpisodeStats, every role).
- Observations and rewards come from hydrone_sim.task.NavTask (the gym env's code); n-step
  transitions from pdsac_learner.nstep; actions from pdsac_learner.policy (uniform random until
  the first weights arrive).
- Weights: explorers switch to new weights at the next control step (as soon as they arrive);
  the evaluator switches at the next episode, so each evaluation episode is one policy's.
  Weights of another architecture are rejected (the old ones stay; one warning per kind).
- explorer_steps_per_update D > 0 (pdsac.yaml): an explorer waits before a control step while
  it is more than D steps per learner update ahead (pdsac_actor.pacing, from the weights'
  learner_updates), so that K explorers give K times the data per update of one.
- Learner away (or not yet discovered): batches and episode stats wait in bounded outboxes
  (oldest dropped beyond outbox_batches, EPISODE_OUTBOX), sent once its subscriptions match.
  Sim away or restarting: the episode is aborted and resets are retried with backoff.
- n_envs > 1 (explorers): the sim's n_envs envs run N episodes at once through its batch topics
  (hydrone_sim.lockstep_client.BatchLockstepClient): one policy forward for all N per step, per env the
  NavTask and an NStepBuilder (pdsac_actor.batch.BatchEpisodes), finished envs reset in the
  next command. A sim timeout aborts all N episodes and resets them with backoff.
- Every sim state is checked with NavTask.check_state before it becomes an observation: values
  the world cannot produce abort the episode(s) (counted, throttled warning).
- auth_key_file (or $HYDRONE_AUTH_KEY_FILE) set: weights are taken only when signed by the
  learner and not replayed (pdsac_learner.auth.WeightsGuard); batches and episodes are signed
  for the learner's run nonce when sent (both wait in their outboxes until a nonce is known).
- SIGINT / SIGTERM: the current step ends, executors shut down before their contexts (no abort
  at exit), exit code 0.

It is longer than the project's ~400 lines because the Actor class is one role, the actor's life cycle
on two domains (sim client, episode loops, weights, experience and their signing); the
ROS-free parts are pdsac_actor.experience, batch, pacing and hydrone_sim.task.
"""

from __future__ import annotations

import array
import dataclasses
import math
import signal
import sys
import threading
import time

import numpy as np
import rclpy
import torch
from hydrone_msgs.msg import EpisodeStats, PolicyWeights, TransitionBatch
from hydrone_sim.config import load_sim_params
from hydrone_sim.generator import resolve_world
from hydrone_sim.lockstep_client import (
    SIM_NAMESPACE,
    BatchLockstepClient,
    BatchRefused,
    LockstepClient,
    SimUnavailable,
)
from hydrone_sim.task import NavTask, OutOfBounds
from hydrone_sim.world import WorldError, load_world
from pdsac_learner.auth import ActorSigner, WeightsGuard, key_file, load_key
from pdsac_learner.config import DEFAULT_PROFILE, field_docs, load_config
from pdsac_learner.nstep import NStepBuilder
from pdsac_learner.policy import ArchitectureMismatch, GaussianPolicy, load_flat
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from pdsac_actor.batch import BatchEpisodes, Finished
from pdsac_actor.experience import Outbox, PackedBatch, TransitionPacker
from pdsac_actor.pacing import ExperiencePacer
from pdsac_actor.params import declare_all, package_config, read_ros_params, yaml_comments

EXPERIENCE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                            reliability=ReliabilityPolicy.RELIABLE)
EPISODES_QOS = EXPERIENCE_QOS
# Batches published per flush: a backlog (a learner that was away) goes out a quarter of the
# learner's reader depth at a time, so a burst never overflows its keep-last history; the rest
# follows with the next flushes (one per batch, and every wait loop's turn).
FLUSH_BURST = 25
# Episode stats kept while no learner listens (an explorer with N envs ends N at a time, before
# the learner's subscription is discovered too: published then, they were lost); ~200 B each.
EPISODE_OUTBOX = 2000
WEIGHTS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Keys of pdsac.yaml the actor needs (architecture and n-step: no method preset sets them);
# -p overrides them too.
LEARNER_KEYS = ("actor_hidden", "log_std_min", "log_std_max", "n_step", "gamma",
                "explorer_steps_per_update")
ROLES = ("explore", "evaluate")
OUTCOMES = {"arrived": EpisodeStats.OUTCOME_ARRIVED, "collision": EpisodeStats.OUTCOME_COLLISION,
            "timeout": EpisodeStats.OUTCOME_TIMEOUT}


class WorldMismatch(ValueError):
    """The sim or the learner runs another world than this actor (one line)."""


def _world_file(arg: str):
    try:
        return load_world(arg).path.resolve()
    except WorldError:  # a generator (random rooms) or no world at all
        return None


def same_world(a: str, b: str, generated_ok: bool = False) -> bool:
    """True when two world arguments (names or paths) name the same world file; arguments
    that are no world file (a room generator such as `random`) must be equal strings, except
    that with generated_ok a generator `a` accepts any `b` (a learner training on generated
    rooms feeds an evaluator that scores one of them)."""
    file_a, file_b = _world_file(a), _world_file(b)
    if file_a is None and generated_ok:
        return True
    if file_a is None or file_b is None:
        return a == b
    return file_a == file_b


def ask_world(node, service: str, ready, stop: threading.Event, timeout: float) -> str | None:
    """The `world` parameter of the node behind `service` (a GetParameters service), or None
    when stopped or it did not answer within timeout s once ready; ready() waits / spins."""
    from rcl_interfaces.srv import GetParameters

    client = node.create_client(GetParameters, service)
    try:
        if not ready(client.service_is_ready, stop):
            return None
        future = client.call_async(GetParameters.Request(names=["world"]))
        if not ready(future.done, stop, timeout) or future.result() is None:
            return None
        values = future.result().values
        return values[0].string_value if values else None
    finally:
        node.destroy_client(client)


class LatestSlot:
    """Holds only the newest message: a late reader never gets a queued older one."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._item = None

    def put(self, item) -> None:
        with self._lock:
            self._item = item

    def take(self):
        with self._lock:
            item, self._item = self._item, None
        return item


def _f32(values: np.ndarray) -> array.array:
    out = array.array("f")
    out.frombytes(np.ascontiguousarray(values, dtype=np.float32).tobytes())
    return out


def _u8(values: np.ndarray) -> array.array:
    out = array.array("B")
    out.frombytes(np.ascontiguousarray(values, dtype=np.uint8).tobytes())
    return out


def batch_message(batch: PackedBatch, actor_id: int, sequence: int, stamp) -> TransitionBatch:
    n, d = batch.obs.shape
    msg = TransitionBatch()
    msg.header.stamp = stamp
    msg.actor_id, msg.policy_version, msg.sequence = actor_id, batch.policy_version, sequence
    msg.batch_size, msg.obs_dim, msg.act_dim = n, d, batch.actions.shape[1]
    msg.obs, msg.next_obs = _f32(batch.obs), _f32(batch.next_obs)
    msg.actions, msg.rewards = _f32(batch.actions), _f32(batch.rewards)
    msg.n_steps, msg.terminated = _u8(batch.n_steps), _u8(batch.terminated)
    return msg


def read_parameters(args: list[str]) -> dict:
    """All parameters (actor.yaml + the pdsac.yaml keys above, -p overrides applied).

    The domains are parameters themselves, so they are read on a short-lived context before the
    two real ones exist."""
    actor_yaml = package_config("pdsac_actor", "actor.yaml")
    defaults = read_ros_params(actor_yaml)
    descriptions = yaml_comments(actor_yaml)
    context = Context()
    rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = Node("actor_parameters", context=context, start_parameter_services=False)
        params = declare_all(node, defaults, descriptions)
        # The learner's settings through pdsac_learner.config (never its YAML files directly):
        # the same profile gives the same network, n-step and gamma as the learner's; their
        # -p overrides are checked as LearnerConfig fields (types, ranges: one line).
        pdsac_config = params["pdsac_config"] or None
        learner_cfg = load_config(path=pdsac_config, profile=params["profile"] or DEFAULT_PROFILE)
        defaults, docs = learner_cfg.to_dict(), field_docs(pdsac_config)
        learner_cfg = learner_cfg.replace(**declare_all(
            node, {k: defaults[k] for k in LEARNER_KEYS},
            {k: f"from pdsac.yaml: {docs.get(k, k)}" for k in LEARNER_KEYS}))
        params.update({k: getattr(learner_cfg, k) for k in LEARNER_KEYS})
        node.destroy_node()
    finally:
        context.try_shutdown()
    return params


def actor_task(world: str, sim_config: str, role: str) -> NavTask:
    """The task of an actor: sim_config's settings ("" = the installed sim.yaml), except that
    the evaluator scores with the paper's reward (shaping off): its returns are the curve."""
    sim_cfg, task_cfg = load_sim_params(sim_config or None)
    if role == "evaluate":
        task_cfg = dataclasses.replace(task_cfg, shaping=0.0)
    return NavTask(resolve_world(world), task_cfg, sim_cfg)  # random: the spec's preview room


class Actor:
    """One actor: its sim client, the policy, the n-step builder and the learner links."""

    def __init__(self, params: dict, args: list[str], stop: threading.Event) -> None:
        self.p, self.stop = params, stop
        key_path = key_file(params["auth_key_file"])  # AuthError (a ValueError): one line
        key = load_key(key_path) if key_path else None
        self.signer, self.weights_guard = ActorSigner(key), WeightsGuard(key)
        self.rejected_weights = self.bad_states = 0
        self.actor_id, self.role = int(params["actor_id"]), params["role"]
        self.evaluate = self.role == "evaluate"
        self.n_envs = int(params["n_envs"])
        self.task = actor_task(params["world"], params["sim_config"], self.role)
        self.rng = np.random.default_rng(params["seed"] + self.actor_id)
        torch.manual_seed(params["seed"] + self.actor_id)
        torch.set_num_threads(params["torch_threads"])
        self.policy = GaussianPolicy(self.task.obs_dim, self.task.act_dim, params["actor_hidden"],
                                     params["log_std_min"], params["log_std_max"])
        self.policy_version = 0  # 0 = random actions
        self.pending_weights = LatestSlot()
        self.rejected: set[str] = set()
        # batch_size rows per env: with N envs a batch fills as many control steps as with one
        # (the same experience latency), and the learner pays its per-message cost N x less.
        self.packer = TransitionPacker(params["batch_size"] * self.n_envs, self.task.obs_dim,
                                       self.task.act_dim)
        self.outbox = Outbox(params["outbox_batches"])
        self.episode_outbox = Outbox(EPISODE_OUTBOX)
        # Rows not yet with the learner: the packer's partial batch and the n-step tails.
        in_flight = self.n_envs * (params["batch_size"] + params["n_step"])
        pace = 0.0 if self.evaluate else params["explorer_steps_per_update"]
        self.pacer = ExperiencePacer(pace, in_flight)
        self.paced_wait = 0.0  # s spent waiting for the learner (pacing)
        self.sequence = 0
        self.episodes = self.steps = 0

        name = f"actor_{self.actor_id}"
        self.sim_context, self.learner_context = Context(), Context()
        sim_domain = self.sim_domain = params["sim_domain_base"] + self.actor_id
        self.world_error: WorldMismatch | None = None
        for context, domain in ((self.sim_context, sim_domain),
                                (self.learner_context, params["learner_domain"])):
            rclpy.init(args=args, context=context, domain_id=domain,
                       signal_handler_options=SignalHandlerOptions.NO)
        # The sim-side node is spun once per message in the lockstep loop: no parameter
        # services there (six more entities in every wait); the learner-side node has them.
        self.sim_node = Node(f"{name}_sim", namespace=SIM_NAMESPACE, context=self.sim_context,
                             start_parameter_services=False)
        self.learner_node = Node(name, context=self.learner_context)
        self.log = self.learner_node.get_logger()
        self.sim_executor = SingleThreadedExecutor(context=self.sim_context)
        self.sim_executor.add_node(self.sim_node)
        self.learner_executor = SingleThreadedExecutor(context=self.learner_context)
        self.learner_executor.add_node(self.learner_node)
        # One client only: the single-env one's scan/odom/status subscriptions would make a
        # batched sim publish env 0's messages too (it does so only for subscribers).
        if self.n_envs > 1:
            self.batch_sim = BatchLockstepClient(self.sim_node, self.sim_executor, self.n_envs,
                                                 params["step_timeout"], params["reset_timeout"])
        else:
            self.sim = LockstepClient(self.sim_node, self.sim_executor,
                                      self.task.sim_config.vertical_rangefinders,
                                      params["step_timeout"], params["reset_timeout"])
        self.experience_pub = self.learner_node.create_publisher(
            TransitionBatch, "/pdsac/experience", EXPERIENCE_QOS)
        self.episodes_pub = self.learner_node.create_publisher(
            EpisodeStats, "/pdsac/episodes", EPISODES_QOS)
        # each outbox with the publisher that empties it (flush_outbox, _drain_outbox)
        self.outboxes = ((self.outbox, self.experience_pub),
                         (self.episode_outbox, self.episodes_pub))
        self.learner_node.create_subscription(PolicyWeights, "/pdsac/policy",
                                              self.on_weights, WEIGHTS_QOS)
        self.learner_thread = threading.Thread(target=self._spin_learner, daemon=True)
        self.world_thread: threading.Thread | None = None  # check_learner_world, from run()
        self.log.info(f"actor {self.actor_id} ({self.role}) on sim domain {sim_domain}, "
                      f"learner domain {params['learner_domain']}, world {params['world']}, "
                      f"obs_dim {self.task.obs_dim}, {self.n_envs} env(s), session "
                      f"{self.signer.session:016x}, "
                      f"{'signed' if key else 'NOT signed'} (auth key {key_path or 'none'})")

    def _spin_learner(self) -> None:
        try:
            self.learner_executor.spin()
        except ExternalShutdownException:
            pass

    # --- weights ---------------------------------------------------------------------------
    def on_weights(self, msg: PolicyWeights) -> None:
        refused = self.weights_guard.check(msg)  # no key: always None
        if refused:
            self.rejected_weights += 1
            self.log.warning(f"dropped {self.rejected_weights} weights messages so far "
                             f"(last: {refused})", throttle_duration_sec=5.0)
            return
        self.pacer.observe(msg.learner_updates)
        if msg.version:  # version 0 only announces the learner's run nonce
            self.pending_weights.put(msg)

    def wait_for_learner(self) -> None:
        """Paced explorers: hold the next control step while too far ahead of the learner."""
        if not self.pacer.must_wait():
            return
        t0 = time.monotonic()
        while self.pacer.must_wait() and not self.stop.is_set():
            self.flush_outbox()
            time.sleep(0.005)
        self.paced_wait += time.monotonic() - t0

    def maybe_swap_weights(self) -> None:
        msg = self.pending_weights.take()
        if msg is None or msg.version == self.policy_version:
            return
        try:
            load_flat(self.policy, msg.architecture, np.frombuffer(msg.data, np.float32))
        except ArchitectureMismatch as err:
            key = f"{msg.architecture}/{len(msg.data)}"
            if key not in self.rejected:
                self.rejected.add(key)
                self.log.warning(f"rejected policy version {msg.version}: {err}; "
                                 f"keeping version {self.policy_version}")
            return
        self.policy_version = int(msg.version)

    def choose_action(self, obs: np.ndarray) -> np.ndarray:
        """Action(s) for one observation [obs_dim] or a batch [N, obs_dim] (one forward)."""
        if self.policy_version == 0 and not self.evaluate:
            shape = np.shape(obs)[:-1] + (self.task.act_dim,)
            return self.rng.uniform(-1.0, 1.0, shape).astype(np.float32)
        return self.policy.act(obs, deterministic=self.evaluate).astype(np.float32)

    # --- experience ------------------------------------------------------------------------
    def queue_batch(self, batch: PackedBatch | None) -> None:
        if batch is None or self.evaluate:
            return
        stamp = self.learner_node.get_clock().now().to_msg()
        self.outbox.push(batch_message(batch, self.actor_id, self.sequence, stamp))
        self.sequence += 1
        self.flush_outbox()

    def flush_outbox(self) -> None:
        # Reliable + keep-last: with no learner matched the messages would be lost, so keep them;
        # with a key, also until the learner's run nonce is known (signed at sending time, so
        # messages kept across a learner restart carry the new run's nonce).
        nonce = self.weights_guard.nonce
        if not nonce and self.weights_guard.enabled:
            return
        for outbox, publisher in self.outboxes:
            if len(outbox) and publisher.get_subscription_count() > 0:
                for msg in outbox.pop(FLUSH_BURST):
                    self.signer.sign(msg, nonce)
                    publisher.publish(msg)

    # --- episodes --------------------------------------------------------------------------
    def episode_goal(self) -> np.ndarray | None:
        if self.evaluate and self.p["eval_goals"] == "targets":
            targets = self.task.eval_targets
            return np.asarray(targets[self.episodes % len(targets)], dtype=np.float64)
        return None  # the sim samples a training goal

    def reset_with_backoff(self, reset_batch: np.ndarray | None = None):
        """The single env's reset (goal, step-0 Frame), or with reset_batch (bool[N]) the
        batched one (hydrone_sim.frames.BatchState); None when stopped meanwhile."""
        backoff, first = 0.5, True
        while not self.stop.is_set():
            seed = self.p["seed"] + self.actor_id if first and self.episodes == 0 else None
            try:
                if reset_batch is not None:
                    cmds = np.zeros((self.n_envs, self.task.act_dim))
                    return self.batch_sim.step(cmds, reset_batch, None, seed)
                return self.sim.reset(self.episode_goal(), seed)
            except SimUnavailable as err:
                self.log.warning(f"sim unavailable ({err}); retrying in {backoff:.1f} s",
                                 throttle_duration_sec=10.0)
            first = False
            deadline = time.monotonic() + backoff
            while time.monotonic() < deadline and not self.stop.is_set():
                self.sim_executor.spin_once(timeout_sec=0.05)  # keep discovery going
                self.flush_outbox()
            backoff = min(2 * backoff, self.p["max_backoff"])
        return None

    def run_episode(self) -> None:
        if self.evaluate:
            self.maybe_swap_weights()
        started = self.reset_with_backoff()
        if started is None:
            return
        goal, frame = started
        if not self.state_in_bounds(frame.ranges, frame.position, frame.quaternion, goal):
            return
        nstep = NStepBuilder(self.p["n_step"], self.p["gamma"])
        prev_action = np.zeros(self.task.act_dim, np.float32)
        obs = self.task.observe(frame.ranges, frame.position, frame.quaternion, goal, prev_action)
        episode_return, outcome, steps, t0 = 0.0, "aborted", 0, frame.stamp_ns
        distance = self.task.distance(frame.position, goal)  # for progress shaping, if enabled
        while not self.stop.is_set():
            if not self.evaluate:
                self.wait_for_learner()
                self.maybe_swap_weights()
            action = self.choose_action(obs)
            try:
                frame = self.sim.step(self.task.action_to_cmd(action))
            except SimUnavailable as err:
                self.log.warning(f"episode {self.episodes} aborted: {err}")
                break  # the n-step tail of an aborted episode is dropped with `nstep`
            if not self.state_in_bounds(frame.ranges, frame.position, frame.quaternion, goal):
                break  # aborted too: nothing of this step reaches the learner
            steps += 1
            self.pacer.add_steps(1)
            next_obs = self.task.observe(frame.ranges, frame.position, frame.quaternion, goal,
                                         action, obs)
            result = self.task.outcome(frame.ranges, frame.position, frame.quaternion, goal,
                                       frame.in_contact, frame.step, distance)
            distance = self.task.distance(frame.position, goal)
            episode_return += result.reward
            if not self.evaluate:
                for transition in nstep.add(obs, action, result.reward, next_obs,
                                            result.terminated, result.truncated):
                    self.queue_batch(self.packer.add(transition, self.policy_version))
            obs = next_obs
            if result.terminated or result.truncated:
                outcome = result.outcome
                break
        self.steps += steps
        self.publish_episode(goal, frame.position, episode_return, steps, outcome,
                             (frame.stamp_ns - t0) / 1e9)

    def run_batched(self) -> None:
        """n_envs episodes at once until stopped (or max_episodes), one CommandBatch per step."""
        episodes = BatchEpisodes(self.task, self.n_envs, self.p["n_step"], self.p["gamma"])
        actions = np.zeros((self.n_envs, self.task.act_dim), np.float32)
        while not self.stop.is_set():
            reset = episodes.needs_reset()
            if reset.all():  # start-up, or after a lost sim: wait for it with backoff
                state = self.reset_with_backoff(reset)
                if state is None:
                    break
            else:
                self.wait_for_learner()
                self.maybe_swap_weights()
                actions = self.choose_action(episodes.observations())
                try:
                    state = self.batch_sim.step(self.task.action_to_cmd(actions), reset)
                except SimUnavailable as err:
                    self.log.warning(f"{int((~reset).sum())} episodes aborted: {err}")
                    for done in episodes.abort_all():
                        self.publish_finished(done)
                    continue
            if not self.state_in_bounds(state.ranges, state.positions, state.quaternions,
                                        state.goals):
                for done in episodes.abort_all():  # the envs are reset by the next command
                    self.publish_finished(done)
                continue
            transitions, finished = episodes.update(state, actions, reset)
            for transition in transitions:
                self.queue_batch(self.packer.add(transition, self.policy_version))
            self.steps += int((~reset).sum())
            self.pacer.add_steps(int((~reset).sum()))
            for done in finished:
                self.publish_finished(done)
            if 0 < self.p["max_episodes"] <= self.episodes:
                break
            self.log_progress()
        for done in episodes.abort_all():  # stopped: the running episodes end here
            self.publish_finished(done)

    def state_in_bounds(self, ranges, position, quaternion, goal) -> bool:
        """NavTask.check_state on what the sim sent (one env or a batch): False (counted,
        logged) for values its world cannot produce, so their observations never exist."""
        try:
            self.task.check_state(ranges, position, quaternion, goal)
            return True
        except OutOfBounds as err:
            self.bad_states += 1
            self.log.warning(f"{self.bad_states} sim states out of bounds so far, episode(s) "
                             f"aborted (last: {err})", throttle_duration_sec=5.0)
            return False

    def publish_finished(self, done: Finished) -> None:
        self.publish_episode(done.goal, done.position, done.episode_return, done.steps,
                             done.outcome, done.duration)

    def publish_episode(self, goal, position, episode_return, steps, outcome, duration) -> None:
        msg = EpisodeStats()
        msg.stamp = self.learner_node.get_clock().now().to_msg()
        msg.actor_id, msg.role = self.actor_id, self.role
        msg.policy_version, msg.episode = self.policy_version, self.episodes
        msg.episode_return, msg.steps = float(episode_return), steps
        msg.outcome = OUTCOMES.get(outcome, EpisodeStats.OUTCOME_ABORTED)
        msg.final_distance = float(np.linalg.norm(position - goal))
        msg.duration = float(duration)
        msg.goal.x, msg.goal.y, msg.goal.z = (float(v) for v in goal)
        self.episode_outbox.push(msg)
        self.episodes += 1
        self.flush_outbox()

    def log_progress(self) -> None:
        now = time.monotonic()
        if now - self._last_log >= self.p["log_every"]:
            rate = (self.steps - self._last_steps) / (now - self._last_log)
            paced = f", waited {self.paced_wait:.0f} s for the learner" if self.paced_wait else ""
            kept = self.episode_outbox
            waiting = (f", {len(kept)} episode(s) unsent" if len(kept) else "") + (
                f", dropped {kept.dropped} episode(s)" if kept.dropped else "")
            self.log.info(f"episodes {self.episodes}, steps {self.steps} ({rate:.0f}/s), "
                          f"policy v{self.policy_version}, sent {self.sequence} batches, "
                          f"outbox {len(self.outbox)}, dropped {self.outbox.dropped} batches"
                          f"{waiting}{paced}")
            self._last_log, self._last_steps = now, self.steps

    def _spin_sim_until(self, done, stop, timeout: float | None = None) -> bool:
        deadline = None if timeout is None else time.monotonic() + timeout
        while not done():
            if stop.is_set() or (deadline is not None and time.monotonic() > deadline):
                return False
            self.sim_executor.spin_once(timeout_sec=0.05)
        return True

    def _wait_learner_side(self, done, stop, timeout: float | None = None) -> bool:
        deadline = None if timeout is None else time.monotonic() + timeout
        while not done():  # the learner executor's thread completes the calls
            if stop.is_set() or (deadline is not None and time.monotonic() > deadline):
                return False
            time.sleep(0.05)
        return True

    def check_sim_world(self) -> None:
        """Refuses (WorldMismatch) a sim whose `world` parameter names another world."""
        world = ask_world(self.sim_node, "hydrone_sim/get_parameters", self._spin_sim_until,
                          self.stop, self.p["reset_timeout"])
        if world is not None and not same_world(world, self.p["world"]):
            raise WorldMismatch(f"the sim on domain {self.sim_domain} runs world {world!r}, "
                                f"this actor {self.p['world']!r}: give both the same world")

    def check_learner_world(self) -> None:
        """Background: stops the actor with a WorldMismatch when the learner's world differs
        (the learner may come later: its parameter service is awaited, not required)."""
        world = ask_world(self.learner_node, "/learner/get_parameters", self._wait_learner_side,
                          self.stop, 10.0)
        if world is not None and not same_world(world, self.p["world"], generated_ok=True):
            self.world_error = WorldMismatch(f"the learner runs world {world!r}, this actor "
                                             f"{self.p['world']!r}: give both the same world")
            self.stop.set()

    def run(self) -> None:
        self.learner_thread.start()
        self.world_thread = threading.Thread(target=self.check_learner_world, daemon=True)
        self.world_thread.start()
        self.check_sim_world()
        self._last_log, self._last_steps = time.monotonic(), 0
        if self.n_envs > 1:
            self.run_batched()
        while self.n_envs == 1 and not self.stop.is_set():
            self.run_episode()
            if 0 < self.p["max_episodes"] <= self.episodes:
                break
            self.log_progress()
        if not self.evaluate:  # the rows collected so far are whole transitions too
            self.queue_batch(self.packer.flush())
        self._drain_outbox(timeout=1.0)

    def _drain_outbox(self, timeout: float) -> None:
        deadline = time.monotonic() + timeout
        while any(len(o) for o, _ in self.outboxes) and time.monotonic() < deadline:
            self.flush_outbox()
            time.sleep(0.05)

    def close(self) -> None:
        # The world check first (it polls a client of the learner node), then executors before
        # contexts: otherwise the process may abort at exit.
        self.stop.set()
        if self.world_thread is not None:
            self.world_thread.join(timeout=2.0)
        self.learner_executor.shutdown(timeout_sec=2.0)
        if self.learner_thread.is_alive():
            self.learner_thread.join(timeout=2.0)
        self.sim_executor.shutdown(timeout_sec=2.0)
        for node in (self.sim_node, self.learner_node):
            node.destroy_node()
        for context in (self.sim_context, self.learner_context):
            context.try_shutdown()


def check_parameters(params: dict) -> None:
    if params["role"] not in ROLES:
        raise ValueError(f"role must be one of {', '.join(ROLES)}, got {params['role']!r}")
    if params["eval_goals"] not in ("targets", "training"):
        raise ValueError(f"eval_goals must be targets or training, got {params['eval_goals']!r}")
    if params["actor_id"] < 0:
        raise ValueError(f"actor_id must be >= 0, got {params['actor_id']}")
    for name in ("learner_domain", "sim_domain_base"):
        if not 0 <= params[name] <= 232:
            raise ValueError(f"{name} must be a ROS domain id in 0..232, got {params[name]}")
    if not 0 <= params["sim_domain_base"] + params["actor_id"] <= 232:
        raise ValueError("sim_domain_base + actor_id must be a ROS domain id in 0..232")
    if params["sim_domain_base"] + params["actor_id"] == params["learner_domain"]:
        raise ValueError("the sim domain (sim_domain_base + actor_id) equals learner_domain")
    for name in ("step_timeout", "reset_timeout", "max_backoff"):
        if not (params[name] > 0 and math.isfinite(params[name])):
            raise ValueError(f"{name} must be > 0, got {params[name]}")
    pace = params["explorer_steps_per_update"]
    if not (pace >= 0 and math.isfinite(pace)):
        raise ValueError(f"explorer_steps_per_update must be >= 0, got {pace}")
    for name in ("batch_size", "outbox_batches", "torch_threads", "n_envs"):
        if params[name] < 1:
            raise ValueError(f"{name} must be >= 1, got {params[name]}")
    if params["role"] == "evaluate" and params["n_envs"] != 1:
        raise ValueError(f"n_envs must be 1 for the evaluate role (the paper's agent 0 runs one "
                         f"episode at a time), got {params['n_envs']}")


def main(args: list[str] | None = None) -> int:
    args = sys.argv if args is None else args
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    try:
        params = read_parameters(args)
        check_parameters(params)
        actor = Actor(params, args, stop)
    except (ValueError, WorldError) as err:
        print(f"actor: {err}", file=sys.stderr)
        return 2
    try:
        actor.run()
        if actor.world_error is not None:
            raise actor.world_error
    except (BatchRefused, WorldMismatch) as err:  # e.g. the sim's n_envs or world differs
        print(f"actor: {err}", file=sys.stderr)
        return 2
    finally:
        actor.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
