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

# run KB SECONDS CMD...: CMD under a memory limit (KB of address space, -
# for none) and a time limit; its stdout in out.txt, stderr in err.txt,
# status in $s
run() {
    local kb=$1 secs=$2
    shift 2
    (
        [ "$kb" != - ] && ulimit -v "$kb"
        exec timeout "$secs" "$@"
    ) >out.txt 2>err.txt </dev/null
    s=$?
}
# C tools: 512 MB of address space (none when sanitized), 60 s; Python
# (never sanitized): 1.5 GB, numpy's own included, 120 s
C_KB=524288
[ -n "$SANITIZED" ] && C_KB=-
c_run() { run $C_KB 60 "$@"; }
py_run() { run 1572864 120 "$GEN_PY" "$TOP/tests/hostile/pyread.py" "$@"; }
# limited DESC: 0 when the memory limits apply (the assertion can be made),
# else a skip saying why
limited() {
    [ -z "$SANITIZED" ] && return 0
    skip "$1: needs a memory limit, and a sanitized build has none"
    return 1
}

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

# ---- item 5: a later frame lacks a field the first had ------------------------------
# gframe(5) allows it ("a frame without a field breaks that field's chain"):
# a tool needing the field names the frame; one not needing it reads on.
nopos='record 5 at byte [0-9]+: frame at t = 0.03 s \(step 3000\) has no positions$'
refuses "gframe dump: a frame without positions is named, no crash" "^gframe dump: missing-pos.gfr: $nopos" \
    "$G" dump missing-pos.gfr
refuses "gframe xyz: the same" "^gframe xyz: missing-pos.gfr: $nopos" "$G" xyz missing-pos.gfr
refuses "msd: the same" "^msd: missing-pos.gfr: $nopos" "$BIN/msd" missing-pos.gfr
refuses "rdf: the same" "^rdf: missing-pos.gfr: $nopos" "$BIN/rdf" missing-pos.gfr
passes "gframe verify: a frame without a field is valid" "$G" verify missing-pos.gfr
passes "msd --vacf reads the velocities of missing-pos.gfr" "$BIN/msd" --vacf missing-pos.gfr
passes "gframe cat copies missing-pos.gfr" "$G" cat -o cat.gfr missing-pos.gfr
passes "... and the copy verifies" "$G" verify cat.gfr
novel='record 4 at byte [0-9]+: frame at t = 0.02 s \(step 2000\) has no velocities$'
refuses "gframe dump: a frame without velocities is named" "^gframe dump: missing-vel.gfr: $novel" "$G" dump missing-vel.gfr
refuses "vdf: the same" "^vdf: missing-vel.gfr: $novel" "$BIN/vdf" --blocks 2 missing-vel.gfr
refuses "msd --vacf: the same" "^msd: missing-vel.gfr: $novel" "$BIN/msd" --vacf missing-vel.gfr
passes "gframe xyz writes frames without velocities (zero velocities)" "$G" xyz missing-vel.gfr
passes "gframe dump --fields pos of missing-vel.gfr" "$G" dump --fields pos missing-vel.gfr
py_refuses "stack('pos') names the frame without positions (not 'the stream has no pos')" \
    "missing-pos.gfr: $nopos" stack missing-pos.gfr pos
py_refuses "stack('vel') names the frame without velocities" "missing-vel.gfr: $novel" stack missing-vel.gfr vel
py_passes "iteration gives the frame without positions (pos None)" iter missing-pos.gfr
py_passes "stack('vel') of missing-pos.gfr" stack missing-pos.gfr vel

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

# ---- item 8: memory bounded by what the data hold ----------------------------------
# scene text: gframe(5) allows 2^24 bytes; 2^30 came from a 2.26 MB file
toolong='record 0 at byte 16: size beyond sane bounds \(scene text length 16777217: gframe\(5\) allows at most 16777216 bytes\)'
refuses "gframe verify: a scene text of 2^24 + 1 bytes" "^gframe verify: scene-over-limit.gfr: $toolong" \
    "$G" verify scene-over-limit.gfr
refuses "msd: the same" "^msd: scene-over-limit.gfr: $toolong" "$BIN/msd" scene-over-limit.gfr
py_refuses "the same" "scene-over-limit.gfr: $toolong" iter scene-over-limit.gfr
gib='record 0 at byte 16: size beyond sane bounds \(scene text length 1073741824: gframe\(5\) allows at most 16777216 bytes\)'
for cmd in "gframe verify" "gframe dump" "gframe info"; do
    # shellcheck disable=SC2086
    refuses "$cmd: a 2.26 MB file's 1 GiB scene text is refused, not held" "^$cmd: scene-1gib.gfr: $gib" $BIN/$cmd scene-1gib.gfr
done
refuses "vdf: the same" "^vdf: scene-1gib.gfr: $gib" "$BIN/vdf" scene-1gib.gfr
refuses "rdf: the same" "^rdf: scene-1gib.gfr: $gib" "$BIN/rdf" scene-1gib.gfr
py_refuses "the same" "scene-1gib.gfr: $gib" iter scene-1gib.gfr

# 2^26 grains at rest in 392 KB (within gframe(5)'s bounds): checking needs
# one block's inflated bytes (192 MiB), decoding 24 bytes per grain and field
# and as much again for a quant delta chain; a reader that cannot have them
# says what needs how much
passes "gframe verify checks 2^26 grains in 392 KB within 512 MB (it held 4.8 GB)" "$G" verify grains-2e26.gfr
passes "gframe info reads it" "$G" info grains-2e26.gfr
nomem="record 1 at byte 176: out of memory \(67108864 grains' positions need 1.5 GiB\)"
limited "gframe dump: says what it would need" &&
    refuses "gframe dump: says what it would need" "^gframe dump: grains-2e26.gfr: $nomem" "$G" dump --fields pos grains-2e26.gfr
limited "msd: the same" && refuses "msd: the same" "^msd: grains-2e26.gfr: $nomem" "$BIN/msd" grains-2e26.gfr
limited "rdf: the same" && refuses "rdf: the same" "^rdf: grains-2e26.gfr: $nomem" "$BIN/rdf" grains-2e26.gfr
py_refuses "stack('pos'): says what it would need" \
    "grains-2e26.gfr: record 1 at byte 176: out of memory \(decoding 67108864 grains' positions needs about 3.0 GiB\)" \
    stack grains-2e26.gfr pos
# an index claiming 2^24 entries (512 MiB) for 6 frames: refused by what
# the file can hold before anything is allocated, rebuilt from the records
refuses "gframe verify: the end record's count of 2^24 frames" \
    "^gframe verify: index-claims-2e24.gfr: record 9 at byte [0-9]+: malformed record \(end record counts do not match the stream\)" \
    "$G" verify index-claims-2e24.gfr
[ "$(times "$G" dump --fields pos --from 0.02 index-claims-2e24.gfr)" = "0.02 0.029999999999999999 0.040000000000000001 0.050000000000000003 " ]
ok $? "gframe dump --from 0.02 seeks without holding the 512 MiB index: $(times "$G" dump --fields pos --from 0.02 index-claims-2e24.gfr)"
c_run "$G" dump --fields pos --from 0.02 index-claims-2e24.gfr
ok $s "... within 512 MB (status $s)"
py_passes "window(0.02, 0.05) seeks the same" window index-claims-2e24.gfr 0.02 0.05

# ---- item 9: recover under a memory limit ------------------------------------------
# an intact input that cannot be read in the memory given: an error exit and
# no output, never an empty "recovered" stream and exit 0
rm -f rec.gfr
if limited "gframe recover under 150 MB"; then
    run 153600 60 "$G" recover -o rec.gfr grains-2e26.gfr
    check_refusal "gframe recover: out of memory is an error exit, said once" \
        "^gframe recover: grains-2e26.gfr: record 1 at byte 176: out of memory \(inflating a block of 67108864 grains' positions needs 192 MiB\)"
    [ ! -e rec.gfr ]
    ok $? "... and no output is left"
fi
passes "gframe recover of the same with memory enough: a copy" "$G" recover -o rec.gfr grains-2e26.gfr
passes "... which verifies" "$G" verify rec.gfr
passes "gframe recover of the valid stream" "$G" recover -o recv.gfr valid.gfr
"$G" dump recv.gfr 2>/dev/null | grep -v '^#' >recv.txt && "$G" dump valid.gfr | grep -v '^#' | cmp -s - recv.txt
ok $? "... copies every frame"

# ---- item 12: an index whose middle lies -----------------------------------------
for f in index-middle-reversed index-time-lie index-offset-lie index-at-checkpoint; do
    [ "$(times "$G" dump --fields pos --from 0.05 --to 0.08 $f.gfr)" = "0.050000000000000003 0.059999999999999998 0.070000000000000007 0.080000000000000002 " ]
    ok $? "$f.gfr: gframe dump --from 0.05 --to 0.08 gives t = 0.05 .. 0.08 ($(times "$G" dump --fields pos --from 0.05 --to 0.08 $f.gfr))"
    c_run "$BIN/msd" --from 0.05 --to 0.08 $f.gfr
    [ $s -eq 0 ] && grep -q '^# frames: 4$' out.txt
    ok $? "$f.gfr: msd --from 0.05 --to 0.08 holds 4 frames"
    "$G" dump --fields pos --from 0.06 --to 0.06 $f.gfr >one.txt 2>&1 && "$G" dump --fields pos valid.gfr |
        awk '$1 == "0.059999999999999998"' | cmp -s - <(grep -v '^#' one.txt)
    ok $? "$f.gfr: gframe dump --from 0.06 --to 0.06 gives that frame's values"
    refuses "$f.gfr: gframe verify reports the index" \
        "^gframe verify: $f.gfr: record 15 at byte 3398: malformed record \(index entry [0-9]+ names byte [0-9]+, t = [0-9.]+ s; frame [0-9]+ of the stream is at byte [0-9]+, t = [0-9.]+ s\)" \
        "$G" verify $f.gfr
    py_passes "$f.gfr: by index (run[5] ...) and iteration, the frames as encoded" expect $f.gfr $f.expect
    py_run window $f.gfr 0.05 0.08
    [ "$(tr '\n' ' ' <out.txt)" = "0.050000000000000003 0.059999999999999998 0.070000000000000007 0.080000000000000002 " ] || [ -z "$PY" ]
    ok $? "python: $f.gfr: window(0.05, 0.08) gives t = 0.05 .. 0.08 ($(tr '\n' ' ' <out.txt))"
    py_run index $f.gfr 5
    [ "$(cat out.txt)" = 0.050000000000000003 ] || [ -z "$PY" ]
    ok $? "python: $f.gfr: run[5] is the frame at t = 0.05 ($(cat out.txt))"
done

# ---- item 13: non-finite and absurd values ---------------------------------------
nan="record 4 at byte 841: frame at t = 0.02 s \(step 2000\): grain 1's position is not finite \(nan, 1.0858000000000001, 0.22\)"
for cmd in msd rdf "gframe xyz" "gframe cat -o nan.gfr"; do
    # shellcheck disable=SC2086
    refuses "${cmd%% -o*}: a NaN position is refused, naming frame and grain" "^${cmd%% -o*}: nan-pos.gfr: $nan" $BIN/$cmd nan-pos.gfr
done
[ ! -e nan.gfr ]
ok $? "gframe cat leaves no output"
refuses "gframe verify reports it" \
    "^gframe verify: nan-pos.gfr: record 4 at byte 841: malformed record \(frame at t = 0.02 s: grain 1's position x is not a finite number\)" \
    "$G" verify nan-pos.gfr
passes "gframe dump prints it as stored" "$G" dump nan-pos.gfr
grep -q '^0.02 1 nan ' out.txt
ok $? "... as nan"
py_refuses "stack('pos') refuses it" "nan-pos.gfr: $nan" stack nan-pos.gfr pos
py_refuses "run[2].check() names it" "nan-pos.gfr: $nan" check nan-pos.gfr 2
py_passes "run[1].check() passes the frame before" check nan-pos.gfr 1
py_passes "iteration gives it as stored" iter nan-pos.gfr
inf="record 5 at byte 974: frame at t = 0.03 s \(step 3000\): grain 2's velocity is not finite \(1.059999942779541, inf, 0.019999999552965164\)"
refuses "vdf: an infinite velocity" "^vdf: inf-vel.gfr: $inf" "$BIN/vdf" --blocks 2 inf-vel.gfr
refuses "msd --vacf: the same" "^msd: inf-vel.gfr: $inf" "$BIN/msd" --vacf inf-vel.gfr
refuses "gframe xyz: the same" "^gframe xyz: inf-vel.gfr: $inf" "$G" xyz inf-vel.gfr
refuses "gframe verify reports it" "grain 2's velocity y is not a finite number" "$G" verify inf-vel.gfr
py_refuses "stack('vel') refuses it" "inf-vel.gfr: $inf" stack inf-vel.gfr vel
far="record 4 at byte 841: frame at t = 0.02 s \(step 2000\): grain 1 is at x = 1.0000000000000001e\+300 cm, beyond the \+-1e\+07 cm any unwrapped trajectory stays within"
for cmd in msd rdf "gframe xyz"; do
    # shellcheck disable=SC2086
    refuses "$cmd: x = 1e300 cm is refused, not wrapped" "^$cmd: far-pos.gfr: $far" $BIN/$cmd far-pos.gfr
done
passes "gframe verify: a finite position is valid" "$G" verify far-pos.gfr
passes "gframe cat copies it as it is (f64)" "$G" cat -o far.gfr far-pos.gfr
refuses "gframe cat --encoding quant: too large for the quantum, named" \
    "^gframe cat: far-pos.gfr: record 4 at byte 841: frame at t = 0.02 s \(step 2000\): a value too large for the quant encoding's quantum" \
    "$G" cat --encoding quant -o farq.gfr far-pos.gfr
py_refuses "stack('pos') refuses it" "far-pos.gfr: $far" stack far-pos.gfr pos
refuses "gframe verify: a quantum of 2^1000 (Q q overflows)" \
    "^gframe verify: huge-quantum.gfr: record 2 at byte 297: malformed record \(block values\)" "$G" verify huge-quantum.gfr
py_refuses "the same" "huge-quantum.gfr: record 2 at byte 297: malformed record \(block values\)" iter huge-quantum.gfr

# ---- item 16: the order gframe(5) prescribes ---------------------------------------
order() { # STREAM PATTERN: gframe verify, gframe dump and the Python reader refuse it
    refuses "gframe verify: $1" "^gframe verify: $1.gfr: $2" "$G" verify "$1.gfr"
    refuses "gframe dump: $1" "^gframe dump: $1.gfr: $2" "$G" dump "$1.gfr"
    py_refuses "$1" "$1.gfr: $2" iter "$1.gfr"
}
order frame-after-index "record 15 at byte 3362: malformed record \(a frame record after the index record\)"
order end-index-past "record 16 at byte 3617: malformed record \(the end record puts the index at byte 13617, it is at byte 3398\)"
order end-index-not-index "record 16 at byte 3617: malformed record \(the end record puts the index at byte 221, it is at byte 3398\)"
order duplicate-frame "record 7 at byte 1507: malformed record \(a duplicate frame: the time and step of the frame before it\)"

# ---- smaller: version 0.0 ---------------------------------------------------------
v0="record 0 at byte 0: malformed record \(stream header: format version 0.0 does not exist: the first is 1.0\)"
refuses "gframe verify: version 0.0 is no newer major" "^gframe verify: version-0.0.gfr: $v0" "$G" verify version-0.0.gfr
py_refuses "the same" "version-0.0.gfr: $v0" iter version-0.0.gfr
refuses "gframe verify: version 2.0 is a newer major" \
    "^gframe verify: version-2.0.gfr: record 0 at byte 0: stream written by a newer major format version \(format 2.0; this library reads major version 1\)" \
    "$G" verify version-2.0.gfr

# ---- smaller: a resume against a swapped output ------------------------------------
# the checkpoint vouches for the output's first bytes and their CRC32: another
# stream put in its place is named as such, with those bytes, and left alone
S=$BIN/gransim
"$S" --L 4 --n 10 --transient 0 --time 0.3 --every 0.01 --checkpoint ck --checkpoint-every 0.1 -q -o a.gfr &&
    "$S" --L 4 --n 10 --seed 7 --transient 0 --time 0.3 --every 0.01 -q -o other.gfr && cp ck.prev mid.ck
ok $? "a run with checkpoints, and another"
vouch='does not hold the [0-9]+ bytes \(CRC32 [0-9a-f]{8}\) the checkpoint vouches for \(its records do not end there: another stream, or one changed\)'
head -c 13000 other.gfr >a.gfr && cp a.gfr swapped.gfr && cp mid.ck ck1
run - 120 "$S" --resume ck1 --checkpoint ck1 -q
check_refusal "resume with another stream's unfinished output in place: named, with the bytes vouched for" "^gransim: .*a.gfr: $vouch"
cmp -s a.gfr swapped.gfr
ok $? "... and left as it was"
cp other.gfr a.gfr && cp ck ck2
run - 120 "$S" --resume ck2 --checkpoint ck2 -q
check_refusal "resume of the finished run with another complete stream in place (it exited 0)" \
    "^gransim: .*a.gfr: .*\(CRC32 [0-9a-f]{8}\) the checkpoint vouches for \(those bytes have another CRC32: another stream, or one changed\)"
cmp -s a.gfr other.gfr
ok $? "... and left as it was"

finish
