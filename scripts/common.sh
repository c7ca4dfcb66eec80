# shellcheck shell=bash
# Shared by scripts/test.sh, demo.sh, study.sh and bench.sh (source it, do not run it): installs
# the Debian 12 build dependencies when they are missing, then configures and builds loopdyn.
#
#   loopdyn_install_dependencies
#   loopdyn_build [-DNAME=VALUE ...] [TARGET ...]
#
# loopdyn_build passes its -D arguments to the configure step (e.g. -DLOOPDYN_BUILD_BENCH=ON:
# the benchmarks are off by default) and builds the targets that follow (default: all).
# CMake keeps -D values in build/CMakeCache.txt, so an option turned on by one script stays on
# for the next one that uses the same build directory.
#
# After sourcing, the working directory is the repository root, whatever the caller's cwd.

# The Debian packages loopdyn needs (README.md, "Dependencies", says what each one is for).
LOOPDYN_PACKAGES=(
  g++ gcc cmake make pkg-config
  libeigen3-dev libginac-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  libsdpa-dev libdsdp-dev libnlopt-cxx-dev libmatio-dev zlib1g-dev libmumps-seq-dev libopenblas-pthread-dev
  libxml2-utils libjs-three libjs-chart.js libpng-dev libmujoco-dev
)

LOOPDYN_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LOOPDYN_BUILD_DIR="${LOOPDYN_BUILD_DIR:-build}"
# The CMake build type of loopdyn_build (scripts/sanitize.sh: Debug).
LOOPDYN_BUILD_TYPE="${LOOPDYN_BUILD_TYPE:-Release}"
cd "$LOOPDYN_ROOT" || return 1

# Prints the packages of LOOPDYN_PACKAGES that are not installed, one per line.
loopdyn_missing_packages() {
  local pkg status
  for pkg in "${LOOPDYN_PACKAGES[@]}"; do
    status="$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)"
    if [[ "$status" != "installed" ]]; then
      printf '%s\n' "$pkg"
    fi
  done
}

# Installs the missing packages (as root), or says how to and fails (otherwise).
loopdyn_install_dependencies() {
  if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "error: dpkg-query not found: these scripts install dependencies on Debian 12 only;" >&2
    echo "       install the equivalents of: ${LOOPDYN_PACKAGES[*]}" >&2
    return 1
  fi
  local missing=()
  mapfile -t missing < <(loopdyn_missing_packages)
  if ((${#missing[@]} == 0)); then
    return 0
  fi
  if [[ "$(id -u)" != 0 ]]; then
    echo "error: missing Debian packages: ${missing[*]}" >&2
    echo "       install them as root (or prefix sudo), then run this script again:" >&2
    echo "       apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
    return 1
  fi
  echo "== installing missing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
}

# Configures (LOOPDYN_BUILD_TYPE, default Release) and builds in LOOPDYN_BUILD_DIR (default
# ./build). Arguments: first any CMake cache options (-DNAME=VALUE, given to the configure step),
# then the targets to build (default: everything
# the configuration enables: the library, the tool and the tests; the benchmarks only with
# -DLOOPDYN_BUILD_BENCH=ON).
loopdyn_build() {
  local cache="$LOOPDYN_BUILD_DIR/CMakeCache.txt" home
  local cmake_options=()
  while (($# > 0)) && [[ "$1" == -D* ]]; do
    cmake_options+=("$1")
    shift
  done
  # A cache made for another source tree (e.g. a build directory copied or committed from
  # elsewhere) makes cmake refuse to configure: start that build directory afresh.
  if [[ -f "$cache" ]]; then
    home="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$cache")"
    if [[ -n "$home" && "$home" != "$LOOPDYN_ROOT" ]]; then
      echo "== $cache belongs to $home, not $LOOPDYN_ROOT: removing the stale cache"
      rm -rf "$cache" "$LOOPDYN_BUILD_DIR/CMakeFiles"
    fi
  fi
  local jobs
  jobs="$(nproc)"
  echo "== configure: cmake -S . -B $LOOPDYN_BUILD_DIR -DCMAKE_BUILD_TYPE=$LOOPDYN_BUILD_TYPE ${cmake_options[*]}"
  cmake -S . -B "$LOOPDYN_BUILD_DIR" -DCMAKE_BUILD_TYPE="$LOOPDYN_BUILD_TYPE" "${cmake_options[@]}"
  local target_args=()
  if (($# > 0)); then
    target_args=(--target "$@")
  fi
  echo "== build: cmake --build $LOOPDYN_BUILD_DIR -j$jobs ${target_args[*]}"
  cmake --build "$LOOPDYN_BUILD_DIR" -j"$jobs" "${target_args[@]}"
}
