# PRESET=smoke: the whole pipeline in seconds, for make check: a 4 cm box,
# 2 realisations of 0.3 s.  The numbers mean nothing; the plumbing is tested.
L := 4
N_SCATTERERS := 256
PHIS := 0.07 0.10 0.14 0.17 0.21
NS := 10 15 20 25 30
AMPLITUDES := 0.024 0.05
GAMMAS := 3.5 7.2
ENS := 0.36 0.66 1.0
REALISATIONS := 1 2
TRANSIENT := 0.05
TIME := 0.3
EVERY := 0.01
MSD_MAX_LAG := 0.1
FIT_FROM := 0.03
FIT_TO := 0.1
# the checks of the Einstein law: the plumbing only
LONG_TIME := 0.6
LONG_SETS := 1:0.36:1
LONG_REALISATIONS := 11 12
BIG_L := 5.66
BIG_N_SCATTERERS := 512
BIG_NS := 20 30 40 50 60
BIG_SETS := 1:0.36:1
BIG_REALISATIONS := 21 22
LONG_MSD_MAX_LAG := 0.3
VACF_MAX_LAG := 0.1
EINSTEIN_FITS := 0.03:0.1 0.1:0.3
TAIL_RANGES := 0.5:1.5:1.5:3.5 0.3:1.2:1.2:3
# the rolling-resistance scan (make roll-scan)
ROLL_SCAN := 0 0.3
