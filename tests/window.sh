#!/usr/bin/env bash
# window.sh -- the time window every tool that reads frames shares
# (--from/--to, lib/gt_window.c), issue 15 items 11 and 1:
#  - a bound takes the frame it names: gransim puts frames a whole number of
#    steps apart, so at the paper's dt (7.1e-7 s) --every 0.01 gives frames
#    0.0100003 s apart and the frame asked for at 4.5 s is stored at
#    4.50014 s; --to 4.5 must keep it, --from 2.5 --to 2.53 must give 4
#    frames (with --every 0.02 the stored times lie before the named ones);
#  - a window lying wholly in the intact part of a truncated or damaged file
#    is read by every tool (exit 0, a warning naming the damage after it),
#    while damage inside the window still fails (exit 1).  TAP.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
for t in gransim mksubstrate gframe msd vdf rdf fitdiff; do tap_need "$BIN/$t"; done
tap_tmp window
G=$BIN/gframe

"$BIN/mksubstrate" -q --L 4 --n 100 --seed 3 -o s.gfr &&
    "$BIN/gransim" --substrate s.gfr --L 4 --n 12 --transient 0.5 --time 4.2 --every 0.01 -q -o p.gfr &&
    "$BIN/gransim" --substrate s.gfr --L 4 --n 12 --transient 0.5 --time 4.2 --every 0.02 -q -o q.gfr ||
    { echo "Bail out! could not make the trajectories"; exit 1; }
times() { "$G" dump --fields pos "$@" 2>/dev/null | grep -v '^#' | awk '{ print $1 }' | uniq; }
nframes() { times "$@" | wc -l; }

# the drift is real: the frame asked for at 4.5 s is stored later
last=$(times p.gfr | sed -n 401p)
awk -v t="$last" 'BEGIN { exit !(t > 4.5001 && t < 4.5002) }'
ok $? "gransim at the paper's dt stores the frame asked for at 4.5 s at $last s (a whole number of steps)"

k=$(nframes --to 4.5 p.gfr)
[ "$k" -eq 401 ]
ok $? "gframe dump --to 4.5 keeps the frame named 4.5 s: 401 frames (got $k)"
got=$(times --from 2.5 --to 2.53 p.gfr | tr '\n' ' ')
[ "$(times --from 2.5 --to 2.53 p.gfr | wc -l)" -eq 4 ]
ok $? "--from 2.5 --to 2.53 gives the 4 frames named 2.5 .. 2.53 s ($got)"
k=$(cat p.gfr | "$G" cat --from 2.5 --to 2.53 | "$G" dump --fields pos | grep -v '^#' | awk '{ print $1 }' | uniq | wc -l)
[ "$k" -eq 4 ]
ok $? "the same window read from a pipe by gframe cat: 4 frames (got $k)"
k=$(nframes --from 4.5 p.gfr)
[ "$k" -eq 21 ]
ok $? "--from 4.5 starts at the frame named 4.5 s: 21 frames to 4.7 s (got $k)"
k=$(nframes --from 1.5 --to 1.6 q.gfr)
first=$(times --from 1.5 --to 1.6 q.gfr | head -n 1)
[ "$k" -eq 6 ] && awk -v t="$first" 'BEGIN { exit !(t < 1.5) }'
ok $? "with --every 0.02 the stored times lie before the named ones: --from 1.5 --to 1.6 gives 6 frames, the first stored at $first s (got $k)"
for tool in msd vdf rdf; do
    k=$("$BIN/$tool" --from 2.5 --to 3.5 p.gfr 2>/dev/null | awk '$2 == "frames:" { print $3 }')
    [ "$k" = 101 ]
    ok $? "$tool --from 2.5 --to 3.5 uses the 101 frames named 2.5 .. 3.5 s (got $k)"
done
# --max-lag names a lag as a bound names a frame: the lag named 1.5 s
# (150 frames of --every 0.01) is stored as 1.50005 s, and is taken
last=$("$BIN/msd" --max-lag 1.5 p.gfr 2>/dev/null | awk '!/^#/ { n++; t = $1 } END { print n, t }')
[ "${last% *}" = 150 ]
ok $? "msd --max-lag 1.5 gives the 150 lags to the one named 1.5 s (got: count, last lag $last)"
last=$("$BIN/msd" --max-lag 1 q.gfr 2>/dev/null | awk '!/^#/ { n++ } END { print n }')
[ "$last" = 50 ]
ok $? "with --every 0.02, msd --max-lag 1 gives 50 lags (got $last)"
"$BIN/msd" --max-lag 1.5 -o m15.txt p.gfr 2>/dev/null
"$BIN/fitdiff" --from 0.5 --to 1.5 -o /dev/null m15.txt 2>fd1.err
! grep -q 'reaches past' fd1.err
ok $? "fitdiff --to 1.5 on that table fits to its last lag with no note"
"$BIN/fitdiff" --from 0.5 --to 3 -o /dev/null m15.txt 2>fd2.err
s=$?
[ $s -eq 0 ] && grep -q '^fitdiff: note: the window \[0.5, 3\] s reaches past the lags of m15.txt' fd2.err
ok $? "fitdiff --to 3 on a table that ends at 1.5 s fits what there is and says so (status $s: $(grep -m1 'reaches' fd2.err))"
# a window between two frames is still empty, and a bound beyond half a
# step of every named time does not take the next frame
k=$(nframes --from 2.503 --to 2.507 p.gfr)
[ "$k" -eq 0 ]
ok $? "--from 2.503 --to 2.507 holds no frame (got $k)"

# ---- damage after the window ------------------------------------------------
size=$(wc -c <p.gfr)
head -c $((size / 2)) p.gfr >trunc.gfr
# one byte flipped in the last quarter (a frame payload: bad CRC)
cp p.gfr flip.gfr
at=$((size * 3 / 4))
b=$(od -An -tu1 -j "$at" -N1 flip.gfr | tr -d ' ')
printf "\\$(printf %03o $((b ^ 255)))" | dd of=flip.gfr bs=1 seek="$at" conv=notrunc 2>/dev/null
for damaged in trunc.gfr flip.gfr; do
    for cmd in "msd" "vdf" "rdf" "gframe dump" "gframe xyz" "gframe cat"; do
        # shellcheck disable=SC2086
        $BIN/$cmd --from 1 --to 2 $damaged >got.out 2>got.err
        s=$?
        # shellcheck disable=SC2086
        $BIN/$cmd --from 1 --to 2 p.gfr >want.out 2>/dev/null
        if [ "$cmd" = "gframe cat" ]; then # compare the frames, not the history
            "$G" dump got.out >got.txt 2>/dev/null; mv got.txt got.out
            "$G" dump want.out >want.txt 2>/dev/null; mv want.txt want.out
        fi
        [ $s -eq 0 ] && grep -q "^$cmd: $damaged: record [0-9]* at byte [0-9]*: " got.err &&
            grep -q "^$cmd: warning: the damage lies after the window" got.err &&
            diff <(grep -av '^# command\|^# input\|^# history\|Time=\|^.GFR' got.out | strings) \
                <(grep -av '^# command\|^# input\|^# history\|Time=\|^.GFR' want.out | strings) >/dev/null
        ok $? "$cmd --from 1 --to 2 $damaged (damage after the window): exit 0, a warning, the intact file's result (status $s)"
        [ $s -ne 0 ] && diag got.err
    done
    "$BIN/msd" --from 1 $damaged >/dev/null 2>got.err
    s=$?
    [ $s -eq 1 ] && grep -q "^msd: $damaged: record" got.err && ! grep -q warning got.err
    ok $? "msd --from 1 $damaged (the window reaches the damage): exit 1 naming it (status $s)"
done

for page in gframe msd vdf rdf; do
    grep -q 'half a time step' "$TOP/man/man1/$page.1" && grep -q 'damage lies after the window' "$TOP/man/man1/$page.1"
    ok $? "$page(1) documents the window's bounds and damage after the window"
done

finish
