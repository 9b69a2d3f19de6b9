#!/usr/bin/env bash
# Build the package in a throw-away catkin workspace build/ws whose src/wall_building links to the
# repository root: a directory of links to every top-level entry of the repository except build/
# itself (a plain link to the root would let rosrun/roslaunch crawl build/ws/src/... in a loop).
# Usage: scripts/build.sh [extra catkin_make args]
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws="$root/build/ws"
pkg="$ws/src/wall_building"
mkdir -p "$ws/src"
[ -L "$pkg" ] && rm -f "$pkg"
mkdir -p "$pkg"
for entry in "$root"/* "$root"/.[!.]*; do
  name=$(basename "$entry")
  case "$name" in build|.git|'.[!.]*') continue ;; esac
  [ -e "$entry" ] && ln -sfn "$entry" "$pkg/$name"
done
for link in "$pkg"/* "$pkg"/.[!.]*; do     # entries removed from the repository
  [ -L "$link" ] && [ ! -e "$link" ] && rm -f "$link"
done
cd "$ws"
catkin_make -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON "$@" > "$root/build/catkin_make.log" 2>&1 \
  || { tail -n 60 "$root/build/catkin_make.log"; echo "[build] FAILED (full log: build/catkin_make.log)" >&2; exit 1; }
catkin_make tests >> "$root/build/catkin_make.log" 2>&1 \
  || { tail -n 60 "$root/build/catkin_make.log"; echo "[build] tests FAILED (full log: build/catkin_make.log)" >&2; exit 1; }  # gtest executables
grep -E "warning:" "$root/build/catkin_make.log" | grep -v "^CMake" | head -n 20 || true
echo "[build] ok: $ws"
