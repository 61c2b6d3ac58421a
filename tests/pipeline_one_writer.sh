#!/usr/bin/env bash
# pipeline_one_writer.sh -- two copies of one job line of the sweep (make
# -C pipelines jobs) at once, as a job started twice or a Slurm job requeued
# while the first copy runs: the second copy must fail cleanly, and the
# first must still give the trajectory of a run left alone (issue 19).  TAP.
#
# A smoke run takes milliseconds, so the job line is given a GRANSIM that
# runs the real one 8 simulated seconds long (the same for every copy and the
# reference) and holds it stopped (SIGSTOP) for three seconds once its first
# checkpoint is there: the first copy is then certainly live, holding its
# locks, while the second copy starts.
#
# Both guards are tested: gransim refuses a second writer of the same files
# at once, touching nothing; and pipelines/run.sh holds OUT.key locked
# (flock -n), so a second copy of the run stops before its fresh start could
# remove the live run's files.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
tap_need "$BIN/gransim" "$BIN/gframe" "$BIN/mksubstrate"
tap_tmp pipeline_one_writer

cat >slow-gransim <<EOF
#!/bin/bash
ck=
for ((i = 1; i < \$#; i++)); do [ "\${!i}" = --checkpoint ] && j=\$((i + 1)) && ck=\${!j}; done
"$BIN/gransim" "\$@" --time 8 &
pid=\$!
for k in \$(seq 500); do [ -s "\$ck" ] && break; kill -0 \$pid 2>/dev/null || break; sleep 0.01; done
kill -STOP \$pid 2>/dev/null && sleep 3 && kill -CONT \$pid
wait \$pid
EOF
chmod +x slow-gransim
frames() { "$BIN/gframe" dump "$1" 2>/dev/null | grep -v '^#' | md5sum | cut -c1-32; }

# job_line OUT RUNSH: the first job line of the smoke preset into OUT, with
# the slow gransim and the run.sh given
job_line() {
    make -s -C "$TOP/pipelines" PRESET=smoke BIN="$BIN" GRANSIM="$tmp/slow-gransim" OUT="$1" \
        CHECKPOINT_EVERY=0.5 jobs 2>/dev/null | head -n 1 | sed "s|sh run.sh|sh $2|"
}

# twice OUT RUNSH: the job line started, then a second copy while it is stopped
twice() {
    local line
    line=$(job_line "$1" "$2")
    (cd "$TOP/pipelines" && sh -c "$line") >first.out 2>first.err &
    first=$!
    local k
    for k in $(seq 500); do [ -s "$(ls "$1"/runs/*.ckpt 2>/dev/null | head -n 1)" ] && break; sleep 0.01; done
    sleep 0.2
    ino=$(stat -c %i "$1"/runs/*.gfr.tmp 2>/dev/null)
    (cd "$TOP/pipelines" && sh -c "$line") >second.out 2>second.err
    second=$?
    wait $first
    first=$?
    run=$(ls "$1"/runs/*.gfr 2>/dev/null | head -n 1)
    # unharmed: the file the first copy was writing is the trajectory, and
    # the second copy started no run of its own
    unharmed=1
    [ -n "$ino" ] && [ -n "$run" ] && [ "$(stat -c %i "$run")" = "$ino" ] && ! grep -q 'starting it again' second.err &&
        unharmed=0
}

# the reference: the same job line, alone
line=$(job_line "$tmp/ref" "$TOP/pipelines/run.sh")
(cd "$TOP/pipelines" && sh -c "$line") >ref.log 2>&1
ref=$(frames "$(ls "$tmp"/ref/runs/*.gfr | head -n 1)")
[ -n "$ref" ] && [ "$ref" != "$(echo | md5sum | cut -c1-32)" ]
ok $? "the job line alone gives a trajectory"

twice "$tmp/cur" "$TOP/pipelines/run.sh"
note "pipelines/run.sh: first copy exit $first, second exit $second"
sed 's/^/# second: /' second.err
grep -q 'another copy of this run is going on' second.err
ok $? "the second copy of run.sh stops at once: another copy of the run is going on"
[ $second -ne 0 ] && [ $first -eq 0 ] && [ $unharmed -eq 0 ] && [ "$(frames "$run")" = "$ref" ] &&
    [ -z "$(find "$tmp/cur" -name '*.tmp' -o -name '*.ckpt*')" ]
ok $? "the second copy fails (exit $second) and the first gives the trajectory of a run left alone (exit $first)"
[ $first -ne 0 ] && diag first.err

finish
