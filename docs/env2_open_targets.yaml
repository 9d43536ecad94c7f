# Diagnostic targets for env2 (not the paper's protocol): each has a clear straight line from
# the start (0, 0, 2.5), between the pillars. Used in the README to show that the env2 policies
# reach open goals and fail only where a pillar is in the way:
#   python -m pdsac_learner.evaluate --checkpoint CKPT --world env2 --targets docs/env2_open_targets.yaml
targets:
  - [3.5, 0.0, 2.5]
  - [0.0, 3.5, 2.5]
  - [-3.5, 0.0, 2.5]
  - [0.0, -3.5, 2.5]
