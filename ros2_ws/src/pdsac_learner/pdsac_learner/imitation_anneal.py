"""An annealed last fit of a DAgger student: more passes over its run's whole aggregate with a
learning rate that falls to zero, no new flights.

    python -m pdsac_learner.imitation_anneal --out DIR [--epochs 10]

DAgger (pdsac_learner.imitation) fits each iteration's student at a constant rate (Adam at
imitation_fit.LR), so the last checkpoint is wherever the last steps of its last pass left it.
This starts from DIR's last checkpoint (ckpt_<n>.pt) and fits it to DIR/frames.npz as its run
did (the same student, loss, mirror images, the run's batches of flights for a GRU, and the
fit's shuffling state from the checkpoint) for `epochs` passes along a cosine from LR to 0. Writes
(atomically) DIR/checkpoints/annealed_<n>.pt, an ordinary learner checkpoint (extra: method
"dagger", iteration n, frames, annealed: epochs) for evaluation, and DIR/annealed.csv: the
aggregate's mean loss under the checkpoint before and after (no fit in those two passes), the
last pass's loss, seconds. A rerun fits again from ckpt_<n>.pt and replaces both: the same
result. Bad input: one line, exit 2. Score it with `python -m
pdsac_learner.evaluation.generalization --checkpoint DIR/checkpoints/annealed_<n>.pt`.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from pdsac_learner.imitation import CONFIG_DEFAULTS, METHOD, ImitationError
from pdsac_learner.imitation_fit import (
    fit,
    fit_batches,
    fit_sequences,
    frame_loss,
    mirrored,
    sequence_loss,
)

FIELDS = ("iteration", "epochs", "frames", "loss_before", "loss_after", "last_pass_loss",
          "seconds")


def anneal(out: str | Path, epochs: int = 10, echo=print) -> dict:
    """Fits out's last student further with an annealed rate; writes annealed_<n>.pt and
    annealed.csv and returns the csv's row."""
    import torch

    from pdsac_learner.atomic import write_csv_atomic
    from pdsac_learner.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
    from pdsac_learner.imitation import student_agent

    out = Path(out)
    if epochs < 1:
        raise ImitationError(f"--epochs must be >= 1, got {epochs}")
    try:
        config = json.loads((out / "config.json").read_text())
    except (OSError, ValueError):
        raise ImitationError(f"{out / 'config.json'} is missing or unreadable: not a DAgger "
                             f"run's folder") from None
    done = sorted(int(p.stem.split("_")[1]) for p in (out / "checkpoints").glob("ckpt_*.pt"))
    if not done:
        raise ImitationError(f"{out / 'checkpoints'} has no ckpt_<n>.pt: run the DAgger first")
    config = {**CONFIG_DEFAULTS, **config}  # an older run's config means the defaults
    student, loss_name, sequences = config["student"], config["loss"], int(config["fit_flights"])
    task, agent = student_agent(config.get("method", "pdsac-p"), config.get("sim_params", {}),
                                student, int(config.get("seed", 0)))
    source = out / "checkpoints" / f"ckpt_{done[-1]}.pt"
    try:
        payload = load_checkpoint(source, agent)
    except CheckpointError as err:
        raise ImitationError(str(err)) from None
    try:
        with np.load(out / "frames.npz") as data:
            observations, labels = data["observations"], data["labels"]
            # an mlp run from before the flights' lengths were kept: one block (as _resume)
            lengths = (data["lengths"] if "lengths" in data.files
                       else np.array([len(observations)], dtype=np.int64))
    except (OSError, KeyError, ValueError):
        raise ImitationError(f"{out / 'frames.npz'} is missing or unreadable") from None
    mirror = task.mirror() if config["mirror"] else None
    if mirror is not None and student != "gru":  # the GRU's fit makes them batch by batch
        observations, labels = mirrored(observations, labels, mirror)
    fit_lengths = np.concatenate([lengths, lengths]) if mirror is not None else lengths

    def mean_loss() -> float:
        if student == "gru":
            return sequence_loss(agent.policy, observations, labels, lengths, loss_name, mirror)
        return frame_loss(agent.policy, observations, labels, loss_name)

    began = time.monotonic()
    generator = torch.Generator().manual_seed(int(config.get("seed", 0)))
    fit_rng = payload.get("extra", {}).get("fit_rng")
    if fit_rng is not None:
        generator.set_state(fit_rng)
    before = mean_loss()
    if student == "gru":
        last = fit_sequences(agent.policy, observations, labels, lengths, epochs, generator,
                             loss_name, anneal=True, sequences=sequences, mirror=mirror)
    else:
        last = fit(agent.policy, observations, labels, epochs, generator, loss_name,
                   anneal=True)
    agent.updates += epochs * fit_batches(fit_lengths, int(fit_lengths.sum()), student, sequences)
    row = {"iteration": done[-1], "epochs": epochs, "frames": int(fit_lengths.sum()),
           "loss_before": round(before, 5), "loss_after": round(mean_loss(), 5),
           "last_pass_loss": round(last, 5), "seconds": round(time.monotonic() - began, 1)}
    save_checkpoint(out / "checkpoints" / f"annealed_{done[-1]}.pt", agent,
                    extra={"method": METHOD, "iteration": done[-1],
                           "frames": int(payload.get("extra", {}).get("frames", 0)),
                           "annealed": epochs})
    write_csv_atomic(out / "annealed.csv", FIELDS, [row])
    echo(f"annealed ckpt_{done[-1]}: loss {row['loss_before']:.4f} -> {row['loss_after']:.4f} "
         f"over {row['frames']} frames ({epochs} passes), {row['seconds']:.0f} s")
    return row


def main(argv: list[str] | None = None) -> int:
    from pdsac_learner.evaluation.trials import one_line
    from pdsac_learner.imitation import torch_threads

    p = argparse.ArgumentParser(prog="python -m pdsac_learner.imitation_anneal",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, type=Path, help="the DAgger run's folder")
    p.add_argument("--epochs", type=int, default=10, help="annealed passes over the aggregate")
    args = p.parse_args(argv)
    try:
        torch_threads()
        anneal(args.out, args.epochs)
    except (ImitationError, OSError) as err:
        print(f"imitation_anneal: {one_line(err)}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
