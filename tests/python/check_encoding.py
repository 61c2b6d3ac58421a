"""A lossy stream against the lossless stream of the same run.

    check_encoding.py REF STREAM ENCODING

REF and STREAM come from the same gransim run (same scene and seed), REF
with --encoding f64 and STREAM with ENCODING (gransim's syntax: 'f32', or
'pos=quant,vel=f32,omega=f64').  Encoding happens only on output, so the
values written were REF's; by what gframe(5) promises, STREAM read back
must give:
  f64    REF's values exactly;
  f32    REF's values rounded to float32 (to nearest) exactly;
  quant  REF's values within q/2, with q the scene's quantum-FIELD: the
         bound of round(v/q) q, plus |v| 2^-52 for the rounding of the
         division and of the product (floating point).  The largest error
         must also reach q/4 (of 3 N T values, uniform on [-q/2, q/2]),
         which shows that q, not a finer step, was used.
Times and steps must be REF's exactly.
"""
import sys

import numpy as np

import granular
from common import FIELDS, fail


def encodings(spec):
    enc = {f: "quant" for f in FIELDS}
    for item in spec.split(","):
        if "=" in item:
            f, e = item.split("=")
            enc[f] = e
        else:
            enc = {f: item for f in FIELDS}
    return enc


def main():
    ref_path, path, spec = sys.argv[1:4]
    ref, run = granular.open(ref_path), granular.open(path)
    enc = encodings(spec)
    report = []
    for field in run[0].fields:  # those the stream holds
        t_ref, want = ref.stack(field)
        t_got, got = run.stack(field)
        if not np.array_equal(t_ref, t_got) or got.shape != want.shape:
            fail("%s: %s: times or shape differ from %s" % (path, field, ref_path))
        if enc[field] == "f64":
            if not np.array_equal(got, want):
                fail("%s: %s stored as f64 differs from the lossless run" % (path, field))
            report.append("%s f64 exact" % field)
        elif enc[field] == "f32":
            if not np.array_equal(got, want.astype(np.float32).astype(np.float64)):
                fail("%s: %s stored as f32 is not the lossless values rounded to float32" % (path, field))
            report.append("%s f32 exact as float32" % field)
        else:
            q = run.scene.float("quantum-" + field)
            err = np.abs(got - want)
            bound = q / 2 + np.abs(want) * 2.0 ** -52
            if (err > bound).any():
                i = np.unravel_index(np.argmax(err - bound), err.shape)
                fail("%s: %s quant error %r at %s beyond q/2 = %r" % (path, field, err[i], i, q / 2))
            if not err.max() >= q / 4:
                fail("%s: %s quant errors all below q/4 = %r: was q = %r used?" % (path, field, q / 4, q))
            report.append("%s quant within q/2 (largest %.3f q)" % (field, err.max() / q))
    steps_ref = [f.step for f in ref.window(fields=())]
    if [f.step for f in run.window(fields=())] != steps_ref:
        fail("%s: steps differ from %s" % (path, ref_path))
    print("# %s: %s" % (spec, "; ".join(report)))


if __name__ == "__main__":
    main()
