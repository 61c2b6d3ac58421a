#!/usr/bin/env bash
# rolling_lammps.sh -- rolling resistance against the closed form and
# against LAMMPS (Debian lmp, `fix wall/gran ... rolling sds`,
# tests/long/lammps/rolling.in).
#
# One grain rolls without slip at v0 = 10 cm/s on a fixed floor, mu 0.25,
# rolling resistance mu_r on the floor (0.05 and 0.2).  Mechanics
# (doc/model.md "Rolling resistance"): v = v0 - (5/7) mu_r g t until it
# stops at t_s = 7 v0 / (5 mu_r g).  Both codes must follow that line and
# stop there:
#  - the line while v > v0/10, within 1e-3 cm/s (1 + mu_r / 0.05): the
#    friction of either code carries the decelerating force with a small
#    slip that builds up at the start (gransim's cap: 8.7e-4 cm/s at mu_r
#    0.05, 3.5e-3 at 0.2), and v is off the line by a share of it;
#  - the stop (v first below 1e-3 v0, interpolated between samples 1.4e-4
#    s apart) within 3e-4 s of the closed form's, and within 3e-4 s of the
#    other code's.
# After the stop gransim's capped torque leaves the grain at rest; LAMMPS's
# rolling spring holds it with a small oscillation (printed, not tested).
# TAP; skipped, saying so, when lmp is not installed.
. "$(dirname "$0")/../tap.bash"
tap_bin
HERE=$(cd "$(dirname "$0")" && pwd)
tap_need "$BIN/gransim" "$BIN/gframe"
LMP=$(command -v lmp || command -v lmp_serial || true)
if [ -z "$LMP" ]; then
    echo "1..0 # SKIP LAMMPS (lmp, Debian package lammps) is not installed"
    exit 0
fi
tap_tmp rolling_lammps

V0=10
# the initial state: at rest on the floor at its static overlap (kappa xi =
# m g, doc/model.md's kappa for e_n 0.878), rolling: w_y = v0 / R
awk -v v0=$V0 'BEGIN {
    pi = 3.14159265358979323846; R = 0.22; m = 7.8 * pi * 0.44^3 / 6; le = log(0.878)
    k = m * (pi^2 + le^2) / 7.1e-5^2
    print "# L = 4"; print "# sigma = 0.44"; print "# columns: t id x y z vx vy vz wx wy wz"
    printf "0 0 2 2 %.17g %.17g 0 0 0 %.17g 0\n", R - m * 981 / k, v0, v0 / R }' >init.txt
"$BIN/gframe" pack --encoding f64 -o init.gfr init.txt || { echo "Bail out! gframe pack failed"; exit 1; }

# stop FILE V0: "t_stop worst_line_error" from lines "t v" (v falling)
line_and_stop() {
    awk -v v0=$V0 -v a="$2" '
        { t = $1; v = $2
          if (v > 0.1 * v0) { e = v - (v0 - a * t); if (e < 0) e = -e; if (e > worst) worst = e }
          if (!stopped && v <= 1e-3 * v0 && NR > 1) { stopped = 1; ts = pt + (t - pt) * (pv - 1e-3 * v0) / (pv - v) }
          pt = t; pv = v }
        END { if (!stopped) ts = -1; printf "%.9f %.3e\n", ts, worst }' "$1"
}

for mur in 0.05 0.2; do
    a=$(awk -v m=$mur 'BEGIN { printf "%.17g", 5 / 7 * m * 981 }')
    ts=$(awk -v v0=$V0 -v a="$a" 'BEGIN { printf "%.9f", v0 / a }')
    tend=$(awk -v t="$ts" 'BEGIN { printf "%.4f", 1.4 * t }')
    "$BIN/gransim" --init init.gfr --L 4 --gamma 0 --gap 2 --mu-roll-floor $mur --transient 0 --time "$tend" \
        --every 0.00014 --encoding f64 -q -o g$mur.gfr 2>g.err &&
        "$BIN/gframe" dump --fields vel g$mur.gfr | awk '!/^#/ { print $1, $3 }' >g$mur.txt
    ok $? "gransim: mu_r $mur, $tend s rolled"
    nsteps=$(awk -v t="$tend" 'BEGIN { printf "%d", t / 7.1e-7 }')
    (cd "$tmp" && "$LMP" -in "$HERE/lammps/rolling.in" -log none -var mur $mur -var v0 $V0 -var nsteps "$nsteps" \
        >lmp$mur.out 2>&1) && awk '!/^#/ { print $1, $2 }' roll.txt >l$mur.txt && mv roll.txt roll$mur.txt
    ok $? "LAMMPS: mu_r $mur, $nsteps steps run" || diag lmp$mur.out

    read -r gts gerr <<<"$(line_and_stop g$mur.txt "$a")"
    read -r lts lerr <<<"$(line_and_stop l$mur.txt "$a")"
    tol_v=$(awk -v m=$mur 'BEGIN { print 1e-3 * (1 + m / 0.05) }')
    note "mu_r $mur: closed form t_s = $ts s; gransim stops at $gts s (line within $gerr cm/s), LAMMPS at $lts s (line within $lerr cm/s)"
    awk -v e="$gerr" -v t="$tol_v" 'BEGIN { exit !(e <= t) }'
    ok $? "gransim, mu_r $mur: v = v0 - (5/7) mu_r g t while rolling (worst $gerr cm/s; tol $tol_v)"
    awk -v e="$lerr" -v t="$tol_v" 'BEGIN { exit !(e <= t) }'
    ok $? "LAMMPS, mu_r $mur: the same line (worst $lerr cm/s; tol $tol_v)"
    # 1e-3 v0 is reached at (1 - 1e-3) t_s
    want=$(awk -v t="$ts" 'BEGIN { printf "%.9f", (1 - 1e-3) * t }')
    awk -v g="$gts" -v w="$want" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(g > 0 && d <= 3e-4) }'
    ok $? "gransim, mu_r $mur: stops at 7 v0/(5 mu_r g) ($gts s, expected $want s; tol 3e-4 s)"
    awk -v g="$lts" -v w="$want" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(g > 0 && d <= 3e-4) }'
    ok $? "LAMMPS, mu_r $mur: stops there too ($lts s; tol 3e-4 s)"
    awk -v g="$gts" -v l="$lts" 'BEGIN { d = g - l; if (d < 0) d = -d; exit !(d <= 3e-4) }'
    ok $? "gransim and LAMMPS stop within 3e-4 s of each other ($gts, $lts)"
    rest=$(awk -v t="$ts" '$1 > 1.1 * t { v = $2 < 0 ? -$2 : $2; if (v > m) m = v } END { printf "%.2e", m }' g$mur.txt)
    lrest=$(awk -v t="$ts" '$1 > 1.1 * t { v = $2 < 0 ? -$2 : $2; if (v > m) m = v } END { printf "%.2e", m }' l$mur.txt)
    note "after the stop: |v| <= $rest cm/s in gransim, <= $lrest cm/s in LAMMPS (its rolling spring)"
done
finish
