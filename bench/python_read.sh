#!/bin/sh
# python_read.sh -- reading a trajectory into numpy: the Python reader
# (python/granular) against gframe dump | numpy.loadtxt and against the C
# reader.  Numbers, not assertions.
#
#   sh bench/python_read.sh BIN_DIR BENCH_BUILD_DIR
#
# The trajectory: 105 grains in an 8 cm box over a flat floor, 40 s from
# t = 0 recorded every 0.01 s (4001 frames), default quant encoding; made
# once (a few seconds of simulation) into BENCH_BUILD_DIR/data and reused.
# Timings are in bench/python_read.py, best of 5 (3 for the text route),
# pinned to one core when run.sh found one ($PIN).
set -u
BIN=$1
BB=$2
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/../mk/numpy-python.sh"
if [ -z "$PY" ]; then
    echo "skipped: no python3 with numpy (apt-get install python3-numpy)"
    exit 0
fi
mkdir -p "$BB/data"
TRAJ=$BB/data/py-105-4000.gfr
if [ ! -s "$TRAJ" ]; then
    "$BIN/gransim" --L 8 --n 105 --transient 0 --time 40 --every 0.01 --seed 5 --quiet -o "$TRAJ.tmp" &&
        mv "$TRAJ.tmp" "$TRAJ" || exit 1
fi
# shellcheck disable=SC2086
PYTHONPATH=$HERE/../python ${PIN:-} "$PY" "$HERE/python_read.py" "$BIN/gframe" "$BB/readspeed" "$TRAJ" 5
