#!/usr/bin/env bash
# rdf_mdanalysis.sh -- rdf against an implementation outside the project:
# MDAnalysis' InterRDF (Debian python3-mdanalysis) on the same positions of
# a real gransim trajectory, exported with gframe dump.  TAP, for
# make check-long:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/long/rdf_mdanalysis.sh
#
# How the two are made to see the same thing (rdf(1), "COMPARISON WITH
# MDANALYSIS"):
#  - InterRDF is 3D: the positions get z = 0 and the box [L, L, 64 L], so
#    every distance is the horizontal one; both groups are all the grains,
#    exclusion_block=(1, 1) drops the self pairs, so its count is of
#    ordered pairs, as rdf's pairs column;
#  - nbins and range=(0, rcut) from rdf's "# bins:" and "# rmax-cm:": numpy
#    builds the edges k rcut / nbins that rdf uses;
#  - MDAnalysis keeps coordinates in single precision and takes their
#    differences in single precision too (float - float in its C code), so
#    the positions are put on a grid where nothing rounds: the stream is
#    re-encoded with the quant encoding and a quantum of 2^-17 cm, and
#    positions stay within 128 cm, so every position and every difference
#    of two is a float with at most 24 significant bits; L = 16 is a power
#    of 2, so both take the minimum image exactly, and the squared
#    distances are the same doubles.
# Then the counts must agree exactly, bin for bin, and g after the 3D shell
# volume is turned into the 2D annulus area:
#   g_k = rdf_k * 4 (r_{k+1}^3 - r_k^3) / (3 Lz (r_{k+1}^2 - r_k^2)).
# Two searches are compared: rmax = L/2 (MDAnalysis brute force, rdf all
# pairs) and rmax = 5 sigma (MDAnalysis' grid search, rdf's cell list).

. "$(dirname "$0")/../tap.bash"
tap_bin
for t in rdf gframe gransim mksubstrate; do
    if [ ! -x "$BIN/$t" ]; then
        echo "Bail out! no $BIN/$t: build it with make, or set GRANULAR_BIN"
        exit 1
    fi
done
py=
for p in python3 /usr/bin/python3; do
    if "$p" -c 'import MDAnalysis' 2>/dev/null; then py=$p; break; fi
done
if [ -z "$py" ]; then
    echo "1..0 # SKIP MDAnalysis is not installed (apt-get install python3-mdanalysis)"
    exit 0
fi

tap_tmp rdf_mdanalysis

key() { awk -v k="# $1:" 'index($0, k) == 1 { print substr($0, length(k) + 2); exit }' "$2"; }

# The paper's scene (L 16, phi 0.15: 253 grains, Gamma 3.5, e_n 0.36) over
# its rough floor, 0.3 s transient then 1 s every 0.01 s: 101 frames.
"$BIN/mksubstrate" --seed 5 --quiet -o sub.gfr &&
    "$BIN/gransim" --quiet --substrate sub.gfr --seed 5 --transient 0.3 --time 1 --every 0.01 -o run.gfr &&
    "$BIN/gframe" cat --encoding quant --quantum-pos 7.62939453125e-06 -o grid.gfr run.gfr
ok $? "a gransim trajectory, its positions re-encoded on a grid of 2^-17 cm"

compare() { # STREAM DESCRIPTION RDF-OPTIONS...
    local stream=$1 desc=$2
    shift 2
    "$BIN/rdf" "$@" "$stream" >ours.txt 2>ours.err
    local s=$?
    ok $s "$desc: rdf $* runs ($(key pairs-search ours.txt); status $s)"
    [ $s -eq 0 ] || return
    "$BIN/gframe" dump --fields pos "$stream" >pos.txt || return
    "$py" - pos.txt ours.txt "$(key grains ours.txt)" "$(key L ours.txt)" "$(key rmax-cm ours.txt)" \
        "$(key bins ours.txt)" "$(key sigma ours.txt)" >py.out 2>py.err <<'EOF'
import sys, warnings
warnings.filterwarnings("ignore")
import numpy as np
import MDAnalysis as mda
from MDAnalysis.coordinates.memory import MemoryReader
from MDAnalysis.analysis.rdf import InterRDF
pos, ours, n, L, rcut, nbins, sigma = sys.argv[1:8]
n, L, rcut, nbins, sigma = int(n), float(L), float(rcut), int(nbins), float(sigma)
Lz = 64 * L
rows = np.loadtxt(pos)
xyz = rows[:, 2:5].reshape(-1, n, 3)
grid = 2.0 ** -17
print("CHECK %d %s" % (np.all(np.round(xyz / grid) * grid == xyz) and np.abs(xyz).max() < 128,
                       "the positions are multiples of 2^-17 cm below 128 cm (max |x| %.3g)" % np.abs(xyz).max()))
xyz[:, :, 2] = 0
u = mda.Universe.empty(n, trajectory=True)
u.load_new(xyz.astype(np.float32), format=MemoryReader, dimensions=[L, L, Lz, 90, 90, 90])
rdf = InterRDF(u.atoms, u.atoms, nbins=nbins, range=(0, rcut), exclusion_block=(1, 1)).run()
tab = np.loadtxt(ours, comments="#")
r, g, pairs = tab[:, 0], tab[:, 1], tab[:, 3]
count = rdf.results.count
print("CHECK %d %s" % (len(count) == len(pairs) and np.array_equal(count, pairs),
                       "InterRDF's results.count equals rdf's pairs in every one of %d bins (%d pairs in all, "
                       "%d frames)" % (nbins, pairs.sum(), rdf.n_frames)))
bad = np.nonzero(count != pairs)[0]
for k in bad[:5]:
    print("# bin %d: InterRDF %d, rdf %d" % (k, count[k], pairs[k]))
e = rdf.results.edges
g2 = rdf.results.rdf * 4 * (e[1:] ** 3 - e[:-1] ** 3) / (3 * Lz * (e[1:] ** 2 - e[:-1] ** 2))
rel = np.max(np.abs(g2 - g) / np.maximum(g, 1))
print("CHECK %d %s" % (rel < 1e-12, "its rdf, from 3D shells to 2D annuli, equals rdf's g to %.1e "
                       "(1e-12 allowed: rounding of two normalisations)" % rel))
print("CHECK %d %s" % (np.max(np.abs(rdf.results.bins - r * sigma)) < 1e-12 * rcut,
                       "its bin centres are rdf's r times sigma"))
EOF
    s=$?
    if [ $s -ne 0 ]; then
        ok 1 "$desc: the MDAnalysis script failed: $(tail -1 py.err)"
        return
    fi
    grep '^#' py.out
    while read -r word pass text; do
        [ "$word" = CHECK ] || continue
        [ "$pass" = 1 ]
        ok $? "$desc: $text"
    done <py.out
}

compare grid.gfr "rmax L/2" --bin 0.02
compare grid.gfr "rmax 5 sigma" --bin 0.05 --rmax 5

finish
