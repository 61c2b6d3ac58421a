# stress.bash -- sourced by every script of tests/stress: the programs, a
# scratch directory, the TAP helpers (tests/tap.bash), and the checks every case
# shares (a stream that verifies, holds only finite numbers and keeps every
# grain between the plates; largest overlaps against a bound worked out from
# the speeds).  The physics used for expectations is in model.awk, written
# from doc/model.md and gransim(1), never from the simulator's output.

. "$(dirname "$0")/../tap.bash"
tap_bin
HERE=$(cd "$(dirname "$0")" && pwd)
S=$BIN/gransim
G=$BIN/gframe
M=$BIN/mksubstrate
tap_need "$S" "$G" "$M"
tap_tmp stress
AWKLIB=$(cat "$HERE/model.awk")


# awkm [-v NAME=VALUE...] PROGRAM [FILE...]: awk with the model's functions
# (model.awk) before PROGRAM
awkm() {
    local vars=()
    while [ "$1" = -v ]; do
        vars+=(-v "$2")
        shift 2
    done
    local prog=$1
    shift
    awk "${vars[@]}" "$AWKLIB
$prog" "$@"
}
# calc EXPR: print the value of an awk expression (17 digits), model loaded
calc() { awkm "BEGIN { model_init(); printf \"%.17g\n\", $1 }"; }
# cmp_le A B: exit 0 when A <= B (numbers)
cmp_le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && b != "" && a + 0 <= b + 0) }'; }
# get KEY "k1 v1 k2 v2 ...": the value after KEY
get() { echo "$2" | awk -v k="$1" '{ for (i = 1; i < NF; i++) if ($i == k) { print $(i + 1); exit } }'; }
# fmt X: a number with 3 significant digits
fmt() { awk -v x="$1" 'BEGIN { printf "%.3g", x }'; }

# A small version of the paper's floor: 256 scatterers in a 4 cm box
# (phi_hs 0.503), 16 grains at the default phi 0.15.
substrate() {
    [ -f sub.gfr ] || "$M" --L 4 --n 256 --seed 3 -q -o sub.gfr || {
        echo "Bail out! mksubstrate failed"
        exit 1
    }
}

# sim NAME ARGS...: gransim ARGS -o NAME.gfr, stderr in NAME.err, status in
# NAME.rc; returns the status
sim() {
    local name=$1
    shift
    "$S" "$@" -o "$name.gfr" 2>"$name.err"
    local s=$?
    echo $s >"$name.rc"
    return $s
}
# text NAME: the number lines of NAME.gfr as NAME.txt
text() { "$G" dump "$1.gfr" 2>/dev/null | grep -v '^#' >"$1.txt"; }
# largest NAME TYPE: the summary's largest overlap of TYPE (sphere-sphere,
# sphere-scatterer, sphere-floor, sphere-ceiling), as a fraction of sigma
largest() { awk -v t="$2" '$1 == "gransim:" && $2 == t && /largest overlap/ { print $(NF - 1) }' "$1.err"; }
# scan NAME AMPLITUDE GAP XIB: gframe verify, then scan.awk over the dump;
# prints "verify S frames N ... wmax W"
scan() {
    "$G" verify -q "$1.gfr" 2>/dev/null
    local v=$?
    [ -f "$1.txt" ] || text "$1"
    echo "verify $v $(awkm -v A="$2" -v GAP="$3" -v XIB="$4" "$(cat "$HERE/scan.awk")" "$1.txt")"
}
# sane SCAN: the scan found a sound stream of finite numbers, every grain
# between the plates
sane() { [ "$(get verify "$1")" = 0 ] && [ "$(get bad "$1")" = 0 ] && [ "$(get out "$1")" = 0 ] && [ "$(get frames "$1")" -gt 0 ]; }

# Overlap bounds from speeds.  A contact that begins at normal speed v
# overlaps at most v t_n/pi (model.awk).  With frames every DT_FRAME s, a
# grain's speed at the start of a contact is at most the largest frame speed
# vmax plus what gravity and the plate add between frames, (Gamma + 1) g
# DT_FRAME; the plates and scatterers move at up to U = A 2 pi f.  Two grains
# close at up to twice that, a grain and a wall at that plus U.  (Static
# loads add m g/kappa ~ 5e-7 cm.)
# bound_wall VMAX A GAMMA DT_FRAME / bound_pair ...: in units of sigma
bound_wall() { calc "overlap_bound($1 + $2 * W + ($3 + 1) * G * $4) / SIGMA + rest_overlap(0.878) * ($3 + 1) / SIGMA"; }
bound_pair() { calc "overlap_bound(2 * ($1 + ($3 + 1) * G * $4)) / SIGMA + rest_overlap(0.878) * ($3 + 1) / SIGMA"; }
# overlaps_ok NAME VMAX A GAMMA DT_FRAME: every largest overlap of the
# summary within its bound; sets OVL to a short report
overlaps_ok() {
    local name=$1 bw bp ss sh sf sc
    bw=$(bound_wall "$2" "$3" "$4" "$5")
    bp=$(bound_pair "$2" "$3" "$4" "$5")
    ss=$(largest "$name" sphere-sphere)
    sh=$(largest "$name" sphere-scatterer)
    sf=$(largest "$name" sphere-floor)
    sc=$(largest "$name" sphere-ceiling)
    OVL="largest overlaps grain $ss, scatterer $sh, floor $sf, ceiling $sc sigma; bounds $(fmt "$bp") (pairs), $(fmt "$bw") (walls) from vmax $(fmt "$2") cm/s"
    cmp_le "$ss" "$bp" && cmp_le "$sh" "$bw" && cmp_le "$sf" "$bw" && cmp_le "$sc" "$bw"
}
# gas_run NAME WHAT AMPLITUDE GAMMA V TIME OPTIONS...: gransim --L 4
# OPTIONS for TIME s from placement, frames every 1e-4 s; one assertion that
# it exits 0, its stream is sane (scan's overlap allowance that of a
# contact at V cm/s) and every largest overlap is within its bound; WHAT
# begins the description
gas_run() {
    local name=$1 what=$2 a=$3 gamma=$4 v=$5 time=$6 s sc o start
    shift 6
    start=$(date +%s)
    sim "$name" --L 4 "$@" --transient 0 --time "$time" --every 1e-4
    s=$?
    sc=$(scan "$name" "$a" 0.754 "$(calc "overlap_bound($v)")")
    overlaps_ok "$name" "$(get vmax "$sc")" "$a" "$gamma" 1e-4
    o=$?
    [ $s -eq 0 ] && sane "$sc" && [ $o -eq 0 ]
    ok $? "$what, $time s (exit $s, $(($(date +%s) - start)) s wall): $(get frames "$sc") frames verify, no NaN, heights above the floor $(fmt "$(get hmin "$sc")") .. $(fmt "$(get hmax "$sc")") cm inside the plates; $OVL"
    [ $s -ne 0 ] && diag "$name.err"
}
# one_line NAME PATTERN: NAME.err holds exactly one 'gransim: ' line, which
# matches PATTERN, and otherwise only the usage hint
one_line() {
    local lines other
    lines=$(grep -c '^gransim: ' "$1.err")
    other=$(grep -v '^gransim: ' "$1.err" | grep -vcx "Try 'gransim --help' for more information.")
    [ "$lines" -eq 1 ] && [ "$other" -eq 0 ] && grep '^gransim: ' "$1.err" | grep -Eq -- "$2"
}
