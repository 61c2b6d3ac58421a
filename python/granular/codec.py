"""Blocks' inflated bytes to numbers (gframe(5), FRAM): the three encodings,
decoded many frames at a time.

A block holds 3 N values ordered by component, then by grain (x0 .. x(N-1),
y0 .., z0 ..), each W little-endian bytes, byte-shuffled: plane k holds byte
k of every value.  The blocks of many frames with the same encoding and
width are joined and unshuffled together: f64 and f32 by one reshape and
transpose, which also turns the component-major order into the (N, 3)
layout of the result; quant by shifting each byte plane into 64-bit
integers, one contiguous sweep per plane (three times faster than moving
single bytes), the (N, 3) transpose coming with the final multiplication.

quant values are integers Q (zigzag-mapped to unsigned), or with the delta
flag the differences from the same grain and component in the previous
frame: a chain of frames, from a block without the flag to the last delta
block after it, is one cumulative sum over the frames.  The result is Q q
in float64, exactly the double the C reader computes, because (double)Q
and one IEEE multiplication round the same way in both.  Integer sums wrap
modulo 2^64 as the C reader's do, so that no input makes numpy raise.
"""
import numpy as np

from .layout import F32, F64, QUANT

_U64 = np.dtype("<u8")


class Block:
    """One field of one frame, inflated but not decoded yet."""

    __slots__ = ("frame", "encoding", "width", "delta", "quantum", "body")

    def __init__(self, frame, encoding, width, delta, quantum, body):
        self.frame, self.encoding, self.width = frame, encoding, width
        self.delta, self.quantum, self.body = delta, quantum, body


_PIECE = 1 << 20  # values per step of _unzigzag: its scratch stays small


def _unzigzag(u):
    """Unsigned zigzag codes (a uint64 array, overwritten) to the signed
    integers they stand for, as an int64 view of the same memory."""
    flat = u.reshape(-1)
    sign = np.empty(min(len(flat), _PIECE), np.uint64)
    for a in range(0, len(flat), _PIECE):
        part = flat[a:a + _PIECE]
        s = sign[:len(part)]
        np.bitwise_and(part, np.uint64(1), out=s)
        np.negative(s, out=s)  # 0 or all ones
        np.right_shift(part, np.uint64(1), out=part)
        np.bitwise_xor(part, s, out=part)
    return u.view(np.int64)


def decode_blocks(blocks, n, carry):
    """Values of consecutive blocks of one field, as an (F, n, 3) float64
    array.  The blocks have been checked (sizes, widths, quanta, and every
    delta block follows a quant block of the same quantum, the one before
    it in `blocks` or, for the first, the block whose integers are carry).
    Returns (values, integers of the last block when it is quant, else None),
    the integers component-major, (3, n), as carry must be."""
    F = len(blocks)
    values = np.empty((F, n, 3))
    groups = {}
    for row, b in enumerate(blocks):
        w = 8 if b.encoding == F64 else 4 if b.encoding == F32 else b.width
        groups.setdefault((b.encoding, w), []).append(row)
    # quant integers are kept component-major, (F, 3, n), as stored, until
    # they are values: each byte plane is then one contiguous sweep
    ints = None
    for (encoding, w), rows in groups.items():
        data = blocks[rows[0]].body if len(rows) == 1 else b"".join([blocks[r].body for r in rows])
        planes = np.frombuffer(data, np.uint8).reshape(len(rows), w, 3, n)
        if encoding == QUANT:
            u = planes[:, 0].astype(np.uint64)
            for k in range(1, w):
                u |= planes[:, k].astype(np.uint64) << np.uint64(8 * k)
            if len(rows) == F:
                ints = _unzigzag(u)
            else:
                if ints is None:
                    ints = np.zeros((F, 3, n), np.int64)
                ints[rows] = _unzigzag(u)
        else:
            dtype = "<f8" if encoding == F64 else "<f4"
            values[rows if len(rows) < F else slice(None)] = np.ascontiguousarray(planes.transpose(0, 3, 2, 1)).view(dtype).reshape(len(rows), n, 3)
    if ints is None:
        return values, None
    # A chain runs from a block without the delta flag to the last delta
    # block after it: its integers are the running sum from its first row,
    # which one cumulative sum over all rows gives, less the sum before the
    # chain.  Chains are taken from the last, so each subtracts a sum that
    # is not changed yet.
    q = ints
    for row in range(1, F):  # a running sum in place (np.cumsum into its own input copies it first)
        q[row] += q[row - 1]
    starts = [row for row, b in enumerate(blocks) if not b.delta]
    ends = starts[1:] + [F]
    for a, b in reversed(list(zip(starts, ends))):
        if a > 0:
            q[a:b] -= q[a - 1]
    if not starts or starts[0] > 0:
        q[:starts[0] if starts else F] += carry  # the chain begun before these blocks
    quant = [row for row, b in enumerate(blocks) if b.encoding == QUANT]
    quanta = {blocks[r].quantum for r in quant}
    # (double) Q, then times q, as in C: in place, no array as large again
    if len(quant) == F and len(quanta) == 1:
        values[...] = q.transpose(0, 2, 1)
        values *= quanta.pop()
    else:
        scale = np.array([blocks[r].quantum for r in quant])[:, None, None]
        values[quant] = q[quant].transpose(0, 2, 1) * scale
    # the last block's integers carry the chain on: a view when they are all
    # there is (no copy as large again), else a copy (not to keep the rest)
    carry = None if blocks[-1].encoding != QUANT else q[-1] if F == 1 else q[-1].copy()
    return values, carry


def decode_substrate(raw, count):
    """The substrate's inflated bytes (2 count f64 values x0 y0 x1 y1 ...,
    shuffled with width 8) as a (count, 2) float64 array."""
    planes = np.frombuffer(raw, np.uint8).reshape(8, 2 * count).T
    return np.ascontiguousarray(planes).view("<f8").reshape(count, 2).astype(np.float64)
