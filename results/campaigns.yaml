# The results folders that docs/results.md and the README's headline table are made from
# (`make results`: python -m pdsac_learner.evaluation.campaigns results/campaigns.yaml), in the
# order they are shown. folder: relative to this file; commands: the scripts/reproduce.sh lines
# that made the folder (rerunning one continues it: committed runs are skipped).
campaigns:
  - folder: medium-paced2
    title: "The seed campaign: four methods, 30k updates, paced explorers (issue 20; docs/experiments.md E9)"
    commands:
      - >-
        scripts/reproduce.sh --budget medium --worlds env2 --seeds 0,1,2,3,4
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --commit-results --out results/medium-paced2
