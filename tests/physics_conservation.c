/* physics_conservation.c -- what the dynamics must conserve or reproduce
 * exactly: energy of an elastic frictionless gas, the free-flight parabola,
 * and invariance under a shift across the periodic boundary.
 *
 * Energy (e_n = 1, mu = 0, gravity off, plates still).  Velocity Verlet is
 * symplectic for a smooth potential: the energy error stays bounded, O(dt^2),
 * without drift.  Here the contact potential kappa xi^2/2 is C1 but not C2:
 * dF/dt jumps by kappa v_n where a contact begins and where it ends, and the
 * trapezoid velocity update over that step errs by c s (dt - s)/2 <= c dt^2/8
 * (c = kappa v_n / m_eff, s the part of the step after the kink): (omega
 * dt)^2/8 of v_n per kink, omega = pi/t_n.  So each collision changes the
 * energy by at most (pi dt/t_n)^2/2 of its normal energy E_n = m_eff v_n^2/2
 * (two kinks, dE = 2 (dv/v_n) E_n): 4.9e-4 E_n at dt = t_n/100.  (Head-on
 * collisions with t_n/dt an integer end at the phase they began and the two
 * kinks cancel; oblique ones do not.)  The sign depends on the phase of the
 * kinks within the step, which is uniformly spread in a gas: the energy does
 * a random walk of bounded, zero-mean steps.  While a contact lasts, the
 * energy measured oscillates by the modified-energy term of velocity Verlet,
 * at most (omega dt)^2/4 of the contact's energy.  The test adds up, from the
 * collisions it sees begin, the worst case sum S1 = sum_i (pi dt/t_n)^2/2
 * E_n,i (a strict bound for |E - E0| apart from the in-contact term) and the
 * random-walk scale S2 = sqrt(sum_i ((pi dt/t_n)^2/2 E_n,i)^2); the drift
 * (mean of the last 10% of samples minus the first 10%) must be within 5 S2
 * (Hoeffding: a chance below 1e-5 for zero-mean steps).
 *
 * Free flight: with a constant acceleration velocity Verlet is exact (the
 * parabola sampled at k dt satisfies the update), so the only error is
 * rounding: per step a few roundings of x (|x| eps) and of v (|v| eps), the
 * velocity errors then integrating into x: after k steps
 * |dx| <= 2 eps k (|x| + |v| dt) + eps k^2 |v| dt, |dv| <= 2 eps k |v|.
 *
 * Periodic shift: moving every grain and scatterer by L/2 (scatterers
 * wrapped back into [0, L)) is a symmetry of the model; in floating point it
 * changes the rounding of every coordinate update and of every
 * minimum-image difference.  In free flight x_k+1 = fl(x_k + v dt) makes the
 * same rounding error every step (x_k is on the grid of its binade, v dt
 * nearly constant), so the two runs drift apart linearly, by up to ulp(2L)
 * per step (the coordinates stay below 2L); collisions then amplify
 * differences by a factor A, measured here on the same scene by moving each
 * grain's initial x by one ulp(L): A = (difference it makes) / ulp(L).  The
 * bound is 2 A k ulp(2L), while a missed or doubled contact across the
 * boundary would move a grain by ~ a dt^2 ~ 1e-6 cm in one step (and the
 * test also requires the bound to be below 1e-8 cm).
 * by ~ a dt^2 ~ 1e-6 cm in one step. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gs_model.h"
#include "gs_sim.h"
#include "gs_step.h"
#include "gt_rng.h"
#include "sim_fixture.h"
#include "tap.h"

#define TN 7.1e-5
#define SIGMA 0.44
#define SIGMA_HS 0.2
#define RHO 7.8

static void model_defaults(gs_model *m)
{
    memset(m, 0, sizeof *m);
    m->L = 4;
    m->sigma = SIGMA;
    m->density = RHO;
    m->gap = GS_PAPER_GAP;
    m->freq = 60;
    m->amplitude = 0;
    m->gravity = 0;
    m->tn = TN;
    m->dt = TN / 100;
    for (int k = 0; k < GS_NTYPES; k++) m->en[k] = 1, m->mu[k] = 0;
    m->sigma_hs = SIGMA_HS;
    m->friction = GS_FRICTION_CAPPED;
}

/* n grains at random, not overlapping (centre distance > sigma + margin),
 * heights in [zlo, zhi]; Gaussian velocities of deviation vs (vertical
 * scaled by vzf), spins ws. */
static void place_grains(gs_sim *s, gt_rng *r, double zlo, double zhi, double vs, double vzf, double ws)
{
    for (uint32_t i = 0; i < s->s.n; i++) {
        place_grain(s, r, i, zlo, zhi - zlo, 0.005);
        for (int c = 0; c < 3; c++) {
            s->s.b[i].vel[c] = vs * gt_rng_normal(r) * (c == 2 ? vzf : 1);
            s->s.w[i].omega[c] = ws * gt_rng_normal(r);
        }
    }
}

/* ---- 6. energy of an elastic, frictionless gas ---- */

static void test_energy(void)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m); /* e_n = 1, mu = 0, gravity 0, plates still, the paper's gap */
    const uint32_t n = 20;
    sim_alloc(&s, n);
    gt_rng r;
    gt_rng_seed(&r, 20240607);
    double R = SIGMA / 2, gap = s.m.gap, L = s.m.L;
    place_grains(&s, &r, R + 0.005, gap - R - 0.005, 30, 1, 100);
    int rc = gs_sim_init(&s) || gs_sim_prime(&s);
    const long nsteps = 1000000, every = 100, ns = nsteps / every;
    double *e = malloc(ns * sizeof(double));
    double e0 = sim_energy(&s), mass = s.m.mass;
    /* which contacts are on: grain pairs, floor, ceiling */
    unsigned char *in = calloc(n * n + 2 * n, 1);
    double q = GS_PI * GS_PI / 1e4 / 2; /* (pi dt/t_n)^2 / 2 */
    double S1 = 0, S2 = 0, emax = 0;
    long ncoll = 0;
    clock_t t0 = clock();
    for (long k = 1; k <= nsteps && !rc; k++) {
        rc = gs_sim_step(&s);
        /* collisions beginning now, and their normal energy */
        for (uint32_t i = 0; i < n; i++) {
            for (uint32_t j = i + 1; j < n; j++) {
                double d[3] = {min_image(s.s.b[i].pos[0] - s.s.b[j].pos[0], L), min_image(s.s.b[i].pos[1] - s.s.b[j].pos[1], L),
                               s.s.b[i].pos[2] - s.s.b[j].pos[2]};
                double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                int on = r2 < SIGMA * SIGMA;
                if (on && !in[i * n + j]) {
                    double rr = sqrt(r2), vn = 0;
                    for (int c = 0; c < 3; c++) vn += (s.s.b[i].vel[c] - s.s.b[j].vel[c]) * d[c] / rr;
                    double En = mass / 4 * vn * vn;
                    S1 += q * En, S2 += q * En * q * En, ncoll++;
                }
                in[i * n + j] = (unsigned char)on;
            }
            int onf = s.s.b[i].pos[2] < R, onc = s.s.b[i].pos[2] > gap - R;
            double Ez = mass / 2 * s.s.b[i].vel[2] * s.s.b[i].vel[2];
            if (onf && !in[n * n + i]) S1 += q * Ez, S2 += q * Ez * q * Ez, ncoll++;
            if (onc && !in[n * n + n + i]) S1 += q * Ez, S2 += q * Ez * q * Ez, ncoll++;
            in[n * n + i] = (unsigned char)onf, in[n * n + n + i] = (unsigned char)onc;
        }
        if (k % every == 0) {
            e[k / every - 1] = sim_energy(&s);
            emax = fmax(emax, fabs(e[k / every - 1] - e0));
        }
    }
    double cpu = (double)(clock() - t0) / CLOCKS_PER_SEC;
    S2 = sqrt(S2);
    long tenth = ns / 10;
    double first = 0, last = 0;
    for (long i = 0; i < tenth; i++) first += e[i], last += e[ns - tenth + i];
    first /= (double)tenth, last /= (double)tenth;
    double incontact = GS_PI * GS_PI / 1e4 / 4 * e0; /* (omega dt)^2/4 of at most all the energy */
    diag("elastic gas: %u grains, L = %g, gap %.3f, %ld steps in %.2f s cpu; %ld collisions (%llu grain, %llu floor, "
         "%llu ceiling contact-steps)",
         n, L, gap, nsteps, cpu, ncoll, (unsigned long long)s.c.contacts[GS_SPHERE],
         (unsigned long long)s.c.contacts[GS_FLOOR], (unsigned long long)s.c.contacts[GS_CEILING]);
    diag("  E0 = %.10g erg; worst |E - E0|/E0 = %.2e; drift (last 10%% - first 10%%)/E0 = %+.2e; bounds: strict "
         "(S1 + in-contact)/E0 = %.2e, random walk 5 S2/E0 = %.2e",
         e0, emax / e0, (last - first) / e0, (S1 + incontact) / e0, 5 * S2 / e0);
    ok(!rc && ncoll > 500, "elastic gas: %ld steps run, %ld collisions with grains and both plates", nsteps, ncoll);
    ok(emax <= S1 + incontact, "elastic gas: |E - E0| <= sum of the per-collision bounds (pi dt/t_n)^2/2 E_n + "
                               "(omega dt)^2/4 E0 (%.2e <= %.2e of E0)",
       emax / e0, (S1 + incontact) / e0);
    ok(fabs(last - first) <= 5 * S2, "elastic gas: no drift: mean of the last 10%% of samples - first 10%% = %+.2e E0, "
                                     "within 5 x the random-walk scale (%.2e E0)",
       (last - first) / e0, 5 * S2 / e0);
    free(e), free(in);
    sim_release(&s);
}

/* The header promises "the elastic energy in current overlaps": a grain
 * bouncing elastically on a scatterer (gravity off) must keep its energy
 * through the contact within the modified-energy oscillation (omega
 * dt)^2/4 = 2.5e-4 of it, plus the per-collision bound 4.9e-4. */
static void test_energy_scatterer(void)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    sim_alloc(&s, 1);
    s.s.nsub = 1;
    s.s.sub = malloc(2 * sizeof(double));
    s.s.sub[0] = 2, s.s.sub[1] = 2;
    s.s.b[0].pos[0] = 2.05, s.s.b[0].pos[1] = 2, s.s.b[0].pos[2] = 0.33; /* contact at z = 0.316: after ~1000 steps */
    s.s.b[0].vel[2] = -20;
    int rc = gs_sim_init(&s) || gs_sim_prime(&s);
    double e0 = sim_energy(&s), worst = 0;
    for (long k = 0; k < 3000 && !rc; k++) {
        rc = gs_sim_step(&s);
        worst = fmax(worst, fabs(sim_energy(&s) - e0));
    }
    double bound = (GS_PI * GS_PI / 1e4) * (0.25 + 0.5) * e0;
    int touched = s.c.contacts[GS_SCATTERER] > 0;
    if (!ok(!rc && touched && worst <= bound,
            "sim_energy includes scatterer overlaps: elastic bounce on a scatterer keeps the energy (worst |E - "
            "E0|/E0 = %.2e; bound %.1e)",
            worst / e0, bound / e0))
        diag("BUG (tests/sim_fixture.h, sim_energy): the elastic energy sums grain-grain, floor and ceiling overlaps "
             "but not sphere-scatterer ones (kappa[GS_SCATTERER] (rc_scat - r)^2 / 2), though gs_sim.h says "
             "\"the elastic energy in current overlaps\"");
    sim_release(&s);
}

/* ---- 7. free flight under gravity ---- */

static void test_free_flight(void)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.gravity = GS_GRAVITY;
    s.m.gap = 100;
    for (int k = 0; k < GS_NTYPES; k++) s.m.mu[k] = 0.25; /* spins take part (and must not change) */
    sim_alloc(&s, 1);
    const double x0[3] = {1.3, 3.7, 50}, v0[3] = {37.25, -21.5, 30}, w0[3] = {120, -75, 33};
    memcpy(s.s.b[0].pos, x0, sizeof x0), memcpy(s.s.b[0].vel, v0, sizeof v0), memcpy(s.s.w[0].omega, w0, sizeof w0);
    int rc = gs_sim_init(&s) || gs_sim_prime(&s);
    const long nsteps = 100000;
    long double dt = s.m.dt, g = GS_GRAVITY;
    double worst_x = 0, worst_v = 0, worst_w = 0, eps = DBL_EPSILON, vmax = 0, xmax = 0;
    int within = 1;
    for (int c = 0; c < 3; c++) vmax = fmax(vmax, fabs(v0[c])), xmax = fmax(xmax, fabs(x0[c]));
    vmax = fmax(vmax, fabs(v0[2]) + GS_GRAVITY * nsteps * s.m.dt);
    xmax += vmax * nsteps * s.m.dt;
    for (long k = 1; k <= nsteps && !rc; k++) {
        rc = gs_sim_step(&s);
        long double t = (long double)k * dt;
        double ref[3] = {(double)(x0[0] + v0[0] * t), (double)(x0[1] + v0[1] * t),
                         (double)(x0[2] + v0[2] * t - g * t * t / 2)};
        double vref[3] = {v0[0], v0[1], (double)(v0[2] - g * t)};
        double bx = 2 * eps * k * (xmax + vmax * s.m.dt) + eps * (double)k * k * vmax * s.m.dt;
        double bv = 2 * eps * k * vmax;
        for (int c = 0; c < 3; c++) {
            double ex = fabs(s.s.b[0].pos[c] - ref[c]), ev = fabs(s.s.b[0].vel[c] - vref[c]), ew = fabs(s.s.w[0].omega[c] - w0[c]);
            worst_x = fmax(worst_x, ex / bx), worst_v = fmax(worst_v, ev / bv), worst_w = fmax(worst_w, ew);
            if (ex > bx || ev > bv) within = 0;
        }
    }
    double T = nsteps * s.m.dt;
    diag("free flight: %ld steps (%.4f s): worst position error %.2f of the rounding bound (%.1e cm at the end), "
         "velocity %.2f of its bound; spin change %.1e",
         nsteps, T, worst_x, 2 * eps * nsteps * (xmax + vmax * s.m.dt) + eps * (double)nsteps * nsteps * vmax * s.m.dt,
         worst_v, worst_w);
    ok(!rc && s.c.contacts[GS_FLOOR] + s.c.contacts[GS_CEILING] == 0, "free flight: no contact between far plates");
    ok(within, "free flight: x0 + v0 t, z0 + vz0 t - g t^2/2 and v(t) at every step, to the rounding bound "
               "2 eps k (|x| + |v| dt) + eps k^2 |v| dt (worst %.2f of it)",
       worst_x);
    ok(worst_w == 0, "free flight: the spin does not change (%.1e rad/s)", worst_w);
    sim_release(&s);
}

/* ---- 8. shift across the periodic boundary ---- */

/* A small shaken gas over scatterers, with friction: 24 grains low over
 * 150 scatterers, moving fast enough to hit scatterers, each other and the
 * plates within the run.  shift = (sx, sy) moves everything; perturb moves
 * each grain's initial x by one ulp. */
typedef struct {
    double *pos;
    uint64_t contacts[GS_NTYPES];
    int rc;
} shake_result;

static shake_result shake(double sx, double sy, int perturb, long nsteps)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.gravity = GS_GRAVITY;
    s.m.amplitude = 0.024; /* Gamma 3.5 at 60 Hz */
    s.m.en[GS_SPHERE] = s.m.en[GS_SCATTERER] = 0.36;
    s.m.en[GS_FLOOR] = s.m.en[GS_CEILING] = 0.878;
    for (int k = 0; k < GS_NTYPES; k++) s.m.mu[k] = 0.25;
    const uint32_t n = 24, nsub = 150;
    sim_alloc(&s, n);
    double L = s.m.L;
    gt_rng r;
    gt_rng_seed(&r, 99);
    /* scatterers: random sequential addition, centres at least sigma_hs apart */
    random_scatterers(&s, &r, nsub);
    place_grains(&s, &r, 0.33, 0.42, 60, 1, 200);
    for (uint32_t i = 0; i < n; i++) {
        s.s.b[i].vel[2] = -fabs(s.s.b[i].vel[2]) - 20; /* downwards, into the scatterers */
        if (perturb) s.s.b[i].pos[0] = nextafter(s.s.b[i].pos[0], 10);
        s.s.b[i].pos[0] += sx, s.s.b[i].pos[1] += sy;
    }
    for (uint32_t k = 0; k < nsub; k++) {
        s.s.sub[2 * k] = fmod(s.s.sub[2 * k] + sx, L);
        s.s.sub[2 * k + 1] = fmod(s.s.sub[2 * k + 1] + sy, L);
    }
    shake_result res = {0};
    res.rc = gs_sim_init(&s) || gs_sim_prime(&s);
    for (long k = 0; k < nsteps && !res.rc; k++) res.rc = gs_sim_step(&s);
    res.pos = malloc(3 * n * sizeof(double));
    for (uint32_t i = 0; i < n; i++) {
        res.pos[3 * i] = s.s.b[i].pos[0] - sx;
        res.pos[3 * i + 1] = s.s.b[i].pos[1] - sy;
        res.pos[3 * i + 2] = s.s.b[i].pos[2];
    }
    memcpy(res.contacts, s.c.contacts, sizeof res.contacts);
    sim_release(&s);
    return res;
}

/* ulp of L = 4 (and ulp(2L) = 2 L_ULP) */
#define L_ULP (4 * DBL_EPSILON)

static double max_diff(const shake_result *a, const shake_result *b, int n3)
{
    double d = 0;
    for (int k = 0; k < n3; k++) d = fmax(d, fabs(a->pos[k] - b->pos[k]));
    return d;
}

static void test_shift(void)
{
    const long nsteps = 3000;
    const int n3 = 3 * 24;
    shake_result a = shake(0, 0, 0, nsteps), p = shake(0, 0, 1, nsteps);
    shake_result bx = shake(2, 0, 0, nsteps), by = shake(0, 2, 0, nsteps), bxy = shake(2, 2, 0, nsteps);
    double floor_ = max_diff(&a, &p, n3);
    double dx = max_diff(&a, &bx, n3), dy = max_diff(&a, &by, n3), dxy = max_diff(&a, &bxy, n3);
    diag("periodic shift: %ld steps, contact-steps: %llu grain, %llu scatterer, %llu floor, %llu ceiling", nsteps,
         (unsigned long long)a.contacts[GS_SPHERE], (unsigned long long)a.contacts[GS_SCATTERER],
         (unsigned long long)a.contacts[GS_FLOOR], (unsigned long long)a.contacts[GS_CEILING]);
    diag("  worst position difference: initial x moved by 1 ulp %.2e cm; shifted by L/2 in x %.2e, in y %.2e, in x "
         "and y %.2e cm",
         floor_, dx, dy, dxy);
    ok(!a.rc && !p.rc && !bx.rc && !by.rc && !bxy.rc && a.contacts[GS_SPHERE] > 0 && a.contacts[GS_SCATTERER] > 0,
       "periodic shift: the runs finish, with grain-grain and grain-scatterer contacts");
    double ulpL = L_ULP, A = fmax(1, floor_ / ulpL);
    double tol = 2 * A * (double)nsteps * 2 * L_ULP;
    diag("  amplification of a one-ulp difference A = %.1f; bound 2 A k ulp(2L) = %.2e cm", A, tol);
    ok(dx <= tol && dy <= tol && dxy <= tol && tol < 1e-8,
       "periodic shift: shifted by L/2 (x, y, both) the trajectory is the same shifted, to rounding (worst %.1e cm; "
       "tol 2 A k ulp(2L) = %.1e cm, < 1e-8)",
       fmax(dx, fmax(dy, dxy)), tol);
    free(a.pos), free(p.pos), free(bx.pos), free(by.pos), free(bxy.pos);
}

/* The floor's motion the step uses (gs_drive: a table and the angle
 * addition formulas) against A sin(w dt k) and A w cos(w dt k) in long
 * double from the same w and dt.  Either way the phase w dt k carries the
 * rounding of a product near 1e4 rad after 50 s, about 2 ulp of the phase
 * in all, and the sum a few ulp of A: the tolerance is 4 ulp of the phase
 * plus 8 of the value.  The direct double formula must pass the same bound
 * (a check of the bound itself), and a block's steps must not depend on the
 * order they are asked in (a resumed run starts anywhere). */
static void test_drive(void)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    model_defaults(&s.m);
    s.m.amplitude = 0.024; /* Gamma 3.5 at 60 Hz */
    sim_alloc(&s, 1);
    int rc = gs_sim_init(&s);
    const double eps = DBL_EPSILON, A = s.m.amplitude, w = s.m.w, dt = s.m.dt;
    uint64_t steps[] = {0, 1, 2, 255, 256, 257, 511, 12345, 1000003, 14084507, 70422535, 70422536};
    long bad = 0, bad_direct = 0, checked = 0;
    double worst = 0;
    gt_rng r;
    gt_rng_seed(&r, 11);
    const size_t nfixed = sizeof steps / sizeof *steps, nrandom = 2000;
    /* the fixed steps, random ones, then the fixed ones backwards */
    for (size_t q = 0; q < 2 * nfixed + nrandom; q++) {
        uint64_t k = q < nfixed             ? steps[q]
                     : q < nfixed + nrandom ? (uint64_t)(gt_rng_uniform(&r) * 7.1e7)
                                            : steps[2 * nfixed + nrandom - 1 - q];
        double z, vz;
        gs_drive(&s, k, &z, &vz);
        long double phi = (long double)w * ((long double)dt * (long double)k);
        long double ze = A * sinl(phi), vze = A * w * cosl(phi);
        double tz = (4 * (double)phi + 8) * eps * A, tv = tz * w;
        double ez = fabs((double)(z - ze)), ev = fabs((double)(vz - vze));
        if (ez > tz || ev > tv) bad++;
        worst = fmax(worst, fmax(ez / tz, ev / tv));
        double p = w * ((double)k * dt);
        if (fabs((double)(A * sin(p) - ze)) > tz || fabs((double)(A * w * cos(p) - vze)) > tv) bad_direct++;
        checked++;
    }
    ok(!rc && bad == 0 && bad_direct == 0,
       "floor motion from the table within 4 ulp of the phase + 8 of A of the long double sine (%ld steps, "
       "worst %.2f of the tolerance, %ld direct misses)",
       checked, worst, bad_direct);
    sim_release(&s);
}

int main(void)
{
    test_drive();
    test_energy();
    test_energy_scatterer();
    test_free_flight();
    test_shift();
    return done();
}
