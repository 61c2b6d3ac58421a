#!/usr/bin/env bash
# Free-flight skipping leaves out only contact searches that cannot find
# anything: frames with --integrator skip equal those of --integrator plain
# bit for bit, on a scene with scatterers, grain collisions and both plates.
. "$(dirname "$0")/tap.bash"
BIN=${GRANULAR_BIN:-build/bin}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$BIN/mksubstrate" --L 4 --n 256 --seed 5 --quiet -o "$tmp/sub.gfr"
for g in 3.5 7.2; do
    st=""
    for i in plain skip; do
        "$BIN/gransim" --substrate "$tmp/sub.gfr" --L 4 --n 25 --gamma $g --en 0.66 --transient 0.05 --time 0.15 \
            --every 0.005 --encoding f64 --seed 9 --integrator $i -o "$tmp/$i.gfr" 2> "$tmp/$i.err"
        st="$st$?"
    done
    # both runs must have worked and hold the 31 frames asked for: two
    # failed runs would give two equal empty dumps
    nf=$("$BIN/gframe" dump --fields pos "$tmp/skip.gfr" 2>/dev/null | awk '!/^#/ { t[$1] = 1 } END { print length(t) }')
    [ "$st" = 00 ] && [ "$nf" -eq 31 ] &&
        cmp -s <("$BIN/gframe" dump "$tmp/plain.gfr" | grep -v '^#') <("$BIN/gframe" dump "$tmp/skip.gfr" | grep -v '^#')
    ok $? "Gamma $g: both runs exit 0 with their 31 frames, and those of --integrator skip are bit-identical to plain (statuses $st)"
    # the same contacts were found: the summaries' contact counts agree
    diff <(grep -E 'contacts per step|with a contact' "$tmp/plain.err" | sed 's/; searched.*//') \
         <(grep -E 'contacts per step|with a contact' "$tmp/skip.err" | sed 's/; searched.*//') > /dev/null
    ok $? "Gamma $g: the same contacts counted by type"
    searched=$(sed -n 's/.*searched for contacts: \([0-9.]*\) %.*/\1/p' "$tmp/skip.err")
    awk -v s="$searched" 'BEGIN { exit !(s < 50) }'
    ok $? "Gamma $g: skipping leaves out most searches (searched $searched % of grain-steps)"
done
finish
