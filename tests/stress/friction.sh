#!/usr/bin/env bash
# friction.sh -- mu = 0 and mu = 1.  TAP for prove (make stress).
#
# One oblique impact on a still flat floor: a grain without spin arrives at
# v = (100, 0, -50) cm/s.  Let J be the floor's normal impulse per unit mass
# (from the frames: vz(t) + g t - vz(0) once the grain is off the floor).
# Friction acts at the contact point, so about that point it exerts no
# torque, nor do the normal force and gravity: m vx + I wy / R is conserved
# exactly, vx + (2/5) R wy = 100 cm/s (I = m sigma^2/10).  The slip u = vx -
# R wy falls at (7/2) mu |F_n| / m while the grain slides; it would stop after
# a tangential impulse (2/7) 100 m.
#  - mu = 0: nothing tangential; vx = 100 and w = 0 exactly.
#  - mu = 0.05: (7/2) mu J = 17 < 100, so the grain slides throughout: vx =
#    100 - mu J and R wy = (5/2) mu J (Coulomb's law summed over the steps).
#  - mu = 1: mu J = 97 is 3.4 times what stopping the slip needs, so the
#    grain leaves rolling: u = 0, vx = R wy = 500/7 = 71.43 cm/s.  What the
#    discrete law leaves of the slip is measured; 1 % of 100 cm/s is allowed.
# Gases: mu = 0 gives no torque, so every spin stays exactly 0, and on a
# flat floor nothing horizontal acts from outside: the grains' total
# horizontal momentum is conserved (to rounding: at most steps x grains x
# eps x vmax).  mu = 1 at Gamma 7.2 over scatterers: the usual checks.

. "$(dirname "$0")/stress.bash"
substrate

printf '# L = 4\n# columns: t id x y z vx vy vz wx wy wz\n0 0 2 2 0.3 100 0 -50 0 0 0\n' >oblique.in
"$G" pack --encoding f64 -o oblique.init.gfr oblique.in
# impact NAME MU LAW: prints "vx vy vz wx wy wz J" at the last frame
impact() {
    sim "$1" --L 4 --n 1 --init oblique.init.gfr --gamma 0 --mu "$2" --friction "$3" --transient 0 --time 0.004 \
        --every 1e-4 --encoding f64 -q || return 1
    text "$1"
    awkm 'BEGIN { model_init() } END { printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", $6, $7, $8, $9, $10, $11, $8 + G * $1 + 50 }' "$1.txt"
}
for law in capped pure; do
    read -r vx vy vz wx wy wz J < <(impact "mu0$law" 0 $law)
    [ "$vx" = 100 ] && [ "$vy" = 0 ] && [ "$wx" = 0 ] && [ "$wy" = 0 ] && [ "$wz" = 0 ] && cmp_le 90 "$J"
    ok $? "mu 0 ($law): oblique impact (normal impulse $(fmt "$J") cm/s): vx = $vx, w = ($wx, $wy, $wz) exactly"

    read -r vx vy vz wx wy wz J < <(impact "mu005$law" 0.05 $law)
    res=$(awkm -v vx="$vx" -v wy="$wy" -v J="$J" 'BEGIN { model_init(); a = absv(vx - (100 - 0.05 * J)); b = absv(RADIUS * wy - 2.5 * 0.05 * J)
        printf "%.2g %.2g\n", a, b; exit !(a < 1e-9 && b < 1e-9) }')
    ok $? "mu 0.05 ($law): slides throughout: vx = $(printf %.6f "$vx") = 100 - mu J and R wy = $(printf %.6f "$(calc "RADIUS * $wy")") = (5/2) mu J (errors $res cm/s; tol 1e-9)"

    read -r vx vy vz wx wy wz J < <(impact "mu1$law" 1 $law)
    res=$(awkm -v vx="$vx" -v wy="$wy" 'BEGIN { model_init(); inv = absv(vx + 0.4 * RADIUS * wy - 100); u = vx - RADIUS * wy
        printf "%.2g %.3g %.6f\n", inv, u, vx; exit !(inv < 1e-9 && absv(u) < 1) }')
    ok $? "mu 1 ($law): vx + (2/5) R wy - 100 = ${res%% *} (tol 1e-9); slip left $(echo "$res" | cut -d' ' -f2) cm/s (< 1); vx = ${res##* } vs 500/7 = 71.428571"
done

# ---- gases -----------------------------------------------------------------------------
A=$(calc "amplitude(3.5)")
sim mu0flat --L 4 --mu 0 --transient 0 --time 1 --every 1e-3 --encoding f64
s=$?
text mu0flat
res=$(awkm 'BEGIN { model_init(); nf = 0; last = "none" }
    $1 != last { nf++; last = $1 }
    { px[nf] += $6; py[nf] += $7; if (absv($9) + absv($10) + absv($11) > 0) spin++; v = sqrt($6 ^ 2 + $7 ^ 2 + $8 ^ 2); if (v > vmax) vmax = v }
    END { for (k = 1; k <= nf; k++) { d = maxv(absv(px[k] - px[1]), absv(py[k] - py[1])); if (d > worst) worst = d }
          printf "%.3g %d %.3g %.3g %d\n", worst, spin, vmax, 1.41e6 * 16 * 2.2e-16 * vmax, nf }' mu0flat.txt)
read -r drift spin vmax tol nf <<<"$res"
[ $s -eq 0 ] && [ "$spin" = 0 ] && cmp_le "$drift" "$tol" && [ "$nf" -eq 1001 ]
ok $? "mu 0, 16 grains on a flat floor, Gamma 3.5, 1 s: every spin exactly 0 in $nf frames; total horizontal velocity drifts by $drift cm/s (rounding bound $tol)"

sim mu0sub --L 4 --substrate sub.gfr --mu 0 --transient 0 --time 1 --every 1e-3
s=$?
sc=$(scan mu0sub "$A" 0.754 "$(calc "overlap_bound(300)")")
[ $s -eq 0 ] && sane "$sc" && [ "$(get wmax "$sc")" = 0 ]
ok $? "mu 0, 16 grains over scatterers, Gamma 3.5, 1 s: sound stream, inside the plates, largest spin $(get wmax "$sc") rad/s"

A72=$(calc "amplitude(7.2)")
sim mu1 --L 4 --substrate sub.gfr --mu 1 --gamma 7.2 --transient 0 --time 1 --every 1e-4
s=$?
sc=$(scan mu1 "$A72" 0.754 "$(calc "overlap_bound(300)")")
overlaps_ok mu1 "$(get vmax "$sc")" "$A72" 7.2 1e-4
o=$?
[ $s -eq 0 ] && sane "$sc" && [ $o -eq 0 ]
ok $? "mu 1, 16 grains over scatterers, Gamma 7.2, 1 s: $(get frames "$sc") frames verify, no NaN, inside the plates, fastest spin $(fmt "$(get wmax "$sc")") rad/s (R w = $(fmt "$(calc "RADIUS * $(get wmax "$sc")")") cm/s); $OVL"

finish
