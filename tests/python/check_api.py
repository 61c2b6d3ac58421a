"""Scene, history, substrate and the small rules of the interface.

    check_api.py GFRAME STREAM

Against the C tools on STREAM (which has a substrate and a history):
  - scene: the key = value lines of `gframe info`, in order, as a dict of
    str; either spelling of a key; Scene.float() of every number gframe
    dump's header shows equals float() of that text;
  - history: the history lines of `gframe info`;
  - substrate: `gframe dump --substrate`, bit for bit, shape (nsub, 2);
  - version (1, minor);
and the rules: a missing file raises FileNotFoundError naming it; an
unknown field name, t_from after t_to and every < 1 raise ValueError;
FormatError is a ValueError; a frame's fields, n and indexing by name.
"""
import subprocess
import sys

import numpy as np

import granular
from common import fail


def info_section(text, name):
    """The indented lines under 'name:' in gframe info's output."""
    lines, inside = [], False
    for line in text.splitlines():
        if line == name + ":":
            inside = True
        elif inside and line.startswith("  "):
            lines.append(line[2:])
        elif inside:
            break
    return lines


def raises(kind, call, what):
    try:
        call()
    except kind as e:
        return e
    fail("%s: no %s" % (what, kind.__name__))


def main():
    gframe, stream = sys.argv[1], sys.argv[2]
    info = subprocess.run([gframe, "info", stream], stdout=subprocess.PIPE, check=True).stdout.decode()
    t = granular.open(stream)
    scene = [line.split(" = ", 1) for line in info_section(info, "scene")]
    if list(t.scene.items()) != [tuple(kv) for kv in scene]:
        fail("scene %r, gframe info shows %r" % (list(t.scene.items())[:3], scene[:3]))
    if t.history != info_section(info, "history") or not t.history:
        fail("history %r, gframe info shows %r" % (t.history, info_section(info, "history")))
    for key, value in t.scene.items():
        try:
            number = float(value)
        except ValueError:
            continue
        if t.scene.float(key) != number:
            fail("scene.float(%r) = %r, the text says %r" % (key, t.scene.float(key), value))
    if t.scene["key_interval"] != t.scene["key-interval"] or "quantum_pos" not in t.scene:
        fail("keys in the other spelling ('_' for '-') are not found")
    raises(KeyError, lambda: t.scene.float("no-such-key"), "scene.float of a missing key")
    if t.scene.float("no-such-key", 2.5) != 2.5:
        fail("scene.float's default")
    raises(ValueError, lambda: t.scene.float("friction"), "scene.float of a word")
    dump = subprocess.run([gframe, "dump", "--substrate", stream], stdout=subprocess.PIPE, check=True).stdout.decode()
    rows = [[float(w) for w in line.split()[1:]] for line in dump.splitlines() if not line.startswith("#")]
    if t.substrate.shape != (len(rows), 2) or not np.array_equal(t.substrate, np.array(rows)):
        fail("substrate %s differs from gframe dump --substrate (%d rows)" % (t.substrate.shape, len(rows)))
    if t.version[0] != 1:
        fail("version %r" % (t.version,))
    e = raises(FileNotFoundError, lambda: granular.open(stream + ".missing"), "a missing file")
    if stream + ".missing" not in str(e):
        fail("the error for a missing file does not name it: %s" % e)
    raises(ValueError, lambda: granular.open(stream, fields="pos,speed"), "an unknown field")
    raises(ValueError, lambda: t.window(2, 1), "t_from after t_to")
    raises(ValueError, lambda: t.window(every=0), "every 0")
    raises(ValueError, lambda: t.stack("speed"), "stack of an unknown field")
    if not issubclass(granular.FormatError, ValueError):
        fail("FormatError is not a ValueError")
    f = granular.open(stream, fields=["vel"])[3]
    if f.fields != ("vel",) or f.pos is not None or f["vel"] is not f.vel or f.n != f.vel.shape[0]:
        fail("frame %r: fields, n or indexing by name" % f)
    raises(KeyError, lambda: f["speed"], "frame['speed']")
    print("# scene (%d keys), history, substrate (%d centres), version, and the interface's rules"
          % (len(t.scene), len(t.substrate)))


if __name__ == "__main__":
    main()
