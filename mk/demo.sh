#!/bin/sh
# make demo: the main pipeline end to end on a small default scene, in about
# a minute: a substrate, a run of the paper's scene into a file, and what the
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
