"""Learner speed options: bf16 autocast of the networks and torch.compile with a fallback.

API:
    PRECISIONS = ("fp32", "bf16", "auto")
    native_bf16(cpuinfo="/proc/cpuinfo") -> bool     the CPU has AMX-bf16 or AVX-512-bf16
    resolve_precision(precision) -> "fp32" | "bf16"  "auto" is bf16 only with native_bf16()
    autocast_outputs(module, dtype)                  module's forward runs under CPU autocast
                                                     and returns float32 (see below)
    Compiler(enabled, log=None)                      compiler.wrap(fn) -> fn compiled or eager

bf16 (autocast_outputs): the module's own forward runs inside torch.autocast("cpu", bfloat16),
so its matrix products (addmm, baddbmm) take bf16 inputs and accumulate in fp32 inside the
kernel, and every floating output is cast back to float32. The caller applies it to the
policy's and critics' layer stacks (`.net`), so parameters, gradients and optimizer state stay
float32 (autocast casts the fp32 weights per call; their gradients arrive in fp32) and all
that follows the layer stacks, the return-distribution projection, softmax / log-softmax,
losses and priorities, runs in float32 outside the autocast region. The parameter names do
not change (the forward is replaced on the instance), so checkpoints and the actors' flat
weights are the same as in fp32. Without AMX or AVX-512-bf16 a bf16 matrix product is
emulated and far slower than fp32 (make bench-learner shows it), hence "auto".

Compiler: `wrap(fn)` returns a callable that runs torch.compile(fn) and, when the compiler is
missing or compilation fails (no C compiler, an unsupported op, ...), logs ONE line for the
whole Compiler (every function it wraps falls back with it) and from then on runs fn eagerly.
The wrapped functions must be pure apart from the random numbers they draw, so a failed first
call can simply be redone eagerly.
"""

from __future__ import annotations

import logging
from pathlib import Path

import torch

from pdsac_learner.config import PRECISIONS  # ("fp32", "bf16", "auto")

BF16_FLAGS = ("amx_bf16", "avx512_bf16")
LOG = logging.getLogger("pdsac_learner")


def cpu_flags(cpuinfo: str | Path = "/proc/cpuinfo") -> set[str]:
    """The `flags` of the first CPU listed in /proc/cpuinfo (empty where there is none)."""
    try:
        text = Path(cpuinfo).read_text()
    except OSError:
        return set()
    for line in text.splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip() == "flags":
            return set(value.split())
    return set()


def native_bf16(cpuinfo: str | Path = "/proc/cpuinfo") -> bool:
    return bool(cpu_flags(cpuinfo) & set(BF16_FLAGS))


def resolve_precision(precision: str, cpuinfo: str | Path = "/proc/cpuinfo") -> str:
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    if precision == "auto":
        return "bf16" if native_bf16(cpuinfo) else "fp32"
    return precision


class _AutocastForward:
    """A module's bound forward run under CPU autocast, floating outputs cast to float32."""

    def __init__(self, forward, dtype: torch.dtype) -> None:
        self.forward, self.dtype = forward, dtype

    def __call__(self, *args, **kwargs):
        with torch.autocast("cpu", dtype=self.dtype):
            out = self.forward(*args, **kwargs)
        if isinstance(out, tuple):
            return tuple(o.float() if o.is_floating_point() else o for o in out)
        return out.float()


def autocast_outputs(module: torch.nn.Module, dtype: torch.dtype = torch.bfloat16) -> None:
    """Runs module's forward under autocast(cpu, dtype) from now on; outputs come as float32."""
    if not isinstance(module.__dict__.get("forward"), _AutocastForward):
        module.forward = _AutocastForward(module.forward, dtype)


class Compiler:
    """torch.compile for the functions it wraps, with one shared eager fallback (one log line)."""

    def __init__(self, enabled: bool, log=None) -> None:
        self.enabled = bool(enabled)
        self.failed: str | None = None  # the reason, once compilation failed
        self.log = log or LOG.warning

    def wrap(self, fn):
        if not self.enabled:
            return fn
        try:
            compiled = torch.compile(fn, dynamic=False)
        except Exception as err:  # noqa: BLE001 (torch.compile unavailable on this platform)
            self._fail(err)
            return fn

        def run(*args):
            if self.failed is None:
                try:
                    return compiled(*args)
                except Exception as err:  # noqa: BLE001 (any compiler failure: fall back)
                    self._fail(err)
            return fn(*args)

        return run

    def _fail(self, err: Exception) -> None:
        if self.failed is not None:
            return
        for _ in range(10):  # the innermost cause says what failed (BackendCompilerFailed ...)
            inner = getattr(err, "inner_exception", None) or err.__cause__
            if not isinstance(inner, Exception):
                break
            err = inner
        lines = [line.strip() for line in str(err).splitlines() if line.strip()]
        self.failed = f"{type(err).__name__}: {lines[0] if lines else ''}"[:300]
        self.log(f"compile: torch.compile failed ({self.failed}); the learner update runs eagerly")
