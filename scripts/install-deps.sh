#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages Seedlings builds, tests and runs with. Idempotent; quiet when all
# are present. Needs root (or sudo) only when something is missing.
#   --cluster: also Slurm and munge (slurm-wlm, munge) for the cluster test and
#              scripts/slurm-local.sh; ./run.sh and the build never need them.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config
      libinsighttoolkit5-dev nlohmann-json3-dev libcli11-dev libglm-dev libopencv-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      libglfw3-dev libimgui-dev libgl-dev xvfb xauth xdotool ffmpeg
      mricron-data libvolpack1-dev libgdcm-tools
      clang clang-14 libclang-rt-14-dev clang-format)  # fuzzing (scripts/fuzz.sh), format check
[ "${1:-}" = --cluster ] && pkgs+=(slurm-wlm munge)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
