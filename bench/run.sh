#!/bin/sh
# run.sh BUILD_DIR - runs every benchmark executable and prints their lines; record figures
# worth keeping in bench/RESULTS.md with the machine (see its header).
# BENCH_CPU=N pins the benchmarks to CPU N (taskset): on a shared virtual machine one core can be
# much slower than the other (bench/RESULTS.md), and an unpinned run lands on either. The
# fleet benchmark's two-thread row pins its threads to BENCH_CPU and the next CPU
# (BENCH_FLEET_CPUS), so that row can scale.
set -eu
build=${1:-build}
pin=""
if [ -n "${BENCH_CPU:-}" ]; then
  # the fleet benchmark's two-thread row gets a second CPU (the next one) for its second thread
  ncpu=$(nproc 2>/dev/null || echo 1)
  BENCH_FLEET_CPUS="$BENCH_CPU,$(( (BENCH_CPU + 1) % ncpu ))"
  export BENCH_FLEET_CPUS
  if command -v taskset >/dev/null 2>&1; then pin="taskset -c $BENCH_CPU"
  else echo "run.sh: BENCH_CPU set but taskset not found; running unpinned" >&2; fi
fi
echo "# ptsim benchmarks, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $(uname -m), $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | sed 's/^ //')${pin:+, pinned to CPU $BENCH_CPU}"
for b in "$build"/bench/bench_*; do
  [ -x "$b" ] || continue
  echo "## $(basename "$b")"
  $pin "$b"
done
# the Python package's overhead (bench/bench_python.py), with the interpreter it was built for
py=$(sed -n 's/^PTSIM_PYTHON_EXECUTABLE:INTERNAL=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
if [ -n "$py" ] && ls "$build"/python/ptsim/_ptsim*.so >/dev/null 2>&1; then
  echo "## bench_python"
  $pin "$py" "$(dirname "$0")/bench_python.py" "$build"
fi
