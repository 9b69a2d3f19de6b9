# wall_building: the two commands of the README quick start are `make trial` and `make test`.
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
SEED ?= 1
# make trial: ARENA = an arena file (empty: a random arena from SEED); TRIAL_ARGS = more run_trial
# options, e.g. TRIAL_ARGS="--duration 300 --no-cameras" (docs/trial.md)
ARENA ?=
TRIAL_ARGS ?=

.PHONY: deps build test trial bench clean lint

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

lint:
	@catkin_lint -W2 --offline . || true

clean:
	rm -rf build
