"""The Python reader's frames against gframe dump's, bit for bit.

    check_dump.py GFRAME [--fields F] [--from X] [--to Y] [--every K] STREAM...

Runs `gframe dump` with the same options over the same files (one
trajectory) and compares, exactly (dump prints %.17g, which reads back to
the same double):
  - iteration, or window(X, Y, K) when a window is given, with the fields F;
  - stack(field) of each field over the same window;
  - without a window, also len(), times, every frame by index in order,
    in a shuffled order (each decoded from its key frame), by negative
    index and by slice.
"""
import argparse
import random

import granular
from common import fail, gframe_dump, same_frames


def as_dump(frames):
    return [(f.time, {k: f[k] for k in f.fields}) for f in frames]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gframe")
    ap.add_argument("streams", nargs="+")
    ap.add_argument("--fields")
    ap.add_argument("--from", dest="t_from", type=float)
    ap.add_argument("--to", dest="t_to", type=float)
    ap.add_argument("--every", type=int, default=1)
    a = ap.parse_args()
    options = []
    for name, value in (("--fields", a.fields), ("--from", a.t_from), ("--to", a.t_to)):
        if value is not None:
            options += [name, repr(value) if isinstance(value, float) else value]
    if a.every != 1:
        options += ["--every", str(a.every)]
    theirs, status, where = gframe_dump(a.gframe, a.streams, *options)
    if status != 0:
        fail("gframe dump %s exits %d (%r)" % (" ".join(options), status, where))
    what = "gframe dump %s %s" % (" ".join(options), " ".join(a.streams))
    t = granular.open(a.streams, fields=a.fields)
    windowed = a.t_from is not None or a.t_to is not None or a.every != 1
    ours = list(t.window(a.t_from, a.t_to, a.every)) if windowed else list(t)
    same_frames(ours, theirs, what + " (window)" if windowed else what + " (iteration)")
    for field in t.fields:
        if not theirs or field not in theirs[0][1]:
            continue
        times, values = t.stack(field, a.t_from, a.t_to, a.every)
        if list(times) != [ft for ft, _ in theirs] or values.shape != (len(theirs),) + theirs[0][1][field].shape:
            fail("%s: stack(%r): times or shape differ" % (what, field))
        for k, (_, fields) in enumerate(theirs):
            if not (values[k] == fields[field]).all():
                fail("%s: stack(%r): frame %d differs" % (what, field, k))
    checked = "iteration" if not windowed else "window"
    if not windowed:
        with t:
            if len(t) != len(theirs) or list(t.times) != [ft for ft, _ in theirs]:
                fail("%s: len() %d or times differ from dump's %d frames" % (what, len(t), len(theirs)))
            same_frames([t[i] for i in range(len(t))], theirs, what + " (by index, in order)")
            order = list(range(len(t)))
            random.Random(7).shuffle(order)
            for i in order:
                same_frames([t[i]], [theirs[i]], what + " (by index, frame %d out of order)" % i)
            for i in range(1, min(len(t), 5) + 1):
                same_frames([t[-i]], [theirs[-i]], what + " (index -%d)" % i)
            same_frames(t[1:len(t):3], theirs[1::3], what + " (slice 1::3)")
        checked = "iteration, stack, len, times, indices in order, shuffled, negative, a slice"
    print("# %d frames equal to gframe dump's (%s)" % (len(theirs), checked))


if __name__ == "__main__":
    main()
