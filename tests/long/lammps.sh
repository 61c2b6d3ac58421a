#!/usr/bin/env bash
# lammps.sh -- a dump written by a real LAMMPS (Debian's lmp) packed by
# gframe pack and analysed, against an independent computation on the dump
# itself (issue 27 item 7): the deck tests/long/lammps_gas.in, 64 grains for
# 40000 steps (under a second), dumped every 400 steps with LAMMPS's default
# number format (%g) and atom order (not sorted).  Skipped, saying so,
# where lmp is not installed.  TAP.
. "$(dirname "$0")/../tap.bash"
TOP=$(cd "$(dirname "$0")/../.." && pwd)
tap_bin
for t in gframe msd vdf; do tap_need "$BIN/$t"; done
LMP=${LMP:-$(command -v lmp || command -v lmp_serial)}
if [ -z "$LMP" ]; then
    echo "1..0 # SKIP no lmp (LAMMPS: apt-get install lammps)"
    exit 0
fi
tap_tmp lammps_long
G=$BIN/gframe

"$LMP" -in "$TOP/tests/long/lammps_gas.in" -log none -screen none </dev/null
ok $? "lmp runs the deck ($("$LMP" -h 2>/dev/null | sed -n 's/^Large-scale.*Simulator - //p' | head -1))"
[ -s gas.lammpstrj ] || { echo "Bail out! lmp wrote no dump"; exit 1; }
[ "$(grep -c '^ITEM: TIMESTEP$' gas.lammpstrj)" -eq 101 ] && grep -q '^ITEM: BOX BOUNDS pp pp ff$' gas.lammpstrj
ok $? "the dump: 101 frames, box pp pp ff"

"$G" pack --dt 1e-5 --encoding f64 -o gas.gfr gas.lammpstrj 2>err.txt
ok $? "gframe pack --dt 1e-5 reads it"
[ $? -eq 0 ] || diag err.txt
"$G" info gas.gfr >info.txt
grep -q '^  L = 8$' info.txt && grep -q '^  n = 64$' info.txt && grep -q '^  sigma = 0.44$' info.txt &&
    grep -q '^  every = 0.004$' info.txt && grep -q '^frames: 101 (t = 0 .. 0.4 s' info.txt
ok $? "scene: L 8, n 64, sigma 0.44, every 0.004 s; 101 frames from 0 to 0.4 s"

# the dump's own numbers, by id: t id xu yu vx
awk '/^ITEM: TIMESTEP/ { getline; t = $1; f = 0; next } /^ITEM: ATOMS/ { for (j = 3; j <= NF; j++) c[$j] = j - 2; f = 1; next }
     /^ITEM/ { f = 0 } f { print t, $(c["id"]), $(c["xu"]), $(c["yu"]), $(c["vx"]), $(c["x"]) + $(c["ix"]) * 8, $(c["y"]) + $(c["iy"]) * 8 }' \
    gas.lammpstrj | sort -k1,1n -k2,2n >own.txt
"$BIN/msd" --direct --max-lag 0.2 gas.gfr >gas.msd 2>/dev/null
awk 'NR == FNR { F = int((NR - 1) / 64); i = (NR - 1) % 64; X[F, i] = $3; Y[F, i] = $4; T = F + 1; next }
     !/^#/ { m = ++k; s = 0; c = 0
             for (t = 0; t + m < T; t++) for (i = 0; i < 64; i++) { dx = X[t + m, i] - X[t, i]; dy = Y[t + m, i] - Y[t, i]; s += dx * dx + dy * dy; c++ }
             w = s / c; if ((w - $2) > 1e-12 * w || ($2 - w) > 1e-12 * w) bad++ }
     END { exit bad || k != 50 }' own.txt gas.msd
ok $? "msd of the packed stream: the MSD of the dump's xu yu at all 50 lags to 0.2 s, within 1e-12"
"$BIN/vdf" --blocks 4 gas.gfr >gas.vdf 2>/dev/null
tx=$(awk '/^# Tx:/ { print $3 }' gas.vdf)
awk -v tx="$tx" '{ s += $5 * $5; n++ } END { m = s / n; exit !(tx - m < 1e-12 * m && m - tx < 1e-12 * m) }' own.txt
ok $? "vdf of the packed stream: T_x = <v_x^2> of the dump's vx ($tx cm^2/s^2)"
# image flags: x + ix L is xu to LAMMPS's printed digits (%g: 6 significant)
awk '{ d = $6 - $3; if (d < 0) d = -d; e = $7 - $4; if (e < 0) e = -e; if (d > 1e-4 || e > 1e-4) bad++ } END { exit bad }' own.txt
ok $? "the dump's x + ix L agrees with its xu to its printed digits"
# the same run dumped with x y z and image flags only, and wrapped only
awk '/^ITEM: ATOMS/ { print "ITEM: ATOMS id type x y z ix iy iz vx vy vz radius"; f = 1; next } /^ITEM/ { f = 0 }
     f { print $1, $2, $3, $4, $5, $6, $7, $8, $12, $13, $14, $18; next } { print }' gas.lammpstrj >images.lammpstrj
awk '/^ITEM: ATOMS/ { print "ITEM: ATOMS id type x y z vx vy vz radius"; f = 1; next } /^ITEM/ { f = 0 }
     f { print $1, $2, $3, $4, $5, $12, $13, $14, $18; next } { print }' gas.lammpstrj >wrapped.lammpstrj
"$G" pack --dt 1e-5 --encoding f64 -o images.gfr images.lammpstrj 2>/dev/null &&
    "$BIN/msd" --direct --max-lag 0.2 images.gfr >images.msd 2>/dev/null &&
    paste <(grep -v '^#' gas.msd) <(grep -v '^#' images.msd) | awk '{ d = $2 - $6; if (d < 0) d = -d; if (d > 1e-3 * $2) bad++ } END { exit bad }'
ok $? "packed from x y z with image flags: the same MSD to the dump's digits (1e-3 relative)"
"$G" pack --dt 1e-5 -o wrapped.gfr wrapped.lammpstrj 2>err.txt
[ $? -eq 1 ] && grep -q 'wrapped positions: grain' err.txt && [ ! -e wrapped.gfr ]
ok $? "packed from wrapped x y z: refused, naming the grain and the frames"
"$G" pack --unwrap --dt 1e-5 --encoding f64 -o unwrapped.gfr wrapped.lammpstrj 2>/dev/null &&
    "$BIN/msd" --direct --max-lag 0.2 unwrapped.gfr >unwrapped.msd 2>/dev/null &&
    paste <(grep -v '^#' gas.msd) <(grep -v '^#' unwrapped.msd) | awk '{ d = $2 - $6; if (d < 0) d = -d; if (d > 1e-3 * $2) bad++ } END { exit bad }'
ok $? "--unwrap: the same MSD as the dump's xu yu (1e-3 relative)"
finish
