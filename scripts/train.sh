#!/usr/bin/env bash
# Distributed PDSAC training on one machine: the learner plus K sim + actor pairs, each actor and
# its sim on a ROS domain of their own (actor 0 evaluates, the others explore). Every process
# runs in its own process group with its log in OUT/logs; a process that dies is restarted with
# backoff (the learner with resume:=true); Ctrl-C / SIGTERM stops everything, no orphans left.
# Exits when the learner reaches --updates, after printing the evaluator's success rate.
# OUT/logs/NAME.pid holds the current pid of each process (learner, sim<i>, actor<i>).
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/train.sh [options]        (make train ARGS="...")

  --method M           sac | sac-p | pdsac | pdsac-p                     (default pdsac-p)
  --world W            env1 | env2 | env3 | random, a world or generator spec file (default env1)
  --actors K           sim + actor pairs incl. the evaluator, pdsac*: K-1 explorers
                       (sac and sac-p always use 1 explorer + the evaluator)  (default 5)
  --updates N          learner updates to run (default: sized for ~20 min on 2 cores)
  --envs-per-actor N   envs each explorer runs at once through its sim's batched lockstep
                       (the sim gets n_envs N; the evaluator always runs 1)     (default 1)
  --out DIR            run directory (default runs/<method>-<world>-<time>)
  --resume             continue the run in --out from its newest checkpoint
  --init-policy CKPT   start the new run's policy from that checkpoint's (e.g. a DAgger
                       student: python -m pdsac_learner.imitation); critics, temperature and
                       counters start fresh; with --param critic_warmup:=N the policy is
                       held for the first N updates while the critics learn
  --seed S             seed of the learner and the actors (actor i: S + i; each reseeds its
                       sim)  (default: the YAML's, 0); the same as --param seed:=S
                       --actor-param seed:=S
  --learner-domain D   ROS domain of the learner (default 10)
  --sim-domain-base B  actor i and its sim use domain B+i (default 11)
  --param K:=V         learner parameter (repeatable); profile (tuned | paper, the
                       settings of pdsac.yaml), network / n-step keys and
                       explorer_steps_per_update reach the actors too
  --actor-param K:=V   actor parameter (repeatable)
  --sim-param K:=V     sim / task parameter (repeatable), e.g. shaping:=10; written to
                       OUT/sim_params.yaml, which the sims, actors and learner all read
  --nice N             niceness of sims and actors, so the learner keeps its core (default 19)
  --auth-key-file F    shared key (python -m pdsac_learner.auth keygen F): actors sign their
                       experience and episodes, the learner its weights, and each drops what
                       is unsigned, forged or replayed (default: $HYDRONE_AUTH_KEY_FILE or none)
  --no-final-eval      skip the final evaluation (evaluator episodes and the paper's
                       100-trial protocol on the final checkpoint)
  -h, --help           this text

Defaults of `make train` (no arguments): PDSAC-P in env1 with K = 5, sized to finish in
about 20 minutes on a 2-core machine.
EOF
}

die() { echo "train.sh: $*" >&2; exit 2; }

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
METHOD=pdsac-p WORLD=env1 ACTORS=5 UPDATES="" OUT="" RESUME=false INIT_POLICY=""
AUTH_KEY_FILE="${HYDRONE_AUTH_KEY_FILE:-}"
SEED="" LEARNER_DOMAIN=10 SIM_BASE=11 FINAL_EVAL=true ACTORS_GIVEN=false NICE=19
# 1 env per explorer by default: at replay ratio 0.25 the learner needs ~150 env steps/s, which
# 4 single-env explorers exceed, so more envs would only take CPU from the learner.
ENVS_PER_ACTOR=1
# Default length of the main job (PDSAC-P, env1, K = 5): on the 2-core machine, shared with
# other work (load average 10-14), `make train` ran ~25 updates/s (data-bound at replay ratio
# 0.25, ~100 env steps/s), took 11 min 13 s in all and its final evaluation gave 100 % (20/20);
# an earlier run's evaluator was at 100 % between 14k and 16k updates.
DEFAULT_UPDATES=16000
LEARNER_PARAMS=() ACTOR_PARAMS=() SIM_PARAMS=()
SHARED_KEYS=" profile actor_hidden log_std_min log_std_max n_step gamma explorer_steps_per_update "

need_value() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value (see --help)"; }
is_uint() { [[ "$1" =~ ^[0-9]+$ ]]; }
check_param() { [[ "$2" =~ ^[A-Za-z_][A-Za-z0-9_.]*:=.*$ ]] || die "$1 wants KEY:=VALUE, got '$2'"; }

while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --method) need_value "$@"; METHOD="$2"; shift 2 ;;
    --world) need_value "$@"; WORLD="$2"; shift 2 ;;
    --actors) need_value "$@"; ACTORS="$2"; ACTORS_GIVEN=true; shift 2 ;;
    --updates) need_value "$@"; UPDATES="$2"; shift 2 ;;
    --envs-per-actor) need_value "$@"; ENVS_PER_ACTOR="$2"; shift 2 ;;
    --out) need_value "$@"; OUT="$2"; shift 2 ;;
    --resume) RESUME=true; shift ;;
    --init-policy) need_value "$@"; INIT_POLICY="$2"; shift 2 ;;
    --seed) need_value "$@"; SEED="$2"; shift 2 ;;
    --learner-domain) need_value "$@"; LEARNER_DOMAIN="$2"; shift 2 ;;
    --sim-domain-base) need_value "$@"; SIM_BASE="$2"; shift 2 ;;
    --param) need_value "$@"; check_param "$1" "$2"; LEARNER_PARAMS+=("$2"); shift 2 ;;
    --actor-param) need_value "$@"; check_param "$1" "$2"; ACTOR_PARAMS+=("$2"); shift 2 ;;
    --sim-param) need_value "$@"; check_param "$1" "$2"; SIM_PARAMS+=("$2"); shift 2 ;;
    --nice) need_value "$@"; NICE="$2"; shift 2 ;;
    --auth-key-file) need_value "$@"; AUTH_KEY_FILE="$2"; shift 2 ;;
    --no-final-eval) FINAL_EVAL=false; shift ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

case "$METHOD" in
  sac|sac-p) EXPLORERS=1
    if $ACTORS_GIVEN && [ "$ACTORS" != 2 ]; then
      echo "train.sh: $METHOD uses one explorer + the evaluator (--actors $ACTORS ignored)" >&2
    fi
    ACTORS=2 ;;
  pdsac|pdsac-p)
    is_uint "$ACTORS" && [ "$ACTORS" -ge 2 ] || die "--actors must be an integer >= 2, got '$ACTORS'"
    EXPLORERS=$((ACTORS - 1)) ;;
  *) die "unknown method '$METHOD' (choose from sac, sac-p, pdsac, pdsac-p)" ;;
esac
UPDATES="${UPDATES:-$DEFAULT_UPDATES}"
is_uint "$ENVS_PER_ACTOR" && [ "$ENVS_PER_ACTOR" -ge 1 ] || die "--envs-per-actor must be an integer >= 1, got '$ENVS_PER_ACTOR'"
is_uint "$NICE" && [ "$NICE" -le 19 ] || die "--nice must be an integer in 0..19, got '$NICE'"
is_uint "$UPDATES" && [ "$UPDATES" -ge 1 ] || die "--updates must be an integer >= 1, got '$UPDATES'"
if [ -n "$SEED" ]; then  # first, so that an explicit --param / --actor-param seed:= wins
  is_uint "$SEED" || die "--seed must be a non-negative integer, got '$SEED'"
  LEARNER_PARAMS=("seed:=$SEED" "${LEARNER_PARAMS[@]}")
  ACTOR_PARAMS=("seed:=$SEED" "${ACTOR_PARAMS[@]}")
fi
is_uint "$LEARNER_DOMAIN" && [ "$LEARNER_DOMAIN" -le 232 ] || die "--learner-domain must be in 0..232"
is_uint "$SIM_BASE" && [ $((SIM_BASE + ACTORS - 1)) -le 232 ] || die "--sim-domain-base + actors must stay in 0..232"
if [ "$LEARNER_DOMAIN" -ge "$SIM_BASE" ] && [ "$LEARNER_DOMAIN" -lt $((SIM_BASE + ACTORS)) ]; then
  die "--learner-domain $LEARNER_DOMAIN collides with the sim domains $SIM_BASE..$((SIM_BASE + ACTORS - 1))"
fi
case "$WORLD" in
  */*|*.yaml) [ -f "$WORLD" ] || die "world file '$WORLD' does not exist"; WORLD="$(cd "$(dirname "$WORLD")" && pwd)/$(basename "$WORLD")" ;;
  env1|env2|env3|random) ;;
  *) die "unknown world '$WORLD' (env1, env2, env3, random or a path to a world or generator spec file)" ;;
esac
if [ -n "$INIT_POLICY" ]; then
  [ -f "$INIT_POLICY" ] || die "--init-policy '$INIT_POLICY' does not exist"
  INIT_POLICY="$(cd "$(dirname "$INIT_POLICY")" && pwd)/$(basename "$INIT_POLICY")"
  LEARNER_PARAMS=("init_policy:=$INIT_POLICY" "${LEARNER_PARAMS[@]}")
fi
OUT="${OUT:-runs/$METHOD-$(basename "${WORLD%.yaml}")-$(date +%Y%m%d-%H%M%S)}"
if ! $RESUME && [ -d "$OUT/checkpoints" ] && [ -n "$(ls -A "$OUT/checkpoints" 2>/dev/null)" ]; then
  die "$OUT already holds a run; pass --resume to continue it or choose another --out"
fi
if ! $RESUME && { [ -e "$OUT/metrics.csv" ] || [ -e "$OUT/episodes.csv" ]; }; then
  # A run stopped before its first checkpoint: its logs would mix with this run's.
  die "$OUT holds the logs of an earlier run but no checkpoint to resume; remove it or choose another --out"
fi
mkdir -p "$OUT/logs"
OUT="$(cd "$OUT" && pwd)"

# shellcheck disable=SC1091
. "$ROOT/scripts/env.sh"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export HYDRONE_RUN_DIR="$OUT"  # marks every process of this run (tests look for orphans by it)
# The key file reaches the learner and every actor as HYDRONE_AUTH_KEY_FILE (their
# auth_key_file parameter's fallback); it is checked here first (mode, length: one line).
if [ -n "$AUTH_KEY_FILE" ]; then
  [ -f "$AUTH_KEY_FILE" ] || die "--auth-key-file '$AUTH_KEY_FILE' does not exist"
  AUTH_KEY_FILE="$(cd "$(dirname "$AUTH_KEY_FILE")" && pwd)/$(basename "$AUTH_KEY_FILE")"
  python -m pdsac_learner.auth check "$AUTH_KEY_FILE" >/dev/null || exit 2
  export HYDRONE_AUTH_KEY_FILE="$AUTH_KEY_FILE"
else
  unset HYDRONE_AUTH_KEY_FILE
fi

executable() {  # executable PKG EXE -> the command that runs it
  local installed="$ROOT/ros2_ws/install/$1/lib/$1/$2"
  if [ -x "$installed" ]; then echo "$installed"
  elif command -v ros2 >/dev/null; then echo "ros2 run $1 $2"
  else die "$1 $2 is not built; run 'make setup'"; fi
}
LEARNER_EXE=$(executable pdsac_learner learner)
ACTOR_EXE=$(executable pdsac_actor actor)
SIM_EXE=$(executable hydrone_sim sim)

# A generated world (random or a generator spec, docs/worlds.md): the explorers' sims draw a
# room per episode; the evaluator (sim0/actor0) and the final evaluation score one fixed room.
EVAL_WORLD="$WORLD"
if python -m hydrone_sim.heldout preview "$WORLD" "$OUT/eval_world.yaml" >/dev/null; then
  EVAL_WORLD="$OUT/eval_world.yaml"
elif [ $? -ne 1 ]; then exit 2  # a bad generator spec (the one-line error is printed)
fi
world_of() { [ "$1" = 0 ] && echo "$EVAL_WORLD" || echo "$WORLD"; }

ros_params() { local p; for p in "$@"; do printf -- '-p\n%s\n' "$p"; done; }
# --sim-param values go into one parameter file that the sims read (--params-file) and the
# learner and actors too (sim_config), so a task setting such as shaping changes the rewards
# the actors compute and the bounds the learner checks, not only the sims.
SIM_FILE_ARGS=() TASK_FILE_PARAMS=()
if [ ${#SIM_PARAMS[@]} -gt 0 ]; then
  python -m hydrone_sim.config write "$OUT/sim_params.yaml" "${SIM_PARAMS[@]}" || exit 2
  SIM_FILE_ARGS=(--params-file "$OUT/sim_params.yaml")
  TASK_FILE_PARAMS=("sim_config:=$OUT/sim_params.yaml")
fi
ACTOR_SHARED=()
for p in "${LEARNER_PARAMS[@]}"; do
  case "$SHARED_KEYS" in *" ${p%%:=*} "*) ACTOR_SHARED+=("$p") ;; esac
done

final_eval_episodes() { $FINAL_EVAL && echo 20 || echo 0; }
n_envs_of() { [ "$1" = 0 ] && echo 1 || echo "$ENVS_PER_ACTOR"; }  # the evaluator runs one

# Command line of each process, by name: learner, sim<i>, actor<i>.
command_for() {
  local name="$1" resume="$2" i
  case "$name" in
    learner)
      mapfile -t extra < <(ros_params "${TASK_FILE_PARAMS[@]}" "${LEARNER_PARAMS[@]}")
      echo "ROS_DOMAIN_ID=$LEARNER_DOMAIN"
      printf '%s\n' $LEARNER_EXE --ros-args -p "method:=$METHOD" -p "world:=$WORLD" \
        -p "run_dir:=$OUT" -p "max_updates:=$UPDATES" -p "resume:=$resume" \
        -p "n_actors:=$ACTORS" -p "final_eval_episodes:=$(final_eval_episodes)" "${extra[@]}" ;;
    sim*)
      i="${name#sim}"
      echo "ROS_DOMAIN_ID=$((SIM_BASE + i))"
      printf '%s\n' nice -n "$NICE" $SIM_EXE --ros-args "${SIM_FILE_ARGS[@]}" -p "world:=$(world_of "$i")" \
        -p "n_envs:=$(n_envs_of "$i")" ;;
    actor*)
      i="${name#actor}"
      local role=explore; [ "$i" = 0 ] && role=evaluate
      mapfile -t extra < <(ros_params "${TASK_FILE_PARAMS[@]}" "${ACTOR_SHARED[@]}" "${ACTOR_PARAMS[@]}")
      echo "ROS_DOMAIN_ID=$LEARNER_DOMAIN"
      printf '%s\n' nice -n "$NICE" $ACTOR_EXE --ros-args -p "actor_id:=$i" -p "role:=$role" \
        -p "world:=$(world_of "$i")" -p "learner_domain:=$LEARNER_DOMAIN" \
        -p "sim_domain_base:=$SIM_BASE" -p "n_envs:=$(n_envs_of "$i")" "${extra[@]}" ;;
  esac
}

declare -A PID=() BACKOFF=() STARTED=() RETIRED=()
NAMES=(learner)
for ((i = 0; i < ACTORS; i++)); do NAMES+=("sim$i" "actor$i"); done

# Job control: every background process gets a process group of its own (killed as a whole),
# yet stays in this session, so the kernel's per-session autogroup lets `nice` give the learner
# priority over the sims and actors (with setsid each would be its own autogroup, nice void).
set -m

start() {  # start NAME [resume]: own process group, log appended to logs/NAME.log
  local name="$1" resume="${2:-false}" lines domain
  mapfile -t lines < <(command_for "$name" "$resume")
  domain="${lines[0]#ROS_DOMAIN_ID=}"
  echo "=== $(date -u +%FT%TZ) start: ${lines[*]:1}" >>"$OUT/logs/$name.log"
  ROS_DOMAIN_ID="$domain" "${lines[@]:1}" >>"$OUT/logs/$name.log" 2>&1 </dev/null &
  PID[$name]=$!
  STARTED[$name]=$SECONDS
  echo "${PID[$name]}" >"$OUT/logs/$name.pid"
}

signal_group() { kill "-$1" -- "-$2" 2>/dev/null || true; }

stop_all() {  # actors first (they flush), then sims, the learner last (final checkpoint)
  local name pid group deadline
  for group in actor sim learner; do
    for name in "${!PID[@]}"; do
      [[ "$name" == "$group"* ]] && signal_group INT "${PID[$name]}"
    done
    deadline=$((SECONDS + 15))
    for name in "${!PID[@]}"; do
      [[ "$name" == "$group"* ]] || continue
      pid="${PID[$name]}"
      while kill -0 "$pid" 2>/dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.2; done
      signal_group KILL "$pid"
      wait "$pid" 2>/dev/null || true
      unset "PID[$name]"
    done
  done
}

on_signal() {
  trap '' INT TERM
  echo "train.sh: stopping (signal)" >&2
  stop_all
  exit 130
}
trap on_signal INT TERM

echo "train.sh: $METHOD on $WORLD, $EXPLORERS explorer(s) x $ENVS_PER_ACTOR env(s) + evaluator, $UPDATES updates, run dir $OUT"
echo "train.sh: learner domain $LEARNER_DOMAIN, sims on $SIM_BASE..$((SIM_BASE + ACTORS - 1)), logs in $OUT/logs"
if [ -n "$AUTH_KEY_FILE" ]; then echo "train.sh: experience and weights signed with $AUTH_KEY_FILE"
else echo "train.sh: no auth key: anyone on the learner domain can feed the replay and the actors"; fi
for name in "${NAMES[@]}"; do
  if [ "$name" = learner ]; then start learner "$RESUME"; else start "$name"; fi
  BACKOFF[$name]=1
done

last_progress=""
learner_rc=""
while :; do
  sleep 1 & wait $! || true
  for name in "${NAMES[@]}"; do
    [ -n "${RETIRED[$name]:-}" ] && continue
    pid="${PID[$name]:-}"
    [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null && continue
    rc=0; wait "$pid" 2>/dev/null || rc=$?
    if [ "$name" = learner ] && [ "$rc" = 0 ]; then learner_rc=0; break 2; fi
    if [ "$rc" = 2 ] && [ $((SECONDS - ${STARTED[$name]})) -lt 30 ]; then
      echo "train.sh: $name refused to start (exit 2): $(grep -v '^===' "$OUT/logs/$name.log" | tail -n 1)" >&2
      stop_all; exit 2
    fi
    # A process that ran for a while gets a fresh backoff; one that keeps dying waits longer.
    [ $((SECONDS - ${STARTED[$name]})) -gt 60 ] && BACKOFF[$name]=1
    echo "train.sh: $name exited (rc $rc); restarting in ${BACKOFF[$name]} s" >&2
    sleep "${BACKOFF[$name]}" & wait $! || true
    if [ "$name" = learner ]; then start learner true; else start "$name"; fi
    BACKOFF[$name]=$(( BACKOFF[$name] * 2 > 30 ? 30 : BACKOFF[$name] * 2 ))
  done
  # Progress: the learner's newest progress line; explorers retire at the final evaluation.
  line=$(grep -a 'updates [0-9]*/' "$OUT/logs/learner.log" 2>/dev/null | tail -n 1 || true)
  if [ -n "$line" ] && [ "$line" != "$last_progress" ]; then
    echo "${line#*]: }"; last_progress="$line"
  fi
  if [ -z "${RETIRED[actor1]:-}" ] && grep -aq 'final evaluation: waiting' "$OUT/logs/learner.log" 2>/dev/null; then
    for ((i = 1; i < ACTORS; i++)); do
      for name in "actor$i" "sim$i"; do
        RETIRED[$name]=1; signal_group INT "${PID[$name]}"
      done
    done
  fi
done

stop_all
if [ -f "$OUT/final_eval.json" ]; then
  python - "$OUT/final_eval.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"train.sh: evaluator success rate {r['success_rate']:.1f} % over {r['episodes']} episodes "
      f"(policy v{r['policy_version']}, {r['learner_updates']} updates), "
      f"return {r['return_mean']:.1f} +- {r['return_std']:.1f}")
EOF
fi
# The paper's protocol (4 fixed targets x 25 trials, deterministic policy, reward 200 / -20 / 0)
# on the final checkpoint, in-process: the table of `pdsac_learner.evaluate`.
if $FINAL_EVAL; then
  final_ckpt=$(ls "$OUT"/checkpoints/ckpt_*.pt 2>/dev/null | LC_ALL=C sort | tail -n 1 || true)
  if [ -n "$final_ckpt" ]; then
    echo "train.sh: paper protocol on $final_ckpt"
    # The run's physical settings (limits, sensors, noise) and what shapes the policy's input
    # apply; its other task settings (shaping, random starts, episode length) do not: the
    # protocol is the paper's.
    eval_params=()
    while IFS= read -r p; do
      [ -n "$p" ] && eval_params+=(--sim-param "$p")
    done < <(python -m hydrone_sim.config eval-params "${SIM_PARAMS[@]}")
    python -m pdsac_learner.evaluate --checkpoint "$final_ckpt" --world "$EVAL_WORLD" \
      --label "$METHOD" --out "$OUT/eval" "${eval_params[@]}" \
      || echo "train.sh: final evaluation failed" >&2
  fi
fi
echo "train.sh: done; run directory $OUT"
