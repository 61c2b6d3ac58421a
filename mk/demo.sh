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
"$BIN/gframe" dump --fields pos --particle 0 "$OUT/run.gfr" | grep -v '^#' | sed -n '1p;$p'
echo
echo "demo: what the paper measures, from this one short run (errors: spread between grains or blocks)"
"$BIN/msd" --per-grain "$OUT/msd-grains.txt" -o "$OUT/msd.txt" "$OUT/run.gfr"
"$BIN/fitdiff" --from 0.5 --to 2 --per-grain "$OUT/msd-grains.txt" "$OUT/msd.txt" 2>/dev/null |
    awk '/^# D:/ { d = $3 } /^# D-stderr:/ { s = $3 } /^# slope:/ { k = $3 }
         END { printf "  diffusion coefficient D = %.4f +- %.4f cm^2/s (MSD = 4 D t over lags 0.5-2 s, log-log slope %.2f)\n", d, s, k }'
"$BIN/vdf" -o "$OUT/vdf.txt" "$OUT/run.gfr"
awk '/^# Tg:/ { t = $3 } /^# Tg-stderr:/ { s = $3 } END { printf "  granular temperature T_g = %.2f +- %.2f cm^2/s^2\n", t, s }' "$OUT/vdf.txt"
"$BIN/vdf" --tails -o "$OUT/tails.txt" "$OUT/run.gfr"
awk '/^# slope-mid:/ { m = $3 } /^# slope-outer:/ { o = $3 }
     END { printf "  VDF tail slopes %.2f (c 0.5-1.5) and %.2f (c 1.5-3.5); a Gaussian gives -2\n", m, o }' "$OUT/tails.txt"
"$BIN/rdf" -o "$OUT/rdf.txt" "$OUT/run.gfr"
awk '/^# g-contact:/ { printf "  pair distribution at contact g(sigma) = %s +- %s\n", $3, $4 }' "$OUT/rdf.txt"
echo "demo: tables in $OUT (msd.txt, vdf.txt, tails.txt, rdf.txt), for gnuplot"
