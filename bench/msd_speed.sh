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
#   MDAnalysis             EinsteinMSD(msd_type='xy'), fft=False (fft=True needs
#                          tidynamics, not in Debian; used when importable), on
#                          the same trajectory as XYZ from gframe xyz --unwrapped:
#                          once reading the XYZ, once on the trajectory already
#                          in memory (the MSD alone).  One run each (slow).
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

PY=
for p in /usr/bin/python3 python3; do
    if "$p" -c 'import MDAnalysis.analysis.msd' 2>/dev/null; then PY=$p; break; fi
done
if [ -z "$PY" ]; then
    echo "MDAnalysis: skipped (apt-get install python3-mdanalysis)"
    exit 0
fi
[ -s "$D/paper.xyz" ] || "$BIN/gframe" xyz --unwrapped -o "$D/paper.xyz" "$TRAJ"
fft=False
"$PY" -c 'import tidynamics' 2>/dev/null && fft=True
PYTHONWARNINGS=ignore "$PY" - "$D/paper.xyz" "$fft" "$msd_all" "$direct_all" <<'PY'
import contextlib, io, sys, time, warnings
warnings.filterwarnings("ignore")
with contextlib.redirect_stderr(io.StringIO()):  # its deprecation noise
    import MDAnalysis as mda
    from MDAnalysis.analysis.msd import EinsteinMSD
path, fft = sys.argv[1], sys.argv[2] == "True"
ours, direct = int(sys.argv[3]) / 1e6, int(sys.argv[4]) / 1e6
t0 = time.time()
u = mda.Universe(path, format="XYZ")
EinsteinMSD(u, select="all", msd_type="xy", fft=fft).run()
t1 = time.time()
u = mda.Universe(path, format="XYZ", in_memory=True)
t2 = time.time()
EinsteinMSD(u, select="all", msd_type="xy", fft=fft).run()
t3 = time.time()
print("%-26s %9.3f s wall   (%.0f x msd, every lag)" % ("MDAnalysis fft=%s, XYZ" % fft, t1 - t0, (t1 - t0) / ours))
print("%-26s %9.3f s wall   (%.0f x msd, every lag; reading not counted)" % ("MDAnalysis, in memory", t3 - t2, (t3 - t2) / ours))
if not fft:
    print("%-26s %9s          (%.0f x msd --direct, every lag: the same algorithm)" % ("", "", (t1 - t0) / direct))
PY
