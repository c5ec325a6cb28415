#!/usr/bin/env bash
# Detection runtime evidence and benchmark (docs/detection_runtime.md):
#  1. exports YOLOv8n/m (random weights, scripts/yolov8_arch.py) at 640 and 1280: the full
#     ultralytics-layout graph (ONNX opsets 12-17, TorchScript) and the raw-DFL-head graph;
#  2. tries every ONNX file in OpenCV DNN (bench/opencv_dnn_probe.cc) and the TorchScript in
#     libtorch (bench/libtorch_probe.cc, when libtorch-dev is installed);
#  3. runs bench/detection_benchmark (the shipped Detector, OpenCV DNN) on the raw-head graphs.
# Needs python3-torch (and python3-onnx for the Identity rewrite). Models go to $OUT
# (default build/bench_models, several hundred MB at 1280; never committed).
#   BUILD_DIR=build scripts/bench_detection.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
OUT="${OUT:-$BUILD_DIR/bench_models}"
mkdir -p "$OUT"
PY=/usr/bin/python3
for s in n m; do
  for sz in 640 1280; do
    opsets=12,13,14,15,16,17
    [[ $sz == 1280 ]] && opsets=12
    $PY scripts/yolov8_arch.py --scale $s --imgsz $sz --opsets $opsets --torchscript --out "$OUT" 2>/dev/null | grep -v Warning
    $PY scripts/yolov8_arch.py --scale $s --imgsz $sz --opsets 12 --raw-head --out "$OUT" 2>/dev/null | grep -v Warning
  done
done
# Unmodified ultralytics-style exports (YOLOv8n 8.3, YOLO11n / YOLO26n 8.4) for the Detector cases.
$PY scripts/ultralytics_graphs.py --bench --out "$OUT" 2>/dev/null | grep onnx
g++ -O2 -o "$OUT/opencv_dnn_probe" bench/opencv_dnn_probe.cc $(pkg-config --cflags --libs opencv4)
echo "== OpenCV $(pkg-config --modversion opencv4) DNN"
for f in "$OUT"/*.onnx; do
  sz=$(basename "$f" | sed -E 's/yolov8[nm]_([0-9]+)_.*/\1/')
  "$OUT/opencv_dnn_probe" "$f" "$sz" 2>/dev/null | head -3
done
if [[ -f /usr/include/torch/script.h ]]; then
  g++ -O2 -std=c++17 -o "$OUT/libtorch_probe" bench/libtorch_probe.cc \
    -I/usr/include/torch/csrc/api/include -ltorch -ltorch_cpu -lc10
  echo "== libtorch $(dpkg-query -W -f='${Version}' libtorch-dev)"
  for f in "$OUT"/*.torchscript; do
    sz=$(basename "$f" | sed -E 's/yolov8[nm]_([0-9]+).*/\1/')
    "$OUT/libtorch_probe" "$f" "$sz"
  done
fi
echo "== mvtrack Detector (OpenCV DNN, 1920x1080 frame: letterbox + inference + decode + NMS)"
MVTRACK_DETECTION_BENCH_MODELS="$OUT" "$BUILD_DIR/bench/detection_benchmark"
