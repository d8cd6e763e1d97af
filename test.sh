#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Whole test suite on a fresh Debian 12 machine: installs packages, builds, runs ctest.
set -euo pipefail
cd "$(dirname "$0")"
scripts/install-deps.sh --test
scripts/build.sh
cd "${BUILD_DIR:-build}"
ctest --output-on-failure -j "$(nproc)" "$@"
