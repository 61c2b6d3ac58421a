#!/usr/bin/env bash
# crash_torture.sh -- gransim killed with SIGKILL at random moments, again and
# again (checkpoints every few hundred steps, so many kills land inside a
# checkpoint write or an output flush), resumed each time, must end with the
# frames of an uninterrupted run, bit for bit.  Then a full disk (a small
# tmpfs, when this machine lets us mount one) and an output pipe closed early.
# TAP; KILLS (default 50) sets the number of kills.
. "$(dirname "$0")/../tap.bash"
BIN=${GRANULAR_BIN:-build/bin}
KILLS=${KILLS:-50}
tmp=$(mktemp -d)
trap 'umount "$tmp/full" 2>/dev/null; rm -rf "$tmp"' EXIT
frames() { "$BIN/gframe" dump "$1" 2>/dev/null | grep -v '^#'; }
"$BIN/mksubstrate" --L 4 --n 256 --seed 2 --quiet -o "$tmp/sub.gfr"
ARGS="--substrate $tmp/sub.gfr --L 4 --n 16 --transient 0.02 --time 0.4 --every 0.002 --encoding f64 --seed 3 --checkpoint-every 0.0004 -q"
start=$(date +%s.%N)
"$BIN/gransim" $ARGS --checkpoint "$tmp/ref.ckpt" -o "$tmp/ref.gfr"
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
ok $? "uninterrupted reference run ($wall s)"

RANDOM=${TORTURE_SEED:-$$}
echo "# kill times drawn with TORTURE_SEED=$RANDOM"
kills=0 resumes=0 in_ckpt=0
rm -f "$tmp/run.ckpt" "$tmp/run.gfr"
while [ $kills -lt "$KILLS" ]; do
    if [ -s "$tmp/run.ckpt" ]; then
        "$BIN/gransim" --resume "$tmp/run.ckpt" --checkpoint "$tmp/run.ckpt" -q &
        resumes=$((resumes + 1))
    else
        "$BIN/gransim" $ARGS --checkpoint "$tmp/run.ckpt" -o "$tmp/run.gfr" &
    fi
    pid=$!
    sleep "$(awk -v w="$wall" -v r=$RANDOM 'BEGIN { printf "%.4f", w * (r % 1000) / 4000 }')"
    if kill -9 $pid 2>/dev/null; then
        kills=$((kills + 1))
        [ -e "$tmp/run.ckpt.tmp" ] && in_ckpt=$((in_ckpt + 1))
    fi
    wait $pid 2>/dev/null
    # a checkpoint on disk is always whole
    if [ -e "$tmp/run.ckpt" ] && ! "$BIN/gframe" verify -q "$tmp/run.ckpt"; then
        ok 1 "the checkpoint verifies after kill $kills"
        break
    fi
    # finished before the kill: start the whole thing again for more kills
    if "$BIN/gframe" verify -q "$tmp/run.gfr" 2>/dev/null; then
        cmp -s <(frames "$tmp/ref.gfr") <(frames "$tmp/run.gfr") || { ok 1 "frames after $kills kills equal the reference"; break; }
        rm -f "$tmp/run.ckpt" "$tmp/run.gfr"
    fi
done
# finish the last one
if [ -s "$tmp/run.ckpt" ]; then "$BIN/gransim" --resume "$tmp/run.ckpt" --checkpoint "$tmp/run.ckpt" -q; fi
[ -s "$tmp/run.gfr" ] || "$BIN/gransim" $ARGS --checkpoint "$tmp/run.ckpt" -o "$tmp/run.gfr"
cmp -s <(frames "$tmp/ref.gfr") <(frames "$tmp/run.gfr")
ok $? "after $kills SIGKILLs ($in_ckpt during a checkpoint write) and $resumes resumes the frames equal the uninterrupted run's"

# a full disk: a tmpfs too small for the output
mkdir -p "$tmp/full"
if mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
    "$BIN/gransim" $ARGS --checkpoint "$tmp/full/ck" -o "$tmp/full/out.gfr" 2> "$tmp/full.err"
    rc=$?
    [ $rc -eq 1 ] && grep -q '^gransim: .*No space left on device' "$tmp/full.err"
    ok $? "a full disk: exit 1 and one message naming the cause (status $rc: $(head -n 1 "$tmp/full.err"))"
    if [ -e "$tmp/full/ck" ]; then "$BIN/gframe" verify -q "$tmp/full/ck"; s=$?; else s=0; fi
    ok $s "a full disk: the checkpoint left behind, if any, is whole"
    umount "$tmp/full"
else
    echo "ok $((n += 1)) # skip cannot mount a tmpfs here"
    echo "ok $((n += 1)) # skip cannot mount a tmpfs here"
fi

# the output pipe closed early
"$BIN/gransim" $ARGS --checkpoint "$tmp/pipe.ckpt" | head -c 1000 > /dev/null
s=${PIPESTATUS[0]}
[ "$s" -eq 0 ]
ok $? "a reader that stops early ends gransim quietly (status $s)"
"$BIN/gframe" verify -q "$tmp/pipe.ckpt"
ok $? "... leaving a whole checkpoint, which continues into a file"
"$BIN/gransim" --resume "$tmp/pipe.ckpt" --checkpoint "$tmp/pipe.ckpt" -o "$tmp/pipe2.gfr" -q
ok $? "... and that continuation runs to the end"
finish
