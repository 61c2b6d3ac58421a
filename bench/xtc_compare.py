#!/usr/bin/env python3
"""xtc_compare.py -- our positions encoding against GROMACS XTC at equal precision.

    xtc_compare.py GFRAME_BIN STREAM [DECIMALS...]

STREAM is a lossless (f64) trajectory.  For each precision 10^-DECIMALS cm, the
positions are written (1) by `gframe cat --fields pos --encoding quant` and (2)
as XTC by MDAnalysis (Debian python3-mdanalysis), with our cm values taken as
XTC's nm and convert_units off, so XTC's "precision" (decimal places) is the
same quantum as ours.  Prints bytes per particle-frame of each whole file and
the largest error each makes, read back.
"""
import os
import subprocess
import sys
import tempfile
import warnings

warnings.filterwarnings("ignore")
import numpy as np  # noqa: E402
import MDAnalysis as mda  # noqa: E402
from MDAnalysis.coordinates.XTC import XTCWriter  # noqa: E402


def dump_positions(gframe, stream):
    out = subprocess.run([gframe, "dump", "--fields", "pos", stream], check=True,
                         capture_output=True, text=True).stdout
    rows = np.loadtxt([l for l in out.splitlines() if not l.startswith("#")])
    times = np.unique(rows[:, 0])
    n = int(rows[:, 1].max()) + 1
    return times, rows[:, 2:5].reshape(len(times), n, 3)


def main():
    gframe, stream = sys.argv[1], sys.argv[2]
    decimals = [int(d) for d in sys.argv[3:]] or [5, 6, 7]
    times, pos = dump_positions(gframe, stream)
    nf, n = pos.shape[0], pos.shape[1]
    L = 16.0  # box for the XTC header only; positions stay unwrapped
    print(f"positions of {n} grains x {nf} frames; |x| up to {np.abs(pos).max():.1f} cm")
    print(f"{'quantum (cm)':>12} {'gframe B/pf':>12} {'XTC B/pf':>10} {'gframe/XTC':>10} "
          f"{'gframe max err':>15} {'XTC max err':>12}")
    with tempfile.TemporaryDirectory() as tmp:
        for d in decimals:
            q = 10.0 ** -d
            ours = os.path.join(tmp, "p.gfr")
            subprocess.run([gframe, "cat", "--fields", "pos", "--encoding", "quant",
                            "--quantum-pos", repr(q), "-o", ours, stream], check=True)
            _, back = dump_positions(gframe, ours)
            err_ours = np.abs(back - pos).max()
            xtc = os.path.join(tmp, "p.xtc")
            u = mda.Universe.empty(n, trajectory=True)
            if np.abs(pos).max() * 10.0 ** d >= 2 ** 31 - 1:
                ob = os.path.getsize(ours) / (nf * n)
                print(f"{q:12.0e} {ob:12.3f} {'-':>10} {'-':>10} {err_ours:15.2e} {'-':>12}"
                      "  (XTC's int32 coordinates overflow)")
                continue
            try:
                with XTCWriter(xtc, n, convert_units=False, precision=d) as w:
                    for k in range(nf):
                        u.atoms.positions = pos[k].astype(np.float32)
                        u.trajectory.ts.time = times[k]
                        u.dimensions = [L, L, L, 90, 90, 90]
                        w.write(u.atoms)
                r = mda.coordinates.XTC.XTCReader(xtc, convert_units=False)
                err_xtc = max(np.abs(ts.positions.astype(np.float64) - pos[i]).max()
                              for i, ts in enumerate(r))
                xb = os.path.getsize(xtc) / (nf * n)
            except Exception as e:  # XTC's int32 coordinates overflow at high precision
                print(f"  XTC at {d} decimals failed: {e}")
                xb, err_xtc = float("nan"), float("nan")
            ob = os.path.getsize(ours) / (nf * n)
            print(f"{q:12.0e} {ob:12.3f} {xb:10.3f} {ob / xb:10.2f} {err_ours:15.2e} {err_xtc:12.2e}")
    print("note: XTC stores float32 coordinates, so its error cannot go below float32 rounding "
          "(6e-8 relative) whatever its precision")


if __name__ == "__main__":
    main()
