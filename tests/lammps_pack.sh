#!/usr/bin/env bash
# lammps_pack.sh -- trajectories from other codes (issue 27 items 5-7):
# gframe pack reads LAMMPS / LIGGGHTS dump custom text directly (box,
# steps and --dt, unwrapped positions from xu or from x with image flags,
# velocities, angular velocities, sigma from radius or diameter, columns
# and atoms in any order, a truncated dump reported), refuses wrapped
# positions naming the grain and frames (--unwrap unwraps them), and checks
# the scene values it is given; msd, vdf and rdf on the packed stream agree
# with an independent computation on the dump itself.  The dumps are
# written by tests/lammps_dump.awk in LAMMPS's layout (tests/long/lammps.sh
# runs a real lmp).  TAP.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
for t in gframe msd vdf rdf; do tap_need "$BIN/$t"; done
tap_tmp lammps
G=$BIN/gframe
mkdump() { # COLUMNS [FRAMES [BOUNDS [SIDE_Y]]]
    awk -v cols="$1" -v F="${2:-}" -v bounds="${3:-}" -v Ly="${4:-}" -f "$TOP/tests/lammps_dump.awk"
}
# positions sorted by id (the dump's own numbers, shifted by the box's -4):
# "t id x y" as gframe dump prints them, from the dump (dt 1e-4)
expect() {
    awk '/^ITEM: TIMESTEP/ { getline; t = $1 * 1e-4; f = 0; next }
         /^ITEM: ATOMS/ { for (j = 3; j <= NF; j++) col[$j] = j - 2; f = 1; next }
         /^ITEM/ { f = 0 }
         f { printf "%.17g %d %.17g %.17g\n", t, ($(col["id"]) - 7) / 3, $(col["xu"]) + 4, $(col["yu"]) + 4 }' "$1" |
        sort -k1,1g -k2,2n
}
got() { "$G" dump --fields pos "$1" | grep -v '^#' | awk '{ printf "%.17g %d %.17g %.17g\n", $1, $2, $3, $4 }'; }

ALL="id type x y z ix iy iz xu yu zu vx vy vz omegax omegay omegaz radius"
mkdump "$ALL" >all.dump
mkdump "omegaz vy xu id omegax zu vz type yu vx omegay radius" >xu.dump
mkdump "id type x y z ix iy iz vx vy vz diameter" >images.dump
mkdump "id type x y z vx vy vz radius" >wrapped.dump

# ---- 7. reading dumps ------------------------------------------------------------
"$G" pack --dt 1e-4 --encoding f64 -o xu.gfr xu.dump 2>err.txt
ok $? "gframe pack --dt 1e-4 reads a dump custom text (columns in any order)"
[ $? -eq 0 ] || diag err.txt
"$G" info xu.gfr >info.txt
grep -q '^  L = 8$' info.txt && grep -q '^  n = 16$' info.txt && grep -q '^  sigma = 0.4375$' info.txt &&
    grep -q '^  dt = 0.0001$' info.txt && grep -q '^  every = 0.01$' info.txt && grep -q '^  every-steps = 100$' info.txt &&
    grep -q '^  source = LAMMPS dump xu.dump (columns omegaz vy xu id ' info.txt && grep -q 'gframe pack --dt 1e-4' info.txt &&
    grep -q '^frames: 60 (t = 0.1 .. 0.69 s' info.txt
ok $? "the scene: L from the box, n, sigma from radius, dt, every and every-steps from the steps, source and history"
expect all.dump >want.txt
got xu.gfr >have.txt
cmp -s want.txt have.txt
ok $? "positions from xu yu: the dump's, atoms sorted by id, the box shifted to start at 0"
"$G" pack --dt 1e-4 --encoding f64 -o images.gfr images.dump 2>err.txt && got images.gfr >have2.txt && cmp -s want.txt have2.txt &&
    "$G" info images.gfr | grep -q '^  sigma = 0.4375$'
ok $? "positions from x y with image flags ix iy: unwrapped, the same; sigma from diameter"
"$G" dump --fields vel,omega xu.gfr | grep -v '^#' | head -1 >v.txt
want=$(awk 'NR == 10 { print $12, $13, $14, $15, $16, $17 }' all.dump)
[ "$(awk '{ print $3, $4, $5, $6, $7, $8 }' v.txt)" = "$want" ]
ok $? "velocities and angular velocities of the smallest id (grain 0) in the first frame"

# truncated mid-frame
head -n 314 all.dump >cut.dump
"$G" pack --dt 1e-4 -o cut.gfr cut.dump 2>err.txt
s=$?
[ $s -eq 1 ] && grep -q '^gframe pack: cut.dump:314: truncated dump: it ends inside the frame of timestep 2200 (after 5 of its 16 atoms)' err.txt &&
    [ ! -e cut.gfr ]
ok $? "a dump that ends mid-frame: exit 1, truncated, naming the frame; no output (status $s)"
[ $s -eq 1 ] || diag err.txt
"$G" pack -o nodt.gfr all.dump 2>err.txt
[ $? -eq 2 ] && grep -q 'give --dt' err.txt
ok $? "a dump without --dt (and no ITEM: TIME): usage error asking for --dt"

# boxes refused with the reason
mkdump "$ALL" 3 "pp pp ff" 10 >rect.dump
mkdump "$ALL" 3 "pp ff pp" >fy.dump
mkdump "$ALL" 3 "xy xz yz pp pp pp" >tri.dump
sed 's/^ITEM: NUMBER OF ATOMS$/ITEM: UNITS\nsi\nITEM: NUMBER OF ATOMS/' all.dump >si.dump
for c in "rect:square box" "fy:not periodic in y" "tri:triclinic" "si:units si"; do
    f=${c%%:*}
    "$G" pack --dt 1e-4 -o $f.gfr $f.dump 2>err.txt
    [ $? -eq 1 ] && grep -q "${c#*:}" err.txt && [ ! -e $f.gfr ]
    ok $? "a dump with a box or units gframe cannot take is refused: ${c#*:}"
done

# ---- 5. wrapped positions --------------------------------------------------------
"$G" pack --dt 1e-4 -o w.gfr wrapped.dump 2>err.txt
s=$?
[ $s -eq 1 ] && grep -q '^gframe pack: wrapped.dump: wrapped positions: grain [0-9]* jumps by -\{0,1\}[0-9.]* cm in [xy] between t = [0-9.]* s and [0-9.]* s (frames [0-9]* and [0-9]*)' err.txt &&
    [ ! -e w.gfr ]
ok $? "wrapped positions (x y z without ix iy iz): refused naming the grain and the frames, nothing written (status $s)"
[ $s -eq 1 ] || diag err.txt
"$G" pack --unwrap --dt 1e-4 --encoding f64 -o w.gfr wrapped.dump 2>err.txt && got w.gfr >have3.txt && cmp -s want.txt have3.txt
ok $? "--unwrap: unwrapped by the minimum image, the same positions as xu yu"
# gframe's own text, wrapped, as an awk script into pack made it
awk 'BEGIN { print "# L = 8"; print "# columns: t id x y z" }
     /^ITEM: TIMESTEP/ { getline; t = $1 * 1e-4; f = 0; next } /^ITEM: ATOMS/ { f = 1; next } /^ITEM/ { f = 0 }
     f { printf "%.17g %d %.17g %.17g %.17g\n", t, ($1 - 7) / 3, $3 + 4, $4 + 4, $5 }' wrapped.dump |
    sort -k1,1g -k2,2n >wrapped.txt
"$G" pack -o wt.gfr wrapped.txt 2>err.txt
[ $? -eq 1 ] && grep -q 'wrapped positions: grain' err.txt
ok $? "the same wrapped positions as gframe's own text: refused too"
"$G" pack --unwrap -o wt.gfr wrapped.txt 2>/dev/null && "$BIN/msd" wt.gfr >/dev/null 2>err.txt && ! grep -q wrapped err.txt
ok $? "msd on the unwrapped stream: no warning"

# ---- 6. scene values ------------------------------------------------------------
text() { echo "# L = $1"; echo "# sigma = 0.44"; echo "# columns: t id x y z"
    for t in 0 1; do for i in 0 1 2 3; do echo "$t $i $((i * 9 + 2)) $((i * 7 + 3)) 0.2"; done; done; }
for c in "abc:scene key L = 'abc' is not a number" "-40:scene key L = -40: must be a positive number" \
    "inf:scene key L = 'inf' is not a number"; do
    text "${c%%:*}" >bad.txt
    "$G" pack -o bad.gfr bad.txt 2>err.txt
    [ $? -eq 1 ] && grep -q "^gframe pack: bad.txt: ${c#*:}" err.txt && [ ! -e bad.gfr ]
    ok $? "pack refuses L = ${c%%:*}: ${c#*:}"
done
text 4 >small.txt
"$G" pack -o small.gfr small.txt 2>err.txt
[ $? -eq 1 ] && grep -q 'more than 4 times the scene.s box side L = 4 cm: is L right?' err.txt
ok $? "pack refuses L = 4 for grains spread over 30 cm"
awk 'BEGIN { print "# L = 4"; print "# sigma = 0.44"; print "# columns: t id x y z"
    for (t = 0; t < 2; t++) for (i = 0; i < 400; i++) printf "%d %d %.6g %.6g 0.2\n", t, i, (i % 20) * 2 + 0.5, int(i / 20) * 2 + 0.5 }' >dense.txt
"$G" pack -o dense.gfr dense.txt 2>err.txt
[ $? -eq 1 ] && grep -q 'give a packing fraction of 3.8, more than a plane holds (0.9069): is L or sigma wrong?' err.txt
ok $? "pack refuses 400 grains of sigma 0.44 in a box of 4 (packing fraction 3.8)"
sed 's/^# L = 4$/# L = 40/' dense.txt >good.txt
"$G" pack -o good.gfr good.txt 2>err.txt
ok $? "the same grains with L = 40: packed"
printf '# en = 1.5\n# columns: t id x y z\n0 0 1 1 1\n' >en.txt
"$G" pack -o en.gfr en.txt 2>err.txt
[ $? -eq 1 ] && grep -q 'scene key en = 1.5: must be a restitution in (0, 1]' err.txt
ok $? "pack refuses en = 1.5"
# L = 4 for that box of 40 with sigma 0.044: a possible packing fraction
sed 's/^# L = 40$/# L = 4/' good.txt | sed 's/^# sigma = 0.44$/# sigma = 0.044/' >lied.txt
"$G" pack -o lied.gfr lied.txt 2>err.txt
[ $? -eq 1 ]
ok $? "... and a wrong L whose packing fraction is possible is caught by the positions' spread"

# ---- msd, vdf and rdf against the dump itself -----------------------------------
"$BIN/msd" --direct --max-lag 0.05 xu.gfr >xu.msd 2>/dev/null
awk '/^ITEM: TIMESTEP/ { getline; F++; f = 0; next } /^ITEM: ATOMS/ { f = 1; next } /^ITEM/ { f = 0 }
     f { i = ($4 - 7) / 3; X[F - 1, i] = $3; Y[F - 1, i] = $9 }
     END { for (m = 1; m <= 5; m++) { s = 0; c = 0
               for (t = 0; t + m < F; t++) for (i = 0; i < 16; i++) {
                   dx = X[t + m, i] - X[t, i]; dy = Y[t + m, i] - Y[t, i]; s += dx * dx + dy * dy; c++ }
               printf "%.17g\n", s / c } }' xu.dump >msd.want
grep -v '^#' xu.msd | awk '{ print $2 }' >msd.have
paste msd.want msd.have | awk '{ if ($1 - $2 > 1e-12 * $1 || $2 - $1 > 1e-12 * $1) bad = 1; n++ } END { exit bad || n != 5 }'
ok $? "msd on the packed stream: the MSD at lags 1..5 of the dump's xu yu, within 1e-12 relative"
"$BIN/vdf" --blocks 2 xu.gfr >xu.vdf 2>/dev/null
tx=$(awk '/^# Tx:/ { print $3 }' xu.vdf)
awk -v tx="$tx" '/^ITEM: ATOMS/ { f = 1; next } /^ITEM/ { f = 0 } f { s += $10 * $10; n++ }
    END { m = s / n; exit !(tx - m < 1e-12 * m && m - tx < 1e-12 * m) }' xu.dump
ok $? "vdf on the packed stream: T_x = <v_x^2> of the dump's vx ($tx)"
"$BIN/rdf" --bin 0.5 --rmax 7 xu.gfr >xu.rdf 2>/dev/null
awk '/^ITEM: ATOMS/ { f = 1; n = 0; next } /^ITEM/ { if (f) frame(); f = 0 } f { X[n] = $3; Y[n] = $9; n++ }
     function mi(d) { return d - 8 * int(d / 8 + (d >= 0 ? 0.5 : -0.5)) }
     function frame(  i, j, dx, dy, r) { for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) {
         dx = mi(X[j] - X[i]); dy = mi(Y[j] - Y[i]); r = sqrt(dx * dx + dy * dy); k = int(r / 0.21875); if (k < 14) H[k] += 2 } }
     END { if (f) frame(); for (k = 0; k < 14; k++) print H[k] + 0 }' xu.dump >rdf.want
grep -v '^#' xu.rdf | head -14 | awk '{ print $4 }' >rdf.have
cmp -s rdf.want rdf.have
ok $? "rdf on the packed stream: the pair counts of the dump's positions by minimum image, bin by bin"
finish
