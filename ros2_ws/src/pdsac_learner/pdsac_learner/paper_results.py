"""The paper's evaluation numbers (its Tables I-III), as data, to print ours side by side.

Each entry is (success rate %, mean episode reward, std of episode reward) over the paper's
100 trials (25 per fixed target) with the deterministic policy and the 200 / -20 / 0 reward.
Source: /work/shared/REFERENCE.md section 2 (checked against the paper's tables).
"""

from __future__ import annotations

from dataclasses import dataclass

# User-facing method names (the ones scripts and configs take) and the paper's spelling.
METHODS = ("sac", "sac-p", "pdsac", "pdsac-p")
PAPER_NAMES = {"sac": "SAC", "sac-p": "SAC-P", "pdsac": "PDSAC", "pdsac-p": "PDSAC-P"}
WORLDS = ("env1", "env2", "env3")


@dataclass(frozen=True)
class PaperRow:
    success_rate: float  # percent
    reward_mean: float
    reward_std: float


PAPER_RESULTS: dict[str, dict[str, PaperRow]] = {
    "env1": {
        "sac": PaperRow(50.00, 88.88, 110.55),
        "sac-p": PaperRow(50.00, 88.88, 110.55),
        "pdsac": PaperRow(100.00, 200.00, 0.00),
        "pdsac-p": PaperRow(100.00, 200.00, 0.00),
    },
    "env2": {
        "sac": PaperRow(0.00, -10.10, 10.05),
        "sac-p": PaperRow(25.25, 35.75, 95.97),
        "pdsac": PaperRow(81.81, 160.00, 85.28),
        "pdsac-p": PaperRow(100.00, 200.00, 0.00),
    },
    "env3": {
        "sac": PaperRow(0.00, -14.74, 8.84),
        "sac-p": PaperRow(0.00, -18.38, 5.47),
        "pdsac": PaperRow(50.50, 101.01, 100.50),
        "pdsac-p": PaperRow(61.61, 120.80, 101.01),
    },
}


def paper_name(method: str) -> str:
    """The paper's name of a method ("pdsac-p" -> "PDSAC-P"); unknown names pass through."""
    return PAPER_NAMES.get(method.lower(), method)


def paper_row(world: str, method: str) -> PaperRow | None:
    """The paper's numbers for a world and method, or None where the paper has none."""
    return PAPER_RESULTS.get(world, {}).get(method.lower())
