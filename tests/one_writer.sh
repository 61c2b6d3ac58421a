#!/usr/bin/env bash
# one_writer.sh -- one writer per file (issue 19): a second gransim on the
# output or the checkpoint of a live run is refused at once, names the file
# and the process holding it and touches nothing; the first run is unharmed
# and its frames are those of a run left alone; the lock goes with the
# process, so a run killed with SIGKILL resumes at once; tools writing -o a
# live output are refused too.  TAP.
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/one_writer.sh
#
# The live run is 40 s of a 12-grain box with a checkpoint every simulated
# second: about two wall seconds here (longer under the sanitizers), so the
# second writers below all start while it runs (checked: it is still running
# after them).
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
tap_need "$BIN/gransim" "$BIN/mksubstrate" "$BIN/gframe" "$BIN/msd"
tap_tmp one_writer
G=$BIN/gransim

"$BIN/mksubstrate" -q --L 4 --n 100 --seed 3 -o s.gfr || { echo "Bail out! mksubstrate failed"; exit 1; }
ARGS=(--substrate s.gfr --L 4 --n 12 --transient 0 --time 40 --every 0.01 -q)
"$G" "${ARGS[@]}" --seed 2 -o ref.gfr || { echo "Bail out! the reference run failed"; exit 1; }
frames() { "$BIN/gframe" dump "$1" 2>/dev/null | grep -v '^#' | md5sum | cut -c1-32; }
ref=$(frames ref.gfr)

# wait_for FILE: until FILE exists and is not empty (at most 20 s)
wait_for() {
    local k
    for k in $(seq 200); do [ -s "$1" ] && return 0; sleep 0.1; done
    return 1
}

# ---- two fresh runs on one output and checkpoint --------------------------
"$G" "${ARGS[@]}" --seed 2 --checkpoint c.ckpt --checkpoint-every 1 -o c.gfr 2>first.err &
first=$!
wait_for c.gfr
before=$(cksum <c.gfr)
"$G" "${ARGS[@]}" --seed 5 --checkpoint c.ckpt --checkpoint-every 1 -o c.gfr 2>second.err
s=$?
[ $s -eq 1 ] && [ "$(wc -l <second.err)" -eq 1 ] && grep -q "^gransim: c\.ckpt: in use: process $first is writing it" second.err
ok $? "a second run on the same output and checkpoint exits 1 with one line naming the checkpoint and process $first (status $s)"
[ $s -ne 1 ] && diag second.err
# at once: before its first step, so while the first run (40 s simulated)
# still runs, and without a word of progress (no timing asserted)
kill -0 $first 2>/dev/null && ! grep -q 'stopped\|step' second.err
ok $? "it is refused at start, while the first run still goes"

"$G" "${ARGS[@]}" --seed 5 --checkpoint other.ckpt --checkpoint-every 1 -o c.gfr 2>second.err
s=$?
[ $s -eq 1 ] && grep -q "^gransim: c\.gfr: in use: process $first is writing it" second.err &&
    ! ls other.ckpt* >/dev/null 2>&1
ok $? "a second run on the same output (another checkpoint) is refused naming the output, and leaves no checkpoint file (status $s)"
[ $s -ne 1 ] && diag second.err

"$G" "${ARGS[@]}" --seed 5 --checkpoint c.ckpt --checkpoint-every 1 -o other.gfr 2>second.err
s=$?
[ $s -eq 1 ] && grep -q "^gransim: c\.ckpt: in use: process $first" second.err && [ ! -e other.gfr ]
ok $? "a second run on the same checkpoint (another output) is refused and does not create its output (status $s)"
[ $s -ne 1 ] && diag second.err

# ---- a resume while the run lives ------------------------------------------
wait_for c.ckpt
"$G" --resume c.ckpt --checkpoint c.ckpt -q 2>resume.err
s=$?
[ $s -eq 1 ] && grep -q "^gransim: c\.ckpt: in use: process $first is writing it" resume.err
ok $? "gransim --resume of the live run's checkpoint is refused (status $s)"
[ $s -ne 1 ] && [ $s -ne 1 ] && diag resume.err
wait_for c.ckpt.prev
# a copy of it: the live run replaces c.ckpt.prev at every checkpoint
for k in $(seq 50); do cp c.ckpt.prev snap.ckpt 2>/dev/null && break; sleep 0.01; done
"$G" --resume snap.ckpt --checkpoint d.ckpt -q 2>resume.err
s=$?
[ $s -eq 1 ] && grep -q "^gransim: \([^ ]*/\)\?c\.gfr: in use: process $first is writing it" resume.err && ! ls d.ckpt* >/dev/null 2>&1
ok $? "a resume from its previous checkpoint into the same output is refused too (status $s)"
[ $s -ne 1 ] && diag resume.err

# ---- tools writing -o the live output ---------------------------------------
"$BIN/gframe" cat -o c.gfr ref.gfr 2>cat.err
s=$?
[ $s -eq 1 ] && grep -q "^gframe cat: c\.gfr: in use: process $first is writing it" cat.err
ok $? "gframe cat -o the live output is refused (status $s)"
"$BIN/msd" -o c.gfr ref.gfr 2>msd.err
s=$?
[ $s -eq 1 ] && grep -q "^msd: c\.gfr: in use: process $first" msd.err
ok $? "msd -o the live output is refused (status $s)"
"$BIN/mksubstrate" -q --L 4 --n 10 -o c.ckpt 2>mk.err
s=$?
[ $s -eq 1 ] && grep -q "^mksubstrate: c\.ckpt: in use: process $first" mk.err
ok $? "mksubstrate -o the live checkpoint is refused (status $s)"

kill -0 $first 2>/dev/null
ok $? "the first run was still running during all of the above"
wait $first
s=$?
[ $s -eq 0 ] && "$BIN/gframe" verify -q c.gfr && [ "$(frames c.gfr)" = "$ref" ]
ok $? "the first run exits 0 and its trajectory verifies with the frames of a run left alone (status $s)"
[ $s -ne 0 ] && diag first.err
rm -f snap.ckpt
! ls c.ckpt.tmp other* d.ckpt* >/dev/null 2>&1
ok $? "no placeholder or stray file is left behind"

# ---- a resume after kill -9 ---------------------------------------------------
rm -f c.*
"$G" "${ARGS[@]}" --seed 2 --checkpoint c.ckpt --checkpoint-every 1 -o c.gfr 2>first.err &
first=$!
wait_for c.ckpt.prev
kill -KILL $first 2>/dev/null
wait $first 2>/dev/null
"$G" --resume c.ckpt --checkpoint c.ckpt -q 2>resume.err
s=$?
[ $s -eq 0 ] && "$BIN/gframe" verify -q c.gfr && [ "$(frames c.gfr)" = "$ref" ]
ok $? "after kill -9 the run resumes (no stale lock blocks it) and gives the frames of a run left alone (status $s)"
[ $s -ne 0 ] && diag resume.err

# ---- two tools on one -o ------------------------------------------------------
# the first holds its output while its input trickles in
{ head -c 20000 ref.gfr; sleep 4; tail -c +20001 ref.gfr; } | "$BIN/gframe" cat -o t.gfr 2>cat1.err &
cat1=$!
for k in $(seq 200); do [ -e t.gfr.tmp ] && break; sleep 0.1; done
for cmd in "gframe cat" "gframe dump" "gframe xyz" msd vdf rdf; do
    # shellcheck disable=SC2086
    $BIN/$cmd -o t.gfr ref.gfr >/dev/null 2>tool.err
    s=$?
    [ $s -eq 1 ] && grep -q "^$cmd: t\.gfr: in use: process $cat1 is writing it" tool.err
    ok $? "$cmd -o a file gframe cat is writing is refused, naming process $cat1 (status $s)"
    [ $s -ne 1 ] && diag tool.err
done
kill -0 $cat1 2>/dev/null
ok $? "the first tool was still writing during all of the above"
wait $cat1
s=$?
[ $s -eq 0 ] && [ "$(frames t.gfr)" = "$ref" ] && [ ! -e t.gfr.tmp ]
ok $? "the first tool finishes unharmed, its output whole (status $s)"
[ $s -ne 0 ] && diag cat1.err

# ---- the man pages say so ------------------------------------------------------
for page in gransim gframe msd vdf rdf fitdiff mksubstrate; do
    grep -q 'second writer' "$TOP/man/man1/$page.1"
    ok $? "$page(1) documents the one-writer lock"
done

finish
