"""The byte layout of gframe(5), version 1: sizes, record types, limits.

Everything here is read off the man page; the C library (lib/gf_internal.h)
is the other implementation of the same text, and where the two could be
read differently this package does what the C reader does.  All integers
and floats are little-endian.
"""
import struct
import zlib

from .errors import Damage

MAGIC = b"\x89GFR\r\n\x1a\n"
HEADER_LEN = 16          # magic, u16 major, u16 minor, u32 flags
VERSION_MAJOR = 1        # the major version this reader reads (any minor)

RECORD_HEADER = struct.Struct("<IIQII")   # type, flags, payload length, payload CRC, header CRC
RECORD_HEADER_LEN = 24
FRAME_PREFIX = struct.Struct("<dQIHH")    # time, step, grains, blocks, flags
FRAME_PREFIX_LEN = 24
BLOCK_HEADER = struct.Struct("<BBBBIIId")  # field, encoding, width, flags, raw, compressed, 0, quantum
BLOCK_HEADER_LEN = 24
END_PAYLOAD = struct.Struct("<QQQQQII")   # records, frames, checkpoints, index offset, bytes, CRC, 0
END_PAYLOAD_LEN = 48
END_RECORD_LEN = RECORD_HEADER_LEN + END_PAYLOAD_LEN
INDEX_ENTRY = struct.Struct("<QdQII")     # offset, time, step, flags, record
INDEX_ENTRY_LEN = 32


def record_type(letters):
    """Four ASCII letters read as a little-endian u32, as the format stores them."""
    return struct.unpack("<I", letters)[0]


SCENE = record_type(b"SCEN")
SUBSTRATE = record_type(b"SUBS")
FRAME = record_type(b"FRAM")
CHECKPOINT = record_type(b"CHKP")
INDEX = record_type(b"INDX")
END = record_type(b"END ")

FIELDS = ("pos", "vel", "omega")          # field numbers 0, 1, 2 of a block
ENCODINGS = ("f64", "f32", "quant")       # encoding numbers 0, 1, 2
F64, F32, QUANT = 0, 1, 2
FRAME_KEY = 1                             # frame flag: no block is delta-coded
BLOCK_DELTA = 1                           # block flag: differences from the previous frame

# Sane bounds (gframe(5), SANE BOUNDS), checked before anything is allocated.
MAX_GRAINS = 1 << 26
MAX_SUBSTRATE = 1 << 26
MAX_RECORD = 1 << 32
MAX_INFLATE_RATIO = 1040  # deflate cannot expand more than about 1032:1
MAX_SCENE_TEXT = 1 << 24  # bytes of scene text
MAX_QUANTUM = 2.0 ** 960  # so that every Q q is finite (|Q| <= 2^63)
FRAME_RECORD_MIN = RECORD_HEADER_LEN + FRAME_PREFIX_LEN  # the least bytes of a frame record
READ_CHUNK = 1 << 22      # payloads are read in pieces of at most this


def inflatable(raw, compressed):
    """Can `compressed` deflated bytes hold `raw` bytes at all?  (The slack
    of 64 is the C reader's, for tiny blocks.)"""
    return raw <= compressed * MAX_INFLATE_RATIO + 64


def parse_record_header(h):
    """(type, payload length, payload CRC) of a 24-byte record header;
    Damage when its own CRC fails (so a damaged length is never believed)
    or the length is beyond the sane bound."""
    rtype, _flags, length, crc, hcrc = RECORD_HEADER.unpack(h)
    if hcrc != zlib.crc32(h[:20]):
        raise Damage("crc", "in a record header")
    if length > MAX_RECORD:
        raise Damage("limit", "record length")
    return rtype, length, crc


def inflate(data, raw_len):
    """Raw deflate data that must inflate to exactly raw_len bytes and end
    exactly where the data end (as the C reader demands); Damage otherwise."""
    d = zlib.decompressobj(-15)
    try:
        # one byte more than expected, so a block that inflates to more is seen
        out = d.decompress(data, raw_len + 1)
    except zlib.error:
        raise Damage("format") from None
    if len(out) != raw_len or not d.eof or d.unused_data or d.unconsumed_tail:
        raise Damage("format")
    return out
