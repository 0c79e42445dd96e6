#!/usr/bin/env bash
# navint's one entry point for people: installs what is missing (Debian 12 packages), builds, and
#   ./navint.sh demo      runs the demo (extra arguments go to `navint demo`)
#   ./navint.sh test      runs every test (format check, unit, integration, system; each fuzz target 60 s)
#   ./navint.sh build     only builds
#   ./navint.sh sanitize  builds with AddressSanitizer + UBSan in build-asan/ and runs the tests there
#   ./navint.sh fuzz [S]  builds the libFuzzer targets with clang in build-fuzz/ and runs each S s (60)
#   ./navint.sh format    reformats every C++ file with clang-format (the test command checks it)
# Idempotent and fast when nothing changed: packages are checked with dpkg, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake ninja-build g++ pkg-config git clang-format
  libfastrtps-dev libtinyxml2-dev fastddsgen default-jre-headless fastdds-tools
  libbullet-dev libspdlog-dev nlohmann-json3-dev libcli11-dev libgtest-dev libcpp-httplib-dev libeigen3-dev
)

say() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  local dir=$1; shift
  if [ ! -f "$dir/build.ninja" ]; then
    say "configuring $dir"
    cmake -S . -B "$dir" -G Ninja -DNAVINT_WERROR=ON "$@"
  fi
  say "building $dir"
  cmake --build "$dir" --parallel "$(nproc)"
}

cxx_files() {
  local files
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    # Tracked files and new ones not yet added (but not ignored ones).
    files=$(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.h' '*.cu' '*.cuh' '*.inc')
  else
    files=$(find common kernels services tools tests -name '*.cpp' -o -name '*.hpp' -o -name '*.cu' -o -name '*.cuh' -o -name '*.inc')
  fi
  echo "$files"
}

check_format() {
  say "checking formatting (clang-format)"
  # shellcheck disable=SC2046
  clang-format --dry-run --Werror $(cxx_files)
}

# The tests' tools: python3 and curl in their scripts, iproute2 (ip netns) for the multi-host test, openssl
# for DDS-Security's certificates. Optional (their tests skip, saying so, without them): chromium for
# the live map's test; docker.io, docker-compose and debootstrap for the compose demo's.
TEST_PACKAGES=(python3 curl iproute2 openssl)
DOCKER_PACKAGES=(docker.io docker-compose debootstrap)
# The fuzz targets (tests/fuzz): clang with libFuzzer and the sanitizers' runtimes.
FUZZ_PACKAGES=(clang libclang-rt-14-dev)

# tests/js: node, npm and the npm packages that check MCAP files (pinned in package-lock.json). A
# machine that has node and npm already (from Debian's nodejs and npm, or elsewhere) keeps them.
# Without them or the registry the MCAP check inside the record/replay test is skipped, saying so.
install_js_test_deps() {
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    install_missing nodejs npm || { say "could not install nodejs and npm: the MCAP reader check will be skipped"; return 0; }
  fi
  [ -d tests/js/node_modules/@mcap/core ] && [ tests/js/node_modules -nt tests/js/package-lock.json ] && return 0
  say "installing the MCAP checkers (npm ci in tests/js)"
  (cd tests/js && npm ci --no-audit --no-fund --loglevel=error) || say "npm ci failed: the MCAP reader check will be skipped"
}

# Builds tests/fuzz with clang (address, undefined, libFuzzer) and runs every target for $1 seconds
# from its committed seeds, two at a time; a crash fails the run and leaves its input in build-fuzz.
run_fuzzers() {
  local seconds=$1
  if [ ! -f build-fuzz/build.ninja ]; then
    say "configuring build-fuzz (clang, libFuzzer)"
    CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DNAVINT_FUZZ=ON -DNAVINT_BUILD_TESTS=OFF \
      -DNAVINT_CUDA=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
  fi
  cmake -S . -B build-fuzz -DNAVINT_FUZZ_SECONDS="$seconds" >/dev/null
  say "building the fuzz targets"
  cmake --build build-fuzz --target navint_fuzzers --parallel "$(nproc)"
  say "fuzzing each target for $seconds s"
  ctest --test-dir build-fuzz -L fuzz --output-on-failure --parallel 2
}

# The soak (system.soak: ten minutes of real time at ~7% of one core) runs beside the other tests
# rather than in one of ctest's --parallel slots, where it would leave a core idle for ten minutes.
# start_soak DIR starts it in the background; finish_soak waits for it and prints its output.
soak_pid=""
soak_log=""
start_soak() {
  local dir=$1
  ctest --test-dir "$dir" -N -L soak 2>/dev/null | grep -q "Total Tests: [1-9]" || return 0
  soak_log="$dir/soak.log"
  say "starting the soak in $dir beside the other tests (its output comes after theirs)"
  setsid -w ctest --test-dir "$dir" --output-on-failure -L soak > "$soak_log" 2>&1 &
  soak_pid=$!
  trap 'if [ -n "$soak_pid" ]; then kill -TERM -- "-$soak_pid" 2>/dev/null; fi' EXIT
}
finish_soak() {
  [ -n "$soak_pid" ] || return 0
  say "waiting for the soak"
  local rc=0
  wait "$soak_pid" || rc=$?
  soak_pid=""
  cat "$soak_log"
  return "$rc"
}

run_tests() {
  local dir=$1
  say "running tests in $dir ($(nproc) cores; /dev/shm $(df -h /dev/shm 2>/dev/null | awk 'NR == 2 {print $2 ", " $4 " free"}'): each DDS participant maps 16 MB there)"
  ctest --test-dir "$dir" --output-on-failure --parallel "$(nproc)" --timeout 300 -LE soak
}

command=${1:-help}
[ $# -gt 0 ] && shift
case "$command" in
  demo)
    install_missing
    build build
    exec build/bin/navint demo "$@"
    ;;
  test)
    install_missing "${TEST_PACKAGES[@]}"
    command -v chromium >/dev/null || install_missing chromium || say "no chromium: the live map's test will be skipped"
    install_missing "${DOCKER_PACKAGES[@]}" || say "no docker engine packages: the compose demo's test will be skipped"
    install_js_test_deps
    check_format
    build build
    start_soak build
    run_tests build
    if install_missing "${FUZZ_PACKAGES[@]}"; then
      run_fuzzers 60
    else
      say "no clang/libFuzzer: the fuzz targets are skipped"
    fi
    finish_soak
    ;;
  fuzz)
    install_missing "${FUZZ_PACKAGES[@]}"
    run_fuzzers "${1:-60}"
    ;;
  build)
    install_missing
    build build
    ;;
  sanitize)
    install_missing
    build build-asan -DNAVINT_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=Debug
    # new_delete_type_mismatch: Fast DDS 2.9's own RTPSReader destructor trips it (inside libfastrtps).
    export ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1
    start_soak build-asan
    run_tests build-asan
    finish_soak
    ;;
  format)
    # shellcheck disable=SC2046
    clang-format -i $(cxx_files)
    ;;
  help|-h|--help)
    sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
    ;;
  *)
    echo "navint.sh: unknown command '$command' (expected demo, test, build, sanitize, fuzz, format or help)" >&2
    exit 2
    ;;
esac
