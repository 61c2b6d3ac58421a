#!/bin/sh
# make demo: the main pipeline end to end on a small default scene, in
# seconds: a substrate, a run of the paper's scene into a file, and what the
# suite computes from it.
set -eu
BIN=$1
OUT=${DEMO_DIR:-build/demo}
mkdir -p "$OUT"
echo "demo: the paper's scene (L 16 cm, 4100 scatterers, 252 grains, Gamma 3.5, e_n 0.36),"
echo "demo: 1 s of transient then 4 s recorded every 0.01 s, into $OUT/run.gfr"
"$BIN/mksubstrate" --seed 1 -o "$OUT/sub.gfr"
"$BIN/gransim" --substrate "$OUT/sub.gfr" --n 252 --transient 1 --time 4 --every 0.01 \
    --checkpoint "$OUT/run.ckpt" --checkpoint-every 1 -o "$OUT/run.gfr"
echo
"$BIN/gframe" verify "$OUT/run.gfr"
"$BIN/gframe" info "$OUT/run.gfr" | sed -n '/^particles/,$p'
echo
echo "demo: grain 0, first and last frame (t id x y z, cm):"
"$BIN/gframe" dump --fields pos --particle 0 "$OUT/run.gfr" | grep -v '^#' | sed -n '1p;$p' |
    awk '{ printf "%.6f %d %.6f %.6f %.6f\n", $1, $2, $3, $4, $5 }'
echo
echo "demo: what the paper measures, from this one short run (errors: spread between grains or blocks)"
# pm VALUE ERROR (awk): the value to the precision its error allows, the
# error to two significant digits ("2.959 +- 0.071")
PM='function pm(v, e,   f, l, d) { if (!(e > 0)) return sprintf("%.4g +- %s", v, e)
        f = log(e) / log(10); l = int(f); if (l > f) l--; d = 1 - l; if (d < 0) d = 0
        return sprintf("%.*f +- %.*f", d, v, d, e) }'

"$BIN/msd" --per-grain "$OUT/msd-grains.txt" -o "$OUT/msd.txt" "$OUT/run.gfr"
"$BIN/fitdiff" --from 0.5 --to 2 --per-grain "$OUT/msd-grains.txt" "$OUT/msd.txt" 2>/dev/null |
    awk "$PM"' /^# D:/ { d = $3 } /^# D-stderr:/ { s = $3 } /^# slope:/ { k = $3 }
         END { printf "  diffusion coefficient D = %s cm^2/s (MSD = 4 D t over lags 0.5-2 s, log-log slope %.2f)\n", pm(d, s), k }'
"$BIN/vdf" -o "$OUT/vdf.txt" "$OUT/run.gfr"
awk "$PM"' /^# Tg:/ { t = $3 } /^# Tg-stderr:/ { s = $3 } END { printf "  granular temperature T_g = %s cm^2/s^2\n", pm(t, s) }' "$OUT/vdf.txt"
"$BIN/vdf" --tails -o "$OUT/tails.txt" "$OUT/run.gfr"
awk "$PM"' /^# slope-mid:/ { m = $3 } /^# slope-mid-stderr:/ { me = $3 } /^# slope-outer:/ { o = $3 }
     /^# slope-outer-stderr:/ { oe = $3 }
     END { printf "  VDF tail slopes %s (c 0.5-1.5) and %s (c 1.5-3.5); a Gaussian gives -2\n", pm(m, me), pm(o, oe) }' "$OUT/tails.txt"
"$BIN/rdf" -o "$OUT/rdf.txt" "$OUT/run.gfr"
awk "$PM"' /^# g-contact:/ { printf "  pair distribution at contact g(sigma) = %s\n", pm($3, $4) }' "$OUT/rdf.txt"
echo "demo: tables in $OUT (msd.txt, vdf.txt, tails.txt, rdf.txt), for gnuplot"
