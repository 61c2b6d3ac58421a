"""Frame records to Frame objects: the checks and the delta-coding state.

A FrameDecoder is the state of one pass through a trajectory, as the C
reader keeps it (gf_reader.c, parse_frame): the fields asked for, each
field's delta chain (whether the previous frame's block of the field can be
referred to, and with which quantum), the grain count, which must never
change, and the times, which must not decrease within a file and must
increase from one file to the next.  The checks run in the C reader's
order, so that both readers name the same fault.
"""
import numpy as np

from .codec import Block, decode_blocks
from .errors import Damage, out_of_memory
from .layout import (BLOCK_DELTA, BLOCK_HEADER, BLOCK_HEADER_LEN, F32, F64, FIELDS, FRAME_PREFIX,
                     FRAME_PREFIX_LEN, MAX_GRAINS, MAX_QUANTUM, QUANT, inflatable, inflate)

FIELD_VALUES = ("positions", "velocities", "angular velocities")

_WIDTH = {F64: 8, F32: 4}


class Frame:
    """One frame: time (s), step, n (grains), and the fields read, each an
    (n, 3) float64 array in the stream's units: pos (cm, unwrapped), vel
    (cm/s), omega (rad/s).  A field not asked for, or not in the stream, is
    None.  frame['pos'] is frame.pos."""

    __slots__ = ("time", "step", "n", "pos", "vel", "omega", "where")

    def __init__(self, time, step, n, pos=None, vel=None, omega=None, where=None):
        self.time, self.step, self.n = time, step, n
        self.pos, self.vel, self.omega = pos, vel, omega
        self.where = where  # (file, record, byte offset) of the frame's record, for messages

    @property
    def fields(self):
        """Names of the fields this frame holds, in the stream's order."""
        return tuple(f for f in FIELDS if getattr(self, f) is not None)

    def __getitem__(self, field):
        if field not in FIELDS:
            raise KeyError(field)
        return getattr(self, field)

    def check(self, *fields):
        """The C analysis tools' rule for the fields named (default: those
        the frame holds): each present, every value finite, positions
        within +-1e7 cm.  ValueError naming the frame and the grain
        otherwise; returns the frame."""
        for field in fields or self.fields:
            check_values(self, field)
        return self

    def __repr__(self):
        return "Frame(time=%r, step=%d, n=%d, fields=%s)" % (self.time, self.step, self.n,
                                                           ",".join(self.fields) or "none")


# The largest |coordinate| of a position the analyses accept (cm): as the C
# tools' GT_MAX_POSITION (lib/gtool.h) and gransim's --init check.
MAX_POSITION = 1e7
FIELD_VALUE = ("position", "velocity", "angular velocity")


def frame_error(frame, what):
    """A ValueError about a frame, in the C tools' form:
    'FILE: record R at byte B: frame at t = T s (step S)WHAT'."""
    file, record, offset = frame.where or ("?", 0, 0)
    return ValueError("%s: record %d at byte %d: frame at t = %.9g s (step %d)%s"
                      % (file, record, offset, frame.time, frame.step, what))


def check_values(frame, field):
    """The rule of the C tools (gt_frame_use) for a field a analysis uses:
    present in the frame, every value finite, and positions within
    +-MAX_POSITION cm, beyond which an unwrapped trajectory means nothing.
    ValueError naming the frame, the grain and its values otherwise."""
    k = FIELDS.index(field)
    v = frame[field]
    if v is None:
        raise frame_error(frame, " has no %s" % FIELD_VALUES[k])
    bound = MAX_POSITION if field == "pos" else np.finfo(np.float64).max
    with np.errstate(invalid="ignore"):
        bad = ~(np.abs(v) <= bound)  # also true for NaN
    if not bad.any():
        return
    i, c = (int(x) for x in np.argwhere(bad)[0])
    g = v[i]
    if not np.isfinite(g).all():
        raise frame_error(frame, ": grain %d's %s is not finite (%.17g, %.17g, %.17g)" % (i, FIELD_VALUE[k], *g))
    raise frame_error(frame, ": grain %d is at %s = %.17g cm, beyond the +-%g cm any unwrapped trajectory stays "
                             "within" % (i, "xyz"[c], g[c], MAX_POSITION))


class FrameDecoder:
    """Decoding state of one reading pass.  want: the field numbers to
    decode (others are skipped, never inflated).

    decode() checks a frame record and inflates the blocks asked for; the
    values are decoded by flush(), many frames at a time (codec.py), into
    the Frame objects decode() returned.  Every check runs in decode(), in
    the C reader's order, so a damaged frame is reported as soon as it is
    read and flush() cannot fail."""

    def __init__(self, want):
        self.want = frozenset(want)
        self.quantum = [None, None, None]  # per field: the quantum a delta block may refer to, if any
        self.pending = [[], [], []]        # per field: Blocks not decoded yet
        self.pending_bytes = 0
        self.carry = [None, None, None]    # per field: integers of the last block decoded, if quant
        self.n = None                      # grains, from the first frame read
        self.last_time = None              # time of the last frame read
        self.last_step = None              # ... and its step
        self.prev_file_last_time = None    # last frame time of the files before this one

    def break_chains(self):
        """No delta block may refer to the frames before this point."""
        self.quantum = [None, None, None]

    def next_file(self):
        """A new file begins: delta chains do not cross files; its first
        frame must come after the last frame so far."""
        self.break_chains()
        if self.last_time is not None:
            self.prev_file_last_time = self.last_time

    def restart(self):
        """Reading jumps to a key frame (a seek): no chain, no time before."""
        self.break_chains()
        self.last_time = None

    def decode(self, payload, file_frames, where=None):
        """The Frame in a FRAM payload, its fields to be filled by flush();
        file_frames: frames already read in this file; where: (file, record,
        offset) of the record, for messages.  Damage when the record is
        malformed."""
        size = len(payload)
        if size < FRAME_PREFIX_LEN:
            raise Damage("format", "frame record too short")
        time, step, n, nblocks, _flags = FRAME_PREFIX.unpack_from(payload)
        if time != time or time in (float("inf"), float("-inf")):
            raise Damage("format", "frame time is not finite")
        if n > MAX_GRAINS:
            raise Damage("limit", "particle count")
        if nblocks > len(FIELDS):
            raise Damage("format", "too many blocks in a frame")
        if self.n is not None and n != self.n:
            raise Damage("format", "particle count changes between frames")
        if self.last_time is not None and time < self.last_time:
            if file_frames == 0:
                raise Damage("sequence", "time goes back from the previous file")
            raise Damage("format", "frame time goes back")
        if file_frames == 0 and self.prev_file_last_time is not None and not time > self.prev_file_last_time:
            raise Damage("sequence", "its first frame is not later than the previous file's last")
        if self.last_time is not None and file_frames > 0 and time == self.last_time and step == self.last_step:
            raise Damage("format", "a duplicate frame: the time and step of the frame before it")
        frame = Frame(time, step, n, where=where)
        blocks = []
        seen = set()
        at = FRAME_PREFIX_LEN
        for _ in range(nblocks):
            if size - at < BLOCK_HEADER_LEN:
                raise Damage("format", "block header past the record")
            field, enc, width, bflags, raw, comp, _zero, quantum = BLOCK_HEADER.unpack_from(payload, at)
            at += BLOCK_HEADER_LEN
            if field >= len(FIELDS) or field in seen:
                raise Damage("format", "unknown or repeated field in a frame")
            seen.add(field)
            if enc > QUANT:
                raise Damage("format", "unknown encoding")
            if comp > size - at:
                raise Damage("format", "block data past the record")
            if raw != 3 * n * _WIDTH.get(enc, width) or (enc == QUANT and not 1 <= width <= 8):
                raise Damage("format", "block size does not match the particle count")
            if not inflatable(raw, comp):
                raise Damage("limit", "block claims more data than it can hold")
            if field in self.want:
                blocks.append((field, self._block(frame, field, enc, width, bflags & BLOCK_DELTA, quantum,
                                                  payload[at:at + comp], raw)))
            at += comp
        if at != size:
            raise Damage("format", "trailing bytes in a frame record")
        # the frame is sound: its blocks join the chains
        for field, block in blocks:
            self.pending[field].append(block)
            self.pending_bytes += len(block.body)
            self.quantum[field] = block.quantum if block.encoding == QUANT else None
        for field in range(len(FIELDS)):
            if field not in seen:
                self.quantum[field] = None  # a frame without a field breaks its chain
        self.n = n
        self.last_time, self.last_step = time, step
        return frame

    def _block(self, frame, field, enc, width, delta, quantum, data, raw):
        """The checks gf_reader.c makes before and while decoding a block
        asked for, and its inflated body."""
        if delta and self.quantum[field] != quantum:
            raise Damage("format", "delta-coded block without the frame it refers to")
        try:
            body = inflate(data, raw)
        except Damage as d:
            raise Damage(d.kind, "block data do not inflate") from None
        except MemoryError:
            raise out_of_memory(frame.where, "inflating a block of %d grains' %s needs" % (frame.n, FIELD_VALUES[field]),
                                raw) from None
        if enc == QUANT and not 0 < quantum <= MAX_QUANTUM or enc != QUANT and delta:
            raise Damage("format", "block values")
        return Block(frame, enc, width, delta, quantum, body)

    def flush(self):
        """Decode every block read since the last flush into its Frame."""
        for field, blocks in enumerate(self.pending):
            if not blocks:
                continue
            try:
                values, self.carry[field] = decode_blocks(blocks, self.n, self.carry[field])
            except MemoryError:
                # the values, and as much again for quant integers
                need = 24 * self.n * len(blocks) * (2 if any(b.encoding == QUANT for b in blocks) else 1)
                raise out_of_memory(blocks[0].frame.where, "decoding %d grains' %s needs about"
                                    % (self.n, FIELD_VALUES[field]), need) from None
            name = FIELDS[field]
            for block, v in zip(blocks, values):
                setattr(block.frame, name, v)
            self.pending[field] = []
        self.pending_bytes = 0
