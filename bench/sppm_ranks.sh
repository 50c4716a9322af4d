#!/usr/bin/env bash
# SPPM on 2 MPI ranks x 1 thread against 1 rank x 1 thread (docs/performance.md, "SPPM on several
# processes"): the issue's "2 ranks >= 1.8x one" for SPPM, and the bytes a rank sends.
#   [FILM=WxH] bench/sppm_ranks.sh BUILD_DIR [REPEATS=5] [ITERATIONS=16] [-- MORE ARGS]
# Runs `mpirun -n 1` and `mpirun -n 2` of BUILD_DIR/examples/photon-render-mpi --method sppm on
# mirror-caustic (FILM, 160x120 by default; ITERATIONS iterations of 10^5 photons, r0 0.1,
# --threads 1; MORE ARGS are photon-render's, other than the film's size; the
# first iteration takes ~1.4x a later one on 2 ranks, 1.2x on one: buffers and the shared window
# grown, pages faulted in, so a longer run shows the iterations' own speed-up) REPEATS times in
# turns (1, 2, 2 with a grid a rank, 2 with the rounds as MPI messages, two 1-rank runs at once, 1,
# 2, ...) so a change of load on a shared machine falls on all alike. The 2-rank runs' rounds go
# through shared memory (photon/mpi/shared_rounds.hpp) and the ranks build the grid together
# (photon/mpi/shared_team.hpp); PHOTON_MPI_GRID=apart gives each rank its own grid, and
# PHOTON_MPI_ROUNDS=messages makes the rounds MPI_Allgatherv and the grids each rank's, the
# baseline. The two at once are the ceiling: runs that share nothing, the most 2 cores give this
# work here (docs/performance.md, "What two cores give"). Prints each
# run's wall-clock and processor (user + sys, all ranks) seconds and its render stage (rank 0's
# "render sppm ... in X s": after MPI start-up and the scene), then the medians, the speed-ups,
# the same for the iterations after the first (photon-render's "pace" line: the first iteration grows
# the buffers and has the largest radii, so the others are a long run's pace),
# whether every image has the bytes of the 1-rank one, rank 0's bytes sent an iteration, and each
# rank's processor seconds per stage and wall seconds in the exchange rounds (of the last 2-rank run:
# a round's wait is the other rank's lead, so the two ranks' waits show their imbalance).
set -euo pipefail
build=${1:?usage: sppm_ranks.sh BUILD_DIR [REPEATS] [ITERATIONS] [-- ARGS]}
shift
repeats=5 iterations=16
[ $# -gt 0 ] && [ "$1" != "--" ] && { repeats=$1; shift; }
[ $# -gt 0 ] && [ "$1" != "--" ] && { iterations=$1; shift; }
[ "${1:-}" = "--" ] && shift
case $repeats in ''|*[!0-9]*|0) echo "sppm_ranks.sh: REPEATS must be a whole number >= 1, got '$repeats'" >&2; exit 2;; esac
case $iterations in ''|*[!0-9]*|0) echo "sppm_ranks.sh: ITERATIONS must be a whole number >= 1, got '$iterations'" >&2; exit 2;; esac
bin=$build/examples/photon-render-mpi
film=${FILM:-160x120}
width=${film%x*} height=${film#*x}
case $film in *x*) ;; *) width="";; esac
for v in "$width" "$height"; do
  case $v in ''|*[!0-9]*|0) echo "sppm_ranks.sh: FILM must be WxH (whole numbers >= 1), got '$film'" >&2; exit 2;; esac
done
scene=$(dirname "$0")/../scenes/mirror-caustic.txt
mpirun=(mpirun --oversubscribe)
[ "$(id -u)" = 0 ] && mpirun+=(--allow-run-as-root)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
TIMEFORMAT='%R %U %S'
declare -A wall cpu stage later
pair_wall=""; pair_stage=""
same=yes
for ((i = 0; i < repeats; ++i)); do
  for k in 1 2 2a 2m; do # 2a: 2 ranks, each its own grid; 2m: 2 ranks, the rounds as MPI messages
    n=${k%[am]}; rounds=shared grid=together
    [ "$k" = 2m ] && rounds=messages
    [ "$k" = 2a ] && grid=apart
    { time PHOTON_MPI_ROUNDS=$rounds PHOTON_MPI_GRID=$grid "${mpirun[@]}" -n "$n" "$bin" "$scene" --method sppm --width "$width" --height "$height" --iterations "$iterations" \
        --photons-per-iteration 100000 --radius 0.1 --threads 1 --no-progress --out "$tmp/n$k.pfm" "$@" > "$tmp/log" ; } 2> "$tmp/time"
    read -r r u s < <(tail -n 1 "$tmp/time") # time's line comes last, after any warning of mpirun's
    g=$(sed -n 's/^render   sppm .* in \([0-9.]*\) s .*/\1/p' "$tmp/log")
    c=$(awk "BEGIN {print $u + $s}")
    l=$(sed -n 's/^pace .* the other [0-9]* in \([0-9.]*\) s an iteration$/\1/p' "$tmp/log")
    wall[$k]+="$r "; cpu[$k]+="$c "; stage[$k]+="$g "; later[$k]+="${l:-0} "
    [ "$n" = 2 ] && { grep -E '^(exchange|stages)' "$tmp/log" > "$tmp/exchange.$k" || true; cmp -s "$tmp/n1.pfm" "$tmp/n$k.pfm" || same=no; }
    printf 'run %2d, %d rank%s: %6.3f s wall, %6.3f s cpu, render stage %6.3f s\n' "$i" "$n" \
      "$([ "$n" = 1 ] && echo ' ' || echo "s, rounds by $rounds, grid $grid")" "$r" "$c" "$g"
  done
  # The ceiling: two 1-rank runs at once, sharing nothing (what 2 cores give this work here); not
  # bound to a core, since two mpiruns would each bind their rank to core 0.
  { time { pids=()
    for k in a b; do
      "${mpirun[@]}" --bind-to none -n 1 "$bin" "$scene" --method sppm --width "$width" --height "$height" --iterations "$iterations" \
        --photons-per-iteration 100000 --radius 0.1 --threads 1 --no-progress --out "$tmp/p$k.pfm" "$@" > "$tmp/log$k" 2>&1 &
      pids+=($!)
    done; failed=0; wait "${pids[0]}" || failed=1; wait "${pids[1]}" || failed=1; } ; } 2> "$tmp/time"
  [ "$failed" = 0 ] || { echo "sppm_ranks.sh: a 1-rank run of the pair failed:" >&2; tail -5 "$tmp/loga" "$tmp/logb" >&2; exit 1; }
  read -r r u s < <(tail -n 1 "$tmp/time")
  g=$(sed -n 's/^render   sppm .* in \([0-9.]*\) s .*/\1/p' "$tmp/loga" "$tmp/logb" | sort -g | tail -1)
  pair_wall+="$r "; pair_stage+="$g "
  printf 'run %2d, two 1-rank runs at once: %6.3f s wall, render stage %6.3f s (the slower)\n' "$i" "$r" "$g"
done
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
w1=$(echo "${wall[1]}" | median); w2=$(echo "${wall[2]}" | median); wm=$(echo "${wall[2m]}" | median)
c1=$(echo "${cpu[1]}" | median); c2=$(echo "${cpu[2]}" | median); cm=$(echo "${cpu[2m]}" | median)
g1=$(echo "${stage[1]}" | median); g2=$(echo "${stage[2]}" | median); gm=$(echo "${stage[2m]}" | median)
ga=$(echo "${stage[2a]}" | median)
echo "$iterations iterations a run, film $width x $height"
echo "median of $repeats, 1 rank:  $w1 s wall, $c1 s cpu, render stage $g1 s"
echo "median of $repeats, 2 ranks: $w2 s wall, $c2 s cpu, render stage $g2 s (rounds through shared memory, the grid built together)"
echo "median of $repeats, 2 ranks: render stage $ga s (rounds through shared memory, a grid a rank: PHOTON_MPI_GRID=apart)"
echo "median of $repeats, 2 ranks: $wm s wall, $cm s cpu, render stage $gm s (rounds as MPI messages)"
awk "BEGIN {printf \"speed-up (median, 1 rank / 2 ranks): render stage %.2fx, whole run %.2fx (target >= 1.8); cpu ratio (2 / 1) %.2f\n\", $g1 / $g2, $w1 / $w2, $c2 / $c1}"
if [ "$iterations" -gt 1 ]; then
  l1=$(echo "${later[1]}" | median); l2=$(echo "${later[2]}" | median); lm=$(echo "${later[2m]}" | median)
  la=$(echo "${later[2a]}" | median)
  awk "BEGIN {printf \"the iterations after the first (medians, s an iteration): 1 rank %.4f, 2 ranks %.4f (shared memory), %.4f (a grid a rank), %.4f (messages); speed-up %.2fx, %.2fx, %.2fx\n\", $l1, $l2, $la, $lm, $l1 / $l2, $l1 / $la, $l1 / $lm}"
fi
awk "BEGIN {printf \"speed-up with the rounds as MPI messages: render stage %.2fx, whole run %.2fx; shared memory's render stage %.3f x the messages'\n\", $g1 / $gm, $w1 / $wm, $g2 / $gm}"
awk "BEGIN {printf \"speed-up with a grid a rank: render stage %.2fx; the grid built together: render stage %.3f x a grid a rank's\n\", $g1 / $ga, $g2 / $ga}"
pw=$(echo "$pair_wall" | median); pg=$(echo "$pair_stage" | median)
awk "BEGIN {printf \"ceiling (2 x 1 rank / two 1-rank runs at once, medians): render stage %.2fx, whole run %.2fx; the render stage's speed-up is %.0f%% of it\n\", 2 * $g1 / $pg, 2 * $w1 / $pw, 100 * ($g1 / $g2) / (2 * $g1 / $pg)}"
echo "2-rank images (every variant) byte-identical to the 1-rank image: $same"
echo "the last 2-rank run, rounds through shared memory, the grid built together:"; cat "$tmp/exchange.2"
echo "the last 2-rank run, rounds through shared memory, a grid a rank:"; cat "$tmp/exchange.2a"
echo "the last 2-rank run, rounds as MPI messages:"; cat "$tmp/exchange.2m"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
[ "$same" = yes ]
