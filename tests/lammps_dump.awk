# lammps_dump.awk -- write a small LAMMPS dump custom text for the tests, in
# the exact layout LAMMPS writes (checked against Debian's lmp, 29 Sep 2021:
# item lines, box bounds as %.16e pairs, one line per atom in the order of
# the ATOMS line), with numbers printed %.10g instead of LAMMPS's default %g
# so that every value is exact (all are multiples of 1/256 or 1/64).
#
#   awk -v cols="id type xu yu zu" [-v F=60] [-v bounds="pp pp ff"] [-v Ly=8] \
#       -f tests/lammps_dump.awk > dump.lammpstrj
#
# cols: the ATOMS line's names, any of id type x y z xu yu zu ix iy iz vx vy
# vz omegax omegay omegaz radius diameter.  16 atoms, ids 7, 10, ..., 52
# written in another order every frame; F frames (default 60) every 100
# steps from step 1000; box [-4, 4) in x and y (Ly: another y side), z
# [0, 1], boundaries `bounds' (default "pp pp ff").  Each atom walks by up
# to 0.5 cm a frame (less than L/2), so it crosses the box now and then:
# x y z are wrapped, xu yu zu unwrapped, ix iy iz the image flags.
BEGIN {
    if (F == "") F = 60
    if (bounds == "") bounds = "pp pp ff"
    if (Ly == "") Ly = 8
    srand(27)
    N = 16; L = 8; lo = -4
    nc = split(cols, c, " ")
    for (i = 0; i < N; i++) {
        X[i] = lo + (i % 4 + 0.5) * 2; Y[i] = lo + (int(i / 4) + 0.5) * Ly / 4; Z[i] = 0.5
    }
    for (f = 0; f < F; f++) {
        printf "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX BOUNDS %s\n", 1000 + 100 * f, N, bounds
        printf "%.16e %.16e\n%.16e %.16e\n%.16e %.16e\n", lo, lo + L, lo, lo + Ly, 0, 1
        printf "ITEM: ATOMS %s\n", cols
        for (k = 0; k < N; k++) {
            i = (5 * k + f) % N
            v["id"] = 7 + 3 * i; v["type"] = 1
            v["xu"] = X[i]; v["yu"] = Y[i]; v["zu"] = Z[i]
            v["ix"] = int((X[i] - lo) / L + 1000) - 1000; v["iy"] = int((Y[i] - lo) / Ly + 1000) - 1000; v["iz"] = 0
            v["x"] = X[i] - v["ix"] * L; v["y"] = Y[i] - v["iy"] * Ly; v["z"] = Z[i]
            v["vx"] = int(rand() * 1024 - 512) / 64; v["vy"] = int(rand() * 1024 - 512) / 64; v["vz"] = 0
            v["omegax"] = int(rand() * 256) / 64; v["omegay"] = int(rand() * 256) / 64; v["omegaz"] = int(rand() * 256 - 128) / 64
            v["radius"] = 0.21875; v["diameter"] = 0.4375
            line = ""
            for (j = 1; j <= nc; j++) line = line (j > 1 ? " " : "") sprintf("%.10g", v[c[j]])
            print line
        }
        for (i = 0; i < N; i++) {
            X[i] += int(rand() * 257 - 128) / 256; Y[i] += int(rand() * 257 - 128) / 256
        }
    }
}
