/* physics_collision.c -- single contacts of the simulator against values
 * computed independently of it.
 *
 * The contact law is the clamped linear spring-dashpot of doc/model.md,
 * F_n = max(0, kappa xi + gamma xi_dot).  Because of the clamp the
 * restitution really produced is not the nominal e_n; the reference here is
 * the ODE m_eff xi'' = -max(0, kappa xi + gamma xi') (+ m_eff g for a grain
 * on the floor under gravity) integrated with GSL's rk8pd at 1e-12, with
 * kappa and gamma computed here from doc/model.md's formulas (not taken from
 * gs_model_derive).  The analytic gs_clamped_restitution() is checked
 * against the same ODE.
 *
 * What the integrator can give: velocity Verlet with a velocity predictor is
 * second order for a smooth force, but the dashpot force jumps from 0 to
 * gamma v0 when a contact with e_n < 1 begins.  The trapezoid velocity update
 * over the step that holds the jump makes an error a+ (dt/2 - s) in the
 * relative velocity, s the part of the step after the jump: a first-order,
 * phase-dependent error (zero when the contact begins exactly mid-step).  In
 * relative-velocity units (divided by v0) a+ = G v0 / t_n, G = -2 ln e_n, so
 * |delta e| <= G/2 * dt/t_n + O(dt^2).  The convergence tests therefore place
 * the start of the contact mid-step (phase 1/2), where the error is second
 * order, and a separate test scans the phase and checks the first-order
 * bound.  With e_n = 1 the force is continuous (kappa xi) and the error is
 * second order at any phase; head-on, with t_n/dt an integer, the contact
 * also ends at the phase of the step it began at, and the trapezoid errors
 * at the two kinks of the force (start and end) nearly cancel, which is why
 * the e_n = 1 errors below are tiny (oblique contacts do not cancel: see
 * physics_conservation.c).
 *
 * Test 3 (oblique impact, sliding throughout): while v_t does not vanish the
 * friction force is -mu |F_n| t at every force evaluation and the trapezoid
 * update is linear in the force, so J_t = mu J_n and dw = (-R n) x J_t / I
 * hold to rounding, whatever dt. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_model.h"
#include "gs_sim.h"
#include "sim_fixture.h"
#include "tap.h"

#define TN 7.1e-5
#define SIGMA 0.44
#define RHO 7.8

/* ---- the reference: the clamped ODE in units of t_n and v0 t_n ----
 * x = xi / (v0 t_n), tau = t / t_n:  x'' = -max(0, K x + G x') + a,
 * K = kappa t_n^2 / m_eff = pi^2 + ln^2 e_n, G = gamma t_n / m_eff = -2 ln e_n,
 * a = g t_n / v0 for a grain pressed on the floor by gravity (0 otherwise).
 * x(0) = 0, x'(0) = 1. */
typedef struct {
    double K, G, a;
} ode_par;

static int ode_rhs(double t, const double y[], double f[], void *p)
{
    (void)t;
    const ode_par *q = p;
    double F = q->K * y[0] + q->G * y[1];
    f[0] = y[1];
    f[1] = -(F > 0 ? F : 0) + q->a;
    return GSL_SUCCESS;
}

/* Integrate from (t0, y0) to t1 into y1. */
static void ode_advance(const ode_par *q, double t0, const double y0[2], double t1, double y1[2])
{
    gsl_odeiv2_system sys = {ode_rhs, NULL, 2, (void *)q};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, 1e-12, 1e-12);
    double t = t0;
    y1[0] = y0[0], y1[1] = y0[1];
    if (t1 > t0) gsl_odeiv2_driver_apply(d, &t, t1, y1);
    gsl_odeiv2_driver_free(d);
}

typedef struct {
    double e;       /* -x' when x returns to 0 */
    double t_force; /* first time the (unclamped) force K x + G x' reaches 0 */
    double t_end;   /* time x returns to 0 */
} ode_result;

/* The event functions: g(y) crosses from > 0 to <= 0. */
static double ev_force(const ode_par *q, const double y[2]) { return q->K * y[0] + q->G * y[1]; }
static double ev_overlap(const ode_par *q, const double y[2]) { (void)q; return y[0]; }

/* Integrate in chunks of 1/512 from (t, y) until ev changes sign, then bisect
 * the crossing to 1e-14 (in units of t_n); returns the time, y at it. */
static double ode_until(const ode_par *q, double (*ev)(const ode_par *, const double *), double t, double y[2])
{
    const double h = 1.0 / 512;
    double yn[2];
    for (;;) {
        ode_advance(q, t, y, t + h, yn);
        if (ev(q, yn) <= 0) break;
        t += h;
        y[0] = yn[0], y[1] = yn[1];
        if (t > 100) return NAN;
    }
    double lo = 0, hi = h;
    while (hi - lo > 1e-14) {
        double mid = (lo + hi) / 2;
        ode_advance(q, t, y, t + mid, yn);
        if (ev(q, yn) > 0) lo = mid;
        else hi = mid;
    }
    ode_advance(q, t, y, t + hi, yn);
    y[0] = yn[0], y[1] = yn[1];
    return t + hi;
}

/* The clamped contact for nominal e_n, with gravity term a (see above). */
static ode_result ode_contact(double en, double a)
{
    double le = log(en);
    ode_par q = {GS_PI * GS_PI + le * le, -2 * le, a};
    double y[2] = {0, 1}, t = 0;
    ode_result r;
    /* the force starts at G > 0 (e_n < 1) or rises from 0 like K tau: step off
     * the start before looking for its zero */
    ode_advance(&q, 0, y, 1e-6, y);
    t = 1e-6;
    r.t_force = ode_until(&q, ev_force, t, y);
    r.t_end = ode_until(&q, ev_overlap, r.t_force, y);
    r.e = -y[1];
    return r;
}

/* ---- the simulator ---- */

static void model_defaults(gs_model *m)
{
    memset(m, 0, sizeof *m);
    m->L = 4;
    m->sigma = SIGMA;
    m->density = RHO;
    m->gap = 10;
    m->freq = 60;
    m->amplitude = 0;
    m->gravity = 0;
    m->tn = TN;
    m->dt = TN / 100;
    for (int k = 0; k < GS_NTYPES; k++) m->en[k] = 1, m->mu[k] = 0;
    m->sigma_hs = 0.2;
    m->friction = GS_FRICTION_CAPPED;
}

/* Allocate state for n grains (zeroed); model must be filled. */
static int sim_start(gs_sim *s)
{
    if (gs_sim_init(s)) return -1;
    return gs_sim_prime(s);
}

typedef struct {
    double e;           /* restitution produced */
    long overlap_steps; /* steps with xi > 0 (from positions) */
    long force_steps;   /* steps with a nonzero contact force */
    uint64_t counted;   /* the simulator's contact-step counter */
    double t_first;     /* time of the first step with overlap */
    int rc;
} sim_result;

/* Head-on collision of two grains at mid-height, gravity off, relative speed
 * v along x.  The gap closes at time (nfree + phase) dt: the free flight is
 * exact (a = 0), so the contact begins at that phase of a step. */
static sim_result head_on(double en, double dt_per_tn, double v, int nfree, double phase)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.dt = TN / dt_per_tn;
    s.m.en[GS_SPHERE] = en;
    sim_alloc(&s, 2);
    double gap0 = v * (nfree + phase) * s.m.dt;
    double c = s.m.L / 2, half = (SIGMA + gap0) / 2;
    double *x = s.s.b[0].pos, *u = s.s.b[0].vel, *x1 = s.s.b[1].pos, *u1 = s.s.b[1].vel;
    x[0] = c - half, x[1] = c, x[2] = 5;
    x1[0] = c + half, x1[1] = c, x1[2] = 5;
    u[0] = v / 2, u1[0] = -v / 2;
    sim_result r = {0};
    r.rc = sim_start(&s);
    int in = 0, was = 0;
    for (long k = 0; k < 100000 && !r.rc; k++) {
        r.rc = gs_sim_step(&s);
        double d = x1[0] - x[0];
        in = d < SIGMA;
        if (in) {
            if (!r.overlap_steps) r.t_first = (double)s.s.step * s.m.dt;
            r.overlap_steps++;
        }
        if (s.s.b[0].acc[0] != 0) r.force_steps++;
        if (was && !in) break;
        was = was || in;
    }
    r.e = (u1[0] - u[0]) / v;
    r.counted = s.c.contacts[GS_SPHERE];
    sim_release(&s);
    return r;
}


/* ---- 1. head-on grain-grain collisions ---- */

/* The contact constants as doc/model.md states them, computed here. */
static void check_constants(void)
{
    gs_model m;
    model_defaults(&m);
    m.en[GS_SPHERE] = 0.36, m.en[GS_FLOOR] = 0.878;
    gs_model_derive(&m);
    double mass = RHO * GS_PI * SIGMA * SIGMA * SIGMA / 6, worst = 0;
    for (int k = 0; k < GS_NTYPES; k++) {
        double me = k == GS_SPHERE ? mass / 2 : mass, le = log(m.en[k]);
        double kap = me * (GS_PI * GS_PI + le * le) / (TN * TN), gam = -2 * me * le / TN;
        worst = fmax(worst, fabs(m.kappa[k] / kap - 1));
        worst = fmax(worst, fabs(m.gamma[k] - gam) / kap * TN); /* gamma may be 0: relative to kappa t_n */
        worst = fmax(worst, fabs(m.meff[k] / me - 1));
    }
    /* a few roundings in each formula: 1e-14 is 45 ulps */
    ok(worst < 1e-14 && fabs(m.mass / mass - 1) < 1e-14 && fabs(m.inertia / (mass * SIGMA * SIGMA / 10) - 1) < 1e-14,
       "gs_model_derive: m, I, m_eff, kappa, gamma are doc/model.md's formulas (worst relative difference %.1e)", worst);
}

static void test_head_on(void)
{
    const double ens[3] = {0.36, 0.66, 1.0};
    const double per[4] = {25, 50, 100, 200};
    const double v = 20; /* cm/s, a typical impact speed in the paper's gas */
    for (int ie = 0; ie < 3; ie++) {
        double en = ens[ie];
        ode_result o = ode_contact(en, 0);
        double ea, ta;
        gs_clamped_restitution(TN, en, &ea, &ta);
        diag("e_n %.2f: clamped ODE: e = %.15f, force vanishes at %.15f t_n, overlap ends at %.15f t_n", en, o.e,
             o.t_force, o.t_end);
        /* The ODE is solved to 1e-12 per unit time and its events bisected
         * to 1e-14: 1e-10 leaves room for both and for the formula's rounding. */
        ok(fabs(ea - o.e) < 1e-10 && fabs(ta / TN - o.t_force) < 1e-10,
           "e_n %.2f: gs_clamped_restitution e = %.15f, duration %.15f t_n = the ODE's (differences %.1e, %.1e; tol "
           "1e-10)",
           en, ea, ta / TN, ea - o.e, ta / TN - o.t_force);
        double err[4];
        int durations_ok = 1, counter_ok = 1, rc_ok = 1;
        for (int k = 0; k < 4; k++) {
            /* 20 steps of free flight first; the contact begins mid-step */
            sim_result r = head_on(en, per[k], v, 20, 0.5);
            err[k] = r.e - o.e;
            double dt = 1 / per[k]; /* in t_n */
            /* Durations.  The overlap lasts from the first overlap to the
             * return of xi to 0 (t_end); the simulator's positions at the
             * steps k dt inside that interval overlap, so the count times dt
             * is within dt of t_end (one step lost or gained at each end),
             * plus the O(dt^2) shift of the ends: 2 dt.  Likewise the steps
             * with a nonzero force span the interval to t_force. */
            double tov = r.overlap_steps * dt, tfo = r.force_steps * dt;
            if (fabs(tov - o.t_end) > 2 * dt || fabs(tfo - o.t_force) > 2 * dt) durations_ok = 0;
            if (r.counted != (uint64_t)r.overlap_steps) counter_ok = 0;
            if (r.rc) rc_ok = 0;
            diag("  dt = t_n/%-3.0f e = %.12f, error %+.3e; overlap %3ld steps = %.4f t_n (ODE %.4f), force %3ld "
                 "steps = %.4f t_n (ODE %.4f)",
                 per[k], r.e, err[k], r.overlap_steps, tov, o.t_end, r.force_steps, tfo, o.t_force);
        }
        ok(rc_ok, "e_n %.2f: the runs finish without a failure", en);
        ok(durations_ok, "e_n %.2f: steps with overlap x dt = overlap time of the ODE, steps with force x dt = "
                         "time until the clamped force vanishes, within 2 dt at every dt",
           en);
        ok(counter_ok, "e_n %.2f: the simulator's contact-step counter equals the steps with overlap", en);
        /* Second order: from t_n/25 to t_n/200 the error falls by 8^2 = 64;
         * first order would give 8.  The coefficient is not quite constant
         * (the clamped force ends with a kink, at a phase of the step that
         * changes with dt, and the trapezoid error there is between 0 and
         * 1/8 of (jump in dF/dt) dt^2), so assert a ratio above 16 over the
         * range, and at every dt |error| < 4 (dt/t_n)^2: the runs give
         * |error| = C (dt/t_n)^2 with C = 1.3 ... 2.1 for e_n < 1. */
        int scaled = 1;
        for (int k = 0; k < 4; k++) scaled &= fabs(err[k]) < 4 / (per[k] * per[k]);
        ok(scaled && fabs(err[3]) < fabs(err[0]) / 16,
           "e_n %.2f: restitution error falls at second order (t_n/25 -> t_n/200: %.2e -> %.2e, ratio %.0f > 16; "
           "|error| < 4 (dt/t_n)^2 at every dt)",
           en, fabs(err[0]), fabs(err[3]), fabs(err[0] / err[3]));
        ok(fabs(err[2]) < 4e-4, "e_n %.2f: at dt = t_n/100, mid-step start: e = %.6f vs exact %.6f (|error| %.1e < "
                                "4e-4)",
           en, o.e + err[2], o.e, fabs(err[2]));
    }
}

/* The phase of the start of the contact within a step: for e_n < 1 the
 * force jumps there, and the velocity Verlet update makes the first-order
 * error estimated in the file's preamble.  The incoming relative velocity is
 * off by up to (G/2)(dt/t_n) v0 after the first step of contact and the rest
 * of the (linear) contact multiplies that by e: |delta e| <= e (G/2) dt/t_n,
 * plus the O(dt^2) part seen at phase 1/2. */
static void test_phase(void)
{
    const double ens[3] = {0.36, 0.66, 1.0};
    for (int ie = 0; ie < 3; ie++) {
        double en = ens[ie], G = -2 * log(en);
        ode_result o = ode_contact(en, 0);
        const int np = 32;
        double lo = 1, hi = -1, mean = 0;
        for (int k = 0; k < np; k++) {
            sim_result r = head_on(en, 100, 20, 20, (k + 0.5) / np);
            double d = r.e - o.e;
            lo = fmin(lo, d), hi = fmax(hi, d), mean += d / np;
        }
        double mid = head_on(en, 100, 20, 20, 0.5).e - o.e;
        /* plus, at each end of the contact where the force has a kink (both
         * ends at e_n = 1), the trapezoid error c s (dt - s)/2 <= c dt^2/8,
         * c = omega^2 v0 the jump in dF/dt per unit mass: (pi dt/t_n)^2/8
         * of v0 per kink */
        double kink = GS_PI * GS_PI / (100.0 * 100.0) / 8;
        double bound = o.e * G / 2 / 100 + 2 * fabs(mid) + 2 * kink;
        diag("e_n %.2f, dt = t_n/100, %d phases of the contact start: error in [%+.2e, %+.2e], mean %+.2e; "
             "first-order bound e G/2 dt/t_n = %.2e",
             en, np, lo, hi, mean, o.e * G / 200);
        ok(hi <= bound && -lo <= bound,
           "e_n %.2f: restitution error over all start phases within e (G/2) dt/t_n + 2|mid-step error| + 2 kinks = "
           "%.2e (worst %.2e)",
           en,
           bound, fmax(hi, -lo));
    }
}

/* ---- 2. a grain on a still plate, or on a scatterer ---- */

enum { T_FLOOR, T_CEILING, T_SCAT };

typedef struct {
    double e;             /* normal restitution produced */
    double dv[3], dw[3];  /* velocity and spin changes */
    double v0[3], w0[3];  /* before */
    double slip0[3], slip1[3]; /* contact-point velocity before and after */
    int rc;
} impact;

/* One grain hits target at normal speed vin (tangential velocity vt[2],
 * spin w[3]), contact beginning mid-step after nfree steps of free flight
 * under gravity g (the free flight is an exact parabola in velocity
 * Verlet).  After the contact, the normal speed at the contact surface is
 * recovered exactly from the parabola: v_out^2 = v_z^2 + 2 g (z - z_s). */
static impact plate_impact_law(int target, double en, double mu, double g, double vin, const double vt[2],
                               const double w[3], double dt_per_tn, int plate_friction)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.plate_friction = plate_friction;
    s.m.dt = TN / dt_per_tn;
    s.m.gravity = g;
    s.m.gap = 2;
    int type = target == T_FLOOR ? GS_FLOOR : target == T_CEILING ? GS_CEILING : GS_SCATTERER;
    s.m.en[type] = en;
    s.m.mu[type] = mu;
    sim_alloc(&s, 1);
    double R = SIGMA / 2, c = s.m.L / 2;
    if (target == T_SCAT) {
        s.s.nsub = 1;
        s.s.sub = malloc(2 * sizeof(double));
        s.s.sub[0] = c, s.s.sub[1] = c;
    }
    double zs = target == T_FLOOR ? R : target == T_CEILING ? s.m.gap - R : s.m.rc_scat;
    double sgn = target == T_CEILING ? 1 : -1;
    int nfree = 20;
    double ts = (nfree + 0.5) * s.m.dt;
    double vz0 = sgn * vin + g * ts;
    double *x = s.s.b[0].pos, *v = s.s.b[0].vel;
    x[0] = c, x[1] = c, x[2] = zs - vz0 * ts + g * ts * ts / 2;
    v[0] = vt[0], v[1] = vt[1], v[2] = vz0;
    memcpy(s.s.w[0].omega, w, 3 * sizeof(double));
    impact r = {0};
    r.rc = sim_start(&s);
    for (int k = 0; k < 3; k++) r.v0[k] = vt[k < 2 ? k : 0], r.w0[k] = w[k];
    r.v0[2] = sgn * vin;
    int was = 0;
    for (long k = 0; k < 100000 && !r.rc; k++) {
        r.rc = gs_sim_step(&s);
        double xi = target == T_CEILING ? x[2] - zs : zs - x[2];
        if (xi > 0) was = 1;
        if (was && xi <= 0 && s.s.b[0].acc[0] == 0 && s.s.b[0].acc[1] == 0) break;
    }
    double vz2 = v[2] * v[2] + 2 * g * (x[2] - zs);
    r.e = sqrt(vz2) / vin;
    /* gravity off in the oblique tests: the velocity is final */
    for (int k = 0; k < 3; k++) r.dv[k] = v[k] - r.v0[k], r.dw[k] = s.s.w[0].omega[k] - w[k];
    double n[3] = {0, 0, target == T_CEILING ? -1 : 1};
    /* the velocity the plate's friction acts on: the contact point's, v - R
     * w x n, or under the centre law the centre's, v */
    const double *wn = s.s.w[0].omega;
    double Rs = plate_friction == GS_PLATE_CENTRE && target != T_SCAT ? 0 : R;
    r.slip0[0] = vt[0] - Rs * (w[1] * n[2] - w[2] * n[1]);
    r.slip0[1] = vt[1] - Rs * (w[2] * n[0] - w[0] * n[2]);
    r.slip1[0] = v[0] - Rs * (wn[1] * n[2] - wn[2] * n[1]);
    r.slip1[1] = v[1] - Rs * (wn[2] * n[0] - wn[0] * n[2]);
    sim_release(&s);
    return r;
}

static impact plate_impact(int target, double en, double mu, double g, double vin, const double vt[2],
                           const double w[3], double dt_per_tn)
{
    return plate_impact_law(target, en, mu, g, vin, vt, w, dt_per_tn, GS_PLATE_CONTACT);
}

static void test_plates(void)
{
    const double vin = 20, none[3] = {0, 0, 0};
    const char *name[3] = {"floor", "ceiling", "scatterer"};
    struct {
        int target;
        double en, g;
    } cases[] = {{T_FLOOR, 0.878, 0},   {T_FLOOR, 0.878, GS_GRAVITY}, {T_CEILING, 0.878, 0},
                 {T_CEILING, 0.878, GS_GRAVITY}, {T_SCAT, 0.36, 0},  {T_SCAT, 0.36, GS_GRAVITY}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int t = cases[c].target;
        double g = cases[c].g;
        /* x = xi / (v_in t_n): xi'' = g - F/m pressed by gravity (floor,
         * scatterer), -g - F/m (ceiling): a = +-g t_n / v_in */
        double a = (t == T_CEILING ? -1 : 1) * g * TN / vin;
        ode_result o = ode_contact(cases[c].en, a);
        impact r100 = plate_impact(t, cases[c].en, 0, g, vin, none, none, 100);
        impact r200 = plate_impact(t, cases[c].en, 0, g, vin, none, none, 200);
        double e1 = r100.e - o.e, e2 = r200.e - o.e;
        /* m_eff = m for all three, and the ODE is the one of the head-on
         * test (with gravity's small term): the same second-order tolerance
         * 4 (dt/t_n)^2 at both dt */
        ok(!r100.rc && !r200.rc && fabs(e1) < 4e-4 && fabs(e2) < 1e-4,
           "%s, e_n %.3f, gravity %s: e = %.6f (dt t_n/100), %.6f (t_n/200) vs clamped ODE %.6f (errors %+.2e, "
           "%+.2e; tol 4 (dt/t_n)^2 = 4e-4, 1e-4)",
           name[t], cases[c].en, g ? "on" : "off", r100.e, r200.e, o.e, e1, e2);
    }
}

/* ---- 3. oblique impact, sliding throughout ---- */

static double norm2(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1]); }

/* Under the centre law (plate_friction GS_PLATE_CENTRE) the same impulse
 * laws hold with the slip replaced by the centre's velocity relative to the
 * plate: J_t = mu J_n against v, the spin change still (-R n) x J_t / I.
 * The centre's velocity changes by mu (1 + e) v_in = 9.4 cm/s over the
 * contact (its mobility is 1/m, not 3.5/m), so every case below slides
 * throughout under both laws; the overspun case tells them apart: its slip
 * points backwards, its centre velocity forwards. */
static void test_oblique_plate(int law)
{
    const double mu = 0.25, en = 0.878, vin = 20, R = SIGMA / 2;
    const char *lawname = law == GS_PLATE_CENTRE ? "centre law: " : "";
    double mass = RHO * GS_PI * SIGMA * SIGMA * SIGMA / 6, I = mass * SIGMA * SIGMA / 10;
    /* The slip changes by 3.5 mu (1 + e) v_in = 33 cm/s over the contact:
     * every case starts with a slip of at least 60 cm/s. */
    struct {
        int target;
        double vt[2], w[3];
        const char *what;
    } cases[] = {
        {T_FLOOR, {100, 0}, {0, 0, 0}, "floor, sliding forward, no spin"},
        {T_FLOOR, {20, 0}, {0, 4 * 20 / (SIGMA / 2), 0}, "floor, overspun (slip backwards)"},
        {T_FLOOR, {60, -50}, {30, 0, 500}, "floor, oblique in x and y, spin about all axes"},
        {T_CEILING, {60, -50}, {30, 0, 500}, "ceiling, oblique in x and y, spin about all axes"},
    };
    ode_result o = ode_contact(en, 0);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char what[160];
        snprintf(what, sizeof what, "%s%s", lawname, cases[c].what);
        impact r = plate_impact_law(cases[c].target, en, mu, 0, vin, cases[c].vt, cases[c].w, 100, law);
        double nz = cases[c].target == T_CEILING ? -1 : 1;
        double Jn = mass * r.dv[2] * nz; /* along n */
        double Jt[2] = {mass * r.dv[0], mass * r.dv[1]};
        double jt = norm2(Jt), s0 = norm2(r.slip0);
        /* direction: -slip0 / |slip0| */
        double dir = hypot(Jt[0] / jt + r.slip0[0] / s0, Jt[1] / jt + r.slip0[1] / s0);
        /* dw = (-R n) x J_t / I with n = (0, 0, nz): (-R nz)(-Jy, Jx, 0) */
        double dw_exp[3] = {R * nz * Jt[1] / I, -R * nz * Jt[0] / I, 0};
        double dwerr = hypot(hypot(r.dw[0] - dw_exp[0], r.dw[1] - dw_exp[1]), r.dw[2]) /
                       hypot(dw_exp[0], dw_exp[1]);
        double slid = r.slip0[0] * r.slip1[0] + r.slip0[1] * r.slip1[1];
        diag("%s: J_n = %.6e, |J_t| = %.6e, |J_t|/J_n = %.15f, dw = (%.6f, %.6f, %.6f) rad/s, slip %.2f -> %.2f cm/s",
             what, Jn, jt, jt / Jn, r.dw[0], r.dw[1], r.dw[2], s0, norm2(r.slip1));
        ok(!r.rc && slid > 0 && norm2(r.slip1) > 10, "%s: slides throughout (slip %.1f -> %.1f cm/s, same direction)",
           what, s0, norm2(r.slip1));
        /* Every step applies |F_t| = mu |F_n| exactly (the cap m_t |v_t|/dt
         * is far above mu |F_n| at these slips) and the update is linear in
         * the force, so the impulses keep the ratio to rounding: about 100
         * steps of a few roundings, on velocity changes 10x smaller than the
         * velocities: 1e-12. */
        ok(fabs(jt / Jn - mu) < 1e-12 && dir < 1e-12,
           "%s: tangential impulse = mu x normal impulse, against the slip (|J_t|/J_n - mu = %.1e, direction %.1e; "
           "tol 1e-12)",
           what, jt / Jn - mu, dir);
        ok(dwerr < 1e-12, "%s: spin change = (-R n) x J_t / I (relative error %.1e; tol 1e-12)", what, dwerr);
        /* friction does not change the normal contact: the restitution is the
         * clamped ODE's, to the second-order tolerance of test_plates */
        ok(fabs(r.e - o.e) < 4e-4, "%s: normal restitution %.6f = clamped ODE %.6f (tol 4e-4)", what, r.e,
           o.e);
    }
}

/* Two grains, head-on along x, both spinning about z: the contact points
 * slide past each other along y.  The normal rotates during the contact (the
 * friction gives the grains opposite y velocities) by a small angle theta,
 * measured here; projecting on the initial normal and tangent then mixes
 * the impulses by at most (1 + mu) theta. */
static void test_oblique_pair(void)
{
    const double mu = 0.25, en = 0.66, v = 20, R = SIGMA / 2, W = 100 / SIGMA; /* 2 R W = 100 cm/s */
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.en[GS_SPHERE] = en;
    s.m.mu[GS_SPHERE] = mu;
    sim_alloc(&s, 2);
    double mass = s.m.mass, I = s.m.inertia;
    double gap0 = v * 20.5 * s.m.dt, c = s.m.L / 2, half = (SIGMA + gap0) / 2;
    double *x = s.s.b[0].pos, *u = s.s.b[0].vel, *w = s.s.w[0].omega;
    double *x1 = s.s.b[1].pos, *u1 = s.s.b[1].vel, *w1 = s.s.w[1].omega;
    x[0] = c - half, x[1] = c, x[2] = 5;
    x1[0] = c + half, x1[1] = c, x1[2] = 5;
    u[0] = v / 2, u1[0] = -v / 2;
    w[2] = W, w1[2] = W;
    double n0[3] = {-1, 0, 0}; /* from grain 1 to grain 0 */
    /* contact-point relative velocity -R (w0 + w1) x n0 = -R (0, -2W, 0) */
    double slip0[3] = {0, 2 * R * W, 0};
    int rc = sim_start(&s), was = 0;
    double theta = 0;
    for (long k = 0; k < 100000 && !rc; k++) {
        rc = gs_sim_step(&s);
        double d[3] = {x[0] - x1[0], x[1] - x1[1], x[2] - x1[2]};
        double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (r < SIGMA) {
            was = 1;
            theta = fmax(theta, acos(fmin(1, -d[0] / r)));
        } else if (was) break;
    }
    double J0[3], J1[3], P = 0, dwd = 0;
    for (int k = 0; k < 3; k++) {
        J0[k] = mass * u[k] - (k == 0 ? mass * v / 2 : 0);
        J1[k] = mass * u1[k] - (k == 0 ? -mass * v / 2 : 0);
        P = fmax(P, fabs(J0[k] + J1[k]));
        dwd = fmax(dwd, fabs((w[k] - (k == 2 ? W : 0)) - (w1[k] - (k == 2 ? W : 0))));
    }
    double Jn = J0[0] * n0[0];
    double Jt[3] = {0, J0[1], J0[2]}, jt = sqrt(Jt[1] * Jt[1] + Jt[2] * Jt[2]);
    double dw[3] = {w[0], w[1], w[2] - W};
    /* (-R n0) x J_t / I, n0 = -x: R (x x J_t) / I = R (0, -Jz, Jy) / I */
    double dwe[3] = {0, -R * Jt[2] / I, R * Jt[1] / I};
    double dwerr = sqrt((dw[0] - dwe[0]) * (dw[0] - dwe[0]) + (dw[1] - dwe[1]) * (dw[1] - dwe[1]) +
                        (dw[2] - dwe[2]) * (dw[2] - dwe[2])) /
                   sqrt(dwe[1] * dwe[1] + dwe[2] * dwe[2]);
    double tol = (1 + mu) * theta * 1.5;
    diag("grain pair: J_n = %.6e, |J_t|/J_n = %.6f, J_t.slip0 %s, normal turned by %.2e rad, dw_0 = (%.4f, %.4f, "
         "%.4f) rad/s, momentum change %.1e, dw_0 - dw_1 = %.1e",
         Jn, jt / Jn, Jt[1] * slip0[1] < 0 ? "< 0" : ">= 0", theta, dw[0], dw[1], dw[2], P, dwd);
    ok(!rc && P < 1e-12 * mass * v, "grain pair: momentum is conserved to rounding (%.1e g cm/s)", P);
    ok(dwd < 1e-9 * W, "grain pair: both grains get the same torque, so the same spin change (difference %.1e rad/s)",
       dwd);
    ok(fabs(jt / Jn - mu) < tol && Jt[1] * slip0[1] < 0 && fabs(Jt[2]) < 1e-9 * jt,
       "grain pair: J_t = mu J_n against the slip, within (1 + mu) theta x 1.5 = %.1e (|J_t|/J_n - mu = %.1e)", tol,
       jt / Jn - mu);
    ok(dwerr < tol, "grain pair: spin change = (-R n) x J_t / I within %.1e (relative error %.1e)", tol, dwerr);
    sim_release(&s);
}

int main(void)
{
    gsl_set_error_handler_off();
    check_constants();
    test_head_on();
    test_phase();
    test_plates();
    test_oblique_plate(GS_PLATE_CONTACT);
    test_oblique_plate(GS_PLATE_CENTRE);
    test_oblique_pair();
    return done();
}
