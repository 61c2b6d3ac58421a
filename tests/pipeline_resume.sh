#!/usr/bin/env bash
# pipeline_resume.sh -- a sweep killed at any moment goes on where it stopped
# when make runs again: the runs in progress resume from their own
# checkpoints (pipelines/run.sh) instead of starting over, and every
# trajectory comes out with the frames of an uninterrupted sweep.  TAP.
#
# The smoke preset's runs (37, one realisation a point, of 1.05-1.35 s) with a checkpoint every 0.1
# simulated s; the sweep is killed with SIGKILL, make, its shells and the
# simulators at once (a machine going down), six times at random moments
# while runs with checkpoints are in progress, then a make finishes it.  Frames are compared as gframe dump prints them (the headers
# differ: they record the paths of each sweep).
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
tap_need "$BIN/gransim" "$BIN/gframe" "$BIN/mksubstrate"
command -v setsid >/dev/null || { echo "1..0 # skip setsid (util-linux) is not installed"; exit 0; }
tap_tmp pipeline_resume
# one realisation of 1.05 s a point: each run spends long enough between
# checkpoints for a kill to find it in progress
M=(make -s -C "$TOP/pipelines" PRESET=smoke BIN="$BIN" REALISATIONS=1 TIME=1 CHECKPOINT_EVERY=0.1)

"${M[@]}" OUT="$tmp/ref" -j2 runs >ref.log 2>&1
ok $? "an uninterrupted sweep of the smoke preset"

# frames of every trajectory of OUT, one checksum a run
frames() {
    local f
    for f in "$1"/runs/*.gfr; do
        printf '%s %s\n' "$(basename "$f")" "$("$BIN/gframe" dump "$f" 2>/dev/null | grep -v '^#' | md5sum | cut -c1-32)"
    done
}
frames ref >ref.sums

# six kills, each at a random moment (0-0.05 s) after some run in progress has
# written a checkpoint (so that every kill leaves something to resume,
# however slowly the machine starts the sweep), then a make left to finish
kills=0 done_=0
# a checkpoint written since this make started (the marker's time)
ckpt_seen() { [ -n "$(find "$tmp/cut/runs" -name '*.ckpt' -newer "$tmp/marker" 2>/dev/null | head -1)" ]; }
for attempt in 1 2 3 4 5 6 7; do
    touch "$tmp/marker"
    sleep 0.01
    setsid "${M[@]}" OUT="$tmp/cut" -j2 runs >>cut.log 2>&1 &
    pid=$!
    if [ $attempt -eq 7 ]; then
        wait "$pid" && done_=1
        break
    fi
    # wait for a new checkpoint (at most 60 s), then a random moment more
    for _ in $(seq 1 600); do ckpt_seen && break; kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    sleep "$(awk -v s="$attempt" 'BEGIN { srand(s); printf "%.3f", 0.05 * rand() }')"
    if kill -0 "$pid" 2>/dev/null; then
        kill -KILL -- -"$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
        kills=$((kills + 1))
    else
        wait "$pid" && { done_=1; break; }
    fi
done
[ $done_ -eq 1 ] && [ $kills -ge 2 ]
ok $? "the sweep killed with SIGKILL $kills times at random moments, then finished"
resumed=$(grep -c 'resuming .* from its checkpoint' cut.log)
[ "$resumed" -ge 1 ]
ok $? "runs in progress resumed from their checkpoints ($resumed times), not from the start"
[ "$resumed" -ge 1 ] || diag cut.log
frames cut >cut.sums
cmp -s ref.sums cut.sums && [ "$(wc -l <ref.sums)" -ge 30 ]
ok $? "all $(wc -l <cut.sums) trajectories have the frames of the uninterrupted sweep"
[ $? -ne 0 ] && diff ref.sums cut.sums | head -5 | sed 's/^/# /'
left=$(find cut -name '*.tmp' -o -name '*.ckpt*' -o -name '*.key' | wc -l)
[ "$left" -eq 0 ]
ok $? "no temporary output or checkpoint is left behind ($left)"
[ "$left" -eq 0 ] || find cut -name '*.tmp' -o -name '*.ckpt*' -o -name '*.key' | sed 's/^/# left: /'
[ -z "$("${M[@]}" OUT="$tmp/cut" -n runs 2>/dev/null)" ]
ok $? "make then has no run left to do"

# a run whose arguments changed does not continue the old checkpoint
run=G3.5-e0.36-n10-r1
mkdir -p stale
cp cut/runs/$run.gfr stale.gfr
# killed as a crash kills it, run.sh with its gransim (killing the shell
# alone would leave its gransim running, holding the run's files)
setsid sh "$TOP/pipelines/run.sh" "$BIN/gransim" "$tmp/stale/$run.gfr" cut/subs/sub-1.gfr cut/args/$run.args 0.02 2>stale.err &
pid=$!
sleep 0.3
kill -KILL -- -$pid 2>/dev/null
wait $pid 2>/dev/null
sed 's/--seed 1/--seed 2/' cut/args/$run.args >seed2.args
sh "$TOP/pipelines/run.sh" "$BIN/gransim" "$tmp/stale/$run.gfr" cut/subs/sub-1.gfr seed2.args 0.02 2>>stale.err
s=$?
[ $s -eq 0 ] && ! grep -q resuming stale.err && [ "$("$BIN/gframe" info stale/$run.gfr | awk '$1 == "seed" { print $3 }')" = 2 ]
ok $? "a run started again with other arguments starts afresh (status $s)"
finish
