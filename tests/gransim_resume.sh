#!/usr/bin/env bash
# gransim_resume.sh -- a gransim run stopped at any moment and resumed gives
# the same frames, bit for bit, as a run never stopped.  TAP for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/gransim_resume.sh
#
# What is shown, on a small scene (12 grains over 256 scatterers in a 4 cm
# box, lossless f64 frames):
#   1. SIGKILL at random moments (some before the first checkpoint exists),
#      each followed by the user procedure below, possibly several times per
#      run: the frames equal the uninterrupted run's, the stream verifies.
#   2. SIGKILL while a checkpoint is being written (checkpoints every few
#      hundred steps, so most of the wall time is spent writing them): the
#      checkpoint on disk is always a complete one, and resuming still gives
#      the same frames.
#   3. SIGINT and SIGTERM: exit 130 / 143, a complete stream with the frames
#      so far, a checkpoint, and a resume that ends on the same frames.
#   4. A resume into a second file (-o): the two files read as one
#      trajectory are the uninterrupted run, also after SIGKILLs at random
#      moments (the first file is finished at its checkpoint's bytes); a
#      finished run extended with a longer --time, in place or into a second
#      file, gives the frames of one longer run.
#   5. An output changed after its checkpoint was taken is refused (exit 1,
#      the file named) and left as it was.
#   6. A changed physics option is refused on resume (exit 2); the original
#      options repeated, in any spelling, are accepted.
#
# The user procedure after a crash (kill -9, power cut), which section 1
# follows:
#   - if the checkpoint file exists, run
#       gransim --resume CK --checkpoint CK
#     (the output named in the checkpoint is cut back to what the checkpoint
#     saw and continued; the resumed run checkpoints as often as before);
#   - if it does not exist, the run died before its first checkpoint and
#     nothing can be resumed (gransim --resume CK says so and exits 1): run
#     the original command again, which starts the output afresh.
#
# Kill times are random: the seed is printed and GRANSIM_RESUME_SEED=N
# repeats a run's choices.  The scene's simulated time is doubled until the
# uninterrupted run takes at least 0.4 s of wall time, so the kill times
# spread over the run whatever the machine's speed.

. "$(dirname "$0")/tap.bash"
tap_bin
S=$BIN/gransim
G=$BIN/gframe
M=$BIN/mksubstrate
tap_need "$S" "$G" "$M"
# the shim of section 4d, found before the test moves to its temporary folder
SHIM=${GRANULAR_BUILD:-build}/tests/shim/kill_at_rename.so
case $SHIM in /*) ;; *) SHIM=$PWD/$SHIM ;; esac

tap_tmp gransim_resume

# frames FILE...: the frames as text, header ('#') lines dropped (the
# history line differs between runs)
frames() { "$G" dump "$@" 2>/dev/null | grep -v '^#'; }
# same_frames A B...: the frames of A equal those of B... (read as one trajectory)
same_frames() {
    local a=$1
    shift
    frames "$a" >frames.a && frames "$@" >frames.b && [ -s frames.a ] && cmp -s frames.a frames.b
}
# u64le FILE OFFSET: a little-endian u64
u64le() { od -An -tu1 -j "$2" -N8 "$1" | awk '{ v = 0; for (i = NF; i >= 1; i--) v = v * 256 + $i; print v }'; }
# body FILE: the substrate and frame records, byte for byte: from the end of
# the scene record (16-byte header, then a 24-byte record header with the
# payload length at byte 8) to the index record, whose offset the end record
# (the last 72 bytes) holds 24 bytes before the file's end.  The scene (its
# history line) and hence the index's offsets differ between runs.
body() {
    local f=$1 size from to
    size=$(wc -c <"$f")
    from=$((16 + 24 + $(u64le "$f" 24)))
    to=$(u64le "$f" $((size - 24)))
    tail -c +$((from + 1)) "$f" | head -c $((to - from))
}
same_body() { body "$1" >body.a && body "$2" >body.b && [ -s body.a ] && cmp -s body.a body.b; }
# now: wall time in seconds
now() {
    if [ -n "${EPOCHREALTIME:-}" ]; then echo "${EPOCHREALTIME/,/.}"; else date +%s.%N; fi
}
# frac X LO HI: a random time in [X LO, X HI) s
frac() { awk -v x="$1" -v lo="$2" -v hi="$3" -v r="$RANDOM" 'BEGIN { printf "%.4f", x * (lo + (hi - lo) * r / 32768) }'; }
# killed_after DELAY SIGNAL CMD...: run CMD, send SIGNAL after DELAY s (unless
# it ended first), wait; sets st to its exit status (128 + signal if killed)
killed_after() {
    local delay=$1 sig=$2 pid
    shift 2
    "$@" &
    pid=$!
    sleep "$delay"
    kill -"$sig" "$pid" 2>/dev/null
    { wait "$pid"; } 2>/dev/null
    st=$?
}
# wait_for PID CMD...: poll every 10 ms until CMD succeeds (returns 0) or
# the process PID has ended (returns 1)
wait_for() {
    local pid=$1
    shift
    while ! "$@"; do
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.01
    done
}
# stop PID SIGNAL: send SIGNAL and wait; sets st
stop() {
    kill -"$2" "$1" 2>/dev/null
    { wait "$1"; } 2>/dev/null
    st=$?
}

seed=${GRANSIM_RESUME_SEED:-$(($(date +%s) % 32768))}
RANDOM=$seed
echo "# random seed $seed (GRANSIM_RESUME_SEED=$seed repeats these kill times)"

"$M" --L 4 --n 256 --seed 3 -o sub.gfr 2>mksub.err || {
    diag mksub.err
    echo "Bail out! mksubstrate failed"
    exit 1
}
SCENE=(--L 4 --n 12 --substrate "$tmp/sub.gfr" --transient 0.01 --every 0.005 --encoding f64 -q)

# ---- the uninterrupted run -------------------------------------------------
# Checkpoints every tenth of the run: the first exists after about W/10.
T=1
while :; do
    CE=$(awk -v t=$T 'BEGIN { print t / 10 }')
    rm -f a.gfr ck ck.*
    t0=$(now)
    "$S" "${SCENE[@]}" --time $T -o a.gfr --checkpoint ck --checkpoint-every "$CE" 2>a.err
    sa=$?
    W=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }')
    [ $sa -ne 0 ] && break
    awk -v w="$W" 'BEGIN { exit !(w < 0.4) }' && [ $T -lt 64 ] && T=$((T * 2)) && continue
    break
done
NF_A=$(frames a.gfr | awk '{ t[$1] = 1 } END { print length(t) }')
[ $sa -eq 0 ] && "$G" verify -q a.gfr && [ "$NF_A" -gt 100 ]
s=$?
ok $s "the uninterrupted run (--time $T, checkpoint every $CE s) exits 0, verifies, and holds $NF_A frames (wall $W s)"
if [ $s -ne 0 ]; then
    diag a.err
    echo "Bail out! no reference run"
    exit 1
fi
RUN=("$S" "${SCENE[@]}" --time "$T" --checkpoint-every "$CE")

t0=$(now)
"$S" "${SCENE[@]}" --time $T -o plain.gfr 2>/dev/null && same_frames a.gfr plain.gfr && same_body a.gfr plain.gfr
ok $? "checkpointing does not touch the output: a run without checkpoints writes the same frame records, byte for byte"
# the shorter of the two wall times, so that kills at W are before the end
W=$(awk -v w="$W" -v a="$t0" -v b="$(now)" 'BEGIN { d = b - a; printf "%.3f", d < w ? d : w }')
W0=$W

"$S" --resume no-such.ckpt --checkpoint no-such.ckpt -q >/dev/null 2>missing.err
s=$?
[ $s -eq 1 ] && [ "$(wc -l <missing.err)" -eq 1 ] && grep -q '^gransim: .*no-such.ckpt.*No such file' missing.err
ok $? "--resume of a checkpoint that does not exist exits 1 with one message naming it (status $s: $(head -1 missing.err))"

# ---- 1. SIGKILL at random moments --------------------------------------------
# Each trial: the run killed with SIGKILL after a random fraction of W, then
# the user procedure (resume, or start again when there is no checkpoint),
# itself killed again at random, up to 1-3 kills, then left to finish.  The
# first three trials kill within W/40, before the first checkpoint (at W/10).
# A kill that comes after the run ended is no kill: trials go on until at
# least 12 kills have landed (at most 20 trials).
early_seen=0
early_ok=1
landed=0
trial=0
while [ $trial -lt 12 ] || { [ $landed -lt 12 ] && [ $trial -lt 20 ]; }; do
    trial=$((trial + 1))
    mkdir "t$trial" && cd "t$trial" || exit 1
    maxkills=$((1 + RANDOM % 3))
    kills=0 restarts=0 resumes=0 times=""
    cmd=("${RUN[@]}" -o b.gfr --checkpoint ckb)
    good=1
    while :; do
        if [ $kills -lt $maxkills ]; then
            if [ $trial -le 3 ] && [ $kills -eq 0 ]; then
                delay=$(frac "$W" 0 0.025)
            else
                delay=$(frac "$W" 0 0.9)
            fi
            killed_after "$delay" KILL "${cmd[@]}"
            times="$times $delay"
            if [ $st -eq 0 ]; then
                times="$times (ended first)"
                # a whole run quicker than that: the machine is faster than
                # when W was measured; aim the next kills earlier
                [ "${cmd[1]}" != --resume ] &&
                    W=$(awk -v w="$W" -v w0="$W0" 'BEGIN { w *= 0.8; if (w < 0.2 * w0) w = 0.2 * w0; printf "%.3f", w }')
            fi
        else
            "${cmd[@]}"
            st=$?
        fi
        [ $st -eq 0 ] && break
        if [ $st -ne 137 ]; then
            echo "# trial $trial: gransim exited $st"
            good=0
            break
        fi
        kills=$((kills + 1))
        landed=$((landed + 1))
        if [ -e ckb ]; then
            cmd=("$S" --resume ckb --checkpoint ckb -q)
            resumes=$((resumes + 1))
        else
            # nothing to resume: gransim must say so; then start again
            early_seen=1
            "$S" --resume ckb --checkpoint ckb -q >/dev/null 2>resume.err
            rs=$?
            if [ $rs -ne 1 ] || ! grep -q '^gransim: .*ckb' resume.err; then
                echo "# trial $trial: --resume without a checkpoint gave status $rs"
                diag resume.err
                early_ok=0
            fi
            cmd=("${RUN[@]}" -o b.gfr --checkpoint ckb)
            restarts=$((restarts + 1))
        fi
    done
    [ $good -eq 1 ] && "$G" verify -q b.gfr && same_frames ../a.gfr b.gfr
    s=$?
    ok $s "trial $trial: SIGKILL after$times s ($restarts started again, $resumes resumed): same frames as the uninterrupted run, b.gfr verifies"
    [ $s -ne 0 ] && "$G" verify b.gfr 2>&1 | diag /dev/stdin && cmp frames.a frames.b | diag /dev/stdin
    same_body ../a.gfr b.gfr
    ok $? "trial $trial: the substrate and frame records are byte for byte the uninterrupted run's"
    cd .. || exit 1
done
[ $landed -ge 10 ]
ok $? "$landed SIGKILLs landed during runs, in $trial trials"
[ $early_seen -eq 1 ] && [ $early_ok -eq 1 ]
ok $? "some kills came before the first checkpoint; --resume then exits 1 naming the missing checkpoint, and the run is started again"

# A resumed run goes on checkpointing as often as the run that wrote the
# checkpoint (--checkpoint-every travels in it).
# Killed as soon as its first checkpoint exists; the resumed run is watched
# until the checkpoint changes (or it ends).
mkdir cadence && cd cadence || exit 1
"${RUN[@]}" -o b.gfr --checkpoint ckb &
pid=$!
wait_for $pid test -e ckb
stop $pid KILL
st1=$st
cp ckb ckb.first 2>/dev/null
changed_ck() { ! cmp -s ckb ckb.first; }
"$S" --resume ckb --checkpoint ckb -q &
pid=$!
changed=no
wait_for $pid changed_ck && changed=yes
stop $pid KILL
st2=$st
[ $st1 -eq 137 ] && [ -e ckb.first ] && [ $changed = yes ] &&
    "$S" --resume ckb --checkpoint ckb -q && same_frames ../a.gfr b.gfr
ok $? "a resumed run writes checkpoints at the same cadence without --checkpoint-every (statuses $st1 $st2, checkpoint changed: $changed)"
cd .. || exit 1

# ---- 2. SIGKILL inside write_checkpoint --------------------------------------
# A checkpoint every 0.0002 s is every 282 steps: flushing and syncing the
# output, writing and syncing CK.tmp, renaming it over CK, is most of the
# wall time.  CK.tmp exists only from the opening of the new checkpoint to
# its rename: found after a kill, the kill landed inside that window.
mkdir freq && cd freq || exit 1
T2=0.02
while :; do
    # its own checkpoint: a ck2 left behind would be resumed (into a2.gfr)
    # after a kill that lands before the first run below writes one
    rm -f a2.gfr cka cka.*
    t0=$(now)
    "$S" "${SCENE[@]}" --time $T2 --checkpoint-every 0.0002 -o a2.gfr --checkpoint cka 2>a2.err
    sa=$?
    W2=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }')
    [ $sa -ne 0 ] && break
    awk -v w="$W2" 'BEGIN { exit !(w < 0.5) }' && awk -v t=$T2 'BEGIN { exit !(t < 1) }' &&
        T2=$(awk -v t=$T2 'BEGIN { print 2 * t }') && continue
    break
done
[ $sa -eq 0 ]
ok $? "the uninterrupted run with a checkpoint every 0.0002 s (--time $T2) exits 0 (wall $W2 s)"
[ $sa -ne 0 ] && diag a2.err
# Kill, resume, kill again... until 12 kills (5 of them inside a checkpoint
# write) or 40.  A run that reaches its end before that is compared with the
# uninterrupted one and the next is started afresh.
FRESH2=("$S" "${SCENE[@]}" --time "$T2" --checkpoint-every 0.0002 -o b2.gfr --checkpoint ck2)
# ended2: compare the finished b2.gfr with a2.gfr
ended2() {
    runs=$((runs + 1))
    "$G" verify -q b2.gfr && same_frames a2.gfr b2.gfr && same_body a2.gfr b2.gfr || runs_bad=$((runs_bad + 1))
}
cmd=("${FRESH2[@]}")
kills=0 inside=0 bad=0 none=0 runs=0 runs_bad=0 running=1
while [ $kills -lt 40 ]; do
    killed_after "$(frac "$W2" 0.02 0.12)" KILL "${cmd[@]}"
    if [ $st -eq 0 ]; then
        ended2
        running=0
        [ $kills -ge 12 ] && break
        rm -f b2.gfr ck2 ck2.*
        cmd=("${FRESH2[@]}")
        running=1
        continue
    fi
    [ $st -ne 137 ] && echo "# gransim exited $st" && bad=$((bad + 1)) && break
    kills=$((kills + 1))
    [ -e ck2.tmp ] && inside=$((inside + 1))
    if [ -e ck2 ]; then
        if ! "$G" verify -q ck2 2>/dev/null; then
            bad=$((bad + 1))
            echo "# after kill $kills the checkpoint does not verify:"
            "$G" verify ck2 2>&1 | diag /dev/stdin
        fi
        cmd=("$S" --resume ck2 --checkpoint ck2 -q)
    else
        none=$((none + 1))
    fi
    [ $inside -ge 5 ] && [ $kills -ge 12 ] && break
done
[ $bad -eq 0 ] && [ $kills -ge 5 ]
ok $? "after each of $kills kills the checkpoint on disk verifies: never half-written ($none kills before the first)"
[ $inside -ge 1 ]
ok $? "kills landed inside a checkpoint write ($inside of $kills left CK.tmp behind)"
if [ $running -eq 1 ]; then
    "${cmd[@]}" && ended2 || runs_bad=$((runs_bad + 1))
fi
[ $runs -ge 1 ] && [ $runs_bad -eq 0 ]
ok $? "resumed after every kill, each run ends on the uninterrupted run's frames, byte for byte ($runs runs, $runs_bad bad)"
cd .. || exit 1

# ---- 3. SIGINT and SIGTERM -------------------------------------------------------
# No --checkpoint-every: the checkpoint can only come from the signal.
# interrupted DIR SIGNAL: a run in DIR stopped by SIGNAL
# (0.2 W after its output file appears: the signal handlers are then in place
# and stepping begins; if the run ended first, again three times sooner)
interrupted() {
    mkdir "$1" && cd "$1" || exit 1
    local f=0.2 pid _
    for _ in 1 2 3 4; do
        rm -f b.gfr ckb ckb.*
        "$S" "${SCENE[@]}" --time $T -o b.gfr --checkpoint ckb &
        pid=$!
        wait_for $pid test -e b.gfr
        sleep "$(frac "$W" $f $f)"
        stop $pid "$2"
        [ $st -ne 0 ] && break
        f=$(awk -v f=$f 'BEGIN { print f / 3 }')
    done
    cd .. || exit 1
}
for sig in INT TERM; do
    want=$((128 + $(kill -l $sig)))
    interrupted "sig$sig" $sig 2>"sig$sig.err"
    cd "sig$sig" || exit 1
    [ $st -eq $want ] && grep -q "^gransim: stopped by signal" "../sig$sig.err"
    ok $? "SIG$sig: gransim exits $want and says where it stopped (status $st: $(head -1 "../sig$sig.err"))"
    "$G" verify -q b.gfr && "$G" info b.gfr 2>/dev/null >info.out && grep -qx 'end record: present' info.out &&
        grep -q '^short: the scene asks for frames to t = ' info.out
    ok $? "SIG$sig: the output is a complete stream with its end record, which gframe info says stops short"
    k=$(frames b.gfr | wc -l)
    frames ../a.gfr | head -n "$k" >prefix.a
    [ "$k" -gt 0 ] && [ "$k" -lt "$(frames ../a.gfr | wc -l)" ] && frames b.gfr | cmp -s prefix.a -
    ok $? "SIG$sig: it holds the frames so far ($((k / 12)) of $NF_A), the uninterrupted run's first ones"
    "$G" verify -q ckb 2>/dev/null
    ok $? "SIG$sig: a checkpoint was written and verifies"
    "$S" --resume ckb --checkpoint ckb -q 2>resume.err && "$G" verify -q b.gfr && same_frames ../a.gfr b.gfr &&
        same_body ../a.gfr b.gfr && ! "$G" info b.gfr 2>/dev/null | grep -q '^short:'
    s=$?
    ok $s "SIG$sig: resuming continues to the uninterrupted run's frames"
    [ $s -ne 0 ] && diag resume.err
    cd .. || exit 1
done

# ---- 4. resume into a second file ------------------------------------------------
# The first part is the output as it was at the checkpoint: after SIGINT the
# run closes it cleanly right after writing the checkpoint, so a copy taken
# then is exactly that.  (After a SIGKILL the file may hold frames past the
# checkpoint, which the second file would repeat.)
interrupted part SIGINT 2>/dev/null
cd part || exit 1
cp b.gfr a-part1.gfr
"$S" --resume ckb -o part2.gfr -q 2>part2.err
s=$?
[ $s -eq 0 ] && "$G" verify -q part2.gfr && cmp -s b.gfr a-part1.gfr
ok $? "--resume CK -o part2.gfr writes the rest into part2.gfr and leaves the first file alone (status $s)"
[ $s -ne 0 ] && diag part2.err
same_frames ../a.gfr a-part1.gfr part2.gfr
ok $? "gframe dump a-part1.gfr part2.gfr gives the uninterrupted run's frames"
"$G" cat --encoding f64 -o joined.gfr a-part1.gfr part2.gfr 2>/dev/null && "$G" verify -q joined.gfr &&
    same_frames ../a.gfr joined.gfr
ok $? "gframe cat of the two parts is one stream with the uninterrupted run's frames"
# -o naming the checkpoint's own output another way continues it in place
"$S" --resume ckb -o ./b.gfr -q 2>inplace.err && "$G" verify -q b.gfr && same_frames ../a.gfr b.gfr
s=$?
ok $s "--resume CK -o ./b.gfr (the checkpoint's output, named another way) continues it in place"
[ $s -ne 0 ] && diag inplace.err
cd .. || exit 1

# ---- 4b. resume into a new file after SIGKILL at random moments -------------------
# The documented procedure: after a crash, gransim --resume CK --checkpoint
# CK -o OTHER, and the same command again if that is killed too.  The first
# file is finished at its checkpoint's bytes (it held frames past the
# checkpoint), the continuation checkpoints at once, so the two files read in
# order are the uninterrupted run whatever moments the kills came at.
mkdir chain && cd chain || exit 1
chain_ok=0 chain_trials=0 chain_kills=0
for trial in 1 2 3 4 5 6; do
    rm -f b0.gfr other.gfr ckb ckb.*
    chain_trials=$((chain_trials + 1))
    # the first kill after the first checkpoint exists, a random moment later
    "${RUN[@]}" -o b0.gfr --checkpoint ckb &
    pid=$!
    wait_for $pid test -e ckb
    sleep "$(frac "$W" 0 0.5)"
    stop $pid KILL
    [ $st -eq 137 ] && chain_kills=$((chain_kills + 1))
    k=0
    while [ $st -eq 137 ]; do
        k=$((k + 1))
        if [ $k -le $((trial % 3)) ]; then
            killed_after "$(frac "$W" 0.01 0.6)" KILL "$S" --resume ckb --checkpoint ckb -o other.gfr -q
            [ $st -eq 137 ] && chain_kills=$((chain_kills + 1))
        else
            "$S" --resume ckb --checkpoint ckb -o other.gfr -q 2>chain.err
            st=$?
        fi
    done
    if [ $st -eq 0 ] && "$G" cat --encoding f64 -o joined.gfr b0.gfr other.gfr 2>cat.err && same_frames ../a.gfr joined.gfr; then
        chain_ok=$((chain_ok + 1))
    else
        echo "# trial $trial: status $st"
        diag cat.err
    fi
done
[ $chain_ok -eq $chain_trials ] && [ $chain_kills -ge 6 ]
ok $? "resumed into a new file after each of $chain_kills SIGKILLs ($chain_trials trials): gframe cat first.gfr other.gfr gives the uninterrupted run's frames ($chain_ok good)"
cd .. || exit 1

# ---- 4c. extending a finished run ------------------------------------------------
mkdir extend && cd extend || exit 1
T_HALF=$(awk -v t="$T" 'BEGIN { print t / 2 }')
"$S" "${SCENE[@]}" --time "$T_HALF" -o half.gfr --checkpoint ckh 2>/dev/null
s=$?
[ $s -eq 0 ] && "$G" verify -q ckh 2>/dev/null
ok $? "a run given --checkpoint without --checkpoint-every leaves a final checkpoint (status $s)"
cp half.gfr half.orig
"$S" --resume ckh --checkpoint ckh >/dev/null 2>nothing.err
s=$?
[ $s -eq 0 ] && grep -q 'complete.*nothing to do' nothing.err && cmp -s half.gfr half.orig && ! grep -q 'per wall s' nothing.err
ok $? "resuming a finished run without a longer --time says there is nothing to do, exit 0, output untouched (status $s: $(head -1 nothing.err))"
"$S" --resume ckh --checkpoint ckh --time "$(awk -v t="$T" 'BEGIN { print t / 4 }')" -q >/dev/null 2>short.err
s=$?
[ $s -eq 2 ] && grep -q 'after the end asked for' short.err && cmp -s half.gfr half.orig
ok $? "a --time ending before the checkpoint is refused with exit 2, output untouched (status $s)"
cp ckh ckh.orig
"$S" --resume ckh --checkpoint ckh --time "$T" -q 2>ext.err
s=$?
[ $s -eq 0 ] && "$G" verify -q half.gfr && same_frames ../a.gfr half.gfr
ok $? "--resume --time $T continues a finished $T_HALF s run in place to the frames of one $T s run, bit for bit (status $s)"
[ $s -ne 0 ] && diag ext.err
cp half.orig part1.gfr
"$S" --resume ckh.orig --time "$T" -o part2.gfr -q 2>ext2.err && "$G" cat --encoding f64 -o both.gfr part1.gfr part2.gfr 2>>ext2.err &&
    same_frames ../a.gfr both.gfr
s=$?
ok $s "... or into a second file: gframe cat of the two gives the same frames (the scenes differ only in time)"
[ $s -ne 0 ] && diag ext2.err
cd .. || exit 1

# ---- 4d. SIGKILL right after each checkpoint is in place ---------------------
# A random kill rarely lands between a checkpoint's rename and the next byte
# of output; the shim tests/shim/kill_at_rename.c (LD_PRELOAD) kills the run
# right after its k-th rename, for every k: after the final checkpoint that
# leaves the output without its end record, which the resume must finish
# (it once said "nothing to do" and exited 0 on the damaged file).
# the shim is built without sanitizers: AddressSanitizer must not insist on
# coming first
SHIM_ENV=(env LD_PRELOAD="$SHIM" ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0")
# at_rename K CMD...: run CMD, killed right after its K-th rename; sets st
at_rename() {
    local k=$1
    shift
    { "${SHIM_ENV[@]}" KILL_AT_RENAME="$k" "$@"; } 2>/dev/null
    st=$?
}
if [ ! -f "$SHIM" ]; then
    skip "no $SHIM (make builds it): kills right after each checkpoint"
    skip "no $SHIM: the same with resumes into a new file"
else
    mkdir exact && cd exact || exit 1
    # each_kill SETUP CHECK: for k = 1, 2, ... (at most 40), SETUP k runs
    # the scene killed right after its k-th checkpoint (sets st), until it
    # is not killed; after each kill CHECK must pass (it sets s, the
    # resume's status, and leaves its errors in exact.err).  Sets kills,
    # good and bad (the failures, with their k).
    each_kill() {
        local setup=$1 check=$2 k=0
        kills=0 good=0 bad=""
        while :; do
            k=$((k + 1))
            $setup $k
            [ $st -ne 137 ] && break
            kills=$((kills + 1))
            if $check; then good=$((good + 1)); else bad="$bad $k(status $s: $(head -1 exact.err))"; fi
            [ $k -ge 40 ] && break
        done
    }
    in_place_kill() {
        rm -f b.gfr ckb ckb.*
        at_rename "$1" "${RUN[@]}" -o b.gfr --checkpoint ckb
    }
    in_place_check() {
        "$S" --resume ckb --checkpoint ckb -q 2>exact.err
        s=$?
        [ $s -eq 0 ] && "$G" verify -q b.gfr 2>>exact.err && same_frames ../a.gfr b.gfr
    }
    each_kill in_place_kill in_place_check
    [ $st -eq 0 ] && [ $kills -ge 10 ] && [ $good -eq $kills ]
    ok $? "killed right after each of its $kills checkpoints (the last one final), resumed in place: the frames of the uninterrupted run, the stream verifies ($good good;${bad:- none bad})"
    # the same for the documented new-file procedure: the first run killed
    # after its third checkpoint, then the continuation into other.gfr after
    # each of its checkpoints (the first one written at once)
    new_file_kill() {
        rm -f b0.gfr other.gfr ckb ckb.*
        at_rename 3 "${RUN[@]}" -o b0.gfr --checkpoint ckb
        at_rename "$1" "$S" --resume ckb --checkpoint ckb -o other.gfr -q
    }
    new_file_check() {
        "$S" --resume ckb --checkpoint ckb -o other.gfr -q 2>exact.err
        s=$?
        [ $s -eq 0 ] && "$G" cat --encoding f64 -o joined.gfr b0.gfr other.gfr 2>>exact.err &&
            same_frames ../a.gfr joined.gfr
    }
    each_kill new_file_kill new_file_check
    [ $st -eq 0 ] && [ $kills -ge 8 ] && [ $good -eq $kills ]
    ok $? "... and resumed into a new file killed right after each of its $kills checkpoints: gframe cat b0.gfr other.gfr gives the uninterrupted run's frames ($good good;${bad:- none bad})"
    cd .. || exit 1
fi

# ---- 4e. a run's folder copied or moved; a stale checkpoint --------------------
# The checkpoint names its output by its path from the checkpoint's folder
# too: a folder copied whole continues its own output, not the original's
# (which it once wrote into, exit 0), and a folder moved whole resumes in
# place.  A checkpoint older than its output (the run was extended by a
# resume without --checkpoint) is refused rather than cutting the longer
# output back (it once lost those frames, exit 0).
mkdir folders && cd folders || exit 1
T_Q=$(awk -v t="$T" 'BEGIN { print t / 4 }')
T_H=$(awk -v t="$T" 'BEGIN { print t / 2 }')
mkdir orig && (cd orig && "$S" "${SCENE[@]}" --time "$T_Q" --checkpoint ck -o run.gfr 2>/dev/null)
cp -r orig copy && cp orig/run.gfr orig.before
(cd copy && "$S" --resume ck --checkpoint ck --time "$T_H" -q 2>../copy.err)
s=$?
nf() { "$G" info "$1" 2>/dev/null | awk '/^frames:/ { print $2 }'; }
[ $s -eq 0 ] && cmp -s orig/run.gfr orig.before && "$G" verify -q copy/run.gfr && [ "$(nf copy/run.gfr)" -gt "$(nf orig/run.gfr)" ]
ok $? "a run's folder copied whole resumes into the copy's output, the original's untouched (status $s; frames $(nf orig/run.gfr) and $(nf copy/run.gfr))"
[ $s -ne 0 ] && diag copy.err
mv copy moved
"$S" --resume moved/ck --checkpoint moved/ck --time "$T" -q 2>moved.err
s=$?
[ $s -eq 0 ] && "$G" verify -q moved/run.gfr && [ "$(nf moved/run.gfr)" -gt "$(nf orig.before)" ] && [ ! -e copy ]
ok $? "... and moved whole, resumes in place from another folder (status $s)"
[ $s -ne 0 ] && diag moved.err
# orig/ck is at T_Q; extend orig without --checkpoint, then resume from the
# stale checkpoint
"$S" --resume orig/ck --time "$T_H" -q 2>/dev/null && cp orig/run.gfr extended.gfr
"$S" --resume orig/ck --checkpoint orig/ck --time "$T" -q 2>stale.err
s=$?
[ $s -eq 1 ] && cmp -s orig/run.gfr extended.gfr && [ "$(wc -l <stale.err)" -eq 1 ] && grep -q 'run.gfr: complete, with frames to' stale.err
ok $? "a checkpoint older than its output (extended by a resume without --checkpoint) is refused, exit 1, the output untouched (status $s: $(head -1 stale.err))"
cd .. || exit 1

# ---- 5. an output changed after the checkpoint -----------------------------------
interrupted damage SIGINT 2>/dev/null
cd damage || exit 1
cp b.gfr orig.gfr
size=$(wc -c <orig.gfr)
# refused_resume DESCRIPTION: resume exits 1 with one message naming b.gfr
# and leaves b.gfr as it was
refused_resume() {
    cp b.gfr before.gfr
    "$S" --resume ckb --checkpoint ckb -q >/dev/null 2>refused.err
    local s=$?
    [ $s -eq 1 ] && [ "$(wc -l <refused.err)" -eq 1 ] && grep -q '^gransim: \([^ ]*/\)\?b.gfr: ' refused.err && cmp -s b.gfr before.gfr
    ok $? "$1: resume is refused with exit 1 naming the file, which is left as it was (status $s: $(head -1 refused.err))"
}
head -c $((size / 2)) orig.gfr >b.gfr
refused_resume "output truncated below the checkpoint's byte count"
cp orig.gfr b.gfr
at=$((size / 3))
byte=$(od -An -tu1 -j $at -N1 b.gfr | tr -d ' ')
printf "\\$(printf %03o $((byte ^ 255)))" | dd of=b.gfr bs=1 seek=$at conv=notrunc 2>/dev/null
refused_resume "one byte changed before the checkpoint's byte count"
cp orig.gfr b.gfr
printf 'x' | dd of=b.gfr bs=1 seek=2 conv=notrunc 2>/dev/null
refused_resume "its header changed"
rm -f b.gfr
"$S" --resume ckb --checkpoint ckb -q >/dev/null 2>refused.err
s=$?
[ $s -eq 1 ] && grep -q '^gransim: \([^ ]*/\)\?b.gfr: ' refused.err && [ ! -e b.gfr ]
ok $? "output deleted: resume exits 1 naming it and creates nothing (status $s)"
# cut after the checkpoint's bytes, as a crash leaves it: fine
head -c $((size - 1)) orig.gfr >b.gfr
"$S" --resume ckb --checkpoint ckb -q 2>resume.err && same_frames ../a.gfr b.gfr
ok $? "output cut after the checkpoint's bytes (its end record lost, as by a crash) resumes to the same frames"
cd .. || exit 1

# ---- 6. physics options on resume ------------------------------------------------
interrupted opts SIGINT 2>/dev/null
cd opts || exit 1
cp b.gfr orig.gfr
for change in "--en 0.5" "--mu 0.3" "--phi 0.3" "--gamma 7.2" "--plate-friction centre" "--encoding quant" "--seed 2"; do
    "$S" --resume ckb --checkpoint ckb -q $change >/dev/null 2>opt.err
    s=$?
    # the message names the option given, also where it sets another key
    # (--gamma the amplitude, --phi the number of grains)
    [ $s -eq 2 ] && grep -q '^gransim: .*resum' opt.err && opt=${change%% *} && grep -q -e "'${opt#--}" -e "(set by $opt)" opt.err && cmp -s b.gfr orig.gfr
    ok $? "--resume with $change is refused with exit 2 naming ${change%% *}, the output untouched (status $s: $(head -1 opt.err))"
done
# a run of another integrator resumes with it, without repeating
# --integrator (the integrator is recorded: the checkpoint's is restored)
"$S" "${SCENE[@]}" --time 0.05 --integrator plain -o plain-int.gfr --checkpoint ck-int 2>/dev/null &&
    "$S" --resume ck-int --time 0.1 -q 2>int.err && "$G" info plain-int.gfr 2>/dev/null | grep -q 'integrator = plain'
s=$?
ok $s "a plain run is extended by --resume without --integrator, and goes on with plain (status $s)"
[ $s -ne 0 ] && diag int.err
# the original options, repeated in other spellings, change nothing
"$S" --resume ckb --checkpoint ckb -q --L 4.0 --n 12 --tn 7.1e-5 --en 0.36 --mu 0.25 --gamma 3.5 --encoding f64 \
    --quantum-pos 1e-8 --transient 1e-2 --time $T 2>opt.err && same_frames ../a.gfr b.gfr
s=$?
ok $s "--resume with the original options repeated (--L 4.0 --tn 7.1e-5 --mu 0.25 ...) is accepted and gives the same frames"
[ $s -ne 0 ] && diag opt.err
cd .. || exit 1

finish
