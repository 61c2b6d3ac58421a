#!/usr/bin/env bash
# chatter.sh -- the pure Coulomb law (--friction pure) against the default
# capped one, where the sliding velocity goes to zero.  TAP for prove (make
# stress).
#
# Measured from frames written at every step (--every = --dt, f64): the
# horizontal acceleration of each step, recovered exactly from consecutive
# positions (flips.awk), and the number of steps at which a component changes
# sign while beyond 1 % of the Coulomb acceleration mu g (2.45 cm/s^2, a
# thousand times the rounding).  The slip and the spins are counted too: with
# the pure law they do not flip, because the trapezoid update (a_k + a_k+1)
# dt/2 cancels a force that alternates every step, so they are no measure of
# chatter; the force is.
#
# Flat floor: a grain resting on the floor (at its static overlap) slides at
# v0 = 10 cm/s, no spin, mu 0.25, plates still.  The slip falls at (7/2) mu g
# and vanishes at t_r = 2 v0/(7 mu g) = 11.65 ms; then the grain rolls at
# 5 v0/7 (angular momentum about the contact point).  Pure Coulomb then
# flips the force at full strength every step: expected flips = the steps
# after t_r, the slip frozen below (7/2) mu g dt.  The capped law must give
# (almost) none, and leave u = 0.
# Every stream verifies, holds only finite numbers and keeps the grain
# between the plates.
# Hollow: three mutually touching scatterers (side sigma_hs); a grain is
# dropped into the hollow off its axis and given 0.3 s to settle, then
# recorded for 0.02 s.

. "$(dirname "$0")/stress.bash"
DT=7.1e-7
THR=$(calc "0.01 * 0.25 * G")

# ---- sliding to rolling on a flat floor ------------------------------------------
z=$(calc "RADIUS - rest_overlap(0.878)")
printf '# L = 4\n# columns: t id x y z vx vy vz wx wy wz\n0 0 2 2 %s 10 0 0 0 0 0\n' "$z" >slide.in
"$G" pack --encoding f64 -o slide.init.gfr slide.in
tr_steps=$(calc "2 * 10 / (7 * 0.25 * G) / $DT")
for law in capped pure; do
    sim "flat$law" --L 4 --n 1 --init slide.init.gfr --gamma 0 --mu 0.25 --friction $law --dt $DT --transient 0 \
        --time 0.02 --every $DT --encoding f64 -q
    text "flat$law"
    sane "$(scan "flat$law" 0 0.754 "$(calc "SIGMA * 1e-5")")" || eval "${law}_insane=1"
    res=$(awkm -v DT=$DT -v THR="$THR" "$(cat "$HERE/flips.awk")" "flat$law.txt")
    eval "${law}_flat=\$(get force \"\$res\")"
    eval "${law}_steps=\$(get steps \"\$res\")"
    read -r vend u <<<"$(tail -1 "flat$law.txt" | awkm '{ model_init(); printf "%.12f %.3g\n", $6, $6 - RADIUS * $10 }')"
    eval "${law}_v=$vend ${law}_u=$u ${law}_res=\"\$res\""
done
want=$(calc "$capped_steps - 1 - $tr_steps")
[ -z "$pure_insane" ] && awk -v f="$pure_flat" -v w="$want" 'BEGIN { exit !(f - w <= 3 && w - f <= 3) }' &&
    cmp_le "$(calc "absv($pure_u)")" "$(calc "3.5 * 0.25 * G * $DT")"
ok $? "pure law, flat floor, 0.02 s ($pure_steps steps): force flips at $pure_flat steps, expected $(printf %.1f "$want") (every step after t_r = $(printf %.1f "$tr_steps") steps); slip frozen at $pure_u cm/s (< (7/2) mu g dt); [$pure_res]"
[ -z "$capped_insane" ] && awk -v c="$capped_flat" -v p="$pure_flat" 'BEGIN { exit !(c <= p / 100) }' && cmp_le "$(calc "absv($capped_u)")" 1e-9 &&
    cmp_le "$(calc "absv($capped_v - 50 / 7)")" 2e-9
ok $? "capped law, the same: force flips at $capped_flat steps (pure: $pure_flat); rolls at $capped_v cm/s = 5 v0/7 with slip $capped_u cm/s; [$capped_res]"

# ---- settled in the hollow of three scatterers ---------------------------------------
awkm 'BEGIN { model_init(); d = SIGMA_HS / sqrt(3); for (k = 0; k < 3; k++) printf "%.17g %.17g\n", 2 + d * cos(2 * PI * k / 3), 2 + d * sin(2 * PI * k / 3) }' >hollow.sub
printf '# L = 4\n# scatterer-diameter = 0.2\n# columns: t id x y z vx vy vz wx wy wz\n0 0 2.01 2.005 0.31 3 -2 0 0 0 0\n' >hollow.in
"$G" pack --encoding f64 --substrate hollow.sub -o hollow.init.gfr hollow.in
zh=$(calc "sqrt(RC ^ 2 - SIGMA_HS ^ 2 / 3)")
for law in capped pure; do
    sim "hollow$law" --L 4 --n 1 --substrate hollow.init.gfr --init hollow.init.gfr --gamma 0 --mu 0.25 --friction $law \
        --dt $DT --transient 0.3 --time 0.02 --every $DT --encoding f64 -q
    text "hollow$law"
    sane "$(scan "hollow$law" 0 0.754 "$(calc "overlap_bound(4)")")" || eval "${law}_insane=1"
    res=$(awkm -v DT=$DT -v THR="$THR" "$(cat "$HERE/flips.awk")" "hollow$law.txt")
    eval "${law}_hollow=\$(get force \"\$res\") ${law}_hres=\"\$res\""
    eval "${law}_hpos=\"$(tail -1 "hollow$law.txt" | awk '{ printf "%.6f %.6f %.6f", $3, $4, $5 }')\""
done
[ -z "$pure_insane" ] && cmp_le 1000 "$pure_hollow"
ok $? "pure law, settled in the hollow (at $pure_hpos, axis at z = $(fmt "$zh")): force flips at $pure_hollow of $(get steps "$pure_hres") steps; [$pure_hres]"
[ -z "$capped_insane" ] && awk -v c="$capped_hollow" -v p="$pure_hollow" 'BEGIN { exit !(c <= p / 100) }'
ok $? "capped law, settled in the hollow (at $capped_hpos): force flips at $capped_hollow steps (pure: $pure_hollow); [$capped_hres]"

# ---- frames at every step of the default dt ---------------------------------------------
# The default dt is t_n/100 = 7.1e-5/100, which in binary is 7.100000000000001e-07:
# the value a user reads in the report, --every 7.1e-7, falls one ulp short.
sim everydt --L 4 --n 1 --init slide.init.gfr --gamma 0 --transient 0 --time 1e-5 --every 7.1e-7 -q
s=$?
ok $s "--every 7.1e-7 with the default dt (t_n/100 = 7.100000000000001e-07 s in binary): accepted (exit $s)"

finish
