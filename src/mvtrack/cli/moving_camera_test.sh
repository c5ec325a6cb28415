#!/usr/bin/env bash
# The moving (head-worn, PoV) camera end to end (issue #29), on a simulated 90-second trial of
# the tsd-pov preset: `calibrate-mount` from a nominal mount 5 cm / 10 deg off (the simulator's
# defaults) with a drifting true mount, (a) from the simulated clicks in a few PoV frames alone
# and (b) without clicks; their errors against the simulated truth;
# tracking with table-side + front + pov against table-side + front alone (`evaluate
# --camera-gain`); and bad input (a body the take lacks, a gap longer than allowed, an offset
# outside the search window): one clear message, exit 1, the calibrated mount file unchanged.
# Usage: moving_camera_test.sh MVTRACK WORK_DIR
set -euo pipefail
MVTRACK=$1 W=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
num() { sed -n "s/.*$1 \([-+0-9.]*\).*/\1/p" | head -1; }
rm -rf "$W"; mkdir -p "$W"
T="$W/trial"
"$MVTRACK" --quiet simulate "$T" --config tsd-pov --duration 90 --seed 5 >/dev/null
P="$T/s900t01.mocap.objecttracking"
cp "$P.cameraposes.groundtruth.yaml" "$P.cameraposes.yaml"
# Two stationary cameras and the PoV.
for cam in table-top back counter-top ceiling; do rm "$P.$cam.yolodetections.yaml"; done

# (a) From the simulated clicks in a few PoV frames alone.
"$MVTRACK" --quiet calibrate-mount "$T" --config tsd-pov --clicks-only >"$W/clicks.log" 2>&1 ||
  { cat "$W/clicks.log"; fail "calibrate-mount --clicks-only failed"; }
cat "$W/clicks.log"
grep -q "clicked landmark points in [3-9] frames used" "$W/clicks.log" || fail "--clicks-only used no clicked frames"
truth=$(grep "against the simulated truth" "$W/clicks.log") || fail "no comparison with the simulated truth"
centre=$(echo "$truth" | num "centre RMS"); rotation=$(echo "$truth" | num "rotation RMS"); offset=$(echo "$truth" | num "offset")
awk -v c="$centre" -v r="$rotation" -v o="$offset" 'BEGIN { exit !(c < 1.0 && r < 0.5 && o > -33.3 && o < 33.3) }' ||
  fail "mount from clicks off: centre RMS $centre cm, rotation RMS $rotation deg, offset $offset ms"
# ... also without any PoV detections file (the clicks need none).
mv "$P.pov.yolodetections.yaml" "$W/pov.yolodetections.yaml"
"$MVTRACK" --quiet calibrate-mount "$T" --config tsd-pov --clicks-only >"$W/clicks_nodet.log" 2>&1 ||
  { cat "$W/clicks_nodet.log"; fail "calibrate-mount --clicks-only without PoV detections failed"; }
grep -q "clicked landmark points in [3-9] frames used" "$W/clicks_nodet.log" || { cat "$W/clicks_nodet.log"; fail "no mount from the clicks without PoV detections"; }
mv "$W/pov.yolodetections.yaml" "$P.pov.yolodetections.yaml"
# (b) Without any clicked PoV frame (the poses above are the true ones: the clicks are not needed).
rm "$P.imageannotations.yaml" "$P.pov.mount.yaml"
"$MVTRACK" --quiet calibrate-mount "$T" --config tsd-pov >"$W/mount.log" 2>&1 || { cat "$W/mount.log"; fail "calibrate-mount failed"; }
cat "$W/mount.log"
truth=$(grep "against the simulated truth" "$W/mount.log") || fail "no comparison with the simulated truth"
centre=$(echo "$truth" | num "centre RMS")
rotation=$(echo "$truth" | num "rotation RMS")
offset=$(echo "$truth" | num "offset")
awk -v c="$centre" -v r="$rotation" -v o="$offset" 'BEGIN { exit !(c < 1.0 && r < 0.5 && o > -33.3 && o < 33.3) }' ||
  fail "mount off: centre RMS $centre cm, rotation RMS $rotation deg, offset $offset ms (bars 1 cm, 0.5 deg, one frame)"
[ -f "$P.pov.mount.yaml" ] && [ -f "$P.pov.mount.png" ] || fail "calibrate-mount wrote no mount file or picture"

"$MVTRACK" --quiet track "$T" --config tsd-pov >"$W/track.log" 2>&1 || { cat "$W/track.log"; fail "track failed"; }
grep -q "camera 'pov' moves with body 'head': mount s900t01.mocap.objecttracking.pov.mount.yaml" "$W/track.log" ||
  fail "track did not use the calibrated mount"
head -2 "$P.pov.poses.csv" | grep -q "^frame,t_s,x_m,y_m,z_m,qw,qx,qy,qz$" || fail "no per-frame PoV poses CSV"
"$MVTRACK" --quiet evaluate "$T" --config tsd-pov --camera-gain pov >"$W/gain.log" 2>&1 || { cat "$W/gain.log"; fail "evaluate --camera-gain failed"; }
cat "$W/gain.log"
gain=$(grep "^gain" "$W/gain.log")
mota=$(echo "$gain" | awk '{print $2}')
awk -v m="$mota" 'BEGIN { exit !(m > 0.0) }' || fail "the PoV camera did not raise MOTA ($mota)"
share=$(grep "and by 'pov'" "$W/gain.log" | num "5 cm:")
awk -v s="$share" 'BEGIN { exit !(s >= 80.0) }' || fail "only $share% of the poorly covered object-frames the PoV sees are tracked within 5 cm"
# Of those, the ones the PoV's detector found: a part of them.
seen_frames=$(grep "and by 'pov'" "$W/gain.log" | sed -n 's/.*: \([0-9]*\) object-frames.*/\1/p')
found_frames=$(grep "with a box of 'pov' around them" "$W/gain.log" | sed -n 's/.*: \([0-9]*\) object-frames.*/\1/p')
[ -n "$found_frames" ] && [ "$found_frames" -gt 0 ] && [ "$found_frames" -le "$seen_frames" ] ||
  fail "object-frames the PoV detected ($found_frames) are not a part of those it sees ($seen_frames)"

# Bad input: one message naming what to change, exit 1, nothing already written lost.
cp "$P.pov.mount.yaml" "$W/mount.before"
expect_error() {  # name, config text, pattern
  printf '%s\n' "$2" >"$W/$1.yaml"
  if "$MVTRACK" --quiet calibrate-mount "$T" --config "$W/$1.yaml" >"$W/$1.log" 2>&1; then fail "$1: calibrate-mount succeeded"; fi
  grep -q "$3" "$W/$1.log" || { cat "$W/$1.log"; fail "$1: message lacks '$3'"; }
  cmp -s "$P.pov.mount.yaml" "$W/mount.before" || fail "$1: the mount file changed"
}
base=$(sed -n '/^cameras:/,$p' "$(dirname "$0")/../../../configs/tsd-pov.yaml")
expect_error no_body "preset: tsd
$(echo "$base" | sed 's/body: head/body: helmet/')" "no rigid body 'helmet'"
expect_error long_gap "preset: tsd
$(echo "$base" | sed 's/body: head/body: head\n      max_gap_s: 0.2/')" "max_gap_s"
expect_error offset_window "preset: tsd
$(echo "$base" | sed 's/body: head/body: head\n      time_offset_s: 0.9/')
calibration: {mount: {time_offset_search_s: 0.2}}" "search window"
echo "OK"
