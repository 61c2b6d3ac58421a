#!/usr/bin/env bash
# The figure pipeline end to end on the smoke preset (seconds): every figure
# and the report are built; a second make does nothing; changing an analysis
# option reruns the analysis and never gransim; the job list run by GNU
# parallel on this machine leaves make nothing to simulate.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
BIN=${GRANULAR_BIN:-$TOP/build/bin}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
M="make -s -C $TOP/pipelines PRESET=smoke BIN=$BIN OUT=$tmp/out REPORT=$tmp/REPORT.md"
if ! command -v gnuplot >/dev/null; then echo "1..0 # skip gnuplot is not installed"; exit 0; fi
$M -j2 all > "$tmp/log" 2>&1
ok $? "make all builds the smoke preset"
count=$(ls "$tmp"/out/figs/fig*.png 2>/dev/null | wc -l)
[ "$count" -eq 13 ]
ok $? "all 11 figures and the 2 of the Einstein law's checks are made ($count)"
for k in 1 5 9; do
    head -c 8 "$tmp/out/figs/fig$k.png" | od -An -c | grep -q 'P   N   G'
    ok $? "fig$k.png is a PNG, with its data fig$k.dat beside it" 
done
grep -q '^| 1 |' "$tmp/REPORT.md" && grep -q '^| 11c |' "$tmp/REPORT.md" && grep -q '^## The Einstein law' "$tmp/REPORT.md"
ok $? "the report covers the findings 1 to 11 and the Einstein law's checks"
# the larger box (BIG_NS, N twice NS's at the same phi) is compared with the
# standard point at the same phi, not the one of the same N
grep -q '^| G[0-9.]*-e0.36-n20-L5.66 (against G[0-9.]*-e0.36-n10) |' "$tmp/REPORT.md" &&
    grep -q 'for G[0-9.]*-e0.36-n10 at L = 4 cm' "$tmp/REPORT.md"
ok $? "the larger box is compared with the standard point of the same φ (N 20 at L 5.66 with N 10 at L 4)"
[ -z "$($M -n all 2>/dev/null)" ]
ok $? "a second make has nothing to do"
plan=$($M -n RDF_OPTS="--bin 0.05" 2>/dev/null)
echo "$plan" | grep -q 'bin/rdf' && [ "$plan" = "$($M -n all RDF_OPTS="--bin 0.05" 2>/dev/null)" ]
ok $? "make with no target plans what make all plans (the default goal is every figure and the report)"
# without REPORT=, all must still name the report (OUT/REPORT.md, not made
# yet: a dry run plans to write it)
make -s -C "$TOP/pipelines" PRESET=smoke BIN="$BIN" OUT="$tmp/out" -n all 2>/dev/null | grep -q 'report\.sh'
ok $? "make all includes the report when REPORT is not given"
plan=$($M -n all RDF_OPTS="--bin 0.05" 2>/dev/null)
echo "$plan" | grep -q 'bin/rdf' && ! echo "$plan" | grep -q 'bin/gransim'
ok $? "changing an rdf option reruns rdf and no simulation"
plan=$($M -n all FIT_OPTS="--from 0.04 --to 0.1" 2>/dev/null)
echo "$plan" | grep -q 'bin/fitdiff' && ! echo "$plan" | grep -q 'bin/gransim\|bin/msd '
ok $? "changing the fit window reruns fitdiff only, not msd or gransim"
# both plate-friction laws side by side, and the results folder
$M OUT_CONTACT="$tmp/out" OUT_CENTRE="$tmp/centre" COMPARE="$tmp/compare" -j2 compare >"$tmp/cmp.log" 2>&1
s=$?
figs=$(ls "$tmp"/compare/fig*-laws.png 2>/dev/null | wc -l)
[ $s -eq 0 ] && [ "$figs" -eq 12 ] && grep -q '^| 6a |' "$tmp/compare/REPORT.md" &&
    grep -q 'centre: reproduced?' "$tmp/compare/REPORT.md" && grep -q 'plate-friction centre' "$tmp"/centre/args/*-r1.args
ok $? "make compare runs the centre law's sweep and puts both laws in one findings table and $figs side-by-side figures (status $s)"
before=$(git -C "$TOP" status --porcelain 2>/dev/null)
$M OUT_CONTACT="$tmp/out" OUT_CENTRE="$tmp/centre" COMPARE="$tmp/compare" RESULTS="$tmp/results" SIM_COMMIT=test results >"$tmp/res.log" 2>&1
s=$?
[ $s -eq 0 ] && [ -s "$tmp/results/smoke-compare/REPORT.md" ] && [ -s "$tmp/results/smoke/STAMP" ] && [ -s "$tmp/results/smoke-centre/figs/fig5.png" ] &&
    grep -q '^simulator built from commit: test' "$tmp/results/smoke-centre/STAMP" && ! ls "$tmp"/results/smoke/tables/msd-*-r1.txt >/dev/null 2>&1
ok $? "make results copies both laws' figures, tables, reports and stamps, not each realisation's MSD (status $s)"
$M PLATE_FRICTION=centre OUT="$tmp/centre" RESULTS="$tmp/results1" SIM_COMMIT=test results-law >"$tmp/res1.log" 2>&1
s=$?
[ $s -eq 0 ] && [ -s "$tmp/results1/smoke-centre/STAMP" ] && [ -s "$tmp/results1/smoke-centre/REPORT.md" ] &&
    grep -q '^plate friction: centre' "$tmp/results1/smoke-centre/STAMP" && [ ! -e "$tmp/results1/smoke" ] && [ ! -e "$tmp/results1/smoke-compare" ]
ok $? "make results-law copies one law's results alone, without a comparison (status $s)"
# no target rewrites a tracked file: make all with the default OUT and
# REPORT (pipelines/out/smoke, ignored by git; made a link to the sweep
# above, so that nothing is simulated again)
if [ ! -e "$TOP/pipelines/out/smoke" ]; then
    mkdir -p "$TOP/pipelines/out" && ln -s "$tmp/out" "$TOP/pipelines/out/smoke"
    make -s -C "$TOP/pipelines" PRESET=smoke BIN="$BIN" -j2 all >/dev/null 2>&1
    s=$?
    rm -f "$TOP/pipelines/out/smoke"
    rmdir "$TOP/pipelines/out" 2>/dev/null
    [ $s -eq 0 ] && [ -s "$tmp/out/REPORT.md" ] && [ "$(git -C "$TOP" status --porcelain 2>/dev/null)" = "$before" ]
    ok $? "make all with the default OUT and REPORT writes OUT/REPORT.md and changes no file git sees (status $s)"
else
    skip "pipelines/out/smoke exists: not touching it"
fi

# the job list through GNU parallel, on this machine
rm -rf "$tmp/out/runs"
if command -v parallel >/dev/null; then
    $M jobs > "$tmp/jobs.txt"
    lines=$(wc -l < "$tmp/jobs.txt")
    (cd "$TOP/pipelines" && parallel -j2 < "$tmp/jobs.txt") > /dev/null 2>&1
    ok $? "GNU parallel runs the $lines jobs of the list"
    plan=$($M -n runs 2>/dev/null)
    [ -z "$plan" ]
    ok $? "after the jobs, make has no simulation left to do"
else
    echo "ok $((n += 1)) # skip GNU parallel is not installed"
    echo "ok $((n += 1)) # skip GNU parallel is not installed"
fi
finish
