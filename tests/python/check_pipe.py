"""A stream read from a pipe: windows by reading on, no indexing.

    check_pipe.py GFRAME STREAM T_FROM T_TO

STREAM is written into a named pipe by a thread while the reader takes the
window [T_FROM, T_TO] from the pipe, which cannot seek: the frames must be
gframe dump --from --to's on the regular file, bit for bit.  len() of a
trajectory on a pipe must refuse (TypeError: it needs the index), rather
than guess.
"""
import os
import shutil
import sys
import tempfile
import threading

import granular
from common import fail, gframe_dump, same_frames


def feed(src, fifo):
    with open(src, "rb") as a, open(fifo, "wb") as b:
        shutil.copyfileobj(a, b)


def through_pipe(stream, tmp, read):
    fifo = os.path.join(tmp, "pipe.gfr")
    if os.path.exists(fifo):
        os.unlink(fifo)
    os.mkfifo(fifo)
    writer = threading.Thread(target=feed, args=(stream, fifo), daemon=True)
    writer.start()
    try:
        return read(fifo)
    finally:
        writer.join(timeout=30)


def main():
    gframe, stream, t_from, t_to = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    theirs, status, where = gframe_dump(gframe, [stream], "--from", repr(t_from), "--to", repr(t_to))
    if status != 0:
        fail("gframe dump exits %d (%r)" % (status, where))
    with tempfile.TemporaryDirectory() as tmp:
        ours = through_pipe(stream, tmp, lambda p: list(granular.open(p).window(t_from, t_to)))
        same_frames(ours, theirs, "window [%r, %r] from a pipe" % (t_from, t_to))

        def length(p):
            t = granular.open(p)
            try:
                len(t)
            except TypeError:
                list(t)  # let the writer finish
                return None
            return "len() of a pipe did not refuse"
        problem = through_pipe(stream, tmp, length)
        if problem:
            fail(problem)
    print("# window [%r, %r] read from a pipe: %d frames equal to gframe dump's; len() refused"
          % (t_from, t_to, len(ours)))


if __name__ == "__main__":
    main()
