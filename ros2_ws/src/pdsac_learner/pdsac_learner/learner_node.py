"""PDSAC learner node: one replay, one agent, K actors on the learner domain.

`ros2 run pdsac_learner learner --ros-args -p method:=pdsac-p -p world:=env1 -p run_dir:=runs/x`

- Ingestion runs on its own executor thread: every /pdsac/experience TransitionBatch is
  validated (dimensions, lengths, finite numbers, actions in [-1, 1], observations within the
  task's NavTask.observation_bounds(), n-step rewards within the task's bounds, n_steps in
  1..n_step, known exploring actor) and either added to the
  (thread-safe) replay or dropped with a counter and a throttled log line.
- The main thread trains at `replay_ratio` updates per inserted transition once the replay holds
  `min_replay` (sac.ReplayRatio: the learner waits when the actors are behind), publishes
  PolicyWeights every `weights_every` updates (reliable + transient local, depth 1), writes a
  checkpoint every `checkpoint_every` updates and at exit (atomic, newest `keep_checkpoints`
  kept), and stops at `max_updates` or SIGINT / SIGTERM.
- auth_key_file (or $HYDRONE_AUTH_KEY_FILE) set: only experience and episodes signed for this
  process's run nonce, not replayed, are taken (pdsac_learner.auth); weights are signed, and a
  version-0 PolicyWeights without data announces the nonce at start. Per actor session
  bookkeeping and rejections by kind: run_dir/ingest/<nonce>.json.
- After max_updates it waits for `final_eval_episodes` evaluator episodes played with the final
  weights and writes their success rate to run_dir/final_eval.json.
- `resume:=true` continues from the newest checkpoint in run_dir: update counter, optimizers,
  temperature, PER beta schedule and policy version (the replay refills; see replay.py).
- `init_policy:=CKPT` starts a new run (not a resumed one) with that checkpoint's policy
  weights, e.g. a DAgger student (pdsac_learner.imitation); critics, temperature, optimizers
  and counters start fresh, and `critic_warmup:=N` holds the policy for the first N updates
  while the critics learn its values. The actors get the policy at once (version 1).
- Logs: console progress, run_dir/metrics.csv, run_dir/episodes.csv (every EpisodeStats; the
  evaluator's are the training curve), TensorBoard events in run_dir/tb.

The validation and bookkeeping are ROS-free (pdsac_learner.learner_core); this module is the
node. It is longer than the project's ~400 lines because the Learner class is one role, the
node's life cycle: parameters, ingestion callbacks, the training loop, publication, logs.
"""

from __future__ import annotations

import array
import signal
import sys
import threading
import time
from collections import deque
from pathlib import Path

import numpy as np
import yaml

from pdsac_learner.config import LearnerConfig
from pdsac_learner.csv_log import CsvLog
from pdsac_learner.learner_core import (  # noqa: F401  (tests and tools import them from here too)
    BatchValidator,
    CheckpointStore,
    InvalidBatch,
    reward_bounds,
    success_summary,
    write_json_atomic,
)

EPISODE_FIELDS = ("wall_time", "learner_updates", "actor_id", "role", "policy_version",
                  "episode", "episode_return", "steps", "outcome", "success", "final_distance",
                  "duration", "goal_x", "goal_y", "goal_z")


# --- ROS node ----------------------------------------------------------------------------------

def _yaml_params(path: Path) -> tuple[dict, dict]:
    """(ros__parameters, trailing comments as descriptions) of a ROS parameter file."""
    document = yaml.safe_load(path.read_text())
    params = dict(next(iter(document.values()))["ros__parameters"])
    comments = {}
    for line in path.read_text().splitlines():
        body, _, comment = line.partition("#")
        if ":" in body and comment:
            comments[body.split(":", 1)[0].strip()] = comment.strip()
    return params, comments


def _learner_yaml() -> Path:
    try:
        from ament_index_python.packages import get_package_share_directory

        installed = Path(get_package_share_directory("pdsac_learner")) / "config" / "learner.yaml"
        if installed.is_file():
            return installed
    except (ImportError, LookupError):
        pass
    return Path(__file__).resolve().parent.parent / "config" / "learner.yaml"


TRAIN_LOCAL_ONLY = ("env", "max_episode_steps")  # LearnerConfig fields the node does not use


def read_parameters(node) -> tuple[LearnerConfig, dict]:
    """(LearnerConfig, node-only params), declared as read-only ROS parameters with
    descriptors: learner.yaml's node parameters, then `method` and `profile`, then one per
    other LearnerConfig field (but TRAIN_LOCAL_ONLY), its default the value of pdsac.yaml with
    that profile (`tuned` unless -p profile:= says otherwise) and the method's preset, its
    description the YAML's comment. -p values are checked as LearnerConfig.replace does."""
    from rcl_interfaces.msg import ParameterDescriptor

    from pdsac_learner.config import DEFAULT_PROFILE, FIELDS, field_docs, load_config

    def declare(name, default, description):
        descriptor = ParameterDescriptor(description=description, read_only=True,
                                         dynamic_typing=True)
        return node.declare_parameter(name, default, descriptor).value

    docs = field_docs()
    learner_yaml, learner_docs = _yaml_params(_learner_yaml())
    node_params = {k: declare(k, v, learner_docs.get(k, k)) for k, v in learner_yaml.items()}
    method = declare("method", load_config().method, docs["method"])
    profile = declare("profile", DEFAULT_PROFILE, docs["profile"])
    preset = load_config(method, profile=profile)  # ValueError (one line): unknown method ...
    defaults = preset.to_dict()
    cfg = preset.replace(**{name: declare(name, defaults[name], docs.get(name, name))
                            for name in FIELDS
                            if name not in ("method", "profile", *TRAIN_LOCAL_ONLY)})
    for key in ("weights_every", "keep_checkpoints", "n_actors",
                "max_batch_rows", "final_eval_episodes"):
        if not isinstance(node_params[key], int) or isinstance(node_params[key], bool):
            raise ValueError(f"parameter '{key}' must be an integer, got {node_params[key]!r}")
    if node_params["weights_every"] < 1 or node_params["max_batch_rows"] < 1:
        raise ValueError("weights_every and max_batch_rows must be >= 1")
    return cfg, node_params


def check_overrides(node) -> None:
    """ValueError (one line) for a -p / --params-file key the node did not declare: rclpy would
    ignore it silently, so a typo would run with the default. pdsac.yaml itself may be the
    params file: its profiles.* / presets.* tables and train_local's keys are not parameters."""
    # rclpy has no public accessor for a node's parameter overrides.
    unknown = sorted(k for k in set(node._parameter_overrides) - set(node._parameters)
                     if not k.startswith(("profiles.", "presets.")) and k not in TRAIN_LOCAL_ONLY)
    if "learner_domain" in unknown:
        raise ValueError("parameter 'learner_domain' is gone: the learner joins the domain of "
                         "its ROS_DOMAIN_ID environment variable")
    if unknown:
        raise ValueError(f"unknown parameter {unknown[0]!r}")


def policy_message(agent, version: int, stamp):
    from hydrone_msgs.msg import PolicyWeights

    from pdsac_learner.policy import flatten_policy

    architecture, data = flatten_policy(agent.policy)
    msg = PolicyWeights()
    msg.stamp, msg.version, msg.learner_updates = stamp, version, agent.updates
    msg.architecture = architecture
    flat = array.array("f")
    flat.frombytes(data.tobytes())
    msg.data = flat
    return msg


class Learner:
    """The node's state and its two loops (ingestion callbacks, training in the main thread)."""

    def __init__(self, node, cfg: LearnerConfig, params: dict, stop: threading.Event) -> None:
        import torch
        from hydrone_msgs.msg import EpisodeStats, PolicyWeights, TransitionBatch
        from hydrone_sim.config import load_sim_params
        from hydrone_sim.generator import resolve_world
        from hydrone_sim.task import NavTask
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

        from pdsac_learner.replay import make_replay
        from pdsac_learner.sac import Agent, ReplayRatio, updates_per_transition

        self.node, self.cfg, self.p, self.stop = node, cfg, params, stop
        self.log = node.get_logger()
        torch.set_num_threads(cfg.torch_threads)
        torch.manual_seed(cfg.seed)
        sim_cfg, task_cfg = load_sim_params(params["sim_config"] or None)
        task = NavTask(resolve_world(cfg.world), task_cfg, sim_cfg)  # random: a preview room
        self.obs_dim, self.act_dim = task.obs_dim, task.act_dim
        n_actors = params["n_actors"] or cfg.n_explorers + 1
        self.validate = BatchValidator(
            self.obs_dim, self.act_dim, cfg.n_step,
            reward_bounds(task_cfg, sim_cfg, cfg.n_step, cfg.gamma),
            explorer_ids=range(1, n_actors), max_rows=params["max_batch_rows"],
            obs_bounds=task.observation_bounds())
        self.known_actors = frozenset(range(n_actors))
        from pdsac_learner.auth import Authenticator, key_file, load_key

        key_path = key_file(params["auth_key_file"])  # AuthError (a ValueError): one line
        self.auth = Authenticator(load_key(key_path) if key_path else None)
        self.agent = Agent(cfg, self.obs_dim, self.act_dim, mirror=task.mirror(),
                           log=self.log.warning)  # compile fallback: one warning line
        self.replay = make_replay(cfg, self.obs_dim, self.act_dim)
        # Paced (explorer_steps_per_update > 0): K * D transitions per update, K the explorers.
        self.ratio = ReplayRatio(updates_per_transition(cfg, n_actors - 1), cfg.min_replay)

        self.run_dir = Path(params["run_dir"]).expanduser()
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.checkpoints = CheckpointStore(self.run_dir, params["keep_checkpoints"])
        self.version = 0
        self.env_steps_before = 0  # transitions ingested by earlier runs (resume)
        self._restore_or_refuse()
        self.start_updates = self.agent.updates
        self.metrics: dict[str, float] = {}
        self._last_report = (time.monotonic(), self.agent.updates, self.env_steps_before)

        # ingestion state (written by the executor thread)
        self.lock = threading.Lock()
        self.data_ready = threading.Event()
        self.inserted = 0
        self.rejected = 0
        self.reject_reasons: dict[str, int] = {}
        self.last_reject_log = 0.0
        self.lag_sum = self.lag_batches = 0
        self.last_sequence: dict[int, int] = {}
        self.missing_batches = 0
        # Authentic batches per (actor_id, actor_session): run_dir/ingest/<nonce>.json
        from pdsac_learner.ingest import IngestLog

        self.ingest = IngestLog(self.run_dir / "ingest", self.auth.nonce, self.auth.enabled)
        self.rejected_episodes = 0
        self.eval_returns: deque = deque(maxlen=100)  # the paper's moving-average window
        self.eval_successes: deque = deque(maxlen=100)
        self.final_eval: list[tuple[float, bool]] = []
        self.final_version = None

        reliable = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                              reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.weights_pub = node.create_publisher(PolicyWeights, "/pdsac/policy", latched)
        node.create_subscription(TransitionBatch, "/pdsac/experience", self.on_batch, reliable)
        node.create_subscription(EpisodeStats, "/pdsac/episodes", self.on_episode, reliable)

        self._open_logs()
        if self.version > 0 or self.auth.enabled:  # resumed: actors get the restored weights
            self.publish_weights(bump=False)  # at once; version 0: announces the run nonce
        self.log.info(f"experience and weights {'signed' if self.auth.enabled else 'NOT signed'}"
                      f" (auth key {key_path or 'none'}), run nonce {self.auth.nonce:016x}")

    # --- checkpoints -----------------------------------------------------------------------
    def _restore_or_refuse(self) -> None:
        from pdsac_learner.checkpoint import CheckpointError, load_checkpoint

        candidates = self.checkpoints.paths()
        if candidates and not self.p["resume"]:
            raise ValueError(f"{self.run_dir} already has checkpoints; pass resume:=true "
                             "or use a new run_dir")
        if not candidates:  # a new run
            if self.p["resume"]:
                self.log.info(f"resume: no checkpoint in {self.run_dir} yet, starting fresh")
            self._init_policy()
            return
        for latest in reversed(candidates):  # newest first; an unreadable one is skipped
            try:
                extra = load_checkpoint(latest, self.agent)["extra"]
                break
            except CheckpointError as err:
                self.log.warning(f"resume: skipping {latest.name}: {err}")
                failure = err
        else:
            raise ValueError(f"cannot resume from {self.checkpoints.dir}: {failure}")
        self.version = int(extra.get("policy_version", 0))
        self.env_steps_before = int(extra.get("env_steps", 0))
        self.replay.set_progress(self.agent.updates / self.cfg.max_updates)
        self.log.info(f"resumed from {latest.name}: {self.agent.updates} updates, "
                      f"policy version {self.version}")

    def _init_policy(self) -> None:
        """A new run's policy from init_policy (a resumed run has its own in its checkpoint)."""
        from pdsac_learner.checkpoint import load_policy

        if not self.p["init_policy"]:
            return
        path = Path(self.p["init_policy"]).expanduser()
        load_policy(path, self.agent)  # CheckpointError (a ValueError): one line
        self.version = 1  # published at start, so the actors fly it from their first step
        self.log.info(f"policy from {path}; critic warm-up of {self.cfg.critic_warmup} updates")

    def save_checkpoint(self) -> None:
        from pdsac_learner.checkpoint import save_checkpoint

        path = self.checkpoints.path_for(self.agent.updates)
        save_checkpoint(path, self.agent, {"policy_version": self.version,
                                           "env_steps": self.env_steps(),
                                           "method": self.cfg.method,
                                           "world": self.cfg.world})
        self.checkpoints.prune()

    # --- logs ------------------------------------------------------------------------------
    def _open_logs(self) -> None:
        from torch.utils.tensorboard import SummaryWriter

        from pdsac_learner.sac import METRIC_NAMES

        self.metric_names = METRIC_NAMES
        self.metrics_csv = CsvLog(self.run_dir / "metrics.csv", (
            "wall_time", "updates", "env_steps", "replay_size", "updates_per_s",
            "env_steps_per_s", "policy_version", "policy_lag", "accepted_batches",
            "rejected_batches", "missing_batches", "eval_return_mean", "eval_success_rate",
            *METRIC_NAMES))
        self.episodes_csv = CsvLog(self.run_dir / "episodes.csv", EPISODE_FIELDS)
        self.tb = SummaryWriter(log_dir=str(self.run_dir / "tb"))
        write_json_atomic(self.run_dir / "config.json",
                          {"learner": self.cfg.to_dict(), "node": self.p, "obs_dim": self.obs_dim,
                           "act_dim": self.act_dim})
        self.accepted_batches = 0

    def env_steps(self) -> int:
        return self.env_steps_before + self.inserted

    # --- ingestion (executor thread) -------------------------------------------------------
    def on_batch(self, msg) -> None:
        forged = self.auth.check(msg, msg.sequence)
        if forged:
            self._reject(forged)
            return
        session = self.ingest.seen(msg.actor_id, msg.actor_session, msg.sequence)
        try:
            rows = self.validate(msg)
        except InvalidBatch as err:
            self.ingest.count(session, accepted=False)
            self._reject(str(err))
            return
        self.ingest.count(session, accepted=True)
        self.replay.add(rows["obs"], rows["actions"], rows["rewards"], rows["next_obs"],
                        rows["n_steps"], rows["terminated"], rows.get("priorities"))
        with self.lock:
            self.inserted += len(rows["rewards"])
            self.accepted_batches += 1
            self.lag_sum += max(0, self.version - int(msg.policy_version))
            self.lag_batches += 1
            previous = self.last_sequence.get(msg.actor_id)
            if previous is not None and msg.sequence > previous + 1:
                self.missing_batches += msg.sequence - previous - 1
            self.last_sequence[msg.actor_id] = int(msg.sequence)
        self.data_ready.set()
        if self.ingest.due():
            self.write_ingest()

    def write_ingest(self) -> None:
        """run_dir/ingest/<run nonce>.json (pdsac_learner.ingest; read by pdsac_learner.chaos)."""
        with self.lock:
            counts = (self.rejected, dict(self.reject_reasons), self.rejected_episodes)
        self.ingest.write(*counts)

    def _reject(self, reason: str) -> None:
        with self.lock:
            self.rejected += 1
            kind = reason.split(" ")[0]
            self.reject_reasons[kind] = self.reject_reasons.get(kind, 0) + 1
            now = time.monotonic()
            if now - self.last_reject_log < 5.0:
                return
            self.last_reject_log = now
            count = self.rejected
        self.log.warning(f"rejected {count} experience batches so far (last: {reason})")

    def on_episode(self, msg) -> None:
        if msg.actor_id not in self.known_actors:
            return
        forged = self.auth.check(msg, msg.episode)
        if forged:
            with self.lock:
                self.rejected_episodes += 1
            self.log.warning(f"rejected {self.rejected_episodes} episode messages so far "
                             f"(last: {forged})", throttle_duration_sec=5.0)
            return
        success = msg.outcome == type(msg).OUTCOME_ARRIVED  # the message's own constants
        row = {"wall_time": f"{time.time():.3f}", "learner_updates": self.agent.updates,
               "actor_id": msg.actor_id, "role": msg.role, "policy_version": msg.policy_version,
               "episode": msg.episode, "episode_return": f"{msg.episode_return:.3f}",
               "steps": msg.steps, "outcome": msg.outcome, "success": int(success),
               "final_distance": f"{msg.final_distance:.3f}", "duration": f"{msg.duration:.1f}",
               "goal_x": f"{msg.goal.x:.3f}", "goal_y": f"{msg.goal.y:.3f}",
               "goal_z": f"{msg.goal.z:.3f}"}
        with self.lock:
            self.episodes_csv.write(row)
            if msg.role != "evaluate" or msg.outcome == type(msg).OUTCOME_ABORTED:
                return
            self.eval_returns.append(float(msg.episode_return))
            self.eval_successes.append(success)
            self.tb.add_scalar("eval/episode_return", msg.episode_return, self.agent.updates)
            self.tb.add_scalar("eval/success", float(success), self.agent.updates)
            # The paper's Fig. 3: moving average (window 100) of the evaluator's return.
            self.tb.add_scalar("eval/return_ma100", float(np.mean(self.eval_returns)),
                               self.agent.updates)
            if self.final_version is not None and msg.policy_version == self.final_version:
                self.final_eval.append((float(msg.episode_return), success))

    # --- training (main thread) ------------------------------------------------------------
    def publish_weights(self, bump: bool = True) -> None:
        if bump:
            self.version += 1
        stamp = self.node.get_clock().now().to_msg()
        msg = policy_message(self.agent, self.version, stamp)
        if self.version == 0:  # no weights yet: the message only announces the nonce
            msg.architecture, msg.data = "", array.array("f")
        self.auth.sign_weights(msg)
        self.weights_pub.publish(msg)

    def owed_updates(self) -> int:
        with self.lock:
            inserted = self.inserted
        if len(self.replay) < self.cfg.batch_size:
            return 0
        return self.ratio.owed(self.agent.updates - self.start_updates, inserted)

    def train(self) -> None:
        cfg, p = self.cfg, self.p
        max_updates = cfg.max_updates
        self._last_report = (time.monotonic(), self.agent.updates, self.env_steps())
        d = cfg.explorer_steps_per_update
        paced = f" (explorers paced to {d:g} steps per update each)" if d > 0 else ""
        self.log.info(f"training {cfg.method} on {cfg.world}: {self.agent.updates}/"
                      f"{max_updates} updates, replay ratio {self.ratio.ratio:.4g}{paced}, "
                      f"min_replay {cfg.min_replay}, run_dir {self.run_dir}")
        while not self.stop.is_set() and self.agent.updates < max_updates:
            owed = min(self.owed_updates(), max_updates - self.agent.updates, 50)
            if owed == 0:
                self.data_ready.wait(timeout=0.05)
                self.data_ready.clear()
            for _ in range(owed):
                self.metrics = self.update_once()
                if self.stop.is_set():
                    break
            if time.monotonic() - self._last_report[0] >= p["log_every"]:
                self.report()

    def report(self) -> None:
        """One progress line, metrics.csv row and TensorBoard point (rates since the last)."""
        now = time.monotonic()
        then, updates, steps = self._last_report
        dt = max(now - then, 1e-6)
        self.log_progress(self.metrics, (self.agent.updates - updates) / dt,
                          (self.env_steps() - steps) / dt)
        self._last_report = (now, self.agent.updates, self.env_steps())

    def update_once(self) -> dict[str, float]:
        cfg, p = self.cfg, self.p
        batch = self.replay.sample(cfg.batch_size)
        metrics, priorities = self.agent.update(batch)
        if self.replay.prioritized:
            self.replay.update_priorities(batch["indexes"], priorities)
        updates = self.agent.updates
        self.replay.set_progress(min(1.0, updates / cfg.max_updates))
        if updates % p["weights_every"] == 0:
            self.publish_weights()
        if cfg.checkpoint_every and updates % cfg.checkpoint_every == 0:
            self.save_checkpoint()
        return metrics

    def log_progress(self, metrics: dict, updates_per_s: float, steps_per_s: float) -> None:
        with self.lock:
            lag = self.lag_sum / self.lag_batches if self.lag_batches else float("nan")
            self.lag_sum = self.lag_batches = 0
            eval_mean = float(np.mean(self.eval_returns)) if self.eval_returns else float("nan")
            success = (100.0 * float(np.mean(self.eval_successes)) if self.eval_successes
                       else float("nan"))
            n_eval = len(self.eval_returns)
            row = {"wall_time": f"{time.time():.3f}", "updates": self.agent.updates,
                   "env_steps": self.env_steps(), "replay_size": len(self.replay),
                   "updates_per_s": f"{updates_per_s:.2f}", "env_steps_per_s": f"{steps_per_s:.1f}",
                   "policy_version": self.version, "policy_lag": f"{lag:.2f}",
                   "accepted_batches": self.accepted_batches, "rejected_batches": self.rejected,
                   "missing_batches": self.missing_batches,
                   "eval_return_mean": f"{eval_mean:.2f}", "eval_success_rate": f"{success:.1f}",
                   **{k: f"{v:.5g}" for k, v in metrics.items()}}
            self.metrics_csv.write(row)
            step = self.agent.updates
            self.tb.add_scalar("learner/updates_per_s", updates_per_s, step)
            self.tb.add_scalar("learner/env_steps_per_s", steps_per_s, step)
            self.tb.add_scalar("learner/replay_size", len(self.replay), step)
            if lag == lag:
                self.tb.add_scalar("learner/policy_lag", lag, step)
            for key, value in metrics.items():
                self.tb.add_scalar(f"loss/{key}", value, step)
            rejected = self.rejected
        self.log.info(
            f"updates {self.agent.updates}/{self.cfg.max_updates} ({updates_per_s:.1f}/s) | "
            f"env steps {self.env_steps()} ({steps_per_s:.0f}/s) | replay {len(self.replay)} | "
            f"policy v{self.version} lag {lag:.1f} | eval return {eval_mean:.1f} "
            f"success {success:.0f}% ({n_eval} ep) | rejected {rejected}")

    def final_evaluation(self) -> dict | None:
        """Waits for final_eval_episodes evaluator episodes of the final weights."""
        wanted = self.p["final_eval_episodes"]
        if wanted <= 0 or self.stop.is_set():
            return None
        with self.lock:
            self.final_version = self.version
        self.log.info(f"final evaluation: waiting for {wanted} evaluator episodes with policy "
                      f"v{self.version}")
        deadline = time.monotonic() + self.p["final_eval_timeout"]
        while not self.stop.is_set() and time.monotonic() < deadline:
            with self.lock:
                if len(self.final_eval) >= wanted:
                    break
            time.sleep(0.2)
        with self.lock:
            episodes = self.final_eval[:wanted]
        summary = success_summary([r for r, _ in episodes], [s for _, s in episodes])
        summary.update({"method": self.cfg.method, "world": self.cfg.world,
                        "policy_version": self.version, "learner_updates": self.agent.updates,
                        "env_steps": self.env_steps(), "requested_episodes": wanted})
        write_json_atomic(self.run_dir / "final_eval.json", summary)
        self.log.info(f"final evaluation: success {summary['success_rate']:.1f}% over "
                      f"{summary['episodes']} episodes, return {summary['return_mean']:.1f} +- "
                      f"{summary['return_std']:.1f}")
        return summary

    def close(self) -> None:
        self.report()  # the final state is the last metrics.csv row
        self.write_ingest()
        self.save_checkpoint()
        with self.lock:
            self.tb.close()
            self.metrics_csv.close()
            self.episodes_csv.close()


def main(args: list[str] | None = None) -> int:
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    args = sys.argv if args is None else args
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())

    # One context on the environment's ROS_DOMAIN_ID (the learner joins one domain).
    context = Context()
    rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = Node("learner", context=context)
    try:
        cfg, params = read_parameters(node)
        check_overrides(node)
        learner = Learner(node, cfg, params, stop)
    except ValueError as err:
        print(f"learner: {err}", file=sys.stderr)
        node.destroy_node()
        context.try_shutdown()
        return 2
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)

    def spin() -> None:
        try:
            executor.spin()
        except ExternalShutdownException:
            pass

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    try:
        learner.train()
        if learner.agent.updates >= cfg.max_updates:
            learner.publish_weights()
            learner.final_evaluation()
    finally:
        learner.close()
        node.get_logger().info(f"stopped at {learner.agent.updates} updates; "
                               f"{learner.rejected} batches rejected")
        executor.shutdown(timeout_sec=2.0)
        spinner.join(timeout=2.0)
        node.destroy_node()
        context.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
