#!/bin/sh
# vdf_speed.sh -- how long vdf takes against decompression alone, on a
# realistic trajectory: the paper's scene (L 16, 4100 scatterers, phi 0.15,
# Gamma 3.5, e_n 0.36, 253 grains), 1 s transient then 4 s recorded every
# 0.001 s, 4001 frames, default (quant) encoding.  Made once (about half a
# minute) and kept in ${VDF_BENCH_DIR:-/tmp/vdf-bench}.
#
#   sh bench/vdf_speed.sh BIN_DIR
#
# Prints the best of 7 wall times (ms) and the ratios measured in the same
# run, for:
#   gframe verify FILE          every field decoded (the brief's baseline)
#   gframe verify VEL           a velocity-only copy: decoding velocities alone
#   vdf FILE, vdf --tails FILE  the tool (decodes velocities only)
#   vdf VEL                     the tool on the velocity-only copy
# The target: vdf within 2x of decompression.  Numbers, not assertions: the
# machine is shared, so compare only ratios from one run.
#
# POSIX sh, awk; GNU date %N for sub-second times.

bin=${1:-build/bin}
for t in vdf gframe gransim mksubstrate; do
    if [ ! -x "$bin/$t" ]; then
        echo "usage: sh bench/vdf_speed.sh BIN_DIR (no $bin/$t)" >&2
        exit 2
    fi
done
case $(date +%N) in
*N | "") echo "vdf_speed: needs date +%N (GNU date) for sub-second times" >&2; exit 2 ;;
esac
D=${VDF_BENCH_DIR:-/tmp/vdf-bench}
mkdir -p "$D" || exit 1
REAL=$D/paper.gfr
VEL=$D/paper-vel.gfr
if [ ! -s "$REAL" ]; then
    echo "# making the trajectory (paper scene, 1 s + 4 s every 0.001 s; about half a minute)"
    "$bin/mksubstrate" --seed 11 -o "$D/sub.gfr" || exit 1
    "$bin/gransim" --substrate "$D/sub.gfr" --transient 1 --time 4 --every 0.001 --seed 11 --quiet \
        -o "$REAL.tmp" && mv "$REAL.tmp" "$REAL" || exit 1
fi
if [ ! -s "$VEL" ] || [ "$VEL" -ot "$REAL" ]; then
    "$bin/gframe" cat --fields vel -o "$VEL" "$REAL" || exit 1
fi

# best CMD...: the best of 7 wall times of CMD in ms (stdout discarded)
best() {
    b=
    for i in 1 2 3 4 5 6 7; do
        t0=$(date +%s%N)
        "$@" >/dev/null || { echo "vdf_speed: failed: $*" >&2; exit 1; }
        t1=$(date +%s%N)
        d=$((t1 - t0))
        if [ -z "$b" ] || [ "$d" -lt "$b" ]; then b=$d; fi
    done
    awk -v ns="$b" 'BEGIN { printf "%.1f", ns / 1e6 }'
}

cpu=$(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null)
echo "# vdf speed, best of 7 wall times"
echo "# $(uname -sm), $(nproc 2>/dev/null) cores, ${cpu:-unknown cpu}, $(date -u +%Y-%m-%dT%H:%MZ), load $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
"$bin/gframe" info "$REAL" | awk '/^particles:/ { n = $2 } /^frames:/ { f = $2 } END { printf "# %s grains x %s frames\n", n, f }'
all=$(best "$bin/gframe" verify "$REAL")
vel=$(best "$bin/gframe" verify "$VEL")
v1=$(best "$bin/vdf" "$REAL")
v2=$(best "$bin/vdf" --tails "$REAL")
v3=$(best "$bin/vdf" "$VEL")
printf '%-34s %10s %16s %16s\n' command ms "/ verify all" "/ verify vel"
for row in "gframe verify FILE:$all" "gframe verify VEL (velocities only):$vel" "vdf FILE:$v1" "vdf --tails FILE:$v2" \
    "vdf VEL:$v3"; do
    name=${row%:*} ms=${row##*:}
    awk -v n="$name" -v t="$ms" -v a="$all" -v v="$vel" 'BEGIN { printf "%-34s %10.1f %16.2f %16.2f\n", n, t, t / a, t / v }'
done
