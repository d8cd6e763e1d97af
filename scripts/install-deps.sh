#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages Seedlings needs. Idempotent; quiet when all are present. Needs root
# (or sudo) only when something is missing.
#   scripts/install-deps.sh           build and run (./run.sh)
#   scripts/install-deps.sh --test    also what the test suite runs (./test.sh)
#   scripts/install-deps.sh --fuzz    also the libFuzzer toolchain (scripts/fuzz.sh, .ci/run)
#   scripts/install-deps.sh --cluster also Slurm and munge for the cluster test and
#                                     scripts/slurm-local.sh
#   scripts/install-deps.sh --bench   also VTK's Python bindings for scripts/bench_vtk.py (the peer
#                                     figures of docs/benchmarks.md; not needed by CI)
# Flags combine. Each package is listed with what uses it.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config      # the build
      libinsighttoolkit5-dev                # NIfTI, NRRD, MetaImage, MINC, DICOM reading (engine/io)
      nlohmann-json3-dev libcli11-dev libglm-dev libopencv-dev  # sessions, flags, maths, PNG/MP4
      libgtest-dev                          # tests/ is part of the default build
      libhwy-dev                            # Google Highway: the SIMD compositor (engine/render)
      libglfw3-dev libimgui-dev libgl-dev   # the workbench (app/gui_*)
      mricron-data libvolpack1-dev)         # the ch2 and brainsmall aliases
for arg in "$@"; do
  case "$arg" in
    --test) pkgs+=(xvfb xauth                    # the GUI test runs under Xvfb (scripts/gui_test.sh)
                   xdotool                       # real clicks in the GUI monkey test
                   libx11-dev                    # tests/tools/xdnd_drop: real drag-and-drop in gui_files
                   imagemagick                   # `compare` of GUI read-backs (scripts/gui_test.sh)
                   ffmpeg                        # ffprobe counts video frames (tests/app, gui_test.sh)
                   python3                       # JSON checks in scripts/gui_test.sh
                   python3-nibabel               # RAS affines the info test compares with (tests/app) and
                                                 # the public corpus (tests/nibabel_corpus.py)
                   python3-h5py                  # nibabel's MINC 2 (HDF5) reading, in that corpus
                   python3-pydicom               # the DICOM oracle of that corpus
                   libgdcm-tools                 # gdcmgendir writes the DICOMDIR of tests/engine
                   clang-format) ;;              # format_check (scripts/format.sh)
    --fuzz) pkgs+=(clang clang-14 libclang-rt-14-dev) ;;  # libFuzzer + sanitizer runtimes (scripts/fuzz.sh)
    --cluster) pkgs+=(slurm-wlm munge) ;;  # a single-node Slurm (tests/cluster/)
    --bench) pkgs+=(python3-vtk9 xvfb xauth) ;;  # VTK's ray caster, offscreen under Xvfb (scripts/bench_vtk.py)
    *) echo "install-deps: unknown flag $arg (expected --test, --fuzz, --cluster, --bench)" >&2; exit 2 ;;
  esac
done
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
