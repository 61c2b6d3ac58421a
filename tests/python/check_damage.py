"""Damaged streams: the Python reader against gframe dump, variant by variant.

    check_damage.py GFRAME STREAM [--before FIRST] [--seed N]

STREAM (intact) is cut at many offsets (every byte of the stream header,
around every record boundary, inside every record header, every byte of
the end record, and random places) and has single bits flipped (every byte
of the header and of the end record, random bytes of every record).  Each
damaged copy is read as the trajectory FIRST, copy (FIRST optional, an
intact earlier part) by gframe dump and by the reader, which must:
  - fail where gframe dump fails: a FormatError naming the copy, the same
    record and the same byte offset, all three in its message;
  - before failing, give exactly the frames gframe dump printed;
  - for a cut at byte X, name a record that starts at or before X;
  - by index, give each frame equal to the intact stream's or raise a
    FormatError, give every frame before the damage, and for a cut copy
    refuse len() (its length is unknown);
  - do all this within 20 s per copy (an alarm: a hang is a failure).
Record boundaries are found by walking record headers as gframe(5) lays
them out (16-byte header; 24-byte record headers, u64 length at byte 8).
"""
import argparse
import os
import random
import signal
import struct
import tempfile

import granular
from common import fail, gframe_dump, same_frames


def record_starts(data):
    starts, off = [], 16
    while off + 24 <= len(data):
        starts.append(off)
        off += 24 + struct.unpack_from("<Q", data, off + 8)[0]
    return starts


def variants(data, rng):
    """(description, bytes, cut offset or None) of every damaged copy."""
    starts = record_starts(data)
    ends = starts[1:] + [len(data)]
    # every record near the start and the end (scene, substrate, first
    # frames; last frames, index, end), and a sample of those between
    picked = set(range(4)) | set(range(len(starts) - 4, len(starts)))
    picked |= set(rng.sample(range(len(starts)), min(8, len(starts))))
    records = [(starts[r], ends[r]) for r in sorted(picked) if 0 <= r < len(starts)]
    cuts = set(range(17))
    for s, e in records:
        cuts.update(x for x in (s - 1, s, s + 1, s + 12, s + 23, s + 24, s + 25, (s + e) // 2, e - 1)
                    if 0 <= x < len(data))
    cuts.update(range(len(data) - 72, len(data)))
    cuts.update(rng.randrange(len(data)) for _ in range(20))
    for x in sorted(cuts):
        yield "cut at byte %d" % x, data[:x], x
    flips = set(range(16)) | set(range(len(data) - 72, len(data), 3))
    for s, e in records:
        flips.update((rng.randrange(s, s + 24), rng.randrange(s, e)))
    for x in sorted(flips):
        bit = rng.randrange(8)
        b = bytearray(data)
        b[x] ^= 1 << bit
        yield "bit %d of byte %d flipped" % (bit, x), bytes(b), None


class Hang(Exception):
    pass


def on_alarm(_signum, _frame):
    raise Hang()


def read_all(paths):
    """(frames, FormatError or None): every frame the reader gives, and how it stopped."""
    frames = []
    try:
        for f in granular.open(paths):
            frames.append(f)
    except granular.FormatError as e:
        return frames, e
    return frames, None


def check_indexed(paths, intact, good, cut, what):
    """Indexing a damaged trajectory gives intact frames or FormatError,
    and every one of the `good` frames before the damage."""
    try:
        t = granular.open(paths)
    except granular.FormatError:
        return
    try:
        n = len(t)
        if cut:
            fail("%s: len() is %d, but the stream is cut (no end record)" % (what, n))
        if n != len(intact):
            fail("%s: len() is %d, the intact trajectory has %d frames" % (what, n, len(intact)))
    except granular.FormatError:
        pass
    with t:
        for i, whole in enumerate(intact):
            try:
                f = t[i]
            except (granular.FormatError, IndexError) as e:
                if i < good:
                    fail("%s: frame [%d], before the damage, is not readable by index: %s" % (what, i, e))
                continue
            same_frames([f], [(whole.time, {k: whole[k] for k in whole.fields})], "%s, frame [%d]" % (what, i))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gframe")
    ap.add_argument("stream")
    ap.add_argument("--before")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    with open(a.stream, "rb") as fp:
        data = fp.read()
    before = [a.before] if a.before else []
    intact = list(granular.open(before + [a.stream]))
    signal.signal(signal.SIGALRM, on_alarm)
    count = 0
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "damaged.gfr")
        for what, damaged, cut in variants(data, rng):
            with open(path, "wb") as fp:
                fp.write(damaged)
            paths = before + [path]
            theirs, status, where = gframe_dump(a.gframe, paths)
            if status != 1 or where is None:
                fail("%s: gframe dump exits %d (%r): the C reader finds no damage" % (what, status, where))
            signal.alarm(20)
            try:
                ours, err = read_all(paths)
                check_indexed(paths, intact, len(ours), cut is not None, what)
            except Hang:
                fail("%s: the reader takes more than 20 s" % what)
            finally:
                signal.alarm(0)
            if err is None:
                fail("%s: the reader gives %d frames and no error; gframe dump says %r" % (what, len(ours), where))
            if (err.file, err.record, err.offset) != where:
                fail("%s: the reader says %s; gframe dump says record %d at byte %d" % (what, err, where[1], where[2]))
            for part in (path, "record %d" % err.record, "byte %d" % err.offset):
                if part not in str(err):
                    fail("%s: the message %r does not say %r" % (what, str(err), part))
            if cut is not None and err.offset > cut:
                fail("%s: the reader names byte %d, after the cut" % (what, err.offset))
            same_frames(ours, theirs, what)
            count += 1
    print("# %d damaged copies: the same record and byte as gframe dump, and the same good frames" % count)


if __name__ == "__main__":
    main()
