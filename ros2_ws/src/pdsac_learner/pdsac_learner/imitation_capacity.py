"""How much of a DAgger student's error a bigger network removes.

    python -m pdsac_learner.imitation_capacity --out DIR H1,H2 [H1,H2 ...] [--epochs 10] [--seed 0]

Fresh students of the given hidden sizes fit to a DAgger run's DIR/frames.npz for `epochs` passes
(imitation_fit.fit), holding out every tenth block of BLOCK consecutive frames (whole flights,
mostly: no near-copies of a held-out frame in the fit), each one's fit and held-out errors, per
action dimension too, written to DIR/capacity.csv: how much of the student's error a bigger
network removes, and how much no function of the observation can (docs/experiments.md E26).
DIR is a `python -m pdsac_learner.imitation` run's folder. Bad input: one line, exit 2.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from pdsac_learner.atomic import write_csv_atomic
from pdsac_learner.evaluation.trials import one_line
from pdsac_learner.imitation import ImitationError
from pdsac_learner.imitation_fit import fit

BLOCK = 1000  # frames per block of the split (about seven flights)
FIELDS = ("hidden", "parameters", "fit_frames", "heldout_frames", "epochs", "fit_loss",
          "heldout_loss", "heldout_mse_0", "heldout_mse_1", "heldout_mse_2", "seconds")


def capacity(out: str | Path, sizes: list[tuple[int, ...]], epochs: int = 10, seed: int = 0,
             echo=print) -> list[dict]:
    """Fits a fresh student of each hidden size to out/frames.npz, scored on held-out blocks;
    writes out/capacity.csv and returns its rows."""
    import torch

    from pdsac_learner.policy import GaussianPolicy

    out = Path(out)
    if epochs < 1 or not sizes or any(not h or min(h) < 1 for h in sizes):
        raise ImitationError("hidden sizes must be positive integers such as 256,256, "
                             "--epochs >= 1")
    try:
        with np.load(out / "frames.npz") as data:
            x, y = data["observations"], data["labels"]
    except (OSError, KeyError, ValueError):
        raise ImitationError(f"{out / 'frames.npz'} is missing or unreadable: run the DAgger "
                             f"into {out} first") from None
    held = (np.arange(len(x)) // BLOCK) % 10 == 9
    if held.all() or not held.any():
        raise ImitationError(f"{out / 'frames.npz'} has {len(x)} frames: too few to hold "
                             f"out a block of {BLOCK}")
    rows = []
    for hidden in sizes:
        began = time.monotonic()
        torch.manual_seed(seed)
        policy = GaussianPolicy(x.shape[1], y.shape[1], list(hidden))
        fit_loss = fit(policy, x[~held], y[~held], epochs,
                       torch.Generator().manual_seed(seed))
        with torch.no_grad():
            error = (policy.deterministic(torch.as_tensor(x[held])).numpy() - y[held]) ** 2
        mse = error.mean(0)
        rows.append({"hidden": "x".join(map(str, hidden)),
                     "parameters": sum(p.numel() for p in policy.parameters()),
                     "fit_frames": int((~held).sum()), "heldout_frames": int(held.sum()),
                     "epochs": epochs, "fit_loss": round(fit_loss, 5),
                     "heldout_loss": round(float(error.sum(1).mean()), 5),
                     **{f"heldout_mse_{i}": round(float(mse[i]), 5) for i in range(3)},
                     "seconds": round(time.monotonic() - began, 1)})
        write_csv_atomic(out / "capacity.csv", FIELDS, rows)
        r = rows[-1]
        echo(f"hidden {r['hidden']}: fit {r['fit_loss']:.4f}, held out {r['heldout_loss']:.4f} "
             f"(per action {r['heldout_mse_0']:.3f} {r['heldout_mse_1']:.3f} "
             f"{r['heldout_mse_2']:.3f}), {r['seconds']:.0f} s")
    return rows


def _hidden(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"hidden sizes such as 256,256, got {text!r}") from None


def main(argv: list[str] | None = None) -> int:
    from pdsac_learner.imitation import torch_threads

    p = argparse.ArgumentParser(prog="python -m pdsac_learner.imitation_capacity",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, type=Path, help="the DAgger run's folder")
    p.add_argument("sizes", nargs="+", type=_hidden, metavar="H1,H2",
                   help="a student's hidden layer widths")
    p.add_argument("--epochs", type=int, default=10, help="passes over the fit frames")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    try:
        torch_threads()
        capacity(args.out, args.sizes, args.epochs, args.seed)
    except (ImitationError, OSError) as err:
        print(f"imitation_capacity: {one_line(err)}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
