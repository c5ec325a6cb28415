#!/usr/bin/env bash
# Load test of `mvtrack view` (not a CI step): simulates a trial with rendered videos, serves it
# on 127.0.0.1 (a free port), and runs bench/web_load_client.mjs: CLIENTS parallel clients x
# REQUESTS requests each against the frame API with the run's access cookie (GET
# /api/image/<camera>/<frame>.jpg, decoded from the videos; ENDPOINT=frames for the per-frame
# JSON of /api/frames). Prints requests/s, errors, latency p50/p90/p99 and the server's peak
# RSS (VmHWM of /proc/<pid>/status), and checks that a request without the cookie is still
# refused under load.
#   bash bench/web_load.sh [CLIENTS] [REQUESTS] [ENDPOINT] [WORK_DIR]    defaults 20 2000 image
#   MVTRACK=path/to/mvtrack  SECONDS_OF_TRIAL=30  THREADS=<viewer.server.num_threads>
set -euo pipefail
cd "$(dirname "$0")/.."
CLIENTS=${1:-20}
REQUESTS=${2:-2000}
ENDPOINT=${3:-image}
W=${4:-/tmp/mvtrack_web_load}
MVTRACK=${MVTRACK:-build/src/mvtrack/cli/mvtrack}
TRIAL_S=${SECONDS_OF_TRIAL:-30}

trial="$W/trial"
if [[ ! -f "$W/.simulated_$TRIAL_S" ]]; then
  rm -rf "$W"
  mkdir -p "$W"
  "$MVTRACK" --quiet simulate "$trial" --duration "$TRIAL_S" --objects 10 --seed 7 --render-videos >/dev/null
  "$MVTRACK" --quiet calibrate "$trial" >/dev/null
  "$MVTRACK" --quiet track "$trial" >/dev/null
  touch "$W/.simulated_$TRIAL_S"
fi
config=()
if [[ -n "${THREADS:-}" ]]; then
  printf 'preset: tsd\nviewer: {server: {num_threads: %s}}\n' "$THREADS" >"$W/rig.yaml"
  config=(--config "$W/rig.yaml")
fi

"$MVTRACK" view "$trial" "${config[@]}" --port 0 >"$W/url.txt" 2>"$W/server.log" &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
for _ in $(seq 600); do
  grep -q '^http://' "$W/url.txt" 2>/dev/null && break
  kill -0 $pid 2>/dev/null || { cat "$W/server.log"; exit 1; }
  sleep 0.1
done
url=$(head -1 "$W/url.txt")
origin=${url%%/view/*}
cookie="mvtrack_token_${origin##*:}=${url##*token=}"
summary=$(curl -s -H "Cookie: $cookie" "$origin/api/trial")
cameras=$(python3 -c 'import json,sys; print(",".join(c["name"] for c in json.load(sys.stdin)["cameras"]))' <<<"$summary")
frames=$(python3 -c 'import json,sys; print(json.load(sys.stdin)["num_frames"])' <<<"$summary")
rss_start=$(awk '/VmRSS/ {print $2}' /proc/$pid/status)

result=$(node bench/web_load_client.mjs --url "$url" --clients "$CLIENTS" --requests "$REQUESTS" \
  --endpoint "$ENDPOINT" --cameras "$cameras" --frames "$frames")
refused=$(curl -s -o /dev/null -w '%{http_code}' "$origin/api/trial")
hwm=$(awk '/VmHWM/ {print $2}' /proc/$pid/status)
kill $pid
wait $pid || true
trap - EXIT

echo "trial: $TRIAL_S s, $frames frames, cameras $cameras"
echo "server: $(nproc) cores; RSS $((rss_start / 1024)) MiB after start-up, peak (VmHWM) $((hwm / 1024)) MiB"
echo "load: $result"
echo "without the cookie after the load: HTTP $refused"
[[ $refused == 403 ]]
python3 -c 'import json,sys; r=json.loads(sys.argv[1]); sys.exit(1 if r["errors"] else 0)' "$result"
