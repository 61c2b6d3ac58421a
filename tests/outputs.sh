#!/usr/bin/env bash
# outputs.sh -- what every tool does with its output when writing it fails
# or is not allowed (issue 15, items 5 and 6):
#  - a write error (/dev/full, as a file named with -o and as standard
#    output) exits 1 with one line naming the real path, never "(null)",
#    "(stdout)" for a named file, or freed memory (run this under the
#    sanitizers too: make check SANITIZE=address,undefined);
#  - one policy for read-only outputs, gransim's: an existing file that
#    cannot be written is refused, exit 1, and left as it was (content and
#    mode), with no temporary file beside it.  Checked as an unprivileged
#    user (setpriv), since permissions do not stop root; as root, a replaced
#    file keeps its mode.  TAP.
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/outputs.sh
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
for t in gransim mksubstrate gframe msd vdf rdf fitdiff; do tap_need "$BIN/$t"; done
tap_tmp outputs
chmod 755 "$tmp"

"$BIN/mksubstrate" -q --L 4 --n 100 --seed 3 -o s.gfr &&
    "$BIN/gransim" --substrate s.gfr --L 4 --n 12 --transient 0 --time 2 --every 0.01 -q -o r.gfr &&
    "$BIN/msd" -o m.txt r.gfr && "$BIN/msd" --per-grain mg.txt -o m2.txt r.gfr && "$BIN/gframe" dump -o d.txt r.gfr ||
    { echo "Bail out! could not make the inputs"; exit 1; }
chmod 644 ./*

# Every tool writing OUT: the command with OUT where the output goes.
cmds=(
    "mksubstrate -q --L 4 --n 100 -o OUT"
    "gransim --substrate s.gfr --L 4 --n 12 --transient 0 --time 0.1 --every 0.01 -q -o OUT"
    "gframe cat -o OUT r.gfr"
    "gframe dump -o OUT r.gfr"
    "gframe xyz -o OUT r.gfr"
    "gframe pack -o OUT d.txt"
    "gframe recover -o OUT r.gfr"
    "msd -o OUT r.gfr"
    "msd --per-grain OUT -o m3.txt r.gfr"
    "vdf -o OUT r.gfr"
    "rdf -o OUT r.gfr"
    "fitdiff -o OUT m.txt"
    "fitdiff --per-grain mg.txt -o OUT m2.txt"
)
prog() { set -- $1; case $1 in gframe) echo "gframe $2" ;; *) echo "$1" ;; esac; }

# ---- write errors ---------------------------------------------------------------
for c in "${cmds[@]}"; do
    p=$(prog "$c")
    # shellcheck disable=SC2086
    $BIN/${c//OUT//dev/full} >/dev/null 2>err.out
    s=$?
    # one line (gransim and fitdiff may say their notes first), the last naming the device
    last=$(tail -n 1 err.out)
    [ $s -eq 1 ] && LC_ALL=C grep -q "^$p: /dev/full: .*No space left on device$" <<<"$last" &&
        ! LC_ALL=C grep -q '(null)\|(stdout)\|[^[:print:]]' err.out
    ok $? "$p -o /dev/full: exit 1, '$last' (status $s)"
    [ $s -ne 1 ] && diag err.out
done
# text to standard output on a full disk
for c in "gframe dump r.gfr" "gframe xyz r.gfr" "gframe info r.gfr" "msd r.gfr" "vdf r.gfr" "rdf r.gfr" "fitdiff m.txt"; do
    p=$(prog "$c")
    # shellcheck disable=SC2086
    $BIN/$c >/dev/full 2>err.out
    s=$?
    [ $s -eq 1 ] && grep -q "^$p: write error on standard output: No space left on device$" err.out
    ok $? "$p >/dev/full: exit 1 with a write error on standard output (status $s)"
    [ $s -ne 1 ] && diag err.out
done
for c in "gframe cat r.gfr" "mksubstrate -q --L 4 --n 100" \
    "gransim --substrate s.gfr --L 4 --n 12 --transient 0 --time 0.1 --every 0.01 -q"; do
    p=$(prog "$c")
    # shellcheck disable=SC2086
    $BIN/$c >/dev/full 2>err.out
    s=$?
    [ $s -eq 1 ] && grep -q "^$p: (stdout): .*No space left on device$" err.out
    ok $? "$p (a stream) >/dev/full: exit 1 naming standard output (status $s)"
    [ $s -ne 1 ] && diag err.out
done

# ---- read-only outputs ------------------------------------------------------------
if setpriv --reuid=65534 --regid=65534 --clear-groups true 2>/dev/null; then
    mkdir -p ro && chmod 777 ro
    for c in "${cmds[@]}"; do
        p=$(prog "$c")
        printf 'old\n' >ro/out && chmod 444 ro/out
        # shellcheck disable=SC2086
        setpriv --reuid=65534 --regid=65534 --clear-groups $BIN/${c//OUT/ro/out} >/dev/null 2>err.out
        s=$?
        [ $s -eq 1 ] && grep -q "^$p: ro/out: Permission denied" err.out && [ "$(cat ro/out)" = old ] &&
            [ "$(stat -c %a ro/out)" = 444 ] && [ "$(ls ro)" = out ]
        ok $? "$p: a read-only output is refused, exit 1, and left as it was (status $s)"
        [ $s -ne 1 ] && diag err.out
        rm -f ro/*
    done
    # the same user may replace a file it may write
    printf 'old\n' >ro/out && chmod 666 ro/out &&
        setpriv --reuid=65534 --regid=65534 --clear-groups "$BIN/msd" -o ro/out r.gfr 2>/dev/null &&
        grep -q '^# msd' ro/out
    ok $? "a writable output is replaced as before"
else
    skip "setpriv cannot switch to the user nobody: read-only outputs not checked"
fi
printf 'old\n' >kept.txt && chmod 440 kept.txt && "$BIN/msd" -o kept.txt r.gfr 2>/dev/null &&
    grep -q '^# msd' kept.txt && [ "$(stat -c %a kept.txt)" = 440 ]
ok $? "as root a read-only output is replaced (permissions do not stop root) and keeps its mode"

for page in gransim gframe msd vdf rdf fitdiff mksubstrate; do
    grep -qi 'read\\\?-only' "$TOP/man/man1/$page.1"
    ok $? "$page(1) documents what happens to a read-only output"
done

finish
