# model.awk -- the model of doc/model.md and gransim(1) worked out independently
# of the simulator, for the stress scripts (prepended to their awk programs).
# Call model_init() first; it reads SIGMA RHO TN G F SIGMA_HS when set with
# -v and otherwise takes the paper's values.  Units cm, g, s.

function model_init() {
    PI = atan2(0, -1)
    if (SIGMA == "") SIGMA = 0.44
    if (RHO == "") RHO = 7.8
    if (TN == "") TN = 7.1e-5
    if (G == "") G = 981
    if (F == "") F = 60
    if (SIGMA_HS == "") SIGMA_HS = 0.2
    RADIUS = SIGMA / 2
    MASS = RHO * PI * SIGMA * SIGMA * SIGMA / 6
    INERTIA = MASS * SIGMA * SIGMA / 10
    RC = (SIGMA + SIGMA_HS) / 2          # grain-scatterer contact distance
    W = 2 * PI * F
}
function absv(x) { return x < 0 ? -x : x }
function maxv(a, b) { return a > b ? a : b }
# The linear spring-dashpot of a pair type (m_eff = m/2 for two grains, m otherwise).
function kappa(meff, en) { return meff * (PI * PI + log(en) ^ 2) / (TN * TN) }
function damping(meff, en) { return -2 * meff * log(en) / TN }
# Undamped frequency w0 and damping ratio z; neither depends on m_eff.
function w0(en) { return sqrt(kappa(MASS, en) / MASS) }
function zeta(en) { return damping(MASS, en) / (2 * sqrt(kappa(MASS, en) * MASS)) }
# gransim(1): a time step past (2/w0)(sqrt(1+4z^2) - 2z) is refused.
function dt_documented(en,   z) { z = zeta(en); return 2 / w0(en) * (sqrt(1 + 4 * z * z) - 2 * z) }
# The central-difference limit (the one gransim documented until the step
# map below showed it too large): (2/w0)(sqrt(1+z^2) - z).
function dt_central(en,   z) { z = zeta(en); return 2 / w0(en) * (sqrt(1 + z * z) - z) }
# The same limit for the step of doc/model.md applied to the contact ODE
# x'' = -w0^2 x - 2 z w0 x': with the predicted velocity v* = v + a dt in the
# force, the step maps (x, v, a) linearly, and its characteristic polynomial
# at lambda = -1 is 4 - 8 z w0 dt - (w0 dt)^2, which vanishes at
# dt = (2/w0)(sqrt(1+4z^2) - 2z).  (For z = 0 both limits are 2/w0.)
function dt_step_map(en,   z) { z = zeta(en); return 2 / w0(en) * (sqrt(1 + 4 * z * z) - 2 * z) }
# Spectral radius of that step map at time step h, by power iteration: the
# geometric mean growth per step over the second half of NSTEP steps.
function step_radius(en, h,   ww, bb, x, v, a, k, x1, vs, a1, nrm, s, nstep) {
    ww = w0(en) ^ 2; bb = 2 * zeta(en) * w0(en); x = 1; v = 0.3 * w0(en); a = 0.7 * ww; s = 0; nstep = 20000
    for (k = 1; k <= nstep; k++) {
        x1 = x + v * h + a * h * h / 2; vs = v + a * h; a1 = -ww * x1 - bb * vs
        v = v + (a + a1) * h / 2; x = x1; a = a1
        nrm = sqrt(x * x + v * v / ww + a * a / (ww * ww)); x /= nrm; v /= nrm; a /= nrm
        if (k > nstep / 2) s += log(nrm)
    }
    return exp(s / (nstep / 2))
}
# The clamped law (doc/model.md, Schwager and Poeschel 2007): with beta =
# -ln(e_n)/t_n and omega = pi/t_n the overlap is (v0/omega) e^(-beta t)
# sin(omega t) until the force kappa xi + gamma xi' first vanishes, at
# omega t_c = pi - atan2(2 beta omega, omega^2 - beta^2); the restitution is
# the speed then over v0.
function clamped_tc(en,   b, w) { b = -log(en) / TN; w = PI / TN; return (PI - atan2(2 * b * w, w * w - b * b)) / w }
function clamped_e(en,   b, w, tc) {
    b = -log(en) / TN; w = PI / TN; tc = clamped_tc(en)
    return -exp(-b * tc) * (cos(w * tc) - b / w * sin(w * tc))
}
# The nominal e_n whose clamped restitution is e (bisection in ln e_n).
function nominal_for(e,   lo, hi, mid, i) {
    lo = log(1e-300); hi = 0
    for (i = 0; i < 200; i++) { mid = (lo + hi) / 2; if (clamped_e(exp(mid)) < e) lo = mid; else hi = mid }
    return exp((lo + hi) / 2)
}
# Largest overlap of a contact that begins at normal speed v: at most
# v/omega = v t_n/pi for every e_n (the damped envelope never exceeds it).
function overlap_bound(v) { return v * TN / PI }
# The plates: z_floor(t) = A sin(2 pi f t) with A = Gamma g/(2 pi f)^2.
function amplitude(gam) { return gam * G / (W * W) }
function zfloor(A, t) { return A * sin(W * t) }
function vfloor(A, t) { return A * W * cos(W * t) }
# Static overlap of a grain resting on a plate of restitution en.
function rest_overlap(en) { return MASS * G / kappa(MASS, en) }
# A deterministic uniform [0, 1) sequence (the same on every awk).
function lcg(   t) { LCG = (LCG * 1103515245 + 12345) % 2147483648; return LCG / 2147483648 }
