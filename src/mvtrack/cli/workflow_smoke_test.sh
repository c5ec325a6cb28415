#!/usr/bin/env bash
# The Snakemake workflow (workflow/Snakefile) against `mvtrack batch` (issue #8): three
# simulated 20-second trials, copied into two dataset folders; one processed by
# `snakemake --cores 2`, the other by `mvtrack batch --jobs 2`. Tracking is deterministic, so
# the camera poses, trajectories (YAML and CSV) and evaluations must be byte-identical. A
# third copy with one broken trial checks that `--keep-going` still ends with a summary.
# Exits 77 (ctest: skipped) when snakemake is not installed.
# Usage: workflow_smoke_test.sh MVTRACK SNAKEFILE WORK_DIR
set -euo pipefail
MVTRACK=$1 SNAKEFILE=$2 W=$3

fail() { echo "FAIL: $*" >&2; exit 1; }
if ! command -v snakemake >/dev/null; then
  echo "snakemake not found: skipped (apt-get install snakemake)"
  exit 77
fi

rm -rf "$W"
mkdir -p "$W"
for spec in "901 1 1" "901 2 2" "902 1 3"; do
  read -r session trial seed <<<"$spec"
  dir="$W/batch/s$session/t$(printf %02d "$trial")"
  "$MVTRACK" --quiet simulate "$dir" --duration 20 --objects 6 --seed "$seed" --session "$session" --trial "$trial" >/dev/null
done
cp -r "$W/batch" "$W/workflow"
cp -r "$W/batch" "$W/broken"

"$MVTRACK" --quiet batch "$W/batch" --jobs 2 >"$W/batch.log" 2>&1 || { cat "$W/batch.log"; fail "mvtrack batch failed"; }
(cd "$W" && snakemake -s "$SNAKEFILE" --cores 2 --config data_root="$W/workflow" mvtrack="$MVTRACK" \
  >"$W/snakemake.log" 2>&1) || { tail -50 "$W/snakemake.log"; fail "snakemake failed"; }

compared=0
for dir in "$W"/batch/s*/t*; do
  rel=${dir#"$W/batch/"}
  prefix=$(basename "$(ls "$dir"/*.imageannotations.yaml)" | cut -c1-7)
  for f in "$prefix.mocap.objecttracking.cameraposes.yaml" "$prefix.mocap.objecttracking.3dtrajetories.yaml" \
           "$prefix.mocap.objecttracking.3dtrajetories.csv" "$prefix.evaluation.json"; do
    [[ -s "$dir/$f" ]] || fail "batch wrote no $rel/$f"
    cmp "$dir/$f" "$W/workflow/$rel/$f" || fail "$rel/$f differs between mvtrack batch and snakemake"
    compared=$((compared + 1))
  done
  for f in "$prefix.mocap.objecttracking.3dtrajetories.png" "$prefix.mocap.objecttracking.3dtrajetories.finalpositions.png"; do
    [[ -s "$W/workflow/$rel/$f" ]] || fail "snakemake wrote no $rel/$f"
  done
done
((compared == 12)) || fail "compared $compared files, expected 12"

summary="$W/workflow/mvtrack_workflow_summary.csv"
[[ -s $summary && -s ${summary%.csv}.png ]] || fail "no workflow summary CSV/PNG"
ok=$(grep -c ',ok,' "$summary" || true)
((ok == 3)) || { cat "$summary"; fail "workflow summary: $ok of 3 trials ok"; }
# The summary's figures come from the same stage records as batch's (all columns but seconds,
# error and dir: prefix,status,seconds,cameras_used,...,accelerations_m_per_s2,persistent_error_px,
# within_95_share,error,dir,tracklets:*).
cut -d, -f1,2,4-15,18- "$W/batch/mvtrack_batch_summary.csv" >"$W/batch_figures.csv"
cut -d, -f1,2,4-15,18- "$summary" >"$W/workflow_figures.csv"
cmp "$W/batch_figures.csv" "$W/workflow_figures.csv" || fail "summary figures differ (batch_figures.csv vs workflow_figures.csv)"

# A second snakemake run finds everything up to date.
(cd "$W" && snakemake -s "$SNAKEFILE" --cores 2 --config data_root="$W/workflow" mvtrack="$MVTRACK" -n \
  >"$W/snakemake_again.log" 2>&1) || fail "snakemake dry run failed"
grep -q "Nothing to be done" "$W/snakemake_again.log" || { cat "$W/snakemake_again.log"; fail "second run is not up to date"; }

# One trial whose annotations cannot be read: with --keep-going the other two finish, the run
# fails, and the summary is still written (onerror) with that trial incomplete.
echo "not: [valid" >"$(ls "$W"/broken/s901/t02/*.imageannotations.yaml)"
if (cd "$W" && snakemake -s "$SNAKEFILE" --cores 2 --keep-going --config data_root="$W/broken" mvtrack="$MVTRACK" \
  >"$W/snakemake_broken.log" 2>&1); then fail "snakemake succeeded on a broken trial"; fi
broken_summary="$W/broken/mvtrack_workflow_summary.csv"
[[ -s $broken_summary ]] || { tail -30 "$W/snakemake_broken.log"; fail "no summary after a failed trial"; }
ok=$(grep -c ',ok,' "$broken_summary" || true)
incomplete=$(grep -c ',incomplete,' "$broken_summary" || true)
((ok == 2 && incomplete == 1)) || { cat "$broken_summary"; fail "summary after a failed trial: $ok ok, $incomplete incomplete"; }
grep ',incomplete,' "$broken_summary" | grep -q 's901t02' || { cat "$broken_summary"; fail "the incomplete trial is not s901t02"; }
# A rig with a head camera (preset tsd-pov): snakemake's calibrate_mount rule and batch's
# calibrate-mount stage give the same mount (its report's timing aside) and the same tracks.
"$MVTRACK" --quiet simulate "$W/pov_batch/s903/t01" --config tsd-pov --duration 20 --objects 6 --seed 4 \
  --session 903 --trial 1 >/dev/null
cp -r "$W/pov_batch" "$W/pov_workflow"
"$MVTRACK" --quiet batch "$W/pov_batch" --jobs 2 --config tsd-pov >"$W/pov_batch.log" 2>&1 ||
  { cat "$W/pov_batch.log"; fail "mvtrack batch --config tsd-pov failed"; }
(cd "$W" && snakemake -s "$SNAKEFILE" --cores 2 --config data_root="$W/pov_workflow" mvtrack="$MVTRACK" \
  rig_config=tsd-pov >"$W/pov_snakemake.log" 2>&1) || { tail -50 "$W/pov_snakemake.log"; fail "snakemake (tsd-pov) failed"; }
P=s903t01.mocap.objecttracking
[[ -s "$W/pov_workflow/s903/t01/$P.pov.mount.yaml" ]] || fail "snakemake wrote no mount for the head camera"
cmp <(sed '/^report:/,$d' "$W/pov_batch/s903/t01/$P.pov.mount.yaml") \
    <(sed '/^report:/,$d' "$W/pov_workflow/s903/t01/$P.pov.mount.yaml") || fail "the mounts differ"
for f in "$P.3dtrajetories.csv" "$P.pov.poses.csv"; do
  cmp "$W/pov_batch/s903/t01/$f" "$W/pov_workflow/s903/t01/$f" || fail "$f differs between mvtrack batch and snakemake (tsd-pov)"
done
echo "snakemake and mvtrack batch agree on $compared files of 3 trials, and on a head camera's mount and tracks;" \
  "a failed trial still gets a summary"
