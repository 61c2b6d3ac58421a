#!/bin/sh
# make bench: speed and precision measurements, printed with the machine
# they ran on.  Numbers, not assertions: the machine is shared and noisy, so
# compare only ratios measured in the same run.
#
#   sh bench/run.sh BIN_DIR BENCH_BUILD_DIR
#
# Sections: the frame format (bytes per particle-frame of each encoding and
# what it does to D, T_g and g(r); read speed against plain inflate; the
# Python reader into numpy; XTC at equal precision), then the simulator.
set -eu
BIN=$1
BB=$2
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$BB/data"
D=$BB/data

echo "== machine"
echo "$(uname -srm); $(nproc) cores; $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "$(date -u '+%Y-%m-%d %H:%M UTC'); load: $(cut -d' ' -f1-3 /proc/loadavg)"
# Runs timed one at a time are pinned to the last CPU: the cores of a shared
# machine need not run equally fast, and a run that moves between them
# would mix their speeds into the ratios.
PIN=
if command -v taskset >/dev/null 2>&1 && [ "$(nproc)" -gt 1 ] && taskset -c $(($(nproc) - 1)) true 2>/dev/null; then
    PIN="taskset -c $(($(nproc) - 1))"
    echo "single-core timings pinned to CPU $(($(nproc) - 1))"
fi
export PIN

# A realistic trajectory: the paper's scene (L 16, 4100 scatterers, phi 0.15,
# Gamma 3.5, e_n 0.36), 1 s transient then 3 s recorded every 0.01 s, stored
# losslessly.  Made once and kept in the build directory.
REAL=$D/paper-phi015-f64.gfr
if [ ! -s "$REAL" ]; then
    echo "== making the reference trajectory (paper scene, 1 s + 3 s; takes a minute or two)"
    "$BIN/mksubstrate" --seed 11 -o "$D/sub.gfr"
    "$BIN/gransim" --substrate "$D/sub.gfr" --transient 1 --time 3 --every 0.01 --encoding f64 \
        --seed 11 --quiet -o "$REAL.tmp" && mv "$REAL.tmp" "$REAL"
fi

echo
echo "== frame format: encodings on $(basename "$REAL")"
printf '%-44s %8s %8s %8s %8s   %s\n' encoding pos vel omega total "change of T_g, D, g(r) vs f64"
for enc in "f64" "f32" "quant" \
    "quant --quantum-pos 1e-7 --quantum-vel 1e-6 --quantum-omega 1e-5" \
    "quant --quantum-pos 1e-9 --quantum-vel 1e-8 --quantum-omega 1e-7"; do
    # shellcheck disable=SC2086
    "$BIN/gframe" cat --encoding $enc -o "$D/enc.gfr" "$REAL"
    sizes=$("$BIN/gframe" info "$D/enc.gfr" | awk '
        $1 == "pos" || $1 == "vel" || $1 == "omega" { for (i = 1; i <= NF; i++) if ($i == "bytes") v[$1] = $(i - 1) }
        $1 == "frame" && $2 == "data:" { t = $5 }
        END { printf "%8s %8s %8s %8s", v["pos"], v["vel"], v["omega"], t }')
    err=$("$BB/encoding_error" "$REAL" "$D/enc.gfr" | sed -n 's/^relative change: //p')
    printf '%-44s %s   %s\n' "$enc" "$sizes" "$err"
done
echo "(bytes per particle-frame; 'quant' is the default: 1e-8 cm, 1e-7 cm/s, 1e-6 rad/s)"

echo
echo "== frame format: read speed (best of 7), default encoding"
"$BIN/gframe" cat --encoding quant -o "$D/default.gfr" "$REAL"
"$BB/readspeed" "$D/default.gfr" 7

echo
echo "== frame format: a trajectory into numpy: the Python reader against gframe dump | numpy.loadtxt and libgframe"
sh "$HERE/python_read.sh" "$BIN" "$BB"

echo
echo "== frame format: positions against GROMACS XTC at equal precision (MDAnalysis)"
if python3 -c 'import MDAnalysis' 2>/dev/null; then
    python3 "$HERE/xtc_compare.py" "$BIN/gframe" "$REAL" 5 6 7 8 2>/dev/null
elif /usr/bin/python3 -c 'import MDAnalysis' 2>/dev/null; then
    /usr/bin/python3 "$HERE/xtc_compare.py" "$BIN/gframe" "$REAL" 5 6 7 8 2>/dev/null
else
    echo "skipped: python3-mdanalysis is not installed (apt-get install python3-mdanalysis)"
fi

echo
echo "== simulator: the paper's scene, dt = t_n/100, one core, every integrator and LAMMPS in the same run"
echo "(gransim: 1 s simulated after placement, frames every 0.01 s to /dev/null; LAMMPS: bench/lammps,"
echo " transient phase without output, 0.1 s; 5 rounds, in turn, jump run before, between and after plain and"
echo " skip in each, and the fastest of each kept: the machine is shared, and its speed drifts over seconds)"
printf '%-5s %-4s %9s %9s %9s %9s %9s %9s %8s %9s %9s %11s %9s\n' phi N "plain ns" "skip ns" "jump ns" "plain s/s" \
    "jump s/s" "pl/jump" "contact%" "searched%" "1/contact" "LAMMPS s/s" "L/jump"
best() { # the line of stdin whose field 2 is least
    sort -g -k2,2 | head -n 1
}
sim() { # N INTEGRATOR: "ns-per-grain-step wall-s-per-sim-s contact% searched%"
    $PIN "$BIN/gransim" --substrate "$D/sub.gfr" --n "$1" --transient 1 --time 0 --every 0.01 --seed 5 \
        --integrator "$2" -o /dev/null 2>&1 |
        awk '/ns per grain-step/ { for (i = 1; i <= NF; i++) { if ($i == "ns") ns = $(i - 1); if ($i == "simulated") r = $(i - 1) } }
             /with a contact/ { c = $6; s = $(NF - 1) }
             END { printf "%s %.4g %s %s", ns, 1 / r, c, s }'
}
for pair in "0.15 252" "0.35 588"; do
    set -- $pair
    phi=$1 n=$2
    rm -f "$D/sim-plain" "$D/sim-skip" "$D/sim-jump" "$D/sim-lammps"
    for round in 1 2 3 4 5; do
        for integ in jump plain jump skip jump; do
            echo "$(sim "$n" $integ)" >>"$D/sim-$integ"
        done
        if command -v lmp >/dev/null 2>&1; then
            $PIN sh "$HERE/lammps/run.sh" -n -s 5 phi="$phi" ttrans=0.1 trec=0.01 tdump=0.01 2>&1 |
                awk '/^run.sh: transient/ { for (i = 1; i <= NF; i++) if ($i == "wall" && $(i + 1) == "s") w = $(i - 1) } END { print "-", w }' >>"$D/sim-lammps"
        fi
    done
    set -- $(best <"$D/sim-plain") $(best <"$D/sim-skip") $(best <"$D/sim-jump")
    pns=$1 pw=$2 sns=$5 jns=$9 jw=${10} contact=${11} searched=${12}
    if command -v lmp >/dev/null 2>&1; then
        lw=$(best <"$D/sim-lammps" | awk '{ print $2 }')
        ratio=$(awk -v a="$lw" -v b="$jw" 'BEGIN { printf "%.1fx", a / b }')
    else
        lw="-" ratio="(no lmp)"
    fi
    printf '%-5s %-4s %9s %9s %9s %9s %9s %9s %8s %9s %9s %11s %9s\n' "$phi" "$n" "$pns" "$sns" "$jns" "$pw" "$jw" \
        "$(awk -v a="$pw" -v b="$jw" 'BEGIN { printf "%.2fx", a / b }')" "$contact" "$searched" \
        "$(awk -v c="$contact" 'BEGIN { printf "%.0fx", 100 / c }')" "$lw" "$ratio"
done
echo "(ns: per grain-step; s/s: wall seconds per simulated second; contact%: grain-steps with a contact, the"
echo " floor of the work: 1/contact is the speed-up over plain if a grain-step in contact cost what an average"
echo " plain grain-step costs; searched%: grain-steps the jump integrator stepped; LAMMPS: apt-get install lammps)"

echo
echo "== simulator: cost against size at phi 0.15, Gamma 3.5, e_n 0.36 (jump; 0.3 s after placement)"
echo "(about 25,000 grains at every size: (160/L)^2 realisations of the smaller boxes, seeds 1, 2, ...,"
echo " so that each size averages over as many grains; each size run 3 times, the sizes in turn, the"
echo " fastest of the 3 kept: the machine is shared)"
printf '%-5s %-7s %-8s %-6s %9s %9s %11s %10s %12s\n' L N scatterers runs "ns" "vs L 16" "flights/g/s" "max RSS MB" "pair lists/g"
for round in 1 2 3; do
    for L in 16 32 64 160; do
        n=$(awk -v l=$L 'BEGIN { printf "%d", 1680 * 0.15 * (l / 16)^2 + 0.5 }')
        ns=$(awk -v l=$L 'BEGIN { printf "%d", 4100 * (l / 16)^2 + 0.5 }')
        runs=$(awk -v l=$L 'BEGIN { printf "%d", (160 / l)^2 }')
        [ -s "$D/sub-$L.gfr" ] || "$BIN/mksubstrate" --L "$L" --n "$ns" --seed 3 --quiet -o "$D/sub-$L.gfr"
        : >"$D/scale-$L-$round.err"
        for seed in $(seq 1 "$runs"); do
            $PIN /usr/bin/time -f 'rss %M' "$BIN/gransim" --L "$L" --substrate "$D/sub-$L.gfr" --n "$n" --transient 0.3 \
                --time 0 --every 0.01 --seed "$seed" -o /dev/null >>"$D/scale-$L-$round.err" 2>&1 || true
        done
    done
done
for L in 16 32 64 160; do
    n=$(awk -v l=$L 'BEGIN { printf "%d", 1680 * 0.15 * (l / 16)^2 + 0.5 }')
    ns=$(awk -v l=$L 'BEGIN { printf "%d", 4100 * (l / 16)^2 + 0.5 }')
    runs=$(awk -v l=$L 'BEGIN { printf "%d", (160 / l)^2 }')
    # ns per grain-step of the fastest round: its wall time, the sum over its
    # runs of 0.3 s over each run's simulated s per wall s (4 digits), over
    # its grain-steps at the paper's dt, t_n/100
    for round in 1 2 3; do
        awk -v n="$n" -v runs="$runs" -v dt=7.1e-7 '
            /ns per grain-step/ { for (i = 1; i <= NF; i++) if ($i == "simulated") wall += 0.3 / $(i - 1) }
            /free flights in closed form/ { fl += $7 }
            /one grain at a time/ { for (i = 1; i <= NF; i++) if ($i == "pair") pl += $(i - 1) }
            /^rss / { if ($2 / 1024 > m) m = $2 / 1024 }
            END { printf "%.6f %.6g %.1f %.3g\n", 1e9 * wall / (runs * n * 0.3 / dt), fl / (runs * n * 0.3), m, pl / (runs * n) }' \
            "$D/scale-$L-$round.err"
    done | sort -n | head -1 >"$D/scale-$L.best"
    read -r c fl m pl <"$D/scale-$L.best"
    [ -n "${ref:-}" ] || ref=$c
    printf '%-5s %-7s %-8s %-6s %9.3f %9s %11.0f %10.1f %12s\n' "$L" "$n" "$ns" "$runs" "$c" \
        "$(awk -v c="$c" -v r="$ref" 'BEGIN { printf "%.2f", c / r }')" "$fl" "$m" "$pl"
done
echo "(ns: per grain-step; vs L 16: its ratio to L 16's; flights/g/s: free flights per grain per simulated"
echo " second, the work a grain asks for; max RSS: the whole process, frames written every 0.01 s;"
echo " pair lists/g: pair lists renewed for one grain, per grain)"

echo
echo "== simulator: the paper preset projected, and two realisations at once"
sh "$HERE/paper_projection.sh" "$BIN" "$D/proj"
echo "-- what two programs at once share (bench/two_cores.sh)"
sh "$HERE/two_cores.sh" "$BIN" "$BB" "$D/two"

echo
echo "== simulator: where a step's instructions go (callgrind; counts do not depend on the machine's load)"
sh "$HERE/cost_breakdown.sh" "$BIN" "$D/cost"

echo
echo "== analysis tools against decompression alone and MDAnalysis (each makes its trajectory once)"
for b in msd vdf rdf; do
    echo "-- $b"
    bash "$HERE/${b}_speed.sh" "$BIN" 2>&1 | grep -v '^$'
done
echo "-- mksubstrate"
sh "$HERE/substrate_speed.sh" "$BIN" 2>&1

echo
echo "== run time against error (dt = t_n/10 ... t_n/400, both integrators)"
sh "$HERE/work_precision.sh" "$BIN" "$BB"
