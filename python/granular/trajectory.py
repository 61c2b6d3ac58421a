"""A trajectory: one stream file or several read in order as one.

Iteration and window() read the files front to back (passes.py), checking
every record up to the last end record, as gframe dump does.  len(),
indexing and `times` use the frame index of each file instead: a frame is
decoded from the key frame at or before it, and successive indices read
on without going back.  Before any index is used, every file is opened and
checked as a later part of the trajectory (scene, substrate, grain count,
first frame after the previous file's last), so a frame found by index
belongs to the trajectory that iteration would give.

A file whose index had to be rebuilt and whose records end in damage has no
known length: len() and negative indices raise its FormatError, while the
frames before the damage stay readable by index and by iteration.
"""
import operator
import os
import stat

import numpy as np

from .errors import Damage, FormatError
from .layout import FIELDS, FRAME, FRAME_KEY, FRAME_PREFIX, RECORD_HEADER_LEN
from .frames import FrameDecoder, check_values
from .passes import CHUNK_BYTES, _Lied, window
from .streamfile import INDEX_DTYPE, StreamFile


def parse_fields(fields):
    """Field numbers from None or 'all' (every field), a comma-separated
    string ('pos,vel') or an iterable of names."""
    if fields is None or fields == "all":
        return frozenset(range(len(FIELDS)))
    names = fields.split(",") if isinstance(fields, str) else list(fields)
    want = set()
    for name in names:
        if name == "all":
            want.update(range(len(FIELDS)))
        elif name in FIELDS:
            want.add(FIELDS.index(name))
        else:
            raise ValueError("unknown field %r: the fields are pos, vel and omega" % (name,))
    return frozenset(want)


class Trajectory:
    """Frames of one or several stream files, read in order as one
    trajectory (see the module granular for the whole interface)."""

    def __init__(self, paths, fields=None):
        if isinstance(paths, (str, bytes, os.PathLike)):
            paths = [paths]
        self.paths = [os.fspath(p) for p in paths]
        if not self.paths:
            raise ValueError("no stream file given")
        self._want = parse_fields(fields)
        first = StreamFile(self.paths[0])
        self._first = first   # its scene and substrate are the trajectory's
        self._fresh = first   # still open where the first pass begins (a pipe can be read once)
        self.scene, self.history = first.scene, first.history
        self.version = first.version
        self.substrate = first.substrate if first.substrate is not None else np.zeros((0, 2))
        self._table = None   # per file: index entries, once indices are used
        self._cursor = None  # (file number, StreamFile, FrameDecoder) of indexed reading
        self._grains = None  # the grain count, from the first frame of the index

    @property
    def fields(self):
        """Names of the fields decoded (asked for at open)."""
        return tuple(FIELDS[k] for k in sorted(self._want))

    def close(self):
        """Close the files held open: the first file until a pass reads it,
        and the one of indexed reading (iteration closes its own)."""
        if self._fresh is not None:
            self._fresh.close()
            self._fresh = None
        self._close_cursor()

    def _close_cursor(self):
        if self._cursor is not None:
            self._cursor[1].close()
            self._cursor = None

    def _take_fresh(self):
        """The first file as opened, for the first pass; None when a pass
        must open it again (a regular file), and ValueError for a pipe."""
        fresh, self._fresh = self._fresh, None
        if fresh is None and not self._first.seekable:
            raise ValueError("%s: not a regular file: it can be read only once" % self.paths[0])
        return fresh

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "_first", None) is not None:  # not when __init__ failed
            self.close()

    # ---- front to back ----------------------------------------------------

    def __iter__(self):
        return window(self.paths, self._first, self._want, fresh=self._take_fresh())

    def window(self, t_from=None, t_to=None, every=1, fields=None):
        """Iterate over the frames with t_from <= time <= t_to (seconds; each
        bound optional; a bound takes the frame whose named time, transient
        + k every in a gransim run, lies within half a time step of it, or
        whose stored time is the bound as printed), every every-th from the
        first, as gframe dump --from --to --every gives them.  fields: which to decode (default: those asked for at open).
        After the window the rest of the input is read, CRC-checked but not
        decoded, so damage after it is reported too."""
        _check_window(t_from, t_to, every)
        want = self._want if fields is None else parse_fields(fields)
        return window(self.paths, self._first, want, t_from, t_to, int(every), fresh=self._take_fresh())

    def stack(self, field="pos", t_from=None, t_to=None, every=1, check=True):
        """(times, values): the frame times (T,) and one field of every
        frame of the window (T, N, 3), float64, only that field decoded.
        Every frame must hold the field (a frame may lack one, gframe(5),
        but then there is no array to stack); with check (the default), as
        the C analysis tools, every value must be finite and positions
        within +-1e7 cm: ValueError naming the frame and the grain
        otherwise ('FILE: record R at byte B: frame at t = T s (step S):
        ...').  check=False gives values as stored.
        (For several fields, one pass reads the file once:
        frames = list(t.window(...)); numpy.stack([f.vel for f in frames]).)"""
        if field not in FIELDS:
            raise ValueError("unknown field %r: the fields are pos, vel and omega" % (field,))
        _check_window(t_from, t_to, every)
        times, values = [], []
        frames = window(self.paths, self._first, parse_fields([field]), t_from, t_to, int(every),
                        chunk=1 << 62, fresh=self._take_fresh())
        for frame in frames:
            v = frame[field]
            if v is None or check:
                check_values(frame, field)
            times.append(frame.time)
            values.append(v)
        if not values:
            return np.zeros(0), np.zeros((0, 0, 3))
        return np.array(times), np.stack(values)

    # ---- by index --------------------------------------------------------------

    def __len__(self):
        return sum(len(fi.entries) for fi in self._files(complete=True))

    @property
    def times(self):
        """Times of every frame (s), from the frame index."""
        return np.concatenate([fi.entries["time"] for fi in self._files(complete=True)] + [np.zeros(0)])

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        i = operator.index(i)
        if i < 0:
            i += len(self)
            if i < 0:
                raise IndexError("frame index out of range")
        for j, fi in enumerate(self._files(complete=False)):
            if i < len(fi.entries):
                return self._read_indexed(j, i)
            i -= len(fi.entries)
            if fi.damage is not None:
                raise fi.damage  # the frame would lie beyond damage
        raise IndexError("frame index out of range")

    def _files(self, complete):
        """The files' indices (_FileIndex); with complete, FormatError when
        one of them ends in damage (its number of frames is not known)."""
        if self._table is None:
            self._table = self._build_table()
        if complete:
            for fi in self._table:
                if fi.damage is not None:
                    raise fi.damage
        return self._table

    def _build_table(self):
        table, last = [], None
        for j, path in enumerate(self.paths):
            if not stat.S_ISREG(os.stat(path).st_mode):
                raise TypeError("%s: not a regular file: its frames can only be read in order" % path)
            try:
                f = StreamFile(path, self._first if j else None)
            except FormatError as e:
                if j == 0:
                    raise
                table.append(_FileIndex(None, False, e))
                break
            try:
                f.ensure_index()
                fi = _FileIndex(f.index, f.index_trusted, f.walk_damage)
                if len(fi.entries):
                    self._check_first_frame(f, fi.entries[0], last, j)
                    last = float(fi.entries[-1]["time"])
            except FormatError as e:
                fi = _FileIndex(None, False, e)
            finally:
                f.close()
            table.append(fi)
            if fi.damage is not None:
                break  # files after damage are not part of what can be read
        return table

    def _check_first_frame(self, f, entry, last, j):
        """What a pass checks when it enters a file, for its first frame:
        the trajectory's grain count, and a time after the previous file's
        last frame."""
        f.fp.seek(int(entry["offset"]) + RECORD_HEADER_LEN)
        time, _step, grains, _nb, _flags = FRAME_PREFIX.unpack(f.fp.read(FRAME_PREFIX.size))
        where = (f.name, int(entry["record"]), int(entry["offset"]))
        if self._grains is not None and grains != self._grains:
            raise FormatError(*where, "format", "particle count changes between frames")
        self._grains = grains
        if j and last is not None and time < last:
            raise FormatError(*where, "sequence", "time goes back from the previous file")
        if j and last is not None and not time > last:
            raise FormatError(*where, "sequence", "its first frame is not later than the previous file's last")

    def _read_indexed(self, j, i):
        """Frame i of file j, decoded from the key frame at or before it, or
        read on from the last frame given when no key frame lies between."""
        for _attempt in range(2):
            fi = self._table[j]
            ix = fi.entries
            k = i
            while k > 0 and not ix[k]["flags"] & FRAME_KEY:
                k -= 1
            f, decoder = self._open_cursor(j)
            if not fi.trusted:
                # an index read from the file may be stale or lie: check the
                # entries relied on, rebuild from the records if one does
                # (the frames from k to i are checked as they are read)
                good = (f.entry_valid(ix[k]) and f.entry_valid(ix[i]) and
                        (k < i or i == 0 or (f.entry_valid(ix[i - 1]) and f.span_valid(ix[i - 1], ix[i]))))
                f.fp.seek(f.offset)
                if not good:
                    self._rebuild(j)
                    continue
            if not (ix[i]["offset"] >= f.offset and ix[k]["offset"] < f.offset and f.frames <= i):
                f.seek_to(ix[k], k)
                decoder.restart()
            try:
                frame = self._read_on(f, decoder, i, None if fi.trusted else ix)
            except _Lied:
                self._rebuild(j)  # the frames read through are not what it lists
                continue
            except BaseException:
                self._close_cursor()
                raise
            if f.rec_offset == ix[i]["offset"]:
                return frame
            self._close_cursor()
            if fi.trusted:
                break
            self._rebuild(j)  # the index lied about the records between k and i
        raise FormatError(self.paths[j], int(ix[i]["record"]), int(ix[i]["offset"]), "format",
                          "the frame index does not match the records")

    def _open_cursor(self, j):
        """The StreamFile and FrameDecoder of indexed reading in file j."""
        if self._cursor is None or self._cursor[0] != j:
            self._close_cursor()
            decoder = FrameDecoder(self._want)
            decoder.n = self._grains
            self._cursor = (j, StreamFile(self.paths[j], self._first if j else None), decoder)
        return self._cursor[1], self._cursor[2]

    def _rebuild(self, j):
        self._close_cursor()
        f = StreamFile(self.paths[j], self._first if j else None)
        try:
            self._table[j] = _FileIndex(f.rebuild_index(), True, f.walk_damage)
        finally:
            f.close()

    @staticmethod
    def _read_on(f, decoder, i, check=None):
        """Decode frames from the file's position up to its frame i; with
        check (the file's index, not trusted), each frame read must be its
        entry, else _Lied is raised."""
        while not f.ended:
            rtype, payload = f.next_record()
            if rtype != FRAME:
                continue
            try:
                frame = decoder.decode(payload, f.frames, (f.name, f.rec_record, f.rec_offset))
            except Damage as d:
                raise f.error(d) from None
            if check is not None and (f.frames >= len(check) or f.rec_offset != check[f.frames]["offset"] or
                                      frame.time != check[f.frames]["time"]):
                raise _Lied()
            f.frames += 1
            if f.frames - 1 == i:
                decoder.flush()
                return frame
            if decoder.pending_bytes >= CHUNK_BYTES:
                decoder.flush()  # frames on the way: decoded only for the chains
        raise FormatError(f.name, f.rec_record, f.rec_offset, "format",
                          "the frame index does not match the records")


def _check_window(t_from, t_to, every):
    """The rules of gframe's window options (gt_window_init): ValueError
    for a window that ends before it begins or an every below 1."""
    if t_from is not None and t_to is not None and t_from > t_to:
        raise ValueError("t_from %g is after t_to %g" % (t_from, t_to))
    if every < 1:
        raise ValueError("every must be at least 1")


class _FileIndex:
    """One file's frame index: entries (INDEX_DTYPE), whether they were
    rebuilt here (trusted) or read from the file, and the damage, if any,
    where the records end (a FormatError)."""

    def __init__(self, entries, trusted, damage):
        self.entries = entries if entries is not None else np.zeros(0, INDEX_DTYPE)
        self.trusted, self.damage = trusted, damage
