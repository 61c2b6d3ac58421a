#!/usr/bin/env bash
# gransim_jump.sh -- the jump integrator measures what the step integrators
# measure.  TAP for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/gransim_jump.sh
#
# The jump integrator differs from the plain one by rounding, which the chaos
# of the collisions then amplifies (tests/physics_jump.c): single runs differ,
# their statistics must not.  For S seeds of one scene (a quarter of the
# paper's box, L 8 cm, 63 grains over its substrate, Gamma 3.5, e_n 0.36),
# each run both ways: with --integrator jump and --integrator skip (the plain
# integrator's bits, tests/gransim_skip.sh, at twice its speed).  For each of
# T_g (vdf), D (msd + fitdiff), g(sigma) (rdf) and the VDF's tail slope for
# c in [0.5, 1.5] (vdf --tails), the means over seeds must agree within 4
# standard errors of their difference (the spread between seeds; a false
# alarm once in 16,000 per quantity for Gaussian means).  The same again
# with plate friction on the centre's velocity (--plate-friction centre) at
# e_n 1, where that law changes the VDF most; and with rolling resistance
# (--mu-roll 0.2) at e_n 1.
#
# GRANSIM_JUMP_SEEDS=N and GRANSIM_JUMP_TIME=T make the long form (make
# check-long runs 16 seeds of 8 s).

. "$(dirname "$0")/tap.bash"
tap_bin
S=$BIN/gransim
for p in gransim mksubstrate msd fitdiff vdf rdf; do
    if [ ! -x "$BIN/$p" ]; then
        echo "Bail out! no $BIN/$p: build it with make, or set GRANULAR_BIN"
        exit 1
    fi
done
SEEDS=${GRANSIM_JUMP_SEEDS:-6}
TIME=${GRANSIM_JUMP_TIME:-2}

tap_tmp gransim_jump


"$BIN/mksubstrate" --L 8 --n 1025 --seed 7 -o sub.gfr 2>mksub.err || { diag mksub.err; echo "Bail out! mksubstrate failed"; exit 1; }

# measure RUN: one line "Tg D g slope" from the stream RUN.gfr
measure() {
    local r=$1 tg d g sl
    "$BIN/vdf" -o "$r.vdf" "$r.gfr" 2>/dev/null || return 1
    "$BIN/vdf" --tails -o "$r.tails" "$r.gfr" 2>/dev/null || return 1
    "$BIN/msd" -o "$r.msd" "$r.gfr" 2>/dev/null || return 1
    "$BIN/fitdiff" --from 0.2 --to 1 "$r.msd" >"$r.fit" 2>/dev/null || return 1
    "$BIN/rdf" --rmax 2 -o "$r.rdf" "$r.gfr" 2>/dev/null || return 1
    tg=$(awk '/^# Tg:/ { print $3 }' "$r.vdf")
    d=$(awk '/^# D:/ { print $3 }' "$r.fit")
    g=$(awk '/^# g-contact:/ { print $3 }' "$r.rdf")
    sl=$(awk '/^# slope-mid:/ { print $3 }' "$r.tails")
    [ -n "$tg" ] && [ -n "$d" ] && [ -n "$g" ] && [ -n "$sl" ] || return 1
    echo "$tg $d $g $sl"
}

# compare TAG LAW ARGS...: S seeds of the scene with plate friction LAW (and
# ARGS), jump against skip, four quantities; TAG names the files
compare() {
    local tag=$1 law=$2 bad=0 seed integ col res mj ms se z
    shift 2
    for seed in $(seq 1 "$SEEDS"); do
        for integ in jump skip; do
            "$S" --L 8 --n 63 --substrate sub.gfr --seed "$seed" --transient 0.5 --time "$TIME" --every 0.01 \
                --plate-friction "$law" "$@" --integrator $integ -q -o "$tag-$integ$seed.gfr" 2>"$tag-$integ$seed.err" &&
                measure "$tag-$integ$seed" >>"$tag-$integ.txt" || { bad=1; diag "$tag-$integ$seed.err"; }
        done
    done
    [ $bad -eq 0 ] && [ "$(wc -l <"$tag-jump.txt")" -eq "$SEEDS" ] && [ "$(wc -l <"$tag-skip.txt")" -eq "$SEEDS" ]
    ok $? "$law law $*: $SEEDS seeds of $TIME s run and measured with both integrators"
    names=(T_g D "g(sigma)" "VDF tail slope (c 0.5-1.5)")
    for col in 1 2 3 4; do
        res=$(paste "$tag-jump.txt" "$tag-skip.txt" | awk -v c=$col -v k="$SEEDS" '
            { a = $c; b = $(c + 4); sa += a; sb += b; qa += a * a; qb += b * b }
            END {
                ma = sa / k; mb = sb / k
                va = (qa - k * ma * ma) / (k - 1); vb = (qb - k * mb * mb) / (k - 1)
                se = sqrt((va + vb) / k); z = se > 0 ? (ma - mb) / se : 0
                printf "%.5g %.5g %.3g %.2f\n", ma, mb, se, z
            }')
        read -r mj ms se z <<<"$res"
        awk -v z="$z" 'BEGIN { exit !(z > -4 && z < 4) }'
        ok $? "$tag: ${names[$((col - 1))]}: jump $mj, plain $ms, difference $(awk -v z="$z" 'BEGIN { printf "%+.2f", z }') standard errors (se $se, $SEEDS seeds of $TIME s)"
    done
}

compare contact contact
# the centre law where it matters most (the VDF's central peak, Gamma 3.5,
# e_n 1), and where its plate contacts wake neighbours (gs_sim.c, note)
compare centre centre --en 1
# rolling resistance where it makes a central peak (e_n 1): a contact force
# like the others, which the energy bound must survive (doc/model.md)
compare rolling contact --en 1 --mu-roll 0.2
finish
