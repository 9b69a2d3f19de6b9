#!/usr/bin/env bash
# make trial: one simulated trial through run_trial (docs/trial.md), report in build/trial.
# Usage: scripts/trial.sh SEED [ARENA] [more run_trial options...]
#   ARENA empty: a random arena from the seed.  run_trial starts its own ROS master on a free port.
set -eo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seed=${1:?usage: scripts/trial.sh SEED [ARENA] [run_trial options]}
arena=${2:-}
shift 2 || shift $#
args=(--seed "$seed" --report "$root/build/trial")
if [ -n "$arena" ]; then args+=(--arena "$arena"); fi
exec "$root/scripts/ros_env.sh" rosrun wall_building run_trial "${args[@]}" "$@"
