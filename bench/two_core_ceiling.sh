#!/usr/bin/env bash
# What 2 cores of this machine can give a job that shares nothing: the ceiling of every
# "2 threads (or 2 ranks) >= 1.8x one" figure (docs/performance.md, "What two cores give").
#   bench/two_core_ceiling.sh REPEATS -- COMMAND [ARGS...]
# Runs COMMAND alone, then two copies of it at once (each in its own folder, so files do not
# collide), in turns (alone, pair, alone, pair, ...) so a change of load falls on both alike. Two
# independent processes are the ideal parallel program: no serial part, no communication, no
# shared data. So (2 x the alone time) / (the pair's time, until both have ended) is the most any
# 2-thread or 2-rank version of COMMAND's work can gain here; anything under 2 is the machine
# (the two vCPUs slowing each other: shared caches, memory, the host), not the program.
# Prints every run, the medians, that ratio, and the processor-time ratio (pair / 2 x alone: over
# 1 when the same work costs more processor time with both cores busy).
# COMMAND should take a single thread (e.g. photon-shoot --threads 1). "{}" in ARGS is replaced
# by the copy's own folder.
set -euo pipefail
repeats=${1:?usage: two_core_ceiling.sh REPEATS -- COMMAND [ARGS...]}
shift
[ "${1:-}" = "--" ] && shift
[ $# -gt 0 ] || { echo "two_core_ceiling.sh: no COMMAND given" >&2; exit 2; }
case $repeats in ''|*[!0-9]*|0) echo "two_core_ceiling.sh: REPEATS must be a whole number >= 1, got '$repeats'" >&2; exit 2;; esac
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# one copy in folder $1: its wall-clock and processor seconds into $1/.result as "W C"
one() {
  local dir=$1; shift
  rm -rf "$dir"; mkdir -p "$dir"
  local args=() a
  for a in "$@"; do args+=("${a//\{\}/$dir}"); done
  local TIMEFORMAT='%R %U %S'
  { time "${args[@]}" > "$dir/.log" 2>&1 ; } 2> "$dir/.time" ||
    { echo "two_core_ceiling.sh: the command failed:" >&2; tail -5 "$dir/.log" >&2; exit 1; }
  awk '{ printf "%.4f %.4f\n", $1, $2 + $3 }' "$dir/.time" > "$dir/.result"
}

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
alone_w=(); alone_c=(); pair_w=(); pair_c=()
for ((i = 0; i < repeats; ++i)); do
  one "$tmp/a" "$@"; read -r w c < "$tmp/a/.result"
  alone_w+=("$w"); alone_c+=("$c")
  one "$tmp/p1" "$@" & p1=$!
  one "$tmp/p2" "$@" & p2=$!
  failed=0
  wait "$p1" || failed=1
  wait "$p2" || failed=1 # both waited for, so a failed copy leaves no other running
  [ "$failed" = 0 ] || exit 1
  # The pair's wall-clock: the slower copy's own (timed as the alone run is, without the set-up)
  pw=$(cat "$tmp/p1/.result" "$tmp/p2/.result" | awk '$1 > w { w = $1 } END { printf "%.4f", w }')
  pc=$(cat "$tmp/p1/.result" "$tmp/p2/.result" | awk '{ c += $2 } END { printf "%.4f", c }')
  pair_w+=("$pw"); pair_c+=("$pc")
  printf 'run %2d: alone %7.3f s wall %7.3f s cpu | two at once %7.3f s wall %7.3f s cpu (both)\n' "$i" "$w" "$c" "$pw" "$pc"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
aw=$(median "${alone_w[@]}"); ac=$(median "${alone_c[@]}")
pw=$(median "${pair_w[@]}"); pc=$(median "${pair_c[@]}")
echo "median of $repeats: alone $aw s wall, $ac s cpu; two at once $pw s wall, $pc s cpu"
awk -v aw="$aw" -v ac="$ac" -v pw="$pw" -v pc="$pc" 'BEGIN {
  printf "ceiling (2 x alone wall / pair wall): %.2fx; processor time, pair / (2 x alone): %.2f\n", 2 * aw / pw, pc / (2 * ac) }'
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
