#!/usr/bin/env bash
# gamma.sh -- the drive from Gamma = 1, where a grain resting on the floor
# cannot leave it, to Gamma = 20, where the plates move at 52 cm/s.  TAP for
# prove (make stress).
#
# Gamma = 1.  In the floor's frame a grain feels g (1 - Gamma sin 2 pi f t),
# never negative for Gamma <= 1: resting on the floor it is pressed onto it
# at every phase and cannot lift off.  Its overlap follows the load
# quasi-statically (the contact rings at ~7 kHz, the drive is 60 Hz); even
# released at once, the spring's energy at the static overlap xi_s = m g /
# kappa would lift it by at most xi_s / 2.  So grains started at rest on a
# flat floor (at xi_s, moving with it) keep h - sigma/2 <= xi_s throughout,
# while they roll about and collide (--mu-sphere 0: rolling grains' contact
# points slide vertically against each other, and sphere friction would then
# kick grains up, which is not the drive's doing).
#
# Grains started in the air are another matter: a ball bouncing on a plate
# shaken sinusoidally has period-1 orbits (one flight per drive period) for
# Gamma > pi (1 - e)/(1 + e), linearly stable up to sqrt(that^2 + (2 (1 + e^2)
# / (1 + e)^2)^2) (the bouncing ball, e.g. Luck and Mehta, Phys. Rev. E 48,
# 3988, 1993).  With the plate's clamped restitution e = 0.881 that is 0.199
# .. 1.02: at Gamma = 1 grains on a flat floor keep bouncing.  On the
# scatterer layer (e = 0.442) the threshold is 1.22 > 1: grains settle, their
# kinetic energy (relative to the floor) falls away and they end at rest in
# the layer, no higher than the contact distance (sigma + sigma_hs)/2.
#
# Gamma = 20: no grain leaves the plates, no number is NaN, the largest
# overlaps stay within the bound from the speeds (stress.bash).

. "$(dirname "$0")/stress.bash"
substrate

# ---- Gamma 1, at rest on a flat floor ------------------------------------------------
A1=$(calc "amplitude(1)")
awkm 'BEGIN { model_init(); LCG = 12345; A = amplitude(1); xs = rest_overlap(0.878)
    print "# L = 4"; print "# columns: t id x y z vx vy vz wx wy wz"
    for (i = 0; i < 16; i++) { vx = 10 * (lcg() - 0.5); vy = 10 * (lcg() - 0.5)
        printf "0 %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g 0\n", i, 0.5 + i % 4, 0.5 + int(i / 4), RADIUS - xs, vx, vy, vfloor(A, 0), -vy / RADIUS, vx / RADIUS } }' >rest.in
"$G" pack --encoding f64 -o rest.init.gfr rest.in
xs=$(calc "rest_overlap(0.878)")
sim rest --L 4 --n 16 --init rest.init.gfr --gamma 1 --mu-sphere 0 --transient 0 --time 1 --every 1e-3 --encoding f64
s=$?
text rest
lift=$(awkm -v A="$A1" 'BEGIN { model_init(); m = -1e9 } { h = $5 - zfloor(A, $1) - RADIUS; if (h > m) m = h } END { printf "%.3g\n", m }' rest.txt)
coll=$(largest rest sphere-sphere)
[ $s -eq 0 ] && cmp_le "$lift" "$xs" && awk -v c="$coll" 'BEGIN { exit !(c > 0) }'
ok $? "Gamma 1, 16 grains at rest on a flat floor, rolling and colliding (largest grain overlap $coll sigma), 1 s: highest h - sigma/2 = $lift cm <= the static overlap $(fmt "$xs") cm: no lift-off"

# ---- Gamma 1, from the air -------------------------------------------------------------
# ke NAME A FROM TO: mean over grains and frames in [FROM, TO) of the kinetic energy
# per unit mass relative to the floor
ke() {
    awkm -v A="$2" -v t0="$3" -v t1="$4" 'BEGIN { model_init() }
        $1 >= t0 && $1 < t1 { nl++; k += 0.5 * ($6 ^ 2 + $7 ^ 2 + ($8 - vfloor(A, $1)) ^ 2) }
        END { printf "%.4g\n", k / nl }' "$1.txt"
}
hmax() { awkm -v A="$2" -v t0="$3" 'BEGIN { model_init(); m = -1e9 } $1 >= t0 { h = $5 - zfloor(A, $1); if (h > m) m = h } END { printf "%.5g\n", m }' "$1.txt"; }

sim layer --L 4 --n 8 --substrate sub.gfr --gamma 1 --transient 0 --time 2 --every 1e-3
s=$?
text layer
k0=$(ke layer "$A1" 0 0.25)
k1=$(ke layer "$A1" 1.5 3)
h1=$(hmax layer "$A1" 1.5)
thr=$(calc "PI * (1 - clamped_e(0.36)) / (1 + clamped_e(0.36))")
# Most grains come to rest in a hollow within a fraction of a second, but
# one may go on hopping in its hollow for seconds before it settles (a
# chaotic transient: plain runs of 8 seeds left 3 of 8 still hopping at 3 s):
# so the energy must fall a hundredfold, not to rest, and every grain must be
# in the layer.
[ $s -eq 0 ] && cmp_le "$k1" "$(calc "1e-2 * $k0")" && cmp_le "$h1" "$(calc "RC")"
ok $? "Gamma 1, 8 grains dropped onto the scatterers (bouncing threshold $(fmt "$thr") > 1), 2 s: kinetic energy per grain $k0 -> $k1 cm^2/s^2 (first 0.25 s, last 0.5 s), below 1 %; highest h at the end $h1 cm <= (sigma + sigma_hs)/2 = $(fmt "$(calc "RC")"): in the layer"

sim flat1 --L 4 --gamma 1 --transient 0 --time 2 --every 1e-3
s=$?
text flat1
k0=$(ke flat1 "$A1" 0 0.5)
k1=$(ke flat1 "$A1" 1.5 3)
h1=$(hmax flat1 "$A1" 1.5)
e=$(calc "clamped_e(0.878)")
lo=$(calc "PI * (1 - $e) / (1 + $e)")
hi=$(calc "sqrt(($lo) ^ 2 + (2 * (1 + $e ^ 2) / (1 + $e) ^ 2) ^ 2)")
[ $s -eq 0 ] && cmp_le "$(calc "0.1 * $k0")" "$k1"
ok $? "Gamma 1, 16 grains dropped onto a flat floor (period-1 bouncing exists for Gamma $(fmt "$lo") .. $(fmt "$hi") at e = $(fmt "$e")), 2 s: kinetic energy per grain $k0 -> $k1 cm^2/s^2 (first and last 0.5 s), still bouncing (highest h - sigma/2 at the end $(fmt "$(calc "$h1 - RADIUS")") cm)"

# ---- Gamma 20 ----------------------------------------------------------------------------
A20=$(calc "amplitude(20)")
for floor in scatterers flat; do
    opts=()
    [ $floor = scatterers ] && opts=(--substrate sub.gfr)
    gas_run "g20$floor" "Gamma 20 (plates at $(fmt "$(calc "$A20 * W")") cm/s), 16 grains, $floor" "$A20" 20 500 1 \
        "${opts[@]}" --gamma 20
done

finish
