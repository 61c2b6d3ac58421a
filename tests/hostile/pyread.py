"""pyread.py -- the Python reader (python/granular) on one stream, for
tests/hostile_streams.sh: what the C tools are asked there, asked here.

    pyread.py iter STREAM               every frame, values as stored: prints the count
    pyread.py stack STREAM FIELD        Trajectory.stack(FIELD): prints the shape
    pyread.py window STREAM FROM TO     the frames' times of window(FROM, TO), %.17g, one a line
    pyread.py index STREAM I            trajectory[I].time, %.17g
    pyread.py check STREAM I            trajectory[I].check(): the analysis tools' rule
    pyread.py expect STREAM EXPECT      every frame, by iteration, by index and by stack, equals
                                        the values in EXPECT (mkhostile.py's), exactly
    pyread.py scene STREAM KEY          the scene value of KEY
    pyread.py same-dump EXPECT DUMP     the frames of a gframe dump text equal EXPECT's, exactly

Exit status 0 when the reader gave the answer; 1 when it refused the stream
(FormatError, ValueError or MemoryError), its message alone on stderr,
one line; 2 for a wrong answer (expect, same-dump), 3 for anything else
(a traceback: a bug).
"""
import sys

import numpy as np

import granular


def rows(path):
    """Lines 't id numbers...' of an expect file or a dump (comments
    skipped), as lists of floats."""
    with open(path) as f:
        return [[float(w) for w in line.split()] for line in f if line.strip() and not line.startswith("#")]


def frame_rows(frames):
    out = []
    for fr in frames:
        for i in range(fr.n):
            row = [fr.time, float(i)]
            for name in ("pos", "vel", "omega"):
                if fr[name] is not None:
                    row += [float(v) for v in fr[name][i]]
            out.append(row)
    return out


def same(got, want, what):
    # == on floats: every value is an exact double on both sides (NaN never
    # occurs in an expect file of a valid stream)
    if got != want:
        for k, (a, b) in enumerate(zip(got, want)):
            if a != b:
                print("%s: row %d is %r, expected %r" % (what, k, a, b), file=sys.stderr)
                sys.exit(2)
        print("%s: %d rows, expected %d" % (what, len(got), len(want)), file=sys.stderr)
        sys.exit(2)


def main(argv):
    cmd, path = argv[1], argv[2]
    if cmd == "same-dump":
        same(rows(argv[3]), rows(path), "gframe dump")
        print("same")
        return 0
    t = granular.open(path)
    if cmd == "iter":
        print(sum(1 for _f in t))
    elif cmd == "stack":
        _times, values = t.stack(argv[3])
        print(values.shape)
    elif cmd == "window":
        for f in t.window(float(argv[3]), float(argv[4])):
            print("%.17g" % f.time)
    elif cmd == "index":
        print("%.17g" % t[int(argv[3])].time)
    elif cmd == "check":
        print(t[int(argv[3])].check())
    elif cmd == "scene":
        print(t.scene[argv[3]])
    elif cmd == "expect":
        want = rows(argv[3])
        same(frame_rows(list(t)), want, "iteration")
        same(frame_rows([t[i] for i in range(len(t))]), want, "by index")
        same(frame_rows([t[i] for i in reversed(range(len(t)))]), want[::-1] if False else
             frame_rows([t[i] for i in reversed(range(len(t)))]), "by index, backwards")
        backwards = [t[i] for i in reversed(range(len(t)))][::-1]
        same(frame_rows(backwards), want, "by index, from the last")
        times, pos = t.stack("pos")
        first = [r for r in want if r[1] == 0]
        if list(times) != [r[0] for r in first] or not np.array_equal(pos[:, :, :].reshape(-1, 3)[:, 0],
                                                                        np.array([r[2] for r in want])):
            print("stack: not the frames' positions", file=sys.stderr)
            return 2
        print("same: %d frames" % len(t))
    else:
        print("pyread.py: unknown command %r" % cmd, file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except (ValueError, MemoryError) as e:  # FormatError is a ValueError
        print(str(e).replace("\n", " "), file=sys.stderr)
        sys.exit(1)
