#!/usr/bin/env bash
# The AFL++ corpora of the command-line parsers (gframe pack's text, gransim's
# --scene files), replayed: every input ends with a status, never a signal.
TOP=$(cd "$(dirname "$0")/.." && pwd)
BIN=${GRANULAR_BIN:-$TOP/build/bin}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0 bad=""
for f in "$TOP"/tests/fuzz/corpus-pack/* "$TOP"/tests/fuzz/crashes-pack/*; do
    [ -f "$f" ] || continue
    "$BIN/gframe" pack -o "$tmp/x.gfr" "$f" > /dev/null 2>&1
    s=$?
    n=$((n + 1))
    [ $s -le 2 ] || { bad="$bad ${f##*/}($s)"; }
done
echo "$([ -z "$bad" ] && echo ok || echo not ok) 1 - gframe pack ends with status 0, 1 or 2 on $n fuzzed texts${bad:+:$bad}"
[ -z "$bad" ] || failed=1
bad="" m=0
for f in "$TOP"/tests/fuzz/corpus-scenefile/* "$TOP"/tests/fuzz/crashes-scenefile/*; do
    [ -f "$f" ] || continue
    timeout 20 "$BIN/gransim" --n 1 --L 4 --transient 0 --time 0 --every 0.01 -q -o "$tmp/y.gfr" --scene "$f" > /dev/null 2>&1
    s=$?
    m=$((m + 1))
    [ $s -le 2 ] || { bad="$bad ${f##*/}($s)"; }
done
echo "$([ -z "$bad" ] && echo ok || echo not ok) 2 - gransim --scene ends with status 0, 1 or 2 on $m fuzzed scene files${bad:+:$bad}"
[ -z "$bad" ] || failed=1
echo "1..2"
exit $failed
