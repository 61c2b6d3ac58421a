"""The MSD of the reader's positions, in numpy, against the msd program.

    check_msd.py MSD_OUTPUT [--from X] [--to Y] STREAM...

MSD_OUTPUT is what `msd [--from X --to Y] [--max-lag L] STREAM...` printed.
By msd(1): MSD(m) = < |r_i(k + m) - r_i(k)|^2 >, r = (x, y) unwrapped, over
every grain i and origin k of the window, at lags m dt, m = 1 .. M, dt the
mean frame interval (t_last - t_first) / (T - 1); the standard error is the
sample standard deviation over grains of each grain's origin-averaged MSD
over sqrt(N); samples N (T - m).  Here the definition is summed directly
(msd uses FFTs), from granular's stack('pos') over the same window, and
every lag msd printed must agree: lag to 1e-12 relative (one division),
MSD and its error to 1e-9 relative (msd(1) bounds the FFT's rounding by
4e-12 at the first lag of a 4000-frame run, less for shorter ones).
"""
import argparse

import numpy as np

import granular
from common import fail


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("msd_output")
    ap.add_argument("streams", nargs="+")
    ap.add_argument("--from", dest="t_from", type=float)
    ap.add_argument("--to", dest="t_to", type=float)
    a = ap.parse_args()
    rows = np.loadtxt(a.msd_output, comments="#", ndmin=2)
    times, pos = granular.open(a.streams).stack("pos", a.t_from, a.t_to)
    T, N = pos.shape[0], pos.shape[1]
    r = pos[:, :, :2]
    dt = (times[-1] - times[0]) / (T - 1)
    if len(rows) < 2:
        fail("msd printed %d lags" % len(rows))
    worst = 0.0
    for m, (lag, msd, err, samples) in enumerate(rows, start=1):
        d2 = ((r[m:] - r[:-m]) ** 2).sum(axis=2)   # (T - m, N)
        per_grain = d2.mean(axis=0)
        ours = per_grain.mean()
        our_err = per_grain.std(ddof=1) / np.sqrt(N)
        if abs(lag - m * dt) > 1e-12 * lag:
            fail("lag %d: msd says %r s, m dt = %r" % (m, lag, m * dt))
        if samples != N * (T - m):
            fail("lag %d: msd counts %r samples, N (T - m) = %d" % (m, samples, N * (T - m)))
        rel = abs(ours - msd) / msd
        worst = max(worst, rel)
        if rel > 1e-9:
            fail("lag %d: MSD %r from the reader's positions, msd says %r (relative %.3g)" % (m, ours, msd, rel))
        if abs(our_err - err) > 1e-9 * err:
            fail("lag %d: standard error %r, msd says %r" % (m, our_err, err))
    print("# %d lags of %d frames x %d grains agree with msd (largest relative difference %.2g)"
          % (len(rows), T, N, worst))


if __name__ == "__main__":
    main()
