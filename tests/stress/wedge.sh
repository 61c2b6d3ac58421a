#!/usr/bin/env bash
# wedge.sh -- a grain wedged between two scatterers and the ceiling.  TAP
# for prove (make stress).
#
# A hand-made floor (gframe pack --substrate): two scatterers at (2 - d, 2)
# and (2 + d, 2) in a 4 cm box, gap 0.5 cm.  A grain above the midpoint
# touches the ceiling at z = gap - sigma/2 = 0.28 cm and both scatterers at
# z = sqrt(rc^2 - d^2), rc = (sigma + sigma_hs)/2 = 0.32 cm.
#  A. d such that the slot is 0.001 cm higher than the grain (z 0.279 ..
#     0.28); the grain starts in it at v = (30, 0, -300) cm/s, plates still:
#     it rattles between three surfaces a few steps apart.  All centres lie
#     on y = 2, so nothing pushes it along y; it must come to rest resting on
#     both scatterers, where 2 kappa xi z/(rc - xi) = m g, z = sqrt((rc -
#     xi)^2 - d^2) (solved here).
#  B. d = 0.15 cm: the slot is 0.0027 cm lower than the grain; the grain is
#     shot into it along y at 200 cm/s from y = 1.5 cm.  It may bounce back
#     or squeeze through; either way it must stay sane and end with less
#     energy than it had.
#  C. A with the plates shaken at Gamma 3.5: the plate's acceleration throws
#     the grain against the ceiling and back every period.
# Bounds: with the plates still the energy never rises (energy.awk), so a
# contact's overlap obeys kappa xi^2/2 <= m v0^2/2 + m g z0, xi <= sqrt(v0^2
# + 2 g z0) t_n/pi; shaken, the bound from the speeds (stress.bash).

. "$(dirname "$0")/stress.bash"
DT=7.1e-7
GAP=0.5

# scene NAME D X Y Z VX VY VZ: substrate and initial state in NAME.init.gfr
scene() {
    awkm -v d="$2" 'BEGIN { model_init(); printf "%.17g 2\n%.17g 2\n", 2 - d, 2 + d }' >"$1.sub"
    printf '# L = 4\n# scatterer-diameter = 0.2\n# columns: t id x y z vx vy vz\n0 0 %s %s %s %s %s %s\n' "$3" "$4" "$5" "$6" "$7" "$8" >"$1.in"
    "$G" pack --encoding f64 --substrate "$1.sub" -o "$1.init.gfr" "$1.in"
    "$G" dump --substrate "$1.init.gfr" | grep -v '^#' >"$1.subtxt"
}
# still NAME V0 Z0: run 0.5 s with the plates still and check it; sets SC, RES, XIB
still() {
    sim "$1" --L 4 --n 1 --substrate "$1.init.gfr" --init "$1.init.gfr" --gap $GAP --gamma 0 --dt $DT --transient 0 \
        --time 0.5 --every 1e-4 --encoding f64
    XIB=$(calc "overlap_bound(sqrt($2 ^ 2 + 2 * G * $3))")
    SC=$(scan "$1" 0 $GAP "$XIB")
    RES=$(awkm -v N=1 -v L=4 -v GAP=$GAP -v EN=0.36 -v ENP=0.878 -v DT=$DT -v SUBFILE="$1.subtxt" -v MODE=norise \
        "$(cat "$HERE/energy.awk")" "$1.txt")
}
worst() { awk -v a="$(largest "$1" sphere-scatterer)" -v b="$(largest "$1" sphere-ceiling)" -v c="$(largest "$1" sphere-floor)" 'BEGIN { m = a; if (b > m) m = b; if (c > m) m = c; print m }'; }

# ---- A: in the slot, still plates ------------------------------------------------------
dA=$(calc "sqrt(RC ^ 2 - 0.279 ^ 2)")
scene A "$dA" 2 2 0.2795 30 0 -300
still A "$(calc "sqrt(30 ^ 2 + 300 ^ 2)")" 0.2795
s=$(cat A.rc)
w=$(worst A)
[ "$s" = 0 ] && sane "$SC" && cmp_le "$w" "$(calc "$XIB / SIGMA")" && [ "$(get bad "$RES")" = 0 ]
ok $? "A: grain in a slot with 0.001 cm of play, at 301 cm/s, 0.5 s: exit $s, $(get frames "$SC") frames verify, no NaN, inside the plates; largest overlap $w sigma <= energy bound $(fmt "$(calc "$XIB / SIGMA")"); energy never rises (largest rise $(fmt "$(get rise "$RES")") erg), $(fmt "$(get E0 "$RES")") -> $(fmt "$(get Eend "$RES")") erg"
zrest=$(awkm -v d="$dA" 'BEGIN { model_init(); k = kappa(MASS, 0.36); xi = 0
    for (i = 0; i < 100; i++) { z = sqrt((RC - xi) ^ 2 - d ^ 2); xi = MASS * G * (RC - xi) / (2 * k * z) }
    printf "%.12f\n", sqrt((RC - xi) ^ 2 - d ^ 2) }')
read -r x y z v <<<"$(tail -1 A.txt | awk '{ printf "%.12f %.12f %.12f %.3g", $3, $4, $5, sqrt($6 ^ 2 + $7 ^ 2 + $8 ^ 2) }')"
awk -v x="$x" -v y="$y" -v z="$z" -v v="$v" -v zr="$zrest" 'BEGIN { d = z - zr; exit !(v < 1e-6 && (x - 2) ^ 2 < 1e-12 && y == 2 && d < 1e-7 && -d < 1e-7) }'
ok $? "A: ends at rest (speed $v cm/s) wedged at ($x, $y, $z), resting on both scatterers at z = $zrest (tol 1e-7 cm)"

# ---- B: shot into a slot too low -------------------------------------------------------------
scene B 0.15 2 1.5 0.26 0 200 0
still B 200 0.26
s=$(cat B.rc)
w=$(worst B)
read -r y z v vy <<<"$(tail -1 B.txt | awk '{ printf "%.4f %.6f %.4g %.4g", $4, $5, sqrt($6 ^ 2 + $7 ^ 2 + $8 ^ 2), $7 }')"
[ "$s" = 0 ] && sane "$SC" && cmp_le "$w" "$(calc "$XIB / SIGMA")" && [ "$(get bad "$RES")" = 0 ] && cmp_le "$v" 200
ok $? "B: grain shot at 200 cm/s into a slot 0.0027 cm lower than itself, 0.5 s: exit $s, sound, inside the plates; largest overlap $w sigma <= $(fmt "$(calc "$XIB / SIGMA")"); energy never rises, $(fmt "$(get E0 "$RES")") -> $(fmt "$(get Eend "$RES")") erg; ends at y = $y (unwrapped), z = $z, rolling at vy = $vy cm/s"

# ---- C: A, shaken ---------------------------------------------------------------------------
A35=$(calc "amplitude(3.5)")
sim C --L 4 --n 1 --substrate A.init.gfr --init A.init.gfr --gap $GAP --gamma 3.5 --transient 0 --time 1 --every 1e-4 --encoding f64
s=$?
sc=$(scan C "$A35" $GAP "$(calc "overlap_bound(400)")")
overlaps_ok C "$(get vmax "$sc")" "$A35" 3.5 1e-4
o=$?
xr=$(awk 'NR == 1 { lo = hi = $3 } { if ($3 < lo) lo = $3; if ($3 > hi) hi = $3 } END { printf "%.4f .. %.4f", lo, hi }' C.txt)
[ $s -eq 0 ] && sane "$sc" && [ $o -eq 0 ]
ok $? "C: the same, plates shaken at Gamma 3.5, 1 s: exit $s, $(get frames "$sc") frames verify, no NaN, inside the plates, x in $xr (between scatterers at 2 -+ $(fmt "$dA")); $OVL"

finish
