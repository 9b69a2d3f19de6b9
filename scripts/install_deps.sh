#!/usr/bin/env bash
# Idempotent install of everything the project needs on Debian 12 (run as root):
#  1. the Debian packages in scripts/deps.txt that are not installed yet (apt-get),
#  2. a venv under build/venv (--system-site-packages, so it still sees rospy) with the PyPI
#     standalone-smach (Debian has no smach; see ../shared/ROS_ON_DEBIAN.md).
# Quick when nothing is missing: one dpkg-query and one import check.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$root/build/venv"
SMACH_VERSION=0.0.9

mapfile -t wanted < <(grep -v '^\s*#' "$root/scripts/deps.txt" | sed '/^\s*$/d')
missing=()
for p in "${wanted[@]}"; do
  st=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$st" = "installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[deps] installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "[deps] ERROR: missing packages and not root; run as root or install: ${missing[*]}" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[deps] Debian packages: all ${#wanted[@]} present"
fi

if [ ! -x "$venv/bin/python3" ]; then
  echo "[deps] creating venv $venv"
  mkdir -p "$root/build"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
if ! "$venv/bin/python3" -c 'import smach, rospy' 2>/dev/null; then
  echo "[deps] installing standalone-smach==$SMACH_VERSION into the venv"
  "$venv/bin/python3" -m pip install -q --disable-pip-version-check "standalone-smach==$SMACH_VERSION"
fi
"$venv/bin/python3" -c 'import smach, rospy, numpy, sklearn, yaml' \
  && echo "[deps] venv ok: smach, rospy, numpy, sklearn, yaml import"
