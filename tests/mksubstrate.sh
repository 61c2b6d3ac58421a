#!/bin/sh
# mksubstrate.sh -- mksubstrate's command line: requests that cannot be met
# fail at once (well within 2 s, under `timeout 5` so a hang is a failure, not
# a stuck test) with one line starting "mksubstrate:"; bad options exit 2;
# nothing is left behind by a failure; the stream goes through a pipe and
# never to a terminal; --help and the man page agree.  The centres themselves
# are checked in mksubstrate.c.  TAP on stdout; POSIX sh plus GNU date %N
# (seconds only where it is missing).

. "$(dirname "$0")/tap.bash"
bin=${GRANULAR_BIN:-build/bin}
tool=$bin/mksubstrate
top=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -x "$tool" ]; then
    echo "1..0 # SKIP no $tool"
    exit 0
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mksubstrate-sh.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM


now_ms() {
    t=$(date +%s%N 2>/dev/null)
    case $t in
    *N | "") echo $(($(date +%s) * 1000)) ;;
    *) echo $((t / 1000000)) ;;
    esac
}

# fails WANT DESCRIPTION ARGS...: runs the tool with -o FILE under timeout 5;
# WANT is the exit status expected ("12" accepts 1 or 2).  Checks the status,
# that it did not hang, the one-line message and that no file was left.
fails() {
    want=$1
    what=$2
    shift 2
    rm -f "$tmp"/out.gfr*
    t0=$(now_ms)
    timeout 5 "$tool" "$@" -o "$tmp/out.gfr" >"$tmp/stdout" 2>"$tmp/err"
    rc=$?
    t1=$(now_ms)
    ms=$((t1 - t0))
    case $want in
    12) [ "$rc" = 1 ] || [ "$rc" = 2 ] ;;
    *) [ "$rc" = "$want" ] ;;
    esac
    ok $? "$what: exit $rc (want $(echo "$want" | sed 's/12/1 or 2/')): $(head -n 1 "$tmp/err")"
    # timeout 5 guards against a hang (status 124); the time is a note
    [ "$rc" != 124 ]
    ok $? "$what: fails, not hangs ($ms ms)"
    head -n 1 "$tmp/err" | grep -q '^mksubstrate: '
    ok $? "$what: the message starts 'mksubstrate:'"
    ls "$tmp" | grep -q '^out\.gfr'
    [ $? != 0 ] && [ ! -s "$tmp/stdout" ]
    ok $? "$what: no output file, nothing on stdout"
}

# ---- requests that cannot be met ----------------------------------------
fails 12 "--phi 0.6 (beyond RSA jamming)" --phi 0.6
grep -q 'jamming' "$tmp/err"
ok $? "--phi 0.6: the message names the jamming limit"
fails 12 "--n 6000 at L 16, d 0.2" --n 6000
fails 12 "--n 1200 --dmin 0.5 (coverage counted with dmin)" --n 1200 --dmin 0.5
fails 1 "--n 4457 --seed 1 (allowed, but saturates before n)" --n 4457 --seed 1
grep -q 'saturated: placed [0-9][0-9]* of 4457' "$tmp/err"
ok $? "saturation: the message says how many were placed"

# ---- bad options --------------------------------------------------------
fails 2 "--L -1" --L -1
fails 2 "--L 0" --L 0
fails 2 "--L abc" --L abc
fails 2 "--dmin 0.1 --diameter 0.2 (overlapping scatterers)" --dmin 0.1 --diameter 0.2
fails 2 "--diameter 0" --diameter 0 --dmin 0.2
fails 2 "--dmin 8 at L 16 (not below L/2)" --dmin 8
fails 2 "--n 1.5" --n 1.5
fails 2 "--n abc" --n abc
fails 2 "--n -5" --n -5
fails 2 "--phi -0.1" --phi -0.1
fails 2 "--n 100 --phi 0.3 (both)" --n 100 --phi 0.3
fails 2 "--seed -1" --seed -1
fails 2 "--bogus" --bogus
fails 2 "a stray argument" stray

# ---- streams ------------------------------------------------------------
if [ -x "$bin/gframe" ]; then
    count=$("$tool" --seed 7 -q | "$bin/gframe" dump --substrate | grep -vc '^#')
    [ "$count" = 4100 ]
    ok $? "mksubstrate | gframe dump --substrate: 4100 centres ($count)"
    "$tool" --seed 7 -q -o - >"$tmp/a.gfr" && "$tool" --seed 7 -q -o "$tmp/b.gfr" &&
        "$bin/gframe" dump --substrate "$tmp/a.gfr" | grep -v '^#' >"$tmp/a.txt" &&
        "$bin/gframe" dump --substrate "$tmp/b.gfr" | grep -v '^#' >"$tmp/b.txt" &&
        cmp -s "$tmp/a.txt" "$tmp/b.txt"
    ok $? "-o - and -o FILE write the same centres for the same seed"
    "$bin/gframe" verify -q "$tmp/b.gfr"
    ok $? "gframe verify finds the stream sound"
else
    for i in 1 2 3; do n=$((n + 1)); echo "ok $n # SKIP no gframe"; done
fi

# a reader that stops early ends the writer quietly (about 1 MB of output)
{ "$tool" --L 64 --n 65600 -q 2>"$tmp/err"; echo $? >"$tmp/rc"; } | head -c 100 >/dev/null
[ "$(cat "$tmp/rc")" = 0 ] && [ ! -s "$tmp/err" ]
ok $? "| head -c 100: exit $(cat "$tmp/rc"), quietly ($(head -n 1 "$tmp/err"))"

if command -v script >/dev/null 2>&1; then
    # script(1) gives the tool a terminal as stdout
    script -qec "$tool -q; echo rc=\$?" /dev/null </dev/null >"$tmp/tty" 2>&1
    grep -q 'rc=2' "$tmp/tty" && grep -q 'mksubstrate: refusing to write a binary stream to a terminal' "$tmp/tty"
    ok $? "binary output to a terminal is refused with exit 2"
else
    n=$((n + 1))
    echo "ok $n # SKIP no script(1) for a terminal"
fi

# ---- help and manual ----------------------------------------------------
"$tool" --help >"$tmp/help" 2>&1
ok $? "--help exits 0"
for opt in --L --n --phi --diameter --dmin --seed --output --quiet; do
    grep -q -- "$opt " "$tmp/help" || { echo "# --help lacks $opt"; false; }
done
ok $? "--help lists --L --n --phi --diameter --dmin --seed --output --quiet"
"$tool" --version | grep -q '^mksubstrate (granular) '
ok $? "--version"
sh "$top/mk/checkman.sh" "$bin" mksubstrate >"$tmp/checkman" 2>&1
ok $? "man/man1/mksubstrate.1 documents every option of --help: $(cat "$tmp/checkman")"
if command -v groff >/dev/null 2>&1; then
    groff -man -Tutf8 -ww -z "$top/man/man1/mksubstrate.1" >"$tmp/groff" 2>&1
    [ ! -s "$tmp/groff" ]
    ok $? "groff -man -ww finds nothing to warn about in mksubstrate.1 $(head -n 1 "$tmp/groff")"
else
    n=$((n + 1))
    echo "ok $n # SKIP no groff"
fi

echo "1..$n"
[ "$failed" = 0 ]
