#!/usr/bin/env bash
# CLI smoke test of `mvtrack detect` (issue #6) on videos rendered by `mvtrack simulate
# --render-videos` (6 cameras, 10 s at 30 fps):
#   1. an uninterrupted run writes one detections file per camera that PyYAML loads, with
#      one entry per video frame;
#   2. a run on a copy of the same videos is killed with SIGKILL in the middle (at least one
#      camera finished, another one part-way through its checkpoint), then run again: it
#      resumes, and every file equals the uninterrupted run's byte for byte.
# Usage: detect_smoke_test.sh MVTRACK MODEL WORK_DIR
set -euo pipefail
MVTRACK=$1 MODEL=$2 W=$3
PY=/usr/bin/python3
FRAMES=300
CAMERAS=6

fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$W"
mkdir -p "$W"
"$MVTRACK" --quiet simulate "$W/ref" --duration 10 --objects 6 --seed 4 --session 960 --trial 1 --render-videos >/dev/null
rm -f "$W"/ref/*.yolodetections.yaml  # the simulator's own detections: detect must write them
mkdir -p "$W/killed"
cp "$W"/ref/*.video.*.data.mp4 "$W/killed/"
# Checkpoint after every frame so a kill at any moment leaves a partial file to resume.
"$MVTRACK" config show | sed 's/^  checkpoint_interval_s: [0-9.e+-]*/  checkpoint_interval_s: 0.0/' >"$W/rig.yaml"
grep -q 'checkpoint_interval_s: 0' "$W/rig.yaml" || fail "could not set detection.checkpoint_interval_s"
DETECT=(detect --model "$MODEL" --config "$W/rig.yaml" --threads 1)

# 1. Uninterrupted run.
"$MVTRACK" --quiet "${DETECT[@]}" "$W/ref" >"$W/ref.log" 2>&1 || { cat "$W/ref.log"; fail "detect exited non-zero"; }
outputs=("$W"/ref/*.yolodetections.yaml)
((${#outputs[@]} == CAMERAS)) || fail "expected $CAMERAS detections files, got ${#outputs[@]}"
"$PY" - "$FRAMES" "${outputs[@]}" <<'EOF' || fail "detections files do not load with the expected frames"
import sys, yaml
frames = int(sys.argv[1])
for path in sys.argv[2:]:
    with open(path) as f:
        d = yaml.safe_load(f)
    keys = sorted(int(k) for k in d)
    assert keys == list(range(frames)), (path, len(keys), keys[:3], keys[-3:])
    boxes = sum(len(v or []) for v in d.values())
    assert boxes > 0, (path, "no detections")
    for dets in d.values():
        for cls, box, conf in dets or []:
            assert isinstance(cls, str) and len(box) == 4 and 0.0 <= conf <= 1.0, (path, cls, box, conf)
EOF

# 2. Kill -9 in the middle, rerun, compare.
"$MVTRACK" --quiet "${DETECT[@]}" "$W/killed" >"$W/killed1.log" 2>&1 &
pid=$!
killed=0
for _ in $(seq 1 3000); do
  done_files=$(find "$W/killed" -name '*.yolodetections.yaml' | wc -l)
  partial_lines=0
  for p in "$W"/killed/*.yolodetections.yaml.partial; do
    # The checkpoint of a camera still running (a finished camera's goes right after its output appears).
    # It can vanish between the test and the read (the camera finishing): count it as empty.
    if [[ -e $p && ! -e ${p%.partial} ]]; then partial_lines=$(wc -l <"$p" 2>/dev/null || echo 0); fi
  done
  if ((done_files >= 1 && partial_lines >= 20)); then
    kill -9 "$pid"
    killed=1
    break
  fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.01
done
wait "$pid" && rc=0 || rc=$?
((killed == 1 && rc == 137)) || fail "detect was not killed mid-run (killed=$killed, exit $rc); too fast to interrupt?"
n_done=$(find "$W/killed" -name '*.yolodetections.yaml' | wc -l)
((n_done < CAMERAS)) || fail "all cameras were complete at the kill"
ls "$W"/killed/*.partial >/dev/null 2>&1 || fail "no checkpoint left by the killed run"
echo "killed with $n_done of $CAMERAS cameras complete"

"$MVTRACK" --quiet "${DETECT[@]}" "$W/killed" >"$W/killed2.log" 2>&1 || { cat "$W/killed2.log"; fail "rerun exited non-zero"; }
grep -q "exists, skipped" "$W/killed2.log" || fail "rerun did not skip the complete cameras"
grep -Eq " [1-9][0-9]* resumed\)" "$W/killed2.log" || { cat "$W/killed2.log"; fail "rerun resumed nothing"; }
for ref in "${outputs[@]}"; do
  cmp "$ref" "$W/killed/$(basename "$ref")" || fail "$(basename "$ref") differs from the uninterrupted run"
done
if ls "$W"/killed/*.partial >/dev/null 2>&1; then fail "checkpoints left after the completed rerun"; fi
echo "resumed run equals the uninterrupted run (${#outputs[@]} files)"

# 3. One camera at a time (one worker, OpenCV's threads) writes the same files as a camera per core.
mkdir -p "$W/serial"
cp "$W"/ref/*.video.*.data.mp4 "$W/serial/"
"$MVTRACK" --quiet "${DETECT[@]}" --camera-workers 1 "$W/serial" >"$W/serial.log" 2>&1 ||
  { cat "$W/serial.log"; fail "detect --camera-workers 1 exited non-zero"; }
for ref in "${outputs[@]}"; do
  cmp "$ref" "$W/serial/$(basename "$ref")" || fail "$(basename "$ref") differs between one worker and one per core"
done
echo "one worker and one per core write the same files"

# 4. The same trial with other detection settings is refused (never two models' boxes in one
#    trial) until --force; nothing is changed.
sum_before=$(cat "${outputs[@]}" | md5sum)
if "$MVTRACK" --quiet "${DETECT[@]}" --letterbox square "$W/ref" >"$W/other.log" 2>&1; then
  fail "detect with another letterbox over existing outputs exited 0"
fi
grep -q "detected with another model or detection settings" "$W/other.log" || { cat "$W/other.log"; fail "no reason given"; }
grep -q -- "--force" "$W/other.log" || fail "the refusal does not say what to do"
[[ $(cat "${outputs[@]}" | md5sum) == "$sum_before" ]] || fail "the refused run changed the outputs"
"$MVTRACK" --quiet "${DETECT[@]}" --letterbox square --force "$W/ref" >"$W/forced.log" 2>&1 ||
  { cat "$W/forced.log"; fail "detect --force exited non-zero"; }
grep -q "letterbox=square" "${outputs[0]}" || fail "the forced run's output does not record its letterbox"
echo "other settings refused over existing outputs, --force reruns"
