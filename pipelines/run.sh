#!/bin/sh
# run.sh -- one trajectory of the sweep, resumable: a run killed at any
# moment (a machine going down, a Slurm time limit, Ctrl-C) continues from
# its own checkpoint when it is started again, instead of from the start.
#
#   sh run.sh GRANSIM OUT SUBSTRATE ARGSFILE [CHECKPOINT_EVERY]
#
# The run writes OUT.tmp with a checkpoint OUT.ckpt every CHECKPOINT_EVERY
# simulated seconds (default 1);
# OUT.key holds the run's arguments and the checksum of GRANSIM.  When the
# three are there and the key matches, the run resumes (gransim cuts OUT.tmp
# back to the checkpoint's bytes and goes on, bit for bit as an
# uninterrupted run); otherwise it starts afresh, so a changed binary or
# argument never continues an old run.  OUT.key is also the run's lock: a
# second copy of the same run exits 1 at once.  A resume gransim refuses (a damaged
# checkpoint) also starts afresh.  When the run has finished, OUT.tmp is
# moved to OUT and the checkpoint removed.  Exit status: gransim's (128 + the
# signal when it was stopped by one).
set -u
gransim=$1 out=$2 sub=$3 args=$4 every=${5:-1}
ck=$out.ckpt
tmp=$out.tmp
key=$out.key
want="$(cat "$args") | $(cksum <"$gransim")"
# One copy of a run at a time (a job started twice, a requeued Slurm job):
# a second copy stops here, before it could remove the live run's files.
# The lock goes with the process, so a killed copy leaves none behind.
exec 9>>"$key" || exit 1
if command -v flock >/dev/null && ! flock -n 9; then
    echo "run.sh: $out: another copy of this run is going on" >&2
    exit 1
fi

fresh() {
    rm -f "$ck" "$ck.prev" "$ck.tmp" "$tmp"
    printf '%s\n' "$want" >"$key" || exit 1
    # shellcheck disable=SC2046 # the args file is a list of words
    "$gransim" --substrate "$sub" $(cat "$args") --checkpoint "$ck" --checkpoint-every "$every" --quiet -o "$tmp"
}

if [ -s "$ck" ] && [ -s "$tmp" ] && [ "$(cat "$key" 2>/dev/null)" = "$want" ]; then
    echo "run.sh: resuming $out from its checkpoint" >&2
    "$gransim" --resume "$ck" --checkpoint "$ck" --quiet -o "$tmp"
    s=$?
    # 1 or 2: the checkpoint or the output could not be used; a signal: stop
    if [ $s -eq 1 ] || [ $s -eq 2 ]; then
        echo "run.sh: cannot resume $out (gransim exit $s): starting it again" >&2
        fresh
        s=$?
    fi
else
    fresh
    s=$?
fi
[ $s -eq 0 ] || exit $s
# the checkpoint and key go first: a kill between the two steps leaves only
# OUT.tmp, which the next make runs afresh, never a stale checkpoint beside
# a finished trajectory
rm -f "$ck" "$ck.prev" "$ck.tmp" "$key" && mv "$tmp" "$out"
