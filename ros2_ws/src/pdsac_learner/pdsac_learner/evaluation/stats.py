"""Statistics over seeds with rliable (Agarwal et al., NeurIPS 2021), and the verdicts.

A method's score on a world is its success fraction (0..1) on one protocol, one value per
training seed; rliable's score matrix is (seeds, 1 task). Every interval is a 95 % stratified
bootstrap confidence interval (rliable.library.get_interval_estimates, REPS resamples, a fixed
seed of numpy's global generator, restored afterwards, so a report regenerates to the same
digits).

API:
    RELATIONS: the paper's ordering PDSAC-P >= PDSAC > SAC-P >= SAC as (better, worse, strict)
        pairs, plus PDSAC-P > SAC (what the chain implies and the paper stresses).
    Interval(point, low, high)
    aggregates(scores {method: float[seeds]}) -> {method: {"mean": Interval, "iqm": Interval}}
    improvement(x float[seeds], y float[seeds]) -> Interval: P(X > Y) (+ half the ties), the
        probability that a run of x beats a run of y (rliable's probability_of_improvement).
    verdict(interval, strict, seeds=(MIN_SEEDS, MIN_SEEDS)) -> "holds" | "refuted" |
        "inconclusive" | "too few seeds" (the rule below).
    relations(scores) -> [dict(better, worse, strict, relation, poi: Interval, verdict, seeds)]
    profile(scores, taus) -> ({method: float[taus]}, {method: float[2, taus]}): performance
        profile (fraction of runs with success > tau) and its CI band.
    curve(by_updates {updates: {method: float[seeds]}}) -> {method: (updates int[n],
        Interval arrays float[3, n])}: the IQM at each update count with its CI.
    mean_difference(x float[seeds], y float[seeds]) -> Interval: mean(x) - mean(y), x and y
        independent groups of seeds (stratified bootstrap of each).
    percent(interval dict | None, seeds) -> str: "point [low, high]" in %, "point (1 seed)",
        or "-" (the report's cells).
    bound_verdict(interval, bound, at_most, seeds) -> "holds" | "refuted" | "inconclusive" |
        "too few seeds": the claim "the quantity is <= bound" (at_most) or ">= bound".

Verdict rule (from the probability-of-improvement interval [low, high] of better over worse):
    holds         low > 0.5, or for a non-strict relation (>=) low >= 0.5 (a tie in every
                  resample is what >= allows)
    refuted       high < 0.5, or for a strict relation (>) high <= 0.5 (never better)
    inconclusive  otherwise: the interval straddles 0.5
    too few seeds either method has fewer than MIN_SEEDS (3) seeds: a bootstrap over one or two
                  runs has (nearly) no spread, so its interval would look certain; one seed is
                  an anecdote whatever the numbers say
The same rule for a bound (bound_verdict, e.g. "held-out success >= 90 %"): holds when the
whole interval meets the bound, refuted when none of it does, inconclusive otherwise.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

REPS = 2000  # bootstrap resamples (rliable's default for profiles); each costs ~0.5 ms a call
RANDOM_STATE = 0
CONFIDENCE = 0.95
MIN_SEEDS = 3  # seeds per method before a relation gets a verdict
RELATIONS = (
    ("pdsac-p", "pdsac", False),
    ("pdsac", "sac-p", True),
    ("sac-p", "sac", False),
    ("pdsac-p", "sac", True),
)
NAMES = {"sac": "SAC", "sac-p": "SAC-P", "pdsac": "PDSAC", "pdsac-p": "PDSAC-P"}


class Interval(NamedTuple):
    point: float
    low: float
    high: float


def _matrix(values) -> np.ndarray:
    """(seeds, 1 task) float64: rliable's layout."""
    a = np.asarray(values, dtype=np.float64).reshape(-1, 1)
    if a.shape[0] == 0:
        raise ValueError("no scores: a method needs at least one seed")
    if not np.isfinite(a).all():
        raise ValueError("scores must be finite")
    return a


@contextmanager
def _seeded():
    """numpy's global generator seeded with RANDOM_STATE, restored afterwards: rliable 1.2's
    bootstrap (arch 7.2) draws from it and ignores its own random_state argument."""
    state = np.random.get_state()
    np.random.seed(RANDOM_STATE)
    try:
        yield
    finally:
        np.random.set_state(state)


def aggregates(scores: dict[str, np.ndarray], reps: int = REPS) -> dict[str, dict[str, Interval]]:
    """Mean and IQM over seeds of each method, with their CIs."""
    from rliable import library, metrics

    score_dict = {m: _matrix(v) for m, v in scores.items()}

    def both(x):
        return np.array([metrics.aggregate_mean(x), metrics.aggregate_iqm(x)])

    with _seeded():
        points, cis = library.get_interval_estimates(score_dict, both, reps=reps,
                                                     confidence_interval_size=CONFIDENCE)
    return {m: {name: Interval(float(points[m][i]), float(cis[m][0][i]), float(cis[m][1][i]))
                for i, name in enumerate(("mean", "iqm"))} for m in score_dict}


def improvement(x, y, reps: int = REPS) -> Interval:
    """rliable's probability of improvement of x over y, with its CI."""
    from rliable import library, metrics

    pair = {"x,y": (_matrix(x), _matrix(y))}
    with _seeded():
        points, cis = library.get_interval_estimates(pair, metrics.probability_of_improvement,
                                                     reps=reps,
                                                     confidence_interval_size=CONFIDENCE)
    return Interval(float(points["x,y"]), float(np.ravel(cis["x,y"])[0]),
                    float(np.ravel(cis["x,y"])[1]))


def verdict(poi: Interval, strict: bool, seeds: tuple[int, int] = (MIN_SEEDS, MIN_SEEDS)) -> str:
    """The rule of the module docstring; seeds = (of the better-claimed method, of the other)."""
    if min(seeds) < MIN_SEEDS:
        return "too few seeds"
    if poi.low > 0.5 or (not strict and poi.low >= 0.5):
        return "holds"
    if poi.high < 0.5 or (strict and poi.high <= 0.5):
        return "refuted"
    return "inconclusive"


def relation_text(better: str, worse: str, strict: bool) -> str:
    return f"{NAMES.get(better, better)} {'>' if strict else '>='} {NAMES.get(worse, worse)}"


def relations(scores: dict[str, np.ndarray], reps: int = REPS) -> list[dict]:
    """Each relation of RELATIONS whose two methods have scores, with its verdict."""
    out = []
    for better, worse, strict in RELATIONS:
        if better in scores and worse in scores:
            poi = improvement(scores[better], scores[worse], reps)
            seeds = (len(scores[better]), len(scores[worse]))
            out.append({"better": better, "worse": worse, "strict": strict,
                        "relation": relation_text(better, worse, strict), "poi": poi,
                        "verdict": verdict(poi, strict, seeds), "seeds": list(seeds)})
    return out


def profile(scores: dict[str, np.ndarray], taus: np.ndarray, reps: int = REPS):
    """rliable's performance profile (run-score distribution) and its CI band per method."""
    from rliable import library

    score_dict = {m: _matrix(v) for m, v in scores.items()}
    with _seeded():
        dists, cis = library.create_performance_profile(score_dict, np.asarray(taus),
                                                        reps=reps)
    return ({m: np.asarray(v, dtype=np.float64) for m, v in dists.items()},
            {m: np.asarray(v, dtype=np.float64) for m, v in cis.items()})


def curve(by_updates: dict[int, dict[str, np.ndarray]], reps: int = REPS) -> dict:
    """{method: (updates int[n], float[3, n] rows point, low, high)}: the IQM over seeds at
    every update count where the method has scores."""
    points: dict[str, list] = {}
    for updates in sorted(by_updates):
        for method, est in aggregates(by_updates[updates], reps).items():
            points.setdefault(method, []).append((updates, *est["iqm"]))
    return {m: (np.array([p[0] for p in v], dtype=np.int64),
                np.array([p[1:] for p in v], dtype=np.float64).T) for m, v in points.items()}


def mean_difference(x, y, reps: int = REPS) -> Interval:
    """mean(x) - mean(y) with its CI; x and y are resampled independently (two groups of
    training seeds, e.g. runs trained in two ways)."""
    from rliable import library

    pair = {"x,y": (_matrix(x), _matrix(y))}
    with _seeded():
        points, cis = library.get_interval_estimates(
            pair, lambda a, b: float(np.mean(a) - np.mean(b)), reps=reps,
            confidence_interval_size=CONFIDENCE)
    return Interval(float(points["x,y"]), float(np.ravel(cis["x,y"])[0]),
                    float(np.ravel(cis["x,y"])[1]))


def bound_verdict(interval: Interval, bound: float, at_most: bool,
                  seeds: tuple[int, ...] = (MIN_SEEDS,)) -> str:
    """The claim "quantity <= bound" (at_most) or ">= bound", judged from its interval."""
    if min(seeds) < MIN_SEEDS:
        return "too few seeds"
    inside = interval.high <= bound if at_most else interval.low >= bound
    outside = interval.low > bound if at_most else interval.high < bound
    return "holds" if inside else "refuted" if outside else "inconclusive"


def percent(interval: dict | None, seeds: int = 2) -> str:
    """point [low, high] in % (an Interval as a dict); one seed has no interval, so it shows
    none."""
    if not interval:
        return "-"
    if seeds < 2:
        return f"{100 * interval['point']:.1f} (1 seed)"
    return f"{100 * interval['point']:.1f} [{100 * interval['low']:.1f}, {100 * interval['high']:.1f}]"
