#!/usr/bin/env bash
# hostile_streams.sh -- streams made byte by byte from gframe(5) by a third
# implementation (tests/hostile/mkhostile.py: valid CRCs everywhere), each
# breaking one rule or testing one bound, through every C tool that reads
# frames and through the Python reader (issue 26).  TAP for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/hostile_streams.sh
#
# For each: the exit status, the one-line message (what it names), and that
# time and memory stay bounded: every command runs under `timeout` (a hang
# fails; no assertion is on speed) and the C tools under `ulimit -v` (a
# program that holds memory out of proportion to the file fails), except
# under sanitizers, whose shadow memory no such limit fits.  A refusal
# writes nothing: the outputs asked for do not exist afterwards.
#
# The Python checks need a python3 with numpy (PYTHON, /usr/bin/python3,
# python3) and are skipped without one; the generator runs with any python3.
# GRANULAR_PYTHON names another directory holding the package granular (to
# run these checks on another version of it); default: the tree's python/.

. "$(dirname "$0")/tap.bash"
tap_bin
TOP=$(cd "$(dirname "$0")/.." && pwd)
G=$BIN/gframe
tap_need "$G" "$BIN/msd" "$BIN/vdf" "$BIN/rdf" "$BIN/gransim"
. "$TOP/mk/numpy-python.sh"
GEN_PY=${PY:-$(command -v python3)}
[ -n "$GEN_PY" ] || { echo "1..0 # SKIP no python3 for the generator"; exit 0; }
tap_tmp hostile_streams

# Sanitizers reserve terabytes of address space: no ulimit -v for them.
SANITIZED=
ldd "$G" 2>/dev/null | grep -q 'libasan\|libubsan' && SANITIZED=1
[ -n "$SANITIZED" ] && note "sanitized build: memory limits not applied"
# OpenBLAS reserves memory per thread; one is plenty here
export OPENBLAS_NUM_THREADS=1 PYTHONPATH=${GRANULAR_PYTHON:-$TOP/python}${PYTHONPATH:+:$PYTHONPATH}

# run KB SECONDS CMD...: CMD under a memory limit (KB of address space) and a
# time limit; its stdout in out.txt, stderr in err.txt, status in $s
run() {
    local kb=$1 secs=$2
    shift 2
    (
        [ -z "$SANITIZED" ] && [ "$kb" != - ] && ulimit -v "$kb"
        exec timeout "$secs" "$@"
    ) >out.txt 2>err.txt </dev/null
    s=$?
}
# C tools: 512 MB of address space, 60 s; Python: 1.5 GB (numpy's own), 120 s
c_run() { run 524288 60 "$@"; }
py_run() { run 1572864 120 "$GEN_PY" "$TOP/tests/hostile/pyread.py" "$@"; }

# passes DESC CMD...: exit 0
passes() {
    local desc=$1
    shift
    c_run "$@"
    ok $s "$desc (status $s)"
    [ $s -ne 0 ] && diag err.txt
    return 0
}
# refuses DESC PATTERN CMD...: exit 1 with one line on stderr matching PATTERN (grep -E)
refuses() {
    local desc=$1 pat=$2
    shift 2
    c_run "$@"
    check_refusal "$desc" "$pat"
}
check_refusal() {
    local lines
    lines=$(grep -vc '^Try ' err.txt)
    [ $s -eq 1 ] && [ "$lines" -eq 1 ] && grep -Eq -- "$2" err.txt
    ok $? "$1 (status $s: $(head -c 300 err.txt | head -n 1))"
    [ $s -eq 1 ] && [ "$lines" -eq 1 ] || diag err.txt
    return 0
}
py_passes() {
    local desc=$1
    shift
    if [ -z "$PY" ]; then skip "$desc: no python3 with numpy"; return 0; fi
    py_run "$@"
    ok $s "python: $desc (status $s: $(head -n 1 out.txt))"
    [ $s -ne 0 ] && diag err.txt
    return 0
}
py_refuses() {
    local desc=$1 pat=$2
    shift 2
    if [ -z "$PY" ]; then skip "$desc: no python3 with numpy"; return 0; fi
    py_run "$@"
    check_refusal "python: $desc" "$pat"
}
# times CMD...: the distinct frame times of a dump (first column)
times() { "$@" 2>/dev/null | awk '!/^#/ && $1 != last { print $1; last = $1 }' | tr '\n' ' '; }

# ---- the generator --------------------------------------------------------------
"$GEN_PY" "$TOP/tests/hostile/mkhostile.py" "$tmp" >gen.out 2>&1
ok $? "mkhostile.py writes its $("$GEN_PY" "$TOP/tests/hostile/mkhostile.py" --list | wc -l) streams"
[ -s valid.gfr ] || { diag gen.out; echo "Bail out! no streams"; exit 1; }

# An unmodified generated stream reads the same in all three implementations:
# gframe verify passes it, gframe dump prints exactly the values the
# generator encoded, and so does the Python reader by iteration, by index
# and by stack.
for v in valid valid-f64-noindex; do
    passes "$v.gfr: gframe verify passes the generator's stream" "$G" verify "$v.gfr"
    "$G" dump "$v.gfr" >"$v.dump" 2>/dev/null
    py_passes "$v.gfr: gframe dump prints exactly the values mkhostile.py encoded" same-dump "$v.expect" "$v.dump"
    py_passes "$v.gfr: the Python reader gives exactly those values" expect "$v.gfr" "$v.expect"
done
"$G" info valid.gfr >info.txt 2>&1 && grep -q '^frames: 12 ' info.txt && grep -q '^checkpoints: 1' info.txt &&
    grep -q '^substrate: 3 scatterers' info.txt && grep -q '^index: present' info.txt
ok $? "gframe info: 12 frames, a checkpoint, 3 scatterers, an index"

# ---- item 7: scene parsing in time linear in its keys ------------------------------
# 400,000 keys (a 1.9 MB file) hung every C tool (quadratic: minutes); the
# time limit fails only a hang.
passes "gframe verify reads a 400,000-key scene" "$G" verify scene-400k-keys.gfr
passes "gframe info prints it" "$G" info scene-400k-keys.gfr
grep -q '^  k399999 = 399999$' out.txt
ok $? "gframe info shows its last key"
passes "msd reads it" "$BIN/msd" scene-400k-keys.gfr
passes "gframe cat copies it" "$G" cat -o cat400k.gfr scene-400k-keys.gfr
py_passes "the Python reader reads it" expect scene-400k-keys.gfr scene-400k-keys.expect
passes "a scene setting 1000 keys 200 times over" "$G" info scene-many-repeats.gfr
grep -q '^  r999 = 199999$' out.txt && ! grep -q '^  r999 = 999$' out.txt
ok $? "the last value of a repeated key is kept, at its first place"
py_passes "the Python reader agrees" scene scene-many-repeats.gfr r999
[ "$(cat out.txt)" = 199999 ] || [ -z "$PY" ]
ok $? "r999 = 199999 in Python too"

finish
