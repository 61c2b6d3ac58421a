"""How fast the Python reader (python/granular) loads a trajectory into numpy.

    python3 bench/python_read.py GFRAME READSPEED STREAM [REPEATS]

Timed in one run, best of REPEATS wall-clock times (best of 3 for the text
route, which is slow), on the same stream:
  granular, positions       stack('pos'): a (T, N, 3) array, nothing else inflated
  granular, all fields      one pass over the frames, then numpy.stack of pos, vel
                            and omega: three (T, N, 3) arrays
  gframe dump | loadtxt     the text route: gframe dump (--fields pos) read by
                            numpy.loadtxt into the same arrays
  gframe dump > /dev/null   the C reader and the text formatting alone
  libgframe                 bench/readspeed: the C reader decoding every frame
                            into memory (all fields; positions only)
Ratios are to libgframe's time for the same fields.  The arrays of the two
routes are compared first (equal, bit for bit: dump prints %.17g), so the
timings are of the same work.
"""
import os
import re
import subprocess
import sys
import time

import numpy as np

import granular


def best(repeats, run):
    """(best wall seconds, result of the last call)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - t0)
    return min(times), result


def loadtxt(gframe, stream, fields):
    """(positions or all fields as (T, N, 3) arrays) via gframe dump | numpy.loadtxt."""
    opts = ["--fields", "pos"] if fields == ["pos"] else []
    p = subprocess.Popen([gframe, "dump", *opts, stream], stdout=subprocess.PIPE)
    rows = np.loadtxt(p.stdout, comments="#")
    if p.wait() != 0:
        sys.exit("python_read.py: gframe dump failed")
    n = int(rows[:, 1].max()) + 1
    rows = rows.reshape(-1, n, rows.shape[1])
    return [rows[:, :, 2 + 3 * k:5 + 3 * k] for k in range(len(fields))]


def main():
    gframe, readspeed, stream = sys.argv[1:4]
    repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    t = granular.open(stream)
    fields = list(t[0].fields)
    print("stream: %s, %d frames of %d grains, %.1f MB; fields %s" % (
        os.path.basename(stream), len(t), t[0].n, os.path.getsize(stream) / 1e6, ",".join(fields)))
    c_run = subprocess.run([readspeed, stream, str(repeats)], stdout=subprocess.PIPE, check=True).stdout.decode()
    c_all = float(re.search(r"all fields decoded: +([0-9.]+) s", c_run).group(1))
    c_pos = float(re.search(r"positions only: +([0-9.]+) s", c_run).group(1))
    py_pos, pos = best(repeats, lambda: t.stack("pos")[1])
    def all_fields():
        frames = list(t)
        return [np.stack([f[k] for f in frames]) for k in fields]
    py_all, every = best(repeats, all_fields)
    txt_pos, (pos_txt,) = best(3, lambda: loadtxt(gframe, stream, ["pos"]))
    txt_all, every_txt = best(3, lambda: loadtxt(gframe, stream, fields))
    if not np.array_equal(pos, pos_txt) or not all(np.array_equal(a, b) for a, b in zip(every, every_txt)):
        sys.exit("python_read.py: the two routes give different arrays")
    with open(os.devnull, "wb") as null:
        dump_only, _ = best(3, lambda: subprocess.run([gframe, "dump", stream], stdout=null, check=True))
    print("%-34s %8s %10s" % ("", "seconds", "x libgframe"))
    for name, secs, ref in (("libgframe, positions (readspeed)", c_pos, c_pos),
                            ("granular, positions", py_pos, c_pos),
                            ("gframe dump --fields pos | loadtxt", txt_pos, c_pos),
                            ("libgframe, all fields (readspeed)", c_all, c_all),
                            ("granular, all fields", py_all, c_all),
                            ("gframe dump | loadtxt", txt_all, c_all),
                            ("gframe dump > /dev/null", dump_only, c_all)):
        print("%-34s %8.3f %10.1f" % (name, secs, secs / ref))
    print("(granular is %.0fx faster than the text route for positions, %.0fx for all fields)"
          % (txt_pos / py_pos, txt_all / py_all))


if __name__ == "__main__":
    main()
