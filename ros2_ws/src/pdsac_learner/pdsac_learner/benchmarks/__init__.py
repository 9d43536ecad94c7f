"""Benchmarks of the learner side, each a command that prints JSON: learner (`make
bench-learner`: the update in every precision / compile variant against the machine's GEMM
peak), graph (`make bench-graph`: the distributed graph's throughput), replay (replay sample +
priority update rates); reference holds the bare PyTorch update and the pre-issue-23 update
the learner benchmark compares against.
"""
