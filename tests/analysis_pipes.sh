#!/usr/bin/env bash
# analysis_pipes.sh -- what travels between the analysis tools, and what
# they say when given the wrong input (issue 15 items 7 and 8).  TAP.
#  - msd --ensemble a b c | fitdiff keeps the realisations: "# realisations:
#    3", no single-realisation note, and D with its error exactly as fitdiff
#    of the three msd tables gives them (both fit the same numbers, printed
#    with 17 digits).  fitdiff is the only tool that reads another tool's
#    table (vdf and rdf tables go to plots), so this is the pipe to check;
#  - fitdiff given a frame stream says so and what to pipe it through;
#    msd, vdf and rdf given a substrate stream say it holds no frames.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
for t in gransim mksubstrate msd fitdiff vdf rdf; do tap_need "$BIN/$t"; done
tap_tmp analysis_pipes

"$BIN/mksubstrate" -q --L 4 --n 100 --seed 3 -o s.gfr || { echo "Bail out! mksubstrate failed"; exit 1; }
for i in 1 2 3; do
    "$BIN/gransim" --substrate s.gfr --L 4 --n 12 --transient 0 --time 2 --every 0.01 -q --seed $i -o e$i.gfr &&
        "$BIN/msd" -o m$i.txt e$i.gfr || { echo "Bail out! could not make the runs"; exit 1; }
done
key() { grep -E '^# (D|D-stderr|realisations):' "$1"; }
"$BIN/fitdiff" -o files.txt m1.txt m2.txt m3.txt 2>/dev/null
for mode in "" --stream; do
    # shellcheck disable=SC2086
    "$BIN/msd" $mode --ensemble e1.gfr e2.gfr e3.gfr | "$BIN/fitdiff" -o pipe.txt 2>pipe.err
    st=("${PIPESTATUS[@]}")
    if [ -z "$mode" ]; then
        [ "${st[*]}" = "0 0" ] && grep -q '^# realisations: 3$' pipe.txt && ! grep -q 'one realisation' pipe.err &&
            [ "$(key pipe.txt)" = "$(key files.txt)" ]
        ok $? "msd --ensemble a b c | fitdiff: 3 realisations, D and its error as from the three tables"
        [ $? -ne 0 ] && diag pipe.err && key pipe.txt | diag /dev/stdin && key files.txt | diag /dev/stdin
        grep -q '^# D-stderr-from: spread of the fits of the 3 realisations' pipe.txt
        ok $? "the error of D through the pipe comes from the spread of the realisations"
    else
        [ "${st[*]}" = "0 0" ] && grep -q '^# realisations: 3$' pipe.txt && ! grep -q 'one realisation' pipe.err
        ok $? "msd --stream --ensemble a b c | fitdiff keeps the 3 realisations too"
    fi
done
"$BIN/msd" --ensemble -o ens.txt e1.gfr e2.gfr e3.gfr && "$BIN/fitdiff" -o fromfile.txt ens.txt 2>/dev/null &&
    [ "$(key fromfile.txt)" = "$(key files.txt)" ]
ok $? "the msd --ensemble table read from a file gives the same"
# the ensemble column is the mean of the realisations' columns
awk '!/^#/ { m = ($5 + $7 + $9) / 3; d = m - $2; if (d < 0) d = -d; if (d > 1e-12 * $2) bad = 1; n++ }
     END { exit bad || n == 0 }' ens.txt
ok $? "msd --ensemble's msd column is the mean of its msd_r0..msd_r2 columns"

# ---- wrong input, the right message -------------------------------------------
"$BIN/fitdiff" e1.gfr >/dev/null 2>err.out
s=$?
[ $s -eq 1 ] && grep -q '^fitdiff: e1.gfr: a frame stream, not an msd table: pipe it through msd first (msd e1.gfr | fitdiff)$' err.out
ok $? "fitdiff given a frame stream says so and to pipe it through msd (status $s)"
[ $s -ne 1 ] && diag err.out
"$BIN/fitdiff" <e1.gfr >/dev/null 2>err.out
s=$?
[ $s -eq 1 ] && grep -q '^fitdiff: (stdin): a frame stream, not an msd table' err.out
ok $? "the same on standard input (status $s)"
for t in msd vdf rdf; do
    "$BIN/$t" s.gfr >/dev/null 2>err.out
    s=$?
    [ $s -eq 1 ] && grep -q "^$t: s.gfr: holds a substrate (100 scatterers) and no frames" err.out
    ok $? "$t given a substrate stream says it holds a substrate and no frames (status $s)"
    [ $s -ne 1 ] && diag err.out
    "$BIN/$t" <s.gfr >/dev/null 2>err.out
    grep -q "^$t: (stdin): holds a substrate (100 scatterers) and no frames" err.out
    ok $? "$t: the same on standard input"
done
grep -q 'msd_r0' "$TOP/man/man1/msd.1" && grep -q 'msd_r0' "$TOP/man/man1/fitdiff.1"
ok $? "msd(1) and fitdiff(1) document the realisation columns"

finish
