#!/bin/sh
# two_cores.sh -- do two programs at once run as fast as one alone here?
# Numbers, not assertions.
#
#   sh bench/two_cores.sh BIN_DIR BENCH_DIR DATA_DIR
#
# Each kind of work runs alone on CPU 1, then twice at once on CPUs 0 and 1,
# in turn, 3 rounds, the fastest kept; the ratio is the pair's slower run
# against the one alone (1.00: the cores share nothing that this work
# needs).  Kinds: registers only, a 256 MB stream (memory bandwidth), a 4 MB
# stream (the shared cache), and gransim on the paper scene (N 252, 1 s after
# placement, the same seed in both, so the same work).
set -eu
BIN=$1 BB=$2 D=$3
mkdir -p "$D"
[ -s "$D/sub.gfr" ] || "$BIN/mksubstrate" --seed 11 --quiet -o "$D/sub.gfr"
secs() { # CPU COMMAND...: wall seconds
    c=$1
    shift
    a=$(date +%s.%N)
    taskset -c "$c" "$@" >/dev/null
    b=$(date +%s.%N)
    awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f\n", b - a }'
}
probe() { # NAME COMMAND...
    name=$1
    shift
    best1= best2=
    for round in 1 2 3; do
        one=$(secs 1 "$@")
        secs 0 "$@" >"$D/pair0" &
        p=$!
        secs 1 "$@" >"$D/pair1"
        wait $p
        two=$(cat "$D/pair0" "$D/pair1" | sort -n | tail -1)
        best1=$(printf '%s\n%s\n' "$one" "${best1:-$one}" | sort -n | head -1)
        best2=$(printf '%s\n%s\n' "$two" "${best2:-$two}" | sort -n | head -1)
    done
    awk -v n="$name" -v a="$best1" -v b="$best2" \
        'BEGIN { printf "%-34s alone %6.2f s, two at once %6.2f s: %.2fx slower, %.2fx the throughput\n", n, a, b, b / a, 2 * a / b }'
}
command -v taskset >/dev/null || { echo "two_cores.sh: no taskset (util-linux): skipped"; exit 0; }
probe "registers only (spin)" "$BB/core_probe" spin 300000000
probe "memory stream, 256 MB" "$BB/core_probe" stream 256 10
probe "cache stream, 4 MB" "$BB/core_probe" stream 4 1000
probe "gransim, paper scene, N 252, 1 s" "$BIN/gransim" --substrate "$D/sub.gfr" --n 252 --transient 1 --time 0 \
    --every 0.01 --seed 7 -q -o /dev/null
