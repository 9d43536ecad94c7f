"""Evaluation and results: everything but the `evaluate` command line (pdsac_learner.evaluate,
which re-exports the library API of trials, policies, backends, loop and results).

Running a protocol:
- trials: Trial, the paper's trials and their seeds, targets files, EvaluationError.
- policies: the Policy protocol and CheckpointPolicy (a checkpoint's deterministic policy).
- backends: InProcessSim (DroneSim in this process) and RosSim (a sim node in lockstep).
- loop: run_trial / evaluate, one episode loop over either back end; summarize, format_row.
- navigation, protocols: the navigation protocol's episodes (episodes/*.yaml) and ProtocolSpec,
  the trials, starts and sim parameters of each protocol variant.
Outputs of one evaluation:
- results: eval_<world>.json / .csv and trajectories_<world>.npz (atomic).
- figures: the paper's figures (training curves, trajectories; PNG + PDF).
- bag: rosbag2 (mcap) of the episodes; video: one MP4 per target.
Over runs and seeds:
- sweep: every checkpoint of a run on the protocols (entry point eval_run).
- generalization: one checkpoint on issue 22's suite (the paper's rooms, env2_moved, the
  held-out rooms) -> generalization.json (entry point generalization).
- paper: the paper's Tables I-III as data, ours beside them (results.md, results.csv).
- stats, report: rliable aggregates over seeds and the report.md / statistics.json they make.
Diagnostics: episode_stats (a run's training outcomes), q_grid (the critic's Q at one state).
"""
