"""The scene record's text: `key = value` parameters and history lines.

Parsed as gframe(5) and the C reader's gf_scene_from_text do: lines split at
'\\n', trimmed of the C locale's white space; blank lines and lines starting
with '#' ignored; 'history: ...' lines kept in order; every other line must
be `key = value` with a key of [A-Za-z0-9_.-]+, where '_' and '-' are the
same character ('-' is stored), the last value of a repeated key winning in
the place of its first appearance.  Values are text; Scene.float() reads
one as a number.
"""
import re

from .errors import Damage

_SPACE = " \t\n\v\f\r"  # C's isspace() in the C locale: nothing more
_KEY = re.compile(r"[A-Za-z0-9_.-]+\Z")


def canonical_key(key):
    """The stored spelling of a key: '_' written as '-'."""
    return key.replace("_", "-")


class Scene(dict):
    """The parameters that produced a stream: a dict of str -> str in the
    order the producer declared them.  Keys are looked up in either
    spelling ('key_interval' finds 'key-interval')."""

    def __getitem__(self, key):
        return dict.__getitem__(self, canonical_key(key))

    def __contains__(self, key):
        return dict.__contains__(self, canonical_key(key))

    def get(self, key, default=None):
        return dict.get(self, canonical_key(key), default)

    def float(self, key, default=None):
        """The value of key as a float; default when the key is absent
        (KeyError when absent and no default is given).  ValueError when the
        value is not a finite number, as the C tools refuse it."""
        value = self.get(key)
        if value is None:
            if default is None:
                raise KeyError(key)
            return default
        try:
            # Python's float() also takes '1_000'; strtod(), and so the C tools, do not
            number = float(value.strip(_SPACE)) if "_" not in value else None
        except ValueError:
            number = None
        if number is None:
            raise ValueError("scene parameter %s = %r is not a number" % (key, value))
        if number != number or number in (float("inf"), float("-inf")):
            raise ValueError("scene parameter %s = %r is not a finite number" % (key, value))
        return number


def parse_scene_text(text):
    """(Scene, history lines) from the scene text (bytes); Damage for a line
    that is neither blank, a comment, a history line nor `key = value`."""
    scene, history = Scene(), []
    for raw in text.split(b"\n"):
        if b"\0" in raw:
            raise Damage("format", "scene text")
        line = raw.decode("utf-8", "surrogateescape").strip(_SPACE)
        if not line or line.startswith("#"):
            continue
        if line.startswith("history:"):
            history.append(line[8:].lstrip(_SPACE))
            continue
        key, eq, value = line.partition("=")
        key, value = key.strip(_SPACE), value.strip(_SPACE)
        if not eq or not _KEY.match(key) or "\r" in value:
            raise Damage("format", "scene text")
        dict.__setitem__(scene, canonical_key(key), value)
    return scene, history


def first_difference(a, b, skip=()):
    """The first key whose value differs between two scenes (a's keys in
    order, then b's), or None when they hold the same parameters; the key
    the C reader names when files do not belong together.  Keys in skip are
    not compared."""
    for key, value in a.items():
        if key not in skip and dict.get(b, key) != value:
            return key
    for key in b:
        if key not in skip and not dict.__contains__(a, key):
            return key
    return None


# an extended run's continuation records a longer time (gframe(5)): files
# whose scenes differ only in it are one trajectory, as for the C reader
RUN_LENGTH = ("time",)
