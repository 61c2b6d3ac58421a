#!/usr/bin/env bash
# rdf_cli.sh -- rdf as a user meets it: input from files, several files and
# pipes, the time window, output to a file, realisations given as file
# groups, and refusals with their messages and exit codes (0 ok, 1 data
# error, 2 usage error).  The numbers themselves are checked in rdf.c.  TAP
# for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/rdf_cli.sh
#
# The streams are small and written by awk through gframe pack.

. "$(dirname "$0")/tap.bash"
tap_bin
R=$BIN/rdf
G=$BIN/gframe
if [ ! -x "$R" ] || [ ! -x "$G" ]; then
    echo "Bail out! no $R or $G: build them with make, or set GRANULAR_BIN"
    exit 1
fi

tap_tmp rdf_cli

rows() { grep -v '^#' "$1"; }
key() { awk -v k="# $1:" 'index($0, k) == 1 { print substr($0, length(k) + 2); exit }' "$2"; }

# ---- streams -------------------------------------------------------------
# mk FIRST LAST [SCENE...]: NG grains, frames FIRST..LAST at t = 0.5 f, in a
# box of side 4, sigma 0.5, as text for gframe pack.
NG=12
mk() {
    local first=$1 last=$2
    shift 2
    for kv in "$@"; do echo "# $kv"; done
    awk -v first="$first" -v last="$last" -v ng=$NG 'BEGIN {
        print "# columns: t id x y z"
        for (f = first; f <= last; f++)
            for (i = 0; i < ng; i++)
                printf "%.17g %d %.17g %.17g 0.3\n", 0.5 * f, i,
                    4 * ((i * 0.618034 + f * 0.1357) % 1) - 4 + 0.37 * sin(i * f),
                    4 * ((i * 0.414214 + f * 0.2468) % 1) + 8 + 0.29 * cos(i + f)
    }'
}
mk 0 9 "L = 4" "sigma = 0.5" >t.txt && "$G" pack --encoding f64 -o t.gfr t.txt
mk 0 4 "L = 4" "sigma = 0.5" >a.txt && "$G" pack --encoding f64 -o a.gfr a.txt
mk 5 9 "L = 4" "sigma = 0.5" >b.txt && "$G" pack --encoding f64 -o b.gfr b.txt
mk 0 9 "sigma = 0.5" >noL.txt && "$G" pack --encoding f64 -o noL.gfr noL.txt
mk 0 9 "L = 4" >nosigma.txt && "$G" pack --encoding f64 -o nosigma.gfr nosigma.txt
mk 0 0 "L = 4" "sigma = 0.5" >one.txt && "$G" pack --encoding f64 -o one.gfr one.txt
ok $? "test streams written with gframe pack"

# ---- reading ---------------------------------------------------------------
"$R" t.gfr >t.out 2>t.err
s=$?
[ $s -eq 0 ] && [ ! -s t.err ] && [ "$(key frames t.out)" = 10 ] && [ "$(key grains t.out)" = $NG ] &&
    [ "$(key L t.out)" = 4 ] && [ "$(key sigma t.out)" = 0.5 ] && [ "$(rows t.out | wc -l)" -eq 200 ]
ok $? "a file: 10 frames of $NG grains, L 4, sigma 0.5, 200 bins of 0.02 to L/2 = 4 sigma (status $s)"
[ $s -ne 0 ] && diag t.err

grep -q '^# rdf (granular ' t.out && grep -q '^# command: .*rdf t.gfr$' t.out && grep -q '^# input: t.gfr$' t.out &&
    grep -q '^# scene: L = 4$' t.out && grep -q '^# history: gframe ' t.out && grep -q '^# columns: r (sigma' t.out
ok $? "the header: program, command, input, scene, history, columns"

for k in grains frames L sigma g-contact realisations; do
    [ -n "$(key "$k" t.out)" ] || echo "# no summary line # $k:"
done | grep -q . && s=1 || s=0
ok $s "the summary lines grains, frames, L, sigma, g-contact, realisations"

awk '!/^#/ { if (NF != 4) bad = 1; if ($4 !~ /^[0-9]+$/) bad = 1 } END { exit bad }' t.out
ok $? "every row has 4 columns, pairs an integer"

cat t.gfr | "$R" >pipe.out 2>pipe.err && diff <(rows t.out) <(rows pipe.out) >/dev/null &&
    grep -q '^# input: -$' pipe.out
ok $? "standard input gives the same table"
"$R" - <t.gfr >dash.out 2>&1 && diff <(rows t.out) <(rows dash.out) >/dev/null
ok $? "'-' is standard input"

"$R" a.gfr b.gfr >ab.out 2>ab.err && diff <(rows t.out) <(rows ab.out) >/dev/null && [ "$(key frames ab.out)" = 10 ]
ok $? "two files in order are one trajectory: the same table as the whole"

"$R" --from 1 --to 3 t.gfr >w.out 2>&1 && [ "$(key frames w.out)" = 5 ]
ok $? "--from 1 --to 3 keeps the 5 frames at 1, 1.5, ... 3 s ($(key frames w.out))"
"$R" --every 3 t.gfr >e.out 2>&1 && [ "$(key frames e.out)" = 4 ]
ok $? "--every 3 keeps 4 of the 10 frames ($(key frames e.out))"

"$R" -o out.txt t.gfr >stdout.txt 2>o.err && [ ! -s stdout.txt ] && diff <(rows t.out) <(rows out.txt) >/dev/null &&
    [ "$(ls | grep -c 'out.txt.tmp')" -eq 0 ]
ok $? "-o FILE writes the table there (nothing on stdout, no temporary file left)"

"$R" t.gfr 2>head.err | head -n 1 >/dev/null
s=${PIPESTATUS[0]}
[ "$s" -eq 0 ] && [ ! -s head.err ]
ok $? "a reader that stops early (| head -1) ends rdf quietly (status $s)"

# ---- realisations ----------------------------------------------------------
"$R" --ensemble a.gfr,b.gfr t.gfr >ens.out 2>ens.err
s=$?
[ $s -eq 0 ] && [ "$(key realisations ens.out)" = 2 ] && [ "$(key frames ens.out)" = 20 ] &&
    [ "$(grep -c '^# input realisation:' ens.out)" = 2 ] &&
    awk 'NR == FNR { if (!/^#/) { g[++i] = $2; c[i] = $4 } next }
         !/^#/ { j++; if ($2 != g[j] || $3 != 0 || $4 != 2 * c[j]) bad = 1 } END { exit bad || j != i }' t.out ens.out
ok $? "--ensemble a.gfr,b.gfr t.gfr: two equal realisations, the second a file group: g as one, error 0, pairs doubled (status $s)"
[ $s -ne 0 ] && diag ens.err

# the man page's awk recipe for averaging outputs agrees with --ensemble
"$R" a.gfr >a.out 2>/dev/null && "$R" b.gfr >b.out 2>/dev/null && "$R" --ensemble a.gfr b.gfr >ab2.out 2>/dev/null &&
    awk 'FNR == 1 { i = 0 }
         !/^#/ { i++; r[i] = $1; s[i] += $2; q[i] += $2 * $2; n[i]++ }
         END { for (k = 1; k in r; k++) { m = s[k] / n[k]
               printf "%.17g %.17g %.17g\n", r[k], m,
                   sqrt((q[k] - n[k] * m * m) / (n[k] * (n[k] - 1))) } }' a.out b.out >avg.txt &&
    awk 'NR == FNR { r[FNR] = $1; g[FNR] = $2; e[FNR] = $3; nr = FNR; next }
         !/^#/ { j++; d = $2 - g[j]; if (d < 0) d = -d; de = $3 - e[j]; if (de < 0) de = -de
                 if ($1 != r[j] || d > 1e-12 * (1 + g[j]) || de > 1e-6 * (1 + e[j])) bad = 1 }
         END { exit bad || j != nr }' avg.txt ab2.out
ok $? "the man page's awk average of two outputs gives what --ensemble gives"

"$R" --ensemble t.gfr >/dev/null 2>ens1.err
s=$?
[ $s -eq 2 ] && grep -q 'at least 2 realisations' ens1.err
ok $? "--ensemble with one realisation is a usage error (status $s: $(head -1 ens1.err))"

# ---- the stream's L and sigma ---------------------------------------------
"$R" noL.gfr >/dev/null 2>noL.err
s=$?
[ $s -eq 1 ] && grep -q '^rdf: noL.gfr: the scene has no L: give it with --L$' noL.err
ok $? "a stream without L is refused, naming --L (status $s: $(cat noL.err))"
"$R" --L 4 noL.gfr >noL.out 2>&1 && diff <(rows t.out) <(rows noL.out) >/dev/null
ok $? "and --L 4 supplies it: the same table"
"$R" nosigma.gfr >/dev/null 2>nos.err
s=$?
[ $s -eq 1 ] && grep -q 'the scene has no sigma: give it with --sigma' nos.err
ok $? "a stream without sigma is refused, naming --sigma (status $s)"
"$R" --sigma 0.5 nosigma.gfr >nos.out 2>&1 && diff <(rows t.out) <(rows nos.out) >/dev/null
ok $? "and --sigma 0.5 supplies it"
"$R" --L 5 t.gfr >/dev/null 2>con.err
s=$?
[ $s -eq 2 ] && grep -q 'contradicts' con.err
ok $? "--L contradicting the stream's L is a usage error (status $s: $(head -1 con.err))"

# ---- refusals --------------------------------------------------------------
"$R" one.gfr >/dev/null 2>one.err
s=$?
[ $s -eq 1 ] && grep -q '1 frame in the window: the block error needs at least 2' one.err
ok $? "a single frame is refused: the error needs 2 (status $s: $(cat one.err))"
"$R" --from 100 t.gfr >/dev/null 2>none.err
s=$?
[ $s -eq 1 ] && grep -q 'no frame in the window' none.err
ok $? "an empty window is refused (status $s: $(cat none.err))"

size=$(wc -c <t.gfr)
head -c $((size / 2)) t.gfr >cut.gfr
"$R" cut.gfr >/dev/null 2>cut.err
s=$?
[ $s -eq 1 ] && grep -q '^rdf: cut.gfr: record [0-9]* at byte [0-9]*: ' cut.err
ok $? "a truncated stream: exit 1 with the file, record and offset (status $s: $(cat cut.err))"
"$R" missing.gfr >/dev/null 2>miss.err
s=$?
[ $s -eq 1 ] && grep -q 'missing.gfr' miss.err
ok $? "a missing file: exit 1 (status $s: $(cat miss.err))"
"$R" -o /nonexistent/dir/out.txt t.gfr >/dev/null 2>nod.err
s=$?
[ $s -eq 1 ] && grep -q '/nonexistent/dir/out' nod.err
ok $? "an output that cannot be created: exit 1 (status $s)"

awk 'BEGIN { print "# L = 4"; print "# sigma = 0.5"; print "# columns: t id x y z"
             for (f = 0; f < 3; f++) print 0.5 * f, 0, 1, 1, 0 }' >single.txt && "$G" pack -o single.gfr single.txt
"$R" single.gfr >/dev/null 2>single.err
s=$?
[ $s -eq 1 ] && grep -q '1 grain: g(r) needs at least 2' single.err
ok $? "a single grain is refused (status $s: $(cat single.err))"

awk 'BEGIN { print "# L = 4"; print "# sigma = 0.5"; print "# columns: t id vx vy vz"
             for (f = 0; f < 3; f++) for (i = 0; i < 3; i++) print 0.5 * f, i, 1, 1, 0 }' >vel.txt &&
    "$G" pack -o vel.gfr vel.txt
"$R" vel.gfr >/dev/null 2>vel.err
s=$?
[ $s -eq 1 ] && grep -q 'has no positions' vel.err
ok $? "a stream without positions is refused (status $s: $(cat vel.err))"

usage() { # DESCRIPTION ARGS...: exit 2 with a "Try" hint
    local desc=$1
    shift
    "$R" "$@" t.gfr >/dev/null 2>u.err
    local st=$?
    [ $st -eq 2 ] && grep -q "^Try 'rdf --help'" u.err
    ok $? "$desc: usage error (status $st: $(head -1 u.err))"
}
usage "--rmax beyond L/2" --rmax 4.5
usage "--method cells with fewer than 3 cells" --method cells
usage "--method bogus" --method bogus
usage "--bin 0" --bin 0
usage "--bin abc" --bin abc
usage "--blocks 1" --blocks 1
usage "--from after --to" --from 3 --to 1
usage "an unknown option" --frobnicate

"$R" --rmax 4 t.gfr >/dev/null 2>&1
ok $? "--rmax = L/(2 sigma) exactly is accepted"

"$R" --help >help.out 2>&1 && grep -q '^Usage: rdf ' help.out && grep -q -- '--ensemble' help.out
ok $? "--help prints the usage and the options"
"$R" --version >version.out 2>&1 && grep -q '^rdf (granular) ' version.out
ok $? "--version"

finish
