#!/usr/bin/env bash
# ensemble.sh -- realisations that do not belong together are refused
# (issue 27 items 1-3): msd, vdf and rdf --ensemble, and fitdiff given
# several tables, refuse scenes whose physics differ (naming the key and both
# files) unless --mixed, which the header records; seed, substrate, the
# recorded length, the integrator and the encoding may differ.  fitdiff
# --per-grain takes only the per-grain table of the table it fits.  Headers
# list every input with its seed and substrate.  Refusals leave every file as
# it was.  TAP.
. "$(dirname "$0")/tap.bash"
tap_bin
for t in gransim msd vdf rdf fitdiff; do tap_need "$BIN/$t"; done
tap_tmp ensemble

run() { "$BIN/gransim" -q --L 6 --phi 0.15 --transient 0.1 --every 0.01 "$@"; }
run --time 1 -o a.gfr && run --time 2 --en 0.9 -o b.gfr && run --time 1.5 --seed 2 -o c.gfr &&
    run --time 1 --seed 3 --integrator plain --encoding f64 -o d.gfr ||
    { echo "Bail out! could not make the runs"; exit 1; }

# ---- 1. physics must agree -------------------------------------------------------
for t in msd vdf rdf; do
    echo "keep me" >out.txt
    "$BIN/$t" --ensemble -o out.txt a.gfr b.gfr 2>err.txt
    s=$?
    [ $s -eq 1 ] && grep -q "^$t: realisations differ in scene parameter 'en': 0.36 in a.gfr, 0.9 in b.gfr" err.txt &&
        [ "$(cat out.txt)" = "keep me" ] && [ ! -e out.txt.tmp ]
    ok $? "$t --ensemble of an e_n 0.36 and an e_n 0.9 run: exit 1 naming en and both files, output untouched (status $s)"
    [ $s -eq 1 ] || diag err.txt
    "$BIN/$t" --ensemble --mixed -o mixed.txt a.gfr b.gfr 2>err.txt
    s=$?
    [ $s -eq 0 ] && grep -q "^$t: warning: --mixed: realisations differ in scene parameter 'en'" err.txt &&
        grep -q '^# mixed: --mixed combined realisations whose physical parameters differ: en, ' mixed.txt &&
        grep -q '^# scene: en = by realisation: 0.36, 0.9$' mixed.txt &&
        grep -q '^# scene: time = by realisation: 1, 2$' mixed.txt &&
        ! grep -q '^# scene: en = 0.36$' mixed.txt
    ok $? "$t --ensemble --mixed: exit 0, a warning, and the header says which keys differ with every value"
    "$BIN/$t" --ensemble -o ok.txt a.gfr c.gfr d.gfr 2>err.txt
    s=$?
    [ $s -eq 0 ] && grep -q '^# input realisation: a.gfr (realisation 1, seed 1, substrate none: a flat floor)$' ok.txt &&
        grep -q '^# input realisation: c.gfr (realisation 2, seed 2, substrate none: a flat floor)$' ok.txt &&
        grep -q '^# input realisation: d.gfr (realisation 3, seed 3, ' ok.txt &&
        grep -q '^# scene: seed = by realisation: 1, 2, 3$' ok.txt && grep -q '^# history of realisation 3: gransim' ok.txt &&
        ! grep -q '^# mixed:' ok.txt
    ok $? "$t --ensemble of runs differing in seed, length, integrator and encoding: exit 0, every input listed"
    [ $s -eq 0 ] || diag err.txt
    "$BIN/$t" --mixed a.gfr >/dev/null 2>err.txt
    [ $? -eq 2 ]
    ok $? "$t --mixed without --ensemble is a usage error"
done

# the same refusal when one realisation is a file group
"$BIN/msd" --ensemble a.gfr b.gfr,b.gfr >/dev/null 2>err.txt
[ $? -eq 1 ] && grep -q "0.9 in b.gfr,b.gfr" err.txt
ok $? "a realisation of several files is named by its files"

# ---- fitdiff: tables of several runs ----------------------------------------------
"$BIN/msd" --per-grain a.pg a.gfr >a.msd && "$BIN/msd" b.gfr >b.msd && "$BIN/msd" c.gfr >c.msd &&
    "$BIN/msd" --per-grain b.pg b.gfr >/dev/null && "$BIN/msd" --to 0.8 --per-grain a8.pg a.gfr >/dev/null &&
    "$BIN/msd" --max-lag 0.3 --per-grain a3.pg a.gfr >a3.msd || { echo "Bail out! msd failed"; exit 1; }
"$BIN/fitdiff" a.msd b.msd >f.txt 2>err.txt
[ $? -eq 1 ] && grep -q "^fitdiff: realisations differ in scene parameter 'en': 0.36 in a.msd, 0.9 in b.msd" err.txt
ok $? "fitdiff of two tables of runs with other e_n: exit 1 naming en and both tables"
"$BIN/fitdiff" --mixed a.msd b.msd >f.txt 2>/dev/null && grep -q '^# mixed: .*en' f.txt
ok $? "fitdiff --mixed: exit 0, recorded in the header"
"$BIN/fitdiff" a.msd c.msd >f.txt 2>/dev/null && grep -q '^# input realisation: a.msd (realisation 1, seed 1' f.txt &&
    grep -q '^# input realisation: c.msd (realisation 2, seed 2' f.txt
ok $? "fitdiff of two realisations: exit 0, each table listed with its seed"

# ---- 2. the per-grain table ------------------------------------------------------
"$BIN/fitdiff" --per-grain a.msd a.msd >f.txt 2>err.txt
s=$?
[ $s -eq 1 ] && grep -q "^fitdiff: a.msd: not a per-grain table (no '# per-grain:' line; columns lag\[s\] msd\[cm^2\]" err.txt
ok $? "fitdiff --per-grain given the plain msd table: exit 1, not a per-grain table (status $s)"
"$BIN/fitdiff" --per-grain b.pg a.msd >/dev/null 2>err.txt
[ $? -eq 1 ] && grep -q "^fitdiff: b.pg: not the per-grain table of a.msd: scene parameter 'en' is 0.36 there, 0.9 here" err.txt
ok $? "the per-grain table of an other-e_n run: refused naming en"
"$BIN/fitdiff" --per-grain a8.pg a.msd >/dev/null 2>err.txt
[ $? -eq 1 ] && grep -q "^fitdiff: a8.pg: not the per-grain table of a.msd: window " err.txt
ok $? "the per-grain table of another window of the same run: refused naming the windows"
"$BIN/fitdiff" --per-grain a3.pg a.msd >/dev/null 2>err.txt
[ $? -eq 1 ] && grep -q "not the per-grain table" err.txt
ok $? "the per-grain table of other lags of the same run: refused"
"$BIN/fitdiff" --per-grain a.pg a.msd >f.txt 2>err.txt && grep -q '^# D-stderr-from: spread of the fits of the 36 grains of a.pg' f.txt
ok $? "the per-grain table msd wrote with the table: used (36 grains)"
"$BIN/fitdiff" --per-grain a3.pg a3.msd >/dev/null 2>&1
ok $? "... and so with --max-lag"
finish
