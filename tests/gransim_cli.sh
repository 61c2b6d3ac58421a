#!/usr/bin/env bash
# gransim_cli.sh -- the gransim command line as a user meets it: bad input
# refused with one clear message and the right exit status, and the things
# that must just work (help, version, pipes, the start-up report, the scene
# of the output holding the resolved parameters).  TAP for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/gransim_cli.sh
#
# Exit statuses (gtool.h, gransim(1)): 0 success, also when the reader of
# standard output goes away early (SIGPIPE is ignored, EPIPE ends the run
# quietly); 1 a data or runtime error (a file missing or damaged, grains that
# cannot be placed, a substrate for another box); 2 a usage error (an option
# out of range or malformed, an unstable time step, binary to a terminal).
# Every refusal is one stderr line `gransim: what: why`; a usage error adds
# the hint line "Try 'gransim --help' for more information.".  A refused run
# leaves an existing output file as it was.

. "$(dirname "$0")/tap.bash"
tap_bin
S=$BIN/gransim
G=$BIN/gframe
M=$BIN/mksubstrate
tap_need "$S" "$G" "$M"

tap_tmp gransim_cli

# scene FILE KEY: a scene value as gframe info prints it ("  key = value")
scene() { "$G" info "$1" 2>/dev/null | awk -v k="$2" '$1 == k && $2 == "=" { print $3; exit }'; }
# near A B TOL: |A - B| <= TOL |B| (TOL absolute when B is 0)
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; if (s == 0) s = 1; exit !(a != "" && d <= t * s) }'; }

"$M" --L 4 --n 256 --seed 3 -o sub.gfr 2>/dev/null || {
    echo "Bail out! mksubstrate failed"
    exit 1
}
# a short run: 16 grains (phi 0.15), three frames
BASE=(--L 4 --substrate sub.gfr --transient 0 --time 0.01 --every 0.005 -o out.gfr)
# a contact far shorter than t_n (--restitution real near its floor needs a
# tiny nominal e_n) is warned about; the defaults are not
"$S" "${BASE[@]}" --n 2 --restitution real --en 0.14 2>short.err >/dev/null
s=$?
[ $s -eq 0 ] && grep -q '^gransim: sphere-sphere contacts last only [0-9.]* steps' short.err
ok $? "--restitution real --en 0.14 runs (exit $s) and warns: $(grep -o "last only [0-9.]* steps" short.err | head -1)"
"$S" "${BASE[@]}" --n 2 2>default.err >/dev/null
! grep -q 'contacts last only' default.err
ok $? "the defaults give no such warning"

# refused STATUS PATTERN DESCRIPTION ARGS...: gransim ARGS exits STATUS with
# exactly one stderr line, starting 'gransim: ' and matching PATTERN (plus
# the hint line for a usage error), and leaves the existing out.gfr alone
refused() {
    local want=$1 pat=$2 desc=$3 s lines hint other
    shift 3
    printf 'precious' >out.gfr
    "$S" "$@" >stdout.txt 2>err.txt
    s=$?
    lines=$(grep -c '^gransim: ' err.txt)
    hint=$(grep -cx "Try 'gransim --help' for more information." err.txt)
    other=$(($(wc -l <err.txt) - lines - hint))
    [ $s -eq "$want" ] && [ "$lines" -eq 1 ] && [ "$other" -eq 0 ] && [ "$hint" -eq $((want == 2)) ] &&
        grep '^gransim: ' err.txt | grep -Eq -- "$pat" && [ "$(cat out.gfr)" = precious ] && [ ! -s stdout.txt ]
    ok $? "$desc: exit $want, one message (status $s: $(head -1 err.txt))"
    [ $s -ne "$want" ] && diag err.txt
}

# ---- a hand-made initial state that overlaps ---------------------------------
awk 'BEGIN { print "# L = 4"; print "# sigma = 0.44"; print "# columns: t id x y z vx vy vz"
             print 0, 0, 1, 1, 0.5, 0, 0, 0; print 0, 1, 1.43, 1, 0.5, 0, 0, 0; print 0, 2, 3, 3, 0.5, 0, 0, 0 }' >ov.txt
awk 'BEGIN { print "# L = 4"; print "# sigma = 0.44"; print "# columns: t id x y z vx vy vz"
             print 0, 0, 1, 1, 0.5, 0, 0, 0; print 0, 1, 1.5, 1, 0.5, 0, 0, 0; print 0, 2, 3, 3, 0.5, 0, 0, 0 }' >apart.txt
"$BIN/gframe" pack -o ov.gfr ov.txt && "$BIN/gframe" pack -o apart.gfr apart.txt
"$S" --init ov.gfr --L 4 --transient 0 --time 0.01 -q -o ov-run.gfr 2>ov.err
s=$?
# two grains 0.43 cm apart: an overlap of 0.01 cm = 0.0227 sigma
[ $s -eq 0 ] && grep -q "^gransim: warning: ov.gfr: the initial state overlaps (sphere-sphere) by 0.0227 sigma" ov.err
ok $? "--init with two grains 0.43 cm apart (0.0227 sigma into each other) warns, even with -q, and runs (status $s)"
"$S" --init apart.gfr --L 4 --transient 0 --time 0.01 -q -o apart-run.gfr 2>apart.err
s=$?
[ $s -eq 0 ] && ! grep -q "overlaps" apart.err
ok $? "--init with grains apart gives no overlap warning (status $s)"

# ---- the scene ------------------------------------------------------------------
refused 2 'cannot lie flat|0\.9069' "--phi 0.95 (beyond close packing)" "${BASE[@]}" --phi 0.95
start=$(date +%s)
refused 1 'cannot place' "--phi 0.85 with a 0.5 cm gap (too dense to place between the plates)" "${BASE[@]}" --phi 0.85 --gap 0.5
refused 1 'cannot place' "--phi 0.85 with the default gap" "${BASE[@]}" --phi 0.85
# (a guard against a hang in the placement loop, not a speed test)
[ $(($(date +%s) - start)) -le 120 ]
ok $? "placements that cannot succeed end, refused ($(($(date +%s) - start)) s for both)"
refused 2 'gap' "--gap 0.4, smaller than sigma 0.44" "${BASE[@]}" --gap 0.4
refused 1 'sub\.gfr.*L = 4.*L = 5' "--L 5 with a substrate made for L = 4" "${BASE[@]}" --L 5
refused 1 'no-such-substrate\.gfr' "--substrate of a file that does not exist" "${BASE[@]}" --substrate no-such-substrate.gfr

# ---- contacts -------------------------------------------------------------------
refused 2 "--en': 0 is out of range \\(0, 1\\]" "--en 0" "${BASE[@]}" --en 0
refused 2 "--en': 1.5 is out of range \\(0, 1\\]" "--en 1.5 (the same range as for 0)" "${BASE[@]}" --en 1.5
refused 2 "--en-scatterer': 0 is out of range \\(0, 1\\]" "--en-scatterer 0" "${BASE[@]}" --en-scatterer 0
refused 2 '--en' "--en -1" "${BASE[@]}" --en -1
refused 2 "--en.*abc.*not a number" "--en abc" "${BASE[@]}" --en abc
refused 2 '--en-plate' "--en-plate 2" "${BASE[@]}" --en-plate 2
refused 2 '--mu' "--mu -1" "${BASE[@]}" --mu -1
refused 2 'friction.*bogus' "--friction bogus" "${BASE[@]}" --friction bogus
refused 2 'plate-friction.*bogus' "--plate-friction bogus" "${BASE[@]}" --plate-friction bogus
refused 2 'restitution.*bogus' "--restitution bogus" "${BASE[@]}" --restitution bogus
refused 2 'cannot be produced' "--restitution real --en 0.05 (below what the clamped law gives)" "${BASE[@]}" --restitution real --en 0.05

# ---- time -----------------------------------------------------------------------
refused 2 '--transient' "--transient -1" "${BASE[@]}" --transient -1
refused 2 '--time' "--time -1" "${BASE[@]}" --time -1
refused 2 '--every' "--every 0" "${BASE[@]}" --every 0
refused 2 'stability' "--dt 1e-4 (beyond the stability limit)" "${BASE[@]}" --dt 1e-4
refused 2 '--dt' "--dt 0" "${BASE[@]}" --dt 0

# ---- output ---------------------------------------------------------------------
refused 2 'fields' "--fields bogus" "${BASE[@]}" --fields bogus
refused 2 'encoding.*bogus' "--encoding bogus" "${BASE[@]}" --encoding bogus
refused 2 '--no-such-option' "an unknown option" "${BASE[@]}" --no-such-option 3
refused 2 'extra\.gfr' "an extra positional argument" "${BASE[@]}" extra.gfr

if command -v script >/dev/null 2>&1 && script -qec true /dev/null </dev/null >/dev/null 2>&1; then
    script -qec "$S --L 4 --substrate $tmp/sub.gfr --transient 0 --time 0.01" /dev/null </dev/null >tty.out 2>&1
    s=$?
    [ $s -eq 2 ] && grep -q '^gransim: refusing to write a binary stream to a terminal' tty.out
    ok $? "binary output to a terminal is refused with exit 2 (status $s)"
    [ $s -ne 2 ] && diag tty.out
else
    skip "script(1) from util-linux is not available to make a terminal"
fi

# ---- the initial state ------------------------------------------------------------
printf '# L = 4\n# columns: t id x y z vx vy vz\n0 0 1 1 0.4 0 0 0\n0 1 2.5 2 0.4 1 0 0\n0 2 3 3.2 0.4 0 1 0\n' >init.txt
"$G" pack --encoding f64 -o init.gfr init.txt 2>/dev/null
"$S" "${BASE[@]}" --n 3 --init init.gfr -q 2>err.txt && "$G" verify -q out.gfr
ok $? "--init of a good stream runs (the damage checks below are not about the scene)"
size=$(wc -c <init.gfr)
head -c $((size / 2)) init.gfr >cut-frame.gfr
refused 1 'cut-frame\.gfr.*truncated' "--init of a stream cut inside its frame" "${BASE[@]}" --n 3 --init cut-frame.gfr
head -c $((size - 5)) init.gfr >cut-end.gfr
refused 1 'cut-end\.gfr.*truncated' "--init of a stream cut inside its end record (its frame intact)" "${BASE[@]}" --n 3 --init cut-end.gfr
printf 'x y z\n1 2 3\n' >text.gfr
refused 1 'text\.gfr.*not a gframe stream' "--init of a text file" "${BASE[@]}" --n 3 --init text.gfr
sed 's/^0 1 2.5 2 0.4/0 1 2.5 2 0.9/' init.txt | "$G" pack -o high.gfr 2>/dev/null
refused 1 'high\.gfr.*grain 1.*outside the plates' "--init with a grain above the ceiling" "${BASE[@]}" --n 3 --init high.gfr
sed 's/^0 1 2.5 2 0.4/0 1 2.5 2 -0.1/' init.txt | "$G" pack -o low.gfr 2>/dev/null
refused 1 'low\.gfr.*grain 1.*outside the plates' "--init with a grain below the floor" "${BASE[@]}" --n 3 --init low.gfr
# (no L in the text: gframe pack refuses positions spread over more than 4 L)
printf '# columns: t id x y z vx vy vz\n0 0 1 1 0.4 0 0 0\n0 1 1000000000002 2 0.4 10 0 0\n0 2 3 3.2 0.4 0 1 0\n' >far.txt
"$G" pack --encoding f64 -o far.gfr far.txt 2>/dev/null
refused 1 "far\.gfr.*grain 1.*x = 1e\+12 cm.*lost to rounding" "--init with a grain at x = 1e12 cm (a step at 10 cm/s below ulp(x)/2)" "${BASE[@]}" --n 3 --init far.gfr
refused 1 'init\.gfr.*3 grains' "--init of 3 grains for a run of 16" "${BASE[@]}" --init init.gfr --n 16
"$S" "${BASE[@]}" --init init.gfr -q 2>/dev/null && [ "$(scene out.gfr n)" = 3 ]
ok $? "--init without --n or --phi runs the grains the initial state holds (3)"
sed 's/^# L = 4/# L = 5/' init.txt | "$G" pack -o init5.gfr 2>/dev/null
refused 1 'init5\.gfr.*L = 5.*L = 4.*--L 5' "--init of a state for another box (L 5 in a run of L 4)" "${BASE[@]}" --init init5.gfr

# ---- random placement ----------------------------------------------------------------
# mindist L SIGMA POS.txt [SUB.txt]: the smallest grain-grain distance over
# sigma and, with scatterers, the smallest grain-scatterer distance over the
# contact distance (sigma + 0.2)/2 (centres on the floor plane, z = 0 at t =
# 0), minimum image; both must be at least 1 for a start without overlap
mindist() {
    awk -v L="$1" -v sg="$2" '
        function img(d) { d -= L * int(d / L); if (d > L / 2) d -= L; if (d < -L / 2) d += L; return d }
        BEGIN { n = 0; m = 0 }
        FNR == NR { if ($0 !~ /^#/) { x[n] = $3; y[n] = $4; z[n] = $5; n++ }; next }
        $0 !~ /^#/ { sx[m] = $2; sy[m] = $3; m++ }
        END { g = 1e9; for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) {
                  dx = img(x[i] - x[j]); dy = img(y[i] - y[j]); dz = z[i] - z[j]
                  d = sqrt(dx * dx + dy * dy + dz * dz) / sg; if (d < g) g = d }
              s = 1e9; for (i = 0; i < n; i++) for (k = 0; k < m; k++) {
                  dx = img(x[i] - sx[k]); dy = img(y[i] - sy[k])
                  d = sqrt(dx * dx + dy * dy + z[i] * z[i]) / ((sg + 0.2) / 2); if (d < s) s = d }
              printf "%.4f %.4f\n", g, s }' "$3" "${4:-/dev/null}"
}
"$G" dump --substrate sub.gfr >sub.txt 2>/dev/null
bad=""
for seed in 1 2 3 4; do
    "$S" --L 4 --substrate sub.gfr --n 5 --gap 0.5 --seed $seed --transient 0 --time 0.02 --encoding f64 \
        -o low-gap.gfr -q 2>err.txt || bad="$bad seed $seed: $(head -1 err.txt);"
    "$G" dump --fields pos --to 0 low-gap.gfr >pos.txt 2>/dev/null
    d=$(mindist 4 0.44 pos.txt sub.txt)
    awk -v g="${d% *}" -v s="${d#* }" 'BEGIN { exit !(g >= 1 && s >= 1) }' || bad="$bad seed $seed: distances $d;"
done
[ -z "$bad" ]
ok $? "a gap too low for grains to pass over the scatterers (0.5 cm): grains start clear of them and the run goes on${bad:+ ($bad)}"
bad=""
for seed in 1 2 3 4 5 6; do
    "$S" --L 1 --n 4 --seed $seed --transient 0 --time 0 --encoding f64 -o tiny.gfr -q 2>err.txt ||
        bad="$bad seed $seed: $(head -1 err.txt);"
    "$G" dump --fields pos tiny.gfr >pos.txt 2>/dev/null
    d=$(mindist 1 0.44 pos.txt)
    awk -v g="${d% *}" 'BEGIN { exit !(g >= 1) }' || bad="$bad seed $seed: closest pair ${d% *} sigma;"
done
[ -z "$bad" ]
ok $? "in a box only two sigma-cells wide (L = 1 cm) random grains do not overlap${bad:+ ($bad)}"

# ---- checkpoint paths refused at start ------------------------------------------------
mkdir -p ckdir
refused 2 'ckdir.*is a directory' "--checkpoint naming a directory" "${BASE[@]}" --checkpoint ckdir
refused 1 'no-such-dir.*No such file' "--checkpoint in a folder that does not exist" "${BASE[@]}" --checkpoint no-such-dir/x.ckpt

# ---- batch use: progress lines, a reader that leaves ----------------------------------
"$S" --L 4 --substrate sub.gfr --transient 0 --time 10 --progress-every 0.02 -o /dev/null 2>progress.err
s=$?
lines=$(grep -c '^gransim: t = [0-9.]* s ([0-9.]*%), .* simulated s per wall s, ETA' progress.err)
[ $s -eq 0 ] && [ "$lines" -ge 2 ] && ! grep -q $'\r' progress.err
ok $? "stderr not a terminal: a progress line of its own every --progress-every wall seconds ($lines lines, status $s)"
"$S" --L 4 --substrate sub.gfr --transient 0 --time 2 --progress-every 0.05 -q -o /dev/null 2>quiet.err
[ ! -s quiet.err ]
ok $? "-q: no progress lines"
start=$(date +%s.%N)
timeout 60 "$S" --L 4 --substrate sub.gfr --transient 1000 --time 1000 -q | head -c 100 >/dev/null
st=("${PIPESTATUS[@]}")
took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
# (without the check the run would take an hour: 60 s is a hang guard)
[ "${st[0]}" -eq 0 ]
ok $? "gransim | head -c 100 in a long transient stops when head leaves, not after the transient (status ${st[0]}, $took s)"

# ---- the plate-friction law is part of the scene -----------------------------------
"$S" --L 4 --substrate sub.gfr --transient 0 --time 0.01 -q -o contact.gfr 2>/dev/null &&
    "$S" --L 4 --substrate sub.gfr --transient 0 --time 0.01 -q --plate-friction centre -o centre.gfr 2>/dev/null &&
    "$S" --L 4 --substrate sub.gfr --transient 0 --time 0.01 -q --plate-friction center -o center.gfr 2>/dev/null
s=$?
[ $s -eq 0 ] && [ "$(scene contact.gfr plate-friction)" = contact ] && [ "$(scene centre.gfr plate-friction)" = centre ] &&
    [ "$(scene center.gfr plate-friction)" = centre ]
ok $? "the scene records plate-friction: contact by default, centre (also spelt center) when asked (status $s)"
printf 'plate-friction = centre\nL = 4\n' >pf.scene
"$S" --scene pf.scene --substrate sub.gfr --transient 0 --time 0.01 -q -o fromscene.gfr 2>/dev/null &&
    [ "$(scene fromscene.gfr plate-friction)" = centre ]
ok $? "a --scene file sets plate-friction"

# ---- what must work ------------------------------------------------------------------
"$S" --help >help.out 2>&1
s=$?
missing=""
for opt in L n phi sigma density gap freq amplitude gamma tn en en-scatterer en-plate restitution mu mu-sphere \
    mu-scatterer mu-floor mu-ceiling mu-roll mu-roll-sphere mu-roll-scatterer mu-roll-floor mu-roll-ceiling friction plate-friction gravity dt transient time every fields encoding quantum-pos quantum-vel \
    quantum-omega key-interval level seed substrate init max-overlap output checkpoint checkpoint-every resume quiet progress-every \
    scene help version; do
    grep -Eq -- "^ +(-[a-z], )?--$opt( |$)" help.out || missing="$missing --$opt"
done
[ $s -eq 0 ] && [ -z "$missing" ] && grep -q '^Usage: gransim ' help.out
ok $? "gransim --help exits 0 and lists every option (status $s${missing:+, missing:$missing})"

"$S" --version >version.out 2>&1
s=$?
[ $s -eq 0 ] && grep -Eq '^gransim \(granular\) [0-9]+\.[0-9]+' version.out
ok $? "gransim --version exits 0 and names the program and version ($(head -1 version.out))"

"$S" --L 4 --substrate sub.gfr --transient 0 --time 0.01 --every 0.005 -q | "$G" info >info.out 2>info.err
st=("${PIPESTATUS[@]}")
[ "${st[*]}" = "0 0" ] && grep -qx 'particles: 16' info.out && grep -q '^frames: 3 ' info.out &&
    grep -qx 'end record: present' info.out
ok $? "a short run to standard output piped into gframe info: 16 particles, 3 frames (statuses ${st[*]})"

# head takes 1000 bytes and leaves: gransim meets EPIPE (SIGPIPE is ignored)
# and ends quietly with status 0.  The run is long enough (about 800 frames,
# 1 MB) that it must notice, and without --checkpoint or with one.
LONG=(--L 4 --substrate sub.gfr --transient 0 --time 0.4 --every 0.0005 --encoding f64 -q)
timeout 60 "$S" "${LONG[@]}" 2>pipe.err | head -c 1000 >/dev/null
st=("${PIPESTATUS[@]}")
[ "${st[*]}" = "0 0" ] && [ ! -s pipe.err ]
ok $? "gransim | head -c 1000 ends without hanging or a crash: status 0, nothing on stderr (statuses ${st[*]})"
[ ! -s pipe.err ] || diag pipe.err
timeout 60 "$S" "${LONG[@]}" --checkpoint pipe.ck --checkpoint-every 0.01 2>pipe.err | head -c 1000 >/dev/null
st=("${PIPESTATUS[@]}")
[ "${st[*]}" = "0 0" ] && [ ! -s pipe.err ] && "$G" verify -q pipe.ck
ok $? "the same with periodic checkpoints: status 0, quiet, a good checkpoint left (statuses ${st[*]})"
[ ! -s pipe.err ] || diag pipe.err
"$S" --resume pipe.ck -q >/dev/null 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q '^gransim: .*standard output.*-o' err.txt
ok $? "that checkpoint cannot be continued on standard output: exit 2, the message says to give -o (status $s)"
"$S" --resume pipe.ck -o rest.gfr -q 2>err.txt && "$G" verify -q rest.gfr && "$G" info rest.gfr | grep -q '^frames: '
ok $? "... and continues into a file with -o"

"$S" --L 4 --substrate sub.gfr --transient 0 --time 0.01 --every 0.005 -o /dev/null 2>err.txt
s=$?
ok $s "-o /dev/null works (status $s: $(head -1 err.txt))"

# --restitution real: e_n is the restitution wanted; 0.4417 needs about the
# nominal 0.36 (the table in gransim(1)).
"$S" --L 4 --substrate sub.gfr --transient 0 --time 0.01 --every 0.005 --restitution real --en 0.4417 \
    -o real.gfr 2>real.err
s=$?
line=$(grep '^gransim: sphere-sphere: ' real.err)
nominal=$(echo "$line" | sed -n 's/.*nominal e_n \([0-9.]*\) gives.*/\1/p')
produced=$(echo "$line" | sed -n 's/.*gives restitution \([0-9.]*\),.*/\1/p')
[ $s -eq 0 ] && [ "$produced" = 0.4417 ] && near "$nominal" 0.36 0.005
ok $? "--restitution real --en 0.4417: the report says sphere-sphere nominal $nominal gives $produced"
[ $s -ne 0 ] && diag real.err
[ "$(scene real.gfr restitution)" = real ] && [ "$(scene real.gfr en)" = 0.4417 ] &&
    near "$(scene real.gfr restitution-real-sphere)" 0.4417 1e-4 &&
    near "$(scene real.gfr restitution-real-scatterer)" 0.4417 1e-4
ok $? "... and its scene records restitution = real, en = 0.4417, and the restitution really produced"

# The scene of the output holds the resolved parameters: n from --phi, phi
# from n, the amplitude from --gamma, dt = tn/100, en-scatterer = en, each
# mu-* = mu unless given, the default gap 1.6 sigma + sigma_hs/4.
"$S" --L 4 --phi 0.15 --gamma 7.2 --tn 5e-5 --en 0.66 --mu 0.3 --mu-ceiling 0 --transient 0 --time 0 \
    -o scene.gfr -q 2>scene.err
s=$?
bad=""
expect() { near "$(scene scene.gfr "$1")" "$2" 1e-12 || bad="$bad $1=$(scene scene.gfr "$1")(want $2)"; }
expect n 16
expect phi "$(awk 'BEGIN { printf "%.17g", 16 * 3.14159265358979 * 0.44 * 0.44 / (4 * 16) }')"
expect amplitude "$(awk 'BEGIN { w = 2 * 3.14159265358979 * 60; printf "%.17g", 7.2 * 981 / (w * w) }')"
expect gamma 7.2
expect dt 5e-7
expect tn 5e-5
expect en 0.66
expect en-scatterer 0.66
expect en-plate 0.878
expect mu-sphere 0.3
expect mu-scatterer 0.3
expect mu-floor 0.3
expect mu-ceiling 0
expect gap 0.754
expect sigma 0.44
expect L 4
[ $s -eq 0 ] && [ -z "$bad" ]
ok $? "the scene holds the resolved parameters (n, phi, amplitude, dt, en-scatterer, mu-*, gap)${bad:+:$bad}"
[ $s -ne 0 ] && diag scene.err

finish
