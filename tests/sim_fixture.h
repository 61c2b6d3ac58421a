/* sim_fixture.h -- what the physics tests share: a simulation's state arrays
 * allocated and freed, the minimum image, a random substrate and random
 * grain positions.  Each test
 * sets its own model (s->m) first. */
#ifndef SIM_FIXTURE_H
#define SIM_FIXTURE_H

#include <math.h>
#include <stdlib.h>

#include "gs_model.h"
#include "gs_sim.h"
#include "gs_law.h"
#include "gt_rng.h"

#define UNUSED __attribute__((unused))

/* The derived constants of s->m, and zeroed state arrays for n grains. */
UNUSED static void sim_alloc(gs_sim *s, uint32_t n)
{
    gs_model_derive(&s->m);
    s->s.n = n;
    s->s.b = calloc(n, sizeof *s->s.b);
    s->s.w = calloc(n, sizeof *s->s.w);
    s->max_overlap_frac = 0.05;
}

UNUSED static void sim_release(gs_sim *s)
{
    gs_sim_free(s);
    free(s->s.b), free(s->s.w), free(s->s.sub);
}

UNUSED static double min_image(double d, double L) { return d - L * nearbyint(d / L); }

/* nsub scatterer centres by random sequential addition in the box of s->m,
 * at least sigma_hs apart (periodic). */
UNUSED static void random_scatterers(gs_sim *s, gt_rng *r, uint32_t nsub)
{
    double L = s->m.L, d = s->m.sigma_hs;
    s->s.nsub = nsub;
    s->s.sub = malloc(2 * ((size_t)nsub + 1) * sizeof(double));
    for (uint32_t k = 0; k < nsub; k++)
        for (;;) {
            double p[2] = {L * gt_rng_uniform(r), L * gt_rng_uniform(r)};
            int free_ = 1;
            for (uint32_t j = 0; j < k && free_; j++) {
                double dx = min_image(p[0] - s->s.sub[2 * j], L), dy = min_image(p[1] - s->s.sub[2 * j + 1], L);
                if (dx * dx + dy * dy < d * d) free_ = 0;
            }
            if (free_) {
                s->s.sub[2 * k] = p[0], s->s.sub[2 * k + 1] = p[1];
                break;
            }
        }
}

/* Grain i at a random place in the box of s->m, at a height in [z0, z0 + h],
 * at least sigma + margin from grains 0 .. i-1 (wherever the 100001st try
 * put it if none is that far). */
UNUSED static void place_grain(gs_sim *s, gt_rng *r, uint32_t i, double z0, double h, double margin)
{
    double L = s->m.L, far = s->m.sigma + margin;
    for (int tries = 0;; tries++) {
        double p[3] = {L * gt_rng_uniform(r), L * gt_rng_uniform(r), z0 + h * gt_rng_uniform(r)};
        int free_ = 1;
        for (uint32_t j = 0; j < i && free_; j++) {
            const double *x = s->s.b[j].pos;
            double dx = min_image(p[0] - x[0], L), dy = min_image(p[1] - x[1], L), dz = p[2] - x[2];
            if (dx * dx + dy * dy + dz * dz < far * far) free_ = 0;
        }
        if (free_ || tries > 100000) {
            for (int c = 0; c < 3; c++) s->s.b[i].pos[c] = p[c];
            return;
        }
    }
}

/* The floor's height at time t, A sin(w t), by the library's sine (the
 * simulator takes it from a table, gs_drive.c). */
UNUSED static double floor_z(const gs_model *m, double t) { return m->amplitude * sin(m->w * t); }

/* Total mechanical energy (kinetic, rotational, gravitational, and the
 * elastic energy of the current overlaps), by brute force over all pairs
 * and scatterers, for the energy tests. */
UNUSED static double sim_energy(gs_sim *s)
{
    const gs_model *m = &s->m;
    const double *pos, *vel, *omega;
    gs_sim_view(s, &pos, &vel, &omega);
    double e = 0;
    for (uint32_t i = 0; i < s->s.n; i++) {
        const double *v = &vel[3 * i], *w = &omega[3 * i];
        e += 0.5 * m->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        e += 0.5 * m->inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        e += m->mass * m->gravity * pos[3 * i + 2];
    }
    /* the elastic energy of every overlap: grain-grain, then plates and scatterers */
    for (uint32_t i = 0; i < s->s.n; i++)
        for (uint32_t j = i + 1; j < s->s.n; j++) {
            const double *x = pos;
            double d[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
            d[0] -= m->L * nearbyint(d[0] / m->L);
            d[1] -= m->L * nearbyint(d[1] / m->L);
            double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (r < m->sigma) e += gs_law_energy(m, GS_SPHERE, m->sigma - r);
        }
    double zf = floor_z(m, (double)s->s.step * m->dt);
    for (uint32_t i = 0; i < s->s.n; i++) {
        const double *x = &pos[3 * i];
        double h = x[2] - zf, hc = zf + m->gap - x[2];
        if (h < m->radius) e += gs_law_energy(m, GS_FLOOR, m->radius - h);
        if (hc < m->radius) e += gs_law_energy(m, GS_CEILING, m->radius - hc);
        for (uint32_t k = 0; k < s->s.nsub; k++) {
            double dx = x[0] - s->s.sub[2 * k], dy = x[1] - s->s.sub[2 * k + 1];
            dx -= m->L * nearbyint(dx / m->L);
            dy -= m->L * nearbyint(dy / m->L);
            double r = sqrt(dx * dx + dy * dy + h * h);
            if (r < m->rc_scat) e += gs_law_energy(m, GS_SCATTERER, m->rc_scat - r);
        }
    }
    return e;
}

#endif
