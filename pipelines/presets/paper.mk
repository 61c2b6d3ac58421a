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
# analysis: MSD lags up to 10 s, D fitted over 2-8 s (well past the ballistic
# regime, whose crossover is ~0.1 s, and short of where few origins remain)
MSD_MAX_LAG := 10
FIT_FROM := 2
FIT_TO := 8
