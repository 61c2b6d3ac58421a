#!/usr/bin/env bash
# Every program has a man page, and each page documents every option its
# --help lists (mk/checkman.sh), and renders without groff warnings.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
BIN=${GRANULAR_BIN:-$TOP/build/bin}
for src in "$TOP"/tools/*.c; do
    t=$(basename "$src" .c)
    page="$TOP/man/man1/$t.1"
    [ -f "$page" ]
    ok $? "$t has a man page"
    out=$(sh "$TOP/mk/checkman.sh" "$BIN" "$t" 2>&1)
    ok $? "$t.1 documents every option of $t --help${out:+ ($out)}"
    warn=$(groff -t -man -Tutf8 -ww -z "$page" 2>&1)
    [ -z "$warn" ]
    ok $? "$t.1 renders without warnings"
done
for page in "$TOP"/man/man3/*.3 "$TOP"/man/man5/*.5; do
    warn=$(groff -t -man -Tutf8 -ww -z "$page" 2>&1)
    [ -z "$warn" ]
    ok $? "$(basename "$page") renders without warnings"
done
finish
