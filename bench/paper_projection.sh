#!/bin/sh
# paper_projection.sh -- what the paper preset (pipelines/presets/paper.mk:
# phi 0.15 ... 0.35, Gamma 3.5 and 7.2, e_n 0.36, 0.66 and 1, 10
# realisations of 10 + 40 s) costs with the default integrator, projected
# from short runs.  Numbers, not assertions.
#
#   sh bench/paper_projection.sh BIN_DIR DATA_DIR
#
# For phi 0.15 and 0.35 (N 252 and 588) and each Gamma and e_n, one run of
# 1 s after placement gives the cost per grain-step c; the intermediate phi
# take c interpolated linearly; a run costs N c steps(50 s).  Two runs at
# once (one per core, as make -j2 runs the preset) give the throughput of
# both cores against one (fastest of 3 rounds each).  The two do the same
# work (the same seed, the same bits): two seeds differ in cost by up to 30 %
# over 1 s, and the pair's wall time is its slower run's, which made
# earlier benches read 1.41-1.53x where the cores give 1.95-2.0x.
set -eu
BIN=$1
D=$2
mkdir -p "$D"
[ -s "$D/sub.gfr" ] || "$BIN/mksubstrate" --seed 11 --quiet -o "$D/sub.gfr"
cost() { # N GAMMA EN: ns per grain-step, from the simulated s per wall s
    # gransim reports to 4 digits (its ns per grain-step has 2)
    ${PIN:-} "$BIN/gransim" --substrate "$D/sub.gfr" --n "$1" --gamma "$2" --en "$3" --transient 1 --time 0 --every 0.01 \
        --seed 7 -o /dev/null 2>&1 | awk -v n="$1" '/ns per grain-step/ { for (i = 1; i <= NF; i++) if ($i == "simulated") r = $(i - 1) }
            END { printf "%.3f\n", 1e9 * 7.1e-7 / (r * n) }'
}
printf '%-6s %-5s %12s %12s\n' Gamma e_n "ns (N 252)" "ns (N 588)"
: > "$D/proj.txt"
for G in 3.5 7.2; do
    for e in 0.36 0.66 1; do
        a=$(cost 252 $G $e)
        b=$(cost 588 $G $e)
        printf '%-6s %-5s %12s %12s\n' $G $e "$a" "$b"
        echo "$a $b" >> "$D/proj.txt"
    done
done
# steps in 50 s at dt = t_n/100; 10 realisations per (phi, Gamma, e_n)
awk -v steps="$(awk 'BEGIN { printf "%.0f", 50 / (7.1e-5 / 100) }')" '
    { for (k = 0; k < 5; k++) { n = 252 + 84 * k; c = $1 + ($2 - $1) * k / 4; tot += 10 * n * c * 1e-9 * steps } }
    END { printf "paper preset projected: %.0f core-seconds = %.1f h on one core, %.1f h on two (300 runs of 50 s)\n",
                 tot, tot / 3600, tot / 7200 }' "$D/proj.txt"
# two realisations at once, against one alone: 3 rounds in turn, the
# fastest of each kept (the machine is shared); the same seed, so the same
# work, in each
: > "$D/two.txt"
for round in 1 2 3; do
    t0=$(date +%s.%N)
    "$BIN/gransim" --substrate "$D/sub.gfr" --n 252 --transient 1 --time 0 --every 0.01 --seed 7 -q -o /dev/null
    t1=$(date +%s.%N)
    "$BIN/gransim" --substrate "$D/sub.gfr" --n 252 --transient 1 --time 0 --every 0.01 --seed 7 -q -o /dev/null &
    "$BIN/gransim" --substrate "$D/sub.gfr" --n 252 --transient 1 --time 0 --every 0.01 --seed 7 -q -o /dev/null &
    wait
    t2=$(date +%s.%N)
    echo "$t0 $t1 $t2" >> "$D/two.txt"
done
awk '{ a = $2 - $1; b = $3 - $2; if (NR == 1 || a < one) one = a; if (NR == 1 || b < two) two = b }
    END { printf "realisations of 1 s (N 252), fastest of 3: one alone %.2f s wall, two at once %.2f s: %.2f times the throughput on two cores; %.0f realisations of 50 s per hour\n",
          one, two, 2 * one / two, 3600 / (two / 2 * 50) }' "$D/two.txt"
