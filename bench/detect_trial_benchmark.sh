#!/usr/bin/env bash
# Trial-level detection throughput (docs/detection_runtime.md, "A whole trial"): `mvtrack detect`
# over the 6 cameras of a rendered 1280x720 trial (mvtrack simulate --render-videos at scale 1,
# mp4v), every frame, decode and writing included. For each model and schedule: the median of
# RUNS wall times, frames/s and ms per frame over all cameras, and the peak resident memory.
# Schedules: "cameras" runs one camera per core with one inference thread each (the default),
# "dnn" one camera at a time with OpenCV DNN's threads on every core.
#   bash bench/detect_trial_benchmark.sh [SECONDS=2] [RUNS=3]
# Models: the genuine ultralytics exports of ../shared/data/ultralytics (YOLOv8n, YOLO11n at 640),
# or MVTRACK_BENCH_MODELS="a.onnx b.onnx". Needs a built build/ (MVTRACK_BUILD_DIR) and an idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_OF_VIDEO=${1:-2}
RUNS=${2:-3}
B=${MVTRACK_BUILD_DIR:-build}
MVTRACK="$B/src/mvtrack/cli/mvtrack"
DATA=${MVTRACK_ULTRALYTICS_DATA:-../shared/data/ultralytics}
read -r -a MODELS <<<"${MVTRACK_BENCH_MODELS:-$DATA/ultralytics83_yolov8n_640.onnx $DATA/ultralytics83_yolo11n_640.onnx}"
WORK="$B/bench_detect_trial"
TRIAL="$WORK/trial_${SECONDS_OF_VIDEO}s"
mkdir -p "$WORK"
if [[ ! -f "$TRIAL/.rendered" ]]; then
  cat >"$WORK/rig.yaml" <<'EOF'
preset: tsd
simulation: {video: {scale: 1.0}}
EOF
  "$MVTRACK" simulate "$TRIAL" --config "$WORK/rig.yaml" --duration "$SECONDS_OF_VIDEO" --seed 1 --render-videos >/dev/null
  touch "$TRIAL/.rendered"
fi
cores=$(nproc)
# Frames in all, as detect counts them ("<camera>: N frames (...)").
"$MVTRACK" detect "$TRIAL" --model "${MODELS[0]}" --force >"$WORK/out.txt" 2>/dev/null
frames=$(awk '$3 == "frames" { n += $2 } END { print n }' "$WORK/out.txt")
echo "trial: $TRIAL, $(ls "$TRIAL"/*.mp4 | wc -l) cameras, $frames frames in all, $cores cores, median of $RUNS"
printf '| model | schedule | letterbox | wall s | frames/s | ms per frame | peak RSS MB |\n|---|---|---|---|---|---|---|\n'
for model in "${MODELS[@]}"; do
  for schedule in cameras dnn; do
    for letterbox in rect square; do
      args=(--camera-workers "$cores" --threads 1)
      [[ $schedule == dnn ]] && args=(--camera-workers 1 --threads "$cores")
      times=()
      peak=0
      for ((r = 0; r < RUNS; r++)); do
        /usr/bin/time -f "%e %M" -o "$WORK/time.txt" "$MVTRACK" detect "$TRIAL" --model "$model" --force \
          --letterbox "$letterbox" "${args[@]}" >/dev/null 2>"$WORK/log.txt" || { cat "$WORK/log.txt"; exit 1; }
        read -r s kb <"$WORK/time.txt"
        times+=("$s")
        ((kb > peak)) && peak=$kb
      done
      median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n "$(((RUNS + 1) / 2))p")
      awk -v m="$(basename "$model" .onnx)" -v sch="$schedule" -v lb="$letterbox" -v s="$median" -v f="$frames" \
        -v kb="$peak" 'BEGIN { printf "| %s | %s | %s | %.1f | %.1f | %.1f | %.0f |\n", m, sch, lb, s, f / s, 1000 * s / f, kb / 1024 }'
    done
  done
done
