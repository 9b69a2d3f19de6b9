# wall_building: the two commands of the README quick start are `make trial` and `make test`.
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
SEED ?= 1
# make trial: ARENA = an arena file (empty: a random arena from SEED); TRIAL_ARGS = more run_trial
# options, e.g. TRIAL_ARGS="--duration 300 --no-cameras" (docs/trial.md)
ARENA ?=
TRIAL_ARGS ?=

.PHONY: deps build test trial bench acceptance clean lint

deps:
	@scripts/install_deps.sh

build: deps
	@scripts/build.sh

test: build
	@scripts/run_tests.sh

trial: build
	@scripts/trial.sh $(SEED) "$(if $(ARENA),$(abspath $(ARENA)))" $(TRIAL_ARGS)

bench: build
	@scripts/ros_env.sh python3 scripts/bench/run_all.py

# make acceptance: issue 7's acceptance, five full trials (about an hour on two idle cores);
# SEEDS, ACCEPT_ARGS (after --: run_trial options, e.g. ACCEPT_ARGS="-- --map-from-arena")
SEEDS ?= 1 2 3 4 5
ACCEPT_ARGS ?=
acceptance: build
	@scripts/ros_env.sh python3 scripts/bench/acceptance_trials.py --seeds $(SEEDS) $(ACCEPT_ARGS)

lint:
	@catkin_lint -W2 --offline . || true

clean:
	rm -rf build
