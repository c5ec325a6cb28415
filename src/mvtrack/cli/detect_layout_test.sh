#!/usr/bin/env bash
# CLI test of `mvtrack detect` with ONNX graphs (issue 15), on a 1 s simulated trial:
#   1. a graph whose output fits two layouts (tests/data/ambiguous_layout.onnx, no names)
#      exits 1 naming the file and what to pass (--names, --layout) and writes nothing;
#   2. the same graph with --layout v8-dfl runs;
#   3. an unmodified ultralytics YOLO26 export (tests/data/ultralytics84_yolo26.onnx) runs.
# Usage: detect_layout_test.sh MVTRACK DATA_DIR WORK_DIR
set -euo pipefail
MVTRACK=$1 DATA=$2 W=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$W"
mkdir -p "$W"
"$MVTRACK" --quiet simulate "$W/t" --duration 1 --objects 2 --seed 4 --session 960 --trial 1 --render-videos >/dev/null
rm -f "$W"/t/*.yolodetections.yaml  # the simulator's own detections
before=$(ls "$W/t" | sort)

set +e
"$MVTRACK" detect "$W/t" --model "$DATA/ambiguous_layout.onnx" --threads 1 >"$W/ambiguous.log" 2>&1
rc=$?
set -e
cat "$W/ambiguous.log"
((rc == 1)) || fail "ambiguous layout: expected exit 1, got $rc"
grep -q "ambiguous_layout.onnx" "$W/ambiguous.log" || fail "message does not name the file"
grep -q -- "--names" "$W/ambiguous.log" || fail "message does not say --names"
grep -q -- "--layout" "$W/ambiguous.log" || fail "message does not say --layout"
[[ "$(ls "$W/t" | sort)" == "$before" ]] || fail "files were written: $(ls "$W/t")"

"$MVTRACK" --quiet detect "$W/t" --model "$DATA/ambiguous_layout.onnx" --layout v8-dfl --camera back \
  --threads 1 >/dev/null || fail "--layout v8-dfl did not run"
[[ -f "$W/t/s960t01.mocap.objecttracking.back.yolodetections.yaml" ]] || fail "no detections for back"

"$MVTRACK" detect "$W/t" --model "$DATA/ultralytics84_yolo26.onnx" --camera front --threads 1 \
  >"$W/yolo26.log" 2>&1 || { cat "$W/yolo26.log"; fail "the YOLO26 export did not run"; }
grep -q "rewritten for OpenCV DNN" "$W/yolo26.log" || fail "no rewrite line in the log"
[[ -f "$W/t/s960t01.mocap.objecttracking.front.yolodetections.yaml" ]] || fail "no detections for front"
echo "OK"
