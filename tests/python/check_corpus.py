"""The fuzzers' corpus, read by both readers: the same verdict on each input.

    check_corpus.py GFRAME DIR...

The inputs of tests/fuzz/corpus-reader are real streams and the mutations
libFuzzer kept because they reach new code in the C reader: headers,
scenes, blocks, indices and end records broken in every way it found.
For each input, read whole and as the window from t = 0.05 s of positions
only (which seeks through the index, or its rebuilt copy), the reader must
agree with gframe dump: the same frames, bit for bit, and either success
for both or a FormatError at the same file, record and byte; never another
exception, and never more than 20 s (an alarm).
"""
import os
import signal
import sys

import granular
from common import fail, gframe_dump, same_frames


class Hang(Exception):
    pass


def on_alarm(_signum, _frame):
    raise Hang()


def read(path, window):
    frames = []
    try:
        t = granular.open(path, fields="pos" if window else None)
        for f in (t.window(t_from=0.05) if window else t):
            frames.append(f)
    except granular.FormatError as e:
        return frames, (e.file, e.record, e.offset)
    return frames, None


def main():
    gframe, dirs = sys.argv[1], sys.argv[2:]
    signal.signal(signal.SIGALRM, on_alarm)
    counts = {"good": 0, "damaged": 0}
    for d in dirs:
        for name in sorted(os.listdir(d)):
            path = os.path.join(d, name)
            for window in (False, True):
                options = ["--from", "0.05", "--fields", "pos"] if window else []
                theirs, status, where = gframe_dump(gframe, [path], *options)
                if status not in (0, 1) or (status == 1) != (where is not None):
                    continue  # not a reader verdict (the stream lacks positions, say)
                signal.alarm(20)
                try:
                    ours, our_where = read(path, window)
                except Hang:
                    fail("%s: the reader takes more than 20 s" % path)
                finally:
                    signal.alarm(0)
                what = "%s%s" % (name, " (window from 0.05, pos)" if window else "")
                if our_where != where:
                    fail("%s: the reader stops at %r, gframe dump at %r" % (what, our_where, where))
                same_frames(ours, theirs, what)
                counts["damaged" if where else "good"] += 1
    print("# %d readings of sound inputs and %d of damaged ones agree with gframe dump"
          % (counts["good"], counts["damaged"]))


if __name__ == "__main__":
    main()
