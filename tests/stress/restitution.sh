#!/usr/bin/env bash
# restitution.sh -- e_n at both ends: nominal 0.05 (strong damping) and 1
# (none), and --restitution real near the floor of what the clamped law can
# produce.  TAP for prove (make stress).
#
# Single impacts: a grain falls head-on (no tangential velocity, so friction
# plays no part) onto one scatterer at 200 cm/s, plates still; its speed
# just before and just after the contact, from frames 2e-5 s apart and free
# fall, gives the restitution, compared with the clamped law's (model.awk).
# How far one impact may be off, from the integrator: where a contact begins
# the dashpot force jumps from 0 to gamma v_n, and the step holding that
# start applies it for up to one dt too long or too short, an impulse of at
# most gamma v_n dt = 2 beta dt m_eff v_n (beta = -ln e_n / t_n); the rest of
# the contact is linear, so the outgoing speed is off by at most 2 beta dt e
# v_n.  Gravity during the contact adds g t_n / v_n.  For e_n = 1 there is no
# jump, only kinks in the force, (pi dt / t_n)^2 / 4 of the speed.  The start
# is placed at five phases across one step.
#
# Gases: 16 grains over the scatterers at Gamma 3.5 for 2 s, frames every
# 1e-4 s; the stream verifies, holds only finite numbers, keeps every grain
# between the plates, and the largest overlaps stay within the bound from the
# speeds (stress.bash).

. "$(dirname "$0")/stress.bash"
substrate

# ---- --restitution real below the floor ---------------------------------------
sim real005 --L 4 --n 4 --transient 0 --time 0.01 --restitution real --en 0.05 -q
s=$?
floor=$(calc "clamped_e(1e-300)")
[ $s -eq 2 ] && one_line real005 'restitution of 0\.05 cannot be produced' && [ ! -e real005.gfr ]
ok $? "--restitution real --en 0.05: refused, exit $s, one line '$(grep '^gransim: ' real005.err)' (the clamped law tends to e^-2 = $(fmt "$floor") as e_n -> 0)"
[ $s -ne 2 ] && diag real005.err

# ---- nominal 0.05: what the start-up report says it gives ------------------------
want=$(calc "clamped_e(0.05)")
sim report --L 4 --n 4 --substrate sub.gfr --transient 0 --time 0.001 --en 0.05
said=$(sed -n 's/^gransim: sphere-scatterer: nominal e_n 0.05 gives restitution \([0-9.]*\),.*/\1/p' report.err)
awk -v a="$said" -v b="$want" 'BEGIN { d = a - b; exit !(a != "" && d < 6e-5 && d > -6e-5) }'
ok $? "--en 0.05 runs; its report says restitution $said, the clamped law gives $(printf %.4f "$want")"

# drop NAME EN PHASE [OPTIONS...]: one head-on impact on a scatterer at
# 200 cm/s, the contact starting PHASE of a step after a step boundary;
# prints the restitution measured
printf '2 2\n' >one.txt
drop() {
    local name=$1 en=$2 phase=$3
    shift 3
    local z0
    z0=$(calc "RC + 0.13 + $phase * 200 * 7.1e-7")
    printf '# L = 4\n# scatterer-diameter = 0.2\n# columns: t id x y z vx vy vz\n0 0 2 2 %s 0 0 -200\n' "$z0" >"$name.in"
    "$G" pack --encoding f64 --substrate one.txt -o "$name.init.gfr" "$name.in" 2>/dev/null
    sim "$name" --L 4 --n 1 --substrate "$name.init.gfr" --init "$name.init.gfr" --gamma 0 --en "$en" --dt 7.1e-7 \
        --transient 0 --time 0.0014 --every 2e-5 --encoding f64 "$@" || return 1
    text "$name"
    awkm '
        BEGIN { model_init() }
        $5 > RC && $8 < 0 { zi = $5; vi = $8 }
        $5 > RC && $8 > 0 && zo == "" { zo = $5; vo = $8 }
        END { if (zo == "") exit 1; printf "%.6f\n", sqrt(vo * vo + 2 * G * (zo - RC)) / sqrt(vi * vi + 2 * G * (zi - RC)) }' "$name.txt"
}
# drops EN TOL [OPTIONS...]: five phases; sets LO HI and BAD
drops() {
    local en=$1 tol=$2 want=$3 p e
    shift 3
    LO=9 HI=-9 BAD=""
    for p in 0 0.2 0.4 0.6 0.8; do
        e=$(drop "d$en-$p" "$en" "$p" "$@") || { BAD="$BAD phase $p: no bounce"; continue; }
        LO=$(awk -v a="$LO" -v b="$e" 'BEGIN { print (b < a ? b : a) }')
        HI=$(awk -v a="$HI" -v b="$e" 'BEGIN { print (b > a ? b : a) }')
        awk -v e="$e" -v w="$want" -v t="$tol" 'BEGIN { d = e - w; exit !(d <= t && -d <= t) }' || BAD="$BAD phase $p: $e;"
    done
}

e05=$(calc "clamped_e(0.05)")
tol=$(calc "2 * (-log(0.05) / TN) * 7.1e-7 * clamped_e(0.05) + G * TN / 200")
drops 0.05 "$tol" "$e05"
[ -z "$BAD" ]
ok $? "e_n 0.05, one impact at 200 cm/s, five start phases: restitution $LO .. $HI, clamped law $(printf %.4f "$e05") +- $(fmt "$tol") (2 beta dt e + g t_n/v)${BAD:+:$BAD}"

tol=$(calc "(PI * 7.1e-7 / TN) ^ 2 / 4 + G * TN / 200")
drops 1 "$tol" 1
[ -z "$BAD" ]
ok $? "e_n 1, the same impacts: restitution $LO .. $HI, exactly 1 for the law, +- $(fmt "$tol") ((pi dt/t_n)^2/4 + g t_n/v)${BAD:+:$BAD}"

# ---- --restitution real 0.14: a contact of a few steps ---------------------------
nom=$(calc "nominal_for(0.14)")
sim real014 --L 4 --n 4 --substrate sub.gfr --transient 0 --time 0.001 --restitution real --en 0.14
s=$?
said=$(sed -n 's/^gransim: sphere-scatterer: nominal e_n \([0-9.e+-]*\) gives restitution 0.1400.*/\1/p' real014.err)
steps=$(calc "clamped_tc($nom) / 7.1e-7")
[ $s -eq 0 ] && awk -v a="$said" -v b="$nom" 'BEGIN { exit !(a != "" && (a / b - 1) ^ 2 < 1e-6) }'
ok $? "--restitution real --en 0.14 runs: nominal e_n $said reported, $(fmt "$nom") solved here; its contact lasts $(fmt "$steps") steps of the default dt"
tol=$(calc "2 * (-log($nom) / TN) * 7.1e-7 * 0.14 + G * TN / 200")
drops 0.14 "$tol" 0.14 --restitution real
[ -z "$BAD" ]
ok $? "--restitution real --en 0.14, five start phases: restitution $LO .. $HI, within 2 beta dt e + g t_n/v = $(fmt "$tol") of 0.14 (beta dt = $(fmt "$(calc "-log($nom) / TN * 7.1e-7")"): coarse, and not warned about)${BAD:+:$BAD}"

# ---- gases at both ends ----------------------------------------------------------
A=$(calc "amplitude(3.5)")
for en in 0.05 1; do
    gas_run "gas$en" "e_n $en: 16 grains over scatterers, Gamma 3.5" "$A" 3.5 300 2 --substrate sub.gfr --en "$en"
done

finish
