/* physics_jump.c -- the jump integrator (lib/gs_jump.c) against the plain one.
 *
 * 1. Certificates are never wrong.  After every step, every sleeping grain's
 *    state is computed from its anchor and checked, by brute force against
 *    every plate, scatterer and grain, for an overlap: one would be a contact
 *    the integrator missed.  Scenes: the paper's law at Gamma 1, 3.5, 7.2 and 20,
 *    e_n 0.36 and 1, with and without scatterers, dense and dilute, with
 *    the pure Coulomb law, whose chatter must not defeat the energy bound,
 *    and with plate friction on the centre's velocity, which can add
 *    energy (its plate contacts must wake the neighbours).
 * 2. Only rounding differs.  From one initial state, the jump and plain runs
 *    are compared step by step; so are two plain runs whose initial x differ
 *    by one ulp.  Both differences start at rounding level and grow with the
 *    chaos of the collisions: the steps each takes to pass 1e-9 cm and 1e-5
 *    cm must be within a factor 4 of each other (a missed or spurious contact
 *    would move a grain by a dt^2 ~ 1e-6 cm at once, and the jump run would
 *    pass 1e-9 cm far sooner).
 * 3. The jump integrator reports the same contacts: contact-steps by type
 *    over a run agree with the plain run's within their Poisson error
 *    (5 sigma) at Gamma 7.2, e_n 1, where contacts are single impacts of
 *    about 100 steps: chaos makes the runs differ, not the physics.  (Means
 *    of D, T_g, the VDF and g(r) over whole runs are compared by
 *    tests/gransim_jump.sh.)
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_model.h"
#include "gs_sim.h"
#include "gs_step.h"
#include "gt_rng.h"
#include "sim_fixture.h"
#include "tap.h"

#define SIGMA 0.44
#define SIGMA_HS 0.2

typedef struct {
    const char *name;
    double L, gamma, en;
    uint32_t n, nsub;
    int jump;
    unsigned seed;
    int pure;   /* the pure Coulomb law instead of the capped one */
    int centre; /* plate friction on the centre's velocity (GS_PLATE_CENTRE) */
    double roll; /* rolling resistance mu_r of every surface (gs_rolling) */
} scene;

static void setup(gs_sim *s, const scene *sc, int jump)
{
    memset(s, 0, sizeof *s);
    gs_model *m = &s->m;
    m->L = sc->L;
    m->sigma = SIGMA;
    m->density = GS_PAPER_DENSITY;
    m->gap = GS_PAPER_GAP;
    m->freq = GS_PAPER_FREQ;
    m->gravity = GS_GRAVITY;
    m->amplitude = sc->gamma * GS_GRAVITY / pow(2 * GS_PI * GS_PAPER_FREQ, 2);
    m->tn = GS_PAPER_TN;
    m->dt = GS_PAPER_TN / GS_PAPER_DT_PER_TN;
    m->en[GS_SPHERE] = m->en[GS_SCATTERER] = sc->en;
    m->en[GS_FLOOR] = m->en[GS_CEILING] = GS_PAPER_EN_PLATE;
    for (int k = 0; k < GS_NTYPES; k++) m->mu[k] = GS_PAPER_MU;
    m->sigma_hs = SIGMA_HS;
    m->friction = sc->pure ? GS_FRICTION_PURE : GS_FRICTION_CAPPED;
    m->plate_friction = sc->centre ? GS_PLATE_CENTRE : GS_PLATE_CONTACT;
    for (int k = 0; k < GS_NTYPES; k++) m->mu_roll[k] = sc->roll;
    uint32_t n = sc->n;
    sim_alloc(s, n);
    s->integrator = jump ? GS_JUMP : GS_PLAIN;
    gt_rng r;
    gt_rng_seed(&r, sc->seed);
    random_scatterers(s, &r, sc->nsub);
    /* grains above the scatterers' reach, not overlapping, moving at the
     * drive's speed scale */
    double vs = m->amplitude * m->w + 5;
    for (uint32_t i = 0; i < n; i++) {
        place_grain(s, &r, i, 0.36, 0.05, 0.01);
        for (int c = 0; c < 3; c++) s->s.b[i].vel[c] = vs * gt_rng_normal(&r);
    }
}

/* Does grain i, at x, overlap anything (others at their current states)? */
static int overlaps(gs_sim *s, uint32_t i, const double *x, const double *pos, double zf)
{
    const gs_model *m = &s->m;
    double L = m->L, h = x[2] - zf;
    if (h < m->radius || zf + m->gap - x[2] < m->radius) return 1;
    for (uint32_t k = 0; k < s->s.nsub; k++) {
        double dx = min_image(x[0] - s->s.sub[2 * k], L), dy = min_image(x[1] - s->s.sub[2 * k + 1], L);
        if (dx * dx + dy * dy + h * h < m->rc_scat * m->rc_scat) return 1;
    }
    for (uint32_t j = 0; j < s->s.n; j++) {
        if (j == i) continue;
        double dx = min_image(x[0] - pos[3 * j], L), dy = min_image(x[1] - pos[3 * j + 1], L), dz = x[2] - pos[3 * j + 2];
        if (dx * dx + dy * dy + dz * dz < m->sigma * m->sigma) return 1;
    }
    return 0;
}

/* The pair lists are what the refs say, by brute force: j in i's list, in
 * order of j, with the nearest image's offset, exactly when the refs are
 * closer than sigma + skin; and every grain is within skin/2 of its ref, so
 * an unlisted pair cannot touch.  The number of grains for which not. */
static long lists_wrong(const gs_sim *s, const double *pos)
{
    const gs_model *m = &s->m;
    double L = m->L, rl = m->sigma + s->skin;
    long wrong = 0;
    for (uint32_t i = 0; i < s->s.n; i++) {
        const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
        uint32_t q = 0;
        int bad = 0;
        for (uint32_t j = 0; j < s->s.n; j++) {
            if (j == i) continue;
            double dx = s->g[i].ref[0] - s->g[j].ref[0], dy = s->g[i].ref[1] - s->g[j].ref[1];
            double ox = L * nearbyint(dx / L), oy = L * nearbyint(dy / L);
            if ((dx - ox) * (dx - ox) + (dy - oy) * (dy - oy) >= rl * rl) continue;
            if (q >= s->g[i].nb_count || list[q].j != j || list[q].ox != ox || list[q].oy != oy) bad = 1;
            q++;
        }
        double mx = pos[3 * i] - s->g[i].ref[0], my = pos[3 * i + 1] - s->g[i].ref[1];
        if (q != s->g[i].nb_count || mx * mx + my * my > 0.25 * s->skin * s->skin * (1 + 1e-9)) bad = 1;
        wrong += bad;
    }
    return wrong;
}

static void test_certificates(const scene *sc, long nsteps)
{
    gs_sim s;
    setup(&s, sc, 1);
    int rc = gs_sim_init(&s) || gs_sim_prime(&s);
    long checked = 0, missed = 0, first_bad = -1, lists_checked = 0, lists_bad = 0;
    for (long k = 0; k < nsteps && !rc; k++) {
        rc = gs_sim_step(&s);
        const double *pos, *vel;
        gs_sim_view(&s, &pos, &vel, NULL);
        double zf = floor_z(&s.m, (double)s.s.step * s.m.dt);
        if (k % 10 == 0) {
            lists_checked++;
            lists_bad += lists_wrong(&s, pos);
        }
        for (uint32_t i = 0; i < s.s.n; i++) {
            if (!s.g[i].wake) continue;
            checked++;
            if (overlaps(&s, i, &pos[3 * i], pos, zf)) {
                if (first_bad < 0) first_bad = k;
                missed++;
            }
        }
    }
    ok(!rc && lists_bad == 0 && s.pair_refreshes > 0,
       "%s: pair lists refreshed one grain at a time (%llu times) are what the refs say, and every grain "
       "is within skin/2 of its ref, at %ld steps (%ld grains wrong)",
       sc->name, (unsigned long long)s.pair_refreshes, lists_checked, lists_bad);
    double frac = (double)s.c.grain_steps_searched / (double)s.c.grain_steps;
    ok(!rc && missed == 0 && checked > 0,
       "%s: %ld steps, %ld sleeping grain-steps checked by brute force, %ld overlapping (first at step %ld); "
       "searched %.2f %% of grain-steps, in contact %.2f %%",
       sc->name, nsteps, checked, missed, first_bad, 100 * frac,
       100.0 * (double)s.c.grain_steps_in_contact / (double)s.c.grain_steps);
    sim_release(&s);
}

/* A checkpoint of the version before wall_free (its flight item 49 n
 * bytes, the first part of today's 57 n) resumes, with no wall bound kept,
 * and its certificates still hold by brute force; an item of another
 * length is refused. */
static void test_old_flight(const scene *sc, long nsteps)
{
    gs_sim a, b;
    setup(&a, sc, 1);
    int rc = gs_sim_init(&a) || gs_sim_prime(&a);
    for (long k = 0; k < nsteps && !rc; k++) rc = gs_sim_step(&a);
    size_t n = a.s.n, len = gs_flight_bytes(&a);
    unsigned char *state = malloc(gs_state_bytes(a.s.n)), *flight = malloc(len);
    gs_state_pack(&a.s, state);
    gs_flight_pack(&a, flight);
    long kept = 0;
    for (size_t i = 0; i < n; i++) kept += a.wall_free[i] > a.s.step;
    setup(&b, sc, 1);
    gs_state_unpack(&b.s, state);
    b.s.step = a.s.step; /* gransim keeps it in the checkpoint's meta item */
    rc = rc || gs_sim_init(&b);
    int wrong_len = gs_sim_resume(&b, flight, 50 * n), old = gs_sim_resume(&b, flight, 49 * n);
    long dropped = 0, checked = 0, missed = 0;
    for (size_t i = 0; i < n; i++) dropped += b.wall_free[i] == 0;
    for (long k = 0; k < nsteps && !rc && !old; k++) {
        rc = gs_sim_step(&b);
        const double *pos, *vel;
        gs_sim_view(&b, &pos, &vel, NULL);
        double zf = floor_z(&b.m, (double)b.s.step * b.m.dt);
        for (uint32_t i = 0; i < b.s.n; i++) {
            if (!b.g[i].wake) continue;
            checked++;
            missed += overlaps(&b, i, &pos[3 * i], pos, zf);
        }
    }
    ok(len == 57 * n && kept > 0 && wrong_len == GS_ECHECKPOINT && old == GS_OK && dropped == (long)n && !rc &&
           checked > 0 && missed == 0,
       "%s: a flight item of 57 n bytes (%ld of %zu grains with a wall bound kept); one of 50 n refused, "
       "the older 49 n resumed with none kept (%ld), then %ld sleeping grain-steps checked, %ld overlapping",
       sc->name, kept, n, dropped, checked, missed);
    free(state), free(flight);
    sim_release(&a), sim_release(&b);
}

/* Steps until the largest position difference first exceeds each threshold. */
typedef struct {
    long pass[2];
    uint64_t contacts[GS_NTYPES];
} divergence;

static const double thresholds[2] = {1e-9, 1e-5};

static divergence diverge(const scene *sc, int jump_b, int perturb_b, long nsteps)
{
    gs_sim a, b;
    setup(&a, sc, 0);
    setup(&b, sc, jump_b);
    if (perturb_b)
        for (uint32_t i = 0; i < b.s.n; i++) b.s.b[i].pos[0] = nextafter(b.s.b[i].pos[0], 100);
    divergence d = {{-1, -1}, {0}};
    int rc = gs_sim_init(&a) || gs_sim_prime(&a) || gs_sim_init(&b) || gs_sim_prime(&b);
    for (long k = 0; k < nsteps && !rc && d.pass[1] < 0; k++) {
        rc = gs_sim_step(&a) || gs_sim_step(&b);
        const double *pa, *va, *pb, *vb;
        gs_sim_view(&a, &pa, &va, NULL);
        gs_sim_view(&b, &pb, &vb, NULL);
        double worst = 0;
        for (uint32_t q = 0; q < 3 * a.s.n; q++) worst = fmax(worst, fabs(pa[q] - pb[q]));
        for (int t = 0; t < 2; t++)
            if (d.pass[t] < 0 && worst > thresholds[t]) d.pass[t] = k + 1;
    }
    if (rc) d.pass[0] = d.pass[1] = -2;
    sim_release(&a);
    sim_release(&b);
    return d;
}

static void test_divergence(const scene *sc, long nsteps)
{
    divergence j = diverge(sc, 1, 0, nsteps), p = diverge(sc, 0, 1, nsteps);
    for (int t = 0; t < 2; t++) {
        long a = j.pass[t] < 0 ? nsteps : j.pass[t], b = p.pass[t] < 0 ? nsteps : p.pass[t];
        ok(j.pass[t] != -2 && p.pass[t] != -2 && a >= b / 4 && b >= a / 4,
           "%s: jump against plain passes %g cm after %ld steps; plain against plain moved by one ulp, after %ld "
           "(within a factor 4; %ld = not within the run)",
           sc->name, thresholds[t], a, b, nsteps);
    }
}

static void test_contacts(const scene *sc, long nsteps)
{
    gs_sim a, b;
    setup(&a, sc, 0);
    setup(&b, sc, 1);
    int rc = gs_sim_init(&a) || gs_sim_prime(&a) || gs_sim_init(&b) || gs_sim_prime(&b);
    for (long k = 0; k < nsteps && !rc; k++) rc = gs_sim_step(&a) || gs_sim_step(&b);
    /* contact-steps come in episodes of about 100 steps (t_n/dt): the count
     * of episodes is the Poisson variable */
    int good = !rc;
    for (int t = 0; t < GS_NTYPES; t++) {
        double ca = (double)a.c.contacts[t], cb = (double)b.c.contacts[t], ep = 100;
        double sd = ep * sqrt((ca + cb) / ep + 1);
        if (fabs(ca - cb) > 5 * sd) good = 0;
        diag("%s: contact-steps of type %d: plain %.0f, jump %.0f (5 sigma = %.0f)", sc->name, t, ca, cb, 5 * sd);
    }
    ok(good, "%s: contact-steps by type agree between jump and plain over %ld steps", sc->name, nsteps);
    sim_release(&a);
    sim_release(&b);
}

int main(void)
{
    const scene scenes[] = {
        {"paper law, Gamma 3.5, e_n 0.36, L 4, 24 grains", 4, 3.5, 0.36, 24, 150, 1, 11, 0, 0},
        {"Gamma 7.2, e_n 1", 4, 7.2, 1.0, 24, 150, 1, 12, 0, 0},
        {"Gamma 3.5, e_n 0.36, dense (40 grains in L 4, phi 0.38)", 4, 3.5, 0.36, 40, 150, 1, 13, 0, 0},
        {"Gamma 7.2, e_n 0.36, no scatterers", 4, 7.2, 0.36, 24, 0, 1, 14, 0, 0},
        {"Gamma 3.5, e_n 0.36, L 8, 63 grains", 8, 3.5, 0.36, 63, 600, 1, 15, 0, 0},
        {"Gamma 1, e_n 0.36, 8 grains settling on the scatterers", 4, 1.0, 0.36, 8, 256, 1, 16, 0, 0},
        {"Gamma 20, e_n 0.36 (the plates at 52 cm/s)", 4, 20.0, 0.36, 24, 150, 1, 17, 0, 0},
        {"Gamma 20, e_n 1, no scatterers", 4, 20.0, 1.0, 24, 0, 1, 18, 0, 0},
        {"Gamma 3.5, e_n 0.36, the pure Coulomb law (chatter)", 4, 3.5, 0.36, 24, 150, 1, 19, 1, 0},
        /* the centre law spins grains up at the plates and can add energy:
         * its plate contacts must break the energy bound */
        {"Gamma 7.2, e_n 1, plate friction on the centre", 4, 7.2, 1.0, 24, 150, 1, 20, 0, 1},
        {"Gamma 3.5, e_n 1, plate friction on the centre", 4, 3.5, 1.0, 24, 150, 1, 21, 0, 1},
        {"Gamma 20, e_n 0.36, no scatterers, plate friction on the centre", 4, 20.0, 0.36, 24, 0, 1, 22, 0, 1},
        /* rolling resistance only takes energy (doc/model.md): the energy
         * bound must still hold, with no contact of its own breaking it */
        {"Gamma 7.2, e_n 1, rolling resistance 0.2", 4, 7.2, 1.0, 24, 150, 1, 23, 0, 0, 0.2},
        {"Gamma 3.5, e_n 0.36, rolling resistance 1", 4, 3.5, 0.36, 24, 150, 1, 24, 0, 0, 1.0},
        {"Gamma 3.5, e_n 1, plate friction on the centre, rolling resistance 0.05", 4, 3.5, 1.0, 24, 150, 1, 25, 0, 1,
         0.05},
    };
    int ns = (int)(sizeof scenes / sizeof scenes[0]);
    for (int q = 0; q < ns; q++) test_certificates(&scenes[q], 100000);
    test_old_flight(&scenes[0], 30000);
    for (int q = 0; q < 2; q++) test_divergence(&scenes[q], 400000);
    test_divergence(&scenes[ns - 3], 400000); /* and under rolling resistance */
    /* single impacts (not the long rests on the scatterer layer of Gamma
     * 3.5, e_n 0.36, whose counts no Poisson law describes) */
    test_contacts(&scenes[1], 700000);
    return done();
}
