#!/usr/bin/env bash
# make trial: the simulated trial on its own ROS master (a free port, printed, so rviz or
# `rostopic` can attach with ROS_MASTER_URI), so it never mixes with another running ROS graph.
# The simulator's launch output goes to build/trial/launch.log; the terminal shows the trial.
# Usage: scripts/trial.sh ARENA SEED REPORT
set -eo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
arena=$1 seed=$2 report=$3
out=$(dirname "$report"); mkdir -p "$out"
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
if ! "$root/scripts/ros_env.sh" rosrun wall_building arena_tool check "$arena"; then
  echo "[trial] invalid arena file: $arena" >&2; exit 2
fi
echo "[trial] arena $arena, seed $seed, ROS master $ROS_MASTER_URI (simulator log: $out/launch.log)"
"$root/scripts/ros_env.sh" roslaunch --skip-log-check -p "$port" wall_building simulation.launch \
  arena:="$arena" seed:="$seed" rtf:=0 lockstep_wait_for:=/trial_flight > "$out/launch.log" 2>&1 &
launch=$!
trap 'kill -INT $launch 2>/dev/null; wait $launch 2>/dev/null || true' EXIT
for _ in $(seq 300); do     # up to 30 s for the master
  "$root/scripts/ros_env.sh" python3 -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)' \
    2>/dev/null && break
  kill -0 $launch 2>/dev/null || { echo "[trial] the simulator failed to start:" >&2; tail -n 30 "$out/launch.log" >&2; exit 1; }
  sleep 0.1
done
set +e
"$root/scripts/ros_env.sh" rosrun wall_building trial_flight _arena:="$arena" _report:="$report"
rc=$?
exit $rc
