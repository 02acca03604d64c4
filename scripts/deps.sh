#!/bin/sh
# deps.sh - install the Debian packages ptsim needs, only those missing.
# usage: scripts/deps.sh [build|test|fuzz|all]   (default: build)
# Runs apt-get as root or through sudo; otherwise prints the exact command to run and fails.
set -eu
what=${1:-build}

build_pkgs="build-essential cmake pkg-config libyaml-dev libcsv-dev libcjson-dev libsundials-dev \
liblapacke-dev libopenblas-dev libnlopt-dev libplplot-dev plplot-driver-cairo python3 \
libsqlite3-dev libgsl-dev libopenmpi-dev openmpi-bin"
test_pkgs="libcmocka-dev python3 graphviz python3-dev python3-numpy python3-pytest chromium"
fuzz_pkgs="clang libclang-rt-14-dev"
bench_pkgs=""

case "$what" in
  build) pkgs="$build_pkgs" ;;
  test) pkgs="$build_pkgs $test_pkgs" ;;
  fuzz) pkgs="$build_pkgs $test_pkgs $fuzz_pkgs" ;;
  all) pkgs="$build_pkgs $test_pkgs $fuzz_pkgs $bench_pkgs" ;;
  *) echo "deps.sh: unknown set '$what' (build, test, fuzz, all)" >&2; exit 2 ;;
esac

missing=""
for p in $pkgs; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0

echo "deps.sh: installing missing Debian packages:$missing" >&2
if [ "$(id -u)" = 0 ]; then
  SUDO=""
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  SUDO="sudo"
else
  echo "deps.sh: cannot install packages without root. Run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y$missing" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
# refresh the package lists once if they are missing or older than a day
if [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mtime -1 2>/dev/null | head -1)" ]; then
  $SUDO apt-get update -q >&2
fi
# shellcheck disable=SC2086
$SUDO apt-get install -y -q --no-install-recommends $missing >&2
