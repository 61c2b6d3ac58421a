#!/usr/bin/env bash
# msd_mdanalysis.sh -- msd against an implementation outside the project:
# MDAnalysis's EinsteinMSD (Debian python3-mdanalysis) with msd_type='xy',
# on the same trajectories exported with `gframe xyz --unwrapped`
# (positions in cm read as Angstrom; MDAnalysis never wraps them), at every
# lag 1 .. T-1.
#
# Trajectories: a random walk of 40 grains and 1000 frames made by awk and
# packed with `gframe pack` (box L = 2 cm, crossed many times), and a short
# gransim run (20 grains, L = 4 cm, 301 frames), which is ballistic at short
# lags and diffusive later.
#
# "Within rounding" is a bound, not a guess: gframe xyz prints 9
# significant digits (relative error <= 5e-9) and MDAnalysis's XYZ reader
# keeps float32 (<= 2^-24 = 6.0e-8), so each coordinate is off by at most
# eps = 6.5e-8 max|x|; a displacement component by 2 eps, its length by
# 2 sqrt(2) eps, and the MSD by at most 4 sqrt(2) eps sqrt(MSD) + 8 eps^2
# (|a + d|^2 - |a|^2 <= 2 |a| |d| + |d|^2, and <|a|> <= sqrt(<|a|^2>)).
# Every lag must be within that bound; the largest fraction of it used is
# printed.
#
# MDAnalysis's fft=True needs the tidynamics package, which Debian does not
# ship: then its direct windowed algorithm (fft=False) is the reference,
# and fft=True is compared too when tidynamics is importable.  TAP for
# prove; skips when MDAnalysis is missing.

. "$(dirname "$0")/../tap.bash"
tap_bin
PY=
for p in /usr/bin/python3 python3; do
    if "$p" -c 'import MDAnalysis.analysis.msd' 2>/dev/null; then PY=$p; break; fi
done
if [ -z "$PY" ]; then
    echo "1..0 # SKIP MDAnalysis is not installed (apt-get install python3-mdanalysis)"
    exit 0
fi
if [ ! -x "$BIN/msd" ] || [ ! -x "$BIN/gframe" ] || [ ! -x "$BIN/gransim" ]; then
    echo "Bail out! no msd, gframe or gransim in $BIN"
    exit 1
fi
tap_tmp msd_mda


cat >mda.py <<'PY'
import contextlib, io, sys, warnings
warnings.filterwarnings("ignore")
with contextlib.redirect_stderr(io.StringIO()):  # its deprecation noise
    import MDAnalysis as mda
    from MDAnalysis.analysis.msd import EinsteinMSD
xyz, fft = sys.argv[1], sys.argv[2] == "fft"
u = mda.Universe(xyz, format="XYZ")
m = EinsteinMSD(u, select="all", msd_type="xy", fft=fft)
m.run()
for lag, v in enumerate(m.results.timeseries):
    if lag > 0:
        print(lag, repr(float(v)))
PY
have_tidy=0
"$PY" -c 'import tidynamics' 2>/dev/null && have_tidy=1

# compare NAME: msd NAME.msd against MDAnalysis on NAME.xyz
compare() {
    name=$1
    T=$(sed -n 's/^# frames: //p' "$name.msd")
    emax=$(awk 'NF == 8 { for (i = 2; i <= 4; i++) { v = $i < 0 ? -$i : $i; if (v > m) m = v } } END { printf "%.17g", m * 6.5e-8 }' "$name.xyz")
    for mode in direct fft; do
        if [ $mode = fft ] && [ $have_tidy = 0 ]; then
            n=$((n + 1))
            echo "ok $n # skip $name: MDAnalysis fft=True needs tidynamics (not in Debian)"
            continue
        fi
        "$PY" mda.py "$name.xyz" $mode >"$name.mda.$mode" 2>"$name.err"
        ok $? "$name: MDAnalysis EinsteinMSD(msd_type='xy', fft=$([ $mode = fft ] && echo True || echo False)) runs"
        res=$(grep -v '^#' "$name.msd" | paste - "$name.mda.$mode" | awk -v e="$emax" -v T="$T" '
            { lag = $5; if (lag != NR) bad = 1; m = $2; b = 4 * sqrt(2) * e * sqrt(m) + 8 * e * e + 1e-12 * m
              d = $2 - $6; if (d < 0) d = -d; r = d / b; if (r > worst) worst = r; if (d / m > rel) rel = d / m; rows++ }
            END { printf "%d %d %.3g %.3g", rows, bad, worst, rel }')
        set -- $res
        [ "$1" = $((T - 1)) ] && [ "$2" = 0 ]
        ok $? "$name: both give lags 1 .. T-1 ($1 rows, T = $T)"
        awk -v w="$3" 'BEGIN { exit !(w <= 1) }'
        ok $? "$name: agree within the rounding bound at every lag (worst $3 of the bound; max relative difference $4)"
    done
}

# ---- a random walk by awk -----------------------------------------------------
awk 'BEGIN { srand(4242); N = 40; T = 1000; s = sqrt(2 * 0.5 * 0.01); L = 2
    print "# L = 2"; print "# columns: t id x y z"
    for (i = 0; i < N; i++) { x[i] = L * rand(); y[i] = L * rand() }
    for (t = 0; t < T; t++) {
        for (i = 0; i < N; i++) {
            printf "%.17g %d %.17g %.17g 0.22\n", t * 0.01, i, x[i], y[i]
            # Box-Muller steps, variance 2 D dt per component
            u = rand(); v = rand(); if (u < 1e-300) u = 1e-300
            r = s * sqrt(-2 * log(u)); x[i] += r * cos(6.283185307179586 * v); y[i] += r * sin(6.283185307179586 * v)
        }
    } }' >walk.txt
"$BIN/gframe" pack --encoding f64 -o walk.gfr walk.txt
ok $? "a random walk packed with gframe pack"
"$BIN/msd" --max-lag 1e9 walk.gfr >walk.msd 2>/dev/null && "$BIN/gframe" xyz --unwrapped walk.gfr >walk.xyz
ok $? "msd over every lag, and the same trajectory as extended XYZ"
crossings=$(awk '!/^#/ { c = int($3 / 2 + 1000); if (($2 in p) && p[$2] != c) k++; p[$2] = c } END { print k }' walk.txt)
[ "$crossings" -gt 400 ]
ok $? "the walkers cross the periodic boundary ($crossings x-crossings)"
compare walk

# ---- a gransim run --------------------------------------------------------------
"$BIN/gransim" --L 4 --n 20 --transient 0.2 --time 3 --every 0.01 --seed 3 --quiet -o run.gfr
ok $? "a short gransim run (20 grains, 301 frames)"
"$BIN/msd" --max-lag 1e9 run.gfr >run.msd 2>/dev/null && "$BIN/gframe" xyz --unwrapped run.gfr >run.xyz
ok $? "msd over every lag, and the same run as extended XYZ"
compare run

finish
