#!/usr/bin/env bash
# no_cycles.sh -- the library's files call each other without cycles, and its
# layers stay apart.  TAP.
#
# A file "uses" another when its object file needs a symbol the other one
# defines (nm: U against T/D/B/R).  Read from the objects the build made, not
# from the sources, so a call hidden behind a macro or an inline function is
# counted as the linker sees it.  Then:
#   - the graph of uses has no cycle (tsort finds none), so each file can be
#     read and tested knowing only those below it;
#   - the format library (gf_*) uses no simulator (gs_*) or tool helper
#     (gt_*) file, and the simulator uses no format or tool helper file: the
#     format needs only zlib, the simulator only libm.
. "$(dirname "$0")/tap.bash"
BUILD=${GRANULAR_BUILD:-build}
case $BUILD in /*) ;; *) BUILD=$PWD/$BUILD ;; esac
if ! command -v nm >/dev/null || ! command -v tsort >/dev/null; then
    echo "1..0 # skip nm or tsort missing (binutils, coreutils)"
    exit 0
fi
objs=$(ls "$BUILD"/lib/*.o 2>/dev/null)
if [ -z "$objs" ]; then
    echo "Bail out! no objects in $BUILD/lib: build with make first"
    exit 1
fi
tap_tmp no_cycles
for o in $objs; do
    f=$(basename "$o" .o)
    nm -g --defined-only "$o" | awk -v f="$f" 'NF == 3 { print $3, f }'
done | sort -k1,1 >defs
for o in $objs; do
    f=$(basename "$o" .o)
    nm -g --undefined-only "$o" | awk -v f="$f" '{ print $NF, f }'
done | sort -k1,1 >uses
# edges "user provider", one per pair of files
join defs uses | awk '$2 != $3 { print $3, $2 }' | sort -u >edges
nedges=$(wc -l <edges)
[ "$nedges" -gt 5 ]
ok $? "the objects' symbols give a graph of $nedges uses between $(echo "$objs" | wc -w) files"

# tsort prints "input contains a loop" and the loop's members on stderr
(awk '{ print $1, $2 } END { }' edges; for o in $objs; do b=$(basename "$o" .o); echo "$b $b"; done) |
    tsort >order 2>loops
if [ -s loops ]; then
    ok 1 "no cycle between the library's files"
    diag loops
else
    ok 0 "no cycle between the library's files"
fi

awk '$1 ~ /^gf_/ && $2 !~ /^gf_/' edges >bad
ok $([ -s bad ] && echo 1 || echo 0) "the format library (gf_*) uses only its own files"
[ -s bad ] && diag bad
awk '$1 ~ /^gs_/ && $2 !~ /^gs_/' edges >bad
ok $([ -s bad ] && echo 1 || echo 0) "the simulator (gs_*) uses only its own files"
[ -s bad ] && diag bad
# the integrators are peers over the force kernel: neither calls the other
awk '($1 == "gs_plain" && $2 == "gs_jump") || ($1 == "gs_jump" && $2 == "gs_plain")' edges >bad
ok $([ -s bad ] && echo 1 || echo 0) "the plain and jump integrators do not call each other"
[ -s bad ] && diag bad
finish
