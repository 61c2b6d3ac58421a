# PRESET=paper: the paper's study exactly (section "Simulation").
L := 16
N_SCATTERERS := 4100
# phi = 0.15 ... 0.35: the paper's grain numbers are N = 1680 phi
PHIS := 0.15 0.20 0.25 0.30 0.35
NS := 252 336 420 504 588
# A = 0.024 and 0.05 cm at f = 60 Hz: Gamma = 3.5 and 7.2
AMPLITUDES := 0.024 0.05
GAMMAS := 3.5 7.2
ENS := 0.36 0.66 1.0
# 10 realisations, each with its own substrate and initial condition
REALISATIONS := 1 2 3 4 5 6 7 8 9 10
TRANSIENT := 10
TIME := 40
EVERY := 0.01
# analysis: MSD lags up to 20 s (half a run), D fitted over 2-8 s (well past
# the ballistic regime, whose crossover is ~0.1 s, and short of where few
# origins remain); the VACF to 20 s
MSD_MAX_LAG := 20
FIT_FROM := 2
FIT_TO := 8
# The paper's checks of the Einstein law (section "Diffusion": "sets of
# longer runs (80 s) for three different sets of parameters, and one set of
# runs for a bigger system (L = 16 sqrt 2 = 22.63 cm)").  The paper does not
# say which sets: three that span the study, as Gamma index:e_n:phi index
# (Gamma 3.5 e_n 0.36 phi 0.15, Gamma 7.2 e_n 1 phi 0.15, Gamma 3.5 e_n 0.66
# phi 0.35), 10 realisations each of their own (seeds 11-20), 10 s + 80 s.
LONG_TIME := 80
LONG_SETS := 1:0.36:1 2:1.0:1 1:0.66:5
LONG_REALISATIONS := 11 12 13 14 15 16 17 18 19 20
# The larger box: twice the area, N and the scatterers doubled to keep phi
# and phi_hs (8200 scatterers), for Gamma 3.5 e_n 0.36 phi 0.15 (seeds 21-30).
BIG_L := 22.63
BIG_N_SCATTERERS := 8200
BIG_NS := 504 672 840 1008 1176
BIG_SETS := 1:0.36:1
BIG_REALISATIONS := 21 22 23 24 25 26 27 28 29 30
# the long runs' MSD to half their length; D also fitted over later windows
LONG_MSD_MAX_LAG := 40
VACF_MAX_LAG := 20
EINSTEIN_FITS := 2:8 8:20 20:40
# the rolling-resistance scan (make roll-scan): mu_r of every surface,
# 0 to 1 on a log scale
ROLL_SCAN := 0 0.003 0.01 0.03 0.1 0.3 1
