#!/bin/sh
# rdf_speed.sh -- how fast rdf turns a realistic trajectory into g(r),
# against decompression alone and against MDAnalysis' InterRDF, measured in
# the same run.  Numbers, not assertions: the machine is shared, compare the
# ratios.
#
#   sh bench/rdf_speed.sh BIN_DIR
#
# The trajectory: the paper's scene (L 16, 4100 scatterers, phi 0.15 = 253
# grains, Gamma 3.5, e_n 0.36), 1 s transient, 20 s recorded every 0.005 s
# (4001 frames), default (quant) encoding with every field.  Made once
# (about 2 minutes) and kept as $RDF_BENCH_DIR/paper.gfr (default
# ${TMPDIR:-/tmp}/granular-rdf-bench); RDF_BENCH_TIME=5 makes a shorter one.
#
# Timed (wall seconds, best of 5):
#   gframe verify   decodes every field of every frame: decompression alone
#   rdf             the default: rmax = L/2, all pairs (79 % of the pairs are
#                   within rmax, a cell list cannot save much)
#   rdf --rmax 5    a cell list
#   rdf --method all --rmax 5   the all-pairs reference on the same bins
# and, on the first 500 frames (InterRDF's 4001 take over a minute), side by
# side in the same run with rdf on the same frames: InterRDF (MDAnalysis,
# Debian python3-mdanalysis), .run() alone; and the plain baseline, a
# numpy histogram of every pair's minimum-image distance, frame by frame
# (the all-pairs work rdf does at rmax L/2), both on positions already in
# memory (Debian's /usr/bin/python3, not a python3 first on PATH).
#
# POSIX sh, awk; GNU date %N for sub-second times.

bin=${1:-build/bin}
if [ ! -x "$bin/rdf" ] || [ ! -x "$bin/gframe" ]; then
    echo "usage: sh bench/rdf_speed.sh BIN_DIR (no $bin/rdf or $bin/gframe)" >&2
    exit 2
fi
case $(date +%N) in
*N | "") echo "rdf_speed: needs date +%N (GNU date) for sub-second times" >&2; exit 2 ;;
esac
dir=${RDF_BENCH_DIR:-${TMPDIR:-/tmp}/granular-rdf-bench}
mkdir -p "$dir" || exit 1
traj=$dir/paper.gfr
rec=${RDF_BENCH_TIME:-20}
if [ ! -s "$traj" ]; then
    echo "# making the trajectory (paper scene, 1 s + $rec s every 0.005 s; a few minutes) in $dir"
    "$bin/mksubstrate" --seed 1 --quiet -o "$dir/sub.gfr" || exit 1
    "$bin/gransim" --quiet --substrate "$dir/sub.gfr" --transient 1 --time "$rec" --every 0.005 \
        -o "$traj.tmp" && mv "$traj.tmp" "$traj" || exit 1
fi

# best WALL-SECONDS of 5 runs of a command (output to /dev/null)
best() {
    b=
    for run in 1 2 3 4 5; do
        t0=$(date +%s%N)
        "$@" >/dev/null 2>&1 || { echo "rdf_speed: failed: $*" >&2; exit 1; }
        t1=$(date +%s%N)
        ns=$((t1 - t0))
        if [ -z "$b" ] || [ "$ns" -lt "$b" ]; then b=$ns; fi
    done
    awk -v ns="$b" 'BEGIN { printf "%.3f", ns / 1e9 }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }

cpu=$(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null)
info=$("$bin/gframe" info "$traj")
n=$(echo "$info" | awk '$1 == "particles:" { print $2 }')
frames=$(echo "$info" | awk '$1 == "frames:" { print $2 }')
echo "# rdf speed on $(basename "$traj"): $n grains, $frames frames"
echo "# $(uname -sm), ${cpu:-unknown cpu}, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%Y-%m-%dT%H:%MZ)"
tv=$(best "$bin/gframe" verify "$traj")
td=$(best "$bin/rdf" "$traj")
tc=$(best "$bin/rdf" --rmax 5 "$traj")
ta=$(best "$bin/rdf" --rmax 5 --method all "$traj")
printf '%-44s %8s %14s\n' "command" "wall/s" "x decompress"
printf '%-44s %8s %14s\n' "gframe verify (decompress every field)" "$tv" "1.00"
printf '%-44s %8s %14s\n' "rdf (rmax L/2 = 18.18 sigma, all pairs)" "$td" "$(ratio "$td" "$tv")"
printf '%-44s %8s %14s\n' "rdf --rmax 5 (cell list)" "$tc" "$(ratio "$tc" "$tv")"
printf '%-44s %8s %14s\n' "rdf --rmax 5 --method all" "$ta" "$(ratio "$ta" "$tv")"
pairs=$(awk -v n="$n" -v f="$frames" 'BEGIN { print n * (n - 1) / 2 * f }')
echo "# all pairs at rmax L/2: $(awk -v t="$td" -v p="$pairs" 'BEGIN { printf "%.2f", t / p * 1e9 }') ns per pair (decoding included)"

py=
for p in /usr/bin/python3; do
    if "$p" -c 'import MDAnalysis' 2>/dev/null; then py=$p; break; fi
done
if [ -z "$py" ]; then
    echo "# MDAnalysis: skipped (apt-get install python3-mdanalysis)"
    exit 0
fi
sub=$dir/first500.gfr
[ -s "$sub" ] || "$bin/gframe" cat --to 3.4975 -o "$sub" "$traj" || exit 1
"$bin/gframe" dump --fields pos "$sub" | awk '!/^#/ { print $3, $4 }' >"$dir/first500.txt" || exit 1
out=$("$bin/rdf" "$sub") || exit 1
L=$(echo "$out" | awk '$2 == "L:" { print $3 }')
rcut=$(echo "$out" | awk '$2 == "rmax-cm:" { print $3 }')
nbins=$(echo "$out" | awk '$2 == "bins:" { print $3 }')
f500=$(echo "$out" | awk '$2 == "frames:" { print $3 }')
tr=$(best "$bin/rdf" "$sub")
tm=$("$py" - "$dir/first500.txt" "$n" "$L" "$rcut" "$nbins" <<'EOF' 2>/dev/null
import sys, time, warnings
warnings.filterwarnings("ignore")
import numpy as np
import MDAnalysis as mda
from MDAnalysis.coordinates.memory import MemoryReader
from MDAnalysis.analysis.rdf import InterRDF
path, n, L, rcut, nbins = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
xy = np.loadtxt(path).reshape(-1, n, 2)
xyz = np.zeros(xy.shape[:2] + (3,), dtype=np.float32)
xyz[:, :, :2] = xy
u = mda.Universe.empty(n, trajectory=True)
u.load_new(xyz, format=MemoryReader, dimensions=[L, L, 64 * L, 90, 90, 90])
t0 = time.perf_counter()
InterRDF(u.atoms, u.atoms, nbins=nbins, range=(0, rcut), exclusion_block=(1, 1)).run()
t_mda = time.perf_counter() - t0
# numpy: every pair's minimum-image distance, histogrammed, frame by frame
i, j = np.triu_indices(n, 1)
t0 = time.perf_counter()
h = np.zeros(nbins)
for f in xy:
    d = f[i] - f[j]
    d -= L * np.rint(d / L)
    h += np.histogram(np.hypot(d[:, 0], d[:, 1]), bins=nbins, range=(0, rcut))[0]
t_np = time.perf_counter() - t0
print("%.3f %.3f" % (t_mda, t_np))
EOF
)
[ -n "$tm" ] || { echo "# MDAnalysis: failed"; exit 0; }
set -- $tm
echo "# first $f500 frames, rmax L/2, $nbins bins: rdf $tr s (reading the stream included);"
echo "# positions already in memory: numpy all pairs $2 s (rdf $(ratio "$2" "$tr")x faster),"
echo "# MDAnalysis InterRDF.run() $1 s (rdf $(ratio "$1" "$tr")x faster)"
