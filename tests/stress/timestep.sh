#!/usr/bin/env bash
# timestep.sh -- dt at and past the stability limit.  TAP for prove (make
# stress).
#
# gransim(1): a time step past the stability limit (2/w0)(sqrt(1 + 4 z^2) -
# 2 z) of any contact type present (w0 = sqrt(kappa/m_eff), z the damping
# ratio) is refused.  The limit is computed here from doc/model.md's kappa and
# gamma (model.awk): for the defaults the smallest is that of e_n 0.36,
# sphere-sphere, 0.337 t_n.  At the limit and just past it the run must be
# refused with exit status 2 and one line naming the stability limit; just
# below it is accepted (with the warning for a dt above t_n/20).  Only the
# types present count: a scatterer limit below the others applies with a
# substrate and not without one.
#
# That the limit is the integrator's: applied to the contact ODE x'' = -w0^2
# x - 2 z w0 x', doc/model.md's step (velocity Verlet whose force takes the
# predicted velocity v* = v + a dt) is a linear map of (x, v, a).  Its
# spectral radius is measured here by power iteration, and its
# characteristic polynomial at lambda = -1, 4 - 8 z w0 dt - (w0 dt)^2, gives
# the limit in closed form.  (gransim once documented the central-difference
# limit (2/w0)(sqrt(1 + z^2) - z), 0.446 t_n, a scheme whose damping sees the
# half-step velocity: between the two limits contacts amplify instead of
# damping.)

. "$(dirname "$0")/stress.bash"
substrate

lim=$(calc "dt_documented(0.36)")
limp=$(calc "dt_documented(0.878)")
ratio=$(calc "$lim / TN")
note "documented limits: e_n 0.36 $lim s ($(fmt "$ratio") t_n), e_n 0.878 (plates) $limp s"

# refused_dt NAME DT OPTIONS...: exit 2, one line naming the limit, no output
refused_dt() {
    local name=$1 dt=$2 s
    shift 2
    sim "$name" --L 4 "$@" --dt "$dt" --transient 0 --time 0.01
    s=$?
    [ $s -eq 2 ] && one_line "$name" 'is beyond the stability limit' && [ ! -e "$name.gfr" ]
}
refused_dt at "$lim" --substrate sub.gfr
ok $? "dt = the limit $lim s (awk): refused, exit $(cat at.rc): $(grep '^gransim: ' at.err)"
past=$(calc "$lim * (1 + 1e-12)")
refused_dt past "$past" --substrate sub.gfr
ok $? "dt = limit (1 + 1e-12) = $past s: refused, exit $(cat past.rc)"
below=$(calc "$lim * (1 - 1e-9)")
sim below --L 4 --n 1 --dt "$below" --transient 0 --time 0.01
s=$?
[ $s -eq 0 ] && grep -q '^gransim: dt = .* is coarse' below.err && "$G" verify -q below.gfr
ok $? "dt = limit (1 - 1e-9) = $below s: accepted (exit $s), with the warning '$(grep -o 'dt = t_n/[0-9.]* is coarse' below.err)'"

# only the types present: a scatterer limit below the grains' and the plates'
mid=$(calc "(dt_documented(0.05) + dt_documented(0.36)) / 2")
refused_dt withsub "$mid" --substrate sub.gfr --en-scatterer 0.05
r=$?
sim nosub --L 4 --en-scatterer 0.05 --dt "$mid" --transient 0 --time 0.01
s=$?
[ $r -eq 0 ] && grep -q 'sphere-scatterer' withsub.err && [ $s -eq 0 ]
ok $? "--en-scatterer 0.05 (limit $(fmt "$(calc "dt_documented(0.05)")") s), dt $(fmt "$mid") s: refused with scatterers ($(grep -o 'of sphere-[a-z]* contacts' withsub.err)), accepted without (exit $s)"
refused_dt plate "$(calc "dt_documented(0.5)")" --en 1 --en-plate 0.5
ok $? "--en 1 --en-plate 0.5, dt = the plates' limit $(fmt "$(calc "dt_documented(0.5)")") s: refused, $(grep -o 'of sphere-[a-z]* contacts' plate.err)"

# ---- the integrator's own limit ---------------------------------------------------------
true_lim=$(calc "dt_step_map(0.36)")
rho_below=$(calc "step_radius(0.36, $below)")
rho_true=$(calc "step_radius(0.36, $true_lim * (1 - 1e-3))")
rho_past=$(calc "step_radius(0.36, $true_lim * (1 + 1e-3))")
cmp_le "$rho_true" 1 && cmp_le 1 "$rho_past"
ok $? "the step map of a contact (e_n 0.36): spectral radius $(printf %.5f "$rho_true") at 0.999 and $(printf %.5f "$rho_past") at 1.001 times (2/w0)(sqrt(1+4z^2) - 2z) = $(fmt "$true_lim") s ($(fmt "$(calc "$true_lim / TN")") t_n)"
cmp_le "$rho_below" 1
ok $? "dt just below the documented limit is inside the integrator's stability region (spectral radius $(fmt "$rho_below"), at most 1)"
rho_central=$(calc "step_radius(0.36, dt_central(0.36) * (1 - 1e-9))")
cmp_le 1.5 "$rho_central"
ok $? "the central-difference limit $(fmt "$(calc "dt_central(0.36)")") s ($(fmt "$(calc "dt_central(0.36) / TN")") t_n) is not: spectral radius $(fmt "$rho_central") just below it, so it must not be the one refused"

# A gas at both: 16 grains over scatterers, Gamma 3.5, 1 s.
A=$(calc "amplitude(3.5)")
sim gas_doc --L 4 --substrate sub.gfr --dt "$below" --transient 0 --time 1 --every 1e-3
s=$?
sc=$(scan gas_doc "$A" 0.754 "$(calc "0.05 * SIGMA")")
stop=$(grep '^gransim: step ' gas_doc.err)
# the run either ends or is stopped by the overlap guard, cleanly
{ [ $s -eq 0 ] || { [ $s -eq 1 ] && echo "$stop" | grep -q 'overlaps.*--max-overlap'; }; } && sane "$sc"
ok $? "a gas at dt = documented limit (1 - 1e-9): exit $s, frames kept verify, no NaN, inside the plates allowing the guard's 0.05 sigma; fastest grain $(fmt "$(get vmax "$sc")") cm/s${stop:+; ${stop#gransim: }}"
at=$(calc "$true_lim * (1 - 1e-3)")
sim gas_true --L 4 --substrate sub.gfr --dt "$at" --transient 0 --time 1 --every 1e-4
s=$?
sc=$(scan gas_true "$A" 0.754 "$(calc "overlap_bound(300)")")
overlaps_ok gas_true "$(get vmax "$sc")" "$A" 3.5 1e-4
o=$?
[ $s -eq 0 ] && sane "$sc" && [ $o -eq 0 ]
ok $? "the same gas at 0.999 of the step map's limit ($(fmt "$at") s): exit $s, runs 1 s, fastest grain $(fmt "$(get vmax "$sc")") cm/s; $OVL"

finish
