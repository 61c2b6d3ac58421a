#!/usr/bin/env bash
# msd_speed.sh -- how fast msd is against decompressing the same stream
# and against MDAnalysis.  Numbers, not assertions.
#
#   sh bench/msd_speed.sh BIN_DIR
#
# The trajectory: the paper's scene (L 16 cm, 4100 scatterers, phi 0.15,
# Gamma 3.5, e_n 0.36: 253 grains), 1 s transient, 20 s recorded every
# 0.005 s (4001 frames), default quant encoding.  Made once (a few minutes)
# into $MSD_BENCH_DIR (default /tmp/msd-bench) and reused.
#
# Timed, best of 5 wall-clock runs (the CPU seconds of that run beside):
#   gframe verify          decompresses every field and checks every CRC;
#   msd (fft)              the default, lags up to half the window;
#   msd, every lag         --max-lag the whole window (the work MDAnalysis does);
#   msd --stream           the multiple-tau mode;
#   msd --direct           the O(T^2) check (half the window, and every lag);
#   the fair baselines     an FFT MSD, the same O(T log T) algorithm as ours and as
#                          MDAnalysis's EinsteinMSD with fft=True, measured in the
#                          same run on the same positions held in memory: numpy's
#                          FFT (Debian python3-numpy), and MDAnalysis fft=True when
#                          tidynamics imports (it is not in Debian).  Their time
#                          counts the MSD alone; ours counts reading and
#                          decompressing the stream as well.  MDAnalysis's
#                          fft=False is the O(T^2) sum of msd --direct: not a fair
#                          baseline for the default, and not timed.
#                          Debian's /usr/bin/python3, not a python3 first on PATH.
set -u
BIN=${1:-build/bin}
case $BIN in /*) ;; *) BIN=$PWD/$BIN ;; esac
for t in msd gframe gransim mksubstrate; do
    if [ ! -x "$BIN/$t" ]; then
        echo "usage: sh bench/msd_speed.sh BIN_DIR (no $BIN/$t)" >&2
        exit 2
    fi
done
D=${MSD_BENCH_DIR:-/tmp/msd-bench}
mkdir -p "$D" || exit 1
TRAJ=$D/paper-252-4000.gfr
if [ ! -s "$TRAJ" ]; then
    echo "# making $TRAJ (paper scene, 1 s + 20 s every 0.005 s; a few minutes)"
    "$BIN/mksubstrate" --seed 7 -q -o "$D/sub.gfr" &&
        "$BIN/gransim" --substrate "$D/sub.gfr" --transient 1 --time 20 --every 0.005 --seed 7 --quiet \
            -o "$TRAJ.tmp" && mv "$TRAJ.tmp" "$TRAJ" || exit 1
fi

# best NAME CMD...: best of 5 wall seconds, and the CPU seconds of that run
best() {
    local name=$1
    shift
    local b= bc=
    for _ in 1 2 3 4 5; do
        local s e c0 c1
        c0=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
        s=$(date +%s%N)
        "$@" >/dev/null 2>&1
        e=$(date +%s%N)
        c1=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
        local w=$(((e - s) / 1000))
        if [ -z "$b" ] || [ "$w" -lt "$b" ]; then b=$w bc=$((c1 - c0)); fi
    done
    awk -v n="$name" -v w="$b" -v c="$bc" -v hz="$(getconf CLK_TCK)" \
        'BEGIN { printf "%-26s %9.3f s wall %9.2f s cpu\n", n, w / 1e6, c / hz }'
    echo "$b" >"$D/last.us"
    echo "$bc" >"$D/last.cpu"
}

frames=$("$BIN/gframe" info "$TRAJ" | sed -n 's/^frames: \([0-9]*\).*/\1/p')
grains=$("$BIN/gframe" info "$TRAJ" | sed -n 's/^particles: //p')
dt=$(awk -v t="$frames" 'BEGIN { printf "%.17g", 20 / (t - 1) }')
echo "# msd speed: $grains grains x $frames frames ($(basename "$TRAJ"), $(du -h "$TRAJ" | cut -f1))"
echo "# $(uname -sm), $(nproc) cores, $(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# $(date -u +%Y-%m-%dT%H:%MZ)"
best "gframe verify" "$BIN/gframe" verify "$TRAJ"
base=$(cat "$D/last.us") basec=$(cat "$D/last.cpu")
ratio() {
    awk -v a="$(cat "$D/last.us")" -v b="$base" -v c="$(cat "$D/last.cpu")" -v d="$basec" \
        'BEGIN { printf "%-26s %9.2f x decompression (wall), %.2f x (cpu)\n", "", a / b, (d > 0 ? c / d : 0) }'
}
best "msd (fft, half window)" "$BIN/msd" "$TRAJ"; ratio
best "msd (fft, every lag)" "$BIN/msd" --max-lag 1e9 "$TRAJ"; ratio
msd_all=$(cat "$D/last.us")
best "msd --stream" "$BIN/msd" --stream "$TRAJ"; ratio
best "msd --direct" "$BIN/msd" --direct "$TRAJ"; ratio
best "msd --direct, every lag" "$BIN/msd" --direct --max-lag 1e9 "$TRAJ"; ratio
direct_all=$(cat "$D/last.us")

PY=/usr/bin/python3
if ! "$PY" -c 'import numpy' 2>/dev/null; then
    echo "numpy FFT baseline: skipped (apt-get install python3-numpy)"
    exit 0
fi
# the positions as msd sees them: unwrapped x y, frame after frame
[ -s "$D/paper-xy.f64" ] || "$BIN/gframe" dump --fields pos "$TRAJ" |
    awk '!/^#/ { print $3, $4 }' | "$PY" -c 'import sys, numpy as np; np.loadtxt(sys.stdin).tofile(sys.argv[1])' "$D/paper-xy.f64"
"$BIN/msd" --max-lag 1e9 -o "$D/msd-all.txt" "$TRAJ" 2>/dev/null
PYTHONWARNINGS=ignore "$PY" - "$D/paper-xy.f64" "$grains" "$msd_all" "$D/msd-all.txt" <<'PY'
import contextlib, io, sys, time, warnings
import numpy as np
warnings.filterwarnings("ignore")
path, n, ours, table = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]) / 1e6, sys.argv[4]
r = np.fromfile(path).reshape(-1, n, 2)
T = r.shape[0]

def msd_fft(r):
    """Kneller-Calandrini, every lag 1..T-1, grain-averaged: S1 - 2 S2."""
    T = r.shape[0]
    r = r - r.mean(axis=0)  # as msd does: rounding scales with the path, not the box
    m = 1 << (2 * T - 1).bit_length()
    F = np.fft.rfft(r, n=m, axis=0)
    S2 = np.fft.irfft((F * F.conj()).real, n=m, axis=0)[:T].sum(axis=2)
    D = (r * r).sum(axis=2)
    c = np.cumsum(D, axis=0)
    lag = np.arange(T)
    head = c[T - 1 - lag]                       # sum_{k <= T-1-m} D_k
    tail = c[T - 1] - np.vstack([np.zeros((1, D.shape[1])), c[:-1]])[lag]  # sum_{k >= m} D_k
    msd = (head + tail - 2 * S2) / (T - lag)[:, None]
    return msd.mean(axis=1)[1:]

best = None
for _ in range(5):
    t0 = time.perf_counter()
    got = msd_fft(r)
    t = time.perf_counter() - t0
    best = t if best is None or t < best else best
ref = np.loadtxt(table)[:, 1]
k = min(len(ref), len(got))
dev = np.max(np.abs(got[:k] - ref[:k]) / np.maximum(np.abs(ref[:k]), 1e-300))
print("%-26s %9.3f s wall   (msd, every lag, with reading and decompressing the stream: %.2f x this; "
      "largest relative difference of the MSDs %.1e)" % ("numpy FFT MSD, in memory", best, ours / best, dev))
try:
    with contextlib.redirect_stderr(io.StringIO()):
        import tidynamics  # noqa: F401
        import MDAnalysis as mda
        from MDAnalysis.analysis.msd import EinsteinMSD
        from MDAnalysis.coordinates.memory import MemoryReader
except ImportError:
    print("%-26s %9s          (needs tidynamics, not in Debian)" % ("MDAnalysis fft=True", "-"))
else:
    xyz = np.zeros((T, n, 3), dtype=np.float32)
    xyz[:, :, :2] = r
    u = mda.Universe.empty(n, trajectory=True)
    u.load_new(xyz, format=MemoryReader)
    t0 = time.perf_counter()
    EinsteinMSD(u, select="all", msd_type="xy", fft=True).run()
    t = time.perf_counter() - t0
    print("%-26s %9.3f s wall   (msd, every lag, with reading: %.2f x this; positions in memory)" %
          ("MDAnalysis fft=True", t, ours / t))
PY
