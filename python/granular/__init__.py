"""granular -- read granular frame streams (gframe(5)) into numpy.

A second, independent implementation of the frame-stream format of the
granular suite, in Python with numpy: every record type, every encoding
(f64, f32, quant with delta coding and key frames), the index, and the
same checks and error reports as the C reader, libgframe.  Values come out
as the C reader gives them, bit for bit.

    import granular
    run = granular.open("run.gfr")              # or open(["part1.gfr", "part2.gfr"])
    run.scene.float("L"), run.history, run.substrate.shape
    for frame in run.window(t_from=10, t_to=20):
        frame.time, frame.pos                    # float, (N, 3) float64 array
    times, pos = run.stack("pos")                # (T,), (T, N, 3): positions of every frame

Opening
    open(paths, fields=None) -> Trajectory
        paths: one file name, or a list of files read in order as one
        trajectory.  They must belong together as for the C tools
        (gframe(1), Inputs): the same scene parameters (history lines are
        not compared), the same substrate, the same number of grains, and
        each file's first frame later than the previous file's last (a run
        resumed into a second file, or pieces cut with gframe cat).
        fields: the fields to decode, 'pos', 'vel', 'omega' (a list or a
        comma-separated string; default all); the others are never
        inflated.  The header, scene and substrate are read and checked at
        once.

Trajectory
    scene       Scene, a dict of str -> str in the stream's order; keys in
                either spelling ('key_interval' finds 'key-interval');
                scene.float(key[, default]) reads a number.
    history     the history lines, oldest first (list of str).
    substrate   scatterer centres, an (nsub, 2) float64 array (cm).
    version     (major, minor) of the first file's format.
    fields      names of the fields decoded.

    for frame in trajectory      every frame, every record checked up to
                                 the last end record.
    window(t_from=None, t_to=None, every=1, fields=None)
                                 the frames with t_from <= time <= t_to (s),
                                 every every-th, as gframe dump --from --to
                                 --every: a bound takes a frame whose named
                                 time (a gransim run's transient + k every)
                                 is within half a time step of it, or whose
                                 stored time is the bound as printed (1e-9
                                 relative); t_from is found through the index
                                 on regular files;
                                 the input after the window is still read
                                 (not decoded), so damage there is reported.
    stack(field='pos', t_from=None, t_to=None, every=1, check=True)
                                 (times, values): (T,) and (T, N, 3) arrays
                                 of one field over a window.  Every frame
                                 must hold the field, and with check, as
                                 for the C analysis tools, finite values
                                 and positions within +-1e7 cm: ValueError
                                 naming the frame and grain otherwise.
    len(trajectory), trajectory[i], trajectory[-1], trajectory[a:b]
                                 by the frame index of each file (read from
                                 the file when it is what it claims, and
                                 checked against the records where used;
                                 else rebuilt by walking record headers);
                                 a frame is decoded from the key frame at
                                 or before it.
    times                        every frame's time, from the index.
    close(), with ... as t:      the file indexed reading keeps open.

Frame
    time (s), step, n (grains), and pos (cm, unwrapped), vel (cm/s), omega
    (rad/s): (N, 3) float64 arrays, or None for a field not decoded or not
    in this frame (gframe(5) lets a frame lack a field the ones before it
    have); frame['vel'] is frame.vel; fields names those present; where is
    (file, record, byte offset) of the frame's record.  Values are as
    stored (a NaN too, which gframe(5) forbids and gframe verify reports);
    frame.check('pos', ...) applies the analysis tools' rule (present,
    finite, positions within +-1e7 cm), ValueError naming the grain.

    f64 values are the stored doubles; f32 values the stored floats, as
    float64; quant values Q q, the same doubles as the C reader's, within
    q/2 of the values written (q is in the block and, for gransim, in the
    scene keys quantum-pos, quantum-vel, quantum-omega).

Damage
    FormatError (a ValueError) for damaged, truncated or foreign input,
    with a message as the C tools print it,
        FILE: record R at byte B: what went wrong (detail)
    and attributes file, record, offset, kind and detail.  Everything
    before the damage stays readable: iteration yields the good frames,
    then raises.  len() and negative indices raise when a file's records
    end in damage (its length is not known); frames before it can still be
    indexed.  Files that cannot be opened raise OSError.

Memory
    Decoding a field of N grains takes about 24 N bytes for the values and
    as much again for a quant field's integers (gframe(5), MEMORY); a
    stream that needs more than can be had raises MemoryError saying so
    in the same form, 'FILE: record R at byte B: out of memory (decoding
    67108864 grains' positions needs about 3.0 GiB)'.  The scene text is
    at most 2^24 bytes, and parsed in time linear in its keys.

MDAnalysis
    to_mdanalysis(trajectory, wrap=False, t_from=None, t_to=None, every=1,
                  velocities=True)
        an MDAnalysis Universe of the window, in memory: positions
        unwrapped or wrapped into the box, box (L, L, gap) from the scene,
        velocities, cm read as Angstrom and s as ps.  ImportError without
        MDAnalysis (Debian package python3-mdanalysis).

Needs numpy (tested with Python 3.11 and numpy 1.24, Debian 12).  The format is specified in gframe(5);
the C library and tools are described in gframe(3) and gframe(1).
"""
from .errors import FormatError
from .frames import Frame
from .mdanalysis import to_mdanalysis
from .scene import Scene
from .trajectory import Trajectory

__all__ = ["open", "Trajectory", "Frame", "Scene", "FormatError", "to_mdanalysis"]
__version__ = "0.1.0"


def open(paths, fields=None):  # noqa: A001 (granular.open, as gzip.open)
    """A Trajectory of one stream file or of several read in order as one;
    fields: those to decode (default all).  FormatError when the header,
    scene or substrate is damaged or the files do not belong together."""
    return Trajectory(paths, fields)
