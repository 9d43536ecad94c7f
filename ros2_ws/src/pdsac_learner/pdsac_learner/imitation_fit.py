"""The fits of pdsac_learner.imitation (DAgger): a student to the expert's labels, frame by frame
(the method's reactive policy) or flight by flight (policy.RecurrentPolicy), and the mirror
images of the frames. Torch and numpy only.

    fit(policy, observations, labels, epochs, generator, loss="mse", anneal=False)
        -> last pass's mean loss
    fit_sequences(policy, observations, labels, lengths, epochs, generator, loss="mse",
                  anneal=False, sequences=SEQUENCES, mirror=None)
    sequence_loss(policy, observations, labels, lengths, loss="mse", mirror=None)
        -> the mean loss, no fit
    frame_loss(policy, observations, labels, loss="mse") -> the same for a reactive policy
    fit_batches(lengths, frames, student, sequences=SEQUENCES) -> optimiser steps per pass
    mirrored(observations, labels, mirror) -> the frames followed by their mirror images
"""

from __future__ import annotations

import numpy as np

LR = 1e-3
BATCH = 512  # frames per batch of the reactive student's fit
SEQUENCES = 8  # flights per batch of the recurrent student's fit by default (~1500 frames)

LOSSES = ("mse", "l1")  # per frame: the squared / absolute errors summed over the actions


def _per_frame(err, loss_name: str):
    """Each frame's error (LOSSES): the squared or absolute errors summed over the actions."""
    return (err.abs() if loss_name == "l1" else err.square()).sum(-1)


def _optimiser(policy, steps: int, anneal: bool) -> tuple:
    """(Adam at LR, its schedule stepped once per batch: constant, or with anneal a cosine
    from LR to 0 over steps batches)."""
    import torch

    opt = torch.optim.Adam(policy.parameters(), lr=LR)
    if anneal:
        return opt, torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=max(steps, 1))
    return opt, torch.optim.lr_scheduler.ConstantLR(opt, factor=1.0, total_iters=0)


def fit(policy, observations: np.ndarray, labels: np.ndarray, epochs: int, generator,
        loss_name: str = "mse", anneal: bool = False) -> float:
    """epochs passes of Adam over the aggregate; the last pass's mean loss (LOSSES)."""
    import torch

    x, y = torch.as_tensor(observations), torch.as_tensor(labels)
    opt, schedule = _optimiser(policy, epochs * -(-len(x) // BATCH), anneal)
    loss_sum = 0.0
    for _ in range(epochs):
        order, loss_sum = torch.randperm(len(x), generator=generator), 0.0
        for first in range(0, len(x), BATCH):
            idx = order[first:first + BATCH]
            err = policy.deterministic(x[idx]) - y[idx]
            loss = _per_frame(err, loss_name).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            schedule.step()
            loss_sum += float(loss.detach()) * len(idx)
    return loss_sum / max(len(x), 1)


def _flight_groups(lengths: np.ndarray, sequences: int = SEQUENCES, mirror=None) -> list:
    """The flights (lengths: their frame counts, in order; with mirror, followed by the same
    lengths again for their mirror images) sorted by length into groups of `sequences`: each
    group a list of (frame count, first frame), the first frames counted in the frames followed
    by their mirror images (the order `mirrored` gives)."""
    lengths = np.concatenate([lengths, lengths]) if mirror is not None else lengths
    ends = np.cumsum(lengths)
    flights = sorted(((int(n), int(e - n)) for e, n in zip(ends, lengths, strict=True) if n > 0),
                     key=lambda flight: flight[0])  # stable: equal lengths keep their order
    return [flights[i:i + sequences] for i in range(0, len(flights), sequences)]


def _padded(observations: np.ndarray, labels: np.ndarray, group: list, mirror=None) -> tuple:
    """One group's flights padded to its longest: (x [B, T, obs], y [B, T, act], mask [B, T]).
    Built when the batch is used, so the fit holds no copy of the aggregate: a first frame past
    the aggregate's end is its mirror image (mirror: NavTask.mirror(), as `mirrored`)."""
    import torch

    longest, total = group[-1][0], len(observations)
    x = torch.zeros(len(group), longest, observations.shape[1], dtype=torch.float32)
    y = torch.zeros(len(group), longest, labels.shape[1], dtype=torch.float32)
    mask = torch.zeros(len(group), longest, dtype=torch.float32)
    for j, (n, first) in enumerate(group):
        if first < total:
            frames = observations[first:first + n], labels[first:first + n]
        else:
            src = slice(first - total, first - total + n)
            frames = _mirror_images(observations[src], labels[src], mirror)
        x[j, :n], y[j, :n] = (torch.as_tensor(a) for a in frames)
        mask[j, :n] = 1
    return x, y, mask


def _batches(observations: np.ndarray, labels: np.ndarray, lengths: np.ndarray,
             sequences: int = SEQUENCES, mirror=None) -> tuple:
    """(the groups of _flight_groups, a function building group g's padded tensors)."""
    groups = _flight_groups(lengths, sequences, mirror)
    return groups, lambda g: _padded(observations, labels, groups[g], mirror)


def fit_sequences(policy, observations: np.ndarray, labels: np.ndarray, lengths: np.ndarray,
                  epochs: int, generator, loss_name: str = "mse", anneal: bool = False,
                  sequences: int = SEQUENCES, mirror=None) -> float:
    """fit for a recurrent policy: each batch is `sequences` whole flights (lengths: their frame
    counts, in order), padded to the longest and run from the flight's start, the loss averaged
    over the real frames. The flights are grouped by length (little padding) and the groups
    shuffled each pass. The last pass's mean loss. anneal: the rate falls from LR to 0 along
    a cosine over the epochs (a constant rate ends wherever its last steps left the student).
    mirror (NavTask.mirror()): the flights are followed by their mirror images, exactly as a
    fit to `mirrored(observations, labels, mirror)` with the lengths twice, without the copy.
    More flights per batch: fewer, larger steps, each frame cheaper (the GRU's steps along time
    are sequential, so a batch's cost grows slower than its size: make bench-imitation)."""
    import torch

    groups, padded = _batches(observations, labels, lengths, sequences, mirror)
    opt, schedule = _optimiser(policy, epochs * len(groups), anneal)
    loss_sum, frames = 0.0, 0
    for _ in range(epochs):
        loss_sum, frames = 0.0, 0
        for g in torch.randperm(len(groups), generator=generator).tolist():
            x, y, mask = padded(g)
            err = policy(x)[0] - y
            per_frame = _per_frame(err, loss_name)
            n_real = mask.sum()
            loss = (per_frame * mask).sum() / n_real
            opt.zero_grad()
            loss.backward()
            opt.step()
            schedule.step()
            loss_sum += float(loss.detach()) * float(n_real)
            frames += int(n_real)
    return loss_sum / max(frames, 1)


def sequence_loss(policy, observations: np.ndarray, labels: np.ndarray, lengths: np.ndarray,
                  loss_name: str = "mse", mirror=None) -> float:
    """The mean loss per frame of a recurrent policy over whole flights (with mirror: and their
    mirror images, as fit_sequences), without fitting."""
    import torch

    total, frames = 0.0, 0
    groups, padded = _batches(observations, labels, lengths, mirror=mirror)
    with torch.no_grad():
        for g in range(len(groups)):
            x, y, mask = padded(g)
            err = policy(x)[0] - y
            per_frame = _per_frame(err, loss_name)
            total += float((per_frame * mask).sum())
            frames += int(mask.sum())
    return total / max(frames, 1)


def frame_loss(policy, observations: np.ndarray, labels: np.ndarray,
               loss_name: str = "mse") -> float:
    """The mean loss per frame of a reactive policy, without fitting (in chunks of frames)."""
    import torch

    total, chunk = 0.0, 65536  # frames per forward pass: bounds the memory, not the result
    with torch.no_grad():
        for first in range(0, len(observations), chunk):
            err = (policy.deterministic(torch.as_tensor(observations[first:first + chunk]))
                   - torch.as_tensor(labels[first:first + chunk]))
            total += float(_per_frame(err, loss_name).sum())
    return total / max(len(observations), 1)


def fit_batches(lengths: np.ndarray, frames: int, student: str,
                sequences: int = SEQUENCES) -> int:
    """The optimiser steps of one pass (the agent's update counter)."""
    if student == "gru":
        return -(-int((lengths > 0).sum()) // sequences)
    return -(-frames // BATCH)


def mirrored(observations: np.ndarray, labels: np.ndarray, mirror) -> tuple:
    """The frames followed by their mirror images (mirror: NavTask.mirror())."""
    images = _mirror_images(observations, labels, mirror)
    return np.concatenate([observations, images[0]]), np.concatenate([labels, images[1]])


def _mirror_images(observations: np.ndarray, labels: np.ndarray, mirror) -> tuple:
    """(the frames' mirror images, their labels'): mirror is NavTask.mirror()."""
    index, obs_sign, act_sign = mirror
    return observations[:, index] * obs_sign, labels * act_sign
