#!/usr/bin/env bash
# The head-worn camera's experiment of docs/results.md ("The head-worn camera"): a simulated
# 3-minute tsd-pov trial; the mount calibrated from table-side + front and the PoV, then
# tracking with table-side + front alone and with the PoV, each scored against the truth; and
# the mount from the simulated PoV clicks alone.
# Usage: [MVTRACK_CONFIG=rig.yaml] scripts/pov_experiment.sh SEED [SECONDS=180] [PRESET=paper]
#        (writes build/pov/<preset><seed>; the config defaults to the preset tsd-pov)
set -euo pipefail
cd "$(dirname "$0")/.."
M=${MVTRACK:-build/src/mvtrack/cli/mvtrack}
S=${1:-1}; D=${2:-180}; PRESET=${3:-paper}; KEEP="table-side front"; CFG=${MVTRACK_CONFIG:-tsd-pov}
R=build/pov/$PRESET$S; rm -rf "$R"; mkdir -p "$R"
$M simulate "$R/full" --config "$CFG" --duration "$D" --seed "$S" --preset "$PRESET" > "$R/simulate.log" 2>&1
cp "$R"/full/*cameraposes.groundtruth.yaml "$R/full/s900t01.mocap.objecttracking.cameraposes.yaml"
for v in two twopov; do
  cp -r "$R/full" "$R/$v"
  for f in "$R/$v"/*.yolodetections.yaml; do
    cam=$(basename "$f" | sed 's/s900t01.mocap.objecttracking.//; s/.yolodetections.yaml//')
    keep=0; for k in $KEEP; do [ "$cam" = "$k" ] && keep=1; done
    [ "$v" = twopov ] && [ "$cam" = pov ] && keep=1
    [ $keep = 1 ] || rm "$f"
  done
done
# (a) from the simulated clicks in a few PoV frames alone.
$M calibrate-mount "$R/full" --config "$CFG" --clicks-only > "$R/mount_clicks.log" 2>&1 || { cat "$R/mount_clicks.log"; exit 1; }
grep -E "clicked|against" "$R/mount_clicks.log" | sed 's/^/clicks only: /'
# (b) without any clicked PoV frame: the clicks are removed (the poses are the true ones).
rm -f "$R/twopov"/*.imageannotations.yaml "$R/full"/*.pov.mount.yaml
$M calibrate-mount "$R/twopov" --config "$CFG" > "$R/mount.log" 2>&1 || { cat "$R/mount.log"; exit 1; }
grep -E "matched|against" "$R/mount.log"
$M track "$R/twopov" --config "$CFG" > "$R/twopov.track.log" 2>&1
$M evaluate "$R/twopov" --config "$CFG" --camera-gain pov 2>/dev/null
