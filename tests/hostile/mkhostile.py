#!/usr/bin/env python3
"""mkhostile.py -- frame streams written byte by byte from gframe(5), valid
and hostile, for tests/hostile_streams.sh.

    mkhostile.py DIR [NAME...]     write the streams (all, or those named) into DIR
    mkhostile.py --list            the names, one a line, with what each holds

A third implementation of the format, after libgframe (lib/gf_*.c) and the
Python reader (python/granular), which it does not import: everything here
is read off man/man5/gframe.5.  Every record carries correct CRCs (header,
payload, and the end record's CRC of every byte before it), so a reader
that refuses a hostile stream refuses it for what it holds, never for a
checksum.  The hostile streams break one rule each (or stay within the
format while testing a bound): a frame lacking a field, scenes of many
keys or of great length, a grain count that inflates far beyond the file,
indices that lie, non-finite and absurd values, records out of the order
gframe(5) prescribes, a duplicate frame, format version 0.0.

Next to each NAME.gfr, NAME.expect holds what a reader must give for a
stream that is valid: one line per grain per frame, 't id x y z vx vy vz wx
wy wz' (the fields the frame holds), numbers as Python's repr (exact
doubles), computed here from the values encoded, as gframe(5) says a
decoder returns them (f64 the double, f32 the float, quant Q q).

Streams much larger inflated than stored (zeros, repeated text) are made
from one deflated piece repeated: a piece deflated and ended with a full
flush depends on no earlier bytes, so copies of it inflate to copies of the
piece (RFC 1951), and the files come out in milliseconds.
"""
import math
import os
import struct
import sys
import zlib

MAGIC = b"\x89GFR\r\n\x1a\n"
FIELD = {"pos": 0, "vel": 1, "omega": 2}
ENC = {"f64": 0, "f32": 1, "quant": 2}
FRAME_KEY = 1
BLOCK_DELTA = 1


def crc(data, start=0):
    return zlib.crc32(data, start) & 0xFFFFFFFF


def deflate(data, level=9):
    c = zlib.compressobj(level, zlib.DEFLATED, -15)
    return c.compress(data) + c.flush()


def deflate_repeated(piece, copies):
    """Raw deflate of `piece` repeated `copies` times, without deflating
    all of it: one full-flushed deflate of the piece, copied, then an empty
    final block."""
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    one = c.compress(piece) + c.flush(zlib.Z_FULL_FLUSH)
    return one * copies + b"\x03\x00"  # a final fixed-Huffman block holding only its end code


def shuffle(values_le, width):
    """Byte shuffle of m values of `width` bytes each: plane k holds byte k
    of every value, planes in order."""
    m = len(values_le) // width
    return b"".join(values_le[k::width] for k in range(width)) if m else b""


def llround(x):
    """C's llround: to nearest, halves away from zero."""
    return int(math.floor(abs(x) + 0.5)) * (1 if x >= 0 else -1)


def zigzag(d):
    return 2 * d if d >= 0 else -2 * d - 1


def wrap64(v):
    """v as a signed 64-bit integer (modulo 2^64)."""
    v &= (1 << 64) - 1
    return v - (1 << 64) if v >> 63 else v


# ---- records -----------------------------------------------------------------

def stream_header(major=1, minor=0, flags=0):
    return MAGIC + struct.pack("<HHI", major, minor, flags)


def record(rtype, payload):
    """A record: 24-byte header (type, 0, length, payload CRC, header CRC) and payload."""
    h = struct.pack("<4sIQI", rtype, 0, len(payload), crc(payload))
    return h + struct.pack("<I", crc(h)) + payload


def scene_payload(text, declared=None, deflated=None):
    """SCEN: u64 length of the text, the text deflated."""
    body = deflated if deflated is not None else deflate(text)
    return struct.pack("<Q", len(text) if declared is None else declared) + body


def substrate_payload(xy):
    """SUBS: u32 count, u32 0, the f64 x0 y0 x1 y1 ... shuffled with width 8, deflated."""
    raw = b"".join(struct.pack("<dd", x, y) for x, y in xy)
    return struct.pack("<II", len(xy), 0) + deflate(shuffle(raw, 8))


def block(field, enc, width, flags, n, body, quantum=0.0, raw=None, deflated=None):
    """One block of a frame: its 24-byte header and the deflated body."""
    data = deflated if deflated is not None else deflate(body)
    r = len(body) if raw is None else raw
    return struct.pack("<BBBBIIId", FIELD[field], ENC[enc], width, flags, r, len(data), 0, quantum) + data


def frame_payload(time, step, n, blocks, key):
    return struct.pack("<dQIHH", time, step, n, len(blocks), FRAME_KEY if key else 0) + b"".join(blocks)


def checkpoint_payload(time, step, items):
    """CHKP: f64 time, u64 step, u32 count, u32 0, items (name, inflated size, deflated data)."""
    out = [struct.pack("<dQII", time, step, len(items), 0)]
    for name, data in items:
        d = deflate(data)
        out.append(struct.pack("<B", len(name)) + name + struct.pack("<QQ", len(data), len(d)) + d)
    return b"".join(out)


def index_payload(entries, count=None, raw=None, deflated=None):
    """INDX: u64 count, u64 32 count, the entries (u64 offset, f64 time, u64
    step, u32 flags, u32 record) deflated."""
    body = b"".join(struct.pack("<QdQII", *e) for e in entries)
    data = deflated if deflated is not None else deflate(body)
    return struct.pack("<QQ", len(entries) if count is None else count, len(body) if raw is None else raw) + data


# ---- fields: values to blocks, as a writer codes them ------------------------

class Coder:
    """The encoding of one field over a stream, with the quant delta chain:
    values in, block bytes and the values a decoder returns out."""

    def __init__(self, field, enc, quantum=None):
        self.field, self.enc = field, enc
        self.quantum = quantum
        self.prev = None  # the previous frame's integers (component-major), for delta coding

    def encode(self, values, n, delta):
        """(block bytes, decoded values) of values: a list of n (x, y, z)."""
        comp = [values[i][c] for c in range(3) for i in range(n)]  # x0..x(n-1), y0.., z0..
        if self.enc == "f64":
            le = b"".join(struct.pack("<d", v) for v in comp)
            dec = comp
            w, flags, q = 8, 0, 0.0
        elif self.enc == "f32":
            le = b"".join(struct.pack("<f", v) for v in comp)
            dec = [struct.unpack("<f", struct.pack("<f", v))[0] for v in comp]
            w, flags, q = 4, 0, 0.0
        else:
            q = self.quantum
            ints = [llround(v / q) for v in comp]
            use_delta = delta and self.prev is not None
            stored = [wrap64(a - b) for a, b in zip(ints, self.prev)] if use_delta else ints
            z = [zigzag(d) for d in stored]
            w = 1
            while w < 8 and max(z, default=0) >> (8 * w):
                w += 1
            le = b"".join(v.to_bytes(8, "little")[:w] for v in z)
            self.prev = ints
            dec = [a * q for a in ints]  # (double) Q times q
            flags = BLOCK_DELTA if use_delta else 0
        values_out = [tuple(dec[c * n + i] for c in range(3)) for i in range(n)]
        return block(self.field, self.enc, w, flags, n, shuffle(le, w), q), values_out, flags

    def broken(self):
        """A frame without this field: the delta chain restarts."""
        self.prev = None


class Stream:
    """A stream being made: records appended in order, then finished with an
    index and an end record, each computed from the records (and open to
    hooks that spoil them, CRCs staying right)."""

    def __init__(self, major=1, minor=0):
        self.head = stream_header(major, minor)
        self.records = []  # [type, payload]
        self.expect = []   # lines of the .expect file
        self.n = None

    def add(self, rtype, payload):
        self.records.append([rtype, payload])

    def scene(self, text):
        self.add(b"SCEN", scene_payload(text))

    def frame(self, time, step, coders, values, key_interval=4):
        """A frame of the fields in `values` (field -> list of n triples),
        coded by `coders` (field -> Coder); fields left out break their
        chains.  Delta coding between key frames, every key_interval."""
        n = len(next(iter(values.values()))) if values else (self.n or 0)
        self.n = n
        k = sum(1 for t, _ in self.records if t == b"FRAM")
        delta = k % key_interval != 0
        blocks, decoded, any_delta = [], {}, False
        for name in ("pos", "vel", "omega"):
            if name not in coders:
                continue
            if name not in values:
                coders[name].broken()
                continue
            b, dec, flags = coders[name].encode(values[name], n, delta)
            blocks.append(b)
            decoded[name] = dec
            any_delta |= bool(flags & BLOCK_DELTA)
        self.add(b"FRAM", frame_payload(time, step, n, blocks, not any_delta))
        for i in range(n):
            cols = [repr(time), str(i)]
            for name in ("pos", "vel", "omega"):
                if name in decoded:
                    cols += [repr(v) for v in decoded[name][i]]
            self.expect.append(" ".join(cols))

    def build(self, index=True, index_hook=None, end_hook=None, end=True, index_at=None):
        """The stream's bytes.  index_hook(entries) may change the index
        entries (a list of [offset, time, step, flags, record]) and return
        them; end_hook(fields) the end record's fields (a dict); index_at
        puts the index before the record of that number (its entries still
        those of every frame)."""
        recs = [list(r) for r in self.records]
        # offsets of every record, the index among them
        def layout(recs):
            offs, off = [], len(self.head)
            for t, p in recs:
                offs.append(off)
                off += 24 + len(p)
            return offs, off
        at = len(recs) if index_at is None else index_at
        if index:
            recs.insert(at, [b"INDX", b""])
            for _ in range(2):  # the index's own length moves the records after it
                offs, _end = layout(recs)
                entries = []
                for j, (t, p) in enumerate(recs):
                    if t == b"FRAM":
                        time, step, _n, _nb, flags = struct.unpack_from("<dQIHH", p)
                        entries.append([offs[j], time, step, flags & FRAME_KEY, j])
                if index_hook:
                    entries = index_hook(entries)
                recs[at][1] = index_payload(entries) if not isinstance(entries, bytes) else entries
        offs, total = layout(recs)
        out = bytearray(self.head)
        for t, p in recs:
            out += record(t, p)
        if not end:
            return bytes(out)
        fields = {
            "records": len(recs), "frames": sum(1 for t, _ in recs if t == b"FRAM"),
            "checkpoints": sum(1 for t, _ in recs if t == b"CHKP"),
            "index": offs[at] if index else 0, "bytes": len(out), "crc": None,
        }
        if end_hook:
            fields = end_hook(fields)
        c = crc(bytes(out)) if fields["crc"] is None else fields["crc"]
        out += record(b"END ", struct.pack("<QQQQQII", fields["records"], fields["frames"], fields["checkpoints"],
                                           fields["index"], fields["bytes"], c, 0))
        return bytes(out)


# ---- the scene of the small streams --------------------------------------------

def small_scene(extra=b""):
    return (b"L = 4\nn = 5\nsigma = 0.44\ngap = 1\ndt = 1e-05\ntransient = 0\nevery = 0.01\ntime = 0.11\n"
            b"quantum-pos = 1e-08\n" + extra + b"history: mkhostile.py 1 2026-01-01T00:00:00Z: mkhostile.py\n")


def grain_values(k, n=5):
    """Positions, velocities and angular velocities of frame k: smooth paths
    inside the 4 cm box, none on a rounding tie of the quanta."""
    pos = [(0.3 + 0.7 * i + 0.0123 * k + 1e-9 / 3, 0.5 + 0.6 * i - 0.0071 * k, 0.22 + 0.001 * ((i + k) % 3))
           for i in range(n)]
    vel = [(1.23 - 0.1 * i + 0.01 * k, -0.71 + 0.05 * k, 0.01 * i) for i in range(n)]
    omega = [(0.5 * i, -0.25 * k, 3.0 + i * k / 7) for i in range(n)]
    return {"pos": pos, "vel": vel, "omega": omega}


def coders(pos="quant", vel="f32", omega="f64"):
    q = {"pos": 1e-8, "vel": 1e-7, "omega": 1e-6}
    return {f: Coder(f, e, q[f]) for f, e in (("pos", pos), ("vel", vel), ("omega", omega)) if e}


def small_stream(frames=12, encodings=None, drop=None, checkpoint_after=5, substrate=True, edit=None,
                 scene_extra=b""):
    """A valid small stream: 5 grains, frames every 0.01 s (1000 steps),
    pos quant with delta coding (key every 4), vel f32, omega f64, a
    substrate, one checkpoint.  drop: {frame: fields left out};
    edit(k, values) may change a frame's values."""
    s = Stream()
    s.scene(small_scene(scene_extra))
    if substrate:
        s.add(b"SUBS", substrate_payload([(0.5, 0.5), (1.75, 3.25), (3.5, 0.125)]))
    cod = coders(**(encodings or {}))
    for k in range(frames):
        v = grain_values(k)
        v = {f: v[f] for f in cod}
        for f in (drop or {}).get(k, ()):
            v.pop(f)
        if edit:
            edit(k, v)
        s.frame(round(0.01 * k, 10), 1000 * k, cod, v)
        if k == checkpoint_after:
            s.add(b"CHKP", checkpoint_payload(0.01 * k, 1000 * k, [(b"meta", b"\x01" * 40), (b"state", bytes(100))]))
    return s


# ---- the streams ------------------------------------------------------------------

CASES = {}


def case(name, about):
    def register(fn):
        CASES[name] = (about, fn)
        return fn
    return register


@case("valid", "12 frames: pos quant (delta, key every 4), vel f32, omega f64, substrate, checkpoint, index")
def _valid():
    s = small_stream()
    return s.build(), s.expect


@case("valid-f64-noindex", "8 frames, every field f64, no substrate, no index (end record's index offset 0)")
def _valid_f64():
    s = small_stream(frames=8, encodings={"pos": "f64", "vel": "f64", "omega": "f64"}, substrate=False,
                     checkpoint_after=-1)
    return s.build(index=False), s.expect


# item 5: a frame without a field (gframe(5): "a frame without a field breaks that field's chain")
@case("missing-pos", "6 frames of pos and vel; frame 3 (t = 0.03 s) has no positions")
def _missing_pos():
    s = small_stream(frames=6, encodings={"omega": None}, drop={3: ("pos",)}, checkpoint_after=-1)
    return s.build(), s.expect


@case("missing-vel", "6 frames of pos and vel; frame 2 (t = 0.02 s) has no velocities")
def _missing_vel():
    s = small_stream(frames=6, encodings={"omega": None}, drop={2: ("vel",)}, checkpoint_after=-1)
    return s.build(), s.expect


# item 7: scenes of many keys
@case("scene-400k-keys", "a 400,000-key scene (about 5 MB of text; readers were quadratic in keys)")
def _many_keys():
    extra = b"".join(b"k%d = %d\n" % (i, i) for i in range(400000))
    s = small_stream(frames=3, scene_extra=extra, checkpoint_after=-1)
    return s.build(), s.expect


@case("scene-many-repeats", "a scene of 200,000 lines setting the same 1000 keys again and again")
def _repeats():
    extra = b"".join(b"r%d = %d\n" % (i % 1000, i) for i in range(200000))
    s = small_stream(frames=3, scene_extra=extra, checkpoint_after=-1)
    return s.build(), None


# item 8: memory out of proportion to the file
@case("scene-over-limit", "a scene text of 2^24 + 1 bytes (one more than gframe(5) allows)")
def _scene_over():
    text = small_scene()
    pad = (1 << 24) + 1 - len(text)
    line = b"#" * 1023 + b"\n"
    body = text + line * (pad // 1024) + b"#" * (pad % 1024)
    assert len(body) == (1 << 24) + 1
    s = small_stream(frames=2, checkpoint_after=-1)
    s.records[0][1] = scene_payload(body)
    return s.build(), None


@case("scene-1gib", "a 1 MB scene record whose text inflates to 2^30 bytes of comment lines")
def _scene_gib():
    piece = (b"#" * 1023 + b"\n") * 1024  # 1 MiB
    s = small_stream(frames=2, checkpoint_after=-1)
    s.records[0][1] = scene_payload(b"", declared=1 << 30, deflated=deflate_repeated(piece, 1024))
    return s.build(), None


def zeros_block(field, n):
    """A quant block of width 1 holding 3 n zeros, deflated as copies of one piece."""
    raw = 3 * n
    piece = bytes(1 << 20)
    assert raw % len(piece) == 0
    return block(field, "quant", 1, 0, n, b"", 1e-8, raw=raw, deflated=deflate_repeated(piece, raw // len(piece)))


@case("grains-2e26", "one key frame of 2^26 grains at rest, pos and vel quant width 1 (about 392 KB)")
def _big_grains():
    n = 1 << 26
    s = Stream()
    s.scene(small_scene().replace(b"n = 5", b"n = %d" % n))
    s.add(b"FRAM", frame_payload(0.0, 0, n, [zeros_block("pos", n), zeros_block("vel", n)], True))
    return s.build(), None


@case("index-claims-2e24", "an index of 2^24 entries (512 MiB inflated) for a stream of 6 frames; end record agrees")
def _index_big():
    s = small_stream(frames=6, checkpoint_after=-1)
    count = 1 << 24
    deflated = deflate_repeated(bytes(1 << 20), 32 * count >> 20)
    def hook(entries):
        return index_payload([], count=count, raw=32 * count, deflated=deflated)
    def end(f):
        f["frames"] = count
        return f
    return s.build(index_hook=hook, end_hook=end), None


# item 12: an index that lies in the middle (first and last entries right)
@case("index-middle-reversed", "12 frames; index entries 4..8 in reverse order, first and last right")
def _index_reversed():
    s = small_stream()
    def hook(e):
        e[4:9] = e[4:9][::-1]
        return e
    return s.build(index_hook=hook), s.expect


@case("index-time-lie", "12 frames; index entry 6 says t = 0.055 s (still in order), first and last right")
def _index_time():
    s = small_stream()
    def hook(e):
        e[6][1] = 0.055
        return e
    return s.build(index_hook=hook), s.expect


@case("index-offset-lie", "12 frames; index entry 5 points at frame 6's record, entry 6 at frame 5's")
def _index_offsets():
    s = small_stream()
    def hook(e):
        e[5][0], e[6][0] = e[6][0], e[5][0]
        return e
    return s.build(index_hook=hook), s.expect


@case("index-at-checkpoint", "12 frames; index entry 7 points at the checkpoint record")
def _index_ckpt():
    s = small_stream()
    def hook(e):
        recs = s.records
        # the checkpoint is the record after frame 5's (records: SCEN SUBS F0..F5 CHKP ...)
        off = 16
        for t, p in recs:
            if t == b"CHKP":
                break
            off += 24 + len(p)
        e[7][0] = off
        return e
    return s.build(index_hook=hook), s.expect


# item 13: non-finite and absurd values
def _set(field, k, i, c, value):
    def edit(frame, v):
        if frame == k:
            g = list(v[field][i])
            g[c] = value
            v[field][i] = tuple(g)
    return edit


@case("nan-pos", "f64 positions; frame 2 (t = 0.02 s): grain 1 at x = nan")
def _nan_pos():
    s = small_stream(frames=6, encodings={"pos": "f64"}, edit=_set("pos", 2, 1, 0, float("nan")),
                     checkpoint_after=-1)
    return s.build(), s.expect


@case("inf-vel", "f32 velocities; frame 3 (t = 0.03 s): grain 2 with vy = inf")
def _inf_vel():
    s = small_stream(frames=6, edit=_set("vel", 3, 2, 1, float("inf")), checkpoint_after=-1)
    return s.build(), s.expect


@case("far-pos", "f64 positions; frame 2 (t = 0.02 s): grain 1 at x = 1e300 cm")
def _far_pos():
    s = small_stream(frames=6, encodings={"pos": "f64"}, edit=_set("pos", 2, 1, 0, 1e300), checkpoint_after=-1)
    return s.build(), s.expect


@case("huge-quantum", "frame 1's quant positions with quantum 2^1000 and Q = 2^30: Q q overflows to inf")
def _huge_quantum():
    s = Stream()
    s.scene(small_scene())
    b0, _d, _f = Coder("pos", "quant", 1e-8).encode(grain_values(0)["pos"], 5, False)
    s.add(b"FRAM", frame_payload(0.0, 0, 5, [b0], True))
    ints = [0] * 15
    ints[0] = 1 << 30  # grain 0's x
    le = b"".join(zigzag(q).to_bytes(8, "little")[:4] for q in ints)
    s.add(b"FRAM", frame_payload(0.01, 1000, 5, [block("pos", "quant", 4, 0, 5, shuffle(le, 4), 2.0 ** 1000)], True))
    return s.build(), None


# item 16: the order gframe(5) prescribes
@case("frame-after-index", "12 frames, the index before the last one (end record consistent)")
def _frame_after_index():
    s = small_stream()
    return s.build(index_at=len(s.records) - 1), None


@case("end-index-past", "the end record's index offset lies past the end of the file")
def _end_past():
    s = small_stream()
    def end(f):
        f["index"] = f["bytes"] + 10000
        return f
    return s.build(end_hook=end), None


@case("end-index-not-index", "the end record's index offset points at a frame record")
def _end_frame():
    s = small_stream()
    def end(f):
        f["index"] = 16 + 24 + len(s.records[0][1]) + 24 + len(s.records[1][1])  # frame 0
        return f
    return s.build(end_hook=end), None


@case("duplicate-frame", "frame 4's record twice in a row (same time and step)")
def _duplicate():
    s = small_stream(checkpoint_after=-1)
    frames = [j for j, (t, _p) in enumerate(s.records) if t == b"FRAM"]
    j = frames[4]
    s.records.insert(j + 1, list(s.records[j]))
    return s.build(), None


# smaller items
@case("version-0.0", "format version 0.0 in the stream header")
def _v00():
    s = small_stream(frames=2, checkpoint_after=-1)
    s.head = stream_header(0, 0)
    return s.build(), None


@case("version-2.0", "format version 2.0 in the stream header (a newer major: refused as such)")
def _v20():
    s = small_stream(frames=2, checkpoint_after=-1)
    s.head = stream_header(2, 0)
    return s.build(), None


def write(directory, name):
    data, expect = CASES[name][1]()
    path = os.path.join(directory, name + ".gfr")
    with open(path + ".tmp", "wb") as f:
        f.write(data)
    os.replace(path + ".tmp", path)
    if expect is not None:
        with open(os.path.join(directory, name + ".expect"), "w") as f:
            f.write("\n".join(expect) + "\n")


def main(argv):
    if argv[1:2] == ["--list"]:
        for name, (about, _fn) in CASES.items():
            print("%-22s %s" % (name, about))
        return 0
    if len(argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    directory, names = argv[1], argv[2:] or list(CASES)
    os.makedirs(directory, exist_ok=True)
    for name in names:
        if name not in CASES:
            print("mkhostile.py: no stream named %r (--list names them)" % name, file=sys.stderr)
            return 2
        write(directory, name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
