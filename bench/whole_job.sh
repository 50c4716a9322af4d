#!/usr/bin/env bash
# The whole photon-shoot job on 1 thread against 2 (docs/performance.md, "Output in parallel"):
#   bench/whole_job.sh PHOTON_SHOOT [REPEATS=9] [SCENE=scenes/airball.txt] [-- MORE photon-shoot ARGS]
# Runs `photon-shoot SCENE --streams keyed` (250k + 250k photons, the three photon files and the
# three pictures) REPEATS times on 1 thread and on 2, and as two 1-thread jobs at once (the
# ceiling: two jobs that share nothing, the most 2 cores give this work on this machine), in turns
# (1, 2, pair, 1, 2, pair, ...) so a change in the load of a shared machine falls on all alike, each
# into a fresh folder under $TMPDIR. Prints
# every run's wall-clock, processor (user + sys) time and output-phase time, then the medians and
# the speed-up of the medians (and of the fastest runs), the ceiling and the speed-up's share of
# it, with the load average before and after;
# then the phase table (photon-shoot --timings, medians): each phase's wall-clock and processor
# time on 1 thread and on 2, the main thread's share, and the critical path it bounds
# (max(main thread, the others): what the phase takes on 2 idle cores at best, whatever the load),
# "outside main" being the process's wall-clock minus its phases' (start-up, exit); and the
# speed-up those bound: (sum of 1-thread processor times) / (sum of 2-thread critical paths), and
# the same from the 2-thread runs alone (their processor time over their critical path), which a
# change of load between the runs does not move. On a loaded machine the main thread takes more
# chunks when the other is waiting for a core, so the critical paths read high there.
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
pair=""
for ((i = 0; i < repeats; ++i)); do
  for t in 1 2; do
    rm -rf "$tmp/out"
    { time "$bin" "$scene" --streams keyed --threads "$t" --no-progress --timings --out "$tmp/out" "$@" > "$tmp/log" ; } 2> "$tmp/time"
    read -r r u s < <(tail -n 1 "$tmp/time") # time's line comes last, after anything the run wrote to stderr
    # phase NAME: W s wall C s cpu M s main  ->  "t|NAME|W|C|M"; and what ran outside main()
    sed -n 's/^phase \(.*\): *\([0-9.]*\) s wall *\([0-9.]*\) s cpu *\([0-9.]*\) s main$/\1|\2|\3|\4/p' "$tmp/log" |
      awk -F'|' -v t="$t" -v r="$r" -v c="$u $s" '{ print t "|" NR "|" $0; w += $2; p += $3; m += $4 }
        END { split(c, x, " "); o = r - w; if (o < 0) o = 0; print t "|" NR + 1 "|outside main (start-up, exit)|" o "|" (x[1] + x[2] - p > 0 ? x[1] + x[2] - p : 0) "|" (x[1] + x[2] - p > 0 ? x[1] + x[2] - p : 0) }' >> "$tmp/phases"
    w=$(sed -n 's/^wrote .* in \([0-9.]*\) s.*/\1/p' "$tmp/log")
    c=$(awk "BEGIN {print $u + $s}")
    wall[$t]+="$r "; cpu[$t]+="$c "; out[$t]+="$w "
    printf 'run %2d, %d thread%s: %6.3f s wall, %6.3f s cpu, output %5.2f s\n' "$i" "$t" \
      "$([ "$t" = 1 ] && echo ' ' || echo s)" "$r" "$c" "$w"
  done
  # The ceiling: two 1-thread jobs at once, sharing nothing (what 2 cores give this work here).
  rm -rf "$tmp/p1" "$tmp/p2"
  { time { "$bin" "$scene" --streams keyed --threads 1 --no-progress --out "$tmp/p1" "$@" > /dev/null 2>&1 & pa=$!
           "$bin" "$scene" --streams keyed --threads 1 --no-progress --out "$tmp/p2" "$@" > /dev/null 2>&1 & pb=$!
           failed=0; wait "$pa" || failed=1; wait "$pb" || failed=1; } ; } 2> "$tmp/time"
  [ "$failed" = 0 ] || { echo "whole_job.sh: a 1-thread job of the pair failed" >&2; exit 1; }
  read -r r u s < <(tail -n 1 "$tmp/time")
  pair+="$r "
  printf 'run %2d, two 1-thread jobs at once: %6.3f s wall, %6.3f s cpu\n' "$i" "$r" "$(awk "BEGIN {print $u + $s}")"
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
p=$(echo "$pair" | median)
awk "BEGIN {printf \"ceiling (2 x 1 thread / two 1-thread jobs at once, medians): %.3f s x 2 / %.3f s = %.2fx; the speed-up is %.0f%% of it\n\", $w1, $p, 2 * $w1 / $p, 100 * ($w1 / $w2) / (2 * $w1 / $p)}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "phases (medians of $repeats): wall and processor time in ms; crit = max(main thread, others) on 2 threads"
awk -F'|' '
  { key = $2 SUBSEP $1; name[$2] = $3; n[key]++; w[key, n[key]] = $4; c[key, n[key]] = $5; m[key, n[key]] = $6
    if ($2 > last) last = $2 }
  function med(a, key, k, v, i, j, t) { k = n[key]; for (i = 1; i <= k; i++) v[i] = a[key, i]
    for (i = 1; i <= k; i++) for (j = i + 1; j <= k; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return v[int((k + 1) / 2)] }
  END {
    printf "%-32s %9s %9s | %9s %9s %9s %9s\n", "phase", "1t wall", "1t cpu", "2t wall", "2t cpu", "2t main", "2t crit"
    for (p = 1; p <= last; p++) {
      k1 = p SUBSEP 1; k2 = p SUBSEP 2
      w1 = med(w, k1); c1 = med(c, k1); w2 = med(w, k2); c2 = med(c, k2); m2 = med(m, k2)
      crit = m2 > c2 - m2 ? m2 : c2 - m2
      if (name[p] ~ /^outside/) { crit = w2 < c2 ? w2 : c2; if (crit < 0) crit = 0; c1 = c1 > w1 ? w1 : c1 }
      s1 += c1; s2 += crit; sc2 += c2; sw1 += w1; sw2 += w2
      printf "%-32s %9.1f %9.1f | %9.1f %9.1f %9.1f %9.1f\n", name[p], 1e3 * w1, 1e3 * c1, 1e3 * w2, 1e3 * c2, 1e3 * m2, 1e3 * crit
    }
    printf "%-32s %9.1f %9.1f | %9.1f %9.1f %9s %9.1f\n", "sum", 1e3 * sw1, 1e3 * s1, 1e3 * sw2, 1e3 * sc2, "", 1e3 * s2
    if (s2 > 0) {
      printf "bound from the phases: (sum of 1-thread cpu) / (sum of 2-thread critical paths) = %.2fx\n", s1 / s2
      printf "parallelism of the 2-thread runs alone: (their cpu) / (their critical paths) = %.2fx\n", sc2 / s2
    }
  }' "$tmp/phases"
