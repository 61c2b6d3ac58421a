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

#endif
