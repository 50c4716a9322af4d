#!/usr/bin/env bash
# The sharded photon pass's scaling on this machine, in one command (docs/performance.md, "Past
# one machine"): 2 ranks x 1 thread against 1 rank x 1 thread, interleaved in one mpirun, median of
# the repeats, wall and processor time, chunks handed out or split, records to rank 0 or to all;
# bytes sent per photon; MPI latency and bandwidth (bench/mpi_bench.cpp).
#   bench/mpi_scaling.sh [BUILD_DIR] [mpi-bench arguments...]     (default build, --repeats 7)
set -euo pipefail
build=${1:-build}; shift || true
bench="$build/bench/mpi-bench"
[ -x "$bench" ] || { echo "mpi_scaling.sh: $bench not built (cmake --build $build --target mpi-bench)" >&2; exit 2; }
flags=(--oversubscribe)
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
mpirun "${flags[@]}" -n 2 "$bench" --repeats 7 "$@"
