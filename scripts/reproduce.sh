#!/usr/bin/env bash
# Reproduces the paper's comparison: trains each method on each world, once per seed, for the
# same number of learner updates (scripts/train.sh), evaluates each final policy on the paper's
# protocol (pdsac_learner.evaluate: 4 fixed targets x 25 trials), on the navigation protocol (100
# committed episodes per world) and its lidar-noise variant, and every kept checkpoint of the run
# on the same protocols (pdsac_learner.evaluation.sweep), then writes results.md / results.csv next to the
# paper's numbers, the ordering of the methods at each update count, and the figures
# (pdsac_learner.evaluation.paper), and report.md / statistics.json: means and IQMs over seeds with
# 95 % bootstrap CIs and a verdict on each relation of the paper's ordering
# (pdsac_learner.evaluation.report). Re-running the same command continues: finished runs and
# evaluations are kept; with --commit-results each finished run's small files are committed, so
# a fresh clone continues from them.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/reproduce.sh [options]        (make reproduce ARGS="...")

  --budget B           small | medium | paper: learner updates per run     (default small)
                         small   2,000   smoke test of the whole pipeline
                         medium  30,000  the length of `make train`
                         paper   500,000 the paper's length
  --updates N          learner updates per run (overrides --budget)
  --worlds LIST        comma-separated worlds: env1, env2, env3, and random (generated rooms,
                       a fresh one per episode; docs/worlds.md): a random run has no room of
                       its own to score, so it needs --generalization and is scored on the
                       suite only (no per-world protocols, no checkpoint sweep)
                                                                      (default env1,env2,env3)
  --methods LIST       comma-separated methods               (default sac,sac-p,pdsac,pdsac-p)
  --seeds LIST         comma-separated training seeds, one run per method, world and seed
                       (train.sh --seed)                                    (default 0)
  --out DIR            results folder                     (default results/<budget>)
  --trials-per-target N  evaluation trials per target                    (default 25)
  --eval-seed S        evaluation seed (the same for every run)             (default 0)
  --backend B          back end of the paper protocol's final evaluation: inprocess | ros
                       (default inprocess; the navigation protocol runs in-process)
  --protocols LIST     protocols of every evaluation (final and per checkpoint), from paper,
                       navigation, navigation-noise, paper-noise
                                             (default paper,navigation,navigation-noise)
  --commit-results     after each finished run, git-commit its small result files (its
                       evaluations' json/csv, per-checkpoint tables, metrics.csv, episodes.csv,
                       config.json; never checkpoints, trajectories or logs) and at the end the
                       reports; --out must lie inside this git work tree, unignored
                       (results/ is). A committed run is not redone on a fresh clone.
  --generalization     also score each run's final checkpoint on the generalisation suite
                       (pdsac_learner.evaluation.generalization: env1-3 and env2_moved on
                       both protocols, the 20 held-out rooms on the navigation protocol;
                       eval/<world>/<method>/seed<N>/generalization.json, committed with the
                       run's files by --commit-results; docs/worlds.md)     (default: off)
  --generalization-rooms N  with --generalization: only the first N held-out rooms
  --report-reps N      bootstrap resamples of the statistics in report.md     (default 2000)
  --explorer-steps-per-update D
                       pace every explorer to D env steps per learner update, so that K
                       explorers give K x D transitions per update (the paper's regime,
                       where each actor's Gazebo ran in real time); without it every method
                       gets what the 2 cores give (default: off; out: results/<budget>-paced<D>)
  --train-arg ARG      extra argument for scripts/train.sh (repeatable), e.g.
                       --train-arg --param --train-arg replay_ratio:=0.5; {seed} in it
                       becomes the run's seed, e.g. --train-arg --init-policy --train-arg
                       runs/dagger/seed{seed}/checkpoints/ckpt_4.pt (each seed its own student)
  --sim-param K:=V     simulator setting of training and of every evaluation (repeatable),
                       e.g. vertical_rangefinders:=true (the policy's sensors: its evaluations
                       must see them too); recorded in train_args.txt like --train-arg.
                       Evaluations repeat a run's drone, sensors, limits and observation from
                       its sim_params.yaml anyway, so only noise and randomisation given with
                       --train-arg --sim-param stay training-only
  -h, --help           this text

Layout of the results folder: runs/<world>/<method>/seed<N>/ (train.sh run directories:
checkpoints, metrics.csv, episodes.csv, logs; eval/checkpoints_<world>.csv: every kept
checkpoint on the protocol; checkpoints_<protocol>_<world>.csv: on the others),
eval/<world>/<method>/seed<N>/ (eval_<world>.json/.csv, navigation_<world>.json/.csv,
navigation-noise_<world>.json/.csv, trajectories; complete.json once the run's evaluations are
all done), figures/ (curves_<world>: the mean over seeds with a min-max band;
trajectories_<world>: PNG + PDF), results.md (the table over seeds, and the paper's ordering
PDSAC-P >= PDSAC > SAC-P >= SAC checked on the means at each update count), results.csv (one
row per world, method and update count), results_by_seed.csv, timing.csv (wall-clock seconds
of every training and evaluation), train_args.txt (the --train-arg and pacing arguments of its
runs, less the ROS domains: a rerun with other ones is refused), report.md and
statistics.json (the statistics over seeds; docs/statistics.md), figures/profiles_<world>.png
and curves_ci_<world>.png.

Time on the 2-core development machine (measured: 10,000 updates in env1 took 254-291 s of
training and 6-15 s of evaluation per method; 30,000 updates in env2 / env3 took 12-15 min of
training and about 1 min of evaluation per run; paced to 2 steps per update, 12-14 min):
small about 2 min a run, medium about 14 min, paper about 4 h. The default (12 runs: four
methods on three worlds, one seed) takes about 30 min (small), 3 h (medium), 2 days (paper);
each further seed as long again.
EOF
}

die() { echo "reproduce.sh: $*" >&2; exit 2; }

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUDGET=small UPDATES="" WORLDS=env1,env2,env3 METHODS=sac,sac-p,pdsac,pdsac-p OUT=""
TRIALS=25 EVAL_SEED=0 SEEDS=0 BACKEND=inprocess TRAIN_ARGS=() PACE="" PACE_ARGS=()
PROTOCOLS=paper,navigation,navigation-noise COMMIT=false REPORT_REPS=2000
GENERALIZATION=false GEN_ROOMS="" SIM_ARGS=()
need_value() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value (see --help)"; }
is_uint() { [[ "$1" =~ ^[0-9]+$ ]]; }

while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --budget) need_value "$@"; BUDGET="$2"; shift 2 ;;
    --updates) need_value "$@"; UPDATES="$2"; shift 2 ;;
    --worlds) need_value "$@"; WORLDS="$2"; shift 2 ;;
    --methods) need_value "$@"; METHODS="$2"; shift 2 ;;
    --out) need_value "$@"; OUT="$2"; shift 2 ;;
    --trials-per-target) need_value "$@"; TRIALS="$2"; shift 2 ;;
    --seeds) need_value "$@"; SEEDS="$2"; shift 2 ;;
    --eval-seed) need_value "$@"; EVAL_SEED="$2"; shift 2 ;;
    --seed) die "--seed is ambiguous: --seeds LIST (training) or --eval-seed S (evaluation)" ;;
    --backend) need_value "$@"; BACKEND="$2"; shift 2 ;;
    --train-arg) need_value "$@"; TRAIN_ARGS+=("$2"); shift 2 ;;
    --sim-param) need_value "$@"; [[ "$2" =~ ^[a-z_]+:=.+$ ]] \
        || die "--sim-param wants KEY:=VALUE, got '$2'"; SIM_ARGS+=(--sim-param "$2"); shift 2 ;;
    --explorer-steps-per-update) need_value "$@"; PACE="$2"; shift 2 ;;
    --protocols) need_value "$@"; PROTOCOLS="$2"; shift 2 ;;
    --commit-results) COMMIT=true; shift ;;
    --report-reps) need_value "$@"; REPORT_REPS="$2"; shift 2 ;;
    --generalization) GENERALIZATION=true; shift ;;
    --generalization-rooms) need_value "$@"; GEN_ROOMS="$2"; shift 2 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

case "$BUDGET" in
  small) BUDGET_UPDATES=2000 ;;
  medium) BUDGET_UPDATES=30000 ;;
  paper) BUDGET_UPDATES=500000 ;;
  *) die "unknown budget '$BUDGET' (small, medium or paper)" ;;
esac
UPDATES="${UPDATES:-$BUDGET_UPDATES}"
is_uint "$UPDATES" && [ "$UPDATES" -ge 1 ] || die "--updates must be an integer >= 1, got '$UPDATES'"
is_uint "$TRIALS" && [ "$TRIALS" -ge 1 ] || die "--trials-per-target must be an integer >= 1"
is_uint "$REPORT_REPS" || die "--report-reps must be an integer, got '$REPORT_REPS'"
[ -z "$GEN_ROOMS" ] || { is_uint "$GEN_ROOMS" && [ "$GEN_ROOMS" -le 20 ]; } \
  || die "--generalization-rooms must be an integer from 0 to 20, got '$GEN_ROOMS'"
[ -z "$GEN_ROOMS" ] || $GENERALIZATION || die "--generalization-rooms needs --generalization"
is_uint "$EVAL_SEED" || die "--eval-seed must be a non-negative integer, got '$EVAL_SEED'"
case "$BACKEND" in inprocess|ros) ;; *) die "unknown backend '$BACKEND' (inprocess or ros)" ;; esac
IFS=, read -r -a WORLD_LIST <<<"$WORLDS"
IFS=, read -r -a METHOD_LIST <<<"$METHODS"
[ ${#WORLD_LIST[@]} -ge 1 ] || die "--worlds is empty"
[ ${#METHOD_LIST[@]} -ge 1 ] || die "--methods is empty"
IFS=, read -r -a SEED_LIST <<<"$SEEDS"
[ ${#SEED_LIST[@]} -ge 1 ] || die "--seeds is empty"
for s in "${SEED_LIST[@]}"; do
  is_uint "$s" || die "--seeds wants non-negative integers, got '$s'"
done
for a in "${TRAIN_ARGS[@]}"; do  # the run folders are named after the seeds
  [[ "$a" == seed:=* ]] && die "give training seeds with --seeds, not --train-arg $a"
done
if [ -n "$PACE" ]; then
  [[ "$PACE" =~ ^[0-9]+(\.[0-9]+)?$ ]] && [[ "$PACE" =~ [1-9] ]] \
    || die "--explorer-steps-per-update must be a number > 0, got '$PACE'"
  PACE_ARGS=(--param "explorer_steps_per_update:=$PACE")
fi
for m in "${METHOD_LIST[@]}"; do
  case "$m" in sac|sac-p|pdsac|pdsac-p) ;; *) die "unknown method '$m' (sac, sac-p, pdsac, pdsac-p)" ;; esac
done
for w in "${WORLD_LIST[@]}"; do
  case "$w" in env1|env2|env3) ;; random)
    $GENERALIZATION || die "--worlds random: a run on generated rooms is scored on the generalisation suite only; add --generalization" ;;
    *) die "unknown world '$w' (env1, env2, env3, random)" ;; esac
done
IFS=, read -r -a PROTOCOL_LIST <<<"$PROTOCOLS"
[ ${#PROTOCOL_LIST[@]} -ge 1 ] || die "--protocols is empty"
for p in "${PROTOCOL_LIST[@]}"; do
  case "$p" in paper|navigation|navigation-noise|paper-noise) ;;
    *) die "unknown protocol '$p' (paper, navigation, navigation-noise, paper-noise)" ;; esac
done
[ -x "$ROOT/scripts/train.sh" ] || die "scripts/train.sh is missing"

OUT="${OUT:-results/$BUDGET${PACE:+-paced$PACE}}"
for old in "$OUT"/runs/*/{sac,sac-p,pdsac,pdsac-p}/checkpoints \
           "$OUT"/eval/*/{sac,sac-p,pdsac,pdsac-p}/eval_*.json; do
  # Folders of the one-seed layout (before seed<N>/): mixing them in would hide those runs.
  [ -e "$old" ] && die "$(dirname "$old") is in the one-seed layout; move its contents into $(dirname "$old")/seed0 (the seed it was trained with)"
done
if [ -f "$OUT/timing.csv" ] && [ "$(head -n 1 "$OUT/timing.csv")" != "world,method,seed,stage,updates,seconds" ]; then
  die "$OUT/timing.csv has no seed column (an earlier version wrote it); rename it to keep it"
fi
# The train.sh arguments of the folder's runs: a rerun with others would mix two settings in one
# table (a folder from before this record, or none yet, was trained with none).
# The ROS domains of a run (--learner-domain N, --sim-domain-base N: where its graph lives, so
# that two runs can share the machine) are no setting of its learning: neither recorded nor
# compared (folders recorded before this may hold them; they are dropped when read too).
settings_only() { awk 'skip { skip = 0; next } /^--(learner-domain|sim-domain-base)$/ { skip = 1; next } NF'; }
ARGS_FILE="$OUT/train_args.txt"
wanted=$(printf '%s\n' "${TRAIN_ARGS[@]}" "${PACE_ARGS[@]}" "${SIM_ARGS[@]}" | settings_only)
if [ -f "$ARGS_FILE" ]; then had=$(settings_only <"$ARGS_FILE"); else had=""; fi
if [ "$had" != "$wanted" ] && { [ -f "$ARGS_FILE" ] || [ -d "$OUT/runs" ]; }; then
  die "$OUT was trained with other train.sh arguments ('$(echo $had)', now '$(echo $wanted)'; $ARGS_FILE); give the same ones or another --out"
fi
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
ARGS_FILE="$OUT/train_args.txt"  # absolute too: the commits run with git -C "$OUT"
if [ ! -f "$ARGS_FILE" ]; then
  { [ -z "$wanted" ] || echo "$wanted"; } >"$ARGS_FILE.tmp" && mv "$ARGS_FILE.tmp" "$ARGS_FILE"
fi
cd "$ROOT"
if $COMMIT; then
  git -C "$OUT" rev-parse --is-inside-work-tree >/dev/null 2>&1 \
    || die "--commit-results: $OUT is not inside a git work tree"
  git -C "$OUT" check-ignore -q "$OUT/timing.csv" \
    && die "--commit-results: git ignores $OUT/timing.csv (un-ignore its folder in .gitignore)"
fi
# shellcheck disable=SC1091
. scripts/env.sh
TIMING="$OUT/timing.csv"
[ -f "$TIMING" ] || echo "world,method,seed,stage,updates,seconds" >"$TIMING"
COMMAND="scripts/reproduce.sh --budget $BUDGET --updates $UPDATES --worlds $WORLDS --methods $METHODS --seeds $SEEDS --trials-per-target $TRIALS --eval-seed $EVAL_SEED --backend $BACKEND${PACE:+ --explorer-steps-per-update $PACE}"
[ "$PROTOCOLS" = paper ] && COMMAND+=" --protocols paper"  # the old command line otherwise
[ "$PROTOCOLS" != paper ] && [ "$PROTOCOLS" != paper,navigation,navigation-noise ] && COMMAND+=" --protocols $PROTOCOLS"
for a in "${TRAIN_ARGS[@]}"; do COMMAND+=" --train-arg $a"; done
for ((i = 1; i < ${#SIM_ARGS[@]}; i += 2)); do COMMAND+=" --sim-param ${SIM_ARGS[i]}"; done
$GENERALIZATION && COMMAND+=" --generalization${GEN_ROOMS:+ --generalization-rooms $GEN_ROOMS}"

newest_checkpoint() {  # newest_checkpoint RUN_DIR -> path of the highest-update checkpoint
  local f
  f=$(ls "$1"/checkpoints/ckpt_*.pt 2>/dev/null | sort | tail -n 1 || true)
  [ -n "$f" ] && echo "$f"
}
checkpoint_updates() { local b; b=$(basename "$1" .pt); echo $((10#${b#ckpt_})); }
timed() {  # timed STAGE UPDATES CMD...: runs CMD, appends its wall-clock seconds to timing.csv
  local stage="$1" updates="$2" start=$SECONDS
  shift 2
  "$@"
  echo "$world,$method,$seed,$stage,$updates,$((SECONDS - start))" >>"$TIMING"
}

stem_of() {  # stem_of PROTOCOL WORLD: the evaluation's file stem (pdsac_learner.evaluation.protocols)
  if [ "$1" = paper ]; then echo "eval_$2"; else echo "$1_$2"; fi
}
table_of() {  # table_of PROTOCOL WORLD: eval_run's per-checkpoint table
  if [ "$1" = paper ]; then echo "checkpoints_$2.csv"; else echo "checkpoints_$1_$2.csv"; fi
}
commit_files() {  # commit_files MESSAGE PATH...: commits the paths that exist (and changed)
  local msg="$1" p files=()
  shift
  for p in "$@"; do [ -e "$p" ] && files+=("$p"); done
  [ ${#files[@]} -ge 1 ] || return 0
  git -C "$OUT" add -- "${files[@]}"
  if git -C "$OUT" diff --cached --quiet -- "${files[@]}"; then
    echo "reproduce.sh: nothing new to commit for $msg"
    return 0
  fi
  git -C "$OUT" commit -q -m "results: $msg" --only -- "${files[@]}"
  echo "reproduce.sh: committed $msg ($(git -C "$OUT" rev-parse --short HEAD))"
}
commit_run() {  # the small files of the current run and its evaluations
  local files=("$TIMING" "$ARGS_FILE" "$run/metrics.csv" "$run/episodes.csv" "$run/config.json"
               "$eval_dir/complete.json")
  local f
  for f in "$eval_dir"/*.json "$eval_dir"/*.csv "$run"/eval/checkpoints_*.csv; do
    [ -e "$f" ] && files+=("$f")
  done
  commit_files "$world $method seed $seed, $UPDATES updates" "${files[@]}"
}

on_signal() { trap '' INT TERM; echo "reproduce.sh: interrupted; rerun the same command to continue" >&2; exit 130; }
trap on_signal INT TERM

total=$(( ${#WORLD_LIST[@]} * ${#SEED_LIST[@]} * ${#METHOD_LIST[@]} ))
n=0
echo "reproduce.sh: ${METHOD_LIST[*]} on ${WORLD_LIST[*]}, seeds ${SEED_LIST[*]}, $UPDATES updates each, results in $OUT"
# World by world, and within a world seed by seed: each seed's comparison of the methods is
# complete before the next seed starts.
for world in "${WORLD_LIST[@]}"; do
  for seed in "${SEED_LIST[@]}"; do
    for method in "${METHOD_LIST[@]}"; do
      n=$((n + 1))
      what="[$n/$total] $method on $world, seed $seed"
      run="$OUT/runs/$world/$method/seed$seed"
      eval_dir="$OUT/eval/$world/$method/seed$seed"
      ckpt=$(newest_checkpoint "$run" || true)
      complete="$eval_dir/complete.json"
      # What "complete" means for this run: its protocols, or the suite alone for generated rooms.
      run_protocols=("${PROTOCOL_LIST[@]}") done_as="$PROTOCOLS"
      [ "$world" = random ] && run_protocols=() done_as=generalization
      done_updates=$(sed -n 's/.*"updates": \([0-9]*\),.*/\1/p' "$complete" 2>/dev/null || true)
      if [ -z "$ckpt" ] && [ -n "$done_updates" ] && [ "$done_updates" -ge "$UPDATES" ] \
         && grep -q "\"protocols\": \"$done_as\"" "$complete"; then
        # Committed results of a run whose checkpoints are on another machine: nothing to do.
        echo "reproduce.sh: $what: done already (committed results, $complete)"
        continue
      fi
      if [ -n "$ckpt" ] && [ "$(checkpoint_updates "$ckpt")" -ge "$UPDATES" ]; then
        echo "reproduce.sh: $what: trained already ($(basename "$ckpt"))"
      else
        resume=(); [ -n "$ckpt" ] && resume=(--resume)
        if [ -z "$ckpt" ] && { [ -e "$run/metrics.csv" ] || [ -e "$run/episodes.csv" ]; }; then
          # Stopped before its first checkpoint: nothing to resume; keep it aside, start over.
          aside="$run.incomplete-$(date +%Y%m%d-%H%M%S)"
          mv "$run" "$aside"
          echo "reproduce.sh: $what had no checkpoint yet; moved to $aside"
        fi
        echo "reproduce.sh: $what: training for $UPDATES updates"
        timed train "$UPDATES" scripts/train.sh --method "$method" --world "$world" \
          --seed "$seed" --updates "$UPDATES" --out "$run" --no-final-eval "${resume[@]}" \
          "${TRAIN_ARGS[@]//\{seed\}/$seed}" "${PACE_ARGS[@]}" "${SIM_ARGS[@]}"
        ckpt=$(newest_checkpoint "$run" || true)
        [ -n "$ckpt" ] || die "$method on $world, seed $seed left no checkpoint in $run/checkpoints"
      fi
      for protocol in "${run_protocols[@]}"; do
        result="$eval_dir/$(stem_of "$protocol" "$world").json"
        stage=evaluate; [ "$protocol" = paper ] || stage="evaluate-$protocol"
        if [ -f "$result" ] && [ "$result" -nt "$ckpt" ]; then
          echo "reproduce.sh: $what: evaluated already ($protocol)"
          continue
        fi
        echo "reproduce.sh: $what: evaluating $(basename "$ckpt") ($protocol protocol)"
        backend=inprocess; [ "$protocol" = paper ] && backend="$BACKEND"
        robust=(); [[ "$protocol" == *-noise ]] && robust=(--robustness)
        timed "$stage" "$(checkpoint_updates "$ckpt")" python -m pdsac_learner.evaluate \
          --checkpoint "$ckpt" --world "$world" --backend "$backend" \
          --protocol "${protocol%-noise}" "${robust[@]}" \
          --trials-per-target "$TRIALS" --seed "$EVAL_SEED" --out "$eval_dir" --label "$method" \
          --no-plot "${SIM_ARGS[@]}"
      done
      # Every kept checkpoint on the same protocols: the ordering at equal updates along the way.
      swept=true
      for protocol in "${run_protocols[@]}"; do
        per_ckpt="$run/eval/$(table_of "$protocol" "$world")"
        { [ -f "$per_ckpt" ] && [ "$per_ckpt" -nt "$ckpt" ]; } || swept=false
      done
      if [ ${#run_protocols[@]} = 0 ]; then
        :  # generated rooms: the suite below is the run's evaluation
      elif $swept; then
        echo "reproduce.sh: $what: checkpoints evaluated already"
      else
        echo "reproduce.sh: $what: evaluating every checkpoint (${PROTOCOL_LIST[*]})"
        timed checkpoints "$(checkpoint_updates "$ckpt")" python -m pdsac_learner.evaluation.sweep \
          "$run" --world "$world" --trials-per-target "$TRIALS" --seed "$EVAL_SEED" --no-plot \
          --protocols "$PROTOCOLS" "${SIM_ARGS[@]}"
      fi
      if $GENERALIZATION; then  # the final checkpoint on the rooms it was and was not trained in
        gen="$eval_dir/generalization.json"
        if [ -f "$gen" ] && [ "$gen" -nt "$ckpt" ]; then
          echo "reproduce.sh: $what: generalisation suite scored already"
        else
          echo "reproduce.sh: $what: scoring $(basename "$ckpt") on the generalisation suite"
          timed generalization "$(checkpoint_updates "$ckpt")" \
            python -m pdsac_learner.evaluation.generalization --checkpoint "$ckpt" \
            --out "$eval_dir" --seed "$EVAL_SEED" --trials-per-target "$TRIALS" \
            --label "$method" ${GEN_ROOMS:+--rooms "$GEN_ROOMS"} "${SIM_ARGS[@]}"
        fi
      fi
      printf '{"updates": %s, "checkpoint": "%s", "protocols": "%s"}\n' \
        "$(checkpoint_updates "$ckpt")" "$(basename "$ckpt")" "$done_as" >"$complete.tmp"
      mv "$complete.tmp" "$complete"
      if $COMMIT; then commit_run; fi
    done
  done
done

python -m pdsac_learner.evaluation.paper "$OUT" --command "$COMMAND"
python -m pdsac_learner.evaluation.report "$OUT" --command "$COMMAND" --reps "$REPORT_REPS"
if $COMMIT; then
  commit_files "reports of $(basename "$OUT")" "$OUT/results.md" "$OUT/results.csv" \
    "$OUT/results_by_seed.csv" "$OUT/report.md" "$OUT/statistics.json" "$OUT"/figures/*.png
fi
echo "reproduce.sh: done; results in $OUT/results.md and $OUT/report.md"
