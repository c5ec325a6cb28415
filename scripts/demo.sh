#!/usr/bin/env bash
# README command 1: set up, build and run the main job on the built-in default: a simulated
# 3-minute TSD trial, end to end (simulate, calibrate, track, plot, evaluate).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR="${MVTRACK_BUILD_DIR:-build}"
"$BUILD_DIR/src/mvtrack/cli/mvtrack" demo "$@"
