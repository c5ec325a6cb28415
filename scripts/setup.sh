#!/usr/bin/env bash
# Installs every Debian 12 package mvtrack needs and builds it (Release) into build/.
# Idempotent; run as root (or with sudo available) on a fresh Debian 12 machine.
#   MVTRACK_BUILD_DIR   build folder (default: build)
#   MVTRACK_CMAKE_ARGS  extra CMake arguments (e.g. -DMVTRACK_SANITIZE=ON)
#   MVTRACK_SKIP_APT=1  skip the package installation
#   MVTRACK_CXX_FLAGS_RELEASE  optimisation flags of the Release build (e.g. "-O1 -DNDEBUG")
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libceres-dev libopencv-dev
  libonnx-dev libprotobuf-dev  # ONNX protobuf classes: in-memory rewrite of ultralytics exports
  libyaml-cpp-dev libyaml-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcairo2-dev libtomlplusplus-dev
  libcpp-httplib-dev nlohmann-json3-dev
  libtinyxml2-dev  # OpenCV FileStorage XML without OpenCV's parser, which aborts on malformed files
  python3-yaml snakemake
  chromium  # end-to-end tests of the web apps (tests/e2e, driven by playwright-core)
)
# node and npm run the end-to-end tests; Debian's when none is installed already.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then PACKAGES+=(nodejs npm); fi

if [[ "${MVTRACK_SKIP_APT:-0}" != "1" ]]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    SUDO=""
    if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
    echo "setup: installing ${missing[*]}"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
fi

# playwright-core for the end-to-end tests, pinned by tests/e2e/package-lock.json.
if command -v npm >/dev/null && [[ ! -d tests/e2e/node_modules/playwright-core ]]; then
  (cd tests/e2e && npm ci --no-audit --no-fund --loglevel=error) || echo "setup: npm ci failed; e2e tests will be skipped"
fi

BUILD_DIR="${MVTRACK_BUILD_DIR:-build}"
extra=()
if [[ -n "${MVTRACK_CXX_FLAGS_RELEASE:-}" ]]; then extra+=("-DCMAKE_CXX_FLAGS_RELEASE=${MVTRACK_CXX_FLAGS_RELEASE}"); fi
# shellcheck disable=SC2086
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="${MVTRACK_BUILD_TYPE:-Release}" ${MVTRACK_CMAKE_ARGS:-} "${extra[@]}" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)"
echo "setup: built $BUILD_DIR/src/mvtrack/cli/mvtrack"
