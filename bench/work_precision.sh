#!/bin/sh
# work_precision.sh -- run time against error for time steps t_n/10 ...
# t_n/400 and the plain and jump integrators, in one run.  Numbers, not
# assertions.
#
#   sh bench/work_precision.sh BIN_DIR BENCH_BUILD_DIR
#
# (a) the two-body restitution and contact duration against the exact values
#     of the clamped law (restitution_dt, e_n 0.36, 32 contact phases);
# (b) T_g, D and g(r) at contact of a gas (L 8 cm, 1025 scatterers, 105 grains
#     (phi 0.25), Gamma 3.5, e_n 0.36, 1 s transient + 4 s recorded) against
#     the plain run at t_n/400, each difference beside the statistical error of the
#     difference (errors from blocks of frames, and from the spread between
#     grains for D).
# Writes work-precision.txt and work-precision.png (gnuplot) in the build
# directory.
set -eu
BIN=$1
BB=$2
D=$BB/data/wp
mkdir -p "$D"
DIVS="10 20 50 100 200 400"
TN=7.1e-5

echo "-- (a) two-body restitution, e_n 0.36 (exact 0.4417)"
"$BB/restitution_dt" 0.36 $DIVS | tee "$D/restitution.txt"

[ -s "$D/sub.gfr" ] || "$BIN/mksubstrate" --L 8 --n 1025 --seed 21 --quiet -o "$D/sub.gfr"
measure() { # DIV INTEGRATOR: print "div integrator wall Tg Tg_err D D_err gc gc_err"
    div=$1 i=$2
    dt=$(awk -v t=$TN -v d="$div" 'BEGIN { printf "%.17g", t / d }')
    r=$D/run-$div-$i
    "$BIN/gransim" --substrate "$D/sub.gfr" --L 8 --n 105 --dt "$dt" --transient 1 --time 4 --seed 21 \
        --integrator "$i" -o "$r.gfr" 2> "$r.err"
    "$BIN/vdf" -o "$r.vdf" "$r.gfr"
    "$BIN/msd" --per-grain "$r.msdg" -o "$r.msd" "$r.gfr"
    "$BIN/fitdiff" --from 0.5 --to 2 --per-grain "$r.msdg" -o "$r.D" "$r.msd" 2>/dev/null
    "$BIN/rdf" -o "$r.rdf" "$r.gfr"
    w=$(awk '/ns per grain-step/ { for (i = 1; i <= NF; i++) if ($i == "simulated") print 1 / $(i - 1) }' "$r.err")
    tg=$(awk '/^# Tg:/ { a = $3 } /^# Tg-stderr:/ { b = $3 } END { print a, b }' "$r.vdf")
    dd=$(awk '/^# D:/ { a = $3 } /^# D-stderr:/ { b = $3 } END { print a, b }' "$r.D")
    gc=$(awk '/^# g-contact:/ { print $3, $4 }' "$r.rdf")
    echo "$div $i $w $tg $dd $gc"
}
echo
echo "-- (b) observables of a gas against the plain run at dt = t_n/400 (L 8, N 105, Gamma 3.5, e_n 0.36, 4 s recorded)"
: > "$D/raw.txt"
for div in $DIVS; do
    for i in plain jump; do measure "$div" "$i" >> "$D/raw.txt"; done
done
awk 'NR == FNR { if ($1 == 400 && $2 == "plain") { T = $4; sT = $5; Dr = $6; sD = $7; G = $8; sG = $9 } next }
    FNR == 1 { printf "%-8s %-6s %9s  %-22s %-22s %-22s\n", "dt", "integ", "wall s/s", "dT_g/T_g (stat)", "dD/D (stat)", "dg_c/g_c (stat)" }
    { st = sqrt($5^2 + sT^2) / T; sd = sqrt($7^2 + sD^2) / Dr; sg = sqrt($9^2 + sG^2) / G
      ref = ($1 == 400 && $2 == "plain")
      if (ref) printf "t_n/%-4s %-6s %9.3f  %-22s %-22s %-22s\n", $1, $2, $3, "(reference)", "", ""
      else printf "t_n/%-4s %-6s %9.3f  %+9.4f (%7.4f)    %+9.4f (%7.4f)    %+9.4f (%7.4f)\n", $1, $2, $3,
             ($4 - T) / T, st, ($6 - Dr) / Dr, sd, ($8 - G) / G, sg
      # within 2 errors: single 4 s runs scatter by 1-2 errors at any dt
      if (!ref && $1 != 400 && abs(($4 - T) / T) < 2 * st && abs(($6 - Dr) / Dr) < 2 * sd && abs(($8 - G) / G) < 2 * sg) ok[$2, $1] = 1 }
    function abs(x) { return x < 0 ? -x : x }
    END { split("plain jump", ii, " ")
          for (k = 1; k <= 2; k++) { best = ""
              for (key in ok) { split(key, p, SUBSEP); if (p[1] == ii[k] && (best == "" || p[2] + 0 < best + 0)) best = p[2] }
              if (best != "") printf "%s: largest dt whose T_g, D and g(r)-contact differences stay within 2 statistical errors: t_n/%s\n", ii[k], best
              else printf "%s: no dt above t_n/400 keeps every difference within 2 statistical errors\n", ii[k] } }' \
    "$D/raw.txt" "$D/raw.txt" | tee "$BB/work-precision.txt"
if command -v gnuplot >/dev/null 2>&1; then
    awk '!/^#/ { sub("1/", "", $1); print $1, $3 }' "$D/restitution.txt" | sort -k1,1 > "$D/rest.sorted"
    for i in plain jump; do
        awk -v i=$i '$2 == i { print $1, $3 }' "$D/raw.txt" | sort -k1,1 | join - "$D/rest.sorted" | sort -n > "$D/plot-$i.txt"
    done
    cat > "$D/plot.gp" <<GP
set terminal pngcairo size 800,560
set output '$BB/work-precision.png'
set logscale xy
set xlabel 'wall seconds per simulated second (L 8, 105 grains)'
set ylabel 'largest |restitution error| over contact phases (e_n 0.36)'
set title 'work against precision: dt = t_n/10 ... t_n/400'
plot '$D/plot-plain.txt' using 2:3 with linespoints pt 7 title 'plain', \
     '$D/plot-jump.txt' using 2:3 with linespoints pt 5 title 'jump', \
     '$D/plot-plain.txt' using 2:3:(sprintf('t_n/%d', \$1)) with labels offset 0,1 notitle
GP
    gnuplot "$D/plot.gp"
    echo "(plot: $BB/work-precision.png)"
fi
