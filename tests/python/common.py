"""What the checks of tests/python_reader.sh share: the C tools' output
read back exactly, and the comparison of frames.

gframe dump prints every number with %.17g, which reads back to the very
double printed (float() rounds correctly), so frames from dump and from
the Python reader can be compared with ==, not with a tolerance.
"""
import re
import subprocess
import sys

import numpy as np

from granular.errors import KINDS

FIELDS = ("pos", "vel", "omega")
COLUMNS = {"x": "pos", "vx": "vel", "wx": "omega"}  # the first column of each field's triple


def fail(message):
    """End the check with a message for the TAP diagnostics."""
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def parse_dump(text):
    """Frames of `gframe dump` text: a list of (time, {field: (N, 3) array}),
    the fields in the order of the '# columns:' line."""
    fields, frames, rows, time = [], [], [], None

    def close():
        if rows:
            a = np.array(rows, dtype=np.float64)
            frames.append((time, {f: a[:, 3 * k:3 * k + 3] for k, f in enumerate(fields)}))

    for line in text.splitlines():
        if line.startswith("# columns:"):
            names = line.split()[2:]
            fields = [COLUMNS[c] for c in names[2:] if c in COLUMNS]
            continue
        if line.startswith("#") or not line.strip():
            continue
        words = line.split()
        t = float(words[0])
        if rows and t != time:
            close()
            rows = []
        time = t
        if int(words[1]) != len(rows):
            fail("dump: grain ids out of order at t = %r" % t)
        rows.append([float(w) for w in words[2:]])
    close()
    return frames


def gframe_dump(gframe, paths, *options):
    """(frames, status, error location) of `gframe dump OPTIONS PATHS`: the
    frames printed (all of them, or those before the damage), the exit
    status, and (file, record, offset) parsed from its message, or None."""
    p = subprocess.run([gframe, "dump", *options, *paths], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=60)
    return parse_dump(p.stdout.decode()), p.returncode, error_location(p.stderr.decode())


def error_location(message):
    """(file, record, offset) from a reader's message 'PROG CMD: FILE: record R
    at byte B: KIND ...', KIND one of the damage the readers report
    (granular.errors.KINDS); None for any other message (a tool's own
    verdict on a frame, 'record R at byte B: frame at t = ...', is not one
    the Python reader gives)."""
    kinds = "|".join(re.escape(k) for k in KINDS.values())
    m = re.search(r"^gframe \w+: (.*): record (\d+) at byte (\d+): (?:%s)" % kinds, message, re.M)
    return (m.group(1), int(m.group(2)), int(m.group(3))) if m else None


def same_frames(ours, theirs, what):
    """Frames from the reader (Frame objects) equal those parsed from dump,
    bit for bit: times, grain counts and every field dump printed."""
    if len(ours) != len(theirs):
        fail("%s: %d frames, gframe dump gives %d" % (what, len(ours), len(theirs)))
    for k, (f, (t, fields)) in enumerate(zip(ours, theirs)):
        if f.time != t:
            fail("%s: frame %d at t = %r, gframe dump says %r" % (what, k, f.time, t))
        for name, want in fields.items():
            got = f[name]
            if got is None or got.shape != want.shape or got.dtype != np.float64:
                fail("%s: frame %d: %s is %r, gframe dump has shape %s" % (what, k, name, None if got is None else got.shape, want.shape))
            if not np.array_equal(got, want):
                i = np.argwhere(got != want)[0]
                fail("%s: frame %d (t = %r): %s[%d, %d] = %r, gframe dump says %r"
                     % (what, k, t, name, i[0], i[1], got[tuple(i)], want[tuple(i)]))
        for name in FIELDS:
            if name not in fields and f[name] is not None:
                fail("%s: frame %d holds %s, which was not asked for" % (what, k, name))
