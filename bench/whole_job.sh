#!/usr/bin/env bash
# The whole photon-shoot job on 1 thread against 2 (docs/performance.md, "Output in parallel"):
#   bench/whole_job.sh PHOTON_SHOOT [REPEATS=9] [SCENE=scenes/airball.txt] [-- MORE photon-shoot ARGS]
# Runs `photon-shoot SCENE --streams keyed` (250k + 250k photons, the three photon files and the
# three pictures) REPEATS times on 1 thread and on 2, in turns (1, 2, 1, 2, ...) so a change in the
# load of a shared machine falls on both alike, each into a fresh folder under $TMPDIR. Prints
# every run's wall-clock, processor (user + sys) time and output-phase time, then the medians and
# the speed-up of the medians (and of the fastest runs), with the load average before and after.
set -euo pipefail
bin=${1:?usage: whole_job.sh PHOTON_SHOOT [REPEATS] [SCENE] [-- ARGS]}
repeats=${2:-9}
scene=${3:-$(dirname "$0")/../scenes/airball.txt}
shift $(( $# < 3 ? $# : 3 ))
[ "${1:-}" = "--" ] && shift
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
TIMEFORMAT='%R %U %S'
declare -A wall cpu out
for ((i = 0; i < repeats; ++i)); do
  for t in 1 2; do
    rm -rf "$tmp/out"
    { time "$bin" "$scene" --streams keyed --threads "$t" --no-progress --out "$tmp/out" "$@" > "$tmp/log" ; } 2> "$tmp/time"
    read -r r u s < "$tmp/time"
    w=$(sed -n 's/^wrote .* in \([0-9.]*\) s.*/\1/p' "$tmp/log")
    c=$(awk "BEGIN {print $u + $s}")
    wall[$t]+="$r "; cpu[$t]+="$c "; out[$t]+="$w "
    printf 'run %2d, %d thread%s: %6.3f s wall, %6.3f s cpu, output %5.2f s\n' "$i" "$t" \
      "$([ "$t" = 1 ] && echo ' ' || echo s)" "$r" "$c" "$w"
  done
done
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
fastest() { tr ' ' '\n' | sed '/^$/d' | sort -g | head -1; }
w1=$(echo "${wall[1]}" | median); w2=$(echo "${wall[2]}" | median)
c1=$(echo "${cpu[1]}" | median); c2=$(echo "${cpu[2]}" | median)
o1=$(echo "${out[1]}" | median); o2=$(echo "${out[2]}" | median)
echo "median of $repeats, 1 thread:  $w1 s wall, $c1 s cpu, output $o1 s"
echo "median of $repeats, 2 threads: $w2 s wall, $c2 s cpu, output $o2 s"
f1=$(echo "${wall[1]}" | fastest); f2=$(echo "${wall[2]}" | fastest)
awk "BEGIN {printf \"speed-up (median wall, 1 thread / 2 threads): %.2fx (target >= 1.8); output phase %.2fx; fastest runs %.3f s / %.3f s = %.2fx\n\", $w1 / $w2, $o1 / $o2, $f1, $f2, $f1 / $f2}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
