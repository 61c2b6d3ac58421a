#!/usr/bin/env bash
# dense.sh -- packing fraction up to 0.6 and beyond: random placement at the
# edge of what it can do, and dense layers driven at Gamma 3.5.  TAP for
# prove (make stress).
#
# gransim places grains by random sequential addition between the plates,
# at heights no scatterer reaches: over scatterers the centres have a band
# of only gap - sigma/2 - (sigma + sigma_hs)/2 = 0.214 cm, so grains are
# nearly a monolayer and the placement saturates near phi 0.6 (random
# sequential addition of disks jams at 0.547; the band lets neighbours sit
# at a horizontal distance down to sqrt(sigma^2 - 0.214^2) = 0.384 cm).  Each
# seed must either give a start without overlap (checked here on the first
# frame: no two grains closer than sigma, no grain closer than (sigma +
# sigma_hs)/2 to a scatterer centre, minimum image) or be refused at once
# with one line and exit status 1.  A layer denser than random placement can
# reach is given with --init: a square lattice of 81 grains (phi 0.77) on a
# flat floor.  Runs: the stream verifies, holds only finite numbers, keeps
# every grain between the plates, and the largest overlaps stay within the
# bound from the speeds (stress.bash).

. "$(dirname "$0")/stress.bash"
substrate
"$G" dump --substrate sub.gfr | grep -v '^#' >sub.txt

# mindist L POS.txt [SUB.txt]: the smallest grain-grain distance over sigma
# and grain-scatterer distance over (sigma + sigma_hs)/2 (floor at z = 0)
mindist() {
    awkm -v L="$1" 'BEGIN { model_init(); n = 0; m = 0 }
        function img(d) { d -= L * int(d / L); if (d > L / 2) d -= L; if (d < -L / 2) d += L; return d }
        FNR == NR { x[n] = $3; y[n] = $4; z[n] = $5; n++; next }
        { sx[m] = $2; sy[m] = $3; m++ }
        END { g = 1e9; for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) {
                  dx = img(x[i] - x[j]); dy = img(y[i] - y[j]); dz = z[i] - z[j]
                  d = sqrt(dx * dx + dy * dy + dz * dz) / SIGMA; if (d < g) g = d }
              s = 1e9; for (i = 0; i < n; i++) for (k = 0; k < m; k++) {
                  dx = img(x[i] - sx[k]); dy = img(y[i] - sy[k])
                  d = sqrt(dx * dx + dy * dy + z[i] * z[i]) / RC; if (d < s) s = d }
              printf "%.4f %.4f\n", g, s }' "$2" "${3:-/dev/null}"
}

# ---- random placement at phi 0.6 ---------------------------------------------------
placed=""
nplaced=0
for floor in scatterers flat; do
    opts=()
    sub=""
    [ $floor = scatterers ] && opts=(--substrate sub.gfr) && sub=sub.txt
    for seed in 1 2 3 4; do
        start=$(date +%s)
        sim "p$floor$seed" --L 4 "${opts[@]}" --phi 0.6 --seed "$seed" --transient 0 --time 0 --encoding f64 -q
        s=$?
        took=$(($(date +%s) - start))
        if [ $s -eq 0 ]; then
            text "p$floor$seed"
            d=$(mindist 4 "p$floor$seed.txt" $sub)
            N=$(wc -l <"p$floor$seed.txt")
            [ "$N" -eq 63 ] && awk -v g="${d% *}" -v s="${d#* }" 'BEGIN { exit !(g >= 1 && s >= 1) }'
            r=$?
            what="closest pair ${d% *} sigma (>= 1)"
            [ -n "$sub" ] && what="closest pair ${d% *} sigma, closest to a scatterer ${d#* } of the contact distance (both >= 1)"
            ok $r "phi 0.6 over $floor, seed $seed: $N grains placed in $took s, $what"
            [ $floor = scatterers ] && [ -z "$placed" ] && placed=$seed
            nplaced=$((nplaced + 1))
        else
            [ $s -eq 1 ] && one_line "p$floor$seed" '^gransim: cannot place 63 grains.*lower --phi or --n' && [ $took -le 120 ]
            # (120 s: a guard against a hang, not a speed test; make bench times it)
            ok $? "phi 0.6 over $floor, seed $seed: refused in $took s, exit $s: $(head -1 "p$floor$seed.err")"
        fi
    done
done
note "random placement at phi 0.6: $nplaced of 8 starts placed"

# ---- dense runs ---------------------------------------------------------------------------
A=$(calc "amplitude(3.5)")
# dense_run NAME DESCRIPTION OPTIONS...: 1 s at Gamma 3.5
dense_run() {
    local name=$1 what=$2
    shift 2
    gas_run "$name" "$what, Gamma 3.5" "$A" 3.5 300 1 "$@"
}
if [ -n "$placed" ]; then
    dense_run dsub "phi 0.6 over scatterers (seed $placed)" --substrate sub.gfr --phi 0.6 --seed "$placed"
else
    note "no seed placed phi 0.6 over scatterers: that run is left out"
fi
dense_run dflat "phi 0.6 on a flat floor" --phi 0.6

# a square lattice of 9 x 9 grains, spacing 4/9 cm (a gap of 0.0044 cm
# between neighbours), resting on the floor with random velocities
awkm 'BEGIN { model_init(); LCG = 4242; A = amplitude(3.5)
    print "# L = 4"; print "# columns: t id x y z vx vy vz"
    for (i = 0; i < 81; i++)
        printf "0 %d %.17g %.17g %.17g %.17g %.17g %.17g\n", i, (i % 9 + 0.5) * 4 / 9, (int(i / 9) + 0.5) * 4 / 9, RADIUS + 0.01, 20 * (lcg() - 0.5), 20 * (lcg() - 0.5), vfloor(A, 0) }' >lattice.in
"$G" pack --encoding f64 -o lattice.init.gfr lattice.in
phi=$(calc "81 * PI * SIGMA ^ 2 / (4 * 16)")
dense_run dlattice "a square lattice of 81 grains (phi $(fmt "$phi")) on a flat floor" --n 81 --init lattice.init.gfr

finish
