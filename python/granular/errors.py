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


class Damage(Exception):
    """Raised inside the package where the file and record are not known;
    the file reader turns it into a FormatError that names them."""

    def __init__(self, kind, detail=""):
        super().__init__(kind, detail)
        self.kind, self.detail = kind, detail
