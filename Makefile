# Hydrone PDSAC. `make train` and `make test` set up everything they need (venv, pinned
# packages, colcon build); each part is skipped when already up to date.
SHELL := /bin/bash
IN_ENV := scripts/in_env.sh
ARGS ?=

test-fast: setup
	@scripts/test.sh --fast $(ARGS)

.PHONY: setup test test-fast lint train bench-sim bench-learner bench-graph bench-imitation bench-navigator bench-auth chaos reproduce results lock clean

setup:
	@scripts/bootstrap.sh

test: setup
	@scripts/test.sh $(ARGS)

lint: setup
	@$(IN_ENV) ruff check .

train: setup
	@scripts/train.sh $(ARGS)

bench-sim: setup
	@$(IN_ENV) python -m hydrone_sim.bench $(ARGS)

bench-learner: setup
	@$(IN_ENV) python -m pdsac_learner.benchmarks.learner $(ARGS)

bench-graph: setup
	@$(IN_ENV) python -m pdsac_learner.benchmarks.graph $(ARGS)

# ~1 min: the GRU student's DAgger fit per frame at 8 / 16 / 32 / 64 flights per batch; JSON.
bench-imitation: setup
	@$(IN_ENV) python -m pdsac_learner.benchmarks.imitation $(ARGS)

# Signing + verification cost per message and the learner's share of it (pdsac_learner.auth).
bench-auth: setup
	@$(IN_ENV) python -m pdsac_learner.auth bench

# ~8-10 min: env1 PDSAC-P under a seeded fault schedule (kills, a rogue node, SIGSTOP); JSON.
chaos: setup
	@$(IN_ENV) python -m pdsac_learner.chaos $(ARGS)

bench-navigator: setup
	@$(IN_ENV) python -m pdsac_actor.bench_navigator $(ARGS)

reproduce: setup
	@scripts/reproduce.sh $(ARGS)

# docs/results.md, each campaign's statistics.json and figures, and the README's headline table
# from the committed results of every campaign in results/campaigns.yaml (its commands made
# them; docs/experiments.md E9); ~1-3 min.
results: setup
	@$(IN_ENV) python -m pdsac_learner.evaluation.campaigns results/campaigns.yaml \
		--out docs/results.md --readme README.md $(ARGS)

# Regenerate requirements.lock from requirements.in in a scratch venv.
lock:
	@scripts/lock.sh

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log .bootstrap/ws.sha
