#!/usr/bin/env bash
# Build the package in a throw-away catkin workspace build/ws whose src/wall_building links to the
# repository root.  Usage: scripts/build.sh [extra catkin_make args]
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws="$root/build/ws"
mkdir -p "$ws/src"
ln -sfn "$root" "$ws/src/wall_building"
cd "$ws"
catkin_make -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON "$@" > "$root/build/catkin_make.log" 2>&1 \
  || { tail -n 60 "$root/build/catkin_make.log"; echo "[build] FAILED (full log: build/catkin_make.log)" >&2; exit 1; }
grep -E "warning:" "$root/build/catkin_make.log" | grep -v "^CMake" | head -n 20 || true
echo "[build] ok: $ws"
