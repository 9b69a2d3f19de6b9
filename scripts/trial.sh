#!/usr/bin/env bash
# make trial: the simulated trial on its own ROS master (a free port, printed, so rviz or
# `rostopic` can attach with ROS_MASTER_URI), so it never mixes with another running ROS graph.
# Usage: scripts/trial.sh ARENA SEED REPORT [extra roslaunch args]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
arena=$1 seed=$2 report=$3; shift 3
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
echo "[trial] arena $arena, seed $seed, ROS master $ROS_MASTER_URI"
exec "$root/scripts/ros_env.sh" roslaunch --skip-log-check -p "$port" wall_building trial.launch \
  arena:="$arena" seed:="$seed" report:="$report" "$@"
