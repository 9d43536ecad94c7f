"""DAgger (Ross, Gordon and Bagnell, AISTATS 2011): a mapless policy taught by the privileged
expert (pdsac_learner.evaluation.expert) on generated rooms. The student sees what every policy
here sees (the scan, the goal's distance and bearings: NavTask.observe); only its teacher knows
the map. ROS-free and in process.

    python -m pdsac_learner.imitation --out DIR [--seed 0] [--rooms 40] [--episodes 25]
        [--iterations 5] [--epochs 10] [--method pdsac-p] [--world random]
        [--sim-param KEY:=VALUE ...] [--no-expert-reverse] [--expert-turn-scale RAD] [--mirror]
        [--loss mse|l1] [--student mlp|gru [--fit-flights 8]] [--monitor MARGIN]

Iteration 0 flies the expert; every later one flies the student of the one before. Each flight
is `episodes` navigation-protocol draws (starts anywhere, goals >= 3 m away, both reachable) in
each of `rooms` generated rooms (rng [ROOM_SEED, seed, room]: never the held-out rooms' seed;
--world NAME: that one world instead, `rooms` x `episodes` flights in it), and every frame
it sees is labelled with the expert's action there. The student is fit to all frames so far
(the aggregate): the squared error of its deterministic action (tanh of the mean) to the
label (--loss l1: the absolute error, whose minimiser is the labels' median, not their mean:
where the teacher turns left in some frames and right in others that look the same, the
student picks the likelier side instead of flying straight between them), Adam (its rate and
batch in pdsac_learner.imitation_fit), `epochs` passes per iteration. It is the policy of a
learner Agent of `method` (config/pdsac.yaml, tuned profile), so each checkpoint is an
ordinary learner checkpoint that evaluation, the navigator and export read (a --student gru
checkpoint: evaluation only, export refuses it).

Writes (atomically; a rerun with the same arguments continues after the last whole iteration,
exactly as the uninterrupted run would: the fit's shuffling state is in each checkpoint):
    DIR/checkpoints/ckpt_<iteration>.pt  (extra: method "dagger", iteration, frames)
    DIR/imitation.csv  one row per iteration: the flight's episodes and outcomes (iteration 0:
        the expert's), the aggregate's frames, the last pass's loss, seconds
    DIR/frames.npz  the aggregate (observations, labels and each flight's frame count
        `lengths`, in order; not for committing)
    DIR/config.json  the arguments
    DIR/sim_params.yaml  with --sim-param: config/sim.yaml with them (train.sh's file), so that
        evaluation, export and the navigator fly the student with the sensors it learned with
--mirror fits the student to every frame and its left-right mirror image (NavTask.mirror(): the
scan reversed, the yaw error and the turn negated), twice the data and a symmetric student.
--no-expert-reverse and --expert-turn-scale change the teacher's labels (evaluation.expert.Expert:
forward only; a turn proportional to the heading error), docs/worlds.md has what they did.
--student gru: a student with a memory (policy.RecurrentPolicy: a GRU over the flight so far,
reset at each episode's start), fit along whole flights (batches of SEQUENCES flights, the loss
averaged over their frames) instead of shuffled frames; the reactive student (mlp, the method's
policy) stalls where its turn changes sign with its heading (docs/experiments.md E29).
--fit-flights N: N flights per batch of the GRU's fit (default imitation_fit.SEQUENCES): fewer,
larger steps, the fit (most of an iteration's time) cheaper per frame (make bench-imitation).
--monitor MARGIN (m): the student's flights go through hydrone_sim.monitor.CollisionMonitor (its
forward command limited where the scan's outline would come nearer than collision_range +
MARGIN), so a flight that would end at a collision goes on from the wall and the teacher
labels how to get away from it; the labels stay the teacher's, unlimited. Score such a student
with the same monitor (generalization --monitor MARGIN).
`python -m pdsac_learner.imitation_capacity --out DIR 256,256 512,512,512` fits fresh students of
those sizes to DIR/frames.npz and scores them on held-out flights (DIR/capacity.csv);
`python -m pdsac_learner.imitation_anneal --out DIR` fits DIR's last student further at a
falling rate (DIR/checkpoints/annealed_<n>.pt).
Bad input: one line, exit 2. Score a checkpoint with
`python -m pdsac_learner.evaluation.generalization --checkpoint DIR/checkpoints/ckpt_4.pt`.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from pdsac_learner.imitation_fit import LOSSES, SEQUENCES, fit, fit_batches, fit_sequences, mirrored

ROOM_SEED = 23  # the rooms' rng is [ROOM_SEED, seed, room]; the held-out rooms' 22_000_022
STUDENTS = ("mlp", "gru")  # the method's policy, or policy.RecurrentPolicy
METHOD = "dagger"  # the checkpoints' extra["method"]
# what a config.json from before an option existed meant by its absence (resume, anneal)
CONFIG_DEFAULTS = {"world": "random", "expert_reverse": True, "expert_turn_scale": 0.0,
                   "mirror": False, "loss": "mse", "student": "mlp", "monitor": None,
                   "fit_flights": SEQUENCES}
FIELDS = ("iteration", "flown_by", "episodes", "arrived", "collisions", "timeouts",
          "success_rate", "frames", "loss", "seconds")


class ImitationError(ValueError):
    """Bad arguments or a foreign output folder, in one line."""


def rooms(seed: int, n: int, world: str = "random") -> list:
    """The n generated training rooms of a seed; for a world file or name, [that world]."""
    from hydrone_sim.generator import generate, is_generator_spec, load_spec
    from hydrone_sim.world import WorldError, load_world

    try:
        if not is_generator_spec(world):
            return [load_world(world)]
        s = load_spec(world)
    except WorldError as err:
        raise ImitationError(" ".join(str(err).split())) from None
    return [generate(s, np.random.default_rng([ROOM_SEED, seed, i]), f"train{i:02d}")
            for i in range(n)]


def _episode(task, expert, rng):
    """A navigation-protocol draw whose start reaches its goal (the expert plans it)."""
    from hydrone_sim.task import yaw_pitch

    for _ in range(100):
        start, goal = task.sample_episode(rng)
        expert.plan(task.world, goal)
        if expert.reaches(start[0]):
            return start[0], yaw_pitch(start[1])[0], goal
    raise ImitationError(f"no reachable episode in 100 draws in {task.world.name}")


class _Labelled:
    """The policy a flight is flown by (the student; None: the expert) for
    evaluation.loop.run_trial, with every observation it is shown kept and labelled with the
    expert's action there."""

    def __init__(self, expert, student) -> None:
        self.expert, self.student = expert, student
        self.observations: list[np.ndarray] = []
        self.labels: list[np.ndarray] = []
        self.starts: list[int] = []  # each flight's first frame

    def reset(self) -> None:
        """run_trial starts a flight: a recurrent student forgets the one before."""
        self.starts.append(len(self.observations))
        if callable(getattr(self.student, "reset", None)):
            self.student.reset()

    def see_frame(self, frame, goal, task) -> None:
        self.expert.see_frame(frame, goal, task)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        label = self.expert(obs)
        self.observations.append(np.array(obs, dtype=np.float32))
        self.labels.append(label)
        return label if self.student is None else self.student.act(obs, deterministic=True)


def fly(world, student, expert, episodes: int, rng, sim_params: dict | None = None):
    """episodes flights in world by student (None: the expert), every frame labelled by the
    expert: (observations float32[N, obs], labels float32[N, 3], outcomes, each flight's frame
    count int64[episodes])."""
    from pdsac_learner.evaluation.backends import InProcessSim
    from pdsac_learner.evaluation.loop import run_trial
    from pdsac_learner.evaluation.navigation import navigation_task
    from pdsac_learner.evaluation.trials import Trial

    task = navigation_task(world, {**(sim_params or {}), "shaping": 0.0})
    sim = InProcessSim(world, task.sim_config)
    policy, outcomes = _Labelled(expert, student), []
    try:
        for e in range(episodes):
            start, yaw, goal = _episode(task, expert, rng)
            trial = Trial(e, 0, tuple(goal), int(rng.integers(2**31)), tuple(start), yaw)
            result, _ = run_trial(sim, task, policy, trial)
            outcomes.append(result.outcome)
    finally:
        sim.close()
    lengths = np.diff(np.array(policy.starts + [len(policy.observations)], dtype=np.int64))
    return (np.array(policy.observations, dtype=np.float32).reshape(-1, task.obs_dim),
            np.array(policy.labels, dtype=np.float32).reshape(-1, task.act_dim), outcomes,
            lengths)


def _write_npz(path: Path, **arrays) -> None:
    from pdsac_learner.atomic import write_atomic

    write_atomic(path, lambda f: np.savez(f, **arrays))  # streamed: no copy in memory


def _resume(out: Path, config: dict, agent):
    """(next iteration, observations, labels, lengths, rows, the fit's shuffling state or None)
    from a folder this config wrote."""
    from pdsac_learner.checkpoint import load_checkpoint

    cfg_path = out / "config.json"
    if not cfg_path.is_file():
        if (out / "checkpoints").exists():
            raise ImitationError(f"{out} has checkpoints but no config.json: not an imitation "
                                 f"folder")
        return 0, None, None, None, [], None
    try:
        old = json.loads(cfg_path.read_text())
    except ValueError:
        raise ImitationError(f"{cfg_path} is unreadable") from None
    old = {**CONFIG_DEFAULTS, **old}
    if {k: v for k, v in old.items() if k != "iterations"} != {
            k: v for k, v in config.items() if k != "iterations"}:
        raise ImitationError(f"{out} was made with other arguments ({cfg_path}); use another "
                             f"--out")
    done = sorted(int(p.stem.split("_")[1]) for p in (out / "checkpoints").glob("ckpt_*.pt"))
    if not done or not (out / "frames.npz").is_file():
        return 0, None, None, None, [], None
    with np.load(out / "frames.npz") as data:
        observations, labels = data["observations"], data["labels"]
        # written before the flights' lengths were kept: one block (only the mlp student
        # reads them as a count of frames)
        lengths = (data["lengths"] if "lengths" in data.files
                   else np.array([len(observations)], dtype=np.int64))
    payload = load_checkpoint(out / "checkpoints" / f"ckpt_{done[-1]}.pt", agent)
    rows = []
    if (out / "imitation.csv").is_file():
        import csv

        with (out / "imitation.csv").open() as f:
            rows = [r for r in csv.DictReader(f) if int(r["iteration"]) <= done[-1]]
    return (done[-1] + 1, observations, labels, lengths, rows,
            payload.get("extra", {}).get("fit_rng"))


def train(out: str | Path, seed: int = 0, n_rooms: int = 40, episodes: int = 25,
          iterations: int = 5, epochs: int = 10, method: str = "pdsac-p",
          sim_params: dict | None = None, echo=print, world: str = "random",
          expert_reverse: bool = True, expert_turn_scale: float = 0.0,
          mirror: bool = False, loss: str = "mse", student: str = "mlp",
          monitor: float | None = None, fit_flights: int = SEQUENCES) -> list[dict]:
    """Runs (or continues) DAgger into out; returns imitation.csv's rows."""
    import torch
    from hydrone_sim.config import write_params_file

    from pdsac_learner.atomic import write_csv_atomic, write_text_atomic
    from pdsac_learner.checkpoint import save_checkpoint
    from pdsac_learner.evaluation.expert import Expert
    from pdsac_learner.evaluation.trials import EvaluationError

    for name, value, low in (("rooms", n_rooms, 1), ("episodes", episodes, 1),
                             ("iterations", iterations, 1), ("epochs", epochs, 1),
                             ("fit-flights", fit_flights, 1)):
        if value < low:
            raise ImitationError(f"--{name} must be >= {low}, got {value}")
    if loss not in LOSSES:
        raise ImitationError(f"--loss must be one of {', '.join(LOSSES)}, got {loss!r}")
    if student not in STUDENTS:
        raise ImitationError(f"--student must be one of {', '.join(STUDENTS)}, got {student!r}")
    if fit_flights != SEQUENCES and student != "gru":
        raise ImitationError("--fit-flights is the GRU student's batch: use it with --student gru")
    out = Path(out)
    sim_params = dict(sim_params or {})
    config = {"seed": seed, "rooms": n_rooms, "episodes": episodes, "iterations": iterations,
              "epochs": epochs, "method": method, "sim_params": sim_params, "world": world,
              "expert_reverse": expert_reverse, "expert_turn_scale": expert_turn_scale,
              "mirror": mirror, "loss": loss, "student": student, "monitor": monitor,
              "fit_flights": fit_flights}
    task, agent = student_agent(method, sim_params, student, seed)
    try:
        expert = Expert(expert_reverse, expert_turn_scale)
    except EvaluationError as err:
        raise ImitationError(str(err)) from None
    if monitor is not None:
        from hydrone_sim.monitor import CollisionMonitor, Monitored

        try:
            limiter = CollisionMonitor(task, margin=monitor)
        except ValueError as err:
            raise ImitationError(f"--monitor: {err}") from None
    worlds = rooms(seed, n_rooms, world)
    if len(worlds) == 1 and n_rooms > 1:  # one world: its share of the flights
        episodes *= n_rooms
    start, observations, labels, lengths, rows, fit_rng = _resume(out, config, agent)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "config.json", json.dumps(config, indent=1) + "\n")
    if sim_params:
        write_params_file(out / "sim_params.yaml",
                          [f"{k}:={json.dumps(v)}" for k, v in sim_params.items()])
    generator = torch.Generator().manual_seed(seed)
    if fit_rng is not None:  # a resumed run shuffles as the uninterrupted one would
        generator.set_state(fit_rng)
    mirror_map = task.mirror() if mirror else None
    for it in range(start, iterations):
        began = time.monotonic()
        rng = np.random.default_rng([seed, it])
        flyer = None if it == 0 else agent.policy
        if flyer is not None and monitor is not None:
            flyer = Monitored(flyer, limiter)
        flown, outcomes = [], []
        for world in worlds:
            o, y, res, n = fly(world, flyer, expert, episodes, rng, sim_params)
            flown.append((o, y, n))
            outcomes += res
        new = [np.concatenate(parts) for parts in zip(*flown, strict=True)]
        observations, labels, lengths = new if observations is None else [
            np.concatenate(pair) for pair in zip((observations, labels, lengths), new, strict=True)]
        fit_lengths = np.concatenate([lengths, lengths]) if mirror else lengths
        if student == "gru":  # the mirror images made batch by batch: no copy of the aggregate
            fit_loss = fit_sequences(agent.policy, observations, labels, lengths, epochs,
                                     generator, loss, sequences=fit_flights, mirror=mirror_map)
        else:
            fit_loss = fit(agent.policy, *(mirrored(observations, labels, mirror_map) if mirror
                                           else (observations, labels)), epochs, generator, loss)
        agent.updates += epochs * fit_batches(fit_lengths, int(fit_lengths.sum()), student,
                                              fit_flights)
        counts = {k: outcomes.count(k) for k in ("arrived", "collision", "timeout")}
        rows.append({"iteration": it, "flown_by": "expert" if it == 0 else "student",
                     "episodes": len(outcomes), "arrived": counts["arrived"],
                     "collisions": counts["collision"], "timeouts": counts["timeout"],
                     "success_rate": round(100.0 * counts["arrived"] / len(outcomes), 2),
                     "frames": len(observations), "loss": round(fit_loss, 5),
                     "seconds": round(time.monotonic() - began, 1)})
        _write_npz(out / "frames.npz", observations=observations, labels=labels,
                   lengths=lengths)
        save_checkpoint(out / "checkpoints" / f"ckpt_{it}.pt", agent,
                        extra={"method": METHOD, "iteration": it, "frames": len(observations),
                               "fit_rng": generator.get_state()})
        write_csv_atomic(out / "imitation.csv", FIELDS, rows)
        r = rows[-1]
        echo(f"iteration {it} ({r['flown_by']}): {r['success_rate']:.1f} % of {r['episodes']} "
             f"flights arrived; {r['frames']} frames, loss {r['loss']:.4f}, {r['seconds']:.0f} s")
    return rows


def student_agent(method: str, sim_params: dict, student: str, seed: int) -> tuple:
    """(the run's NavTask, a fresh learner Agent of method carrying the student): the
    policy of the Agent, or a RecurrentPolicy in its place (checkpoints and evaluation read
    it as the Agent's; its critics idle)."""
    import torch
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.task import NavTask

    from pdsac_learner.config import DEFAULT_PROFILE, load_config
    from pdsac_learner.sac import ADAM, Agent

    try:
        sim_cfg, task_cfg = load_sim_params(overrides=sim_params)
        cfg = load_config(method, overrides={"mirror_augment": 0.0}, profile=DEFAULT_PROFILE)
    except ValueError as err:
        raise ImitationError(" ".join(str(err).split())) from None
    task = NavTask(None, task_cfg, sim_cfg)
    torch.manual_seed(seed)
    agent = Agent(cfg, task.obs_dim, task.act_dim)
    if student == "gru":
        from pdsac_learner.policy import RecurrentPolicy

        agent.policy = RecurrentPolicy(task.obs_dim, task.act_dim)
        agent.actor_opt = torch.optim.Adam(agent.policy.parameters(), lr=cfg.actor_lr, **ADAM)
    return task, agent


def main(argv: list[str] | None = None) -> int:
    from pdsac_learner.evaluation.loop import parse_sim_params
    from pdsac_learner.evaluation.trials import EvaluationError, one_line

    p = argparse.ArgumentParser(prog="python -m pdsac_learner.imitation",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, type=Path, help="the run's folder")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--rooms", type=int, default=40, help="generated training rooms")
    p.add_argument("--episodes", type=int, default=25, help="flights per room and iteration")
    p.add_argument("--iterations", type=int, default=5)
    p.add_argument("--epochs", type=int, default=10, help="passes over the aggregate per "
                   "iteration")
    p.add_argument("--method", default="pdsac-p", help="the learner Agent whose policy the "
                   "student is (its networks' sizes)")
    p.add_argument("--world", default="random", help="random or a generator spec: a fresh "
                   "set of rooms; a world name or file: that room alone")
    p.add_argument("--sim-param", action="append", default=[], metavar="KEY:=VALUE")
    p.add_argument("--expert-reverse", action=argparse.BooleanOptionalAction, default=True,
                   help="the teacher flies backward where that turns less (default: yes)")
    p.add_argument("--expert-turn-scale", type=float, default=0.0, metavar="RAD",
                   help="the heading error the teacher turns at full rate; smaller ones "
                   "proportionally slower (default 0: always the fastest turn)")
    p.add_argument("--mirror", action="store_true", help="fit to every frame and its "
                   "left-right mirror image too")
    p.add_argument("--loss", default="mse", choices=LOSSES, help="the fit's error per frame: "
                   "squared (the labels' mean) or absolute (their median)")
    p.add_argument("--student", default="mlp", choices=STUDENTS, help="the method's policy "
                   "(mlp) or a recurrent one (gru: a memory of the flight so far)")
    p.add_argument("--fit-flights", type=int, default=SEQUENCES, metavar="N", help="flights "
                   f"per batch of the GRU student's fit (default {SEQUENCES})")
    p.add_argument("--monitor", type=float, default=None, metavar="MARGIN", help="fly the "
                   "student through the collision monitor with this margin (m)")
    args = p.parse_args(argv)
    try:
        torch_threads()
        train(args.out, args.seed, args.rooms, args.episodes, args.iterations, args.epochs,
              args.method, parse_sim_params(args.sim_param), world=args.world,
              expert_reverse=args.expert_reverse, expert_turn_scale=args.expert_turn_scale,
              mirror=args.mirror, loss=args.loss, student=args.student,
              monitor=args.monitor, fit_flights=args.fit_flights)
    except (ImitationError, EvaluationError, OSError) as err:
        print(f"imitation: {one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("imitation: interrupted; rerun the same command to continue", file=sys.stderr)
        return 130
    return 0


def torch_threads() -> None:
    """One thread: the fits are small and the machine's other core flies or trains."""
    import torch

    torch.set_num_threads(1)


if __name__ == "__main__":
    sys.exit(main())
