#!/usr/bin/env bash
# gransim_rolling.sh -- rolling resistance on gransim's command line
# (doc/model.md "Rolling resistance"; the law itself is tested in
# tests/physics_rolling.c, jump against plain in tests/physics_jump.c and
# tests/gransim_jump.sh):
#  - off by default, and off it changes nothing: the frames of a run with
#    --mu-roll 0 are those of a run without the option, and its scene has no
#    mu-roll key (streams written before it existed read the same);
#  - on, the scene records the four surfaces' values, --mu-roll setting all
#    and --mu-roll-SURFACE one, and the frames change;
#  - a resume keeps the recorded values, continues bit for bit, and refuses
#    options that would change them; a checkpoint without them resumes with
#    none, also when --mu-roll 0 is given;
#  - an impossible value is a usage error.  TAP.
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/gransim_rolling.sh
. "$(dirname "$0")/tap.bash"
tap_bin
S=$BIN/gransim
G=$BIN/gframe
tap_need "$S" "$G" "$BIN/mksubstrate"
tap_tmp gransim_rolling

scene() { "$G" info "$1" 2>/dev/null | awk -v k="$2" '$1 == k && $2 == "=" { print $3; exit }'; }
frames() { "$G" dump "$@" 2>/dev/null | grep -v '^#'; }

"$BIN/mksubstrate" -q --L 4 --n 256 --seed 3 -o sub.gfr || { echo "Bail out! mksubstrate failed"; exit 1; }
# Gamma 7.2, e_n 1: grains reach the ceiling and roll on the scatterers
RUN=(--L 4 --n 16 --substrate sub.gfr --gamma 7.2 --en 1 --transient 0.1 --every 0.01 -q)

"$S" "${RUN[@]}" --time 0.4 -o plain.gfr && "$S" "${RUN[@]}" --time 0.4 --mu-roll 0 -o zero.gfr &&
    frames plain.gfr >plain.txt && frames zero.gfr >zero.txt && [ -s plain.txt ] && cmp -s plain.txt zero.txt
ok $? "--mu-roll 0 gives the frames of a run without the option"
keys=$("$G" info zero.gfr | awk '$1 ~ /^mu-roll/ && $2 == "="' | wc -l)
ok $((keys != 0)) "off, the scene records no mu-roll key ($keys found)"

"$S" "${RUN[@]}" --time 0.4 --mu-roll 0.2 -o roll.gfr
s=$?
[ $s -eq 0 ] && [ "$(scene roll.gfr mu-roll-sphere)" = 0.2 ] && [ "$(scene roll.gfr mu-roll-scatterer)" = 0.2 ] &&
    [ "$(scene roll.gfr mu-roll-floor)" = 0.2 ] && [ "$(scene roll.gfr mu-roll-ceiling)" = 0.2 ]
ok $? "--mu-roll 0.2 records 0.2 for all four surfaces (status $s)"
frames roll.gfr >roll.txt
! cmp -s plain.txt roll.txt
ok $? "and the frames differ from the run without it"

"$S" "${RUN[@]}" --time 0.01 --mu-roll 0.1 --mu-roll-ceiling 0.5 -o per.gfr &&
    [ "$(scene per.gfr mu-roll-ceiling)" = 0.5 ] && [ "$(scene per.gfr mu-roll-floor)" = 0.1 ] &&
    [ "$(scene per.gfr mu-roll-scatterer)" = 0.1 ] && [ "$(scene per.gfr mu-roll-sphere)" = 0.1 ]
ok $? "--mu-roll-ceiling 0.5 with --mu-roll 0.1: ceiling 0.5, the other three 0.1"
"$S" "${RUN[@]}" --time 0.01 --mu-roll-scatterer 0.3 -o one.gfr &&
    [ "$(scene one.gfr mu-roll-scatterer)" = 0.3 ] && [ "$(scene one.gfr mu-roll-ceiling)" = 0 ]
ok $? "--mu-roll-scatterer 0.3 alone: the others recorded as 0"

for bad in -1 nan abc 101; do
    "$S" "${RUN[@]}" --time 0.01 --mu-roll "$bad" -o bad.gfr 2>err.txt
    s=$?
    [ $s -eq 2 ] && grep -q "^gransim: option '--mu-roll'" err.txt && [ ! -e bad.gfr ]
    ok $? "--mu-roll $bad is a usage error naming the option, no output (status $s: $(head -1 err.txt))"
done

# a resume: 0.2 s with a checkpoint, extended to 0.4 s into a second file,
# equals the straight 0.4 s run
"$S" "${RUN[@]}" --time 0.2 --mu-roll 0.2 --checkpoint r.ckpt -o r1.gfr &&
    "$S" --resume r.ckpt --checkpoint r.ckpt --time 0.4 -q -o r2.gfr && frames r1.gfr r2.gfr >r12.txt &&
    cmp -s roll.txt r12.txt && [ "$(scene r2.gfr mu-roll-floor)" = 0.2 ]
ok $? "a resumed run keeps mu_r 0.2 and continues bit for bit"
cp r.ckpt keep.ckpt
sum=$(cksum <r.ckpt)
"$S" --resume r.ckpt --time 0.6 --mu-roll 0.1 -q -o r3.gfr 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q "change 'mu-roll-" err.txt && [ "$(cksum <r.ckpt)" = "$sum" ] && [ ! -e r3.gfr ]
ok $? "a resume that would change mu_r is refused, checkpoint untouched (status $s: $(head -1 err.txt))"
"$S" --resume r.ckpt --time 0.6 --mu-roll-ceiling 0 -q -o r3.gfr 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q "change 'mu-roll-ceiling'" err.txt
ok $? "... also for one surface (status $s)"

"$S" "${RUN[@]}" --time 0.2 --checkpoint z.ckpt -o z1.gfr &&
    "$S" --resume z.ckpt --time 0.4 --mu-roll 0 -q -o z2.gfr 2>err.txt && frames z1.gfr z2.gfr >z12.txt &&
    cmp -s plain.txt z12.txt
ok $? "a checkpoint without rolling resistance resumes with --mu-roll 0 given, bit for bit ($(head -1 err.txt))"
"$S" --resume z.ckpt --time 0.4 --mu-roll 0.1 -q -o z3.gfr 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q "change 'mu-roll-" err.txt
ok $? "... and refuses to add it (status $s: $(head -1 err.txt))"

"$S" --help | grep -Eq -- '^ +--mu-roll-ceiling X '
ok $? "--help lists the options"
finish
