#!/usr/bin/env bash
# derived_streams.sh -- streams the suite derives (cut, thinned, joined,
# recovered, dumped and packed again) state their frames truly, and every
# tool and the Python reader name frames by one rule (issue 27 item 4;
# gframe(5) FRAME NAMES):
#  - gframe cat --every 10 multiplies the scene's every and records the
#    spacing in steps (every-steps), so msd --max-lag 1.5 stops at 1.5 s,
#    not 15 s, and --from 3 --to 4 takes the frames named 3 .. 4 s (11);
#  - a window cut into pieces and joined again gives what the window gives;
#  - thinning from a frame off the original lattice names frames as before;
#  - recover and dump | pack keep the steps, hence the names.  TAP.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
for t in mksubstrate gransim gframe msd vdf rdf; do tap_need "$BIN/$t"; done
tap_tmp derived
G=$BIN/gframe
. "$TOP/mk/numpy-python.sh"
export PYTHONPATH=$TOP/python${PYTHONPATH:+:$PYTHONPATH}

"$BIN/mksubstrate" -q --L 4 --n 100 --seed 3 -o s.gfr &&
    "$BIN/gransim" --substrate s.gfr --L 4 --n 12 --transient 0.5 --time 4.2 --every 0.01 -q -o p.gfr ||
    { echo "Bail out! could not make the trajectory"; exit 1; }
times() { "$G" dump --fields pos "$@" 2>/dev/null | grep -v '^#' | awk '{ print $1 }' | uniq; }
nframes() { times "$@" | wc -l; }
py_frames() { # FILE FROM TO: frames of the Python reader's window
    "$PY" -c 'import sys, granular
print(sum(1 for _ in granular.open([sys.argv[1]]).window(float(sys.argv[2]), float(sys.argv[3]))))' "$@"
}
lastlag() { grep -v '^#' "$1" | tail -1 | awk '{ print $1 }'; }

# ---- thinning --------------------------------------------------------------------
"$G" cat --every 10 -o thin.gfr p.gfr
"$G" info thin.gfr >info.txt
grep -q '^  every = 0.1$' info.txt && grep -q '^  every-steps = 140850$' info.txt
ok $? "cat --every 10 states every = 0.1 and every-steps = 140850 (10 x 14085 steps of dt 7.1e-7)"
"$BIN/msd" --max-lag 1.5 thin.gfr >thin.msd 2>err.txt
l=$(lastlag thin.msd)
awk -v l="$l" 'BEGIN { exit !(l > 1.49 && l < 1.51) }' && [ "$(grep -c -v '^#' thin.msd)" -eq 15 ]
ok $? "msd --max-lag 1.5 on the thinned stream: 15 lags up to 1.5 s (got up to $l s)"
k=$(nframes --from 3 --to 4 thin.gfr)
[ "$k" -eq 11 ]
ok $? "gframe dump --from 3 --to 4 on the thinned stream: the 11 frames named 3.0 .. 4.0 s (got $k)"
for t in rdf vdf; do
    "$BIN/$t" --from 3 --to 4 --blocks 2 thin.gfr >$t.txt 2>err.txt
    [ "$(grep '^# frames:' $t.txt | awk '{ print $3 }')" = 11 ]
    ok $? "$t --from 3 --to 4 on the thinned stream: 11 frames"
done
"$BIN/msd" --from 3 --to 4 thin.gfr >w.msd 2>/dev/null && grep -q '^# frames: 11$' w.msd
ok $? "msd --from 3 --to 4 on the thinned stream: 11 frames"
if [ -n "$PY" ]; then
    k=$(py_frames thin.gfr 3 4)
    [ "$k" = 11 ]
    ok $? "the Python reader's window 3 .. 4 s on the thinned stream: 11 frames (got $k)"
else
    skip "no python3 with numpy"
fi
"$G" cat --every 2 -o thin20.gfr thin.gfr && "$G" info thin20.gfr | grep -q '^  every-steps = 281700$' &&
    [ "$(nframes --from 3.1 --to 4.1 thin20.gfr)" -eq 6 ]
ok $? "thinning a thinned stream again: every-steps 281700, 6 frames named 3.1 .. 4.1 s (0.5 + 0.2 k)"

# thinned from a frame off the original lattice: names stay those of the run
"$G" cat --from 0.55 --every 10 -o off.gfr p.gfr
got=$(times --from 1.05 --to 1.25 off.gfr | wc -l)
[ "$got" -eq 3 ]
ok $? "cat --from 0.55 --every 10, then --from 1.05 --to 1.25: the 3 frames named 1.05, 1.15, 1.25 s (got $got)"
if [ -n "$PY" ]; then
    [ "$(py_frames off.gfr 1.05 1.25)" = 3 ]
    ok $? "... and so in the Python reader"
else
    skip "no python3 with numpy"
fi

# ---- cut and joined --------------------------------------------------------------
"$G" cat --from 1 --to 2 -o cut1.gfr p.gfr && "$G" cat --from 2.01 --to 3 -o cut2.gfr p.gfr &&
    "$BIN/msd" --max-lag 0.5 cut1.gfr cut2.gfr >joined.msd 2>/dev/null &&
    "$BIN/msd" --max-lag 0.5 --from 1 --to 3 p.gfr >window.msd 2>/dev/null &&
    cmp -s <(grep -v '^#' joined.msd) <(grep -v '^#' window.msd)
ok $? "two cuts read as one trajectory give the window's MSD exactly"
"$G" info cut1.gfr >info1.txt
grep -q '^  time = 1.5$' info1.txt && ! grep -q '^short:' info1.txt
ok $? "cat --to 2 records time = 1.5 (to 2 s after the transient), and info does not call it short"
"$G" cat -o joined.gfr cut1.gfr cut2.gfr && "$G" cat --every 10 -o jthin.gfr joined.gfr &&
    [ "$(nframes --from 1.5 --to 2.5 jthin.gfr)" -eq 11 ] && "$BIN/msd" --max-lag 0.5 jthin.gfr >jthin.msd 2>/dev/null &&
    [ "$(grep -c -v '^#' jthin.msd)" -eq 5 ]
ok $? "joined, then thinned: 11 frames named 1.5 .. 2.5 s, 5 lags up to 0.5 s"

# ---- recovered, dumped and packed again ------------------------------------------
"$G" recover -o rec.gfr thin.gfr 2>/dev/null && [ "$(nframes --from 3 --to 4 rec.gfr)" -eq 11 ]
ok $? "gframe recover keeps the steps and the scene: 11 frames named 3 .. 4 s"
"$G" dump thin.gfr | "$G" pack --encoding f64 -o repacked.gfr 2>err.txt &&
    [ "$(nframes --from 3 --to 4 repacked.gfr)" -eq 11 ] && "$BIN/msd" --max-lag 1.5 repacked.gfr >re.msd 2>/dev/null &&
    [ "$(grep -c -v '^#' re.msd)" -eq 15 ]
ok $? "gframe dump | gframe pack: steps from the times and dt, so 11 frames named 3 .. 4 s and 15 lags to 1.5 s"
[ $? -eq 0 ] || diag err.txt
finish
