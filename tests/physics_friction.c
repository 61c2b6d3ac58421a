/* physics_friction.c -- Coulomb friction of the simulator against mechanics
 * worked out by hand: a grain sliding on a flat floor until it rolls, and a
 * grain at rest in the hollow of three scatterers.
 *
 * Sliding to rolling (gravity on, floor still, mu = 0.25, no spin at first,
 * resting on the floor at its static overlap so |F_n| = m g): while it
 * slides, dv/dt = -mu g and dw_y/dt = mu m g R / I = (5/2) mu g / R, so the
 * slip u = v - R w_y falls at (7/2) mu g and vanishes at t_r = 2 v0 / (7 mu g),
 * when v = 5 v0 / 7.  Throughout, m v + I w_y / R (angular momentum about the
 * contact point) is conserved, so v + (2/5) R w_y = v0 exactly, and after
 * t_r the grain rolls at 5 v0 / 7 + (2/7) u.
 *
 * The integrator: with a constant force velocity Verlet is exact, so the
 * sliding phase follows the lines to rounding; and the update is linear in
 * the force, so the conservation law holds to rounding at every step,
 * whatever the friction law does near u = 0.
 *
 * What each friction law does near u = 0, derived here (f = F_t dt / m_t,
 * m_t = m / 3.5, u* the slip predicted from v* = v + a dt):
 *  - pure: F_t = -mu |F_n| sign(u*).  Once |u| < (7/2) mu g dt the predicted
 *    slip changes sign every step, the force flips every step at full
 *    Coulomb strength, and the trapezoid update (a_k + a_k+1) dt/2 cancels it
 *    exactly: the slip stays frozen at its last value |u| < (7/2) mu g dt,
 *    and v = 5 v0 / 7 + (2/7) u within mu g dt of 5 v0 / 7.
 *  - capped: F_t = -(c m_t/dt) u* when that is below mu |F_n| (gain c).
 *    Then f_k+1 = -c (u_k + a f_k), u_k+1 = u_k + a (f_k + f_k+1)/2, with
 *    a = 1 for one contact and, for several contacts on one grain, a the
 *    largest eigenvalue of m_t times their tangential mobility matrix (2.80
 *    for a grain in the hollow of three scatterers).  The map has the
 *    eigenvalues of l^2 - (1 - 3b/2) l - b/2 = 0, b = c a: both inside the
 *    unit circle for b < 1, l = -1 at b = 1 (a force flipping every step,
 *    neither damped nor felt by v, which the trapezoid cancels), and a root
 *    below -1 for b > 1 (the flip grows until it saturates at the Coulomb
 *    force: chatter).  With c = 1, the cap as first written, a rolling grain
 *    kept a flipping force of 12.6% of mu g forever and the grain in the
 *    hollow chattered at the Coulomb force; gransim(1) promises the capped
 *    law "lets a contact stick or roll without chatter", and the tests below
 *    hold it to that.  Once the cap binds the slip relaxes about as (1 - c)^k
 *    (halving per step at c = 1): 2000 steps bring it from the binding
 *    threshold (7/2) mu g dt / c to rounding for any c above 0.014.
 *
 * The grain in the hollow: centres of three mutually touching scatterers on
 * an equilateral triangle of side sigma_hs, so each is d = sigma_hs/sqrt(3)
 * from the axis; a grain on the axis touches all three at the contact
 * distance rc = (sigma + sigma_hs)/2.  At rest the dashpots and the friction
 * carry nothing (by symmetry friction is not needed), and the three springs
 * hold the weight: 3 kappa xi z / (rc - xi) = m g with z = sqrt((rc - xi)^2
 * - d^2), solved here by bisection. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_model.h"
#include "gs_sim.h"
#include "sim_fixture.h"
#include "tap.h"

#define TN 7.1e-5
#define SIGMA 0.44
#define SIGMA_HS 0.2
#define RHO 7.8
#define G GS_GRAVITY
#define MU 0.25

static void model_defaults(gs_model *m)
{
    memset(m, 0, sizeof *m);
    m->L = 4;
    m->sigma = SIGMA;
    m->density = RHO;
    m->gap = 2;
    m->freq = 60;
    m->amplitude = 0;
    m->gravity = G;
    m->tn = TN;
    m->dt = TN / 100;
    m->en[GS_SPHERE] = m->en[GS_SCATTERER] = 0.36;
    m->en[GS_FLOOR] = m->en[GS_CEILING] = 0.878;
    for (int k = 0; k < GS_NTYPES; k++) m->mu[k] = MU;
    m->sigma_hs = SIGMA_HS;
    m->friction = GS_FRICTION_CAPPED;
}

/* ---- 4. sliding until rolling ---- */

typedef struct {
    double slide_err;    /* worst |v - (v0 - mu g t)| and |R w - (5/2) mu g t| while sliding */
    double t_slip;       /* first step with u <= 1e-2 u0 */
    double cons_err;     /* worst |v + (2/5) R w_y - v0| */
    double v_lo, v_hi;   /* speed range after the transition */
    double v_mean;       /* mean speed after the transition */
    double u_max;        /* worst |u| after the transition */
    double u_lo, u_hi;   /* slip range after the transition */
    double a_max, a_min; /* worst and least |a_x| after the transition */
    int alternates;      /* a_x changes sign every step after the transition */
    double vz_max;       /* worst |v_z| (it should stay on the floor) */
    double spin_end;     /* R w_y at the end */
    int rc;
} slide_result;

static slide_result slide(int friction, double v0, int law)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.friction = friction;
    s.m.plate_friction = law;
    sim_alloc(&s, 1);
    /* static overlap on the floor: kappa_floor xi = m g, doc/model.md's kappa */
    double mass = RHO * GS_PI * SIGMA * SIGMA * SIGMA / 6, R = SIGMA / 2, dt = s.m.dt;
    double le = log(0.878), kap = mass * (GS_PI * GS_PI + le * le) / (TN * TN);
    double *x = s.s.b[0].pos, *v = s.s.b[0].vel, *w = s.s.w[0].omega;
    x[0] = 2, x[1] = 2, x[2] = R - mass * G / kap;
    v[0] = v0;
    slide_result r = {0};
    r.v_lo = 1e300, r.v_hi = -1e300, r.u_lo = 1e300, r.u_hi = -1e300, r.a_min = 1e300, r.alternates = 1;
    r.rc = gs_sim_init(&s) || gs_sim_prime(&s);
    /* the velocity friction acts on, and when it stops: the contact point's
     * at t_r = 2 v0 / (7 mu g), or under the centre law the centre's at v0 /
     * (mu g) */
    double Rs = law == GS_PLATE_CENTRE ? 0 : R;
    double u0 = v0, tr = law == GS_PLATE_CENTRE ? v0 / (MU * G) : 2 * v0 / (7 * MU * G);
    long kr = (long)(tr / dt), nsteps = 3 * kr, after = kr + 2000, nafter = 0;
    r.t_slip = -1;
    double aprev = 0;
    for (long k = 1; k <= nsteps && !r.rc; k++) {
        r.rc = gs_sim_step(&s);
        double t = (double)k * dt, u = v[0] - Rs * w[1];
        r.cons_err = fmax(r.cons_err, fabs(v[0] + 0.4 * R * w[1] - v0));
        r.vz_max = fmax(r.vz_max, fabs(v[2]));
        if (u > 1e-2 * u0) {
            r.slide_err = fmax(r.slide_err, fabs(v[0] - (v0 - MU * G * t)));
            r.slide_err = fmax(r.slide_err, fabs(R * w[1] - 2.5 * MU * G * t));
        } else if (r.t_slip < 0) r.t_slip = t;
        if (k >= after) {
            r.v_lo = fmin(r.v_lo, v[0]), r.v_hi = fmax(r.v_hi, v[0]);
            r.v_mean += v[0], nafter++;
            r.u_max = fmax(r.u_max, fabs(u));
            r.u_lo = fmin(r.u_lo, u), r.u_hi = fmax(r.u_hi, u);
            double a = s.s.b[0].acc[0];
            r.a_max = fmax(r.a_max, fabs(a)), r.a_min = fmin(r.a_min, fabs(a));
            if (k > after && !(a * aprev < 0)) r.alternates = 0;
            aprev = a;
        }
    }
    r.v_mean /= (double)nafter;
    r.spin_end = R * w[1];
    sim_release(&s);
    return r;
}

static void test_slide(void)
{
    const double v0 = 50, dt = TN / 100;
    double tr = 2 * v0 / (7 * MU * G), vr = 5 * v0 / 7;
    double t_slip = (1 - 1e-2) * v0 / (3.5 * MU * G); /* u = 1e-2 u0 on the sliding line */
    diag("sliding grain: v0 = %g cm/s, mu = %g: rolls from t_r = 2 v0/(7 mu g) = %.9f s (%.1f steps) at 5 v0/7 = "
         "%.12f cm/s",
         v0, MU, tr, tr / dt, vr);

    slide_result c = slide(GS_FRICTION_CAPPED, v0, GS_PLATE_CONTACT);
#ifdef GS_FRICTION_C
    diag("capped law: gain c = GS_FRICTION_C = %g", (double)GS_FRICTION_C);
#endif
    diag("capped: worst sliding-line error %.2e cm/s, slip 1e-2 u0 at %.9f s (analytic %.9f), conservation %.2e",
         c.slide_err, c.t_slip, t_slip, c.cons_err);
    diag("capped, from t_r + 2000 dt to 3 t_r: v in [%.12f, %.12f], |slip| <= %.2e cm/s, |a_x| in [%.3g, %.3g] cm/s^2%s",
         c.v_lo, c.v_hi, c.u_max, c.a_min, c.a_max, c.alternates ? ", sign alternating every step" : "");
    ok(!c.rc && c.vz_max < 1e-9, "capped: the run finishes, the grain stays on the floor (|v_z| <= %.1e cm/s)",
       c.vz_max);
    /* Rounding: ~8.2e4 additions of a dt = 1.7e-4 to v ~ 50 (ulp 7.1e-15,
     * so <= 3e-10 in all), and |F_n| = m g to the relative rounding of the
     * static overlap xi = R - z (ulp(0.22) / 5e-7 = 6e-11, i.e. 1e-9 of the
     * 14 cm/s lost): 2e-9 cm/s. */
    ok(c.slide_err < 2e-9, "capped: while sliding v = v0 - mu g t and R w_y = (5/2) mu g t (worst error %.1e cm/s; "
                           "tol 2e-9, rounding)",
       c.slide_err);
    /* On the sliding line, where the cap does not bind (it binds below a
     * slip of (7/2) mu g dt / c = 6e-4 / c cm/s, below 1e-2 u0 = 0.5 cm/s
     * for any gain c > 1.2e-3), the slip crosses 1e-2 u0 at a known time:
     * the first step after it. */
    ok(c.t_slip >= t_slip && c.t_slip - t_slip <= dt,
       "capped: the slip reaches 1e-2 u0 within a step of (1 - 1e-2) t_r (%.9f s vs %.9f s)", c.t_slip, t_slip);
    ok(c.cons_err < 2e-9, "capped: v + (2/5) R w_y = v0 at every step (worst %.1e cm/s; tol 2e-9)", c.cons_err);
    /* Once the cap binds the slip relaxes geometrically (preamble): by
     * t_r + 2000 dt it is at rounding, a few ulps of v ~ 36 (7e-15). */
    ok(c.u_max < 1e-12, "capped: rolls without slipping after the transition (|v_x - R w_y| <= %.1e cm/s; tol 1e-12)",
       c.u_max);
    ok(fabs(c.v_lo - vr) < 2e-9 && fabs(c.v_hi - vr) < 2e-9,
       "capped: rolls at 5 v0/7 (v - 5 v0/7 in [%+.1e, %+.1e] cm/s; tol 2e-9, the sliding phase's rounding)",
       c.v_lo - vr, c.v_hi - vr);
    /* gransim(1): the capped law "lets a contact stick or roll without
     * chatter".  When it rolls, no friction is needed: a_x should be 0. */
    if (!ok(c.a_max < 1e-6 * MU * G, "capped: the friction force vanishes once the grain rolls (|a_x| <= %.3g cm/s^2 "
                                      "after t_r + 2000 dt; tol 1e-6 mu g)",
            c.a_max))
        diag("BUG (lib/gs_law.h, the friction cap): the force keeps reversing every step at %.3g cm/s^2 = "
             "%.1f%% of mu g; a gain c = 1 gives the predictor-cap map the undamped eigenvalue -1 (v does not see "
             "it: the trapezoid cancels it); c < 1 damps it",
             c.a_max, 100 * c.a_max / (MU * G));

    slide_result p = slide(GS_FRICTION_PURE, v0, GS_PLATE_CONTACT);
    double du = 3.5 * MU * G * dt; /* slip change per step at full Coulomb force */
    diag("pure: worst sliding-line error %.2e cm/s, conservation %.2e; after the transition v in [%.12f, %.12f], "
         "mean %.12f, slip in [%.3e, %.3e] cm/s (frozen), |a_x| in [%.6g, %.6g] cm/s^2%s",
         p.slide_err, p.cons_err, p.v_lo, p.v_hi, p.v_mean, p.u_lo, p.u_hi, p.a_min, p.a_max,
         p.alternates ? ", sign alternating every step (chatter at the Coulomb force)" : "");
    diag("pure: chatter: force +-mu m g every step; predicted slip swings by (7/2) mu g dt = %.2e cm/s; position "
         "wiggle +-mu g dt^2/2 = %.1e cm",
         du, MU * G * dt * dt / 2);
    ok(!p.rc && p.slide_err < 2e-9 && p.cons_err < 2e-9,
       "pure: slides on the same lines (error %.1e) and keeps v + (2/5) R w_y = v0 (%.1e; tol 2e-9)", p.slide_err,
       p.cons_err);
    /* what the pure law gives (preamble): a frozen slip below (7/2) mu g dt,
     * so the speed is within mu g dt = 1.7e-4 cm/s of 5 v0/7 */
    ok(p.u_max <= du * (1 + 1e-9) && p.u_hi - p.u_lo < 1e-12,
       "pure: after the transition the slip stays frozen at |u| = %.3e <= (7/2) mu g dt = %.3e cm/s", p.u_max, du);
    ok(fabs(p.v_mean - vr) <= MU * G * dt + 2e-9 && p.v_hi - p.v_lo < 1e-12,
       "pure: rolls at 5 v0/7 within mu g dt (v - 5 v0/7 = %+.2e, bound %.2e cm/s)", p.v_mean - vr, MU * G * dt);
    ok(p.alternates && fabs(p.a_min / (MU * G) - 1) < 1e-9 && fabs(p.a_max / (MU * G) - 1) < 1e-9,
       "pure: chatters at the Coulomb force, as the law says: a_x = -+mu g alternating every step");
}

/* ---- 4b. sliding until stopped: plate friction on the centre's velocity ----
 *
 * Under the centre law (GS_PLATE_CENTRE) the floor's friction opposes v, not
 * the slip v - R w_y: the sliding lines are the same, v = v0 - mu g t and R
 * w_y = (5/2) mu g t, and so is the conservation law v + (2/5) R w_y = v0
 * (the torque is still (-R n) x F_t), but the force lasts until v itself
 * vanishes, at t_s = v0 / (mu g).  The grain then stands still spinning at
 * R w_y = (5/2) v0: its energy went from m v0^2 / 2 to I w^2 / 2 = (5/4) m
 * v0^2, 2.5 times more.  This is the law's energy inconsistency
 * (doc/model.md).  The capped force relaxes v with gain c m_t / m = 0.029 a
 * step once it binds (below a few 1e-3 cm/s): 2000 steps bring it to
 * rounding. */
static void test_slide_centre(void)
{
    const double v0 = 50, dt = TN / 100;
    double ts = v0 / (MU * G), t_slip = (1 - 1e-2) * v0 / (MU * G);
    diag("centre law: sliding grain, v0 = %g cm/s, stops at t_s = v0/(mu g) = %.9f s (%.1f steps), spinning at R w_y "
         "= 5 v0/2 = %g cm/s", v0, ts, ts / dt, 2.5 * v0);
    slide_result c = slide(GS_FRICTION_CAPPED, v0, GS_PLATE_CENTRE);
    diag("centre law: worst sliding-line error %.2e, v = 1e-2 v0 at %.9f s (analytic %.9f), conservation %.2e; after: v "
         "in [%.3e, %.3e], R w_y = %.12f",
         c.slide_err, c.t_slip, t_slip, c.cons_err, c.v_lo, c.v_hi, c.spin_end);
    ok(!c.rc && c.vz_max < 1e-9, "centre law: the run finishes, the grain stays on the floor (|v_z| <= %.1e cm/s)",
       c.vz_max);
    /* the same rounding budget as the contact law's lines (test_slide) */
    ok(c.slide_err < 2e-9, "centre law: while sliding v = v0 - mu g t and R w_y = (5/2) mu g t (worst error %.1e cm/s; "
                           "tol 2e-9)", c.slide_err);
    ok(c.t_slip >= t_slip && c.t_slip - t_slip <= dt,
       "centre law: v reaches 1e-2 v0 within a step of (1 - 1e-2) v0/(mu g) (%.9f s vs %.9f s), not at the contact "
       "law's 2 v0/(7 mu g)", c.t_slip, t_slip);
    ok(c.cons_err < 2e-9, "centre law: v + (2/5) R w_y = v0 at every step (worst %.1e cm/s; tol 2e-9)", c.cons_err);
    ok(c.u_max < 1e-12, "centre law: stands still after t_s + 2000 dt (|v_x| <= %.1e cm/s; tol 1e-12)", c.u_max);
    ok(fabs(c.spin_end - 2.5 * v0) < 2e-9,
       "centre law: left spinning at R w_y = 5 v0/2 (off by %.1e cm/s; tol 2e-9): energy 2.5 times the initial",
       c.spin_end - 2.5 * v0);
}

/* ---- 5. at rest in the hollow of three scatterers ---- */

/* 3 kappa xi z / (rc - xi) - m g, z = sqrt((rc - xi)^2 - d^2) */
static double hollow_balance(double xi, double kap, double mg, double rc, double d)
{
    double r = rc - xi, z = sqrt(r * r - d * d);
    return 3 * kap * xi * z / r - mg;
}

typedef struct {
    double dz, dx, dy;      /* from the analytic rest position */
    double a_t, alpha;      /* worst |a_x|, |a_y|, |alpha| over the last 1000 steps */
    double w;               /* |omega| at the end */
    int rc;
} hollow_result;

static hollow_result hollow(double mu, int friction, double zeq)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    for (int k = 0; k < GS_NTYPES; k++) s.m.mu[k] = mu;
    s.m.friction = friction;
    sim_alloc(&s, 1);
    double c = s.m.L / 2, d = SIGMA_HS / sqrt(3), rc = (SIGMA + SIGMA_HS) / 2;
    s.s.nsub = 3;
    s.s.sub = malloc(6 * sizeof(double));
    for (int k = 0; k < 3; k++) {
        double a = GS_PI / 2 + 2 * GS_PI * k / 3;
        s.s.sub[2 * k] = c + d * cos(a), s.s.sub[2 * k + 1] = c + d * sin(a);
    }
    /* dropped from 10 microns above first contact, on the axis */
    double *x = s.s.b[0].pos;
    x[0] = c, x[1] = c, x[2] = sqrt(rc * rc - d * d) + 1e-3;
    hollow_result r = {0};
    r.rc = gs_sim_init(&s) || gs_sim_prime(&s);
    /* The grain lands after ~2000 steps; the contact oscillation (damping
     * rate -ln(0.36)/t_n = 1.4e4 /s) is at rounding level by 6000.  Run
     * 40000 and watch the last 1000. */
    const long n = 40000;
    for (long k = 1; k <= n && !r.rc; k++) {
        r.rc = gs_sim_step(&s);
        if (k > n - 1000) {
            r.a_t = fmax(r.a_t, fmax(fabs(s.s.b[0].acc[0]), fabs(s.s.b[0].acc[1])));
            for (int j = 0; j < 3; j++) r.alpha = fmax(r.alpha, fabs(s.s.w[0].alpha[j]));
        }
    }
    r.dz = x[2] - zeq, r.dx = x[0] - c, r.dy = x[1] - c;
    const double *w = s.s.w[0].omega;
    r.w = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    sim_release(&s);
    return r;
}

static void test_hollow(void)
{
    double mass = RHO * GS_PI * SIGMA * SIGMA * SIGMA / 6, mg = mass * G;
    double le = log(0.36), kap = mass * (GS_PI * GS_PI + le * le) / (TN * TN); /* m_eff = m */
    double d = SIGMA_HS / sqrt(3), rc = (SIGMA + SIGMA_HS) / 2, z0 = sqrt(rc * rc - d * d);
    /* bisection for the static overlap: the balance rises from -m g at xi = 0 */
    double lo = 0, hi = 1e-5;
    for (int i = 0; i < 200 && hi - lo > 0; i++) {
        double mid = (lo + hi) / 2;
        if (mid <= lo || mid >= hi) break;
        if (hollow_balance(mid, kap, mg, rc, d) < 0) lo = mid;
        else hi = mid;
    }
    double xi = (lo + hi) / 2, zeq = sqrt((rc - xi) * (rc - xi) - d * d);
    double approx = z0 - mg / (3 * kap * z0 / rc) / (z0 / rc); /* overlap xi0 = m g/(3 kappa cos), lowered by xi0/cos */
    diag("hollow: touching height %.17f, static overlap %.6e cm along each normal, rest height %.17f cm (first-order "
         "estimate %.17f)",
         z0, xi, zeq, approx);
    /* Rounding: at rest the computed spring forces balance m g; the overlap
     * rc - r is a difference of numbers ~0.32 (ulp 5.6e-17), 3e-10 of the
     * overlap, so the rest height is within a few 1e-16 cm of zeq; the
     * triangle's corners come from cos/sin (a few ulps of 2).  Tol 1e-14 cm,
     * 6e-8 of the static overlap. */
    hollow_result f = hollow(0, GS_FRICTION_CAPPED, zeq);
    diag("hollow, mu = 0: z - zeq = %.2e, x, y off axis by %.1e, %.1e cm", f.dz, f.dx, f.dy);
    ok(!f.rc && fabs(f.dz) < 1e-14 && fabs(f.dx) < 1e-14 && fabs(f.dy) < 1e-14,
       "hollow, mu = 0: rests on the axis at the analytic height (z - zeq = %.1e cm; tol 1e-14, the static overlap is "
       "%.1e)",
       f.dz, xi);

    hollow_result c = hollow(MU, GS_FRICTION_CAPPED, zeq);
    diag("hollow, mu = %g capped: z - zeq = %.2e, x, y off axis by %.1e, %.1e cm; last 1000 steps |a_x|,|a_y| <= %.3g "
         "cm/s^2, |alpha| <= %.3g rad/s^2; |w| = %.2e rad/s at the end",
         MU, c.dz, c.dx, c.dy, c.a_t, c.alpha, c.w);
    /* By symmetry friction carries nothing at rest: the same height as
     * without friction, to the same rounding. */
    ok(!c.rc && fabs(c.dz) < 1e-14 && fabs(c.dx) < 1e-14 && fabs(c.dy) < 1e-14,
       "hollow, mu = %g (capped, the default): rests on the axis at the analytic height (z - zeq = %.1e cm; tol 1e-14)",
       MU, c.dz);
    if (!ok(c.a_t < 1e-6 * G && c.alpha < 1e-6 * G / SIGMA,
            "hollow, mu = %g (capped): at rest without chatter (|a_t| = %.3g cm/s^2, |alpha| = %.3g rad/s^2; tol 1e-6 g, "
            "1e-6 g/sigma)",
            MU, c.a_t, c.alpha))
        diag("BUG (lib/gs_law.h, the friction cap c m_t |v_t| / dt needs c x 2.80 < 1 here): in three contacts "
             "the alternating mode grows (largest mobility eigenvalue 2.80 / m_t) and saturates at the Coulomb force; "
             "the grain never comes to rest (spins at %.2e rad/s, sits %.1e cm off the rest height)",
             c.w, c.dz);
    hollow_result p = hollow(MU, GS_FRICTION_PURE, zeq);
    diag("hollow, mu = %g pure (for the record): z - zeq = %.2e, |a_t| <= %.3g cm/s^2, |w| = %.2e rad/s", MU, p.dz,
         p.a_t, p.w);
}

int main(void)
{
    test_slide();
    test_slide_centre();
    test_hollow();
    return done();
}
