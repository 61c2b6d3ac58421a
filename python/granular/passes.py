"""Reading a trajectory's files in order: one pass, as the C tools make it.

A Pass reads frame after frame across the files of one trajectory, with
one FrameDecoder for the delta chains and the checks between files, and
moves to the next file after each end record, as gf_reader_next_frame does.
seek_time() is gf_reader_seek_time: on a regular file it finds, through the
frame index, the first frame at or after a time (less a relative slack of
1e-9, so that a time printed with %.17g selects its frame), goes back to
the key frame at or before it and decodes forward from there; files that
end before the time are skipped whole.  An index read from the file is
checked where the seek relies on it (the target, the key frame, the frame
before the target, and every frame read through on the way), and rebuilt
from the records when it lies there.  window() is the time window of
gframe cat, dump and xyz (gt_window.c): the frames a bound names (Naming:
a gransim stream's frames by the time the run asked for, within half a
step, or by their stored times as printed), every k-th, and then the rest
of the input read without decoding, so that damage after the window is
still reported.
"""
from .errors import Damage, FormatError
from .frames import FrameDecoder
from .layout import FRAME, FRAME_KEY
from .streamfile import StreamFile


CHUNK_FRAMES = 256     # frames decoded together (one numpy pass per field and encoding)
CHUNK_BYTES = 1 << 22  # ... or fewer when their inflated blocks reach this


def slack(t):
    """The tolerance of a time given by a user: 1e-9 relative, at least 1e-9 s."""
    return 1e-9 * max(1.0, abs(t))


def _scene_float(scene, key):
    try:
        v = scene.float(key, float("nan"))
    except ValueError:
        return float("nan")
    return v


class Naming:
    """How a bound names frames: libgframe's rule (gf_frame_name, gframe(5)
    FRAME NAMES).  gransim (scene keys dt, transient, every) writes frame k
    at step s0 + k m, s0 = round(transient/dt), m = round(every/dt), or the
    scene key every-steps (a thinned stream states it), and names it
    transient + k every; its stored time drifts from that.  A frame at step
    s, d = s - s0, is named transient + (d/m) every when m divides d, else
    transient + d every/m, unless that lies farther from its stored time
    than |d| |m dt - every|/m + dt (then, and without the keys, its name is
    its stored time).  A bound takes a frame whose named time is within
    half a step of it (or 1e-9 relative), or whose stored time matches it
    as printed (1e-9 relative)."""

    def __init__(self, scene):
        self.named, self.half_step = False, 0.0
        dt = _scene_float(scene, "dt")
        if not (dt > 0) or dt == float("inf"):
            return
        self.dt = dt
        self.half_step = dt / 2
        tr, ev = _scene_float(scene, "transient"), _scene_float(scene, "every")
        if not (tr >= 0) or not (ev >= dt * (1 - 1e-9)) or tr / dt > 9e15 or ev / dt > 9e15:
            return
        m = _llround(ev / dt)
        es = scene.get("every-steps") if hasattr(scene, "get") else None
        if es is not None:
            try:
                v = float(es)
            except ValueError:
                raise ValueError("scene key every-steps = '%s' is not a whole number of steps >= 1" % es)
            if not (v >= 1) or v > 9e15 or v != int(v):
                raise ValueError("scene key every-steps = '%s' is not a whole number of steps >= 1" % es)
            m = int(v)
        if m == 0:
            return
        self.first_step = _llround(tr / dt)
        self.every_steps = m
        self.named, self.transient, self.interval = True, tr, ev
        self.step_drift = abs(m * dt - ev) / m
        self.drift = self.step_drift * m  # per frame

    def time(self, frame):
        """The time frame is known by (its name)."""
        if not self.named:
            return frame.time
        d = frame.step - self.first_step
        if d % self.every_steps == 0:
            name = self.transient + float(d) / self.every_steps * self.interval
        else:
            name = self.transient + float(d) * (self.interval / self.every_steps)
        tol = abs(float(d)) * self.step_drift + self.dt + 1e-9 * max(1.0, abs(frame.time))
        return name if abs(name - frame.time) <= tol else frame.time

    def slack(self, t):
        return max(self.half_step, slack(t))

    def before(self, frame, t_from):
        return self.time(frame) < t_from - self.slack(t_from) and frame.time < t_from - slack(t_from)

    def after(self, frame, t_to):
        return self.time(frame) > t_to + self.slack(t_to) and frame.time > t_to + slack(t_to)

    def seek_time(self, t_from):
        """A stored time early enough for the first frame named t_from."""
        early = self.slack(t_from)
        if self.named:
            early += self.drift * (max(0.0, (t_from - self.transient) / self.interval) + 1)
        return t_from - early


def _llround(x):
    """C's llround: to the nearest integer, halves away from zero."""
    import math
    return int(math.floor(x + 0.5)) if x >= 0 else -int(math.floor(-x + 0.5))


class Pass:
    """One front-to-back reading of the files, decoding the fields `want`
    (field numbers).  first: the trajectory's first StreamFile (scene and
    substrate the other files must repeat)."""

    def __init__(self, paths, first, want, fresh=None):
        self.paths, self.first = paths, first
        self.cur = 0
        self.file = fresh or StreamFile(paths[0])  # fresh: the first file, opened and not read on yet
        self.decoder = FrameDecoder(want)

    def close(self):
        self.file.close()

    def _start_file(self, i):
        self.file.close()
        self.cur = i
        self.file = StreamFile(self.paths[i], self.first)

    def next_frame(self):
        """The next Frame of the trajectory, or None after the last file's
        end record."""
        while True:
            f = self.file
            if f.ended:
                if self.cur + 1 >= len(self.paths):
                    return None
                self.decoder.next_file()
                self._start_file(self.cur + 1)
                continue
            rtype, payload = f.next_record()
            if rtype == FRAME:
                try:
                    frame = self.decoder.decode(payload, f.frames, (f.name, f.rec_record, f.rec_offset))
                except Damage as d:
                    raise f.error(d) from None
                f.frames += 1
                return frame

    def _first_from(self, t, check=None):
        """Read on to the first frame at or after t (less the slack); with
        check (the file's index, not trusted), each frame read in that file
        must be the index's entry for it, else _Lied is raised."""
        cur = self.cur
        while True:
            f, j = self.file, self.file.frames  # the entry of the frame read next
            frame = self.next_frame()
            if check is not None and frame is not None and self.cur == cur and (
                    j >= len(check) or f.rec_offset != check[j]["offset"] or frame.time != check[j]["time"]):
                raise _Lied()
            if frame is None or frame.time >= t - slack(t):
                return frame
            if self.decoder.pending_bytes >= CHUNK_BYTES:
                self.decoder.flush()  # frames passed over: decoded only for the chains

    def seek_time(self, t):
        """The first frame at or after time t (None when there is none),
        found through the index on regular files, by reading on otherwise."""
        while self.file.seekable:
            f = self.file
            index = f.ensure_index()
            times = index["time"]
            late = ~(times < t - slack(t))
            i = int(late.argmax()) if late.any() else len(index)
            if i == len(index) and self.cur + 1 < len(self.paths):
                # the whole file is before t: on to the next one
                if len(index):
                    self.decoder.last_time = self.decoder.prev_file_last_time = float(times[-1])
                self.decoder.break_chains()
                self._start_file(self.cur + 1)
                continue
            if i == len(index):
                break  # past the end: reading on gives what is left (nothing) and the end
            k = i
            while k > 0 and not index[k]["flags"] & FRAME_KEY:
                k -= 1
            if not f.index_trusted:
                # an index read from the file may be stale or lie: check the
                # entries relied on (as gf_reader_seek_time), rebuild from the
                # records if one does
                good = (f.entry_valid(index[k]) and f.entry_valid(index[i]) and
                        (k < i or i == 0 or (f.entry_valid(index[i - 1]) and f.span_valid(index[i - 1], index[i]))))
                f.fp.seek(f.offset)
                if not good:
                    f.rebuild_index()
                    continue
            # Reading on is right when the target is ahead and no key frame
            # lies between here and it (the decoding state is then what it needs).
            forward = index[i]["offset"] >= f.offset and index[k]["offset"] < f.offset
            if not forward:
                f.seek_to(index[k], k)
                self.decoder.restart()
            if f.index_trusted:
                return self._first_from(t)
            try:
                return self._first_from(t, index)
            except _Lied:
                self.decoder.flush()  # the frames read through are dropped, their chains decoded
                f.rebuild_index()  # they are not what it lists
        return self._first_from(t)


class _Lied(Exception):
    """An index read from a file does not list the frames read through."""


def window(paths, first, want, t_from=None, t_to=None, every=1, chunk=CHUNK_FRAMES, fresh=None):
    """Frames of the window [t_from, t_to] (either may be None), every
    every-th of them from the first; a generator.  Frames are decoded
    `chunk` at a time (or CHUNK_BYTES of inflated blocks), and when damage
    is met the frames before it are given, then the FormatError raised."""
    p = Pass(paths, first, want, fresh)
    batch = []
    try:
        seen = 0
        try:
            naming = Naming(first.scene)
            frame = p.seek_time(naming.seek_time(t_from)) if t_from is not None else p.next_frame()
            while frame is not None and t_from is not None and naming.before(frame, t_from):
                frame = p.next_frame()
            while frame is not None:
                if t_to is not None and naming.after(frame, t_to):
                    break
                if seen % every == 0:
                    batch.append(frame)
                seen += 1
                if len(batch) >= chunk or p.decoder.pending_bytes >= CHUNK_BYTES:
                    p.decoder.flush()
                    yield from batch
                    batch = []
                frame = p.next_frame()
        except FormatError:
            p.decoder.flush()
            yield from batch
            raise
        p.decoder.flush()
        yield from batch
        if frame is not None:
            # past the window: the rest is checked, not decoded
            p.decoder.want = frozenset()
            p.decoder.break_chains()
            while p.next_frame() is not None:
                pass
    finally:
        p.close()
