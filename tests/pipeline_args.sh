#!/usr/bin/env bash
# The figure pipeline's make variables, checked before anything is made: an
# unknown preset or plate-friction law stops make at once (status 2, no
# folder left behind); "center" is "centre", so one law has one sweep
# folder; MU_ROLL is a number, 0 the sweep without it, another a folder of
# its own; a dry run (make -n) and make help write nothing; the smoke
# preset's numbers are not copied into the tracked results folder.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
tap_tmp pipeline_args
P="$TOP/pipelines"
M="make -s -C $P BIN=$BIN"

$M PRESET=nosuch OUT="$tmp/a" all >out.txt 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q "PRESET='nosuch': no such preset (presets: .*smoke" err.txt && [ ! -e "$tmp/a" ] &&
    ! grep -q awk err.txt
ok $? "an unknown preset stops make with the list of presets and makes nothing (status $s)"
for law in foo ""; do
    $M PRESET=smoke PLATE_FRICTION="$law" OUT="$tmp/b" all >out.txt 2>err.txt
    s=$?
    [ $s -eq 2 ] && grep -q "PLATE_FRICTION='$law': 'contact' or 'centre'" err.txt && [ ! -e "$tmp/b" ]
    ok $? "PLATE_FRICTION='$law' stops make at once (status $s)"
done
# without OUT, the law names the folder: both spellings name the same one
a=$($M PRESET=smoke PLATE_FRICTION=center -n jobs 2>&1 | grep -o 'out/smoke-cent[a-z]*/runs' | sort -u)
b=$($M PRESET=smoke PLATE_FRICTION=centre -n jobs 2>&1 | grep -o 'out/smoke-cent[a-z]*/runs' | sort -u)
$M PRESET=smoke PLATE_FRICTION=center OUT="$tmp/h" jobs >/dev/null 2>&1
[ "$a" = "out/smoke-centre/runs" ] && [ "$a" = "$b" ] && grep -q -- '--plate-friction centre' "$tmp"/h/args/G3.5-e1.0-n10-r1.args
ok $? "PLATE_FRICTION=center is the centre law, in its one folder ($a)"
# rolling resistance: a number, checked first; 0 is the model without it
# (the same args, so no sweep reruns), another value a folder of its own
for bad in abc -1 1e; do
    $M PRESET=smoke MU_ROLL="$bad" OUT="$tmp/r" all >out.txt 2>err.txt
    s=$?
    [ $s -eq 2 ] && grep -q "MU_ROLL='$bad': a rolling resistance" err.txt && [ ! -e "$tmp/r" ]
    ok $? "MU_ROLL='$bad' stops make at once (status $s)"
done
$M PRESET=smoke OUT="$tmp/r0" jobs >/dev/null 2>&1 && $M PRESET=smoke MU_ROLL=0 OUT="$tmp/r1" jobs >/dev/null 2>&1 &&
    diff -r "$tmp/r0/args" "$tmp/r1/args" >/dev/null
ok $? "MU_ROLL=0 gives the same run arguments as no MU_ROLL (no rerun of a sweep)"
r=$($M PRESET=smoke MU_ROLL=0.3 -n jobs 2>&1 | grep -o 'out/smoke-roll0.3/runs' | sort -u)
$M PRESET=smoke MU_ROLL=0.3 OUT="$tmp/r2" jobs >/dev/null 2>&1
[ "$r" = out/smoke-roll0.3/runs ] && grep -q -- '--plate-friction contact --mu-roll 0.3 --transient' "$tmp"/r2/args/G3.5-e1.0-n10-r1.args
ok $? "MU_ROLL=0.3 runs with --mu-roll 0.3, in its own folder ($r)"
$M PRESET=smoke OUT="$tmp/c" -n all >plan.txt 2>&1
s=$?
[ $s -eq 0 ] && grep -q 'bin/gransim' plan.txt && [ ! -e "$tmp/c" ]
ok $? "make -n plans the runs and writes nothing, not even the stamps (status $s)"
$M PRESET=smoke OUT="$tmp/d" help >help.txt 2>&1
s=$?
[ $s -eq 0 ] && grep -q 'PLATE_FRICTION=contact|centre' help.txt && [ ! -e "$tmp/d" ]
ok $? "make help prints the usage and makes nothing (status $s)"
touch before
$M PRESET=smoke OUT_CONTACT="$tmp/e" OUT_CENTRE="$tmp/f" COMPARE="$tmp/g" results >out.txt 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q 'give RESULTS=DIR' err.txt && [ ! -e "$tmp/e" ] && [ -z "$(find "$P/results" -newer before)" ]
ok $? "make results with the smoke preset refuses the tracked folder (status $s)"
finish
