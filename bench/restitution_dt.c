/* restitution_dt.c -- the two-body half of the work-precision table: how far
 * the simulator's restitution and contact duration are from the exact values
 * of the clamped law (gs_clamped_restitution, itself checked against a GSL
 * ODE solution in tests/physics_collision.c), for a range of time steps.
 *
 *   restitution_dt E_N DT_DIVISOR...
 *
 * Two grains collide head on, gravity off, plates out of reach, mu = 0.  The
 * error depends on where in a step the contact begins, so each dt is run at
 * 32 phases: the table gives the mean and the largest |error| over them.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gs_sim.h"

#define PHASES 32

static void collide(double en, double dt, double phase, double *e, double *dur)
{
    gs_sim s;
    memset(&s, 0, sizeof s);
    gs_model *m = &s.m;
    m->L = 20, m->sigma = 0.44, m->density = 7.8, m->gap = 10, m->freq = 60, m->amplitude = 0, m->gravity = 0;
    m->tn = 7.1e-5, m->dt = dt, m->sigma_hs = 0.2, m->friction = GS_FRICTION_CAPPED;
    for (int k = 0; k < GS_NTYPES; k++) m->en[k] = en, m->mu[k] = 0;
    gs_model_derive(m);
    s.s.n = 2;
    gs_body body[2] = {{{0}, {0}, {0}}, {{0}, {0}, {0}}};
    gs_spin spin[2] = {{{0}, {0}}, {{0}, {0}}};
    s.s.b = body, s.s.w = spin;
    double v = 50; /* cm/s each, head on along x */
    /* start apart so that first contact falls at the given fraction of a step */
    double gap0 = 2 * v * dt * (10 + phase);
    body[0].pos[0] = 5, body[0].pos[1] = 5, body[0].pos[2] = 5;
    body[1].pos[0] = 5 + m->sigma + gap0, body[1].pos[1] = 5, body[1].pos[2] = 5;
    body[0].vel[0] = v, body[1].vel[0] = -v;
    s.max_overlap_frac = 0.5;
    gs_sim_init(&s);
    gs_sim_prime(&s);
    long in_contact = 0;
    for (long k = 0; k < 100000; k++) {
        gs_sim_step(&s);
        double d = body[1].pos[0] - body[0].pos[0];
        if (d < m->sigma) in_contact++;
        else if (in_contact) break;
    }
    *e = (body[1].vel[0] - body[0].vel[0]) / (2 * v);
    *dur = (double)in_contact * dt;
    gs_sim_free(&s);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: restitution_dt E_N DT_DIVISOR...\n");
        return 2;
    }
    double en = atof(argv[1]), tn = 7.1e-5, e_exact, tc;
    gs_clamped_restitution(tn, en, &e_exact, &tc);
    /* the overlap outlasts the force: it ends when xi returns to 0 after the
     * force vanished at tc; its exact time, by the free flight after tc */
    double beta = -log(en) / tn, w = GS_PI / tn;
    double xi_c = exp(-beta * tc) * sin(w * tc) / w; /* per unit initial speed */
    double t_overlap = tc + xi_c / e_exact;
    printf("# e_n %g: exact restitution %.6f, overlap lasts %.4f t_n\n", en, e_exact, t_overlap / tn);
    printf("# dt/t_n  restitution-error(mean)  |error|(max over %d phases)  duration-error(mean, t_n)\n", PHASES);
    for (int a = 2; a < argc; a++) {
        double div = atof(argv[a]), dt = tn / div, se = 0, me = 0, sd = 0;
        for (int p = 0; p < PHASES; p++) {
            double e, dur;
            collide(en, dt, (p + 0.5) / PHASES, &e, &dur);
            se += e - e_exact;
            me = fmax(me, fabs(e - e_exact));
            sd += dur - t_overlap;
        }
        printf("1/%-6g %+.3e %.3e %+.4f\n", div, se / PHASES, me, sd / PHASES / tn);
    }
    return 0;
}
