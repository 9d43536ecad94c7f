# The results folders that docs/results.md and the README's headline table are made from
# (`make results`: python -m pdsac_learner.evaluation.campaigns results/campaigns.yaml), in the
# order they are shown. folder: relative to this file; commands: the scripts/reproduce.sh lines
# that made the folder (rerunning one continues it: committed runs are skipped).
campaigns:
  - folder: medium-paced2
    label: 30k updates
    title: "The seed campaign: four methods, 30k updates, paced explorers, env 2 then env 3 (issue 20; docs/experiments.md E9)"
    commands:
      - >-
        scripts/reproduce.sh --budget medium --worlds env2,env3 --seeds 0,1,2,3,4
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --commit-results --out results/medium-paced2
  - folder: long-paced2
    title: "100k updates, paced: PDSAC-P trained on generated rooms and in env 2, scored on rooms never seen (issue 22); PDSAC-P against SAC in env 2 (issue 20; docs/experiments.md E10)"
    label: 100k updates
    commands:
      - >-
        scripts/reproduce.sh --updates 100000 --worlds random,env2,env3 --methods pdsac-p
        --seeds 0,1,2 --explorer-steps-per-update 2 --train-arg --param --train-arg
        keep_checkpoints:=50 --generalization --commit-results --out results/long-paced2
      - >-
        scripts/reproduce.sh --updates 100000 --worlds env2 --methods pdsac-p,sac
        --seeds 0,1,2,3,4 --explorer-steps-per-update 2 --train-arg --param --train-arg
        keep_checkpoints:=50 --generalization --commit-results --out results/long-paced2
  - folder: medium-unpaced
    title: "Unpaced explorers, what a user gets on two cores at equal updates: 30k updates, env 2 (issue 20; docs/experiments.md E17)"
    label: 30k updates, unpaced
    commands:
      - >-
        scripts/reproduce.sh --budget medium --worlds env2 --methods pdsac-p,sac,pdsac,sac-p --seeds 0
        --train-arg --param --train-arg keep_checkpoints:=50 --commit-results
        --out results/medium-unpaced
  - folder: medium-paced2-vertical
    title: "The vertical sensor: PDSAC-P in env 3 with the up/down rangefinders, 30k updates, paced (issue 20; docs/experiments.md E13)"
    label: 30k updates, vertical rangefinders
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --budget medium --worlds env3 --methods pdsac-p --seeds 0,1,2,3,4
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --sim-param vertical_rangefinders:=true --commit-results --out results/medium-paced2-vertical
  - folder: random-30k
    title: "Generated rooms, the default settings, 30k updates, paced: PDSAC-P's baseline of the settings below (three seeds), the other three methods, and PDSAC-P trained in env 3 and in env 2 alone on the same suite (issue 22; docs/experiments.md E14, E20, E36)"
    label: generated rooms, 30k updates
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0,1,2 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --out results/random-30k
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods sac-p,pdsac,sac
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --out results/random-30k
      - >-
        scripts/reproduce.sh --worlds env3,env2 --seeds 0,1,2 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --out results/random-30k
  - folder: random-altitude
    title: "Generated rooms with the altitude in the observation, 30k updates, paced (issue 22; docs/experiments.md E12, E14)"
    label: generated rooms + altitude input, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0,1,2 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --sim-param observe_altitude:=true --generalization --commit-results
        --out results/random-altitude
  - folder: random-angular
    title: "Generated rooms with a yaw rate of 0.25 rad/s (the paper: 0.1), 30k updates, paced (issue 22; docs/experiments.md E15)"
    label: generated rooms + yaw rate 0.25 rad/s, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --sim-param max_angular:=0.25
        --out results/random-angular
  - folder: random-clearance
    title: "Generated rooms with a clearance penalty in training (1.0 per m inside 1 m), 30k updates, paced (issue 22; docs/experiments.md E15)"
    label: generated rooms + clearance penalty, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --train-arg --sim-param --train-arg
        clearance_penalty:=1.0 --out results/random-clearance
  - folder: random-collision
    title: "Generated rooms with a collision reward of -100 in training (the paper: -20), 30k updates, paced (issue 22; docs/experiments.md E15)"
    label: generated rooms + collision reward -100, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --train-arg --sim-param --train-arg
        collision_reward:=-100.0 --out results/random-collision
  - folder: random-beams
    title: "Generated rooms with a finer scan, 45 beams (the paper: 23), 30k updates, paced (issue 22; docs/experiments.md E16)"
    label: generated rooms + 45 beams, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --sim-param n_beams:=45 --generalization --commit-results --train-arg
        --learner-domain --train-arg 40 --train-arg --sim-domain-base --train-arg 41
        --out results/random-beams
  - folder: random-deeper
    title: "Generated rooms with the paper's deeper networks, 3 x 256 (the tuned profile: 2 x 256), 30k updates, paced (issue 22; docs/experiments.md E16)"
    label: generated rooms + 3 x 256 networks, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --train-arg --param --train-arg "actor_hidden:=[256,256,256]" --train-arg --param
        --train-arg "critic_hidden:=[256,256,256]" --generalization --commit-results
        --train-arg --learner-domain --train-arg 40 --train-arg --sim-domain-base --train-arg 41
        --out results/random-deeper
  - folder: random-scans3
    title: "Generated rooms with a memory of scans, scan_history 3 (this step's scan and the two before), 30k updates, paced (issue 22; docs/experiments.md E18)"
    label: generated rooms + 3 scans, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --sim-param scan_history:=3 --generalization --commit-results --train-arg
        --learner-domain --train-arg 40 --train-arg --sim-domain-base --train-arg 41
        --out results/random-scans3
  - folder: random-narrow
    title: "Generated rooms with a curriculum of narrow ways, narrow_fraction 1 (every random start needs a way under 1.1 m), 30k updates, paced (issue 22; docs/experiments.md E19)"
    label: generated rooms + narrow-way curriculum, 30k updates
    headline: false
    commands:
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 30000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --param --train-arg keep_checkpoints:=50
        --train-arg --sim-param --train-arg narrow_fraction:=1.0 --generalization
        --commit-results --train-arg --learner-domain --train-arg 40 --train-arg
        --sim-domain-base --train-arg 41 --out results/random-narrow
  - folder: imitation
    title: "DAgger from the privileged expert: a mapless student of the PDSAC-P policy network taught on generated rooms, 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E22)"
    label: DAgger from the expert, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s
        --out results/imitation/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation/eval/random/dagger/seed$s --label dagger; done
  - folder: imitation-mirror
    title: "DAgger from the privileged expert with every frame's mirror image in the fit, 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E27)"
    label: DAgger from the expert + mirror images, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror
        --out results/imitation-mirror/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-mirror/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-mirror/eval/random/dagger/seed$s --label dagger-mirror; done
  - folder: imitation-more
    title: "DAgger from the privileged expert with mirror images, 5 iterations of 80 rooms x 25 flights: twice E27's rooms (issue 22; docs/experiments.md E29)"
    label: DAgger from the expert + mirror images, 80 rooms, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --rooms 80
        --iterations 5 --out results/imitation-more/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-more/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-more/eval/random/dagger/seed$s --label dagger-mirror-80rooms; done
  - folder: imitation-gru
    title: "DAgger from the privileged expert with mirror images and a recurrent (GRU) student, 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E31)"
    label: DAgger from the expert + mirror images, GRU student, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --out results/imitation-gru/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-gru/eval/random/dagger/seed$s --label dagger-mirror-gru; done
  - folder: imitation-gru-longer
    title: "DAgger from the privileged expert with mirror images and a GRU student, 6 iterations of 40 rooms x 25 flights: one more than E31 (issue 22; docs/experiments.md E32)"
    label: DAgger from the expert + mirror images, GRU student, 6 iterations, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --iterations 6 --out results/imitation-gru-longer/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-longer/runs/random/dagger/seed$s/checkpoints/ckpt_5.pt
        --out results/imitation-gru-longer/eval/random/dagger/seed$s --label dagger-mirror-gru-6it; done
  - folder: imitation-monitor
    title: "DAgger from the privileged expert with mirror images, the student's flights and its scoring through the collision monitor (0.05 m), 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E33)"
    label: DAgger from the expert + mirror images through the collision monitor, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --monitor 0.05
        --out results/imitation-monitor/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-monitor/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --monitor 0.05 --out results/imitation-monitor/eval/random/dagger/seed$s
        --label dagger-mirror-monitor; done
  - folder: imitation-monitor-bare
    title: "The students of E33 (trained through the collision monitor) scored without it (issue 22; docs/experiments.md E33)"
    label: DAgger through the collision monitor, scored without it, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-monitor/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-monitor-bare/eval/random/dagger/seed$s
        --label dagger-mirror-monitor-trained; done
  - folder: imitation-gru-monitored
    title: "E32's GRU students (6 iterations) scored through the collision monitor (0.05 m) (issue 22; docs/experiments.md E33)"
    label: DAgger GRU student, 6 iterations, scored through the collision monitor, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-longer/runs/random/dagger/seed$s/checkpoints/ckpt_5.pt
        --monitor 0.05 --out results/imitation-gru-monitored/eval/random/dagger/seed$s
        --label dagger-mirror-gru-6it-monitored; done
  - folder: imitation-forward
    title: "DAgger from the privileged expert flying forward only (no flights backward), with mirror images, 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E35)"
    label: DAgger from the forward-only expert + mirror images, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror
        --no-expert-reverse --out results/imitation-forward/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-forward/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-forward/eval/random/dagger/seed$s
        --label dagger-mirror-forward; done
  - folder: imitation-scan-grid
    title: "DAgger from the forward-only expert with mirror images and the scan grid (11 x 11, the scan outline's clearance around the drone) in the student's input, 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E38)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror
        --no-expert-reverse --sim-param scan_grid:=11
        --out results/imitation-scan-grid/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-scan-grid/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-scan-grid/eval/random/dagger/seed$s
        --label dagger-mirror-forward-scan-grid; done
  - folder: imitation-gru-scan-grid
    title: "DAgger from the forward-only expert with mirror images, a GRU student and the scan grid (11 x 11) in its input, 5 iterations of 40 rooms x 25 flights (issue 22; docs/experiments.md E39)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, GRU student, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --no-expert-reverse --sim-param scan_grid:=11
        --out results/imitation-gru-scan-grid/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-gru-scan-grid/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid; done
  - folder: imitation-gru-scan-grid-6
    title: "DAgger from the forward-only expert with mirror images, a GRU student and the scan grid (11 x 11), 6 iterations of 40 rooms x 25 flights: one more than E39 (issue 22; docs/experiments.md E40)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, GRU student, 6 iterations, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --no-expert-reverse --sim-param scan_grid:=11 --iterations 6
        --out results/imitation-gru-scan-grid-6/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-6/runs/random/dagger/seed$s/checkpoints/ckpt_5.pt
        --out results/imitation-gru-scan-grid-6/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-6; done
  - folder: imitation-gru-scan-grid-confirm
    title: "E39's policies (DAgger GRU student + the scan grid, 5 iterations) on the 20 confirmation rooms: the method the held-out rooms chose, scored once on rooms that chose nothing (issue 22; docs/experiments.md E40)"
    label: E39 on the confirmation rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --room-set confirm --rooms-only
        --out results/imitation-gru-scan-grid-confirm/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid; done
  - folder: imitation-gru-scan-grid-6-confirm
    title: "E40's policies (6 iterations) on the 20 confirmation rooms: not the held-out rooms' choice, reported beside it (issue 22; docs/experiments.md E40)"
    label: E40 (6 iterations) on the confirmation rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-6/runs/random/dagger/seed$s/checkpoints/ckpt_5.pt
        --room-set confirm --rooms-only
        --out results/imitation-gru-scan-grid-6-confirm/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-6; done
  - folder: imitation-gru-scan-grid-annealed
    title: "E39's students fit 10 more passes over their whole aggregate with a learning rate falling to 0 (cosine), no new flights (issue 22; docs/experiments.md E41)"
    label: E39's GRU + scan grid students, annealed last fit, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2; do mkdir -p results/imitation-gru-scan-grid-annealed/runs/random/dagger &&
        cp -r results/imitation-gru-scan-grid/runs/random/dagger/seed$s
        results/imitation-gru-scan-grid-annealed/runs/random/dagger/seed$s &&
        python -m pdsac_learner.imitation_anneal
        --out results/imitation-gru-scan-grid-annealed/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-annealed/runs/random/dagger/seed$s/checkpoints/annealed_4.pt
        --out results/imitation-gru-scan-grid-annealed/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-annealed; done
  - folder: imitation-gru-scan-grid-64
    title: "E39's DAgger (forward-only expert, mirror images, GRU student, the scan grid, 5 iterations of 40 rooms x 25 flights) with the fit's batch at 64 flights instead of 8, seeds 3 and 4 added after the first three (issue 22; docs/experiments.md E42)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, GRU student, fit in batches of 64 flights, generated rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2 3 4; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --no-expert-reverse --sim-param scan_grid:=11 --fit-flights 64
        --out results/imitation-gru-scan-grid-64/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-64/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-gru-scan-grid-64/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-64; done
  - folder: imitation-gru-scan-grid-64-confirm
    title: "E42's policies (E39's DAgger, the fit in batches of 64 flights) on the 20 confirmation rooms: the method the held-out rooms chose, scored once on rooms that chose nothing (issue 22; docs/experiments.md E42)"
    label: E42 on the confirmation rooms
    headline: false
    commands:
      - >-
        for s in 0 1 2 3 4; do python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-64/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --room-set confirm --rooms-only
        --out results/imitation-gru-scan-grid-64-confirm/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-64; done
  - folder: imitation-gru-scan-grid-80
    title: "E42's DAgger (forward-only expert, mirror images, GRU student, the scan grid, the fit in batches of 64 flights, 5 iterations) on 80 generated training rooms x 25 flights instead of 40 (issue 22; docs/experiments.md E43; seeds 3 and 4 added after the first three, pre-registered)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, GRU student, fit in batches of 64 flights, 80 generated rooms
    commands:
      - >-
        for s in 0 1 2 3 4; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --no-expert-reverse --sim-param scan_grid:=11 --fit-flights 64 --rooms 80
        --out results/imitation-gru-scan-grid-80/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-80/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-gru-scan-grid-80/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-80; done
  - folder: imitation-gru-scan-grid-80-confirm
    title: "E43's policies (E42's DAgger on 80 training rooms) on the 20 confirmation rooms: the method the held-out rooms chose, scored once on rooms that chose nothing (issue 22; docs/experiments.md E43; seeds 3 and 4 added after the first three, pre-registered)"
    label: E43 on the confirmation rooms
    commands:
      - >-
        for s in 0 1 2 3 4; do python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-80/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --room-set confirm --rooms-only
        --out results/imitation-gru-scan-grid-80-confirm/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-80; done
  - folder: imitation-gru-scan-grid-160
    title: "E43's DAgger (forward-only expert, mirror images, GRU student, the scan grid, the fit in batches of 64 flights, 5 iterations) on 160 generated training rooms x 13 flights instead of 80 x 25: about the same frames over twice the rooms (issue 22; docs/experiments.md E44)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, GRU student, fit in batches of 64 flights, 160 generated rooms x 13 flights
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --no-expert-reverse --sim-param scan_grid:=11 --fit-flights 64 --rooms 160 --episodes 13
        --out results/imitation-gru-scan-grid-160/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-160/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-gru-scan-grid-160/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-160; done
  - folder: imitation-gru-scan-grid-80x50
    title: "E43's DAgger (forward-only expert, mirror images, GRU student, the scan grid, the fit in batches of 64 flights, 5 iterations) on its 80 generated training rooms x 50 flights instead of 25: twice the frames on the same rooms (issue 22; docs/experiments.md E45)"
    label: DAgger from the forward-only expert + mirror images + the scan grid, GRU student, fit in batches of 64 flights, 80 generated rooms x 50 flights
    headline: false
    commands:
      - >-
        for s in 0 1 2; do python -m pdsac_learner.imitation --seed $s --mirror --student gru
        --no-expert-reverse --sim-param scan_grid:=11 --fit-flights 64 --rooms 80 --episodes 50
        --out results/imitation-gru-scan-grid-80x50/runs/random/dagger/seed$s &&
        python -m pdsac_learner.evaluation.generalization
        --checkpoint results/imitation-gru-scan-grid-80x50/runs/random/dagger/seed$s/checkpoints/ckpt_4.pt
        --out results/imitation-gru-scan-grid-80x50/eval/random/dagger/seed$s
        --label dagger-mirror-forward-gru-scan-grid-80x50; done
  - folder: dagger-finetune
    title: "PDSAC-P fine-tuned from the DAgger student: the student's policy, fresh critics held 3k updates, 20k updates on generated rooms, paced (issue 22; docs/experiments.md E25)"
    label: PDSAC-P from the DAgger student, generated rooms
    headline: false
    commands:
      - >-
        python -m pdsac_learner.imitation --seed 0 --out runs/dagger/seed0
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 20000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --init-policy --train-arg
        runs/dagger/seed{seed}/checkpoints/ckpt_4.pt --train-arg --param --train-arg
        critic_warmup:=3000 --train-arg --param --train-arg keep_checkpoints:=50
        --generalization --commit-results --out results/dagger-finetune
  - folder: dagger-finetune-slow
    title: "PDSAC-P fine-tuned from the DAgger student, a tenth of the actor's learning rate, critics held 5k updates, 20k updates on generated rooms, paced (issue 22; docs/experiments.md E25)"
    label: PDSAC-P from the DAgger student, actor lr 5e-5, generated rooms
    headline: false
    commands:
      - >-
        python -m pdsac_learner.imitation --seed 0 --out runs/dagger/seed0
      - >-
        scripts/reproduce.sh --worlds random --seeds 0 --updates 20000 --methods pdsac-p
        --explorer-steps-per-update 2 --train-arg --init-policy --train-arg
        runs/dagger/seed{seed}/checkpoints/ckpt_4.pt --train-arg --param --train-arg
        critic_warmup:=5000 --train-arg --param --train-arg actor_lr:=0.00005 --train-arg
        --param --train-arg keep_checkpoints:=50 --generalization --commit-results
        --out results/dagger-finetune-slow
comparisons:
  - title: The vertical rangefinders in env 3 (issue 20)
    better: {folder: medium-paced2-vertical, world: env3, method: pdsac-p, name: PDSAC-P + vertical rangefinders}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P}
  - title: The altitude in the observation, generated rooms (issue 22)
    better: {folder: random-altitude, world: random, method: pdsac-p, name: PDSAC-P + altitude input}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: A yaw rate of 0.25 rad/s, generated rooms (issue 22)
    better: {folder: random-angular, world: random, method: pdsac-p, name: PDSAC-P + yaw rate 0.25}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: A clearance penalty in training, generated rooms (issue 22)
    better: {folder: random-clearance, world: random, method: pdsac-p, name: PDSAC-P + clearance penalty}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: A collision reward of -100 in training, generated rooms (issue 22)
    better: {folder: random-collision, world: random, method: pdsac-p, name: PDSAC-P + collision reward -100}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: A finer scan of 45 beams, generated rooms (issue 22)
    better: {folder: random-beams, world: random, method: pdsac-p, name: PDSAC-P + 45 beams}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: The paper's deeper networks (3 x 256), generated rooms (issue 22)
    better: {folder: random-deeper, world: random, method: pdsac-p, name: PDSAC-P + 3 x 256 networks}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: A memory of three scans, generated rooms (issue 22)
    better: {folder: random-scans3, world: random, method: pdsac-p, name: PDSAC-P + 3 scans}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: A curriculum of narrow ways, generated rooms (issue 22)
    better: {folder: random-narrow, world: random, method: pdsac-p, name: PDSAC-P + narrow-way curriculum}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: Generated rooms against env 3 alone, on the rooms never seen (issue 22)
    better: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P trained on generated rooms}
    worse: {folder: random-30k, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
  - title: Generated rooms against env 2 alone, on the rooms never seen (issue 22)
    better: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P trained on generated rooms}
    worse: {folder: random-30k, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
  - title: Generated rooms against the room itself, env 2 (issue 22)
    better: {folder: random-30k, world: random, method: pdsac-p, scored_in: env2, name: PDSAC-P trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: Generated rooms against the room itself, env 3 (issue 22)
    better: {folder: random-30k, world: random, method: pdsac-p, scored_in: env3, name: PDSAC-P trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: DAgger from the expert against PDSAC-P, generated rooms (issue 22)
    better: {folder: imitation, world: random, method: dagger, name: DAgger student}
    worse: {folder: random-30k, world: random, method: pdsac-p, name: PDSAC-P}
  - title: DAgger on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation, world: random, method: dagger, scored_in: env2, name: DAgger student trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation, world: random, method: dagger, scored_in: env3, name: DAgger student trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: PDSAC-P fine-tuned from the DAgger student against the student, generated rooms (issue 22)
    better: {folder: dagger-finetune, world: random, method: pdsac-p, name: PDSAC-P from the DAgger student}
    worse: {folder: imitation, world: random, method: dagger, name: DAgger student}
  - title: DAgger with mirror images against DAgger, generated rooms (issue 22)
    better: {folder: imitation-mirror, world: random, method: dagger, name: DAgger student + mirror images}
    worse: {folder: imitation, world: random, method: dagger, name: DAgger student}
  - title: DAgger with mirror images on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-mirror, world: random, method: dagger, scored_in: env2, name: DAgger student + mirror images trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger with mirror images on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-mirror, world: random, method: dagger, scored_in: env3, name: DAgger student + mirror images trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: DAgger with mirror images on 80 rooms against 40, generated rooms (issue 22)
    better: {folder: imitation-more, world: random, method: dagger, name: DAgger student + mirror images on 80 rooms}
    worse: {folder: imitation-mirror, world: random, method: dagger, name: DAgger student + mirror images}
  - title: DAgger with mirror images on 80 rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-more, world: random, method: dagger, scored_in: env2, name: DAgger student + mirror images (80 rooms) trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger with mirror images on 80 rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-more, world: random, method: dagger, scored_in: env3, name: DAgger student + mirror images (80 rooms) trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: DAgger with mirror images and a GRU student against the MLP student, generated rooms (issue 22)
    better: {folder: imitation-gru, world: random, method: dagger, name: DAgger GRU student + mirror images}
    worse: {folder: imitation-mirror, world: random, method: dagger, name: DAgger student + mirror images}
  - title: DAgger with a GRU student on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + mirror images trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger with a GRU student on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + mirror images trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: DAgger with a GRU student for 6 iterations against 5, generated rooms (issue 22)
    better: {folder: imitation-gru-longer, world: random, method: dagger, name: DAgger GRU student 6 iterations}
    worse: {folder: imitation-gru, world: random, method: dagger, name: DAgger GRU student 5 iterations}
  - title: DAgger with a GRU student for 6 iterations against the MLP student on 80 rooms, generated rooms (issue 22)
    better: {folder: imitation-gru-longer, world: random, method: dagger, name: DAgger GRU student 6 iterations}
    worse: {folder: imitation-more, world: random, method: dagger, name: DAgger student + mirror images (80 rooms)}
  - title: DAgger through the collision monitor against DAgger, generated rooms (issue 22)
    better: {folder: imitation-monitor, world: random, method: dagger, name: DAgger student + mirror images through the monitor}
    worse: {folder: imitation-mirror, world: random, method: dagger, name: DAgger student + mirror images}
  - title: DAgger trained through the collision monitor and scored without it against DAgger, generated rooms (issue 22)
    better: {folder: imitation-monitor-bare, world: random, method: dagger, name: DAgger student trained through the monitor}
    worse: {folder: imitation-mirror, world: random, method: dagger, name: DAgger student + mirror images}
  - title: The GRU student through the collision monitor against without it, generated rooms (issue 22)
    better: {folder: imitation-gru-monitored, world: random, method: dagger, name: DAgger GRU student 6 iterations through the monitor}
    worse: {folder: imitation-gru-longer, world: random, method: dagger, name: DAgger GRU student 6 iterations}
  - title: DAgger from the forward-only expert against the default expert, generated rooms (issue 22)
    better: {folder: imitation-forward, world: random, method: dagger, name: DAgger student of the forward-only expert}
    worse: {folder: imitation-mirror, world: random, method: dagger, name: DAgger student + mirror images}
  - title: The scan grid in the student's input against without it, DAgger from the forward-only expert, generated rooms (issue 22)
    better: {folder: imitation-scan-grid, world: random, method: dagger, name: DAgger student of the forward-only expert + the scan grid}
    worse: {folder: imitation-forward, world: random, method: dagger, name: DAgger student of the forward-only expert}
  - title: The scan grid's MLP student against the GRU student, generated rooms (issue 22)
    better: {folder: imitation-scan-grid, world: random, method: dagger, name: DAgger student + the scan grid}
    worse: {folder: imitation-gru-longer, world: random, method: dagger, name: DAgger GRU student 6 iterations}
  - title: The scan grid's GRU student against its MLP student, DAgger from the forward-only expert, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid, world: random, method: dagger, name: DAgger GRU student + the scan grid}
    worse: {folder: imitation-scan-grid, world: random, method: dagger, name: DAgger MLP student + the scan grid}
  - title: The scan grid in the GRU student's input against the GRU student without it, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid, world: random, method: dagger, name: DAgger GRU student + the scan grid}
    worse: {folder: imitation-gru-longer, world: random, method: dagger, name: DAgger GRU student 6 iterations}
  - title: DAgger's GRU student with the scan grid on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: An annealed last fit of the GRU student with the scan grid against E39's students as they were, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid-annealed, world: random, method: dagger, name: DAgger GRU student + the scan grid + an annealed last fit}
    worse: {folder: imitation-gru-scan-grid, world: random, method: dagger, name: DAgger GRU student + the scan grid 5 iterations}
  - title: DAgger's GRU student with the scan grid and an annealed last fit on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid-annealed, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid + an annealed last fit trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid and an annealed last fit on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid-annealed, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid + an annealed last fit trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: The GRU student with the scan grid fit in batches of 64 flights against 8 (E39), generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid-64, world: random, method: dagger, name: DAgger GRU student + the scan grid fit in batches of 64 flights}
    worse: {folder: imitation-gru-scan-grid, world: random, method: dagger, name: DAgger GRU student + the scan grid fit in batches of 8 flights}
  - title: DAgger's GRU student with the scan grid fit in batches of 64 flights on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid-64, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid fit in batches of 64 flights trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid fit in batches of 64 flights on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid-64, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid fit in batches of 64 flights trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: The GRU student with the scan grid on 80 generated training rooms against 40 (E42), fit in batches of 64 flights, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid-80, world: random, method: dagger, name: DAgger GRU student + the scan grid on 80 training rooms}
    worse: {folder: imitation-gru-scan-grid-64, world: random, method: dagger, name: DAgger GRU student + the scan grid on 40 training rooms}
  - title: DAgger's GRU student with the scan grid on 80 generated training rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid-80, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid trained on 80 generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid on 80 generated training rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid-80, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid trained on 80 generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: The GRU student with the scan grid on 160 generated training rooms x 13 flights against 80 x 25 (E43), about the same frames, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid-160, world: random, method: dagger, name: DAgger GRU student + the scan grid on 160 training rooms x 13 flights}
    worse: {folder: imitation-gru-scan-grid-80, world: random, method: dagger, name: DAgger GRU student + the scan grid on 80 training rooms x 25 flights}
  - title: DAgger's GRU student with the scan grid on 160 generated training rooms x 13 flights against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid-160, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid trained on 160 generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid on 160 generated training rooms x 13 flights against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid-160, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid trained on 160 generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: A sixth DAgger iteration of the GRU student with the scan grid against five, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid-6, world: random, method: dagger, name: DAgger GRU student + the scan grid 6 iterations}
    worse: {folder: imitation-gru-scan-grid, world: random, method: dagger, name: DAgger GRU student + the scan grid 5 iterations}
  - title: DAgger's GRU student with the scan grid, 6 iterations, on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid-6, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid 6 iterations trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid, 6 iterations, on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid-6, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid 6 iterations trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: DAgger with the scan grid on generated rooms against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-scan-grid, world: random, method: dagger, scored_in: env2, name: DAgger student + the scan grid trained on generated rooms}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger with the scan grid on generated rooms against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-scan-grid, world: random, method: dagger, scored_in: env3, name: DAgger student + the scan grid trained on generated rooms}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
  - title: The GRU student with the scan grid on 80 generated training rooms x 50 flights against 80 x 25 (E43), twice the frames on the same rooms, generated rooms (issue 22)
    better: {folder: imitation-gru-scan-grid-80x50, world: random, method: dagger, name: DAgger GRU student + the scan grid on 80 training rooms x 50 flights}
    worse: {folder: imitation-gru-scan-grid-80, world: random, method: dagger, name: DAgger GRU student + the scan grid on 80 training rooms x 25 flights}
  - title: DAgger's GRU student with the scan grid on 80 generated training rooms x 50 flights against PDSAC-P trained in the room itself, env 2 (issue 22)
    better: {folder: imitation-gru-scan-grid-80x50, world: random, method: dagger, scored_in: env2, name: DAgger GRU student + the scan grid trained on 80 generated rooms x 50 flights}
    worse: {folder: medium-paced2, world: env2, method: pdsac-p, name: PDSAC-P trained in env 2}
    max_loss: 5
  - title: DAgger's GRU student with the scan grid on 80 generated training rooms x 50 flights against PDSAC-P trained in the room itself, env 3 (issue 22)
    better: {folder: imitation-gru-scan-grid-80x50, world: random, method: dagger, scored_in: env3, name: DAgger GRU student + the scan grid trained on 80 generated rooms x 50 flights}
    worse: {folder: medium-paced2, world: env3, method: pdsac-p, name: PDSAC-P trained in env 3}
    max_loss: 5
