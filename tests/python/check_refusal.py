"""Files that do not form one trajectory are refused, as the C tools refuse them.

    check_refusal.py GFRAME KIND DETAIL PATH...

gframe dump PATH... must fail (status 1) at some file, record and byte;
the reader must give the frames dump printed before it, then raise a
FormatError of that KIND (e.g. 'sequence') at the same place whose detail
contains DETAIL; and by index, len() must raise the same error, found
before any frame of the offending file is given.
"""
import sys

import granular
from common import fail, gframe_dump, same_frames


def main():
    gframe, kind, detail, paths = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    theirs, status, where = gframe_dump(gframe, paths)
    if status != 1 or where is None:
        fail("gframe dump %s exits %d (%r): not refused" % (" ".join(paths), status, where))
    ours = []
    try:
        for f in granular.open(paths):
            ours.append(f)
        fail("the reader reads %s without an error" % " ".join(paths))
    except granular.FormatError as e:
        if (e.file, e.record, e.offset) != where or e.kind != kind or detail not in e.detail:
            fail("the reader says %s; gframe dump says %r, expected kind %s (%s)" % (e, where, kind, detail))
        message = str(e)
    same_frames(ours, theirs, "frames before the refusal")
    try:
        n = len(granular.open(paths))
        fail("len() is %d" % n)
    except granular.FormatError as e:
        if (e.file, e.record, e.offset, e.kind) != where + (kind,):
            fail("len() raises %s; gframe dump says %r" % (e, where))
    print("# refused after %d frames, as gframe dump: %s" % (len(ours), message))


if __name__ == "__main__":
    main()
