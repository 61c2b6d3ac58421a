# PRESET=quick: the same study scaled down so the whole figure set builds in
# minutes: a box of half the side (a quarter of the area: N and the
# scatterers scale with it, N = 420 phi), 2 realisations instead of 10, 1 s of
# transient and 5 s recorded instead of 10 + 40.  Statistical errors grow by
# about sqrt(4 x 5 x 8) = 13 against the paper preset, and the box is only
# 18 grain diameters wide (g(r) reaches r = 9 sigma).
L := 8
N_SCATTERERS := 1025
PHIS := 0.15 0.20 0.25 0.30 0.35
NS := 63 84 105 126 147
AMPLITUDES := 0.024 0.05
GAMMAS := 3.5 7.2
ENS := 0.36 0.66 1.0
REALISATIONS := 1 2
TRANSIENT := 1
TIME := 5
EVERY := 0.01
MSD_MAX_LAG := 2
FIT_FROM := 0.5
FIT_TO := 2
# the checks of the Einstein law, scaled the same way (presets/paper.mk)
LONG_TIME := 10
LONG_SETS := 1:0.36:1 2:1.0:1 1:0.66:5
LONG_REALISATIONS := 11 12
BIG_L := 11.31
BIG_N_SCATTERERS := 2050
BIG_NS := 126 168 210 252 294
BIG_SETS := 1:0.36:1
BIG_REALISATIONS := 21 22
LONG_MSD_MAX_LAG := 5
VACF_MAX_LAG := 2
EINSTEIN_FITS := 0.5:2 2:5
# the rolling-resistance scan (make roll-scan)
ROLL_SCAN := 0 0.03 0.3
