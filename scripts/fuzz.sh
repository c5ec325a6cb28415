#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang with ASan + UBSan) into build-fuzz/ and runs each
# for SECONDS (default 30), starting from the committed seeds in fuzz/corpus/<harness>/ and
# replaying every earlier finding in fuzz/regressions/<harness>/. New inputs go to
# build-fuzz/corpus/<harness>/, findings to build-fuzz/findings/. Prints a table (executions,
# coverage, result) and writes it to build-fuzz/fuzz_report.md; exits 1 on any finding.
#   bash scripts/fuzz.sh [SECONDS] [HARNESS ...]     e.g. bash scripts/fuzz.sh 600 rig_config
#   MVTRACK_SKIP_APT=1  skip installing clang
#   MVTRACK_FUZZ_SEED=N  libFuzzer's -seed (default 0: a new random seed each run). CI sets 1, so
#                        that its short run is the same run every time and a red CI is reproducible
#                        (bash scripts/fuzz.sh 10 with MVTRACK_FUZZ_SEED=1); long runs keep exploring.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-30}
shift || true
# clang and its libFuzzer runtime (Debian 12: libclang-rt-14-dev).
if [[ "${MVTRACK_SKIP_APT:-0}" != "1" ]]; then
  missing=()
  for p in clang libclang-rt-14-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
fi
B=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMVTRACK_FUZZ=ON \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" >/dev/null
cmake --build "$B" -j "$(nproc)" --target fuzz_all
harnesses=("$@")
if ((${#harnesses[@]} == 0)); then
  mapfile -t harnesses < <(cd fuzz/corpus && ls -d */ | tr -d /)
fi
mkdir -p "$B/findings"
report="$B/fuzz_report.md"
printf '| harness | seconds | executions | coverage (edges) | corpus | result |\n|---|---|---|---|---|---|\n' >"$report"
status=0
clean=0
found=0
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for h in "${harnesses[@]}"; do
  exe="$B/fuzz/${h}_fuzzer"
  corpus="$B/corpus/$h"
  mkdir -p "$corpus"
  log="$B/findings/$h.log"
  result=clean
  if [[ -d "fuzz/regressions/$h" ]] && compgen -G "fuzz/regressions/$h/*" >/dev/null; then
    if ! "$exe" -runs=0 fuzz/regressions/"$h"/* >"$log.regressions" 2>&1; then
      result="regression failed"; status=1
      echo "== $h: regression failed =="; tail -n 60 "$log.regressions"
    fi
  fi
  if ! "$exe" -seed="${MVTRACK_FUZZ_SEED:-0}" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$B/findings/$h-" "$corpus" "fuzz/corpus/$h" >"$log" 2>&1; then
    result="FINDING (see $log)"; status=1
    # The sanitizer's report, for a CI log that is all one sees of a finding.
    echo "== $h: finding =="; grep -v -E '^#[0-9]+\s' "$log" | tail -n 60
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1 || echo "?")
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+' || echo "?")
  files=$(find "$corpus" -type f | wc -l)
  printf '| %s | %s | %s | %s | %s | %s |\n' "$h" "$SECONDS_EACH" "$execs" "$cov" "$files" "$result" | tee -a "$report"
  if [[ $result == clean ]]; then clean=$((clean + 1)); else found=$((found + 1)); fi
done
echo "fuzz: report in $report"
echo "fuzz: $clean passed, $found failed"
exit $status
