#!/bin/sh
# scan.sh -- the rolling-resistance scan's table: for each mu_r and each
# point, the observables the paper's findings rest on, read from the
# point's tables (vdf, D, tails) in that mu_r's sweep folder.
#
#   sh scan.sh "POINT..." MU=OUT [MU=OUT ...] > scan.dat
#
# One block per point (blocks apart by two blank lines, for gnuplot's
# index), one line per mu_r: mu_r point P0 P0-stderr Tg Tg-stderr D
# D-stderr slope-mid slope-mid-stderr slope-outer slope-outer-stderr, where
# P0 is P(0)/P_G(0), the VDF's bin at c = 0 over the Gaussian's (report.sh's
# peak), and the slopes are the tails' fitted over the report's ranges.
set -eu
points=$1
shift
echo "# rolling-resistance scan: mu_r point P0/PG0 stderr Tg(cm^2/s^2) stderr D(cm^2/s) stderr slope-mid stderr slope-outer stderr"
for p in $points; do
    for a in "$@"; do
        mu=${a%%=*} out=${a#*=}
        t=$out/tables
        for f in "$t/vdf-$p.txt" "$t/D-$p.txt" "$t/tails-$p.txt"; do
            [ -s "$f" ] || { echo "scan.sh: $f: missing (make roll-scan makes it)" >&2; exit 1; }
        done
        p0=$(awk '!/^#/ && $1 * $1 < 1e-12 { printf "%.6g %.3g", $4 / $8, $7 / $8; exit }' "$t/vdf-$p.txt")
        tg=$(awk '/^# Tg:/ { t = $3 } /^# Tg-stderr:/ { s = $3 } END { printf "%.6g %.3g", t, s }' "$t/vdf-$p.txt")
        d=$(awk '/^# D:/ { d = $3 } /^# D-stderr:/ { s = $3 } END { printf "%.6g %.3g", d, s }' "$t/D-$p.txt")
        sl=$(awk '/^# slope-mid:/ { m = $3 } /^# slope-mid-stderr:/ { ms = $3 } /^# slope-outer:/ { o = $3 }
                  /^# slope-outer-stderr:/ { os = $3 } END { printf "%.5g %.3g %.5g %.3g", m, ms, o, os }' "$t/tails-$p.txt")
        [ -n "$p0" ] || { echo "scan.sh: $t/vdf-$p.txt: no bin at c = 0" >&2; exit 1; }
        echo "$mu $p $p0 $tg $d $sl"
    done
    printf '\n\n'
done
