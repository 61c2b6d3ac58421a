"""granular.to_mdanalysis: the Universe holds the reader's frames.

    check_mdanalysis.py STREAM

First, with the import of MDAnalysis made to fail (None in sys.modules),
to_mdanalysis must raise an ImportError that names the package to install.
Then, when MDAnalysis is not installed, exit status 77 tells the shell test
to skip the rest; with it, against the reader's own frames: the number of frames and atoms; positions and velocities equal to
the reader's rounded to float32 (MDAnalysis keeps float32); the box
(L, L, gap, 90, 90, 90) from the scene; frame times within one integration
step (the scene's dt) of the stream's, since MDAnalysis keeps one interval;
with wrap=True, x and y in [0, L), z untouched, and each wrapped position
a whole number of boxes from the unwrapped one (to the float32 rounding of
the largest coordinate); and MDAnalysis's own EinsteinMSD(msd_type='xy',
fft=False) on the unwrapped Universe equal to the MSD of the same float32
positions summed here, to 1e-6 relative (float32 inputs, float64 sums).
"""
import contextlib
import io
import sys

import numpy as np

import granular
from common import fail


def main():
    t = granular.open(sys.argv[1])
    saved = sys.modules.get("MDAnalysis")
    sys.modules["MDAnalysis"] = None  # what a missing package looks like to import
    try:
        granular.to_mdanalysis(t)
        fail("to_mdanalysis works without MDAnalysis?")
    except ImportError as e:
        if "python3-mdanalysis" not in str(e):
            fail("the ImportError does not say what to install: %s" % e)
    del sys.modules["MDAnalysis"]
    if saved is not None:
        sys.modules["MDAnalysis"] = saved
    try:
        with contextlib.redirect_stderr(io.StringIO()):  # its deprecation noise at import
            import MDAnalysis
            from MDAnalysis.analysis.msd import EinsteinMSD
    except ImportError:
        print("# MDAnalysis is not installed; to_mdanalysis raises a clear ImportError")
        sys.exit(77)
    frames = list(t)
    L, gap, step = t.scene.float("L"), t.scene.float("gap"), t.scene.float("dt")
    u = granular.to_mdanalysis(t)
    w = granular.to_mdanalysis(t, wrap=True)
    if u.trajectory.n_frames != len(frames) or u.atoms.n_atoms != frames[0].n:
        fail("%d frames of %d atoms, the reader has %d of %d" % (u.trajectory.n_frames, u.atoms.n_atoms,
                                                                len(frames), frames[0].n))
    box = np.array([L, L, gap, 90, 90, 90], np.float32)
    slack = 2 * np.finfo(np.float32).eps * np.abs(np.stack([f.pos for f in frames])).max()
    for k, (ts, f) in enumerate(zip(u.trajectory, frames)):
        if not np.array_equal(ts.positions, f.pos.astype(np.float32)):
            fail("frame %d: positions differ from the reader's in float32" % k)
        if not np.array_equal(ts.velocities, f.vel.astype(np.float32)):
            fail("frame %d: velocities differ from the reader's in float32" % k)
        if not np.array_equal(ts.dimensions, box):
            fail("frame %d: box %s, the scene says %s" % (k, ts.dimensions, box))
        if abs(ts.time - f.time) > step:
            fail("frame %d: time %r, the stream says %r" % (k, ts.time, f.time))
        p = w.trajectory[k].positions.astype(np.float64)
        xy = p[:, :2]
        if (xy < 0).any() or (xy >= L).any() or not np.array_equal(p[:, 2], ts.positions[:, 2]):
            fail("frame %d: wrapped x, y outside [0, L) or z changed" % k)
        boxes = (ts.positions[:, :2].astype(np.float64) - xy) / L
        if (np.abs(boxes - np.round(boxes)) * L > slack).any():
            fail("frame %d: a wrapped position is not a whole number of boxes from the unwrapped one" % k)
    m = EinsteinMSD(u, select="all", msd_type="xy", fft=False)
    m.run()
    r = np.stack([f.pos.astype(np.float32).astype(np.float64)[:, :2] for f in frames])
    for lag in range(1, len(frames)):
        ours = ((r[lag:] - r[:-lag]) ** 2).sum(axis=2).mean()
        if abs(m.results.timeseries[lag] - ours) > 1e-6 * ours:
            fail("lag %d: EinsteinMSD %r, the reader's float32 positions give %r" % (lag, m.results.timeseries[lag], ours))
    print("# %d frames of %d grains in MDAnalysis %s: positions, velocities, box, times, wrapping, EinsteinMSD"
          % (len(frames), frames[0].n, MDAnalysis.__version__))


if __name__ == "__main__":
    main()
