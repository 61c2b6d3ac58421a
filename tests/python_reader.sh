#!/usr/bin/env bash
# python_reader.sh -- the Python reader (python/granular) against the C
# tools, on streams gransim writes here: a second implementation of
# gframe(5) must give the same numbers and the same verdicts.  TAP for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/python_reader.sh
#
# Runs when a python3 with numpy is found (PYTHON, then Debian's
# /usr/bin/python3, then python3 on PATH); skips otherwise.  Each check is
# a script in tests/python/ (its opening comment says what it asserts and
# why its tolerance holds), run under a timeout, so that a hang fails.
#
# The streams: one small scene (12 grains over 256 scatterers in a 4 cm box,
# 101 frames every 5 ms, a key frame every 10) written with every encoding
# and field subset, the golden v1.0 stream, a run resumed into a second
# file, and a stream cut into three pieces with gframe cat.  Nothing the
# programs produce is written into this file: every expected value is the C
# tools' output in the same run, or computed independently.

. "$(dirname "$0")/tap.bash"
tap_bin
TOP=$(cd "$(dirname "$0")/.." && pwd)
G=$BIN/gframe
S=$BIN/gransim
M=$BIN/mksubstrate
MSD=$BIN/msd
tap_need "$G" "$S" "$M" "$MSD"

. "$(dirname "$0")/../mk/numpy-python.sh"
if [ -z "$PY" ]; then
    echo "1..0 # SKIP no python3 with numpy (Debian: apt-get install python3-numpy)"
    exit 0
fi
export PYTHONPATH=$TOP/python${PYTHONPATH:+:$PYTHONPATH}
CHECKS=$TOP/tests/python
tap_tmp python_reader

# check DESCRIPTION SCRIPT ARGS...: one assertion, passed when the check
# script exits 0 within the time limit; its '#' summary is passed on, its
# complaint shown on failure.  Exit status 77 means skip (a missing
# optional package).
check() {
    local desc=$1 script=$2 s
    shift 2
    timeout 300 "$PY" "$CHECKS/$script" "$@" >check.out 2>check.err
    s=$?
    if [ $s -eq 77 ]; then
        skip "$desc: $(sed 's/^# //' check.out)"
        return
    fi
    [ $s -eq 124 ] && echo "FAIL: no result within 300 s" >>check.err
    ok $s "$desc"
    cat check.out
    [ $s -ne 0 ] && diag check.err
    return 0
}

# ---- the streams ------------------------------------------------------------
note "python: $PY ($("$PY" -c 'import sys, numpy; print(sys.version.split()[0], "numpy", numpy.__version__)'))"
"$M" --L 4 --n 256 --seed 3 -q -o sub.gfr
SCENE=(--L 4 --n 12 --substrate "$tmp/sub.gfr" --transient 0.01 --time 0.5 --every 0.005 --key-interval 10 -q)
made=0
"$S" "${SCENE[@]}" --encoding f64 -o f64.gfr || made=1
"$S" "${SCENE[@]}" --encoding f32 -o f32.gfr || made=1
"$S" "${SCENE[@]}" -o quant.gfr --checkpoint ck --checkpoint-every 0.2 || made=1
"$S" "${SCENE[@]}" --encoding pos=quant,vel=f32,omega=f64 -o mixed.gfr || made=1
"$S" "${SCENE[@]}" --quantum-pos 1e-5 --quantum-vel 1e-4 -o coarse.gfr || made=1
"$S" "${SCENE[@]}" --fields pos -o pos.gfr || made=1
"$S" "${SCENE[@]}" --fields vel,omega -o velomega.gfr || made=1
"$S" "${SCENE[@]}" --fields pos,omega --encoding f32 -o posomega32.gfr || made=1
"$S" "${SCENE[@]}" --seed 2 -o seed2.gfr || made=1
"$S" "${SCENE[@]}" --time 0.1 --key-interval 5 -o short.gfr || made=1
ok $made "gransim writes the streams: f64, f32, quant, mixed, coarse quanta, field subsets, another seed"

# A run resumed into a second file: the checkpoint (t = 0.4 s) continued with
# -o part2.gfr; the first part is the run's frames before part2's first.
# (ck.prev: every run leaves a final checkpoint; the one before it is 0.4 s)
"$S" --resume ck.prev -o part2.gfr -q 2>/dev/null
t2=$("$G" dump --fields pos part2.gfr | awk '!/^#/ { print $1; exit }')
t1=$("$G" dump --fields pos quant.gfr | awk -v t2="$t2" '!/^#/ && $1 < t2 { t = $1 } END { print t }')
"$G" cat --to "$t1" -o part1.gfr quant.gfr &&
    "$G" dump part1.gfr part2.gfr | grep -v '^#' >joined.txt && "$G" dump quant.gfr | grep -v '^#' >whole.txt &&
    cmp -s joined.txt whole.txt
ok $? "a run resumed into a second file: part1.gfr (to t = $t1) and part2.gfr (from $t2) are the whole run"
# Three pieces cut with gframe cat (boundaries between frames)
"$G" cat --to 0.152 -o piece1.gfr quant.gfr && "$G" cat --from 0.152 --to 0.302 -o piece2.gfr quant.gfr &&
    "$G" cat --from 0.302 -o piece3.gfr quant.gfr
ok $? "gframe cat cuts the run into three pieces"
# A finished run extended into a second file: its scene records the longer
# time, and readers join the two (gframe(5))
cp ck ck-ext && "$S" --resume ck-ext --time 0.7 -o ext.gfr -q 2>/dev/null && "$G" verify quant.gfr ext.gfr >/dev/null 2>&1
ok $? "a finished run extended to 0.7 s into ext.gfr; gframe verify reads quant.gfr ext.gfr as one trajectory"
GOLDEN=$TOP/tests/data/v1.0.gfr

# ---- the same frames as gframe dump ------------------------------------------------
for f in f64 f32 quant mixed coarse pos velomega posomega32; do
    check "$f.gfr: every frame equals gframe dump's (iteration, stack, len, indices)" check_dump.py "$G" $f.gfr
done
check "the golden v1.0 stream equals gframe dump's" check_dump.py "$G" "$GOLDEN"
check "a resumed run in two files, as one trajectory" check_dump.py "$G" part1.gfr part2.gfr
check "three pieces cut by gframe cat, as one trajectory" check_dump.py "$G" piece1.gfr piece2.gfr piece3.gfr
check "a run extended into a second file (scenes differing only in time), as one trajectory" check_dump.py "$G" quant.gfr ext.gfr
for fields in pos vel omega pos,omega vel,omega; do
    check "--fields $fields of quant.gfr, as gframe dump --fields $fields" check_dump.py "$G" --fields $fields quant.gfr
done
check "--fields vel,omega of the golden stream" check_dump.py "$G" --fields vel,omega "$GOLDEN"

# ---- time windows --------------------------------------------------------------------
t5=$("$G" dump --fields pos quant.gfr | awk '!/^#/ && $2 == 0 { if (++k == 6) { print $1; exit } }')
t_last=$("$G" dump --fields pos quant.gfr | awk '!/^#/ { t = $1 } END { print t }')
while read -r opts; do
    # shellcheck disable=SC2086
    check "window $opts of quant.gfr, as gframe dump $opts" check_dump.py "$G" $opts quant.gfr
done <<EOF
--from 0.1 --to 0.3
--from $t5 --to $t5
--from $t5
--to $t5
--from 0.23 --every 7
--from 0 --to 0.05
--from $t_last
--from 0.9
--to 0.001
--from 0.2 --to 0.4 --fields pos
EOF
check "window across the pieces (--from 0.14 --to 0.33 --every 2)" check_dump.py "$G" --from 0.14 --to 0.33 --every 2 \
    piece1.gfr piece2.gfr piece3.gfr
check "window in the second part of the resumed run" check_dump.py "$G" --from 0.45 part1.gfr part2.gfr
check "window of the golden stream (--from 0.3 --to 1.2)" check_dump.py "$G" --from 0.3 --to 1.2 "$GOLDEN"
check "window of a pipe (reading on, no index): as gframe dump" check_pipe.py "$G" quant.gfr 0.2 0.3

# ---- what each encoding promises -------------------------------------------------------
for e in f32:f32 quant:quant mixed:pos=quant,vel=f32,omega=f64 coarse:quant; do
    check "${e%%:*}.gfr against the lossless run: ${e#*:} as gframe(5) promises" check_encoding.py f64.gfr "${e%%:*}.gfr" "${e#*:}"
done

# ---- fields not asked for are not inflated ---------------------------------------------------
check "a spoilt velocity block is never inflated when velocities are not asked for" check_unasked.py "$G" quant.gfr 13
check "the same on the first frame of the mixed stream (f32 velocities)" check_unasked.py "$G" mixed.gfr 0

# ---- damage ---------------------------------------------------------------------------------
check "cut and bit-flipped copies of a stream: errors and good frames as gframe dump" check_damage.py "$G" short.gfr
check "cut and bit-flipped copies of the golden stream" check_damage.py "$G" "$GOLDEN" --seed 2
check "cut and bit-flipped second file of a two-file trajectory" check_damage.py "$G" piece3.gfr --before piece2.gfr --seed 3
check "the fuzzers' corpus: the same verdicts as gframe dump" check_corpus.py "$G" "$TOP"/tests/fuzz/corpus-reader

# ---- files that are not one trajectory ------------------------------------------------------
"$G" cat --from "$t_last" -o last.gfr quant.gfr
"$G" cat --level 1 -o relevel.gfr piece2.gfr
"$G" dump --to 0.2 quant.gfr >early.txt && "$G" dump --from 0.2 quant.gfr | awk '/^#/ || $2 != 11' >fewer.txt &&
    "$G" pack -o early.gfr early.txt && "$G" pack -o fewer.gfr fewer.txt
ok $? "streams for the refusals: the last frame alone, a piece re-deflated at level 1, two packed parts with 12 and 11 grains"
check "a second file that starts before the first ends" check_refusal.py "$G" sequence "time goes back" quant.gfr piece2.gfr
check "a second file that starts at the first's last frame" check_refusal.py "$G" sequence "not later" quant.gfr last.gfr
check "another seed: a different scene" check_refusal.py "$G" sequence "'seed' differs" quant.gfr seed2.gfr
check "the same substrate deflated at another level (C compares stored bytes)" check_refusal.py "$G" sequence \
    "substrate differs" piece1.gfr relevel.gfr
check "a second file with fewer grains" check_refusal.py "$G" format "particle count changes" early.gfr fewer.gfr

# ---- analysis in numpy ----------------------------------------------------------------
"$MSD" quant.gfr >quant.msd 2>msd.err && "$MSD" --max-lag 1e9 part1.gfr part2.gfr >parts.msd 2>>msd.err &&
    "$MSD" --from 0.1 --to 0.4 f32.gfr >window.msd 2>>msd.err
ok $? "msd runs on the streams"
check "the MSD of the reader's positions equals msd's, lag by lag" check_msd.py quant.msd quant.gfr
check "the same at every lag of the two-file run" check_msd.py parts.msd part1.gfr part2.gfr
check "the same over a window (--from 0.1 --to 0.4) of f32 positions" check_msd.py --from 0.1 --to 0.4 window.msd f32.gfr
check "to_mdanalysis: positions, velocities, box, times, wrapping, EinsteinMSD" check_mdanalysis.py quant.gfr

# ---- the interface and its reference ------------------------------------------------------------
check "scene, history, substrate as gframe info and dump show them; the interface's rules" check_api.py "$G" quant.gfr
"$PY" -m pydoc granular >pydoc.txt 2>&1 && grep -q 'FormatError' pydoc.txt && grep -q 'to_mdanalysis' pydoc.txt &&
    grep -q 'window(t_from=None' pydoc.txt && grep -q 'stack(field=' pydoc.txt
ok $? "python3 -m pydoc granular shows the reference (open, window, stack, FormatError, to_mdanalysis)"

finish
