#!/usr/bin/env bash
# Environment of the built workspace: PATH with /usr/bin first (Debian's python3, which sees
# rospy), build/ws/devel/setup.bash, the build/venv with smach, ROS logs under build/ros_home.
#   source scripts/ros_env.sh            # in an interactive shell
#   scripts/ros_env.sh rostest wall_building sim_square.test   # as a prefix
_wb_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ ! -f "$_wb_root/build/ws/devel/setup.bash" ]; then
  echo "ros_env.sh: $_wb_root/build/ws/devel/setup.bash missing: run 'make build' first" >&2
  return 1 2>/dev/null || exit 1
fi
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
# setup.bash reads the positional parameters (--help, --extend, --local): hide ours from it
_wb_args=("$@")
set --
# shellcheck disable=SC1091
source "$_wb_root/build/ws/devel/setup.bash"
set -- "${_wb_args[@]}"
unset _wb_args
if [ -x "$_wb_root/build/venv/bin/python3" ]; then
  export VIRTUAL_ENV="$_wb_root/build/venv"
  export PATH="$VIRTUAL_ENV/bin:$PATH"
fi
export ROS_HOME=${ROS_HOME:-$_wb_root/build/ros_home}
export PYTHONDONTWRITEBYTECODE=1
mkdir -p "$ROS_HOME"
if [ "${BASH_SOURCE[0]}" = "$0" ] && [ $# -gt 0 ]; then
  exec "$@"
fi
