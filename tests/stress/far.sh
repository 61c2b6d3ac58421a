#!/usr/bin/env bash
# far.sh -- large unwrapped coordinates.  Positions are written unwrapped
# (the box is periodic), so a long run's grains drift far from the box;
# does the dynamics at x ~ 1e6 cm agree with the same state at x ~ 1?  TAP
# for prove (make stress).
#
# A gas of 16 grains over scatterers (Gamma 3.5, taken after 0.2 s) is
# started as it is ("near") and shifted by 1e6 cm = 250000 L in x and y
# ("far", exactly representable: near = far - 1e6 to the bit).  Both run
# 0.02 s.  What may differ: each step rounds x + v dt + a dt^2/2 to the grid
# of the coordinate, ulp(1e6) = 2^-33 cm in the far run, so its positions
# take up to ulp/2 of error per step; for a grain in free flight the error
# has the same sign every step (x is on the grid, the increment nearly the
# same), so after k steps |far - near| <= k ulp/2, and its velocity, which
# no position enters, is the same to the bit.  Collisions then amplify
# position differences; the amplification A(t) is measured on the same
# scene by moving every grain's x by one ulp(1e6) in a third run ("pert"):
# A(t) = max over s <= t of |pert - near| / ulp.  The far run must stay
# within A(t) k ulp/2 (the errors injected at later steps are amplified
# less).  At x ~ 1e12 cm ulp(x)/2 = 6e-5 cm exceeds a step's motion v dt =
# 7e-6 cm at 10 cm/s, so x can no longer change at all: gransim should
# refuse or warn (its quant encoding does refuse; with f64 it runs on).

. "$(dirname "$0")/stress.bash"
substrate
DT=7.1e-7
ULP=$(calc "2 ^ -33")
sim base --L 4 --substrate sub.gfr --dt $DT --transient 0.2 --time 0 --encoding f64 -q
text base
# shift DX DY DELTA: the base frame as pack text, x + DX + DELTA, y + DY
shift_state() {
    awk -v dx="$1" -v dy="$2" -v d="$3" 'BEGIN { print "# L = 4"; print "# columns: t id x y z vx vy vz wx wy wz" }
        { printf "0 %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", $2, $3 + dx + d, $4 + dy, $5, $6, $7, $8, $9, $10, $11 }'
}
shift_state 1e6 1e6 0 <base.txt >far.in
# near = far - 1e6, exactly
awk '/^#/ { print; next } { $3 = sprintf("%.17g", $3 - 1e6); $4 = sprintf("%.17g", $4 - 1e6); print }' far.in >near.in
awk -v d="$ULP" '/^#/ { print; next } { $3 = sprintf("%.17g", $3 + d); print }' near.in >pert.in
for c in near far pert; do
    "$G" pack --encoding f64 -o "$c.init.gfr" "$c.in"
    sim "$c" --L 4 --n 16 --substrate sub.gfr --init "$c.init.gfr" --dt $DT --transient 0 --time 0.02 --every 1e-3 --encoding f64 -q
    text "$c"
done
A=$(calc "amplitude(3.5)")
[ "$(cat near.rc far.rc pert.rc | tr -d '\n')" = 000 ] && sane "$(scan near "$A" 0.754 "$(calc "overlap_bound(300)")")" &&
    sane "$(scan far "$A" 0.754 "$(calc "overlap_bound(300)")")"
ok $? "near, far (x, y + 1e6 cm) and perturbed runs of 16 grains, 0.02 s: exit $(cat near.rc far.rc pert.rc | tr '\n' ' '| sed 's/ $//'), near and far streams sound, no NaN, inside the plates"

res=$(paste near.txt far.txt pert.txt | awkm -v DT=$DT -v U="$ULP" '
    BEGIN { model_init(); nf = 0; last = "none"; amp = 1 }
    function frame() { if (nf == 0) return
        if (dp / U > amp) amp = dp / U
        k = tt / DT; allow = amp * (k * U / 2 + 2 * U)
        if (df > allow) bad++
        if (df / allow > ratio) ratio = df / allow
        dfl = df; dpl = dp; al = allow; df = 0; dp = 0 }
    $1 != last { frame(); nf++; last = $1; tt = $1 }
    { d = maxv(absv($14 - 1e6 - $3), maxv(absv($15 - 1e6 - $4), absv($16 - $5))); if (d > df) df = d
      d = maxv(absv($25 - $3), maxv(absv($26 - $4), absv($27 - $5))); if (d > dp) dp = d
      id = $2; if (nf == 1) { v0x[id] = $6; v0y[id] = $7 } else if ($6 != v0x[id] || $7 != v0y[id]) busy[id] = 1
      # free-flight check, kept per grain: the far error and whether the velocities are the same bits
      fe[id] = maxv(fe[id], maxv(absv($14 - 1e6 - $3), absv($15 - 1e6 - $4))); if ($17 != $6 || $18 != $7 || $19 != $8) vdiff[id] = 1
      kk[id] = $1 / DT }
    END { frame(); free = 0; fbad = 0; fworst = 0
        for (id in v0x) if (!(id in busy)) { free++; if ((id in vdiff) || fe[id] > kk[id] * U / 2 + 2 * U) fbad++; if (fe[id] / (kk[id] * U / 2) > fworst) fworst = fe[id] / (kk[id] * U / 2) }
        printf "frames %d far %.3g pert %.3g amp %.3g allow %.3g ratio %.3g bad %d free %d fbad %d fworst %.3g\n", nf, dfl, dpl, amp, al, ratio, bad + 0, free, fbad, fworst }')
[ "$(get bad "$res")" = 0 ] && [ "$(get frames "$res")" -eq 21 ]
ok $? "x ~ 1e6 cm: after 0.02 s far - near = $(get far "$res") cm ($(fmt "$(calc "$(get far "$res") / SIGMA")") sigma), within A k ulp/2 = $(get allow "$res") cm at every frame (at most $(get ratio "$res") of it; amplification A = $(get amp "$res"), perturbed run off by $(get pert "$res") cm)"
[ "$(get free "$res")" -gt 0 ] && [ "$(get fbad "$res")" = 0 ]
ok $? "x ~ 1e6 cm: the $(get free "$res") grains in free flight throughout have the same velocities to the bit and positions within k ulp/2 (largest $(get fworst "$res") of it)"

# ---- x ~ 1e12 cm ------------------------------------------------------------------
printf '# L = 4\n# columns: t id x y z vx vy vz\n0 0 1000000000002 2 0.3 10 0 0\n' >huge.in
"$G" pack --encoding f64 -o huge.init.gfr huge.in
sim hugeq --L 4 --n 1 --init huge.init.gfr --transient 0 --time 0.01 --every 0.005 -q
s=$?
[ $s -eq 1 ] && one_line hugeq "a step's motion is lost to rounding"
ok $? "x ~ 1e12 cm with the default quant encoding: refused, exit $s: $(grep "^gransim: " hugeq.err)"
sim hugef --L 4 --n 1 --init huge.init.gfr --transient 0 --time 0.01 --every 0.005 --encoding f64
s=$?
text hugef
moved=$(tail -1 hugef.txt | awk '{ printf "%.17g", $3 - 1000000000002 }')
want=$(tail -1 hugef.txt | awk '{ printf "%.6g", 10 * $1 }')
warned=$(grep -v '^gransim: [0-9]* grains\|nominal e_n\|contacts per step\|steps in\|grain-steps' hugef.err | head -1)
note "x ~ 1e12 cm, --encoding f64: exit $s, moved $moved cm in 0.01 s at 10 cm/s (free flight: $want cm); warning: ${warned:-none}"
{ [ $s -ne 0 ] || [ -n "$warned" ] || awk -v m="$moved" -v w="$want" 'BEGIN { exit !(m > 0.99 * w && m < 1.01 * w) }'; }
ok $? "x ~ 1e12 cm, --encoding f64: refused, warned about, or moving right (moved $moved cm, free flight $want cm; exit $s: $(grep -m1 "^gransim: " hugef.err))"

finish
