"""Fields not asked for are never inflated.

    check_unasked.py GFRAME STREAM FRAME

Makes a copy of STREAM in which the velocity block of frame number FRAME
holds bytes that cannot inflate (0xff: a deflate block of the reserved
type), with every CRC made right again (the frame record's payload and
header CRCs, the end record's CRC of every byte before it, and its own), so
that only inflating that block can find the fault.  Then:
  - gframe dump --fields pos,omega succeeds, and the reader opened with
    fields='pos,omega' gives the same frames (iteration, stack, indexing);
  - gframe dump of every field fails at that frame's record, and so does
    the reader, with the same record, byte offset and detail.
Record layout from gframe(5): 16-byte header; records of a 24-byte header
(type, flags, u64 length, payload CRC, CRC of header bytes 0..19) and the
payload; a frame's 24-byte prefix, then blocks of a 24-byte header (field
at 0, compressed length u32 at 8) and their data; the end record last, its
CRC of all bytes before it at payload byte 40.
"""
import os
import struct
import sys
import tempfile
import zlib

import granular
from common import fail, gframe_dump, same_frames


def spoil_velocity(data, frame_number):
    """(copy, offset and number of the frame record) with the velocity
    block of that frame made uninflatable and every CRC fixed."""
    b = bytearray(data)
    off, rec, frames = 16, 0, 0
    while True:
        rtype, length = struct.unpack_from("<I4xQ", b, off)
        if rtype == struct.unpack("<I", b"FRAM")[0]:
            if frames == frame_number:
                break
            frames += 1
        off += 24 + length
        rec += 1
    payload = off + 24
    at, nblocks = payload + 24, struct.unpack_from("<H", b, payload + 20)[0]
    for _ in range(nblocks):
        field, comp = b[at], struct.unpack_from("<I", b, at + 8)[0]
        if field == 1:
            b[at + 24:at + 24 + comp] = b"\xff" * comp
        at += 24 + comp
    struct.pack_into("<I", b, off + 16, zlib.crc32(b[payload:payload + length]))
    struct.pack_into("<I", b, off + 20, zlib.crc32(b[off:off + 20]))
    end = len(b) - 72
    struct.pack_into("<I", b, end + 24 + 40, zlib.crc32(b[:end]))
    struct.pack_into("<I", b, end + 16, zlib.crc32(b[end + 24:]))
    struct.pack_into("<I", b, end + 20, zlib.crc32(b[end:end + 20]))
    return bytes(b), off, rec


def main():
    gframe, stream, number = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with open(stream, "rb") as fp:
        spoilt, offset, record = spoil_velocity(fp.read(), number)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "spoilt.gfr")
        with open(path, "wb") as fp:
            fp.write(spoilt)
        theirs, status, where = gframe_dump(gframe, [path], "--fields", "pos,omega")
        if status != 0 or len(theirs) <= number:
            fail("gframe dump --fields pos,omega exits %d on the copy (%r)" % (status, where))
        t = granular.open(path, fields="pos,omega")
        same_frames(list(t), theirs, "fields pos,omega (iteration)")
        times, pos = t.stack("pos")
        if not (pos[number] == theirs[number][1]["pos"]).all():
            fail("stack('pos') differs from dump at the spoilt frame")
        with t:
            same_frames([t[number], t[number + 1]], theirs[number:number + 2], "fields pos,omega (by index)")
        _, status, where = gframe_dump(gframe, [path])
        if status != 1 or where != (path, record, offset):
            fail("gframe dump of every field: exit %d at %r, expected a failure at record %d byte %d"
                 % (status, where, record, offset))
        try:
            list(granular.open(path))
            fail("the reader decodes every field of the copy without an error")
        except granular.FormatError as e:
            if (e.file, e.record, e.offset, e.detail) != (path, record, offset, "block data do not inflate"):
                fail("the reader says %s" % e)
    print("# frame %d's velocities spoilt: read without them as gframe dump --fields pos,omega; "
          "with them, the same error at record %d, byte %d" % (number, record, offset))


if __name__ == "__main__":
    main()
