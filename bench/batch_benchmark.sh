#!/usr/bin/env bash
# Issue #8's bar for `mvtrack batch`: 10 simulated 1-minute, 6-camera trials, one of them
# with a broken annotations file, run with --jobs N (default 2). Prints the wall time, the sum
# of the per-trial times from the summary CSV, their ratio (bar: <= 0.6 with 2 jobs) and every
# trial's status; exits non-zero when a trial other than the broken one fails, the broken one
# does not, or a trial is missing from the summary.
# Usage: bench/batch_benchmark.sh [MVTRACK] [WORK_DIR] [JOBS]
set -euo pipefail
MVTRACK=${1:-build/src/mvtrack/cli/mvtrack}
W=${2:-/tmp/mvtrack_batch_benchmark}
JOBS=${3:-2}
TRIALS=10
BROKEN=s950t07

rm -rf "$W"
mkdir -p "$W"
for t in $(seq 1 $TRIALS); do
  "$MVTRACK" --quiet simulate "$W/s950/t$(printf %02d "$t")" --duration 60 --objects 12 --seed "$t" \
    --session 950 --trial "$t" >/dev/null
done
# Cut the broken trial's annotations mid-list: its calibration must fail with the file named.
printf 'table-side: [1, 2\n' >"$W/s950/t07/$BROKEN.mocap.objecttracking.imageannotations.yaml"

start=$(date +%s.%N)
rc=0
"$MVTRACK" --quiet batch "$W" --jobs "$JOBS" >"$W/batch.log" 2>&1 || rc=$?
end=$(date +%s.%N)

summary="$W/mvtrack_batch_summary.csv"
/usr/bin/python3 - "$summary" "$start" "$end" "$JOBS" "$rc" "$BROKEN" "$TRIALS" <<'EOF'
import csv, sys
path, start, end, jobs, rc, broken, trials = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], int(sys.argv[5]), sys.argv[6], int(sys.argv[7])
rows = list(csv.DictReader(open(path)))
wall = end - start
total = sum(float(r["seconds"]) for r in rows)
print(f"mvtrack batch --jobs {jobs}: {len(rows)} trials, exit code {rc}")
print(f"wall {wall:.2f} s, sum of per-trial times {total:.2f} s, ratio {wall / total:.3f}")
for r in rows:
    print(f"  {r['prefix']}  {r['status']:<7} {float(r['seconds']):6.2f} s  tracklets={r['tracklets'] or '-':>3}  {r['error']}")
bad = [r["prefix"] for r in rows if (r["status"] == "ok") == (r["prefix"] == broken)]
if len(rows) != trials or bad or rc == 0:
    sys.exit(f"unexpected: {len(rows)} rows, wrong status for {bad}, exit code {rc}")
EOF
