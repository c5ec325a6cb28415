#!/usr/bin/env bash
# Issue #17's speed bar for `mvtrack compare`: a simulated 3-minute, 6-camera trial with a
# 120 Hz Motive-layout reference for 5 objects (all carried in seed 1), calibrated and tracked; then `mvtrack compare`
# (read the Motive CSV and the trajectories CSV, match, time-offset search, statistics, write
# the report files and the PNG + SVG figure) is timed RUNS times. Prints each wall time and the
# median; exits non-zero when the median is 2 s or more.
# Usage: bench/compare_benchmark.sh [MVTRACK] [WORK_DIR] [RUNS]
set -euo pipefail
MVTRACK=${1:-build/src/mvtrack/cli/mvtrack}
W=${2:-/tmp/mvtrack_compare_benchmark}
RUNS=${3:-3}
T="$W/s900t01"

rm -rf "$W"
mkdir -p "$W"
"$MVTRACK" --quiet simulate "$T" --seed 1 --reference cereal,nutella,bread,salt,plate--pasta >/dev/null
"$MVTRACK" --quiet calibrate "$T" >/dev/null
"$MVTRACK" --quiet track "$T" >/dev/null
ls -l "$T"/s900t01.mocap.motive.csv | awk '{printf "reference: %.1f MB\n", $5 / 1e6}'
times=()
for i in $(seq 1 "$RUNS"); do
  start=$(date +%s.%N)
  "$MVTRACK" --quiet compare "$T" >"$W/compare.log"
  end=$(date +%s.%N)
  times+=("$(echo "$end - $start" | bc -l)")
  printf 'run %d: %.2f s\n' "$i" "${times[-1]}"
done
head -6 "$W/compare.log"
median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR + 1) / 2)]}')
printf 'median: %.2f s (bar: < 2 s)\n' "$median"
awk -v m="$median" 'BEGIN {exit !(m < 2.0)}'
