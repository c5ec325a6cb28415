#!/usr/bin/env bash
# README command 2: set up, build and run every test (GoogleTest through ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR="${MVTRACK_BUILD_DIR:-build}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" ${MVTRACK_CTEST_ARGS:-}
