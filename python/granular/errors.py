"""What a damaged or foreign stream raises.

One exception class, so that a caller can tell bad data from a bug: every
error about the bytes of a stream is a FormatError (a ValueError), and its
message has the form of the C tools' messages, gframe(1):

    FILE: record R at byte B: what went wrong (detail)

R counts the file's records from 0 (the scene record; the stream header is
reported as record 0 at byte 0) and B is the byte where that record starts,
so `dd skip=B` or `gframe recover` find the place.  Files that cannot be
opened raise the usual OSError instead.
"""

# The kinds, as gf_strerror() words them, so that both readers say the same.
KINDS = {
    "magic": "not a gframe stream (bad magic)",
    "version": "stream written by a newer major format version",
    "truncated": "truncated stream",
    "crc": "bad CRC: damaged record",
    "format": "malformed record",
    "limit": "size beyond sane bounds",
    "sequence": "files do not form one trajectory",
}


class FormatError(ValueError):
    """Damaged, truncated or foreign input.

    Attributes: file (the path as given), record (0-based record number in
    that file), offset (byte where that record starts), kind (one of
    'magic', 'version', 'truncated', 'crc', 'format', 'limit', 'sequence')
    and detail (which check failed, or '')."""

    def __init__(self, file, record, offset, kind, detail=""):
        self.file, self.record, self.offset = file, record, offset
        self.kind, self.detail = kind, detail
        message = "%s: record %d at byte %d: %s" % (file, record, offset, KINDS[kind])
        if detail:
            message += " (%s)" % detail
        super().__init__(message)


def human(nbytes):
    """Bytes for people, as the C reader prints them: '1.5 GiB', '192 MiB'."""
    units = ("bytes", "KiB", "MiB", "GiB", "TiB")
    u, v = 0, float(nbytes)
    while v >= 1024 and u < 4:
        v /= 1024
        u += 1
    return ("%.1f %s" if u and v < 10 else "%.0f %s") % (v, units[u])


def out_of_memory(where, what, nbytes):
    """The MemoryError of a reader that cannot get what a stream needs, in
    the C tools' form: 'FILE: record R at byte B: out of memory (WHAT SIZE)'."""
    file, record, offset = where or ("?", 0, 0)
    return MemoryError("%s: record %d at byte %d: out of memory (%s %s)" % (file, record, offset, what, human(nbytes)))


class Damage(Exception):
    """Raised inside the package where the file and record are not known;
    the file reader turns it into a FormatError that names them."""

    def __init__(self, kind, detail=""):
        super().__init__(kind, detail)
        self.kind, self.detail = kind, detail
