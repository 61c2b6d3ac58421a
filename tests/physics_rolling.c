/* physics_rolling.c -- rolling resistance (lib/gs_law.h gs_rolling) against
 * mechanics worked out by hand.
 *
 * Rolling to a stop on a flat, fixed floor (gravity on, mu = 0.25, the grain
 * at its static overlap so |F_n| = m g, rolling without slip at v0): the
 * torque M = mu_r R m g against the spin and the friction force f at the
 * contact give m dv/dt = f and I dw_y/dt = -R f - M, and rolling (v = R w_y)
 * then gives dv/dt = -M / (R (m + I/R^2)) = -(5/7) mu_r g: the grain slows
 * on a line and stops at t_s = 7 v0 / (5 mu_r g).  The capped friction
 * carries f with a small steady slip u = f dt / (c m_t) (gs_law.h), which
 * shifts the line by less than that slip; the capped torque relaxes the
 * spin to zero without crossing it.  Energy only decreases: the torque's
 * power is -|M| |w| and the friction's -|f| |u|.
 *
 * Two grains: the rolling torques of a pair are opposite (M on i, -M on j),
 * so the total angular momentum, spin plus orbital, is conserved to
 * rounding, as without rolling resistance; the relative spin w_i - w_j, not
 * the spins themselves, is resisted, so two grains spinning alike feel no
 * rolling torque.
 *
 * The law alone: M is in the contact plane, opposes the rolling spin, has
 * the magnitude min(mu_r R_r |F_n|, c I_r |w_r| / dt), and is zero for a
 * spin about the normal (that is twisting, not rolling). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_law.h"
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

/* ---- 1. rolling to a stop on the floor ---- */

typedef struct {
    double line_err;   /* worst |v - (v0 - (5/7) mu_r g t)| while v > v0/10 */
    double t_stop;     /* first step with v <= 1e-3 v0 */
    double v_min;      /* least v_x after the stop (negative: it rolled back) */
    double w_min;      /* least w_y after the stop (negative: the spin crossed zero) */
    double e_rise;     /* largest rise of the energy over one step */
    double v_end, w_end;
    double vz_max;
    int rc;
} roll_result;

static double energy(const gs_sim *s, double mass, double inertia)
{
    const double *v = s->s.b[0].vel, *w = s->s.w[0].omega;
    return 0.5 * mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
           0.5 * inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) + mass * G * s->s.b[0].pos[2];
}

static roll_result roll(double v0, double mur, int law)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.plate_friction = law;
    s.m.mu_roll[GS_FLOOR] = mur;
    sim_alloc(&s, 1);
    double mass = RHO * GS_PI * SIGMA * SIGMA * SIGMA / 6, R = SIGMA / 2, dt = s.m.dt, inertia = mass * SIGMA * SIGMA / 10;
    double le = log(0.878), kap = mass * (GS_PI * GS_PI + le * le) / (TN * TN);
    double *x = s.s.b[0].pos, *v = s.s.b[0].vel, *w = s.s.w[0].omega;
    x[0] = 2, x[1] = 2, x[2] = R - mass * G / kap;
    v[0] = v0;
    w[1] = v0 / R; /* rolling: the contact point v - R w x z = (v_x - R w_y, ...) is at rest */
    roll_result r = {0};
    r.v_min = r.w_min = 1e300, r.t_stop = -1;
    r.rc = gs_sim_init(&s) || gs_sim_prime(&s);
    double a = 5.0 / 7 * mur * G, ts = v0 / a;
    long nsteps = (long)(1.5 * ts / dt);
    double e = energy(&s, mass, inertia);
    for (long k = 1; k <= nsteps && !r.rc; k++) {
        r.rc = gs_sim_step(&s);
        double t = (double)k * dt, e1 = energy(&s, mass, inertia);
        r.e_rise = fmax(r.e_rise, e1 - e);
        e = e1;
        r.vz_max = fmax(r.vz_max, fabs(v[2]));
        if (v[0] > 0.1 * v0) r.line_err = fmax(r.line_err, fabs(v[0] - (v0 - a * t)));
        if (r.t_stop < 0 && v[0] <= 1e-3 * v0) r.t_stop = t;
        if (r.t_stop >= 0) r.v_min = fmin(r.v_min, v[0]), r.w_min = fmin(r.w_min, w[1]);
    }
    r.v_end = v[0], r.w_end = w[1];
    sim_release(&s);
    return r;
}

static void test_roll(void)
{
    const double v0 = 10, mur = 0.05, dt = TN / 100;
    double a = 5.0 / 7 * mur * G, ts = v0 / a;
    /* the steady slip of the capped friction carrying the force m a that
     * slows the centre: its gain is c m_t / dt with m_t = m / 3.5 */
    double u = a * dt / (GS_FRICTION_C / 3.5);
    diag("rolling on the floor: v0 = %g cm/s, mu_r = %g: slows at (5/7) mu_r g = %.6f cm/s^2, stops at t_s = 7 v0 / "
         "(5 mu_r g) = %.9f s (%.0f steps); the friction's steady slip %.2e cm/s",
         v0, mur, a, ts, ts / dt, u);
    roll_result c = roll(v0, mur, GS_PLATE_CONTACT);
    diag("contact law: worst line error %.2e cm/s, v = 1e-3 v0 at %.9f s, after it v >= %.2e cm/s, w_y >= %.2e rad/s, "
         "at the end v = %.2e cm/s, w_y = %.2e rad/s; energy rose by at most %.2e erg in a step",
         c.line_err, c.t_stop, c.v_min, c.w_min, c.v_end, c.w_end, c.e_rise);
    ok(!c.rc && c.vz_max < 1e-9, "rolling: the run finishes, the grain stays on the floor (|v_z| <= %.1e cm/s)",
       c.vz_max);
    /* The slip builds over ~1/c steps at the start and the line is then
     * exact (velocity Verlet with constant forces): the offset is of the
     * order of the steady slip, times the 2/7 of it that v takes. */
    ok(c.line_err < 2 * u, "rolling: v = v0 - (5/7) mu_r g t while it rolls (worst error %.1e cm/s; tol 2 u = %.1e, the "
                           "capped friction's slip)",
       c.line_err, 2 * u);
    /* the stop: v reaches 1e-3 v0 at (1 - 1e-3) t_s, within the line's
     * error over a (2 u / a) and a step */
    double t_expect = (1 - 1e-3) * ts, tol = 2 * u / a + dt;
    ok(fabs(c.t_stop - t_expect) <= tol, "rolling: stops at t_s = 7 v0/(5 mu_r g) (v = 1e-3 v0 at %.9f s, expected "
                                         "%.9f s; tol %.1e s)",
       c.t_stop, t_expect, tol);
    /* no oscillation about zero: the capped torque takes at most a tenth
     * of the spin a step, the friction follows; neither crosses zero by
     * more than rounding of v0 (1e-15 relative) */
    ok(c.v_min > -1e-12 && c.w_min > -1e-12 / (SIGMA / 2),
       "rolling: comes to rest without rolling back (least v_x %.1e cm/s, least w_y %.1e rad/s after the stop; tol "
       "-1e-12)",
       c.v_min, c.w_min);
    ok(fabs(c.v_end) < 1e-9 && fabs(c.w_end) * SIGMA / 2 < 1e-9,
       "rolling: at rest at 1.5 t_s (v_x = %.1e, R w_y = %.1e cm/s; tol 1e-9)", c.v_end, c.w_end * SIGMA / 2);
    /* energy: kinetic 0.5 m v0^2 (7/5) = 1.28e2 erg for m = 0.348 g; a step
     * changes it by at most ~a v dt m = 1e-4 erg, rounding about 1e-14 of
     * the potential m g z = 75 erg: 1e-11 erg */
    ok(c.e_rise < 1e-11, "rolling: the energy never rises (largest rise in a step %.1e erg; tol 1e-11, rounding)",
       c.e_rise);

    /* without it the same grain rolls on for ever: the stop is the torque's */
    roll_result z = roll(v0, 0, GS_PLATE_CONTACT);
    ok(!z.rc && z.t_stop < 0 && fabs(z.v_end - v0) < 1e-9,
       "mu_r = 0: rolls on at v0 (v = %.12f cm/s at the end, never stops)", z.v_end);
}

/* ---- 2. the law itself ---- */

static void test_law(void)
{
    gs_model m;
    model_defaults(&m);
    for (int k = 0; k < GS_NTYPES; k++) m.mu_roll[k] = 0.3;
    gs_model_derive(&m);
    double R = SIGMA / 2, rh = SIGMA_HS / 2;
    ok(m.roll_radius[GS_FLOOR] == R && m.roll_radius[GS_CEILING] == R && fabs(m.roll_radius[GS_SPHERE] - R / 2) < 1e-16 &&
           fabs(m.roll_radius[GS_SCATTERER] - R * rh / (R + rh)) < 1e-16,
       "rolling radius R_i R_j/(R_i + R_j): plates R, grains R/2, scatterers R r/(R + r) = %.6f cm",
       m.roll_radius[GS_SCATTERER]);
    gt_rng rng;
    gt_rng_seed(&rng, 5);
    double worst_power = -1e300, worst_plane = 0, worst_mag = 0;
    for (int t = 0; t < 100000; t++) {
        int type = t % GS_NTYPES;
        double n[3], w[3], nn = 0;
        for (int c = 0; c < 3; c++) n[c] = gt_rng_uniform(&rng) - 0.5, nn += n[c] * n[c];
        for (int c = 0; c < 3; c++) n[c] /= sqrt(nn);
        double scale = pow(10, 6 * gt_rng_uniform(&rng) - 3);
        for (int c = 0; c < 3; c++) w[c] = scale * (gt_rng_uniform(&rng) - 0.5);
        double fn = 1e4 * gt_rng_uniform(&rng), T[3] = {0, 0, 0};
        gs_rolling(&m, type, fn, n, w, T);
        double wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
        double wr[3] = {w[0] - wn * n[0], w[1] - wn * n[1], w[2] - wn * n[2]};
        double wr_len = sqrt(wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]);
        double Tl = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
        double want = fmin(m.mu_roll[type] * m.roll_radius[type] * fn, m.roll_gain[type] * wr_len);
        worst_power = fmax(worst_power, (T[0] * w[0] + T[1] * w[1] + T[2] * w[2]) / (Tl * wr_len + 1e-300));
        worst_plane = fmax(worst_plane, fabs(T[0] * n[0] + T[1] * n[1] + T[2] * n[2]) / (Tl + 1e-300));
        worst_mag = fmax(worst_mag, fabs(Tl - want) / want);
    }
    ok(worst_power < -1 + 1e-9, "law: the torque is against the rolling spin, power -|M| |w_r| (worst cosine %.15f)",
       worst_power);
    ok(worst_plane < 1e-12, "law: the torque lies in the contact plane (worst |M . n|/|M| = %.1e)", worst_plane);
    ok(worst_mag < 1e-12, "law: |M| = min(mu_r R_r |F_n|, c I_r |w_r| / dt) (worst relative error %.1e)", worst_mag);
    double n[3] = {0, 0, 1}, w[3] = {0, 0, 50}, T[3] = {0, 0, 0};
    gs_rolling(&m, GS_FLOOR, 1e3, n, w, T);
    ok(T[0] == 0 && T[1] == 0 && T[2] == 0, "law: a spin about the normal (twisting) feels no rolling torque");
}

/* ---- 3. two grains ----
 * Sphere-sphere friction off (mu = 0), so that the normal force, central,
 * conserves the angular momentum exactly and only the rolling torques act
 * on the spins (with friction the lever arm R, not half the distance of the
 * centres, leaves the total angular momentum off by the overlap's share,
 * doc/model.md "Contacts"). */

typedef struct {
    double L_err;      /* worst relative change of the total angular momentum */
    double ke;         /* kinetic energy after the collision */
    double wrel0, wrel; /* |w_1 - w_2| before and after */
    double w1[3], w2[3];
    int touched, rc;
} pair_result;

static pair_result pair(double mur, const double w1[3], const double w2[3])
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.gravity = 0;
    s.m.gap = 3;
    s.m.mu[GS_SPHERE] = 0;
    s.m.mu_roll[GS_SPHERE] = mur;
    sim_alloc(&s, 2);
    double mass = RHO * GS_PI * SIGMA * SIGMA * SIGMA / 6, inertia = mass * SIGMA * SIGMA / 10;
    /* an oblique collision well clear of the plates: 1 moves along x at
     * 40 cm/s, 2 at rest, 0.1 sigma off the line of centres in y */
    s.s.b[0].pos[0] = 1.5, s.s.b[0].pos[1] = 2, s.s.b[0].pos[2] = 1.5;
    s.s.b[1].pos[0] = 1.5 + SIGMA + 0.002, s.s.b[1].pos[1] = 2 + 0.1 * SIGMA, s.s.b[1].pos[2] = 1.5;
    s.s.b[0].vel[0] = 40;
    for (int c = 0; c < 3; c++) s.s.w[0].omega[c] = w1[c], s.s.w[1].omega[c] = w2[c];
    pair_result r = {0};
    r.rc = gs_sim_init(&s) || gs_sim_prime(&s);
    double L0[3] = {0, 0, 0}, Lscale = 0;
    for (long k = 0; k <= 2000 && !r.rc; k++) {
        if (k) r.rc = gs_sim_step(&s);
        double L[3] = {0, 0, 0}, e = 0, dw2 = 0;
        for (int i = 0; i < 2; i++) {
            const double *x = s.s.b[i].pos, *v = s.s.b[i].vel, *w = s.s.w[i].omega;
            L[0] += mass * (x[1] * v[2] - x[2] * v[1]) + inertia * w[0];
            L[1] += mass * (x[2] * v[0] - x[0] * v[2]) + inertia * w[1];
            L[2] += mass * (x[0] * v[1] - x[1] * v[0]) + inertia * w[2];
            e += 0.5 * mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
                 0.5 * inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        }
        for (int c = 0; c < 3; c++) dw2 += (s.s.w[0].omega[c] - s.s.w[1].omega[c]) * (s.s.w[0].omega[c] - s.s.w[1].omega[c]);
        if (k == 0) {
            memcpy(L0, L, sizeof L);
            Lscale = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
            r.wrel0 = sqrt(dw2);
        } else {
            double d = sqrt((L[0] - L0[0]) * (L[0] - L0[0]) + (L[1] - L0[1]) * (L[1] - L0[1]) +
                            (L[2] - L0[2]) * (L[2] - L0[2]));
            r.L_err = fmax(r.L_err, d / Lscale);
        }
        r.ke = e, r.wrel = sqrt(dw2);
    }
    r.touched = s.c.contacts[GS_SPHERE] > 0;
    memcpy(r.w1, s.s.w[0].omega, sizeof r.w1);
    memcpy(r.w2, s.s.w[1].omega, sizeof r.w2);
    sim_release(&s);
    return r;
}

static void test_pair(void)
{
    const double w1[3] = {0, 200, 30}, w2[3] = {0, -200, 0};
    pair_result a = pair(0, w1, w2), b = pair(0.5, w1, w2);
    diag("pair: |w_1 - w_2| %.3f rad/s before, after %.3f without rolling resistance, %.3f with mu_r = 0.5; angular "
         "momentum off by %.1e / %.1e", b.wrel0, a.wrel, b.wrel, a.L_err, b.L_err);
    ok(!a.rc && !b.rc && a.touched && b.touched, "pair: both collisions happen and finish");
    /* sums of terms ~ m x v ~ 0.35 * 2 * 40 and I w ~ 1.3: rounding of a
     * few 1e-16 relative per step over 2000 steps */
    ok(b.L_err < 1e-12 && a.L_err < 1e-12,
       "pair: total angular momentum conserved with rolling resistance (%.1e) as without (%.1e; tol 1e-12): the "
       "torques on the two grains are opposite", b.L_err, a.L_err);
    ok(a.wrel == a.wrel0 && b.wrel < b.wrel0,
       "pair: rolling resistance, and only it, reduces the relative spin (%.3f to %.3f rad/s)", b.wrel0, b.wrel);
    ok(b.ke <= a.ke, "pair: the kinetic energy after the collision is not larger with it (%.6f erg, without %.6f)", b.ke,
       a.ke);
    const double alike[3] = {0, 200, 30};
    pair_result c = pair(0.5, alike, alike);
    ok(!c.rc && c.touched && !memcmp(c.w1, alike, sizeof alike) && !memcmp(c.w2, alike, sizeof alike),
       "pair: grains spinning alike feel no rolling torque (spins unchanged, bit for bit)");
}

int main(void)
{
    test_law();
    test_roll();
    test_pair();
    return done();
}
