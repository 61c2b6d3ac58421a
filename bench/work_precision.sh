#!/bin/sh
# work_precision.sh -- run time against error for time steps t_n/10 ...
# t_n/400 and both integrators, in one run.  Numbers, not assertions.
#
#   sh bench/work_precision.sh BIN_DIR BENCH_BUILD_DIR
#
# (a) the two-body restitution and contact duration against the exact values
#     of the clamped law (restitution_dt, e_n 0.36, 32 contact phases);
# (b) T_g, D and g(r) at contact of a gas (L 8 cm, 1025 scatterers, 105 grains
#     (phi 0.25), Gamma 3.5, e_n 0.36, 1 s transient + 4 s recorded) against
#     the run at t_n/400, each difference beside the statistical error of the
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
measure() { # DIV: run both integrators, analyse, print "div wall_plain wall_skip Tg Tg_err D D_err gc gc_err"
    div=$1
    dt=$(awk -v t=$TN -v d="$div" 'BEGIN { printf "%.17g", t / d }')
    for i in plain skip; do
        "$BIN/gransim" --substrate "$D/sub.gfr" --L 8 --n 105 --dt "$dt" --transient 1 --time 4 --seed 21 \
            --integrator $i -o "$D/run-$div-$i.gfr" 2> "$D/run-$div-$i.err"
    done
    "$BIN/gframe" dump "$D/run-$div-plain.gfr" | grep -v '^#' > "$D/dump-plain.txt"
    "$BIN/gframe" dump "$D/run-$div-skip.gfr" | grep -v '^#' > "$D/dump-skip.txt"
    same=$(cmp -s "$D/dump-plain.txt" "$D/dump-skip.txt" && echo identical || echo DIFFER)
    "$BIN/vdf" -o "$D/vdf-$div.txt" "$D/run-$div-skip.gfr"
    "$BIN/msd" --per-grain "$D/msdg-$div.txt" -o "$D/msd-$div.txt" "$D/run-$div-skip.gfr"
    "$BIN/fitdiff" --from 0.5 --to 2 --per-grain "$D/msdg-$div.txt" -o "$D/D-$div.txt" "$D/msd-$div.txt" 2>/dev/null
    "$BIN/rdf" -o "$D/rdf-$div.txt" "$D/run-$div-skip.gfr"
    wp=$(awk '/ns per grain-step/ { for (i = 1; i <= NF; i++) if ($i == "simulated") print 1 / $(i - 1) }' "$D/run-$div-plain.err")
    ws=$(awk '/ns per grain-step/ { for (i = 1; i <= NF; i++) if ($i == "simulated") print 1 / $(i - 1) }' "$D/run-$div-skip.err")
    tg=$(awk '/^# Tg:/ { a = $3 } /^# Tg-stderr:/ { b = $3 } END { print a, b }' "$D/vdf-$div.txt")
    dd=$(awk '/^# D:/ { a = $3 } /^# D-stderr:/ { b = $3 } END { print a, b }' "$D/D-$div.txt")
    gc=$(awk '/^# g-contact:/ { print $3, $4 }' "$D/rdf-$div.txt")
    echo "$div $wp $ws $tg $dd $gc $same"
}
echo
echo "-- (b) observables of a gas against dt = t_n/400 (L 8, N 105, Gamma 3.5, e_n 0.36, 4 s recorded)"
: > "$D/raw.txt"
for div in $DIVS; do measure "$div" >> "$D/raw.txt"; done
awk -v tn=$TN 'NR == FNR { if ($1 == 400) { T = $4; sT = $5; Dr = $6; sD = $7; G = $8; sG = $9 } next }
    FNR == 1 { printf "%-8s %9s %9s  %-22s %-22s %-22s %s\n", "dt", "plain s/s", "skip s/s", "dT_g/T_g (stat)", "dD/D (stat)", "dg_c/g_c (stat)", "skip frames"
               printf "%-8s %9s %9s  %-22s %-22s %-22s %s\n", "", "", "", "vs t_n/400", "vs t_n/400", "vs t_n/400", "vs plain" }
    { st = sqrt($5^2 + sT^2) / T; sd = sqrt($7^2 + sD^2) / Dr; sg = sqrt($9^2 + sG^2) / G
      printf "t_n/%-4s %9.3f %9.3f  %+9.4f (%7.4f)    %+9.4f (%7.4f)    %+9.4f (%7.4f)    %s\n", $1, $2, $3,
             ($4 - T) / T, st, ($6 - Dr) / Dr, sd, ($8 - G) / G, sg, $10
      if ($1 != 400 && abs(($4 - T) / T) < st && abs(($6 - Dr) / Dr) < sd && abs(($8 - G) / G) < sg) ok[$1] = 1 }
    function abs(x) { return x < 0 ? -x : x }
    END { best = ""; for (d in ok) if (best == "" || d + 0 < best + 0) best = d
          if (best != "") printf "largest dt whose T_g, D and g(r)-contact differences stay within 1 statistical error: t_n/%s\n", best
          else print "no dt above t_n/400 keeps every difference within 1 statistical error" }' \
    "$D/raw.txt" "$D/raw.txt" | tee "$BB/work-precision.txt"
if command -v gnuplot >/dev/null 2>&1; then
    sort -k1,1 "$D/raw.txt" > "$D/raw.sorted"
    awk '!/^#/ { sub("1/", "", $1); print $1, $3 }' "$D/restitution.txt" | sort -k1,1 > "$D/rest.sorted"
    join "$D/raw.sorted" "$D/rest.sorted" | sort -n > "$D/plot.txt"
    cat > "$D/plot.gp" <<GP
set terminal pngcairo size 800,560
set output '$BB/work-precision.png'
set logscale xy
set xlabel 'wall seconds per simulated second (L 8, 105 grains)'
set ylabel 'largest |restitution error| over contact phases (e_n 0.36)'
set title 'work against precision: dt = t_n/10 ... t_n/400'
plot '$D/plot.txt' using 2:11 with linespoints pt 7 title 'plain', \
     '' using 3:11 with linespoints pt 5 title 'skip', \
     '' using 2:11:(sprintf('t_n/%d', \$1)) with labels offset 0,1 notitle
GP
    gnuplot "$D/plot.gp"
    echo "(plot: $BB/work-precision.png)"
fi
