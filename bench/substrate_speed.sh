#!/bin/sh
# substrate_speed.sh -- how mksubstrate's time grows with the box: the
# paper's coverage phi_hs = 0.503 (n = 4100 per 16 x 16 cm, scaled with the
# area) at L = 16, 32, 64 and 160 cm.  Prints wall seconds (best of 3 runs,
# stream written to /dev/null), seconds per 1000 scatterers, and the throws
# per scatterer the tool reports: constant throws per scatterer means work
# linear in the area; seconds per 1000 also stay flat while the grid fits
# in the cache.  A measurement, not an assertion.
#
#   sh bench/substrate_speed.sh build/bin
#
# POSIX sh, awk; GNU date %N for sub-second times.

bin=${1:-build/bin}
tool=$bin/mksubstrate
if [ ! -x "$tool" ]; then
    echo "usage: sh bench/substrate_speed.sh BIN_DIR (no $tool)" >&2
    exit 2
fi
case $(date +%N) in
*N | "") echo "substrate_speed: needs date +%N (GNU date) for sub-second times" >&2; exit 2 ;;
esac
err=$(mktemp "${TMPDIR:-/tmp}/substrate_speed.XXXXXX") || exit 1
trap 'rm -f "$err"' EXIT

cpu=$(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null)
echo "# mksubstrate speed at phi_hs = 0.503 (dmin = diameter = 0.2 cm), best of 3"
echo "# $(uname -sm), ${cpu:-unknown cpu}, $(date -u +%Y-%m-%dT%H:%MZ)"
printf '%6s %8s %10s %14s %18s\n' "L/cm" "n" "wall/s" "s per 1000" "throws per centre"
for L in 16 32 64 160; do
    n=$(awk -v L="$L" 'BEGIN { printf "%d", 4100 * (L / 16) ^ 2 + 0.5 }')
    best=
    for run in 1 2 3; do
        t0=$(date +%s%N)
        "$tool" --L "$L" --n "$n" --seed "$run" >/dev/null 2>"$err" || { cat "$err" >&2; exit 1; }
        t1=$(date +%s%N)
        ns=$((t1 - t0))
        if [ -z "$best" ] || [ "$ns" -lt "$best" ]; then best=$ns; fi
    done
    throws=$(sed -n 's/.*(\([0-9]*\) throws.*/\1/p' "$err")
    awk -v L="$L" -v n="$n" -v ns="$best" -v th="$throws" 'BEGIN {
        s = ns / 1e9
        printf "%6d %8d %10.3f %14.4f %18.2f\n", L, n, s, 1000 * s / n, th / n
    }'
done
