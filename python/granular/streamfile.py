"""One file of a trajectory: its records, checked, and its frame index.

StreamFile opens a file and reads what gframe(5) puts first: the stream
header, the scene record and, looking one record ahead as the C reader does,
the substrate (so that a damaged first record after the scene is reported
at open, by both readers alike).  Later files of a trajectory are checked
against the first: the same scene parameters and the same substrate.

next_record() then gives the records in order, each header CRC checked
before its length is believed, each payload read in bounded pieces and
CRC-checked, and at the end record its counts, the CRC of every byte
before it and the absence of trailing bytes.  Checkpoints and record types
of newer minor versions are counted or skipped.

The index (ensure_index) is the writer's INDX record when the end record
at the file's end points at one that matches the file and is what an
index is (entries in order, within the file, no more than it can hold),
and otherwise is rebuilt by walking record headers, as gf_reader.c does.
The walk also notes where it met damage, if anywhere, so that a caller
asking how many frames a damaged file has gets an error, not a guess.
"""
import os
import stat
import struct
import zlib

import numpy as np

from .codec import decode_substrate
from .errors import Damage, FormatError
from .layout import (CHECKPOINT, END, END_PAYLOAD, END_PAYLOAD_LEN, END_RECORD_LEN, FRAME, FRAME_KEY,
                     FRAME_PREFIX, FRAME_PREFIX_LEN, FRAME_RECORD_MIN, HEADER_LEN, INDEX, INDEX_ENTRY_LEN, MAGIC,
                     MAX_SCENE_TEXT, MAX_SUBSTRATE, READ_CHUNK, RECORD_HEADER_LEN, SCENE, SUBSTRATE,
                     VERSION_MAJOR, inflatable, inflate, parse_record_header)
from .scene import RUN_LENGTH, first_difference, parse_scene_text

INDEX_DTYPE = np.dtype([("offset", "<u8"), ("time", "<f8"), ("step", "<u8"), ("flags", "<u4"), ("record", "<u4")])


class StreamFile:
    """An open stream file, read front to back (and seekable by its index
    when it is a regular file).  first: the StreamFile of the trajectory's
    first file, whose scene and substrate this one must repeat, or None."""

    def __init__(self, path, first=None):
        self.name = os.fsdecode(path)
        self.fp = open(path, "rb")
        try:
            self.seekable = stat.S_ISREG(os.fstat(self.fp.fileno()).st_mode)
            self.offset = self.record = 0          # the next record's byte offset and number
            self.rec_offset = self.rec_record = 0  # those of the record being read
            self.crc, self.crc_valid = 0, True     # CRC of every byte so far; cleared by a seek
            self.frames = self.checkpoints = 0     # read so far in this file
            self.index_offset = None               # where this file's index record was read, once it was
            self.ended = False
            self.held = None                       # a record read ahead at open, not yet handled
            self.index = None                      # frame index entries (INDEX_DTYPE), once needed
            self.index_trusted = False             # rebuilt here rather than read from the file
            self.walk_damage = None                # where a rebuilding walk met damage
            self._begin(first)
        except BaseException:
            self.fp.close()
            raise

    def close(self):
        self.fp.close()

    def error(self, damage):
        """A FormatError naming this file and the record being read."""
        return FormatError(self.name, self.rec_record, self.rec_offset, damage.kind, damage.detail)

    # ---- reading records ----------------------------------------------

    def _begin(self, first):
        try:
            self._read_header()
            rtype, payload = self._read_record()
            if rtype != SCENE:
                raise Damage("format", "first record is not a scene")
            self.scene, self.history = _parse_scene(payload)
            if first is not None:
                key = first_difference(first.scene, self.scene, RUN_LENGTH)
                if key is not None:
                    raise Damage("sequence", "scene parameter '%s' differs from the first file's" % key)
            self._look_for_substrate(first)
        except Damage as d:
            raise self.error(d) from None

    def _read_header(self):
        h = self.fp.read(HEADER_LEN)
        got = len(h)
        if got < len(MAGIC) and h == MAGIC[:got]:
            raise Damage("truncated", "inside the stream header") if got else Damage("magic", "empty input")
        if h[:len(MAGIC)] != MAGIC[:got]:
            raise Damage("magic")
        if got < HEADER_LEN:
            raise Damage("truncated", "inside the stream header")
        major, minor = struct.unpack_from("<HH", h, 8)
        if major == 0:
            raise Damage("format", "stream header: format version 0.%d does not exist: the first is 1.0" % minor)
        if major > VERSION_MAJOR:
            raise Damage("version", "format %d.%d; this library reads major version %d" % (major, minor, VERSION_MAJOR))
        self.version = (major, minor)
        self.crc = zlib.crc32(h)
        self.offset = HEADER_LEN

    def _read_record(self):
        """(type, payload) of the next record, its CRCs checked."""
        self.rec_offset, self.rec_record = self.offset, self.record
        h = self.fp.read(RECORD_HEADER_LEN)
        if len(h) < RECORD_HEADER_LEN:
            raise Damage("truncated", "inside a record header" if h else "no end record")
        rtype, length, crc = parse_record_header(h)
        payload = self._read_payload(length)
        if len(payload) < length:
            raise Damage("truncated", "inside a record payload")
        if zlib.crc32(payload) != crc:
            raise Damage("crc")
        if self.crc_valid:
            self.crc = zlib.crc32(payload, zlib.crc32(h, self.crc))
        self.offset += RECORD_HEADER_LEN + length
        self.record += 1
        return rtype, payload

    def _read_payload(self, length):
        # In pieces, so that a length claiming gigabytes costs only the
        # bytes really there.
        if length <= READ_CHUNK:
            return self.fp.read(length)
        pieces, got = [], 0
        while got < length:
            piece = self.fp.read(min(READ_CHUNK, length - got))
            pieces.append(piece)
            got += len(piece)
            if not piece:
                break
        return b"".join(pieces)

    def _look_for_substrate(self, first):
        crc_before = self.crc
        rtype, payload = self._read_record()
        self.substrate, self.substrate_crc = None, None
        if rtype == SUBSTRATE:
            self.substrate_crc = zlib.crc32(payload)
            if first is None:
                self.substrate = _parse_substrate(payload)
            elif first.substrate_crc is None or self.substrate_crc != first.substrate_crc:
                raise Damage("sequence", "substrate differs from the first file's")
            else:
                self.substrate = first.substrate
            return
        if first is not None and first.substrate_crc is not None:
            raise Damage("sequence", "no substrate, but the first file has one")
        self.held = (rtype, payload, crc_before, self.rec_offset, self.rec_record)

    def next_record(self):
        """(type, payload) of the next frame, checkpoint, index or end
        record of this file; FormatError on damage.  After the end record
        (type END) the file is `ended`."""
        try:
            while True:
                crc_ok_before = self.crc_valid
                if self.held:
                    rtype, payload, crc_before, self.rec_offset, self.rec_record = self.held
                    self.held = None
                else:
                    crc_before = self.crc
                    rtype, payload = self._read_record()
                # gframe(5): frames and checkpoints, then at most one index, then the end
                if self.index_offset is not None and rtype in (FRAME, CHECKPOINT, INDEX):
                    raise Damage("format", {FRAME: "a frame record after the index record",
                                            CHECKPOINT: "a checkpoint record after the index record",
                                            INDEX: "a second index record"}[rtype])
                if rtype == FRAME:
                    return rtype, payload
                if rtype == INDEX:
                    self.index_offset = self.rec_offset
                    return rtype, payload
                if rtype == CHECKPOINT:
                    self.checkpoints += 1
                    return rtype, payload
                if rtype == SUBSTRATE:
                    raise Damage("format", "substrate record after frames or repeated")
                if rtype == SCENE:
                    raise Damage("format", "a second scene record in one file")
                if rtype == END:
                    self._check_end(payload, crc_before if crc_ok_before else None)
                    self.ended = True
                    return rtype, payload
                # a record type of a newer minor version: its CRC held, skip it
        except Damage as d:
            raise self.error(d) from None

    def _check_end(self, payload, crc_before):
        if len(payload) != END_PAYLOAD_LEN:
            raise Damage("format", "end record size")
        records, frames, checkpoints, index_offset, nbytes, crc, _zero = END_PAYLOAD.unpack(payload)
        # our record count already counts the end record itself
        if self.crc_valid and (records != self.record - 1 or frames != self.frames or
                               checkpoints != self.checkpoints or nbytes != self.rec_offset):
            raise Damage("format", "end record counts do not match the stream")
        if self.crc_valid and index_offset != (self.index_offset or 0):
            if self.index_offset is not None:
                raise Damage("format", "the end record puts the index at byte %d, it is at byte %d"
                             % (index_offset, self.index_offset))
            raise Damage("format", "the end record puts an index at byte %d, the stream has none" % index_offset)
        if crc_before is not None and self.crc_valid and crc != crc_before:
            raise Damage("crc", "stream checksum in the end record does not match")
        if self.fp.read(1):
            raise Damage("format", "bytes after the end record")

    # ---- the frame index ------------------------------------------------

    def ensure_index(self):
        """The frame index of this file (entries of INDEX_DTYPE): the
        writer's when it matches the file, else rebuilt from the records."""
        if self.index is not None:
            return self.index
        if not self.seekable:
            raise TypeError("%s: not a regular file: frames can only be read in order" % self.name)
        try:
            size = os.fstat(self.fp.fileno()).st_size
            entries = self._index_from_end(size)
            if entries is not None and len(entries) and not (self.entry_valid(entries[0]) and
                                                             self.entry_valid(entries[-1])):
                entries = None
            self.index_trusted = False
            self.index = entries
            if entries is None:
                self.rebuild_index()
        finally:
            self.fp.seek(self.offset)  # back to where reading was
        return self.index

    def _index_from_end(self, size):
        """The INDX record's entries when the end record at the file's end
        points at one that fits the file, else None."""
        if size < HEADER_LEN + END_RECORD_LEN:
            return None
        self.fp.seek(size - END_RECORD_LEN)
        e = self.fp.read(END_RECORD_LEN)
        try:
            rtype, length, crc = parse_record_header(e[:RECORD_HEADER_LEN])
        except Damage:
            return None
        body = e[RECORD_HEADER_LEN:]
        if rtype != END or length != END_PAYLOAD_LEN or zlib.crc32(body) != crc:
            return None
        _records, frames, _ckpts, ioff, before, _crc, _zero = END_PAYLOAD.unpack(body)
        if before != size - END_RECORD_LEN or ioff == 0 or ioff >= before:
            return None
        self.fp.seek(ioff)
        h = self.fp.read(RECORD_HEADER_LEN)
        try:
            rtype, length, crc = parse_record_header(h)
        except Damage:
            return None
        if rtype != INDEX or length < 16 or ioff + RECORD_HEADER_LEN + length != before:
            return None
        # every entry names a frame record before the index: no more entries
        # than such records fit there, whatever the count claims
        if frames > (ioff - HEADER_LEN) // FRAME_RECORD_MIN:
            return None
        payload = self.fp.read(length)
        if len(payload) != length or zlib.crc32(payload) != crc:
            return None
        count, raw = struct.unpack_from("<QQ", payload)
        if count != frames or raw != count * INDEX_ENTRY_LEN or not inflatable(raw, length - 16):
            return None
        try:
            entries = np.frombuffer(inflate(payload[16:], raw), INDEX_DTYPE)
        except Damage:
            return None
        return entries if _plausible(entries, ioff) else None

    def entry_valid(self, entry):
        """Does an index entry point at a frame record of its time and key
        flag?  (Moves the file position: callers seek back.)"""
        self.fp.seek(int(entry["offset"]))
        h = self.fp.read(RECORD_HEADER_LEN + FRAME_PREFIX_LEN)
        if len(h) != RECORD_HEADER_LEN + FRAME_PREFIX_LEN:
            return False
        try:
            rtype, _length, _crc = parse_record_header(h[:RECORD_HEADER_LEN])
        except Damage:
            return False
        time, step, _n, _nblocks, flags = FRAME_PREFIX.unpack_from(h, RECORD_HEADER_LEN)
        return (rtype == FRAME and time == entry["time"] and step == entry["step"] and
                (flags & FRAME_KEY) == (entry["flags"] & FRAME_KEY))

    def span_valid(self, a, b):
        """Are index entries a and b consecutive frames: from a's record to
        b's only records that are not frames, the record numbers agreeing?
        (Moves the file position: callers seek back.)"""
        off, rec, first = int(a["offset"]), int(a["record"]), True
        while off < b["offset"]:
            self.fp.seek(off)
            h = self.fp.read(RECORD_HEADER_LEN)
            if len(h) != RECORD_HEADER_LEN:
                return False
            try:
                rtype, length, _crc = parse_record_header(h)
            except Damage:
                return False
            if rtype in (END, INDEX) or (rtype == FRAME) != first:
                return False
            off += RECORD_HEADER_LEN + length
            rec += 1
            first = False
        return off == b["offset"] and rec == b["record"]

    def rebuild_index(self):
        """Walk the record headers from the first record; frames become
        index entries.  The walk stops at the end record or at damage, and
        notes the damage in walk_damage (a FormatError) when it did not end
        at an end record that closes the file."""
        size = os.fstat(self.fp.fileno()).st_size
        rows, off, rec = [], HEADER_LEN, 0
        self.walk_damage = None
        try:
            while True:
                self.fp.seek(off)
                h = self.fp.read(RECORD_HEADER_LEN)
                if len(h) != RECORD_HEADER_LEN:
                    raise Damage("truncated", "inside a record header" if h else "no end record")
                rtype, length, _crc = parse_record_header(h)
                if rtype == END:
                    if length != END_PAYLOAD_LEN:
                        raise Damage("format", "end record size")
                    if off + END_RECORD_LEN < size:
                        raise Damage("format", "bytes after the end record")
                    if off + END_RECORD_LEN > size:
                        raise Damage("truncated", "inside a record payload")
                    break
                if rtype == FRAME:
                    p = self.fp.read(FRAME_PREFIX_LEN)
                    if length < FRAME_PREFIX_LEN:
                        raise Damage("format", "frame record too short")
                    if len(p) != FRAME_PREFIX_LEN:
                        raise Damage("truncated", "inside a record payload")
                    time, step, _n, _nblocks, flags = FRAME_PREFIX.unpack(p)
                    rows.append((off, time, step, flags & FRAME_KEY, rec))
                if off + RECORD_HEADER_LEN + length > size:
                    raise Damage("truncated", "inside a record payload")
                off += RECORD_HEADER_LEN + length
                rec += 1
        except Damage as d:
            self.walk_damage = FormatError(self.name, rec, off, d.kind, d.detail)
        finally:
            self.fp.seek(self.offset)
        self.index = np.array(rows, INDEX_DTYPE)
        self.index_trusted = True
        return self.index

    def seek_to(self, entry, frames_before):
        """Go to the frame record of an index entry, the frames_before-th
        frame of the file.  Bytes are then skipped, so the end record's
        counts and checksum can no longer be checked (as in gf_reader.c)."""
        self.held = None
        self.fp.seek(int(entry["offset"]))
        self.offset, self.record = int(entry["offset"]), int(entry["record"])
        self.crc_valid = False
        self.frames = frames_before
        self.index_offset = None
        self.ended = False


def _plausible(e, ioff):
    """Are index entries read from a file what an index is (gframe(5),
    INDX)?  Offsets rising by at least a frame record at a time, within the
    records before the index at ioff; record numbers rising from 1; times
    finite and never falling, no entry repeating the one before it; flags
    only the key bit (as gf_reader.c, index_plausible)."""
    if not len(e):
        return True
    off, rec, t, step = e["offset"], e["record"], e["time"], e["step"]
    if (off.min() < HEADER_LEN + RECORD_HEADER_LEN or off.max() > ioff - FRAME_RECORD_MIN or rec.min() == 0 or
            not np.isfinite(t).all() or (e["flags"] & ~np.uint32(FRAME_KEY)).any()):
        return False
    return bool((off[1:] >= off[:-1] + FRAME_RECORD_MIN).all() and (rec[1:] > rec[:-1]).all() and
                (t[1:] >= t[:-1]).all() and not ((t[1:] == t[:-1]) & (step[1:] == step[:-1])).any())


def _parse_scene(payload):
    if len(payload) < 8:
        raise Damage("format", "scene record too short")
    (length,) = struct.unpack_from("<Q", payload)
    if length > MAX_SCENE_TEXT:
        raise Damage("limit", "scene text length %d: gframe(5) allows at most %d bytes" % (length, MAX_SCENE_TEXT))
    if not inflatable(length, len(payload) - 8):
        raise Damage("limit", "scene text length")
    try:
        text = inflate(payload[8:], length)
    except Damage as d:
        raise Damage(d.kind, "scene text does not inflate") from None
    return parse_scene_text(text)


def _parse_substrate(payload):
    if len(payload) < 8:
        raise Damage("format", "substrate record too short")
    (count,) = struct.unpack_from("<I", payload)
    if count > MAX_SUBSTRATE or not inflatable(16 * count, len(payload) - 8):
        raise Damage("limit", "substrate count")
    try:
        raw = inflate(payload[8:], 16 * count)
    except Damage as d:
        raise Damage(d.kind, "substrate") from None
    return decode_substrate(raw, count)
