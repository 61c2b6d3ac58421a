#!/usr/bin/env bash
# energy.sh -- energy balance with the plates still (--gamma 0: amplitude 0).
# TAP for prove (make stress).
#
# Elastic gas: e_n = 1 for every contact, mu = 0, no substrate, gravity on;
# 16 grains with random velocities up to 30 cm/s per component, 1 s, frames
# every 50 steps (shorter than a contact, t_n = 100 steps, so every contact
# is seen).  The total energy E = kinetic + m g z + kappa xi^2/2 of the
# overlaps (energy.awk) is what the model conserves.  The tolerance is the
# integrator's: velocity Verlet conserves energy to O(dt^2) without drift for
# a smooth force, and gravity it integrates exactly; the contact force is C1
# but not C2, its slope jumping by kappa where a contact begins and ends, and
# the trapezoid update over a step holding such a kink errs by at most
# (w0 dt)^2/8 of the normal speed.  Two kinks per collision: at most
# (pi dt/t_n)^2/2 of the collision's normal energy E_n, either sign (the
# phase of the kinks in their steps is spread uniformly).  While a contact
# lasts the energy measured also oscillates by the modified-energy term of
# velocity Verlet, at most (w0 dt)^2/4 of E_n.  So at every frame |E - E0| <=
# S1 + (w0 dt)^2/4 E_c, S1 summing the per-collision bound over the
# collisions seen so far; and since the errors are bounded with mean zero
# the drift (last tenth of frames against the first) stays within 5 sqrt(S2)
# (Hoeffding: below 1e-5 by chance).
#
# Every stream verifies, holds only finite numbers and keeps the grains
# between the plates (less a contact's overlap at 100 cm/s).
#
# Dissipative: the paper's e_n (0.36 grains and scatterers, 0.878 plates),
# mu 0.25, over scatterers, both friction laws, frames every 1e-4 s: the
# energy (with rotation, I w^2/2) must never rise from one frame to the next
# beyond the oscillation term (w0 dt)^2/4 of the contacts in progress (the
# dashpot, the clamp and friction only remove energy).

. "$(dirname "$0")/stress.bash"
substrate
"$G" dump --substrate sub.gfr | grep -v '^#' >sub.txt
DT=7.1e-7

# gas Z0 DZ: 16 grains on a 1 cm lattice at heights Z0 .. Z0 + DZ, velocity
# components uniform in [-30, 30] cm/s
gas() {
    awkm -v z0="$1" -v dz="$2" 'BEGIN { model_init(); LCG = 777; print "# L = 4"; print "# columns: t id x y z vx vy vz"
        for (i = 0; i < 16; i++) { a = lcg(); b = lcg(); c = lcg(); h = lcg()
            printf "0 %d %.17g %.17g %.17g %.17g %.17g %.17g\n", i, 0.5 + i % 4, 0.5 + int(i / 4), z0 + dz * h, 60 * (a - 0.5), 60 * (b - 0.5), 60 * (c - 0.5) } }'
}

# ---- elastic, frictionless ------------------------------------------------------
gas 0.25 0.25 >elastic.in
"$G" pack --encoding f64 -o elastic.init.gfr elastic.in
start=$(date +%s)
sim elastic --L 4 --n 16 --init elastic.init.gfr --gamma 0 --en 1 --en-plate 1 --mu 0 --dt $DT --transient 0 --time 1 \
    --every "$(calc "50 * $DT")" --encoding f64 --fields pos,vel -q
s=$?
text elastic
sc=$(scan elastic 0 0.754 "$(calc "overlap_bound(100)")")
res=$(awkm -v N=16 -v L=4 -v GAP=0.754 -v EN=1 -v ENP=1 -v DT=$DT -v MODE=conserve "$(cat "$HERE/energy.awk")" elastic.txt)
E0=$(get E0 "$res")
[ $s -eq 0 ] && sane "$sc" && [ "$(get bad "$res")" = 0 ] && cmp_le "$(calc "absv($(get drift "$res"))")" "$(calc "5 * $(get S2 "$res")")" &&
    cmp_le 500 "$(get collisions "$res")"
ok $? "e_n 1, mu 0, plates still, 16 grains, 1 s ($(get frames "$res") frames, $(get collisions "$res") collisions, $(($(date +%s) - start)) s wall): largest |E - E0| = $(fmt "$(calc "$(get worst "$res") / $E0")") E0, at most $(fmt "$(get ratio "$res")") of the bound (S1 = $(fmt "$(calc "$(get S1 "$res") / $E0")") E0 at the end); drift $(fmt "$(calc "$(get drift "$res") / $E0")") E0 within 5 sqrt(S2) = $(fmt "$(calc "5 * $(get S2 "$res") / $E0")") E0"

# ---- dissipative --------------------------------------------------------------------
gas 0.33 0.2 >dissip.in
"$G" pack --encoding f64 -o dissip.init.gfr dissip.in
for law in capped pure; do
    start=$(date +%s)
    sim "dissip$law" --L 4 --n 16 --substrate sub.gfr --init dissip.init.gfr --gamma 0 --friction $law --dt $DT \
        --transient 0 --time 1 --every 1e-4 --encoding f64 -q
    s=$?
    text "dissip$law"
    sc=$(scan "dissip$law" 0 0.754 "$(calc "overlap_bound(100)")")
    res=$(awkm -v N=16 -v L=4 -v GAP=0.754 -v EN=0.36 -v ENP=0.878 -v DT=$DT -v SUBFILE=sub.txt -v MODE=norise "$(cat "$HERE/energy.awk")" "dissip$law.txt")
    E0=$(get E0 "$res")
    [ $s -eq 0 ] && sane "$sc" && [ "$(get bad "$res")" = 0 ] && [ "$(get frames "$res")" -eq 10001 ]
    ok $? "e_n 0.36/0.878, mu 0.25 ($law), plates still, 16 grains over scatterers, 1 s ($(($(date +%s) - start)) s wall): E $(fmt "$E0") -> $(fmt "$(get Eend "$res")") erg, never rising: largest rise between frames $(fmt "$(get rise "$res")") erg ($(fmt "$(calc "$(get rise "$res") / $E0")") E0) at t = $(fmt "$(get at "$res")") s"
done

finish
